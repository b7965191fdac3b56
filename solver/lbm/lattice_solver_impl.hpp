#pragma once
// Member definitions of LatticeSolver<T>; included by lattice_solver_{float,double}.cpp, one
// precision per translation unit (the kernels are many template instantiations).
#include "solver/lbm/lattice_solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <utility>

#include "solver/common/error.hpp"

namespace rwmi::lbm {
namespace detail {

inline int wrap(int i, int n) {
  return i < 0 ? i + n : (i >= n ? i - n : i);
}

// Link-rule priority where a link crosses two faces at an edge or corner: the stationary wall
// wins, then the moving wall, the inlet, the outlet.
inline int priority(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::kNoSlip:
      return 4;
    case BoundaryKind::kMovingWall:
      return 3;
    case BoundaryKind::kVelocityInlet:
      return 2;
    case BoundaryKind::kPressureOutlet:
      return 1;
    default:
      return 0;
  }
}

constexpr int kSolidGroup = 6;
constexpr int kFirstParticleGroup = 7;
// Below these sizes a step is too short for a parallel region to pay off (on a loaded
// machine its barrier costs more than the work), so the loops run on the calling thread.
constexpr index_t kSerialNodes = index_t{1} << 15;
constexpr index_t kSerialLinks = 8192;

// for_each_chunk over [0, n), or one serial chunk when the work is small.
template <class Body>
void chunks(index_t n, bool small, Body&& body) {
  if (small) {
    if (n > 0) body(index_t{0}, n);
  } else {
    for_each_chunk(n, body, 1);
  }
}

}  // namespace detail
using namespace detail;

// Block stride: a whole number of 4 KiB pages plus five 64-byte lines, so that block q starts
// at q * 320 bytes modulo 4 KiB: the 19 blocks start on distinct L1 sets (for 128-node float
// rows their +-1 row shifts too), and every block is line-aligned.
template <class T>
index_t padded_stride(index_t nodes) {
  constexpr index_t page = 4096 / sizeof(T), pad = 320 / sizeof(T);
  return (nodes + page - 1) / page * page + pad;
}

template <class T>
LatticeSolver<T>::LatticeSolver(const LbmConfig& config)
    : LbmSolver(config), n_(config.cells), stride_(padded_stride<T>(nodes_)) {
  params_ = make_collision_params<T>(config);
  a_.resize(static_cast<std::size_t>(kQ * stride_));
  if (config.streaming == Streaming::kReference) b_.resize(a_.size());
  const Vec3 u0 = Vec3(config.units.velocity_to_lattice(config.initial_velocity.x()),
                       config.units.velocity_to_lattice(config.initial_velocity.y()),
                       config.units.velocity_to_lattice(config.initial_velocity.z()));
  T h[kQ];
  for (int i = 0; i < kQ; ++i) h[i] = equilibrium_shifted<T>(i, 1.0, u0.x(), u0.y(), u0.z());
  // First touch with the kernels' row partition (pages end up where the kernels use them).
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2], nx = n_[0];
  chunks(rows, nodes_ < kSerialNodes, [&](index_t r0, index_t r1) {
    const index_t begin = r0 * nx, end = r1 == rows ? stride_ : r1 * nx;  // pads: last chunk
    for (int i = 0; i < kQ; ++i) {
      std::fill(a_.begin() + i * stride_ + begin, a_.begin() + i * stride_ + end, h[i]);
      if (!b_.empty())
        std::fill(b_.begin() + i * stride_ + begin, b_.begin() + i * stride_ + end, T(0));
    }
  });
  rebuild_links();
}

template <class T>
index_t LatticeSolver<T>::neighbour(index_t n, int dx, int dy, int dz) const {
  const index_t nx = n_[0], ny = n_[1];
  const int i = static_cast<int>(n % nx), j = static_cast<int>((n / nx) % ny),
            k = static_cast<int>(n / (nx * ny));
  return wrap(i + dx, n_[0]) + nx * (wrap(j + dy, n_[1]) + ny * wrap(k + dz, n_[2]));
}

