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
#include "solver/scene/body_output.hpp"
#include "solver/scene/particle_system.hpp"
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
  dem_ = make_dem_system(scene);
  if (dem_) {
    dem_->config().dt = scene.particles.dem_dt;
    dem_->compute_forces();
    dem_totals_.bodies = dem_->bodies().size();
  }
  inject_sources();
}

void Simulation::advance_particles() {
  Stopwatch clock;
  const long long n = scene_.particles.sub_steps;
  for (long long s = 0; s < n; ++s) {
    dem_->step();
    const dem::ContactStats& st = dem_->stats();
    dem_totals_.contacts += static_cast<double>(st.contacts);
    dem_totals_.approximate += st.approximate;
    dem_totals_.failed += st.failed;
    dem_totals_.max_overlap_ratio = std::max(dem_totals_.max_overlap_ratio, st.max_overlap_ratio);
  }
  dem_totals_.dem_steps += n;
  dem_wall_s_ += clock.seconds();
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
  if (dem_) advance_particles();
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
  if (dem_) check_bodies();
}

void Simulation::check_bodies() const {
  const dem::RigidBodies& b = dem_->bodies();
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!b.position[i].allFinite() || !b.velocity[i].allFinite())
      throw NumericalError(step_, "particle " + std::to_string(i),
                           "the position or velocity of a metaball particle is not finite",
                           "lower numerics.dem_dt or numerics.dem_safety, or the stiffness");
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
  if (particles) {
    const Particles& p = *particles;
    std::snprintf(line, sizeof line,
                  "particles (dem): %zu bodies, %lld DEM steps in %.3f s (%.1f steps/s, %.3g "
                  "contacts/s), approximate solves %zu, failed %zu, max overlap %.3f R_s\n",
                  p.bodies, p.dem_steps, dem_wall_s, dem_wall_s > 0 ? p.dem_steps / dem_wall_s : 0,
                  dem_wall_s > 0 ? p.contacts / dem_wall_s : 0, p.approximate, p.failed,
                  p.max_overlap_ratio);
    out += line;
    std::snprintf(line, sizeof line,
                  "particles at the end: kinetic energy %.4g J, max overlap %.3g R_s",
                  p.kinetic_energy_j, p.final_overlap_ratio);
    out += line;
    if (std::isfinite(p.packing_fraction)) {
      std::snprintf(line, sizeof line, ", bed height %.4g m, packing fraction %.3f", p.bed_height_m,
                    p.packing_fraction);
      out += line;
    }
    out += "\n";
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
  nlohmann::json out = {{"steps", steps},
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
  if (particles) {
    const Particles& p = *particles;
    out["dem_wall_time_s"] = dem_wall_s;
    out["particles"] = {
        {"bodies", p.bodies},
        {"dem_steps", p.dem_steps},
        {"dem_steps_per_s", dem_wall_s > 0 ? p.dem_steps / dem_wall_s : 0.0},
        {"contacts_per_s", dem_wall_s > 0 ? p.contacts / dem_wall_s : 0.0},
        {"approximate_solves", p.approximate},
        {"failed_solves", p.failed},
        {"max_overlap_ratio", p.max_overlap_ratio},
        {"final_overlap_ratio", p.final_overlap_ratio},
        {"kinetic_energy_J", p.kinetic_energy_j},
        {"bed_height_m", p.bed_height_m},
        {"packing_fraction", std::isfinite(p.packing_fraction) ? nlohmann::json(p.packing_fraction)
                                                               : nlohmann::json(nullptr)}};
  }
  return out;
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
  // Metaball particles: surface meshes once per shape, for the .vtp series and the snapshots.
  std::vector<ShapeMesh> meshes;
  const bool draw_bodies = scene.output.render && scene.output.render_settings.particles;
  if (sim.dem() && ((scene.output.bodies_enabled && scene.output.body_surfaces) || draw_bodies))
    meshes = shape_meshes(scene, scene.output.surface_cells);
  std::unique_ptr<BodyOutput> body_output;
  if (sim.dem() && scene.output.bodies_enabled)
    body_output = std::make_unique<BodyOutput>(dir, output.step_digits(),
                                               scene.output.body_surfaces ? &meshes : nullptr);
  auto write_output = [&]() {
    Stopwatch clock;
    sim.check_state();
    const auto& c = plan.bin_concentration ? concentration() : kNoField;
    output.write(sim.step(), sim.time(), sim.particles(), c, sim.fluid_fields());
    if (body_output) body_output->write(sim.step(), sim.time(), *sim.dem());
    ++summary.outputs;
    summary.output_wall_s += clock.seconds();
  };

  // In-situ snapshots (vis/): the solver's arrays are wrapped, not copied, nor read back.
  std::unique_ptr<vis::SnapshotRenderer> snapshots;
  if (scene.output.render)
    snapshots = std::make_unique<vis::SnapshotRenderer>(
        scene.output.render_settings, vis::GridGeometry{sim.grid().n, sim.grid().lo, sim.grid().dx},
        dir.string());
  if (snapshots && sim.dem() && draw_bodies) {
    std::vector<int> shape_ids;
    for (const ShapeMesh& m : meshes)
      shape_ids.push_back(snapshots->add_shape(m.vertices, m.triangles));
    for (std::size_t i = 0; i < sim.dem()->bodies().size(); ++i)
      snapshots->add_body(shape_ids[sim.dem()->bodies().shape[i]]);
  }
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
    if (sim.dem() && draw_bodies)
      for (std::size_t i = 0; i < sim.dem()->bodies().size(); ++i) {
        const Pose pose = sim.dem()->shape_frame_pose(i);
        frame.body_poses.push_back({pose.position, pose.orientation});
      }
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
    const double others_before = sim.fluid_wall_s() + sim.dem_wall_s();
    sim.advance();
    summary.walk_wall_s +=
        clock.seconds() - (sim.fluid_wall_s() + sim.dem_wall_s() - others_before);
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
  summary.dem_wall_s = sim.dem_wall_s();
  if (sim.dem()) {
    RunSummary::Particles particles = sim.dem_totals();
    particles.kinetic_energy_j = dem::total_kinetic_energy(sim.dem()->bodies());
    particles.final_overlap_ratio = sim.dem()->stats().max_overlap_ratio;
    const BedReport bed = bed_packing(*sim.dem(), scene);
    particles.packing_fraction = bed.packing_fraction;
    particles.bed_height_m = bed.bed_height;
    summary.particles = particles;
  }

  summary.steps = scene.numerics.steps;
  summary.simulated_time_s = sim.time();
  summary.ledger = sim.ledger();
  summary.wall_s = total.seconds();
  io::write_text_atomically(dir / "summary.json", summary.to_json().dump(2) + "\n");
  if (options.log) std::fprintf(options.log, "%s", summary.text().c_str());
  return summary;
}

}  // namespace rwmi::scene
