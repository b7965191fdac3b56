// rwmi study ...: the studies of the paper's cases.
//   rwmi study oscillator [--quick] [--shapes sphere,A,B,C,D] [--realizations N] [--out DIR]
// runs (or reuses) the oscillating-bed cases of paper §4 (oscillator_runs.hpp) and analyses
// them into DIR;
//   rwmi study analyse --shape NAME=DIR1,DIR2,... [--shape ...] --radius R --out DIR
// analyses finished oscillating-bed runs (paper §4; pipelines/study/oscillator_analysis.hpp):
// each DIR is one realization folder with profile_z.csv and dispersion.csv; writes table1.csv,
// table1.md, spearman.csv, spearman.png, sigma_<shape>.csv and sigma_<shape>.png into DIR.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "pipelines/rwmi/oscillator_runs.hpp"
#include "pipelines/study/csv_table.hpp"
#include "pipelines/study/dispersion_fit.hpp"
#include "pipelines/study/oscillator_analysis.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi {
namespace {

namespace fs = std::filesystem;

struct AnalyseArguments {
  std::vector<std::string> shapes;       // NAME=DIR1,DIR2,...
  std::vector<std::string> shape_files;  // NAME=PATH
  std::string shapes_dir, out;
  double radius = 0.0, feature_radius = 5.0, noise_factor = 1.5;
  bool no_charts = false;
};

std::pair<std::string, std::string> name_and_value(const std::string& item, const char* key,
                                                   const char* what) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
    throw InputError(key, item, std::string("NAME=") + what);
  return {item.substr(0, eq), item.substr(eq + 1)};
}

study::OscillatorAnalysisInput analysis_input(const AnalyseArguments& a) {
  std::map<std::string, fs::path> files;
  for (const auto& item : a.shape_files) {
    const auto [name, path] = name_and_value(item, "--shape-file", "PATH");
    files[name] = path;
  }
  const fs::path dir =
      a.shapes_dir.empty() ? study::default_particles_dir() : fs::path(a.shapes_dir);
  study::OscillatorAnalysisInput in;
  for (const auto& item : a.shapes) {
    const auto [name, folders] = name_and_value(item, "--shape", "DIR1,DIR2,...");
    study::ShapeRuns runs;
    runs.name = name;
    runs.shape_file = files.count(name) ? files[name] : dir / (name + ".json");
    for (const auto& folder : io::split_csv_line(folders))
      if (!folder.empty()) runs.realizations.push_back(folder);
    if (!fs::is_regular_file(runs.shape_file))
      throw InputError("shape file of " + name, runs.shape_file.string(),
                       "an existing metaball shape file (--shape-file NAME=PATH or --shapes-dir)");
    in.shapes.push_back(runs);
  }
  for (const auto& [name, path] : files) {
    bool used = false;
    for (const auto& s : in.shapes) used = used || s.name == name;
    if (!used)
      throw InputError("--shape-file", name + "=" + path.string(), "a NAME given by --shape");
  }
  in.radius = a.radius;
  in.feature_radius = a.feature_radius;
  in.out_dir = a.out;
  in.linear_range.noise_factor = a.noise_factor;
  in.charts = !a.no_charts;
  return in;
}

// Table 1 on stdout, as in table1.md but one line per shape.
void print_table(const study::OscillatorAnalysis& r, const std::string& out, bool charts) {
  std::printf("%-8s %8s %8s %8s %8s %9s %12s %10s %10s %8s  %s\n", "shape", "phi", "C_c", "D_ns",
              "CSF", "A_m", "D_alpha", "K", "U_slip", "solid", "fit range [s], slope change");
  for (const auto& row : r.table) {
    const auto& d = row.dispersion;
    std::printf(
        "%-8s %8.4f %8.4f %8.4f %8.4f %9.3f %12.5g %10.4g %10.4g %8.4f  %.4g-%.4g, %+.0f %%\n",
        row.shape.c_str(), row.features.sphericity, row.features.circularity, row.features.dns,
        row.features.csf, row.features.max_projected_area, d.D_alpha, d.K, d.slip.eq39, d.slip.phi,
        d.sigma[d.range.fit.first].time, d.sigma[d.range.fit.last].time,
        100.0 * d.range.slope_change);
  }
  for (const auto& row : r.table)
    if (study::curving(row.dispersion.range))
      std::fprintf(stderr,
                   "warning: %s: sigma^2 still curves over its fit range (slope %+.0f %% from the "
                   "first half to the second): Eq. 38's K is not yet a dispersion coefficient; "
                   "run longer\n",
                   row.shape.c_str(), 100.0 * row.dispersion.range.slope_change);
  std::printf("wrote %s/{table1.csv,table1.md,spearman.csv%s,sigma_<shape>.csv%s}\n", out.c_str(),
              charts ? ",spearman.png" : "", charts ? ",sigma_<shape>.png" : "");
}

int analyse(const AnalyseArguments& a) {
  if (!(a.noise_factor >= 1.0 && a.noise_factor <= 100.0))
    throw InputError("--noise-factor", format_number(a.noise_factor), "[1, 100]");
  print_table(study::analyse_oscillator(analysis_input(a)), a.out, !a.no_charts);
  return kExitOk;
}

// --- rwmi study oscillator ---------------------------------------------------------------

// "sphere,A,B,C,D": the default of --shapes.
std::string joined_shapes() {
  std::string text;
  for (const std::string& s : kOscillatorShapes) text += (text.empty() ? "" : ",") + s;
  return text;
}