template <class T>
bool LatticeSolver<T>::crosses_wall(index_t n, int dir) const {
  const index_t nx = n_[0], ny = n_[1];
  const int c[3] = {static_cast<int>(n % nx), static_cast<int>((n / nx) % ny),
                    static_cast<int>(n / (nx * ny))};
  for (int a = 0; a < 3; ++a) {
    const int t = c[a] + kE[dir][a];
    if (!config_.periodic(a) && (t < 0 || t >= n_[a])) return true;
  }
  return false;
}

// ---------------------------------------------------------------- population access

template <class T>
double LatticeSolver<T>::population(int i, index_t n) const {
  const bool swapped = config_.streaming == Streaming::kFast && (steps_ & 1);
  const index_t at =
      swapped ? kOpp[i] * stride_ + neighbour(n, -kE[i][0], -kE[i][1], -kE[i][2]) : i * stride_ + n;
  return static_cast<double>(a_[at]) + kW[i];
}

template <class T>
void LatticeSolver<T>::set_population(int i, index_t n, double f) {
  const bool swapped = config_.streaming == Streaming::kFast && (steps_ & 1);
  const index_t at =
      swapped ? kOpp[i] * stride_ + neighbour(n, -kE[i][0], -kE[i][1], -kE[i][2]) : i * stride_ + n;
  a_[at] = static_cast<T>(f - kW[i]);
}

template <class T>
void LatticeSolver<T>::compute_moments(std::vector<double>& rho,
                                       std::array<std::vector<double>, 3>& u) const {
  rho.resize(nodes_);
  for (auto& c : u) c.resize(nodes_);
  for_each_cell(nodes_, [&](index_t n) {
    if (solid_[n]) {
      rho[n] = 1.0;
      u[0][n] = u[1][n] = u[2][n] = 0.0;
      return;
    }
    double r = 0, j[3] = {0, 0, 0};
    for (int i = 0; i < kQ; ++i) {
      const double f = population(i, n);
      r += f;
      for (int a = 0; a < 3; ++a) j[a] += kE[i][a] * f;
    }
    rho[n] = r;
    for (int a = 0; a < 3; ++a) u[a][n] = (j[a] + 0.5 * force_lb_[a]) / r;
  });
}

// Post-collision population f_j^*(y) (shifted) right after the kernel of the given view has
// run. The incoming f_i(x) lives at a[opp i][x - e_i] after an AA even kernel, else at a[i][x].
template <class T>
T LatticeSolver<T>::post_collision(View v, int j, index_t y) const {
  switch (v) {
    case View::kAaEven:
      return a_[kOpp[j] * stride_ + y];
    case View::kAaOdd:
      return a_[j * stride_ + neighbour(y, kE[j][0], kE[j][1], kE[j][2])];
    default:
      return b_[j * stride_ + y];
  }
}

// ---------------------------------------------------------------- links

