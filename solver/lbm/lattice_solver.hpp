#pragma once
// The precision-templated implementation behind LbmSolver (float and double instantiated).
// Populations: one array of 19 SoA blocks, a_[i * S + n], holding the shifted values
// h_i = f_i - w_i. The block stride S >= N is padded so that every block starts on a 64-byte
// line and the 19 blocks start at different offsets modulo 4 KiB (otherwise, for power-of-two
// grids, all 19 streams of a kernel map onto the same few L1 sets).
//
// Fast path, AA pattern (Bailey et al. 2009), one array, in place:
//   even step: node x reads h_i from a[i][x], collides, writes h_i^* to a[opp(i)][x];
//   odd step:  node x reads h_i from a[opp(i)][x - e_i], collides, writes h_i^* to
//              a[i][x + e_i].
// Both kernels stream on the periodic torus; every place where that is wrong (a domain face
// that is not periodic, a solid node, a particle surface) is a boundary link, whose incoming
// population is rewritten after the kernel by its link rule (gather all, then scatter, because
// across a wall the two sides of a torus seam share storage). Solid nodes are not collided: the
// reference kernel masks them, the AA kernels run unmasked (vectorised) with a fix-up of the
// solid nodes' slots before and after (fix_solids).
// Reference path: two lattices; collide a -> b, pull-stream b -> a, then the same link rules.
// Either kernel also writes the node velocity when the step was asked for it (LbmSolver::
// velocity_field).
//
// The members are defined by responsibility in lattice_state_impl.hpp (storage, access, moments,
// step), lattice_links_impl.hpp (building boundary links), lattice_link_rules_impl.hpp
// (applying them) and lattice_kernels_impl.hpp (the collision and streaming kernels);
// lattice_solver_{float,double}.cpp instantiate one precision each.
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include "solver/lbm/collision.hpp"
#include "solver/lbm/lattice_storage.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm {

template <class T>
class LatticeSolver final : public LbmSolver {
 public:
  explicit LatticeSolver(const LbmConfig& config);
  void step() override;
  void set_solid(const std::vector<std::uint8_t>& solid) override;
  void set_link_groups(const std::vector<LinkGroup>& groups) override;
  std::vector<LinkGroup>& particle_link_groups() override { return particle_links_; }
  void commit_link_groups() override;
  bool prepare_particle_link(BoundaryLink& link) const override;
  void commit_prepared_link_groups() override;
  const std::vector<LinkGroup>& link_groups() const override { return particle_links_; }
  double population(int i, index_t n) const override;
  void set_population(int i, index_t n, double f) override;
  void compute_moments(std::vector<double>& rho,
                       std::array<std::vector<double>, 3>& u) const override;
  FluidMass mass_where_unowned(const std::vector<std::int32_t>& owner) const override;
  void set_equilibria(const std::vector<index_t>& nodes, const std::vector<Vec3>& u) override;
  void save_state(StateWriter& out) const override;  // lattice_checkpoint_impl.hpp
  void restore_state(StateReader& in) override;

 private:
  // Where f_i of the nodes of row (y, z) lie for x = 0..N_x-1: a[base[i] + wrap(x - shift[i])]
  // (population_slot() decoded once per row).
  void row_slots(index_t row, index_t (&base)[kQ], int (&shift)[kQ]) const;

  // A domain-face or solid-flag link (particle links are BoundaryLinks, kept as committed;
  // the rules read both through the same field names).
  struct Link {
    index_t node, partner, back;  // x, x + e_d (torus), x - e_d if fluid and inside, else -1
    index_t minus;                // x - e_d on the torus (where f_opp(d)^*(x) lies, odd view)
    T q, wall_velocity[3], wall_density;
    int group;
    std::int8_t dir;
    LinkRule rule;
  };
  // Where post-collision and incoming populations live right after the kernel just run.
  enum class View { kAaEven, kAaOdd, kReference };
  // Momentum per link group summed over one chunk of links, keyed by its first link: the
  // domain faces' and solid flags' groups in link order, the particles' force and torque exactly
  // (order-independent, ExactSum: 6 per particle group).
  struct GroupSums {
    index_t first = 0;
    std::vector<Vec3> group;
    std::vector<ExactSum> particle;
  };
  // Runs of rows [r0, r1) (rows j + N_y k) a kernel is limited to.
  using RowRuns = std::vector<std::pair<index_t, index_t>>;
  // The velocity output of a kernel (null pointers when the step does not write it).
  using VelocityOut = std::array<float*, 3>;

  // Geometry and population slots (lattice_state_impl.hpp).
  void coordinates(index_t n, int (&c)[3]) const;  // 32-bit divisions while N < 2^32
  index_t neighbour(index_t n, int dx, int dy, int dz) const;
  bool crosses_wall(index_t n, int dir) const;  // n + e_dir outside a non-periodic face
  // Coordinate t on axis a lies beyond a face that has links (not periodic, not a block side).
  bool beyond_linked_face(int a, int t) const {
    return (t < 0 && config_.has_links(2 * a)) || (t >= n_[a] && config_.has_links(2 * a + 1));
  }
  index_t population_slot(int i, index_t n) const;
  T post_collision(View v, int j, index_t y) const;
  void initialise_populations();
  [[noreturn]] void raise_guard(index_t cell);

