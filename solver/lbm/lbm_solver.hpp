#pragma once
// D3Q19 lattice Boltzmann solver (paper §2.3), standalone. Create with LbmSolver::create(config);
// populations are stored as structure of arrays in float or double (config.precision), streamed
// in place with the AA pattern (config.streaming = kFast) or with the two-lattice reference.
// Fields are on the cell-centred node grid of DESIGN.md, n = i + N_x (j + N_y k).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/exact_sum.hpp"
#include "solver/common/halo_exchange.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/state_buffer.hpp"
#include "solver/lbm/boundary_links.hpp"
#include "solver/lbm/lattice_storage.hpp"
#include "solver/lbm/lbm_config.hpp"

namespace rwmi::lbm {

// A fluid mass in lattice units (rest density 1 per node): the nodes counted and the exact sum
// of their deviations from rest density.
struct FluidMass {
  std::int64_t nodes = 0;
  ExactSum deviation;
  void add(const FluidMass& o) {
    nodes += o.nodes;
    deviation.add(o.deviation);
  }
  double value() const { return static_cast<double>(nodes) + deviation.value(); }
};

class LbmSolver {
 public:
  // Validates the configuration (InputError) and initialises the equilibrium at rho0 and
  // config.initial_velocity.
  static std::unique_ptr<LbmSolver> create(const LbmConfig& config);
  virtual ~LbmSolver() = default;

  // One time step: collide, stream, apply all boundary links. Throws NumericalError when the
  // guard finds NaN, non-positive density or Mach above config.mach_limit (checked every step
  // inside the collision kernel; the state then is that after the failing step).
  virtual void step() = 0;
  void run(long steps) {
    for (long s = 0; s < steps; ++s) step();
  }
  long step_count() const { return steps_; }
  double time() const { return steps_ * config_.units.dt; }
  const LbmConfig& config() const { return config_; }
  index_t node_count() const { return nodes_; }
  index_t node_index(int i, int j, int k) const {
    return i + static_cast<index_t>(config_.cells[0]) *
                   (j + static_cast<index_t>(config_.cells[1]) * k);
  }

  // Geometry: solid flags per node (1 = solid), replacing any previous flags. Rebuilds the
  // halfway bounce-back links of the solid surface (link group "solid").
  virtual void set_solid(const std::vector<std::uint8_t>& solid) = 0;
  const std::vector<std::uint8_t>& solid() const { return solid_; }

  // Particle coupling hook: links applied every step from now on (replacing earlier ones);
  // after each step, link_momentum(g) is the lattice momentum the fluid gave group g's wall in
  // that step (= the lattice force on it), link_force_si(g) the same in newtons.
  // Along each particle link the population the fluid node sends into the wall, f_d(x + e_d),
  // is replaced after the step by the equilibrium at density 1 and the wall velocity: the
  // node behind a moving wall follows the body's rigid motion instead of collecting fluid.
  // set_link_groups copies the groups (all links are checked first: a bad one throws
  // InputError and leaves the old links).
  virtual void set_link_groups(const std::vector<LinkGroup>& groups) = 0;
  // The same without a copy, for a coupling that updates its links every step: it edits the
  // solver's own groups in place, then commits them (checked; a bad link throws InputError and
  // clears the particle links). Between the two calls the solver must not step.
  virtual std::vector<LinkGroup>& particle_link_groups() = 0;
  virtual void commit_link_groups() = 0;
  // A coupling that builds its links in parallel can instead check and complete each one while
  // it is in cache: prepare_particle_link (thread-safe) returns false for a bad link, and when
  // every link of every group was prepared and valid, commit_prepared_link_groups lays them out
  // without another pass over them (after any false: commit_link_groups, which names it).
  virtual bool prepare_particle_link(BoundaryLink& link) const = 0;
  virtual void commit_prepared_link_groups() = 0;
  // The particle links as last committed (with the fields the solver fills in).
  virtual const std::vector<LinkGroup>& link_groups() const = 0;
  // link_torque(g) is the angular momentum given to group g about its links' arm origin (the
  // body centre), link_torque_si(g) in N m.
  // The particle groups' momentum and torque are exact sums (ExactSum): the same bits for any
  // thread count and link order.
  const std::vector<Vec3>& link_momentum() const { return group_momentum_; }
  const std::vector<Vec3>& link_torque() const { return group_torque_; }
  Vec3 link_force_si(int group) const;
  // A distributed run: the particle groups' momentum and torque of every rank's links (each
  // rank counts the links of its own nodes), summed exactly by `sum_over_ranks` (an integer sum
  // over the ranks, in place): every rank then holds the whole bodies' values, the same bits
  // as one rank's run.
  void reduce_link_momentum(const std::function<void(std::int64_t*, int)>& sum_over_ranks);
  Vec3 link_torque_si(int group) const;
  // Momentum given to each domain face (x_min..z_max) and to the solid-flag surface in the last
  // step, lattice units.
  const std::array<Vec3, 7>& wall_momentum() const { return wall_momentum_; }

