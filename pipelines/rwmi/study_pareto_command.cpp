// rwmi study pareto [--quick] [--cases a,b,...] [--out DIR] [--threads N]: run time against
// error for every validated case (issue 15; pipelines/pareto). Each setting of each case runs
// in a child process, `rwmi study pareto-one` (hidden), whose wall time and peak memory are
// measured; the study writes DIR/pareto.csv, DIR/pareto_<case>.png and DIR/accuracy.md.
// A setting that blows up, crashes or runs past --time-limit is recorded in pareto.csv with
// its status (unstable, failed, timeout) and the study goes on; the exit code is 0 whenever
// the files were written (stderr says how many settings did not finish), 2 for bad input.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_files.hpp"
#include "pipelines/pareto/pareto_runner.hpp"
#include "pipelines/rwmi/commands.hpp"

namespace rwmi {
namespace {

struct ParetoArguments {
  bool quick = false, tiny = false, no_charts = false;
  std::string sweep;  // --sweep; empty: --quick / --tiny / full
  std::string cases;  // --cases a,b
  std::string out = "study_pareto";
  int threads = 2;
  double time_limit = 0.0;  // 0: the sweep's default
};

pareto::Sweep chosen_sweep(const ParetoArguments& a) {
  if (a.quick && a.tiny) throw InputError("--quick", "with --tiny", "one of --quick, --tiny");
  const pareto::Sweep flag = a.tiny    ? pareto::Sweep::kTiny
                             : a.quick ? pareto::Sweep::kQuick
                                       : pareto::Sweep::kFull;
  if (a.sweep.empty()) return flag;
  const pareto::Sweep named = pareto::parse_sweep("--sweep", a.sweep);
  if ((a.quick || a.tiny) && named != flag)
    throw InputError("--sweep", a.sweep, pareto::to_string(flag) + " (as --quick/--tiny say)");
  return named;
}

void print_progress(const pareto::Case& c, const pareto::Sample& s, std::size_t index,
                    std::size_t settings) {
  std::fprintf(stderr, "[%zu/%zu] %s %s: %.3g s, ", index + 1, settings, c.name.c_str(),
               s.setting.c_str(), s.wall_time_s);
  if (s.status == pareto::RunStatus::kOk)
    std::fprintf(stderr, "error %.3g %%, %.0f MiB\n", 100 * s.error, s.peak_rss_mib);
  else
    std::fprintf(stderr, "%s (%s)\n", pareto::to_string(s.status).c_str(),
                 s.detail.substr(0, 160).c_str());
}

std::string command_line(const ParetoArguments& a, pareto::Sweep sweep) {
  std::string text = "rwmi study pareto --sweep " + pareto::to_string(sweep);
  if (!a.cases.empty()) text += " --cases " + a.cases;
  return text + " --threads " + std::to_string(a.threads);
}

int run_pareto_study(const ParetoArguments& a) {
  const pareto::Sweep sweep = chosen_sweep(a);
  const std::vector<pareto::Case> cases = pareto::select_cases(pareto::all_cases(), a.cases);
  pareto::StudyOptions options;
  options.sweep = sweep;
  options.threads = a.threads;
  options.time_limit_s = a.time_limit > 0 ? a.time_limit : pareto::default_time_limit(sweep);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<pareto::Sample> samples = pareto::run_study(cases, options, print_progress);
  pareto::StudyDescription how;
  how.command = command_line(a, sweep);
  how.sweep = pareto::to_string(sweep);
  how.threads = a.threads;
  how.total_wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  pareto::write_study_files(a.out, cases, samples, how, !a.no_charts);
  std::size_t unfinished = 0;
  for (const pareto::Sample& s : samples) unfinished += s.status != pareto::RunStatus::kOk;
  if (unfinished > 0)
    std::fprintf(stderr,
                 "rwmi study pareto: %zu of %zu settings did not finish (status unstable, failed "
                 "or timeout in pareto.csv)\n",
                 unfinished, samples.size());
  std::printf("wrote %s/{pareto.csv,accuracy.md%s} (%zu settings, %.0f s)\n", a.out.c_str(),
              a.no_charts ? "" : ",pareto_<case>.png", samples.size(), how.total_wall_time_s);
  return kExitOk;
}

struct OneSettingArguments {
  std::string case_name, sweep = "quick";
  std::size_t index = 0;
  int threads = 2;
};

int run_one_setting(const OneSettingArguments& a) {
  const pareto::Sweep sweep = pareto::parse_sweep("--sweep", a.sweep);
  const std::vector<pareto::Case> cases = pareto::select_cases(pareto::all_cases(), a.case_name);
  if (cases.size() != 1) throw InputError("--case", a.case_name, "one case name");
  return pareto::run_setting_here(cases.front(), sweep, a.index, a.threads);
}

void register_pareto_one(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<OneSettingArguments>();
  CLI::App* cmd = study.add_subcommand(
      "pareto-one", "(internal) one setting of rwmi study pareto, timed, one result line");
  cmd->group("");  // hidden: the study's child process
  cmd->add_option("--case", args->case_name, "case name")->required();
  cmd->add_option("--sweep", args->sweep, "tiny, quick or full");
  cmd->add_option("--index", args->index, "setting index in the sweep")->required();
  cmd->add_option("--threads", args->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  cmd->callback(
      [args, &status]() { run_reporting_errors(status, [&] { return run_one_setting(*args); }); });
}

}  // namespace

void register_study_pareto(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<ParetoArguments>();
  CLI::App* cmd = study.add_subcommand(
      "pareto", "run time against error of every validated case (pareto.csv, accuracy.md)");
  cmd->add_flag("--quick", args->quick, "the quick sweep (minutes) instead of the full one");
  cmd->add_flag("--tiny", args->tiny, "the CI sweep (seconds)")->group("");
  cmd->add_option("--sweep", args->sweep, "tiny, quick or full (default full; --quick: quick)");
  cmd->add_option("--cases", args->cases, "comma-separated case names (default: all)");
  cmd->add_option("--out", args->out, "output folder (default study_pareto)");
  cmd->add_option("--threads", args->threads, "OpenMP threads of each setting (default 2)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--time-limit", args->time_limit,
                  "seconds one setting may run before it is killed (default: tiny 120, quick "
                  "300, full 3600)")
      ->check(CLI::Range(0.1, 1e6));
  cmd->add_flag("--no-charts", args->no_charts, "skip the PNG charts");
  cmd->callback(
      [args, &status]() { run_reporting_errors(status, [&] { return run_pareto_study(*args); }); });
  register_pareto_one(study, status);
}

}  // namespace rwmi
