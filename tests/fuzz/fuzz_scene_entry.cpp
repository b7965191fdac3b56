#include "tests/fuzz/fuzz_entries.hpp"

#include <string>

#include "solver/common/error.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/scene_parser.hpp"

namespace rwmi::fuzz {

void scene_input(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const scene::Scene scene = scene::load_scene_text(text, "fuzz", {}, RWMI_SOURCE_DIR);
    const scene::ModulePlan plan = scene::make_plan(scene);
    (void)scene::describe_plan(scene, plan);
  } catch (const InputError&) {
  }
}

}  // namespace rwmi::fuzz