template <class T>
void LatticeSolver<T>::rebuild_links() {
  if (solid_.size() != static_cast<std::size_t>(nodes_)) solid_.assign(nodes_, 0);
  // Runs of solid nodes along x; the row ends x = 0 and N_x - 1 (x-wrapped in the odd step)
  // are runs of their own.
  solid_runs_.clear();
  index_t saved = 0;
  const int nx = n_[0];
  for (index_t r = 0; r < nodes_ / nx; ++r)
    for (int x = 0; x < nx;) {
      if (!solid_[r * nx + x]) {
        ++x;
        continue;
      }
      int end = x + 1;
      if (x > 0)
        while (end < nx - 1 && solid_[r * nx + end]) ++end;
      solid_runs_.push_back({r, x, end, saved});
      saved += static_cast<index_t>(kQ) * (end - x);
      x = end;
    }
  solid_saved_.resize(static_cast<std::size_t>(saved));
  has_solid_ = saved > 0;
  fixed_links_.clear();
  const auto& u = config_.units;
  for (index_t n = 0; n < nodes_; ++n) {
    if (solid_[n]) continue;
    const int c[3] = {static_cast<int>(n % n_[0]), static_cast<int>((n / n_[0]) % n_[1]),
                      static_cast<int>(n / (static_cast<index_t>(n_[0]) * n_[1]))};
    for (int d = 1; d < kQ; ++d) {
      int face = -1;
      for (int a = 0; a < 3; ++a) {
        const int t = c[a] + kE[d][a];
        if (config_.periodic(a) || (t >= 0 && t < n_[a])) continue;
        const int f = 2 * a + (t < 0 ? 0 : 1);
        if (face < 0 || priority(config_.faces[f].kind) > priority(config_.faces[face].kind))
          face = f;
      }
      const index_t partner = neighbour(n, kE[d][0], kE[d][1], kE[d][2]);
      if (face < 0 && !solid_[partner]) continue;
      Link l{};
      l.node = n;
      l.partner = partner;
      const index_t back = neighbour(n, -kE[d][0], -kE[d][1], -kE[d][2]);
      l.back = (crosses_wall(n, kOpp[d]) || solid_[back]) ? -1 : back;
      l.q = T(0.5);
      l.dir = static_cast<std::int8_t>(d);
      l.rho_w = T(1);
      l.rule = LinkRule::kBounceBack;
      l.group = kSolidGroup;
      if (face >= 0) {
        const FaceBoundary& b = config_.faces[face];
        l.group = face;
        if (b.kind == BoundaryKind::kMovingWall || b.kind == BoundaryKind::kVelocityInlet)
          for (int a = 0; a < 3; ++a)
            l.uw[a] = static_cast<T>(u.velocity_to_lattice(b.velocity[a]));
        if (b.kind == BoundaryKind::kPressureOutlet) {
          l.rule = LinkRule::kAntiBounceBack;
          l.rho_w = static_cast<T>(1.0 + b.pressure / u.pressure_to_si(1.0) / kCs2);
        }
      }
      fixed_links_.push_back(l);
    }
  }
  // Direction-major order: consecutive links then walk one population block at a constant
  // stride (a face's nodes), which the hardware prefetchers follow; node-major order would
  // jump between five blocks at every link.
  std::stable_sort(fixed_links_.begin(), fixed_links_.end(),
                   [](const Link& a, const Link& b) { return a.dir < b.dir; });
  links_ = fixed_links_;
  particle_groups_ = 0;
  group_momentum_.clear();
}

template <class T>
void LatticeSolver<T>::set_solid(const std::vector<std::uint8_t>& solid) {
  if (solid.size() != static_cast<std::size_t>(nodes_))
    throw InputError("fluid.solid", std::to_string(solid.size()) + " flags",
                     std::to_string(nodes_) + " flags, one per node");
  solid_ = solid;
  rebuild_links();
}

template <class T>
void LatticeSolver<T>::set_link_groups(std::vector<LinkGroup> groups) {
  links_ = fixed_links_;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const BoundaryLink& b : groups[g].links) {
      if (b.node < 0 || b.node >= nodes_ || b.dir < 1 || b.dir >= kQ || !(b.q > 0 && b.q <= 1))
        throw InputError("coupling.links",
                         "node " + std::to_string(b.node) + " dir " + std::to_string(b.dir) +
                             " q " + format_number(b.q),
                         "node in [0, N), dir in 1..18, q in (0, 1]");
      Link l{};
      l.node = b.node;
      l.dir = static_cast<std::int8_t>(b.dir);
      l.partner = neighbour(b.node, kE[b.dir][0], kE[b.dir][1], kE[b.dir][2]);
      const index_t back = neighbour(b.node, -kE[b.dir][0], -kE[b.dir][1], -kE[b.dir][2]);
      l.back = (crosses_wall(b.node, kOpp[b.dir]) || solid_[back]) ? -1 : back;
      l.q = static_cast<T>(b.q);
      for (int a = 0; a < 3; ++a) l.uw[a] = static_cast<T>(b.wall_velocity[a]);
      l.rho_w = static_cast<T>(b.wall_density);
      l.rule = b.rule;
      l.group = kFirstParticleGroup + static_cast<int>(g);
      links_.push_back(l);
    }
  }
  particle_groups_ = static_cast<int>(groups.size());
  group_momentum_.assign(groups.size(), Vec3::Zero());
}

