#pragma once
// Fluid-particle coupling (paper §2.4.3, Eqs. 23-27): metaball bodies moving through the
// lattice-Boltzmann fluid. The pieces talk through one per-node field, the covering body's id
// (-1: fluid), as the paper's Fig. 3 classes:
//   fluid     owner -1, no link;
//   boundary  owner -1 with a link into a body: node x_f, direction e_d, x_f + e_d covered;
//   solid     owner b: f_b >= c0 at the node centre (the body's metaball surface, c0 = 1, the
//             surface the solute and the renderer see too; docs/fluid_particle.md).
// One update (the "moving boundary" stage, after the DEM moved the bodies):
//   1. mapping: each moving body re-classifies only the nodes within its bounding sphere at
//      the previous and the new pose (cost ~ body size, never the whole lattice);
//      a node is tested by the rigorous inner and outer radii first, by f only in between;
//   2. links: for every solid node of a body and direction d with a fluid node x_f = x_s - e_d,
//      q in (0, 1] from f(x_f + q e_d dx) = c0 (bracketed Newton on the segment from the
//      linear interpolation of its ends, |f - c0| < 1e-7 c0), the wall velocity u_w = v + w x (x_w
//      - x_c) and the torque arm x_w - x_c; handed to the lattice (lbm::LinkGroup per body) with
//      the rule of numerics.bounce_back; a solid node with no owner change within two nodes
//      keeps its last links with q and the wall motion moved on (incremental_links), and an
//      isolated body's links are built in the classification loop;
//   3. refill of the nodes a body uncovered (Eq. 26 where the opposite population came from the
//      fluid, else the equilibrium of Eq. 27 at the mean density of the fluid neighbours and
//      u_new = v + w x (x - x_c)); all values computed before any is written;
//   4. newly covered nodes are set to the equilibrium of their body's rigid motion; after each
//      step the lattice sets the population each link's fluid node streamed into the body to
//      the equilibrium at the wall velocity, so solid nodes follow the rigid motion (their
//      populations never reach the fluid -- every population from them is replaced by a link
//      -- this keeps them bounded for the unmasked kernel).
// After each lattice step, forces() gives each body's hydrodynamic force and torque from the
// Galilean-invariant momentum exchange (Wen et al. 2014) over its links, summed exactly
// (ExactSum: the same bits for any thread count, link order or split over ranks).
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/state_buffer.hpp"
#include "solver/coupling/bounce_back.hpp"
#include "solver/lbm/boundary_links.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::coupling {

// The lattice as a window of a larger one: a distributed run's block with its halos
// (solver/scene/distribution.hpp). The window's nodes are mapped and linked exactly as the same
// nodes of the whole lattice (positions from their global indices, periodic images of the whole
// domain); the nodes of the halo are mapped too, but their links' momentum and their counts
// belong to the rank that owns them.
struct LatticeWindow {
  std::array<int, 3> first = {0, 0, 0};        // global index of the window's node 0 per axis
  std::array<int, 3> whole_cells = {0, 0, 0};  // the whole lattice (0: the window is the whole)
  std::array<bool, 3> whole_periodic = {false, false, false};
  std::array<int, 3> halo_lo = {0, 0, 0}, halo_hi = {0, 0, 0};  // halo layers per side
};

struct FluidParticleParams {
  BounceBack rule = BounceBack::kLinear;  // the validated default (docs/fluid_particle.md)
  double surface_value = 1.0;             // c0: the metaball surface f = c0 the fluid sees
  Vec3 origin = Vec3::Zero();             // world position of the lattice's minimum corner [m]
  // Links of a solid node whose neighbourhood (two nodes each way) no update changed are
  // carried over from the last build with a new q and wall motion, instead of its 18
  // neighbours being visited again (false: every node is visited, the reference the tests
  // compare with; the links are the same bit for bit).
  bool incremental_links = true;
  LatticeWindow window;  // the default: the lattice is the whole
};

// The bodies at one instant (SI, world frame), one entry per body.
struct BodyKinematics {
  std::vector<Pose> pose;              // shape-file frame -> world
  std::vector<int> shape;              // index into the shape list
  std::vector<Vec3> centre;            // centre of mass
  std::vector<Vec3> velocity;          // of the centre [m/s]
  std::vector<Vec3> angular_velocity;  // world frame [rad/s]
  std::vector<std::uint8_t> moves;     // 0: the body never moves (fixed): mapped once
  std::size_t size() const { return pose.size(); }
  Vec3 point_velocity(std::size_t i, const Vec3& x) const {
    return velocity[i] + angular_velocity[i].cross(x - centre[i]);
  }
};

