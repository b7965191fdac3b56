#include "solver/scene/simulation.hpp"

#include <cmath>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/fluid_solute.hpp"
#include "solver/coupling/solid_fraction.hpp"
#include "solver/rwm/concentration.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/particle_system.hpp"

namespace rwmi::scene {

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

Simulation::Simulation(const Scene& scene, const Distribution* distribution)
    : scene_(scene),
      distribution_(distribution),
      domain_(scene.domain.solute_domain()),
      grid_(distribution ? block_grid(*distribution) : node_grid_for(domain_, scene.domain.dx)),
      sampler_(make_sampler(scene)) {
  walk_.diffusion = scene.solute.diffusion;
  walk_.dt = scene.numerics.solute_dt();
  walk_.seed = scene.solute.seed;
  if (distribution_)
    halo_ = std::make_unique<HaloExchange>(*distribution_->comm, distribution_->layout);
  if (scene.fluid.model == FlowModel::kLbm && distribution_) {
    fluid_ = lbm::LbmSolver::create(block_lattice(scene.fluid.lbm, *distribution_));
    set_up_halo_exchange();
    if (scene.solute.enabled) sampler_ = coupling::lbm_velocity_sampler(*fluid_, grid_);
  } else if (scene.fluid.model == FlowModel::kLbm) {
    fluid_ = lbm::LbmSolver::create(scene.fluid.lbm);
    if (scene.solute.enabled) sampler_ = coupling::lbm_velocity_sampler(*fluid_, grid_);
  }
  dem_ = make_dem_system(scene);
  if (dem_) {
    dem_->config().dt = scene.bodies.dem_dt;
    dem_->compute_forces();
    body_totals_.bodies = dem_->bodies().size();
    for (const BodyShapeConfig& s : scene_.bodies.shapes) body_shapes_.push_back(s.shape);
  }
  inject_sources();
  if (distribution_) keep_own_solutes(solutes_, ledger_, *distribution_);
  setup_solute_bodies();
  setup_fluid_bodies();
  add_stages();
}

// The lattice's halos (distributed runs): exchanged before every AA pair, overlapped with the
// even kernel's interior rows when the block is split along y or z alone. The time counted is
// what the fluid stage waits for: packing and posting, and the wait after the interior rows.
void Simulation::set_up_halo_exchange() {
  lbm::LbmSolver::PopulationExchange e;
  auto timed = [this](auto&& part) {
    const Stopwatch clock;
    part();
    distribution_stats_.halo_exchange_s += clock.seconds();
  };
  e.exchange = [this, timed](const SoaField& f) {
    timed([&] { halo_->exchange(f); });
    distribution_stats_.halo_bytes += static_cast<double>(halo_->bytes_sent());
    ++distribution_stats_.halo_exchanges;
  };
  e.every_step = distribution_->exchange_every_step();  // never overlapped (the solver's rule)
  if (halo_->overlappable() && scene_.numerics.overlap_halo) {
    e.start = [this, timed](const SoaField& f) { timed([&] { halo_->start(f); }); };
    e.progress = [this] { halo_->progress(); };
    e.finish = [this, timed](const SoaField& f) {
      timed([&] { halo_->finish(f); });
      distribution_stats_.halo_bytes += static_cast<double>(halo_->bytes_sent());
      ++distribution_stats_.halo_exchanges;
    };
  }
  e.halo_lo = distribution_->layout.halo_lo;
  e.halo_hi = distribution_->layout.halo_hi;
  fluid_->set_population_exchange(std::move(e));
}

// Solute and bodies: the solute-body interaction (paper §2.4.2). The walk keeps x_p for it;
// solute found inside a body before the first step is removed and counted.
void Simulation::setup_solute_bodies() {
  if (!scene_.solute.enabled || !dem_ || dem_->bodies().size() == 0) return;
  coupling::SoluteBodyParams params;
  params.diffusion = scene_.solute.diffusion;
  params.dt = scene_.numerics.solute_dt();
  params.seed = scene_.solute.seed;
  solute_bodies_ = std::make_unique<coupling::SoluteBodyInteraction>(body_shapes_, domain_, params);
  solutes_.track_previous(true);
  poses_before_ = body_poses();
  solute_body_stats_.removed_at_start =
      solute_bodies_->remove_inside(solutes_, poses_before_, ledger_);
}

// Bodies in the lattice-Boltzmann fluid (paper §2.4.3): the bodies are mapped onto the lattice
// before the first step; their hydrodynamic force acts from the first DEM step on.
void Simulation::setup_fluid_bodies() {
  if (!fluid_ || !dem_ || dem_->bodies().size() == 0) return;
  coupling::FluidParticleParams params;
  params.rule = scene_.bodies.bounce_back;
  params.origin = scene_.domain.min;
  if (distribution_) params.window = lattice_window(*distribution_);
  fluid_bodies_ = std::make_unique<coupling::FluidParticleCoupling>(body_shapes_, *fluid_, params);
  fluid_bodies_->update(body_kinematics());
  fluid_body_totals_.bounce_back = coupling::bounce_back_name(params.rule);
  // The initial mapping is where the fluid starts, not a change of it: only its link and solid
  // node counts are kept (over all ranks: each counts its own nodes).
  const coupling::MappingStats start = mapping_stats_over_ranks(fluid_bodies_->stats());
  fluid_body_totals_.links = start.links;
  fluid_body_totals_.solid_nodes = start.solid_nodes;
  fluid_body_totals_.fluid_mass_start = fluid_mass_over_ranks();
}

// The counts of an update summed over the ranks (in rank order): each rank counts the nodes and
// links of its own block. On one rank, the update's own.
coupling::MappingStats Simulation::mapping_stats_over_ranks(
    const coupling::MappingStats& mine) const {
  if (!distribution_) return mine;
  coupling::MappingStats s = mine;
  sum_counts_over_ranks(
      {&s.covered, &s.uncovered, &s.refill_bounce, &s.refill_equilibrium, &s.links, &s.solid_nodes},
      *distribution_->comm);
  double masses[] = {s.mass_covered, s.mass_refilled};
  distribution_->comm->sum(masses, 2);
  s.mass_covered = masses[0];
  s.mass_refilled = masses[1];
  return s;
}

// Each rank's own nodes, added exactly over the ranks: the same bits as one rank's mass.
double Simulation::fluid_mass_over_ranks() const {
  lbm::FluidMass m = fluid_bodies_->fluid_mass_parts();
  if (distribution_) {
    std::int64_t words[1 + ExactSum::kWords] = {m.nodes};
    m.deviation.write_words(words + 1);
    distribution_->comm->sum(words, 1 + ExactSum::kWords);
    m.nodes = words[0];
    m.deviation.read_words(words + 1);
  }
  return m.value();
}

coupling::BodyKinematics Simulation::body_kinematics() const {
  coupling::BodyKinematics k;
  if (!dem_) return k;
  const dem::RigidBodies& b = dem_->bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    k.pose.push_back(dem_->shape_frame_pose(i));
    k.shape.push_back(b.shape[i]);
    k.centre.push_back(b.position[i]);
    k.velocity.push_back(b.velocity[i]);
    k.angular_velocity.push_back(b.angular_velocity_world(i));
    k.moves.push_back(b.fixed[i] ? 0 : 1);
  }
  return k;
}

