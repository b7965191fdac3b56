#pragma once
// The state of a running scene and its time step as named stages (DESIGN.md, "One time step"):
//   1. fluid            lbm: collide and stream (paper §2.3), velocity for the solute
//   2. hydrodynamic     coupling: force and torque on each body (§2.4.3; issue 11)
//   3. dem              the DEM sub-steps (§2.2)
//   4. moving boundary  coupling: re-classify swept nodes, links, refill (Eqs. 26-27; issue 11)
//   5. solute           rwm: move the solute (Eq. 2), domain faces, ledger; with bodies the
//                       solute-body interaction (coupling, §2.4.2: cases I-IV of Fig. 2) between
//                       the body poses before and after stage 3
// A stage runs only when the scene needs it (no lbm for a prescribed flow, no dem without
// bodies, no solute step without solute) and times itself into one table. Outputs and
// observers (stage 6) are driven by run_scene (solver/scene/run.hpp).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "solver/coupling/fluid_particle.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/rwm/velocity_samplers.hpp"
#include "solver/scene/distribution.hpp"
#include "solver/scene/run_summary.hpp"
#include "solver/scene/scene.hpp"
#include "solver/scene/scene_output.hpp"
#include "solver/scene/stage_table.hpp"

namespace rwmi::scene {

class Simulation {
 public:
  // `distribution`: this rank's part of a distributed run (distribution.hpp; it must outlive
  // the simulation), null for the whole scene on one rank. Then the grid, the fluid and the
  // solute are this rank's block, and every array is on the block with its halos.
  explicit Simulation(const Scene& scene, const Distribution* distribution = nullptr);
  const Distribution* distribution() const { return distribution_; }
  const DistributionStats& distribution_stats() const { return distribution_stats_; }

  const Scene& scene() const { return scene_; }
  const SoluteParticles& solutes() const { return solutes_; }
  const SoluteLedger& ledger() const { return ledger_; }
  const NodeGrid& grid() const { return grid_; }
  const VelocitySampler& sampler() const { return sampler_; }
  // The lattice Boltzmann solver (null unless fluid.model = "lbm").
  lbm::LbmSolver* fluid() const { return fluid_.get(); }
  // Its SI density and velocity for output (empty unless lbm; cached by the solver per step).
  FluidFields fluid_fields();
  // The DEM (null without bodies) and its totals so far.
  dem::DemSystem* dem() const { return dem_.get(); }
  const BodyTotals& body_totals() const { return body_totals_; }
  long long step() const { return step_; }
  double time() const { return static_cast<double>(step_) * scene_.numerics.dt; }
  // Sum over the steps so far of the solute particles moved.
  double solute_steps() const { return solute_steps_; }
  // The solute-body counts so far (null unless the scene has both solute and bodies).
  const coupling::SoluteBodyStats* solute_body_stats() const {
    return solute_bodies_ ? &solute_body_stats_ : nullptr;
  }
  // The bodies' shape-file frame poses now (empty without bodies).
  coupling::BodyPoses body_poses() const;
  // Their poses and velocities for the fluid (empty without bodies).
  coupling::BodyKinematics body_kinematics() const;
  // The fluid-particle coupling (null unless the scene has lbm and bodies), its totals so far
  // (fluid mass at the start; fluid_mass_end is filled by fluid_body_totals(), a collective on
  // a distributed run; the counts are over all ranks).
  const coupling::FluidParticleCoupling* fluid_bodies() const { return fluid_bodies_.get(); }
  FluidBodyTotals fluid_body_totals() const;
  // The body id of each lattice node (-1: fluid); null without the fluid-particle coupling.
  const std::vector<std::int32_t>* solid_map() const {
    return fluid_bodies_ ? &fluid_bodies_->node_owner() : nullptr;
  }

  // The stage table: the time step's stages; the run adds its output and observer rows.
  const StageTable& stages() const { return stages_; }
  StageTable& stages() { return stages_; }

