// Simulation checkpoints (simulation.hpp): the parts in a fixed order, each present exactly
// when the scene builds it (checked on reading).
#include "solver/scene/simulation.hpp"

namespace rwmi::scene {

namespace {

void put_solutes(StateWriter& out, const SoluteParticles& p) {
  out.put_vector(p.x);
  out.put_vector(p.y);
  out.put_vector(p.z);
  out.put_vector(p.id);
}

void get_solutes(StateReader& in, SoluteParticles& p) {
  p.x = in.get_vector<double>();
  p.y = in.get_vector<double>();
  p.z = in.get_vector<double>();
  p.id = in.get_vector<std::uint64_t>();
  const std::size_t n = p.x.size();
  if (p.y.size() != n || p.z.size() != n || p.id.size() != n)
    in.fail("the solute arrays differ in length");
  if (p.tracks_previous()) {  // rewritten by every step before they are read
    p.x_prev.assign(n, 0.0);
    p.y_prev.assign(n, 0.0);
    p.z_prev.assign(n, 0.0);
  }
}

void put_ledger(StateWriter& out, const SoluteLedger& l) {
  out.put(l.injected);
  out.put(l.present);
  for (std::uint64_t v : l.left) out.put(v);
  out.put(l.removed);
  out.put<std::uint8_t>(l.underflow ? 1 : 0);
}

SoluteLedger get_ledger(StateReader& in) {
  SoluteLedger l;
  l.injected = in.get<std::uint64_t>();
  l.present = in.get<std::uint64_t>();
  for (std::uint64_t& v : l.left) v = in.get<std::uint64_t>();
  l.removed = in.get<std::uint64_t>();
  l.underflow = in.get<std::uint8_t>() != 0;
  return l;
}

void put_body_totals(StateWriter& out, const BodyTotals& t) {
  out.put<std::uint64_t>(t.bodies);
  out.put<std::int64_t>(t.dem_steps);
  out.put(t.contacts);
  out.put<std::uint64_t>(t.approximate);
  out.put<std::uint64_t>(t.failed);
  out.put(t.max_overlap_ratio);
}

void get_body_totals(StateReader& in, BodyTotals& t) {
  in.expect(in.get<std::uint64_t>(), t.bodies, "the number of bodies");
  t.dem_steps = in.get<std::int64_t>();
  t.contacts = in.get<double>();
  t.approximate = static_cast<std::size_t>(in.get<std::uint64_t>());
  t.failed = static_cast<std::size_t>(in.get<std::uint64_t>());
  t.max_overlap_ratio = in.get<double>();
}

void put_fluid_body_totals(StateWriter& out, const FluidBodyTotals& t) {
  for (std::uint64_t v :
       {t.links, t.solid_nodes, t.covered, t.uncovered, t.refill_bounce, t.refill_equilibrium})
    out.put(v);
  for (double v : {t.mass_exchanged, t.max_step_mass_change, t.fluid_mass_start}) out.put(v);
}

void get_fluid_body_totals(StateReader& in, FluidBodyTotals& t) {
  for (std::uint64_t* v : {&t.links, &t.solid_nodes, &t.covered, &t.uncovered, &t.refill_bounce,
                           &t.refill_equilibrium})
    *v = in.get<std::uint64_t>();
  for (double* v : {&t.mass_exchanged, &t.max_step_mass_change, &t.fluid_mass_start})
    *v = in.get<double>();
}

void put_solute_body_stats(StateWriter& out, const coupling::SoluteBodyStats& s) {
  for (std::uint64_t v : {s.inside_inside, s.inside_outside, s.outside_inside, s.returned_to_start,
                          s.removed_at_start, s.refill_fallbacks, s.left, s.bisection_iterations})
    out.put(v);
  out.put<std::int32_t>(s.bisection_max);
}

void get_solute_body_stats(StateReader& in, coupling::SoluteBodyStats& s) {
  for (std::uint64_t* v :
       {&s.inside_inside, &s.inside_outside, &s.outside_inside, &s.returned_to_start,
        &s.removed_at_start, &s.refill_fallbacks, &s.left, &s.bisection_iterations})
    *v = in.get<std::uint64_t>();
  s.bisection_max = in.get<std::int32_t>();
}

// Which parts the scene builds: stored, and checked on reading.
std::uint8_t parts_of(bool fluid, bool dem, bool fluid_bodies, bool solute_bodies) {
  return static_cast<std::uint8_t>((fluid ? 1 : 0) | (dem ? 2 : 0) | (fluid_bodies ? 4 : 0) |
                                   (solute_bodies ? 8 : 0));
}

}  // namespace

void Simulation::save_state(StateWriter& out) const {
  out.put<std::int64_t>(step_);
  // The decomposition: a rank's state is its block's, restored only on the same split.
  const BlockLayout one_rank;
  const BlockLayout& l = distribution_ ? distribution_->layout : one_rank;
  for (int a = 0; a < 3; ++a) out.put<std::int32_t>(l.blocks[a]);
  out.put<std::int32_t>(l.rank);
  out.put(parts_of(fluid_ != nullptr, dem_ != nullptr, fluid_bodies_ != nullptr,
                   solute_bodies_ != nullptr));
  if (fluid_) fluid_->save_state(out);
  if (dem_) {
    dem_->save_state(out);
    put_body_totals(out, body_totals_);
  }
  if (fluid_bodies_) {
    fluid_bodies_->save_state(out);
    put_fluid_body_totals(out, fluid_body_totals_);
    out.put_vector(hydro_force_previous_);
    out.put_vector(hydro_torque_previous_);
  }
  put_solutes(out, solutes_);
  put_ledger(out, ledger_);
  out.put(solute_steps_);
  if (solute_bodies_) put_solute_body_stats(out, solute_body_stats_);
  stages_.save_state(out);
  save_walk_interval(out);
}

void Simulation::restore_state(StateReader& in) {
  const auto step = in.get<std::int64_t>();
  if (step < 0 || step > scene_.numerics.steps)
    in.fail("its step " + std::to_string(step) +
            " is beyond numerics.steps = " + std::to_string(scene_.numerics.steps));
  const BlockLayout one_rank;
  const BlockLayout& l = distribution_ ? distribution_->layout : one_rank;
  std::array<std::int32_t, 4> split{};
  for (auto& v : split) v = in.get<std::int32_t>();
  if (split[0] != l.blocks[0] || split[1] != l.blocks[1] || split[2] != l.blocks[2] ||
      split[3] != l.rank)
    in.fail("it holds rank " + std::to_string(split[3]) + " of " + std::to_string(split[0]) +
            " x " + std::to_string(split[1]) + " x " + std::to_string(split[2]) +
            " blocks, this run is rank " + std::to_string(l.rank) + " of " +
            std::to_string(l.blocks[0]) + " x " + std::to_string(l.blocks[1]) + " x " +
            std::to_string(l.blocks[2]) +
            " (restart on as many ranks, with the same numerics.blocks)");
  in.expect(in.get<std::uint8_t>(),
            parts_of(fluid_ != nullptr, dem_ != nullptr, fluid_bodies_ != nullptr,
                     solute_bodies_ != nullptr),
            "the set of solver parts (1 lbm, 2 dem, 4 fluid-particle, 8 solute-particle)");
  step_ = step;
  if (fluid_) fluid_->restore_state(in);
  if (dem_) {
    dem_->restore_state(in);
    get_body_totals(in, body_totals_);
  }
  if (fluid_bodies_) {
    fluid_bodies_->restore_state(in);
    get_fluid_body_totals(in, fluid_body_totals_);
    hydro_force_previous_ = in.get_vec3_vector();
    hydro_torque_previous_ = in.get_vec3_vector();
    const std::size_t n = hydro_force_previous_.size();
    if ((n != 0 && n != dem_->bodies().size()) || hydro_torque_previous_.size() != n)
      in.fail("the previous hydrodynamic forces are not one per body");
  }
  get_solutes(in, solutes_);
  ledger_ = get_ledger(in);
  solute_steps_ = in.get<double>();
  if (solute_bodies_) get_solute_body_stats(in, solute_body_stats_);
  stages_.restore_state(in);
  binned_step_ = -1;
  if (solute_bodies_) poses_before_ = body_poses();
  restore_walk_interval(in);
}

// numerics.solute_every = k > 1: inside a walk interval (step not a multiple of k) the poses of
// its start and the lattice velocity summed over its steps so far are part of the state.
void Simulation::save_walk_interval(StateWriter& out) const {
  if (step_ % scene_.numerics.solute_every == 0) return;
  for (const Pose& p : poses_before_.pose) out.put(p);
  if (!fluid_) return;
  for (const auto& u : walk_velocity_) out.put_vector(u);
}

void Simulation::restore_walk_interval(StateReader& in) {
  if (step_ % scene_.numerics.solute_every == 0) return;
  for (Pose& p : poses_before_.pose) p = in.get_pose();
  if (!fluid_) return;
  for (auto& u : walk_velocity_) u = in.get_vector<float>();
  point_walk_sampler_at_kept_velocity();
}

}  // namespace rwmi::scene
