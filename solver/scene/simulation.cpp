#include "solver/scene/simulation.hpp"

#include <cmath>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/progress.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/fluid_solute.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/rwm/concentration.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "solver/scene/scene_output.hpp"
#include "vis/movie.hpp"
#include "vis/snapshot.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

VelocitySampler make_sampler(const Scene& scene) {
  const FluidConfig& f = scene.fluid;
  const DomainConfig& d = scene.domain;
  switch (f.model) {
    case FlowModel::kZero:
      return ZeroFlow{};
    case FlowModel::kConstant:
      return ConstantFlow{f.velocity};
    case FlowModel::kPoiseuille:
      return PlanePoiseuille{f.wall_axis, f.flow_axis, d.min[f.wall_axis], d.max[f.wall_axis],
                             f.max_velocity};
    case FlowModel::kShear:
      return UniformShear{f.wall_axis, f.flow_axis, f.shear_rate,
                          0.5 * (d.min[f.wall_axis] + d.max[f.wall_axis])};
    case FlowModel::kLbm:  // replaced by the lattice sampler once the solver exists
      return ZeroFlow{};
  }
  return ZeroFlow{};
}

Simulation::Simulation(const Scene& scene)
    : scene_(scene),
      domain_(scene.domain.solute_domain()),
      grid_(node_grid_for(domain_, scene.domain.dx)),
      sampler_(make_sampler(scene)) {
  walk_.diffusion = scene.solute.diffusion;
  walk_.dt = scene.numerics.dt;
  walk_.seed = scene.solute.seed;
  if (scene.fluid.model == FlowModel::kLbm) {
    fluid_ = lbm::LbmSolver::create(scene.fluid.lbm);
    if (scene.solute.enabled) sampler_ = coupling::lbm_velocity_sampler(*fluid_, grid_);
  }
  inject_sources();
}

FluidFields Simulation::fluid_fields() {
  if (!fluid_) return {};
  return {&fluid_->density_si(), &fluid_->velocity_si()};
}

void Simulation::inject_sources() {
  const SoluteConfig& s = scene_.solute;
  if (!s.enabled) return;
  particles_.reserve(static_cast<std::size_t>(s.particle_count()));
  std::uint64_t next_id = 0;
  for (const SourceConfig& source : s.sources) {
    const auto count = static_cast<std::uint64_t>(source.count);
    std::uint64_t added = 0;
    switch (source.kind) {
      case SourceKind::kPoint:
        added = add_point_source(particles_, source.position, count, next_id);
        break;
      case SourceKind::kBox:
      case SourceKind::kBand:
        added = add_uniform_box(particles_, source.min, source.max, count, next_id, s.seed);
        break;
      case SourceKind::kSphere:
        added =
            add_uniform_sphere(particles_, source.position, source.radius, count, next_id, s.seed);
        break;
      case SourceKind::kFile:
        for (const Vec3& p : source.positions) particles_.push_back(p, next_id + added++);
        break;
    }
    ledger_.record_injected(added);
    next_id += added;
  }
  ledger_.set_present(particles_.size());
}

void Simulation::advance() {
  if (fluid_) {
    Stopwatch clock;
    fluid_->step();  // NumericalError (exit 3) from the guard
    // The velocity of the new step, computed once (cached by the solver) and only when needed.
    if (scene_.solute.enabled) sampler_ = coupling::lbm_velocity_sampler(*fluid_, grid_);
    fluid_wall_s_ += clock.seconds();
  }
  if (scene_.solute.enabled)
    random_walk_step(particles_, sampler_, domain_, walk_, static_cast<std::uint64_t>(step_),
                     ledger_);
  ++step_;
}

const std::vector<double>& Simulation::bin_concentration() {
  rwmi::bin_concentration(particles_, scene_.solute.mass_per_particle, grid_, scene_.solute.binning,
                          concentration_);
  return concentration_;
}

void Simulation::check_state() const {
  if (!ledger_.balanced() || ledger_.present != particles_.size())
    throw NumericalError(step_, "solute ledger",
                         "solute count not conserved: " + ledger_.summary() + ", " +
                             std::to_string(particles_.size()) + " particles stored",
                         "this is a bug in rwmi; please report it with the scene file");
  const auto n = static_cast<index_t>(particles_.size());
  const index_t bad = parallel_sum<index_t>(n, [&](index_t i) {
    return std::isfinite(particles_.x[i] + particles_.y[i] + particles_.z[i]) ? 0 : 1;
  });
  if (bad > 0) {
    index_t first = 0;
    while (std::isfinite(particles_.x[first] + particles_.y[first] + particles_.z[first])) ++first;
    throw NumericalError(step_, "solute particle id " + std::to_string(particles_.id[first]),
                         std::to_string(bad) + " solute particle position(s) are not finite",
                         "check the flow velocity and numerics.dt");
  }
}