FluidBodyTotals Simulation::fluid_body_totals() const {
  FluidBodyTotals t = fluid_body_totals_;
  if (fluid_bodies_) t.fluid_mass_end = fluid_mass_over_ranks();
  return t;
}

coupling::BodyPoses Simulation::body_poses() const {
  coupling::BodyPoses poses;
  if (!dem_) return poses;
  const std::size_t n = dem_->bodies().size();
  poses.pose.resize(n);
  poses.shape.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    poses.pose[i] = dem_->shape_frame_pose(i);
    poses.shape[i] = dem_->bodies().shape[i];
  }
  return poses;
}

// The stages the scene needs, in the order of DESIGN.md; the others stay out of the table.
void Simulation::add_stages() {
  const ModulePlan plan = make_plan(scene_);
  if (plan.lbm) stage_.fluid = stages_.add("fluid");
  if (plan.fluid_particle_coupling) stage_.hydrodynamic = stages_.add("hydrodynamic force");
  if (plan.dem) stage_.dem = stages_.add("dem");
  if (plan.fluid_particle_coupling) stage_.moving_boundary = stages_.add("moving boundary");
  if (plan.rwm) stage_.solute = stages_.add("solute");
}

void Simulation::advance() {
  run_stage(stage_.fluid, &Simulation::step_fluid);
  run_stage(stage_.hydrodynamic, &Simulation::apply_hydrodynamic_forces);
  run_stage(stage_.dem, &Simulation::step_bodies);
  run_stage(stage_.moving_boundary, &Simulation::update_moving_boundaries);
  run_stage(stage_.solute, &Simulation::step_solute);
  ++step_;
}

