#pragma once
// Observers of a run (DESIGN.md, "One time step", stage 6): the time loop calls each observer on
// the steps it asks for and gives it read-only views of the solver's arrays (no copies). The
// solver itself writes the VTK series (solver/io); vis/ implements observers for snapshots and
// movies, and pipelines/rwmi wires them into a run, so no solver library links a renderer.
#include <array>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/state_buffer.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/scene/body_output.hpp"
#include "solver/scene/scene.hpp"
#include "solver/scene/scene_output.hpp"

namespace rwmi::dem {
class DemSystem;
}

namespace rwmi::scene {

class Simulation;
struct RunSummary;

// A distributed run's step for the observers (which run on rank 0 only): every rank's block
// and solute gathered onto the whole grid (gathered_step.hpp). The bodies are replicated on
// every rank: rank 0's simulation gives them.
struct GatheredStep {
  long long step = 0;
  double time = 0.0;
  NodeGrid grid;            // the whole grid
  SoluteParticles solutes;  // every rank's, rank by rank
  std::vector<double> concentration;
  std::vector<double> density;                  // lbm: SI, whole grid
  std::array<std::vector<double>, 3> velocity;  // lbm: SI, whole grid
  std::vector<std::int32_t> solid;              // lbm with bodies: the body id per node, or -1
  double fluid_mass_change = 0.0;               // [kg] (StepView::fluid_mass_change)
  const Simulation* bodies = nullptr;           // rank 0's simulation, for its bodies
};

// The state of a run at one step, as views into the solver's own storage. Valid during the
// observer call it is passed to.
class StepView {
 public:
  StepView(Simulation& simulation, const std::vector<ShapeMesh>& shape_meshes);
  // The view of a distributed run's step gathered on rank 0.
  StepView(const Scene& scene, const GatheredStep& gathered,
           const std::vector<ShapeMesh>& shape_meshes);

  long long step() const;
  double time() const;  // [s]
  const Scene& scene() const;
  const NodeGrid& grid() const;
  const SoluteParticles& solutes() const;
  // Concentration on the nodes (Eq. 16, kg/m^3); binned on the first call of a step, then
  // cached. Empty without solute.
  const std::vector<double>& concentration() const;
  // SI density and velocity of the lattice Boltzmann fluid (null members unless fluid = lbm).
  FluidFields fluid() const;
  std::size_t body_count() const;
  int body_shape(std::size_t body) const;  // index into scene().bodies.shapes / shape_meshes()
  Pose body_shape_pose(std::size_t body) const;  // shape-file frame -> world
  Vec3 body_velocity(std::size_t body) const;    // centre of mass [m/s]
  double body_volume(std::size_t body) const;    // [m^3]
  // The fluid's mass change since the start [kg] (the refill minus the covered nodes of the
  // moving bodies; 0 without the fluid-particle coupling).
  double fluid_mass_change() const;
  // One closed surface mesh per body shape, in its shape-file frame (built once per run, and
  // only when a body output or an observer needs it).
  const std::vector<ShapeMesh>& shape_meshes() const { return meshes_; }

 private:
  Simulation* simulation_ = nullptr;
  const Scene* scene_ = nullptr;
  const GatheredStep* gathered_ = nullptr;  // instead of simulation_
  const dem::DemSystem* dem() const;        // the bodies (null without)
  const std::vector<ShapeMesh>& meshes_;
};

// The fluid's mass change since the start [kg] (StepView::fluid_mass_change); a collective on a
// distributed run.
double fluid_mass_change_kg(const Simulation& sim);

class Observer {
 public:
  virtual ~Observer() = default;
  // Its row in the run's stage table (e.g. "render").
  virtual const char* stage_name() const = 0;
  // Whether the observer needs the body surface meshes (StepView::shape_meshes).
  virtual bool needs_shape_meshes() const { return false; }
  // Once, before step 0 is observed.
  virtual void start(const StepView& view) { (void)view; }
  virtual bool due(long long step) const = 0;
  virtual void observe(const StepView& view) = 0;
  // Once, after the last step (e.g. encode a movie); may add to the summary.
  virtual void finish(RunSummary& summary) { (void)summary; }
  // Checkpoints: what the observer must remember to continue a restarted run as if it had
  // never stopped (its series, counts, files listed). On a restart resume() is called
  // instead of start(), with the view of the restored state and what save_state wrote; by
  // default an observer without state starts afresh.
  virtual void save_state(StateWriter& out) const { (void)out; }
  virtual void resume(const StepView& view, StateReader& in) {
    (void)in;
    start(view);
  }
};

}  // namespace rwmi::scene
