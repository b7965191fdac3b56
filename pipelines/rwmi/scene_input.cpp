#include "pipelines/rwmi/scene_input.hpp"

#include "pipelines/rwmi/default_scene.hpp"
#include "solver/scene/scene_parser.hpp"

namespace rwmi {

std::string scene_origin(const std::string& scene_path) {
  return scene_path.empty() ? "the embedded default scene" : scene_path;
}

scene::Scene load_command_scene(const std::string& scene_path,
                                const std::vector<std::string>& overrides) {
  if (scene_path.empty())
    return scene::load_scene_text(default_scene_text(), "(default scene)", overrides,
                                  default_scene_dir());
  return scene::load_scene_file(scene_path, overrides);
}

}  // namespace rwmi