void Simulation::run_stage(int stage, void (Simulation::*body)()) {
  if (stage < 0) return;
  StageClock clock(stages_, stage);
  (this->*body)();
}

void Simulation::step_fluid() {
  fluid_->step();  // NumericalError (exit 3) from the guard
  // The velocity the kernel wrote while colliding, i.e. that of the state at t: Eq. 2's explicit
  // step for the solute stage (the sampler only wraps the solver's arrays).
  if (!scene_.solute.enabled) return;
  sampler_ = coupling::lbm_velocity_sampler(*fluid_, grid_);
  if (scene_.numerics.solute_every > 1) keep_walk_velocity();  // every step of the interval
}

// With numerics.solute_every = k the walk steps from t_m to t_{m+k} on step m + k - 1 with the
// mean lattice velocity of the k steps of its interval, (u(t_m) + ... + u(t_{m+k-1})) / k, at the
// positions of t_m, and the body poses of t_m and t_{m+k}: the k steps of the walk at dt summed
// to first order in the particle displacement (Eq. 9 at dt_s = k dt). Not the field of t_m
// alone: the fluid state can carry an even/odd oscillation u(t_n) = U + (-1)^n a (on the paper
// 4 cases at tau = 0.5006 it grows until a is as large as U, most near the bodies), which the
// walk at dt sums out, while a walk sampling only every k-th field integrates it as a steady
// drift k a dt per walk step and presses the solute onto the bodies (docs/paper_4.md).
void Simulation::keep_walk_velocity() {
  const long long k = scene_.numerics.solute_every;
  const bool first = step_ % k == 0, last = (step_ + 1) % k == 0;
  const auto& field = std::get<LatticeVelocityFieldF>(sampler_);
  const float* from[3] = {field.ux, field.uy, field.uz};
  const auto n = static_cast<std::size_t>(grid_.n[0]) * grid_.n[1] * grid_.n[2];
  const float keep = first ? 0.0f : 1.0f, mean = last ? 1.0f / static_cast<float>(k) : 1.0f;
  for (int a = 0; a < 3; ++a) {
    walk_velocity_[a].resize(n);
    float* to = walk_velocity_[a].data();
    const float* src = from[a];
    for_each_cell(static_cast<index_t>(n),
                  [=](index_t i) { to[i] = (keep * to[i] + src[i]) * mean; });
  }
  if (first) point_walk_sampler_at_kept_velocity();
}

// The walk's sampler: the lattice field's grid and units over the kept copy.
void Simulation::point_walk_sampler_at_kept_velocity() {
  auto field = std::get<LatticeVelocityFieldF>(sampler_);
  field.ux = walk_velocity_[0].data();
  field.uy = walk_velocity_[1].data();
  field.uz = walk_velocity_[2].data();
  walk_sampler_ = field;
}

