#include "pipelines/rwmi/scene_input.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "pipelines/rwmi/default_scene.hpp"
#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"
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

void prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw InputError("output.dir", "\"" + dir.string() + "\"",
                     "a folder that can be created and written (" + error.message() + ")");
  // A folder that exists but refuses files (/proc, read-only, no permission): probe it.
  const std::filesystem::path probe = unique_temporary_path(dir / "write-probe");
  std::FILE* file = std::fopen(probe.c_str(), "wb");
  if (!file || std::fclose(file) != 0)
    throw InputError(
        "output.dir", "\"" + dir.string() + "\"",
        std::string("a folder where files can be written (") + std::strerror(errno) + ")");
  std::filesystem::remove(probe, error);
}

}  // namespace rwmi