struct OscillatorArguments {
  OscillatorStudyPlan plan;
  std::string shapes = joined_shapes();  // --shapes
  int realizations = 0;                  // 0: the tier's default (quick 1, full 3)
  bool no_charts = false;
};

// The runs of each shape, in the order of --shapes, as the analysis' input.
study::OscillatorAnalysisInput oscillator_input(const std::vector<OscillatorRun>& runs,
                                                const OscillatorArguments& a) {
  study::OscillatorAnalysisInput in;
  for (const std::string& name : a.plan.shapes) {
    study::ShapeRuns shape;
    shape.name = name;
    shape.shape_file = oscillator_shape_file(name);
    for (const OscillatorRun& r : runs)
      if (r.shape == name && r.failure.empty()) shape.realizations.push_back(r.dir);
    if (shape.realizations.empty()) {
      std::fprintf(stderr,
                   "rwmi study oscillator: no finished run of %s, left out of the analysis\n",
                   name.c_str());
      continue;
    }
    in.shapes.push_back(shape);
  }
  in.radius = runs.empty() ? 5e-3 : runs.front().equivalent_radius;
  in.out_dir = a.plan.out;
  in.charts = !a.no_charts;
  return in;
}

int run_oscillator_study(OscillatorArguments& a) {
  OscillatorStudyPlan& plan = a.plan;
  plan.shapes.clear();
  for (const std::string& name : io::split_csv_line(a.shapes))
    if (!name.empty()) plan.shapes.push_back(name);
  if (plan.shapes.empty())
    throw InputError("--shapes", "\"" + a.shapes + "\"", "sphere, A, B, C or D (comma-separated)");
  for (const std::string& s : plan.shapes) oscillator_shape_file(s);  // names checked first
  plan.realizations = a.realizations > 0 ? a.realizations : plan.quick ? 1 : 3;
  const std::vector<OscillatorRun> runs = run_oscillator_cases(plan);
  write_runs_table(runs, plan.out / "runs.csv");
  const study::OscillatorAnalysisInput input = oscillator_input(runs, a);
  if (!input.shapes.empty())
    print_table(study::analyse_oscillator(input), plan.out.string(), !a.no_charts);
  // A run that blew up is not a result: the study says so with exit 3 (runs.csv names it).
  for (const OscillatorRun& r : runs)
    if (!r.failure.empty()) return kExitNumerical;
  return kExitOk;
}

void register_oscillator(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<OscillatorArguments>();
  CLI::App* app = study.add_subcommand(
      "oscillator", "paper section 4: the oscillating particle bed, runs and analysis");
  app->add_flag("--quick", args->plan.quick,
                "the reduced case (dx = 2 mm, 5 s, 1 realization per shape)");
  app->add_option("--shapes", args->shapes, "comma-separated shapes (sphere,A,B,C,D)");
  app->add_option("--realizations", args->realizations,
                  "realizations per shape, with other placement and solute seeds (default: "
                  "quick 1, full 3)")
      ->check(CLI::Range(1, 1000));
  app->add_option("--out", args->plan.out,
                  "study folder: the runs in DIR/runs/<shape>/r<k>, the analysis in DIR");
  app->add_option("--set", args->plan.overrides,
                  "override a value of every run's scene, key.path=value; repeatable")
      ->allow_extra_args(false);
  app->add_option("--threads", args->plan.threads, "OpenMP threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_flag("--no-charts", args->no_charts, "skip the PNG figures of the analysis");
  app->add_flag("--quiet,-q", args->plan.quiet, "print the table and errors only");
  app->callback([args, &status]() {
    run_reporting_errors(status, [&] { return run_oscillator_study(*args); });
  });
}

void register_analyse(CLI::App& study, CommandStatus& status) {
  auto args = std::make_shared<AnalyseArguments>();
  CLI::App* cmd = study.add_subcommand(
      "analyse", "dispersion analysis of finished oscillating-bed runs (paper §4, Table 1)");
  cmd->add_option("--shape", args->shapes,
                  "NAME=DIR1,DIR2,...: a shape and its realization folders (profile_z.csv, "
                  "dispersion.csv); repeatable")
      ->required();
  cmd->add_option("--shape-file", args->shape_files,
                  "NAME=PATH: the shape file of NAME (default: SHAPES_DIR/NAME.json); repeatable");
  cmd->add_option("--shapes-dir", args->shapes_dir,
                  "folder of NAME.json (default: data/particles)");
  cmd->add_option("--radius", args->radius, "volume-equivalent radius R of the bodies [m]")
      ->required();
  cmd->add_option("--feature-radius", args->feature_radius,
                  "equivalent radius at which the shape features are computed (default 5, the "
                  "paper's 5 lattice units)");
  cmd->add_option("--noise-factor", args->noise_factor,
                  "linear-range rule: the fit range is the longest tail whose line fits within "
                  "this factor times the rms residual of the last 20 % (default 1.5)");
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_flag("--no-charts", args->no_charts, "skip the PNG figures");
  cmd->callback(
      [args, &status]() { run_reporting_errors(status, [&] { return analyse(*args); }); });
}

}  // namespace

void register_study_command(CLI::App& app, CommandStatus& status) {
  CLI::App* study = app.add_subcommand("study", "studies of the paper's cases");
  study->require_subcommand(1);
  register_oscillator(*study, status);
  register_analyse(*study, status);
  register_study_pareto(*study, status);
  register_study_stability(*study, status);
  register_study_stress(*study, status);
}

}  // namespace rwmi