// The momentum exchange over each body's links in the step just taken (paper §2.4.3), held as
// the DEM's external force and torque over all its sub-steps of this step; with
// numerics.hydro_force_average the mean of this step's and the last step's.
void Simulation::apply_hydrodynamic_forces() {
  if (!fluid_bodies_) return;  // a particles section without bodies
  if (distribution_)           // each rank's links of its own nodes, summed exactly over the ranks
    fluid_->reduce_link_momentum(
        [this](std::int64_t* v, int n) { distribution_->comm->sum(v, n); });
  fluid_bodies_->forces(hydro_force_, hydro_torque_);
  if (scene_.bodies.hydro_force_average) {
    coupling::average_with_previous(hydro_force_, hydro_force_previous_);
    coupling::average_with_previous(hydro_torque_, hydro_torque_previous_);
  }
  dem::RigidBodies& b = dem_->bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.external_force[i] = hydro_force_[i];
    b.external_torque[i] = hydro_torque_[i];
  }
}

void Simulation::step_bodies() {
  // The poses at the start of the random walk's step, for the solute stage.
  if (solute_bodies_ && step_ % scene_.numerics.solute_every == 0) poses_before_ = body_poses();
  const long long n = scene_.bodies.sub_steps;
  for (long long s = 0; s < n; ++s) {
    dem_->step();
    const dem::ContactStats& st = dem_->stats();
    body_totals_.contacts += static_cast<double>(st.contacts);
    body_totals_.approximate += st.approximate;
    body_totals_.failed += st.failed;
    body_totals_.max_overlap_ratio = std::max(body_totals_.max_overlap_ratio, st.max_overlap_ratio);
    if (st.failed > 0 &&
        body_totals_.failed > static_cast<std::size_t>(scene_.bodies.max_failed_solves))
      throw_failed_solve(st);
  }
  body_totals_.dem_steps += n;
  check_bodies(step_ + 1);  // every step: O(bodies)
}

void Simulation::throw_failed_solve(const dem::ContactStats& st) const {
  const std::string where =
      st.failed_j >= 0
          ? "bodies " + std::to_string(st.failed_i) + " and " + std::to_string(st.failed_j)
          : "body " + std::to_string(st.failed_i) + " and wall " + std::to_string(st.failed_wall);
  throw NumericalError(step_ + 1, where,
                       "a DEM contact solve failed (" + std::to_string(body_totals_.failed) +
                           " over the run, numerics.dem_max_failed_solves = " +
                           std::to_string(scene_.bodies.max_failed_solves) +
                           "); its force would be dropped and the bodies could pass through "
                           "each other",
                       "check that the bodies do not start overlapping, lower numerics.dem_dt, "
                       "or allow that many failures with numerics.dem_max_failed_solves");
}

// Re-classify the nodes the bodies swept, new links, refill uncovered nodes (Eqs. 26-27).
void Simulation::update_moving_boundaries() {
  if (!fluid_bodies_) return;
  fluid_bodies_->update(body_kinematics());
  fluid_body_totals_.add(mapping_stats_over_ranks(fluid_bodies_->stats()));
}

// With numerics.solute_every = k the walk steps from t_{n+1-k} to t_{n+1} on every k-th step
// with the mean flow of its interval (keep_walk_velocity); its random numbers are keyed by the
// walk's own step index.
void Simulation::step_solute() {
  const long long k = scene_.numerics.solute_every;
  if ((step_ + 1) % k != 0) return;
  solute_steps_ += static_cast<double>(solutes_.size());
  const auto step = static_cast<std::uint64_t>(step_ / k);
  const bool kept = fluid_ && k > 1;
  random_walk_step(solutes_, kept ? walk_sampler_ : sampler_, domain_, walk_, step, ledger_);
  // The bodies (replicated on every rank) before the hand-over: the interaction needs each
  // particle's start x_p, which stays with the rank that moved it.
  if (solute_bodies_)
    solute_body_stats_.add(
        solute_bodies_->apply(solutes_, poses_before_, body_poses(), step, ledger_));
  if (distribution_) {
    const Stopwatch clock;
    const Migration m = migrate_solutes(solutes_, ledger_, *distribution_);
    distribution_stats_.migrated += static_cast<double>(m.sent);
    distribution_stats_.all_to_all += m.all_to_all ? 1 : 0;
    distribution_stats_.migration_s += clock.seconds();
  }
}