template <class T>
void LatticeSolver<T>::apply_links(View view) {
  const index_t count = static_cast<index_t>(links_.size());
  link_values_.resize(count);
  link_slots_.resize(count);
  // Momentum per group: summed per chunk in link order, then over the chunks in order
  // (deterministic for a given thread count).
  const int groups = kFirstParticleGroup + particle_groups_;
  std::mutex partial_lock;
  std::vector<std::pair<index_t, std::vector<Vec3>>> partials;  // (first link, sum per group)
  const T half_force[3] = {T(0.5) * params_.force[0], T(0.5) * params_.force[1],
                           T(0.5) * params_.force[2]};
  // Gather: every rule reads post-collision values only, so all reads precede all writes.
  // Compiled once per view (the view picks the slots read).
  const bool few = count < kSerialLinks;
  auto gather = [&](auto view_tag) {
    constexpr View v = decltype(view_tag)::value;
    chunks(count, few, [&](index_t l0, index_t l1) {
      std::vector<Vec3> sum(groups, Vec3::Zero());
      for (index_t l = l0; l < l1; ++l) {
        const Link& k = links_[l];
        const int d = k.dir, o = kOpp[d];
        const T w = T(kW[d]);
        const T eu_w = T(kE[d][0]) * k.uw[0] + T(kE[d][1]) * k.uw[1] + T(kE[d][2]) * k.uw[2];
        const T moving = T(6) * w * eu_w;
        // f_d^*(x) and the incoming slot without index arithmetic: x + e_d is the stored partner.
        const T fd = v == View::kAaEven  ? a_[o * stride_ + k.node]
                     : v == View::kAaOdd ? a_[d * stride_ + k.partner]
                                         : b_[d * stride_ + k.node];
        T in;
        switch (k.rule) {
          case LinkRule::kBounceBack:
            in = fd - moving;
            break;
          case LinkRule::kInterpolated:
            if (k.q < T(0.5) && k.back >= 0)
              in = T(2) * k.q * fd + (T(1) - T(2) * k.q) * post_collision(v, d, k.back) - moving;
            else if (k.q >= T(0.5))
              in =
                  (fd + (T(2) * k.q - T(1)) * post_collision(v, o, k.node) - moving) / (T(2) * k.q);
            else
              in = fd - moving;
            break;
          default: {  // anti-bounce-back with the node's own density-free velocity
            T rho = 1, j[3] = {0, 0, 0};
            for (int i = 0; i < kQ; ++i) {
              const T f = post_collision(v, i, k.node);
              rho += f;
              for (int a = 0; a < 3; ++a) j[a] += T(kE[i][a]) * f;
            }
            const T ux = (j[0] - half_force[0]) / rho, uy = (j[1] - half_force[1]) / rho,
                    uz = (j[2] - half_force[2]) / rho;
            const T eu = T(kE[d][0]) * ux + T(kE[d][1]) * uy + T(kE[d][2]) * uz;
            const T u2 = ux * ux + uy * uy + uz * uz;
            in = -fd - T(2) * w + T(2) * w * k.rho_w * (T(1) + T(4.5) * eu * eu - T(1.5) * u2);
          }
        }
        link_values_[l] = in;
        // The incoming slot f_opp(d)(x): a[d][x + e_d] after an even step, else a[opp d][x].
        link_slots_[l] = v == View::kAaEven ? d * stride_ + k.partner : o * stride_ + k.node;
        const double f_out = double(fd) + kW[d], f_in = double(in) + kW[d];
        Vec3& dp = sum[k.group];
        for (int a = 0; a < 3; ++a)
          dp[a] += (kE[d][a] - double(k.uw[a])) * f_out + (kE[d][a] + double(k.uw[a])) * f_in;
      }
      const std::lock_guard<std::mutex> hold(partial_lock);
      partials.emplace_back(l0, std::move(sum));
    });
  };
  switch (view) {
    case View::kAaEven:
      gather(std::integral_constant<View, View::kAaEven>{});
      break;
    case View::kAaOdd:
      gather(std::integral_constant<View, View::kAaOdd>{});
      break;
    default:
      gather(std::integral_constant<View, View::kReference>{});
  }
  // Scatter.
  T* a = a_.data();
  chunks(count, few, [&](index_t l0, index_t l1) {
    for (index_t l = l0; l < l1; ++l) a[link_slots_[l]] = link_values_[l];
  });
  std::sort(partials.begin(), partials.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& m : wall_momentum_) m.setZero();
  for (auto& m : group_momentum_) m.setZero();
  for (const auto& part : partials)
    for (int g = 0; g < groups; ++g) {
      if (g < kFirstParticleGroup)
        wall_momentum_[g] += part.second[g];
      else
        group_momentum_[g - kFirstParticleGroup] += part.second[g];
    }
}

