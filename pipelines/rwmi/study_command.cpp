// rwmi study oscillator [--quick] [--shapes sphere,A,B,C,D] [--realizations N] [--out DIR]
// [--set key.path=value ...]: the paper's §4 study -- runs (or reuses) the oscillator cases
// and writes the dispersion analysis (Table 1, the Spearman heat map, sigma(t) per shape).
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/rwmi/oscillator_runs.hpp"

namespace rwmi {

namespace {

struct OscillatorArguments {
  OscillatorStudyPlan plan;
  std::string shapes = "sphere,A,B,C,D";
  int realizations = 0;  // 0: the tier's default (quick 1, full 3)
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

int run_oscillator_study(OscillatorArguments& args) {
  OscillatorStudyPlan& plan = args.plan;
  plan.shapes = split_list(args.shapes);
  if (plan.shapes.empty())
    throw InputError("--shapes", "\"" + args.shapes + "\"",
                     "sphere, A, B, C or D (comma-separated)");
  for (const std::string& s : plan.shapes) oscillator_shape_file(s);  // names checked first
  plan.realizations = args.realizations > 0 ? args.realizations : plan.quick ? 1 : 3;
  const std::vector<OscillatorRun> runs = run_oscillator_cases(plan);
  write_runs_table(runs, plan.out / "runs.csv");
  return kExitOk;
}

void register_oscillator(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<OscillatorArguments>();
  CLI::App* app = study.add_subcommand(
      "oscillator", "paper section 4: the oscillating particle bed, dispersion per shape");
  app->add_flag("--quick", args->plan.quick,
                "the reduced case (dx = 2 mm, 4 s, 1 realization): about 10 minutes on 2 cores");
  app->add_option("--shapes", args->shapes, "comma-separated shapes (sphere,A,B,C,D)");
  app->add_option("--realizations", args->realizations,
                  "realizations per shape, different placement and solute seeds (default: quick "
                  "1, full 3)")
      ->check(CLI::Range(1, 1000));
  app->add_option("--out", args->plan.out, "study folder (runs in DIR/runs/<shape>/r<k>)");
  app->add_option("--set", args->plan.overrides,
                  "override a value of every run's scene, key.path=value; repeatable")
      ->allow_extra_args(false);
  app->add_option("--threads", args->plan.threads, "OpenMP threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_flag("--quiet,-q", args->plan.quiet, "print nothing but errors");
  app->callback([args, &status]() {
    run_reporting_errors(status, [&] { return run_oscillator_study(*args); });
  });
}

}  // namespace

void register_study_command(CLI::App& app, CommandStatus& status) {
  CLI::App* study = app.add_subcommand("study", "studies built on many runs (paper section 4)");
  study->require_subcommand(1);
  register_oscillator(*study, status);
}

}  // namespace rwmi
