#pragma once
// The precision-templated implementation behind LbmSolver (float and double instantiated in
// lattice_solver.cpp). Populations: one array of 19 SoA blocks, a_[i * S + n], holding the
// shifted values h_i = f_i - w_i. The block stride S >= N is padded so that every block starts
// on a 64-byte line and the 19 blocks start at different offsets modulo 4 KiB (otherwise, for
// power-of-two grids, all 19 streams of a kernel map onto the same few L1 sets).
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
#include <cstddef>
#include <new>
#include <utility>
#include <vector>

#include "solver/lbm/collision.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm {

// 64-byte aligned storage whose elements are left uninitialised on resize (so that the first
// write, the parallel initialisation, places the pages).
template <class T>
struct LineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlign); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const LineAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LineAllocator<U>&) const noexcept {
    return false;
  }
};

template <class T>
class LatticeSolver final : public LbmSolver {
 public:
  explicit LatticeSolver(const LbmConfig& config);
  void step() override;
  void set_solid(const std::vector<std::uint8_t>& solid) override;
  void set_link_groups(std::vector<LinkGroup> groups) override;
  double population(int i, index_t n) const override;
  void set_population(int i, index_t n, double f) override;
  void compute_moments(std::vector<double>& rho,
                       std::array<std::vector<double>, 3>& u) const override;

 private:
  struct Link {
    index_t node, partner, back;  // x, x + e_d (torus), x - e_d if fluid and inside, else -1
    T q, uw[3], rho_w;
    int group;
    std::int8_t dir;
    LinkRule rule;
  };
  // Where post-collision and incoming populations live right after the kernel just run.
  enum class View { kAaEven, kAaOdd, kReference };

  index_t neighbour(index_t n, int dx, int dy, int dz) const;
  bool crosses_wall(index_t n, int dir) const;  // n + e_dir outside a non-periodic face
  T post_collision(View v, int j, index_t y) const;
  void rebuild_links();
  void apply_links(View v);
  template <class Kernel>
  void dispatch(bool mask, Kernel&& kernel);
  template <bool kOdd, class RowPointers>
  int run_aa(RowPointers&& row_pointers);
  // AA: save solid nodes' inputs and put the rest state there (kPark), or write the saved
  // values back uncollided to the nodes' output slots.
  template <bool kOdd, bool kPark, class RowPointers>
  void fix_solids(RowPointers&& row_pointers);
  int run_aa_even();
  int run_aa_odd();
  int run_reference();
  [[noreturn]] void raise_guard(index_t cell);

  std::array<int, 3> n_;
  index_t stride_ = 0;      // distance between population blocks (>= nodes_, padded)
  bool has_solid_ = false;  // any solid flag set: the reference kernel masks the collision
  struct SolidRun {
    index_t row;    // j + N_y k
    int x0, x1;     // solid nodes [x0, x1) of the row
    index_t saved;  // offset of its 19 (x1 - x0) saved values in solid_saved_
  };
  std::vector<SolidRun> solid_runs_;  // AA fix-up around the kernel
  std::vector<T> solid_saved_;        // the solid nodes' inputs during an AA kernel
  CollisionParams<T> params_;
  std::vector<T, LineAllocator<T>> a_, b_;
  std::vector<Link> fixed_links_, links_;
  std::vector<T> link_values_;       // incoming value of each link, this step
  std::vector<index_t> link_slots_;  // where it goes in a_
  int particle_groups_ = 0;
  index_t bad_cell_ = -1;
};

}  // namespace rwmi::lbm