// ---------------------------------------------------------------- kernels

// Calls kernel(op, smagorinsky, mask) with std::integral_constant tags for the run-time
// configuration (mask: collide only fluid nodes), so that each combination is a separately
// compiled kernel.
template <class T>
template <class Kernel>
void LatticeSolver<T>::dispatch(bool mask, Kernel&& kernel) {
  const bool smag = config_.smagorinsky > 0;
  auto by_mask = [&](auto op, auto sm) {
    if (mask)
      kernel(op, sm, std::true_type{});
    else
      kernel(op, sm, std::false_type{});
  };
  auto by_smag = [&](auto op) {
    if (smag)
      by_mask(op, std::true_type{});
    else
      by_mask(op, std::false_type{});
  };
  switch (config_.collision) {
    case Collision::kBgk:
      by_smag(std::integral_constant<Collision, Collision::kBgk>{});
      break;
    case Collision::kTrt:
      by_smag(std::integral_constant<Collision, Collision::kTrt>{});
      break;
    default:
      by_smag(std::integral_constant<Collision, Collision::kRegularized>{});
  }
}

// Shared bookkeeping of the guard: count of failing nodes and one failing cell.
struct GuardTally {
  std::atomic<long> bad{0};
  std::atomic<index_t> cell{-1};
  void report(long count, index_t first_cell) {
    if (count == 0) return;
    bad += count;
    index_t expected = -1;
    cell.compare_exchange_strong(expected, first_cell);
  }
};

template <class T, Collision kOp, bool kSmag, bool kMask>
[[gnu::always_inline]] inline int collide_masked(T (&h)[kQ], const CollisionParams<T>& p,
                                                 bool solid) {
  if constexpr (kMask) {
    // A solid node keeps its populations and never fails the guard (reference kernel only;
    // the AA kernels handle solid nodes around the kernel, see fix_solids).
    T keep[kQ];
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) keep[q] = h[q];
    const int bad = collide_node<kOp, kSmag>(h, p);
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) h[q] = solid ? keep[q] : h[q];
    return bad & !solid;
  } else {
    (void)solid;
    return collide_node<kOp, kSmag>(h, p);
  }
}

// Guard result of a run of nodes: how many failed, and the first failing x (end if none).
struct RowGuard {
  int bad = 0;
  int first_x = 0;
};

// The one AA kernel, for both phases: node x of a row loads h_q from p[q][x], collides, and
// stores h_q^* to p[opp q][x].
//   even step: p[q] = a[q] + row, so h_q^* goes to a[opp q][x];
//   odd step:  p[q] = a[opp q] + row(y - e_q) - e_q.x, so h_q comes from a[opp q][x - e_q] and
//              h_q^* goes to p[opp q][x] = a[q][x + e_q].
// In both phases a node reads and writes the same 19 slots and no two nodes share a slot, so
// the x iterations are independent (ivdep: the 19 row pointers alias one array). No solid
// mask here: a per-node blend keeps GCC from vectorising the loop (fix_solids instead).
template <class T, Collision kOp, bool kSmag>
[[gnu::always_inline]] inline RowGuard collide_row(T* const (&p)[kQ], int x0, int x1,
                                                   const CollisionParams<T>& params) {
  int bad = 0, first = x1;
#pragma GCC ivdep
  for (int x = x0; x < x1; ++x) {
    T h[kQ];
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) h[q] = p[q][x];
    const int b = collide_node<kOp, kSmag>(h, params);
    bad += b;
    first = std::min(first, b ? x : x1);
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) p[kOpp[q]][x] = h[q];
  }
  return {bad, first};
}

template <class T>
int LatticeSolver<T>::run_aa_even() {
  return run_aa<false>([&](index_t r, T*(&p)[kQ]) {
    for (int q = 0; q < kQ; ++q) p[q] = a_.data() + q * stride_ + r * n_[0];
  });
}