  void advance();  // one time step: the stages above, in order
  // Concentration (kg/m^3) on the nodes, Eq. 16, with the scene's binning; binned on the first
  // call of a step, then cached. Empty without solute.
  const std::vector<double>& concentration();
  // Throws NumericalError unless injected = present + left + removed, and when a solute
  // particle position or a body's position or velocity is not finite.
  void check_state() const;

  // Checkpoints (simulation_checkpoint.cpp): the whole evolving state -- step, fluid
  // populations and links, solid map, bodies with their contact history, solute particles in
  // storage order, ledger, totals and stage times -- so that a restored simulation continues
  // bit for bit. restore_state needs a Simulation built from the same scene (StateError
  // otherwise); the random numbers need only the step (counter-based, keyed by id and step).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  struct StageIds {
    int fluid = -1, hydrodynamic = -1, dem = -1, moving_boundary = -1, solute = -1;
  };
  void add_stages();
  void run_stage(int stage, void (Simulation::*body)());
  void step_fluid();
  void apply_hydrodynamic_forces();
  void step_bodies();
  void update_moving_boundaries();
  void step_solute();
  void inject_sources();
  void setup_solute_bodies();
  void setup_fluid_bodies();
  void set_up_halo_exchange();
  coupling::MappingStats mapping_stats_over_ranks(const coupling::MappingStats& mine) const;
  double fluid_mass_over_ranks() const;  // collective on a distributed run
  void keep_walk_velocity();
  void point_walk_sampler_at_kept_velocity();
  void save_walk_interval(StateWriter& out) const;
  void restore_walk_interval(StateReader& in);
  void check_solutes() const;
  void check_bodies(long long step) const;
  [[noreturn]] void throw_failed_solve(const dem::ContactStats& st) const;

  Scene scene_;
  const Distribution* distribution_ = nullptr;
  std::unique_ptr<HaloExchange> halo_;  // the lattice's halos (distributed runs)
  DistributionStats distribution_stats_;
  SoluteDomain domain_;
  NodeGrid grid_;
  VelocitySampler sampler_;
  // numerics.solute_every > 1 with the LBM: the lattice velocity summed over the walk's interval
  // so far, its mean once the interval's last step has run, kept for the walk's step (the
  // kernel's field is rewritten every lattice step).
  std::array<std::vector<float>, 3> walk_velocity_;
  VelocitySampler walk_sampler_;
  std::unique_ptr<lbm::LbmSolver> fluid_;
  std::unique_ptr<dem::DemSystem> dem_;
  BodyTotals body_totals_;
  RandomWalkParams walk_;
  SoluteParticles solutes_;
  SoluteLedger ledger_;
  double solute_steps_ = 0.0;
  std::vector<Metaball> body_shapes_;  // shape-file frame, SI, one per scene shape
  std::unique_ptr<coupling::SoluteBodyInteraction> solute_bodies_;
  std::unique_ptr<coupling::FluidParticleCoupling> fluid_bodies_;
  FluidBodyTotals fluid_body_totals_;
  std::vector<Vec3> hydro_force_, hydro_torque_;
  // numerics.hydro_force_average: the raw force and torque of the last lattice step (empty
  // before the first); checkpointed.
  std::vector<Vec3> hydro_force_previous_, hydro_torque_previous_;
  coupling::BodyPoses poses_before_;  // at the start of the step (before stage 3)
  coupling::SoluteBodyStats solute_body_stats_;
  std::vector<double> concentration_;
  std::vector<double> solid_fraction_;  // eps_n per node (concentration_volume = "fluid")
  long long binned_step_ = -1;
  StageTable stages_;
  StageIds stage_;
  long long step_ = 0;
};

// The rwm velocity sampler of the scene's prescribed flow.
VelocitySampler make_sampler(const Scene& scene);

}  // namespace rwmi::scene