// Counts of the last update (mass in lattice units, rho0 = 1 per node).
struct MappingStats {
  std::uint64_t nodes_tested = 0;        // nodes re-classified (all of every swept box)
  std::uint64_t f_evaluations = 0;       // metaball evaluations (classification and q)
  std::uint64_t covered = 0;             // fluid nodes that became solid
  std::uint64_t uncovered = 0;           // solid nodes that became fluid (refilled)
  std::uint64_t refill_bounce = 0;       // populations refilled by Eq. 26
  std::uint64_t refill_equilibrium = 0;  // by Eq. 27
  std::uint64_t links = 0;               // all bodies
  std::uint64_t links_carried = 0;       // of the rebuilt ones, carried over (incremental_links)
  std::uint64_t solid_nodes = 0;         // all bodies
  double mass_covered = 0.0;             // fluid mass that left the fluid with covered nodes
  double mass_refilled = 0.0;            // mass the refilled nodes brought in
  // Wall time of the update's parts [s]: classification (1), links (2), refill (3), reset (4)
  // and handing the links to the lattice.
  double classify_s = 0.0, links_s = 0.0, refill_s = 0.0, reset_s = 0.0, handoff_s = 0.0;
  double mass_change() const { return mass_refilled - mass_covered; }
  // Sums the counts, masses and times of another update into this one.
  void add(const MappingStats& o);
};

// The hydrodynamic force (or torque) of each body averaged over the last two lattice steps
// (numerics.hydro_force_average; waLBerla's lbm_mesapd_coupling averages the same way):
// now <- (now + previous) / 2, previous <- the raw now; an empty `previous` (the first step)
// takes the raw value. Near tau = 1/2 the non-equilibrium populations change sign every step
// (factor 1 - 1/tau), so the momentum exchange rings at period 2; a body with little inertia
// for its surface (a thin stone) answers with a period-2 velocity that feeds the ringing, and
// the explicit coupling's period-2 mode grows. The two-step mean has no period-2 part
// (docs/fluid_particle.md, "Averaging the hydrodynamic force").
void average_with_previous(std::vector<Vec3>& now, std::vector<Vec3>& previous);

class FluidParticleCoupling {
 public:
  // `shapes` (shape-file frame, SI) and `fluid` must outlive the coupling.
  FluidParticleCoupling(const std::vector<Metaball>& shapes, lbm::LbmSolver& fluid,
                        const FluidParticleParams& params);

  // Maps the bodies at `now` onto the lattice (the first call: every body; later ones: the
  // moving bodies' swept boxes), refills uncovered nodes, resets the solid boundary nodes and
  // gives the lattice the new links. The body count and shapes must not change between calls.
  void update(const BodyKinematics& now);

  // After a lattice step: hydrodynamic force [N] and torque about the centre of mass [N m] of
  // each body, world frame (of a window: from the links of its own nodes).
  void forces(std::vector<Vec3>& force, std::vector<Vec3>& torque) const;

  // Body id of each node (-1: fluid), on the lattice's node order.
  const std::vector<std::int32_t>& node_owner() const { return owner_; }
  const MappingStats& stats() const { return stats_; }
  // The links of each body as last committed to the lattice (one group per body; the coupling
  // builds them in the lattice's own storage, no copy).
  const std::vector<lbm::LinkGroup>& links() const { return fluid_.link_groups(); }
  const FluidParticleParams& params() const { return params_; }

  // Nodes whose owner disagrees with "f >= c0 for some body" at the node centre at `now`
  // (a full scan; for tests).
  std::uint64_t mismatches(const BodyKinematics& now) const;
  // Total mass of the fluid nodes, lattice units (a full scan; for output steps); of a window,
  // its own nodes'.
  double fluid_mass() const;
  // The same as its exact parts, to be added over the ranks of a distributed run.
  lbm::FluidMass fluid_mass_parts() const;