  // Links (lattice_links_impl.hpp: building; lattice_link_rules_impl.hpp: applying).
  void rebuild_links();
  void find_solid_runs();
  int crossed_face(index_t n, int dir) const;  // face crossed by n + e_dir (priority), or -1
  Link face_or_solid_link(index_t n, int dir, int face) const;
  bool valid_particle_link(const BoundaryLink& b) const;
  [[noreturn]] void refuse_particle_link(const BoundaryLink& b) const;
  void complete_particle_link(BoundaryLink& b) const;
  template <class Fn>
  void for_particle_links(index_t k0, index_t k1, Fn&& fn) const;
  void index_moment_nodes();
  void lay_out_particle_groups();
  void finish_commit(bool reads_moments);
  template <View v>
  void compute_node_moments();
  template <View v>
  index_t wall_side_slot(const BoundaryLink& k) const;
  T wall_side_value(const BoundaryLink& k) const;
  template <View v, class L>
  bool writes_in_gather(const L& k) const;
  void apply_links(View v);
  // Links [l0, l1) of the flat order: the fixed links, then each particle group in order.
  template <View v>
  void gather_links(index_t l0, index_t l1, GroupSums& sum);
  template <View v, class L>
  void gather_link(const L& k, index_t l, int group, GroupSums& sum);
  template <View v, class L>
  T incoming(const L& k, T fd) const;
  template <View v>
  T anti_bounce_back(const Link& k, T fd) const;
  template <View v>
  T velocity_interpolated(const BoundaryLink& k, T fd) const;
  // Density and (Guo-shifted) velocity of node n from its post-collision populations.
  template <View v>
  void post_collision_moments(index_t n, T& rho, T (&u)[3]) const;
  void scatter_links();
  void add_momentum(std::vector<GroupSums>& partials);
  void split_plain_links();
  void apply_plain_links(bool even);

  // Kernels (lattice_kernels_impl.hpp).
  template <class Kernel>
  void dispatch(bool mask, bool velocity, Kernel&& kernel);
  template <bool kOdd, class RowPointers>
  int run_aa(RowPointers&& row_pointers, const VelocityOut& vel, const RowRuns* runs = nullptr);
  // AA: save solid nodes' inputs and put the rest state there (kPark), or write the saved
  // values back uncollided to the nodes' output slots (and zero their velocity).
  template <bool kOdd, bool kPark, class RowPointers>
  void fix_solids(RowPointers&& row_pointers, const VelocityOut& vel);
  // `runs`: only these rows (the overlapped exchange; null: every row).
  int run_aa_even(const VelocityOut& vel, const RowRuns* runs = nullptr);
  int run_aa_even_overlapped(const VelocityOut& vel, const SoaField& populations);
  bool overlaps_exchange() const;
  void split_rows_for_overlap();
  // An exchange after an even step (PopulationExchange::every_step): the exchange itself, with
  // the slots of the outermost halo layers that the AA pattern uses across the block's torus
  // kept as they are (wrapped_slots).
  void exchange_after_even(const SoaField& populations);
  const std::vector<index_t>& wrapped_slots();
  int run_aa_odd(const VelocityOut& vel);
  int run_reference(const VelocityOut& vel);
  void pull_stream();

  std::array<int, 3> n_;
  std::vector<index_t> wrapped_slots_;  // exchange_after_even: the kept slots (built once)
  std::vector<T> wrapped_values_;       // and their values across the exchange
  index_t stride_ = 0;                  // distance between population blocks (>= nodes_, padded)
  bool has_solid_ = false;  // any solid flag set: the reference kernel masks the collision
  struct SolidRun {
    index_t row;    // j + N_y k
    int x0, x1;     // solid nodes [x0, x1) of the row
    index_t saved;  // offset of its 19 (x1 - x0) saved values in solid_saved_
  };
  std::vector<SolidRun> solid_runs_;  // AA fix-up around the kernel
  std::vector<T> solid_saved_;        // the solid nodes' inputs during an AA kernel
  CollisionParams<T> params_;
  LineVector<T> a_, b_;
  std::vector<Link> fixed_links_;
  std::vector<LinkGroup> particle_links_;
  // Flat index of each particle group's first link (after the fixed links), and the total.
  std::vector<index_t> particle_offset_;
  // Whether a link prepared since the last checked commit uses velocity_interpolated (then
  // the commit builds the moments table).
  mutable std::atomic<bool> prepared_read_moments_{false};
  bool fuse_particle_writes_ = true;  // no anti-bounce-back link (writes_in_gather)
  // velocity_interpolated links: the nodes whose post-collision moments they read (rho, u),
  // computed once per step for all links, and a per-node row index (-1: none) to build it.
  std::vector<index_t> moment_nodes_;
  std::vector<std::array<T, 4>> node_moments_;
  std::vector<std::int32_t> moment_row_;
  std::vector<T> link_values_;       // incoming value of each link, this step
  std::vector<index_t> link_slots_;  // where it goes in a_ (-1: written in the gather)
  // Particle links: the wall-side reset value and slot (-1: none, or written in the gather).
  std::vector<T> reset_values_;
  std::vector<index_t> reset_slots_;
  // AA path: the stationary halfway bounce-back links (no-slip faces, solid flags) in compact
  // form -- a pure copy between two slots: after an even kernel a[d][x + e_d] = a[opp d][x],
  // after an odd one a[opp d][x] = a[d][x + e_d] -- with their group and direction.
  std::vector<index_t> plain_own_;       // opp(d) * S + x
  std::vector<index_t> plain_partner_;   // d * S + (x + e_d)
  std::vector<std::uint8_t> plain_key_;  // group * kQ + d
  std::vector<T> plain_values_;
  std::array<index_t, 7 * kQ> plain_counts_{};  // links per key
  std::array<Vec3, 7> plain_momentum_{};        // per face (0..5) and the solid surface (6)
  index_t bad_cell_ = -1;
  // An overlapped halo exchange: the interior rows in batches, and the halo rows.
  std::vector<RowRuns> interior_batches_;
  RowRuns halo_runs_;
};

}  // namespace rwmi::lbm