template <class T>
int LatticeSolver<T>::run_aa_odd() {
  const index_t ny = n_[1], nx = n_[0];
  return run_aa<true>([&](index_t r, T*(&p)[kQ]) {
    const int j = static_cast<int>(r % ny), k = static_cast<int>(r / ny);
    for (int q = 0; q < kQ; ++q) {
      const index_t rs = wrap(j - kE[q][1], n_[1]) + ny * wrap(k - kE[q][2], n_[2]);
      p[q] = a_.data() + kOpp[q] * stride_ + rs * nx - kE[q][0];
    }
  });
}

// Runs the AA kernel over all rows; row_pointers(r, p) sets the 19 pointers of row r for the
// phase. Only the odd phase wraps in x: its two row end nodes use pointers shifted so that the
// interior's x - e_q becomes wrap(x - e_q) (and x + e_q of the stores wrap(x + e_q)).
template <class T>
template <bool kOdd, class RowPointers>
int LatticeSolver<T>::run_aa(RowPointers&& row_pointers) {
  GuardTally tally;
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2];
  const int nx = n_[0];
  const CollisionParams<T> params = params_;
  fix_solids<kOdd, true>(row_pointers);
  dispatch(false, [&](auto op, auto sm, auto mk) {
    constexpr Collision kOp = decltype(op)::value;
    constexpr bool kSmag = decltype(sm)::value;
    if constexpr (!decltype(mk)::value)  // never masked (fix_solids); saves compiling it
      chunks(rows, nodes_ < kSerialNodes, [&](index_t r0, index_t r1) {
        long bad = 0;
        index_t first = -1;
        for (index_t r = r0; r < r1; ++r) {
          T* p[kQ];
          row_pointers(r, p);
          auto tally_row = [&](RowGuard g) {
            if (g.bad && first < 0) first = r * nx + g.first_x;
            bad += g.bad;
          };
          if constexpr (!kOdd) {
            tally_row(collide_row<T, kOp, kSmag>(p, 0, nx, params));
          } else {
            // Interior without x wrap, then the two ends with x - e_q wrapped.
            tally_row(collide_row<T, kOp, kSmag>(p, 1, nx - 1, params));
            for (int x = 0; x < nx; x += std::max(nx - 1, 1)) {  // x = 0 and nx - 1 if distinct
              T* e[kQ];
              for (int q = 0; q < kQ; ++q) e[q] = p[q] + (wrap(x - kE[q][0], nx) + kE[q][0] - x);
              tally_row(collide_row<T, kOp, kSmag>(e, x, x + 1, params));
            }
          }
        }
        tally.report(bad, first);
      });
  });
  fix_solids<kOdd, false>(row_pointers);
  bad_cell_ = tally.cell;
  return static_cast<int>(std::min<long>(tally.bad, 1 << 30));
}

// Solid nodes in the AA kernels: instead of a masked collision (a blend per node, which GCC
// leaves scalar), the unmasked vectorised kernel runs over every node, and solid nodes are
// fixed up around it, run by run along x with the kernel's own row pointers: before the
// kernel, the 19 values a solid node reads (p[q][x]) are saved and replaced by the rest state
// (h = 0: rho = 1, u = 0, so the guard never fires there); after it, the saved values are
// written uncollided to the slots the node writes (p[opp q][x]) -- exactly what the masked
// kernel does. A node's 19 read slots are its 19 write slots and no other node's, so nothing
// else sees the placeholder.
template <class T>
template <bool kOdd, bool kPark, class RowPointers>
void LatticeSolver<T>::fix_solids(RowPointers&& row_pointers) {
  const index_t count = static_cast<index_t>(solid_runs_.size());
  const int nx = n_[0];
  chunks(count, count < kSerialNodes / 64, [&](index_t s0, index_t s1) {
    for (index_t s = s0; s < s1; ++s) {
      const SolidRun& run = solid_runs_[s];
      T* p[kQ];
      row_pointers(run.row, p);
      if (kOdd && (run.x0 == 0 || run.x1 == nx))  // a one-node run at a wrapped row end
        for (int q = 0; q < kQ; ++q) p[q] += wrap(run.x0 - kE[q][0], nx) + kE[q][0] - run.x0;
      const int len = run.x1 - run.x0;
      T* saved = solid_saved_.data() + run.saved - run.x0;
      for (int q = 0; q < kQ; ++q, saved += len) {
        if constexpr (kPark) {
          T* __restrict in = p[q];
          for (int x = run.x0; x < run.x1; ++x) {
            saved[x] = in[x];
            in[x] = T(0);
          }
        } else {
          T* __restrict out = p[kOpp[q]];
          for (int x = run.x0; x < run.x1; ++x) out[x] = saved[x];
        }
      }
    }
  });
}

