#include "pipelines/rwmi/scene_run.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/log.hpp"
#include "solver/common/temporary_name.hpp"
#include "solver/scene/body_velocity_estimate.hpp"
#include "solver/scene/module_plan.hpp"
#include "vis/snapshot_observer.hpp"

namespace rwmi {

namespace {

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

}  // namespace

std::filesystem::path prepare_run(const scene::Scene& scene, const scene::RunOptions& options) {
  const std::filesystem::path dir = scene::run_output_dir(scene, options);
  scene::check_memory_fits(scene::make_plan(scene));  // before the folder is created
  // The bodies' speed against the coupled stability map: refused (exit 2) above it.
  for (const std::string& line : scene::check_body_speeds(scene))
    line.rfind("warning: ", 0) == 0 ? log_warning(line.substr(9)) : log_info(line);
  prepare_output_dir(dir);
  return dir;
}

scene::RunSummary run_with_vis_observers(const scene::Scene& scene,
                                         const scene::RunOptions& options,
                                         const std::filesystem::path& dir) {
  // The solver renders nothing itself: snapshots and the movie are observers of the run. In a
  // distributed run they live on rank 0, which gets every rank's part (gathered_step.hpp).
  const bool renders_here = !options.comm || options.comm->rank() == 0;
  const auto observers = renders_here ? vis::make_scene_observers(scene, dir)
                                      : std::vector<std::unique_ptr<scene::Observer>>{};
  std::vector<scene::Observer*> views;
  for (const auto& o : observers) views.push_back(o.get());
  return scene::run_scene(scene, options, views);
}

}  // namespace rwmi
