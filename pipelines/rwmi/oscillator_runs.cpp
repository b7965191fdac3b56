#include "pipelines/rwmi/oscillator_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipelines/rwmi/oscillator_scenes.hpp"
#include "pipelines/rwmi/scene_run.hpp"
#include "pipelines/study/realization_files.hpp"
#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/scene/dispersion_files.hpp"
#include "solver/scene/scene_parser.hpp"

namespace rwmi {

namespace fs = std::filesystem;

namespace {

// The scene of one realization: the embedded scene with this shape, placement and solute
// seeds = the realization, the output folder, realization 1 alone rendering snapshots; then
// the user's --set overrides.
scene::Scene realization_scene(const OscillatorStudyPlan& plan, const std::string& shape,
                               int realization, const fs::path& dir) {
  std::vector<std::string> sets = {
      "particles.shapes.0.file=" + oscillator_shape_file(shape).string(),
      "particles.fill.0.seed=" + std::to_string(realization),
      "solute.seed=" + std::to_string(realization), "output.dir=" + fs::absolute(dir).string()};
  if (realization > 1) sets.push_back("output.render=false");
  sets.insert(sets.end(), plan.overrides.begin(), plan.overrides.end());
  const std::string origin = std::string("(oscillator scene") + (plan.quick ? ", quick" : "") +
                             ", " + shape + " r" + std::to_string(realization) + ")";
  return scene::load_scene_text(oscillator_scene_text(plan.quick), origin, sets,
                                oscillator_scene_dir());
}

// A run counts as finished when its summary exists and it ran exactly this scene.
bool finished_run(const scene::Scene& scene, const fs::path& dir) {
  for (const fs::path& file :
       {dir / "summary.json", dir / scene::kDispersionFile, dir / "scene.json"})
    if (!fs::exists(file)) return false;
  return read_input_file(dir / "scene.json", "scene.json of " + dir.string()) ==
         scene.source.dump(2) + "\n";
}

void run_one(const scene::Scene& scene, const OscillatorStudyPlan& plan) {
  scene::RunOptions options;
  if (plan.threads >= 0) options.threads = plan.threads;
  if (plan.quiet) options.log = nullptr;
  run_with_vis_observers(scene, options, prepare_run(scene, options));
}

// Peak-to-peak of the bed's displacement (the trapezoidal integral of <u_p>) over the last
// period of the run.
double last_period_stroke(const study::DispersionSeries& s, double period) {
  if (s.time.size() < 2) return 0.0;
  std::vector<double> x(s.time.size(), 0.0);
  for (std::size_t i = 1; i < x.size(); ++i)
    x[i] = x[i - 1] + 0.5 * (s.u_particle[i] + s.u_particle[i - 1]) * (s.time[i] - s.time[i - 1]);
  const double start = s.time.back() - period;
  double lo = x.back(), hi = x.back();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (s.time[i] >= start - 1e-12) {
      lo = std::min(lo, x[i]);
      hi = std::max(hi, x[i]);
    }
  return hi - lo;
}

void measure_run(const scene::Scene& scene, OscillatorRun& run) {
  const fs::path summary_file = run.dir / "summary.json";
  const nlohmann::json summary = parse_json_strict(
      read_input_file(summary_file, summary_file.string()), summary_file.string());
  run.wall_s = summary.value("wall_time_s", 0.0);
  run.steps = summary.value("steps", 0LL);
  run.ledger_balanced = summary["ledger"].value("balanced", false);
  if (summary.contains("bodies"))
    run.max_overlap_ratio = summary["bodies"].value("max_overlap_ratio", 0.0);
  const study::DispersionSeries s = study::read_dispersion(run.dir);
  for (double u : s.u_particle) run.peak_body_speed = std::max(run.peak_body_speed, std::abs(u));
  const double period = scene.bodies.forces.oscillation.period;
  run.stroke = last_period_stroke(s, period > 0 ? period : s.time.empty() ? 0.0 : s.time.back());
  const double radius = scene.bodies.shapes.at(0).equivalent_radius;
  run.equivalent_radius = radius;
  run.particle_reynolds = run.peak_body_speed * 2.0 * radius / scene.fluid.lbm.viscosity;
  run.lattice_velocity = run.peak_body_speed * scene.numerics.dt / scene.domain.dx;
  const Vec3 size = scene.domain.max - scene.domain.min;
  const double phi = s.solid_fraction.empty() ? 0.0 : s.solid_fraction.front();
  const double fluid_mass = scene.fluid.density * size.x() * size.y() * size.z() * (1.0 - phi);
  for (double dm : s.fluid_mass_change)
    run.max_fluid_mass_change = std::max(run.max_fluid_mass_change, std::abs(dm) / fluid_mass);
}

}  // namespace

fs::path oscillator_shape_file(const std::string& shape) {
  if (std::find(kOscillatorShapes.begin(), kOscillatorShapes.end(), shape) ==
      kOscillatorShapes.end())
    throw InputError("--shapes", "\"" + shape + "\"", "sphere, A, B, C or D (comma-separated)");
  return fs::path(oscillator_scene_dir()) / ".." / ".." / "data" / "particles" / (shape + ".json");
}

std::vector<OscillatorRun> run_oscillator_cases(const OscillatorStudyPlan& plan) {
  std::vector<OscillatorRun> runs;
  for (const std::string& shape : plan.shapes)
    for (int r = 1; r <= plan.realizations; ++r) {
      OscillatorRun run;
      run.shape = shape;
      run.realization = r;
      run.shape_file = oscillator_shape_file(shape);
      run.dir = plan.out / "runs" / shape / ("r" + std::to_string(r));
      const scene::Scene scene = realization_scene(plan, shape, r, run.dir);
      run.reused = finished_run(scene, run.dir);
      if (!plan.quiet)
        std::fprintf(stderr, "rwmi study oscillator: %s realization %d: %s\n", shape.c_str(), r,
                     run.reused ? "finished run reused" : "running");
      try {
        if (!run.reused) run_one(scene, plan);
        measure_run(scene, run);
      } catch (const NumericalError& e) {
        run.failure = e.what();
        std::fprintf(stderr, "rwmi study oscillator: %s realization %d stopped: %s\n",
                     shape.c_str(), r, e.what());
      }
      runs.push_back(run);
    }
  return runs;
}

void write_runs_table(const std::vector<OscillatorRun>& runs, const fs::path& file) {
  std::string text =
      "shape,realization,steps,wall_time_s,ms_per_step,peak_body_speed,stroke,particle_re,"
      "lattice_velocity,max_fluid_mass_change,ledger_balanced,max_overlap_ratio,reused,status,"
      "dir\n";
  for (const OscillatorRun& r : runs) {
    char row[512];
    std::snprintf(row, sizeof row, "%s,%d,%lld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3g,%d,%.4g,%d,",
                  r.shape.c_str(), r.realization, r.steps, r.wall_s,
                  r.steps > 0 ? 1e3 * r.wall_s / static_cast<double>(r.steps) : 0.0,
                  r.peak_body_speed, r.stroke, r.particle_reynolds, r.lattice_velocity,
                  r.max_fluid_mass_change, r.ledger_balanced ? 1 : 0, r.max_overlap_ratio,
                  r.reused ? 1 : 0);
    // The error text without commas, so that the row keeps its columns.
    std::string status = r.failure.empty() ? "ok" : "failed: " + r.failure;
    std::replace(status.begin(), status.end(), ',', ';');
    text += row + status + "," + r.dir.string() + "\n";
  }
  io::write_text_atomically(file, text);
}

}  // namespace rwmi
