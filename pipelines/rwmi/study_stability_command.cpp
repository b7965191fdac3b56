// rwmi study stability [--quick] [--parts coupled,...] [--out DIR]: numerical stability stress
// tests (issue 15, "Stability stress"), one part per method. Each part writes its files into
// DIR (default "stability"):
//   coupled  the largest stable lattice velocity of a sphere driven through fluid at rest, per
//            tau, collision operator and bounce-back rule (pipelines/stability/coupled_map.hpp):
//            stability_coupled.csv, stability_coupled_<rule>.png, stability.md. The solver's
//            guard table (solver/coupling/coupled_stability.cpp) is this part's full output.
// A new part is one entry of stability_parts() below.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/stability/coupled_map.hpp"
#include "solver/common/log.hpp"
#include "solver/common/parallel.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi {
namespace {

namespace fs = std::filesystem;

struct StabilityArguments {
  bool quick = false;
  std::string parts = "coupled";
  std::string out = "stability";
  std::vector<double> taus;  // coupled: replaces the tier's tau list
  std::string from_csv;      // coupled: write the table and heat maps of this CSV, run nothing
  int threads = 0;
  bool no_charts = false;
};

std::string coupled_command_line(const StabilityArguments& a) {
  std::string line = "rwmi study stability --parts coupled";
  if (a.quick) line += " --quick";
  if (!a.taus.empty()) {
    line += " --taus ";
    for (std::size_t i = 0; i < a.taus.size(); ++i)
      line += (i ? "," : "") + format_number(a.taus[i]);
  }
  if (!a.from_csv.empty()) line += " (rendered with --from-csv from a run of it)";
  return line;
}

// Runs the map (or reads it from --from-csv), writing the CSV after every entry.
std::vector<stability::StabilityEntry> coupled_map(const StabilityArguments& a,
                                                   stability::CoupledMapOptions& options) {
  const fs::path csv = fs::path(a.out) / "stability_coupled.csv";
  if (!a.from_csv.empty()) {
    const auto map = stability::read_coupled_csv(a.from_csv, options.settings);
    stability::write_coupled_csv(csv, map, options.settings);
    return map;
  }
  for (double tau : a.taus)
    if (!(tau > 0.5 && tau <= 2.0))
      throw InputError("--taus", format_number(tau), "relaxation times in (0.5, 2]");
  if (!a.taus.empty()) options.taus = a.taus;
  std::vector<stability::StabilityEntry> done;
  const auto progress = [&](const stability::StabilityEntry& e) {
    done.push_back(e);
    stability::write_coupled_csv(csv, done, options.settings);
    std::printf("coupled: tau %-6g %-11s %-7s u_max %-8.4g (Re %.3g) %d runs %.0f s%s%s\n", e.c.tau,
                lbm::to_string(e.c.collision).c_str(), coupling::bounce_back_name(e.c.rule),
                e.max_stable_u,
                stability::particle_reynolds(e.max_stable_u, options.settings.radius, e.c.tau),
                e.runs, e.wall_s, e.note.empty() ? "" : "; ", e.note.c_str());
    std::fflush(stdout);
  };
  // Each of the map's lattices would repeat the LBM's advice on tau near 1/2: quiet meanwhile.
  const LogLevel level = log_level();
  set_log_level(LogLevel::kQuiet);
  try {
    stability::run_coupled_map(options, progress);
  } catch (...) {
    set_log_level(level);
    throw;
  }
  set_log_level(level);
  return done;
}

int run_coupled_part(const StabilityArguments& a) {
  stability::CoupledMapOptions options = stability::coupled_map_options(a.quick);
  const std::vector<stability::StabilityEntry> map = coupled_map(a, options);
  const fs::path dir = a.out;
  stability::write_coupled_table(dir / "stability.md", map, options.settings,
                                 coupled_command_line(a));
  if (!a.no_charts)
    for (const fs::path& png : stability::write_coupled_heatmaps(dir, map))
      std::printf("coupled: wrote %s\n", png.string().c_str());
  std::printf("coupled: wrote %s and %s\n", (dir / "stability_coupled.csv").string().c_str(),
              (dir / "stability.md").string().c_str());
  return kExitOk;
}

struct StabilityPart {
  const char* name;
  std::function<int(const StabilityArguments&)> run;
};

std::vector<StabilityPart> stability_parts() {
  return {{"coupled", run_coupled_part}};
}

int run_stability_study(const StabilityArguments& a) {
  const std::vector<StabilityPart> parts = stability_parts();
  std::string valid;
  for (const StabilityPart& p : parts) valid += (valid.empty() ? "" : ", ") + std::string(p.name);
  std::vector<const StabilityPart*> chosen;
  for (const std::string& name : io::split_csv_line(a.parts)) {
    const StabilityPart* found = nullptr;
    for (const StabilityPart& p : parts)
      if (name == p.name) found = &p;
    if (!found) throw InputError("--parts", name, "a comma-separated list of: " + valid);
    chosen.push_back(found);
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw InputError("--out", a.out, "a folder that can be created (" + ec.message() + ")");
  const ScopedThreadCount threads(a.threads);
  int code = kExitOk;
  for (const StabilityPart* p : chosen) code = std::max(code, p->run(a));
  return code;
}

}  // namespace

void register_study_stability(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<StabilityArguments>();
  CLI::App* app =
      study.add_subcommand("stability", "numerical stability stress tests (issue 15): coupled");
  app->add_flag("--quick", args->quick, "the reduced sweep (<= ~5 minutes on 2 threads)");
  app->add_option("--parts", args->parts, "comma-separated parts to run (default: coupled)");
  app->add_option("--out", args->out, "output folder (default: stability)");
  app->add_option("--taus", args->taus, "coupled: these relaxation times instead of the tier's")
      ->delimiter(',');
  app->add_option("--from-csv", args->from_csv,
                  "coupled: write the table and heat maps of this stability_coupled.csv (e.g. "
                  "--taus runs joined) instead of measuring");
  app->add_option("--threads", args->threads, "OpenMP threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_flag("--no-charts", args->no_charts, "skip the PNG heat maps");
  app->callback([args, &status]() {
    run_reporting_errors(status, [&] { return run_stability_study(*args); });
  });
}

}  // namespace rwmi
