// rwmi study stress [--quick] [--parts dem,walk] [--out DIR]: the stability stress tests of
// issue 15 (pipelines/stress): the DEM step against its critical step (binary collisions and a
// resting pack, sphere and stone D) and the random-walk step against the gap between two
// bodies (ledger, reflections and returns to start, uniformity). Each part writes its CSV,
// PNG and markdown table into DIR and prints its findings; exit 3 when a physics check fails.
#include <cstdio>
#include <memory>
#include <string>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/stress/dem_stress.hpp"
#include "pipelines/stress/walk_stress.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi {
namespace {

struct StressArguments {
  bool quick = false;
  std::string parts = "dem,walk";
  std::string out = "out/study_stress";
};

int print_report(const char* part, const stress::StressReport& r) {
  std::printf("%s\n", r.markdown.c_str());
  for (const auto& f : r.files) std::printf("wrote %s\n", f.string().c_str());
  std::printf("%s: %s\n", part, r.passed ? "all checks held" : "a check FAILED");
  return r.passed ? kExitOk : kExitNumerical;
}

int run_stress(const StressArguments& a) {
  bool dem = false, walk = false;
  for (const std::string& p : io::split_csv_line(a.parts)) {
    if (p == "dem")
      dem = true;
    else if (p == "walk")
      walk = true;
    else if (!p.empty())
      throw InputError("--parts", p, "dem or walk (comma-separated)");
  }
  if (!dem && !walk) throw InputError("--parts", "\"" + a.parts + "\"", "dem and/or walk");
  const stress::Sweep sweep = a.quick ? stress::Sweep::kQuick : stress::Sweep::kFull;
  int code = kExitOk;
  if (dem && print_report("dem", stress::run_dem_stress(sweep, a.out)) != kExitOk)
    code = kExitNumerical;
  if (walk && print_report("walk", stress::run_walk_stress(sweep, a.out)) != kExitOk)
    code = kExitNumerical;
  return code;
}

}  // namespace

void register_study_stress(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<StressArguments>();
  CLI::App* app = study.add_subcommand(
      "stress", "stability stress: DEM step vs critical step, random-walk step vs body gap");
  app->add_flag("--quick", args->quick, "the reduced sweep (1-2 minutes)");
  app->add_option("--parts", args->parts, "comma-separated parts: dem, walk (default both)");
  app->add_option("--out", args->out, "output folder (default out/study_stress)");
  app->callback(
      [args, &status]() { run_reporting_errors(status, [&] { return run_stress(*args); }); });
}

}  // namespace rwmi
