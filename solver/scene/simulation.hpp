#pragma once
// The time loop of a scene (DESIGN.md, "One time step"): with fluid.model = "lbm", one lattice
// Boltzmann step first (paper §2.3), then its SI velocity becomes the random walk's trilinear
// sampler (solver/coupling); else the prescribed flow. Then move the solute (Eq. 2) and apply
// the domain boundaries every step; on output steps only, bin the concentration (Eq. 16), write
// the files and snapshots, and check the solute ledger exactly.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/dem/dem_system.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/rwm/velocity_samplers.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/scene.hpp"
#include "solver/scene/scene_output.hpp"

namespace rwmi::scene {

struct RunOptions {
  std::optional<std::filesystem::path> out_dir;  // overrides output.dir
  std::optional<int> threads;                    // overrides numerics.threads
  std::FILE* log = stderr;                       // plan, progress and summary; null = silent
  double progress_interval_s = 10.0;             // plain progress lines when not a terminal
};

struct RunSummary {
  long long steps = 0;
  double simulated_time_s = 0.0;
  double wall_s = 0.0;          // whole run, including setup and output
  double walk_wall_s = 0.0;     // the random-walk steps only
  double fluid_wall_s = 0.0;    // the lattice Boltzmann steps (lbm scenes)
  double render_wall_s = 0.0;   // in-situ snapshots and the movie
  double dem_wall_s = 0.0;      // the DEM sub-steps (scenes with particles)
  long long frames = 0;         // snapshots written
  std::string movie;            // the movie file, when one was encoded
  double output_wall_s = 0.0;   // binning and writing
  double particle_steps = 0.0;  // sum over steps of the particles moved
  long long outputs = 0;
  int threads = 1;
  SoluteLedger ledger;
  // Metaball particles (scenes with a particles section).
  struct Particles {
    std::size_t bodies = 0;
    long long dem_steps = 0;
    double contacts = 0.0;  // summed over DEM steps
    std::size_t approximate = 0, failed = 0;
    double max_overlap_ratio = 0.0;    // max over the run of delta / R_s
    double final_overlap_ratio = 0.0;  // max delta / R_s at the end
    double kinetic_energy_j = 0.0;     // at the end
    double packing_fraction = 0.0;     // of the settled bed (NaN without axis-aligned gravity)
    double bed_height_m = 0.0;
  };
  std::optional<Particles> particles;

  double particle_steps_per_s() const { return walk_wall_s > 0 ? particle_steps / walk_wall_s : 0; }
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0; }
  double render_share() const { return wall_s > 0 ? render_wall_s / wall_s : 0; }
  std::string text() const;  // the final summary lines
  nlohmann::json to_json() const;
};

// The state of a running scene (exposed for tests; `run_scene` is the one-call form).
class Simulation {
 public:
  explicit Simulation(const Scene& scene);

  const SoluteParticles& particles() const { return particles_; }
  const SoluteLedger& ledger() const { return ledger_; }
  const NodeGrid& grid() const { return grid_; }
  const VelocitySampler& sampler() const { return sampler_; }
  // The lattice Boltzmann solver (null unless fluid.model = "lbm").
  lbm::LbmSolver* fluid() const { return fluid_.get(); }
  // Its SI density and velocity for output (empty unless lbm; cached by the solver per step).
  FluidFields fluid_fields();
  // The DEM (null without particles).
  dem::DemSystem* dem() const { return dem_.get(); }
  double dem_wall_s() const { return dem_wall_s_; }
  // DEM totals so far (steps, contacts, approximate and failed solves, largest overlap).
  const RunSummary::Particles& dem_totals() const { return dem_totals_; }
  long long step() const { return step_; }
  double time() const { return static_cast<double>(step_) * scene_.numerics.dt; }

  void advance();  // one time step: lbm (if any), the DEM sub-steps (if any), then the solute
  double fluid_wall_s() const { return fluid_wall_s_; }
  // Concentration (kg/m^3) on the nodes, Eq. 16, with the scene's binning.
  const std::vector<double>& bin_concentration();
  // Throws NumericalError unless injected = present + left + removed, and when a solute
  // particle position or a metaball particle's position or velocity is not finite.
  void check_state() const;

 private:
  void inject_sources();
  void advance_particles();  // the DEM sub-steps of one time step
  void check_bodies() const;

  Scene scene_;
  SoluteDomain domain_;
  NodeGrid grid_;
  VelocitySampler sampler_;
  std::unique_ptr<lbm::LbmSolver> fluid_;
  double fluid_wall_s_ = 0.0;
  std::unique_ptr<dem::DemSystem> dem_;
  double dem_wall_s_ = 0.0;
  RunSummary::Particles dem_totals_;
  RandomWalkParams walk_;
  SoluteParticles particles_;
  SoluteLedger ledger_;
  std::vector<double> concentration_;
  long long step_ = 0;
};

// The rwm velocity sampler of the scene's prescribed flow.
VelocitySampler make_sampler(const Scene& scene);

// Runs the whole scene: plan, outputs at the scheduled steps, progress, final summary (also
// written as summary.json in the output folder, next to scene.json, the scene as run).
RunSummary run_scene(const Scene& scene, const RunOptions& options = {});

}  // namespace rwmi::scene
