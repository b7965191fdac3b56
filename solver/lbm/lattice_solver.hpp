#pragma once
// The precision-templated implementation behind LbmSolver (float and double instantiated in
// lattice_solver.cpp). Populations: one array of 19 SoA blocks, a_[i * N + n], holding the
// shifted values h_i = f_i - w_i.
//
// Fast path, AA pattern (Bailey et al. 2009), one array, in place:
//   even step: node x reads h_i from a[i][x], collides, writes h_i^* to a[opp(i)][x];
//   odd step:  node x reads h_i from a[opp(i)][x - e_i], collides, writes h_i^* to
//              a[i][x + e_i].
// Both kernels stream on the periodic torus; every place where that is wrong (a domain face
// that is not periodic, a solid node, a particle surface) is a boundary link, whose incoming
// population is rewritten after the kernel by its link rule (gather all, then scatter, because
// across a wall the two sides of a torus seam share storage). Solid nodes are masked out of the
// collision.
// Reference path: two lattices; collide a -> b, pull-stream b -> a, then the same link rules.
#include <vector>

#include "solver/lbm/collision.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm {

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
  void dispatch(Kernel&& kernel);
  int run_aa_even();
  int run_aa_odd();
  int run_reference();
  [[noreturn]] void raise_guard(index_t cell);

  std::array<int, 3> n_;
  CollisionParams<T> params_;
  std::vector<T> a_, b_;
  std::vector<Link> fixed_links_, links_;
  std::vector<T> link_values_;
  std::vector<Vec3> link_momentum_;  // per link, last step
  int particle_groups_ = 0;
  index_t bad_cell_ = -1;
};

}  // namespace rwmi::lbm
