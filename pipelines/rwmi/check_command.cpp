// rwmi check [SCENE] [--set key.path=value ...]: validates a scene and prints its plan (units,
// enabled modules, lattice, solute, number of steps, output schedule, memory estimate). With
// lbm and particles it also estimates the bodies' peak lattice velocity and refuses the scene
// (exit 2) above the coupled stability map's limit for its operator, bounce-back rule and tau
// (solver/scene/body_velocity_estimate.hpp, docs/stability.md). It also prints the warnings of the
// stability stress measurements (pipelines/stress/stress_guard.hpp). Writes nothing.
#include <memory>
#include <string>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/rwmi/scene_input.hpp"
#include "pipelines/stress/stress_guard.hpp"
#include "solver/scene/body_velocity_estimate.hpp"
#include "solver/scene/module_plan.hpp"

namespace rwmi {

namespace {

struct CheckArguments {
  std::string scene;
  std::vector<std::string> overrides;
};

int check(const CheckArguments& args) {
  const scene::Scene scene = load_command_scene(args.scene, args.overrides);
  const scene::ModulePlan plan = scene::make_plan(scene);
  const std::vector<std::string> body_speeds = scene::check_body_speeds(scene);
  std::printf("scene: %s: valid\n%s", scene_origin(args.scene).c_str(),
              scene::describe_plan(scene, plan).c_str());
  for (const std::string& line : body_speeds) std::printf("%s\n", line.c_str());
  for (const std::string& line : stress::stress_warnings(scene)) std::printf("%s\n", line.c_str());
  return kExitOk;
}

}  // namespace

void register_check_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<CheckArguments>();
  CLI::App* check_app =
      app.add_subcommand("check", "validate a scene and print its plan; writes nothing");
  check_app->add_option("SCENE", args->scene, "scene file (JSON); omit for the default scene");
  check_app->add_option("--set", args->overrides, "override a scene value, key.path=value");
  check_app->callback(
      [args, &status]() { run_reporting_errors(status, [&] { return check(*args); }); });
}

}  // namespace rwmi