FluidFields Simulation::fluid_fields() {
  if (!fluid_) return {};
  return {&fluid_->density_si(), &fluid_->velocity_si(), solid_map()};
}

void Simulation::inject_sources() {
  const SoluteConfig& s = scene_.solute;
  if (!s.enabled) return;
  solutes_.reserve(static_cast<std::size_t>(s.particle_count()));
  std::uint64_t next_id = 0;
  for (const SourceConfig& source : s.sources) {
    const auto count = static_cast<std::uint64_t>(source.count);
    std::uint64_t added = 0;
    switch (source.kind) {
      case SourceKind::kPoint:
        added = add_point_source(solutes_, source.position, count, next_id);
        break;
      case SourceKind::kBox:
      case SourceKind::kBand:
        added = add_uniform_box(solutes_, source.min, source.max, count, next_id, s.seed);
        break;
      case SourceKind::kSphere:
        added =
            add_uniform_sphere(solutes_, source.position, source.radius, count, next_id, s.seed);
        break;
      case SourceKind::kFile:
        for (const Vec3& p : source.positions) solutes_.push_back(p, next_id + added++);
        break;
    }
    ledger_.record_injected(added);
    next_id += added;
  }
}

const std::vector<double>& Simulation::concentration() {
  if (binned_step_ == step_ || !scene_.solute.enabled) return concentration_;  // empty: no solute
  rwmi::bin_concentration(solutes_, scene_.solute.mass_per_particle, grid_, scene_.solute.binning,
                          concentration_);
  // A distributed run's cloud-in-cell deposits one node beyond the block: onto the owners.
  if (distribution_ && scene_.solute.binning == Binning::kCloudInCell)
    halo_->accumulate(concentration_.data());
  // solute.concentration_volume = "fluid": divide by the fluid volume (1 - eps_n) dx^3 of each
  // node's cell (without bodies eps = 0, the same as "cell").
  if (scene_.solute.concentration_volume == ConcentrationVolume::kFluid && solute_bodies_) {
    coupling::solid_fraction(body_shapes_, body_poses(), grid_, solid_fraction_);
    coupling::apply_fluid_volume(concentration_, solid_fraction_);
  }
  binned_step_ = step_;
  return concentration_;
}

void Simulation::check_state() const {
  check_solutes();
  if (dem_) check_bodies(step_);
}

void Simulation::check_solutes() const {
  if (!ledger_.balanced() || ledger_.present != solutes_.size())
    throw NumericalError(step_, "solute ledger",
                         "solute count not conserved: " + ledger_.summary() + ", " +
                             std::to_string(solutes_.size()) + " particles stored",
                         "this is a bug in rwmi; please report it with the scene file");
  const auto n = static_cast<index_t>(solutes_.size());
  auto finite = [&](index_t i) {
    return std::isfinite(solutes_.x[i] + solutes_.y[i] + solutes_.z[i]);
  };
  const index_t bad = parallel_sum<index_t>(n, [&](index_t i) { return finite(i) ? 0 : 1; });
  if (bad == 0) return;
  index_t first = 0;
  while (finite(first)) ++first;
  throw NumericalError(step_, "solute particle id " + std::to_string(solutes_.id[first]),
                       std::to_string(bad) + " solute particle position(s) are not finite",
                       "check the flow velocity and numerics.dt");
}

void Simulation::check_bodies(long long step) const {
  const dem::RigidBodies& b = dem_->bodies();
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const bool finite = b.position[i].allFinite() && b.velocity[i].allFinite() &&
                        b.angular_velocity[i].allFinite() && b.orientation[i].coeffs().allFinite();
    if (!finite && bad++ == 0) first = i;
  }
  if (bad > 0)
    throw NumericalError(static_cast<long>(step), "body " + std::to_string(first),
                         std::to_string(bad) +
                             " metaball bodies have a non-finite position, orientation or "
                             "velocity (the first is body " +
                             std::to_string(first) + ")",
                         "lower numerics.dem_dt or numerics.dem_safety, or the stiffness");
}

}  // namespace rwmi::scene