  // State access (lattice units, rho0 = 1). population(i, n) is f_i at node n after streaming
  // (the input of the next collision), in either AA phase.
  virtual double population(int i, index_t n) const = 0;
  virtual void set_population(int i, index_t n, double f) = 0;
  // Density and velocity (lattice units) of every node, Guo-shifted; solid nodes 1 and 0.
  virtual void compute_moments(std::vector<double>& rho,
                               std::array<std::vector<double>, 3>& u) const = 0;
  // Sum of the populations over the nodes with owner[n] < 0 (lattice units): the fluid mass
  // when `owner` marks the nodes that bodies cover (fluid-particle coupling). An exact sum
  // (FluidMass): the same bits for any thread count, and over ranks once their parts are added.
  virtual FluidMass mass_where_unowned(const std::vector<std::int32_t>& owner) const = 0;
  // Sets node n to the equilibrium at density rho and velocity u (lattice units).
  void set_equilibrium(index_t n, double rho, const Vec3& u);
  // Sets each nodes[k] to the equilibrium at density 1 and velocity u[k] (lattice units), in
  // parallel (nodes distinct): the nodes inside a moving body (fluid-particle coupling).
  virtual void set_equilibria(const std::vector<index_t>& nodes, const std::vector<Vec3>& u) = 0;
  // Checkpoints: the evolving state -- the populations as stored (float or double, in their AA
  // phase), the step count and the particle links as committed -- appended to / read back from
  // a state buffer. restore_state needs a solver created from the same configuration; a
  // mismatch (lattice size, precision) throws StateError.
  virtual void save_state(StateWriter& out) const = 0;
  virtual void restore_state(StateReader& in) = 0;
  // Density and velocity of node n from its populations (Eqs. 14-15 with Guo's F/2 shift).
  void moments(index_t n, double& rho, Vec3& u) const;

  // Macroscopic fields in SI (kg/m^3, m/s) of the current state as SoA arrays on the node grid
  // (for output); computed on demand by a pass over the populations and cached until the next
  // step or state change. Solid nodes report rho0 and zero velocity.
  const std::array<std::vector<double>, 3>& velocity_si();
  const std::vector<double>& density_si();

  // Velocity hand-off to a consumer (the random walk's trilinear sampler, paper §2.4.1).
  // When asked for -- for the next step only (request_velocity_field) or for every step
  // (keep_velocity_field(true)) -- the collision kernel also writes the velocity of the state it
  // collides, in the same pass over the populations: u(t) of the step t -> t + dt (Eq. 15 with
  // Guo's F/2 shift, as compute_moments), lattice units, float SoA on the node grid, solid
  // nodes 0. Off by default: the plain step writes nothing extra.
  struct VelocityView {
    const float* u[3] = {nullptr, nullptr, nullptr};
    long state_step = -1;  // u is the velocity of the state after this many steps
    double to_si = 1.0;    // dx/dt: lattice velocity -> m/s
  };
  void request_velocity_field() { velocity_once_ = true; }
  void keep_velocity_field(bool on) { velocity_always_ = on; }
  // The field written by the last step's kernel; when that step was not asked for it, the
  // velocity of the current state, computed now by a separate pass (state_step tells which).
  VelocityView velocity_field();

  // Distributed runs: `exchange` fills the halo layers of the population arrays (kQ components
  // of the block's nodes, natural order) from the neighbouring blocks; the solver calls it
  // before every even step. Faces of kind kBlock are the block's sides (lbm_config.hpp).
  // With `start` and `finish` too, and a halo of whole rows (x not split: halo_lo/hi[0] = 0),
  // the AA solver overlaps it with the even kernel: start (which packs what it sends) before
  // the kernel, the interior rows, finish (the halo filled), the halo rows -- the even step
  // reads only a node's own slots, so the interior does not wait for the halo. `progress`
  // (optional) drives the messages on between batches of interior rows.
  // `every_step`: before every step instead (moving bodies, whose refill after each step reads
  // the halo; the populations are node-local in both AA phases, so either can be exchanged),
  // never overlapped.
  struct PopulationExchange {
    std::function<void(const SoaField&)> exchange, start, finish;
    std::function<void()> progress;           // called between batches of the interior rows
    std::array<int, 3> halo_lo{}, halo_hi{};  // halo layers per side of the block
    bool every_step = false;
  };
  void set_population_exchange(PopulationExchange exchange) { exchange_ = std::move(exchange); }

  // tau, lattice viscosity, largest expected lattice velocity, Mach, grid Reynolds number.
  std::string describe() const;
  // Bytes moved per fluid-node update by the chosen streaming scheme (bandwidth model).
  double bytes_per_update() const;

 protected:
  explicit LbmSolver(const LbmConfig& config);
  void update_macroscopic();
  // Every change of the populations or the geometry outside step() calls this: the cached SI
  // fields (and a velocity field computed for the current state) are stale.
  void state_changed();
  // For the kernels: whether this step writes the velocity field, and where (allocated on the
  // first request; first touch by the same row partition as the populations).
  bool velocity_wanted() const { return velocity_once_ || velocity_always_; }
  std::array<float*, 3> velocity_output();
  void velocity_written() {
    velocity_once_ = false;
    field_step_ = steps_;
  }

  LbmConfig config_;
  index_t nodes_ = 0;
  long steps_ = 0;
  std::vector<std::uint8_t> solid_;
  std::vector<Vec3> group_momentum_, group_torque_;
  // Per particle group: the exact force (0-2) and torque (3-5) of the last step's links.
  std::vector<std::array<ExactSum, 6>> particle_exact_;
  void particle_momentum_from_exact();  // group_momentum_ and group_torque_ from them
  std::array<Vec3, 7> wall_momentum_{};
  std::array<double, 3> force_lb_{};
  PopulationExchange exchange_;

 private:
  long macro_step_ = -1;
  std::array<std::vector<double>, 3> velocity_;
  std::vector<double> density_;
  bool velocity_once_ = false, velocity_always_ = false;
  long field_step_ = -1;  // state step of lattice_velocity_, -1 = none
  std::array<LineVector<float>, 3> lattice_velocity_;
};

}  // namespace rwmi::lbm