  // Checkpoints (fluid_particle_checkpoint.cpp): the solid map, each body's solid nodes, the
  // kinematics and counts of the last update; the links themselves (with the q that warm-starts
  // the next update) are the lattice's (LbmSolver::save_state). restore_state needs a coupling
  // built for the same scene (StateError otherwise).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  struct BodyBounds {  // of one shape, shape-file frame
    Vec3 centre = Vec3::Zero();
    double inner = 0.0;  // every point within this distance of centre has f >= c0
    double outer = 0.0;  // every point with f >= c0 lies within this distance of centre
  };
  struct NodeTest {  // one node of a body's box: its index and whether the body covers it
    index_t node;
    bool inside;
  };
  struct Transition {
    index_t node;
    std::int32_t body;  // the body that covered or uncovered the node
  };
  struct ClassificationLog {  // the owner changes one body's tests made
    std::vector<std::pair<index_t, std::int32_t>> previous_owner;
    std::vector<Transition> covered, uncovered;
  };

  // Mapping (fluid_particle_map.cpp).
  // Returns the metaball evaluations it took.
  std::uint64_t classify_box(std::size_t b, const BodyKinematics& now,
                             std::vector<NodeTest>& out) const;
  bool covers(std::size_t b, const BodyKinematics& now, const Vec3& x,
              std::uint64_t* evaluations = nullptr) const;
  std::array<int, 3> node_coordinates(index_t n) const;  // (i, j, k) of node n
  Vec3 node_position(index_t n) const;                   // its centre, world frame [m]
  Vec3 node_position(const std::array<int, 3>& c) const;
  Vec3 nearest_image(const Vec3& x, const Vec3& to) const;
  // The window's index on axis a of global node g (unwrapped near a body), -1 outside it.
  int window_index(int a, int g) const;
  // Whether node n is the window's own (not in a halo).
  bool owned(index_t n) const;
  // Body b's bounding-sphere centre (world frame) in the kinematics k.
  Vec3 bounding_centre(std::size_t b, const BodyKinematics& k) const;
  void apply_classification(std::size_t b, const std::vector<NodeTest>& tests,
                            ClassificationLog& log);
  double test_reach(std::size_t b, const BodyKinematics& now) const;  // needs last_
  std::vector<char> tested_apart(const std::vector<std::size_t>& moving,
                                 const BodyKinematics& now) const;
  void claim_orphans(const BodyKinematics& now);
  index_t step_node(index_t n, int dir, int sign) const;  // n + sign e_dir, -1 outside
  // How build_links finds the solid nodes whose links may have changed: none (every solid
  // node's neighbours are visited), near_change_ (marked around every change of the update),
  // or the body's own changes (a body that no other body comes near: isolated()).
  enum class LinkReuse { kNone, kMarked, kOwnChanges };
  void build_links(std::size_t b, const BodyKinematics& now, LinkReuse reuse,
                   const ClassificationLog* own = nullptr);
  // Sets (1) or clears (0) near_change_ within two nodes of every node this update changed.
  void mark_near_changes(char value);
  // Per moving body m: apart (tested_apart) and also farther from every resting body than
  // their reaches: no other body's classification or claim changes a node near it.
  std::vector<char> isolated(const std::vector<std::size_t>& moving, const std::vector<char>& apart,
                             const BodyKinematics& now) const;
  // q of the link from a (fluid node) along d (to the solid node, f there = fs), shape frame.
  double wall_fraction(const Metaball& shape, const Vec3& a, const Vec3& d, double fs,
                       std::uint64_t& evaluations) const;
  // The same from the link's q of the last update (the body moved a little since).
  double wall_fraction_from(const Metaball& shape, const Vec3& a, const Vec3& d, double start,
                            std::uint64_t& evaluations) const;
  // Orchestration, refill and reset (fluid_particle.cpp).
  void compute_bounds();
  void classify_moving(const BodyKinematics& now, bool first);
  void rebuild_links(const BodyKinematics& now, bool first);
  void hand_over_links();
  void count_owned();
  bool near_a_change(std::size_t b, const BodyKinematics& now) const;
  void refill_uncovered(const BodyKinematics& now);
  void reset_solid_boundary(const BodyKinematics& now, bool all);
  bool was_fluid(index_t n) const;

  const std::vector<Metaball>& shapes_;
  lbm::LbmSolver& fluid_;
  FluidParticleParams params_;
  std::array<int, 3> cells_;      // the lattice's (the window's) nodes per axis
  std::array<bool, 3> periodic_;  // its periodic axes (a split axis is not: block faces)
  // The whole lattice (params_.window): its nodes and periodic axes, and whether this lattice
  // is a window of it with halos.
  std::array<int, 3> whole_cells_;
  std::array<bool, 3> whole_periodic_;
  bool windowed_ = false;
  double dx_ = 1.0, to_lattice_velocity_ = 1.0;
  std::vector<BodyBounds> bounds_;  // per shape
  std::vector<std::int32_t> owner_;
  std::vector<std::vector<index_t>> solid_of_;  // per body: its solid nodes
  // Per node: whether a node within two nodes (each axis) changed owner in this update;
  // all 0 between updates.
  std::vector<char> near_change_;
  // The last update's links while the new ones are built (swapped buffers).
  std::vector<std::vector<lbm::BoundaryLink>> spare_links_;
  std::vector<std::vector<NodeTest>> tests_;     // classification buffers, one per body
  std::vector<ClassificationLog> logs_;          // their owner changes, one per body
  std::vector<std::uint64_t> link_evaluations_;  // per body: f evaluations of its last links
  std::vector<std::uint64_t> links_carried_;     // per body: links carried in this update
  // Per body: links built in this update's classification loop (isolated bodies), and that
  // loop's wall time spent on them [s].
  std::vector<char> built_early_;
  double early_links_s_ = 0.0;
  // Per body: whether every one of its current links was prepared by the lattice as it was
  // built (char, not bool: written by one thread per body).
  std::vector<char> links_prepared_;
  std::vector<BodyKinematics> last_;             // the kinematics of the last update (0 or 1)
  std::vector<Transition> covered_, uncovered_;  // this update
  std::vector<std::pair<index_t, std::int32_t>> previous_owner_;  // changed nodes, sorted
  MappingStats stats_, previous_stats_;  // this update's, the last one's (sizes the loops)
};

}  // namespace rwmi::coupling