// Readable two-lattice reference: collide a -> b node by node, then pull b -> a.
template <class T>
int LatticeSolver<T>::run_reference() {
  GuardTally tally;
  const index_t stride = stride_;
  const CollisionParams<T> p = params_;
  dispatch(has_solid_, [&](auto op, auto sm, auto mk) {
    constexpr Collision kOp = decltype(op)::value;
    constexpr bool kSmag = decltype(sm)::value, kMask = decltype(mk)::value;
    chunks(nodes_, nodes_ < kSerialNodes, [&](index_t n0, index_t n1) {
      long bad = 0;
      index_t first = -1;
      for (index_t n = n0; n < n1; ++n) {
        T h[kQ];
        for (int q = 0; q < kQ; ++q) h[q] = a_[q * stride + n];
        const int b = collide_masked<T, kOp, kSmag, kMask>(h, p, kMask && solid_[n]);
        for (int q = 0; q < kQ; ++q) b_[q * stride + n] = h[q];
        if (b && first < 0) first = n;
        bad += b;
      }
      tally.report(bad, first);
    });
  });
  // Pull streaming: f_q(x) = f_q^*(x - e_q), periodic on the torus (links fix the rest).
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2], nx = n_[0], ny = n_[1];
  chunks(rows, nodes_ < kSerialNodes, [&](index_t r0, index_t r1) {
    for (index_t r = r0; r < r1; ++r) {
      const int j = static_cast<int>(r % ny), k = static_cast<int>(r / ny);
      for (int i = 0; i < n_[0]; ++i)
        for (int q = 0; q < kQ; ++q) {
          const index_t from = wrap(i - kE[q][0], n_[0]) +
                               nx * (wrap(j - kE[q][1], n_[1]) + ny * wrap(k - kE[q][2], n_[2]));
          a_[q * stride + r * nx + i] = b_[q * stride + from];
        }
    }
  });
  bad_cell_ = tally.cell;
  return static_cast<int>(std::min<long>(tally.bad, 1 << 30));
}

template <class T>
void LatticeSolver<T>::step() {
  int bad;
  if (config_.streaming == Streaming::kReference) {
    bad = run_reference();
    apply_links(View::kReference);
  } else if ((steps_ & 1) == 0) {
    bad = run_aa_even();
    apply_links(View::kAaEven);
  } else {
    bad = run_aa_odd();
    apply_links(View::kAaOdd);
  }
  ++steps_;
  if (bad) raise_guard(bad_cell_);
}

// Names the failing cell (found inside the kernel) and what is wrong there now.
template <class T>
void LatticeSolver<T>::raise_guard(index_t cell) {
  double rho = 0;
  Vec3 u = Vec3::Zero();
  moments(cell, rho, u);
  const int i = static_cast<int>(cell % n_[0]), j = static_cast<int>((cell / n_[0]) % n_[1]),
            k = static_cast<int>(cell / (static_cast<index_t>(n_[0]) * n_[1]));
  const double h = config_.units.dx;
  const std::string where = "cell (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                            std::to_string(k) + ") at (" + format_number((i + 0.5) * h) + ", " +
                            format_number((j + 0.5) * h) + ", " + format_number((k + 0.5) * h) +
                            ") m from the domain minimum";
  const double mach = u.norm() / std::sqrt(kCs2);
  const std::string what = !std::isfinite(rho) || !u.allFinite()
                               ? "NaN in the fluid state"
                               : "non-positive density or Mach above numerics.mach_limit = " +
                                     format_number(config_.mach_limit) +
                                     " (after the step: density " + format_number(rho) + ", Mach " +
                                     format_number(mach) + ")";
  throw NumericalError(steps_, "lbm " + where, what,
                       "reduce numerics.dt (lower Mach), use numerics.collision = "
                       "\"regularized\", add numerics.smagorinsky, or refine numerics.dx");
}

}  // namespace rwmi::lbm
