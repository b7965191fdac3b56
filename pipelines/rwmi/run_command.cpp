// rwmi run [SCENE] [--set key.path=value ...] [--out DIR] [--threads N] [--restart DIR]: runs a
// scene (the embedded default scene when SCENE is omitted) and writes its outputs, or continues
// it from its newest checkpoint.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/rwmi/scene_input.hpp"
#include "pipelines/rwmi/scene_run.hpp"
#include "solver/common/communicator.hpp"
#include "solver/common/error.hpp"
#include "solver/common/log.hpp"
#include "solver/scene/distribution.hpp"
#include "solver/scene/run.hpp"

namespace rwmi {

namespace {

struct RunArguments {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out;
  std::string restart;
  int threads = -1;
  bool quiet = false;
};

// --restart DIR: DIR is the checkpointed run's output folder (or its checkpoints/ folder); the
// continued run writes there. --out, when given too, must name the same folder.
void restart_options(const RunArguments& args, scene::RunOptions& options) {
  std::filesystem::path dir = args.restart;
  if (dir.filename() == "checkpoints") dir = dir.parent_path();
  if (!std::filesystem::is_directory(dir))
    throw InputError("--restart", "\"" + args.restart + "\"",
                     "the output folder of a run written with output.checkpoint");
  std::error_code error;
  if (options.out_dir && !std::filesystem::equivalent(*options.out_dir, dir, error))
    throw InputError("--out", "\"" + args.out + "\"",
                     "the folder given to --restart (a restart continues the outputs there)");
  options.out_dir = dir;
  options.restart_dir = dir;
}

int run(const RunArguments& args) {
  const scene::Scene scene = load_command_scene(args.scene, args.overrides);
  scene::RunOptions options;
  if (!args.out.empty()) options.out_dir = args.out;
  if (args.threads >= 0) options.threads = args.threads;
  if (args.quiet) options.log = nullptr;
  if (!args.restart.empty()) restart_options(args, options);
  // Under mpirun: every rank runs its block; rank 0 alone logs (distribution.hpp).
  Communicator& world = world_communicator();
  if (world.size() > 1) {
    options.comm = &world;
    // What a distributed run cannot do is refused before anything is written.
    scene::make_distribution(scene, world);
    if (world.rank() != 0) {
      options.log = nullptr;
      set_log_level(LogLevel::kWarning);
    }
  }
  const std::filesystem::path dir = prepare_run(scene, options);
  if (!args.quiet && world.rank() == 0)
    std::fprintf(stderr, "rwmi run: %s\n", scene_origin(args.scene).c_str());
  run_with_vis_observers(scene, options, dir);
  return kExitOk;
}

}  // namespace

void register_run_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run_app =
      app.add_subcommand("run", "run a scene (default: the embedded default scene)");
  run_app->add_option("SCENE", args->scene, "scene file (JSON); omit for the default scene");
  run_app
      ->add_option("--set", args->overrides,
                   "override a scene value, key.path=value (value as JSON, else a string); "
                   "repeatable")
      ->allow_extra_args(false);
  run_app->add_option("--out", args->out, "output folder (overrides output.dir)");
  run_app->add_option("--restart", args->restart,
                      "continue from the newest complete checkpoint in this output folder "
                      "(output.checkpoint); numerics.steps / end_time may be raised");
  run_app
      ->add_option("--threads", args->threads,
                   "OpenMP threads (overrides numerics.threads; "
                   "0 = all cores)")
      ->check(CLI::Range(0, 1024));
  run_app->add_flag("--quiet,-q", args->quiet, "print nothing but errors");
  run_app->callback([args, &status]() {
    run_reporting_errors(status, [&] { return run(*args); });
    // A failure on one rank of a distributed run ends them all (the others would wait in the
    // next exchange); the message is the failing rank's.
    if (status.exit_code != kExitOk && world_communicator().size() > 1)
      world_communicator().abort(status.exit_code);
  });
}

}  // namespace rwmi