std::string RunSummary::text() const {
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line,
                "summary: %lld steps, t = %s s, wall time %.3f s (walk %.3f s, output %.3f s), "
                "%.1f steps/s, %.2f M particle-steps/s on %d thread(s), %lld output steps\n",
                steps, format_number(simulated_time_s).c_str(), wall_s, walk_wall_s, output_wall_s,
                steps_per_s(), particle_steps_per_s() / 1e6, threads, outputs);
  out += line;
  if (fluid_wall_s > 0) {
    std::snprintf(line, sizeof line, "fluid (lbm): %.3f s, %.1f steps/s\n", fluid_wall_s,
                  steps / fluid_wall_s);
    out += line;
  }
  if (frames > 0) {
    std::snprintf(line, sizeof line,
                  "render: %lld snapshot(s) in %.3f s (%.0f ms per frame incl. movie), %.1f%% of "
                  "the run time%s%s\n",
                  frames, render_wall_s, 1e3 * render_wall_s / frames, render_share() * 100,
                  movie.empty() ? "" : ", movie ", movie.c_str());
    out += line;
  }
  out += "solute ledger: " + ledger.summary() + "\n";
  return out;
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json left = nlohmann::json::object();
  for (int f = 0; f < 6; ++f) left[face_name(f)] = ledger.left[f];
  return {{"steps", steps},
          {"simulated_time_s", simulated_time_s},
          {"wall_time_s", wall_s},
          {"walk_wall_time_s", walk_wall_s},
          {"output_wall_time_s", output_wall_s},
          {"fluid_wall_time_s", fluid_wall_s},
          {"render_wall_time_s", render_wall_s},
          {"render_share", render_share()},
          {"snapshots", frames},
          {"movie", movie},
          {"particle_steps", particle_steps},
          {"particle_steps_per_s", particle_steps_per_s()},
          {"steps_per_s", steps_per_s()},
          {"threads", threads},
          {"output_steps", outputs},
          {"ledger",
           {{"injected", ledger.injected},
            {"present", ledger.present},
            {"left", left},
            {"removed", ledger.removed},
            {"balanced", ledger.balanced()}}}};
}

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  Stopwatch total;
  const int threads = options.threads ? *options.threads : scene.numerics.threads;
  set_thread_count(threads);
  const ModulePlan plan = make_plan(scene);
  const fs::path dir = options.out_dir ? *options.out_dir : scene.output.dir;
  if (options.log) std::fprintf(options.log, "%s", describe_plan(scene, plan).c_str());

  Simulation sim(scene);
  SceneOutput output(scene, dir, sim.grid(), sim.sampler());
  io::write_text_atomically(dir / "scene.json", scene.source.dump(2) + "\n");
  RunSummary summary;
  summary.threads = thread_count();

  static const std::vector<double> kNoField;
  const std::vector<double>* binned = nullptr;  // concentration binned at the current step
  long long binned_step = -1;
  auto concentration = [&]() -> const std::vector<double>& {
    if (!plan.bin_concentration && !scene.solute.enabled) return kNoField;
    if (binned_step != sim.step()) binned = &sim.bin_concentration();
    binned_step = sim.step();
    return *binned;
  };
  auto write_output = [&]() {
    Stopwatch clock;
    sim.check_state();
    const auto& c = plan.bin_concentration ? concentration() : kNoField;
    output.write(sim.step(), sim.time(), sim.particles(), c, sim.fluid_fields());
    ++summary.outputs;
    summary.output_wall_s += clock.seconds();
  };

  // In-situ snapshots (vis/): the solver's arrays are wrapped, not copied, nor read back.
  std::unique_ptr<vis::SnapshotRenderer> snapshots;
  if (scene.output.render)
    snapshots = std::make_unique<vis::SnapshotRenderer>(
        scene.output.render_settings, vis::GridGeometry{sim.grid().n, sim.grid().lo, sim.grid().dx},
        dir.string());
  auto render = [&]() {
    if (!snapshots || !snapshots->due(static_cast<long>(sim.step()))) return;
    Stopwatch clock;
    vis::Frame frame;
    frame.step = static_cast<long>(sim.step());
    frame.time = sim.time();
    if (scene.solute.enabled) frame.concentration = vis::FieldView(concentration());
    const FluidFields fluid = sim.fluid_fields();
    if (fluid.velocity)
      frame.velocity = {vis::FieldView((*fluid.velocity)[0]), vis::FieldView((*fluid.velocity)[1]),
                        vis::FieldView((*fluid.velocity)[2])};
    const SoluteParticles& p = sim.particles();
    frame.solute = {p.x.data(), p.y.data(), p.z.data(), p.size()};
    snapshots->write(frame);
    ++summary.frames;
    summary.render_wall_s += clock.seconds();
  };

  write_output();
  render();
  ProgressReporter progress(scene.numerics.steps, scene.numerics.dt,
                            options.log ? options.log : stderr, options.progress_interval_s);
  for (long long step = 1; step <= scene.numerics.steps; ++step) {
    Stopwatch clock;
    summary.particle_steps += static_cast<double>(sim.particles().size());
    const double fluid_before = sim.fluid_wall_s();
    sim.advance();
    summary.walk_wall_s += clock.seconds() - (sim.fluid_wall_s() - fluid_before);
    if (plan.schedule.writes_at(step)) write_output();
    render();
    if (options.log) progress.update(step);
  }
  if (options.log) progress.finish();
  if (snapshots && summary.frames > 0 && scene.output.render_settings.movie) {
    Stopwatch clock;
    summary.movie = vis::encode_movie(dir.string(), scene.output.render_settings.fps).path;
    summary.render_wall_s += clock.seconds();
  }
  summary.fluid_wall_s = sim.fluid_wall_s();

  summary.steps = scene.numerics.steps;
  summary.simulated_time_s = sim.time();
  summary.ledger = sim.ledger();
  summary.wall_s = total.seconds();
  io::write_text_atomically(dir / "summary.json", summary.to_json().dump(2) + "\n");
  if (options.log) std::fprintf(options.log, "%s", summary.text().c_str());
  return summary;
}

}  // namespace rwmi::scene
