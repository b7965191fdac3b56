#pragma once
// LatticeSolver<T> members: boundary links (boundary_links.hpp) -- building them from the
// domain faces, the solid flags and the particle coupling, and applying their rules after each
// kernel with the momentum exchange. Included by lattice_solver_{float,double}.cpp only.
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

#include "solver/common/error.hpp"
#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {
namespace detail {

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

// Momentum groups: the six domain faces (0..5), the solid-flag surface, then the particles.
constexpr int kSolidGroup = 6;
constexpr int kFirstParticleGroup = 7;

}  // namespace detail

// ---------------------------------------------------------------- building links

template <class T>
void LatticeSolver<T>::rebuild_links() {
  if (solid_.size() != static_cast<std::size_t>(nodes_)) solid_.assign(nodes_, 0);
  find_solid_runs();
  fixed_links_.clear();
  for (index_t n = 0; n < nodes_; ++n) {
    if (solid_[n]) continue;
    for (int d = 1; d < kQ; ++d) {
      const int face = crossed_face(n, d);
      if (face < 0 && !solid_[neighbour(n, kE[d][0], kE[d][1], kE[d][2])]) continue;
      fixed_links_.push_back(face_or_solid_link(n, d, face));
    }
  }
  // Direction-major order: consecutive links then walk one population block at a constant
  // stride (a face's nodes), which the hardware prefetchers follow; node-major order would
  // jump between five blocks at every link.
  std::stable_sort(fixed_links_.begin(), fixed_links_.end(),
                   [](const Link& a, const Link& b) { return a.dir < b.dir; });
  split_plain_links();
  fuse_particle_writes_ = std::none_of(fixed_links_.begin(), fixed_links_.end(), [](const Link& l) {
    return l.rule == LinkRule::kAntiBounceBack;
  });
  particle_links_.clear();
  commit_link_groups();
}

// Runs of solid nodes along x; the row ends x = 0 and N_x - 1 (x-wrapped in the odd step) are
// runs of their own.
template <class T>
void LatticeSolver<T>::find_solid_runs() {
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
}

template <class T>
int LatticeSolver<T>::crossed_face(index_t n, int dir) const {
  const int c[3] = {static_cast<int>(n % n_[0]), static_cast<int>((n / n_[0]) % n_[1]),
                    static_cast<int>(n / (static_cast<index_t>(n_[0]) * n_[1]))};
  int face = -1;
  for (int a = 0; a < 3; ++a) {
    const int t = c[a] + kE[dir][a];
    if (config_.periodic(a) || (t >= 0 && t < n_[a])) continue;
    const int f = 2 * a + (t < 0 ? 0 : 1);
    if (face < 0 ||
        detail::priority(config_.faces[f].kind) > detail::priority(config_.faces[face].kind))
      face = f;
  }
  return face;
}

// The link of fluid node n in direction dir into a domain face (face >= 0) or a solid node.
template <class T>
typename LatticeSolver<T>::Link LatticeSolver<T>::face_or_solid_link(index_t n, int dir,
                                                                     int face) const {
  Link l{};
  l.node = n;
  l.partner = neighbour(n, kE[dir][0], kE[dir][1], kE[dir][2]);
  const index_t back = neighbour(n, -kE[dir][0], -kE[dir][1], -kE[dir][2]);
  l.back = (crosses_wall(n, kOpp[dir]) || solid_[back]) ? -1 : back;
  l.minus = back;
  l.q = T(0.5);
  l.dir = static_cast<std::int8_t>(dir);
  l.wall_density = T(1);
  l.rule = LinkRule::kBounceBack;
  l.group = detail::kSolidGroup;
  if (face < 0) return l;
  const FaceCondition& b = config_.faces[face];
  const auto& u = config_.units;
  l.group = face;
  if (b.kind == BoundaryKind::kMovingWall || b.kind == BoundaryKind::kVelocityInlet)
    for (int a = 0; a < 3; ++a)
      l.wall_velocity[a] = static_cast<T>(u.velocity_to_lattice(b.velocity[a]));
  if (b.kind == BoundaryKind::kPressureOutlet) {
    l.rule = LinkRule::kAntiBounceBack;
    l.wall_density = static_cast<T>(1.0 + b.pressure / u.pressure_to_si(1.0) / kCs2);
  }
  return l;
}

template <class T>
void LatticeSolver<T>::set_solid(const std::vector<std::uint8_t>& solid) {
  if (solid.size() != static_cast<std::size_t>(nodes_))
    throw InputError("fluid.solid", std::to_string(solid.size()) + " flags",
                     std::to_string(nodes_) + " flags, one per node");
  solid_ = solid;
  rebuild_links();
  state_changed();  // solid nodes now report rho0 and zero velocity
}

template <class T>
bool LatticeSolver<T>::valid_particle_link(const BoundaryLink& b) const {
  return b.node >= 0 && b.node < nodes_ && b.dir >= 1 && b.dir < kQ && b.q > 0 && b.q <= 1 &&
         b.partner < nodes_ && b.minus < nodes_;
}

template <class T>
void LatticeSolver<T>::refuse_particle_link(const BoundaryLink& b) const {
  throw InputError("coupling.links",
                   "node " + std::to_string(b.node) + " dir " + std::to_string(b.dir) + " q " +
                       format_number(b.q),
                   "node in [0, N), dir in 1..18, q in (0, 1]");
}

// Calls fn(g, j0, j1) for the pieces [j0, j1) of particle group g that make up particle links
// [k0, k1) of the flat order (k counted from the first particle link).
template <class T>
template <class Fn>
void LatticeSolver<T>::for_particle_links(index_t k0, index_t k1, Fn&& fn) const {
  const index_t base = particle_offset_[0], groups = static_cast<index_t>(particle_links_.size());
  index_t g = std::upper_bound(particle_offset_.begin(), particle_offset_.end(), base + k0) -
              particle_offset_.begin() - 1;
  for (; g < groups && particle_offset_[g] < base + k1; ++g) {
    const index_t j0 = std::max(base + k0, particle_offset_[g]) - particle_offset_[g];
    const index_t j1 = std::min(base + k1, particle_offset_[g + 1]) - particle_offset_[g];
    if (j0 < j1) fn(g, j0, j1);
  }
}

// The fields a valid link leaves to the solver: x + e_d and x - e_d on the torus where the
// caller did not give them (decoded from the coordinates), and the second fluid node.
template <class T>
void LatticeSolver<T>::complete_particle_link(BoundaryLink& b) const {
  b.moment_node = b.moment_back = -1;
  if (b.partner >= 0 && b.minus >= 0) {  // given by the caller, inside the domain
    b.back = (!b.second_node || solid_[b.minus]) ? -1 : b.minus;
    return;
  }
  using detail::wrap;
  const index_t nx = n_[0], ny = n_[1];
  int c[3];
  coordinates(b.node, c);
  int fwd[3], bwd[3];
  bool back_outside = false;
  for (int a = 0; a < 3; ++a) {
    fwd[a] = wrap(c[a] + kE[b.dir][a], n_[a]);
    const int t = c[a] - kE[b.dir][a];
    back_outside = back_outside || (!config_.periodic(a) && (t < 0 || t >= n_[a]));
    bwd[a] = wrap(t, n_[a]);
  }
  b.partner = fwd[0] + nx * (fwd[1] + ny * static_cast<index_t>(fwd[2]));
  b.minus = bwd[0] + nx * (bwd[1] + ny * static_cast<index_t>(bwd[2]));
  b.back = (!b.second_node || back_outside || solid_[b.minus]) ? -1 : b.minus;
}

template <class T>
void LatticeSolver<T>::set_link_groups(const std::vector<LinkGroup>& groups) {
  for (const LinkGroup& group : groups)
    for (const BoundaryLink& b : group.links)
      if (!valid_particle_link(b)) refuse_particle_link(b);
  particle_links_ = groups;
  commit_link_groups();
}

// Checks every particle link (in parallel, then the first bad one is named from the calling
// thread), completes it, and lays the groups out after the fixed links in one flat order.
template <class T>
void LatticeSolver<T>::commit_link_groups() {
  const index_t groups = static_cast<index_t>(particle_links_.size());
  particle_offset_.assign(groups + 1, static_cast<index_t>(fixed_links_.size()));
  for (index_t g = 0; g < groups; ++g)
    particle_offset_[g + 1] =
        particle_offset_[g] + static_cast<index_t>(particle_links_[g].links.size());
  const index_t count = particle_offset_.back() - particle_offset_[0];
  std::atomic<bool> any_bad{false}, reads_moments{false};
  detail::chunks(count, count < detail::kSerialLinks, [&](index_t k0, index_t k1) {
    bool bad = false, moments = false;
    for_particle_links(k0, k1, [&](index_t g, index_t j0, index_t j1) {
      for (index_t j = j0; j < j1 && !bad; ++j) {
        BoundaryLink& b = particle_links_[g].links[j];
        bad = !valid_particle_link(b);
        if (!bad) complete_particle_link(b);
        moments = moments || b.rule == LinkRule::kVelocityInterpolated;
      }
    });
    if (bad) any_bad = true;
    if (moments) reads_moments = true;
  });
  if (any_bad) {
    BoundaryLink refused;
    for (const LinkGroup& group : particle_links_)
      for (const BoundaryLink& b : group.links)
        if (!valid_particle_link(b)) refused = b;
    particle_links_.clear();
    commit_link_groups();
    refuse_particle_link(refused);
  }
  moment_nodes_.clear();
  if (reads_moments) index_moment_nodes();
  group_momentum_.assign(groups, Vec3::Zero());
  group_torque_.assign(groups, Vec3::Zero());
}

// The distinct nodes the velocity_interpolated links read (x and x - e_d), each given a row of
// node_moments_ (a per-node index, reset afterwards, so the cost is per link).
template <class T>
void LatticeSolver<T>::index_moment_nodes() {
  if (moment_row_.size() != static_cast<std::size_t>(nodes_)) moment_row_.assign(nodes_, -1);
  auto row = [&](index_t n) {
    if (n < 0) return std::int32_t{-1};
    if (moment_row_[n] < 0) {
      moment_row_[n] = static_cast<std::int32_t>(moment_nodes_.size());
      moment_nodes_.push_back(n);
    }
    return moment_row_[n];
  };
  for (LinkGroup& group : particle_links_)
    for (BoundaryLink& k : group.links) {
      if (k.rule != LinkRule::kVelocityInterpolated) continue;
      k.moment_node = row(k.node);
      k.moment_back = row(k.back);
    }
  for (const index_t n : moment_nodes_) moment_row_[n] = -1;
  node_moments_.resize(moment_nodes_.size());
}

template <class T>
template <typename LatticeSolver<T>::View v>
void LatticeSolver<T>::compute_node_moments() {
  const index_t count = static_cast<index_t>(moment_nodes_.size());
  detail::chunks(count, count < detail::kSerialLinks / 4, [&](index_t r0, index_t r1) {
    for (index_t r = r0; r < r1; ++r) {
      T rho, u[3];
      post_collision_moments<v>(moment_nodes_[r], rho, u);
      node_moments_[r] = {rho, u[0], u[1], u[2]};
    }
  });
}

// The wall-side reset of particle link k: f_d at the solid node x + e_d (the population the
// fluid node streamed into the body) becomes the equilibrium at density 1 and the wall
// velocity, so that the node behind a moving wall follows the body's rigid motion. Its slot:
// a[opp d][x] after an even kernel, a[d][x + e_d] otherwise. Written with the scatter (no link
// reads it: writes_in_gather), or in the gather itself.
template <class T>
template <typename LatticeSolver<T>::View v>
index_t LatticeSolver<T>::wall_side_slot(const BoundaryLink& k) const {
  return v == View::kAaEven ? kOpp[k.dir] * stride_ + k.node : k.dir * stride_ + k.partner;
}

template <class T>
T LatticeSolver<T>::wall_side_value(const BoundaryLink& k) const {
  return equilibrium_shifted<T>(k.dir, 1.0, k.wall_velocity[0] - 0.5 * force_lb_[0],
                                k.wall_velocity[1] - 0.5 * force_lb_[1],
                                k.wall_velocity[2] - 0.5 * force_lb_[2]);
}

// Whether particle link k writes its incoming value and its wall-side reset during the gather,
// without the two-phase buffer. Safe when x - e_d is fluid (k.back >= 0): then no other link
// reads either slot -- the only readers of a[d][x + e_d] and of f_d^*(x)'s slot besides k are
// the opposite link (x, opp d), which exists only when x - e_d is inside a body, and the
// anti-bounce-back rule, which reads every population of its node (no such link in the
// lattice: fuse_particle_writes_).
template <class T>
template <typename LatticeSolver<T>::View v, class L>
bool LatticeSolver<T>::writes_in_gather(const L& k) const {
  if constexpr (std::is_same_v<L, BoundaryLink>) return fuse_particle_writes_ && k.back >= 0;
  return false;
}

// AA path: moves the stationary bounce-back links out of fixed_links_ into the compact copy
// lists (a link's full record is 72 bytes in double; the copy needs two slots and a key).
template <class T>
void LatticeSolver<T>::split_plain_links() {
  plain_own_.clear();
  plain_partner_.clear();
  plain_key_.clear();
  plain_counts_.fill(0);
  plain_momentum_.fill(Vec3::Zero());
  if (config_.streaming != Streaming::kFast) return;
  std::vector<Link> general;
  for (const Link& l : fixed_links_) {
    const bool plain = l.rule == LinkRule::kBounceBack && l.wall_velocity[0] == T(0) &&
                       l.wall_velocity[1] == T(0) && l.wall_velocity[2] == T(0) &&
                       l.group < detail::kFirstParticleGroup;
    if (!plain) {
      general.push_back(l);
      continue;
    }
    plain_own_.push_back(kOpp[l.dir] * stride_ + l.node);
    plain_partner_.push_back(l.dir * stride_ + l.partner);
    plain_key_.push_back(static_cast<std::uint8_t>(l.group * kQ + l.dir));
    ++plain_counts_[l.group * kQ + l.dir];
  }
  fixed_links_ = std::move(general);
  plain_values_.resize(plain_own_.size());
}

// ---------------------------------------------------------------- applying links

// Gather (every rule reads post-collision values only, so all reads precede all writes), then
// scatter, then the momentum per group: summed per chunk in link order, then over the chunks
// in order (deterministic for a given thread count).
template <class T>
void LatticeSolver<T>::apply_links(View view) {
  const index_t count = particle_offset_.back();
  link_values_.resize(count);
  link_slots_.resize(count);
  reset_values_.resize(count);
  reset_slots_.resize(count);
  // Per chunk: the momentum of every group, then the torque of every particle group.
  const int groups = detail::kFirstParticleGroup + 2 * static_cast<int>(particle_links_.size());
  std::mutex partial_lock;
  std::vector<GroupSums> partials;
  if (!moment_nodes_.empty()) {
    if (view == View::kAaEven)
      compute_node_moments<View::kAaEven>();
    else if (view == View::kAaOdd)
      compute_node_moments<View::kAaOdd>();
    else
      compute_node_moments<View::kReference>();
  }
  detail::chunks(count, count < detail::kSerialLinks, [&](index_t l0, index_t l1) {
    std::vector<Vec3> sum(groups, Vec3::Zero());
    switch (view) {  // compiled once per view (the view picks the slots read)
      case View::kAaEven:
        gather_links<View::kAaEven>(l0, l1, sum);
        break;
      case View::kAaOdd:
        gather_links<View::kAaOdd>(l0, l1, sum);
        break;
      default:
        gather_links<View::kReference>(l0, l1, sum);
    }
    const std::lock_guard<std::mutex> hold(partial_lock);
    partials.emplace_back(l0, std::move(sum));
  });
  if (view == View::kReference) {
    scatter_links();
  } else {  // all gathers (general, plain) before all scatters
    apply_plain_links(view == View::kAaEven);
  }
  add_momentum(partials);
}

// The compact stationary bounce-back links: f_in = f_d^* (a copy, gathered before any link is
// scattered), momentum dp = e_d (f_out + f_in) = 2 e_d (f_d^* + w_d) summed per group and
// direction, per chunk in link order, then over the chunks in order.
template <class T>
void LatticeSolver<T>::apply_plain_links(bool even) {
  constexpr int kKeys = detail::kFirstParticleGroup * kQ;
  using KeySums = std::pair<index_t, std::array<double, kKeys>>;
  const index_t count = static_cast<index_t>(plain_own_.size());
  const index_t* from = even ? plain_own_.data() : plain_partner_.data();
  const index_t* to = even ? plain_partner_.data() : plain_own_.data();
  const bool few = count < detail::kSerialLinks;
  std::mutex lock;
  std::vector<KeySums> partials;
  detail::chunks(count, few, [&](index_t l0, index_t l1) {
    KeySums sums{l0, {}};
    for (index_t l = l0; l < l1; ++l) {
      const T fd = a_[from[l]];
      plain_values_[l] = fd;
      sums.second[plain_key_[l]] += double(fd);
    }
    const std::lock_guard<std::mutex> hold(lock);
    partials.push_back(sums);
  });
  scatter_links();
  T* a = a_.data();
  detail::chunks(count, few, [&](index_t l0, index_t l1) {
    for (index_t l = l0; l < l1; ++l) a[to[l]] = plain_values_[l];
  });
  std::sort(partials.begin(), partials.end(),
            [](const KeySums& x, const KeySums& y) { return x.first < y.first; });
  std::array<double, kKeys> total{};
  for (const KeySums& p : partials)
    for (int k = 0; k < kKeys; ++k) total[k] += p.second[k];
  plain_momentum_.fill(Vec3::Zero());
  for (int g = 0; g < detail::kFirstParticleGroup; ++g)
    for (int d = 1; d < kQ; ++d) {
      const index_t links = plain_counts_[g * kQ + d];
      if (links == 0) continue;
      const double f = 2.0 * (total[g * kQ + d] + links * kW[d]);
      for (int c = 0; c < 3; ++c) plain_momentum_[g][c] += kE[d][c] * f;
    }
}

// Incoming value and slot of links [l0, l1) of the flat order, and their momentum exchange.
template <class T>
template <typename LatticeSolver<T>::View v>
void LatticeSolver<T>::gather_links(index_t l0, index_t l1, std::vector<Vec3>& sum) {
  const index_t fixed = static_cast<index_t>(fixed_links_.size());
  for (index_t l = l0; l < std::min(l1, fixed); ++l)
    gather_link<v>(fixed_links_[l], l, fixed_links_[l].group, sum);
  if (l1 <= fixed) return;
  for_particle_links(std::max(l0, fixed) - fixed, l1 - fixed,
                     [&](index_t g, index_t j0, index_t j1) {
                       const auto& list = particle_links_[g].links;
                       const index_t l = particle_offset_[g];
                       const int group = detail::kFirstParticleGroup + static_cast<int>(g);
                       for (index_t j = j0; j < j1; ++j) gather_link<v>(list[j], l + j, group, sum);
                     });
}

// Link l's incoming value and slot, and its momentum exchange (Wen et al. 2014):
// dp = (e_d - u_w) f_d^* + (e_d + u_w) f_opp(d)(t+1); particle links without the rest part w_d
// of both populations (boundary_links.hpp) and with their torque arm x dp.
template <class T>
template <typename LatticeSolver<T>::View v, class L>
void LatticeSolver<T>::gather_link(const L& k, index_t l, int group, std::vector<Vec3>& sum) {
  constexpr bool particle = std::is_same_v<L, BoundaryLink>;
  const int d = k.dir, o = kOpp[d];
  // f_d^*(x) and the incoming slot without index arithmetic: x + e_d is the stored partner.
  const T fd = v == View::kAaEven  ? a_[o * stride_ + k.node]
               : v == View::kAaOdd ? a_[d * stride_ + k.partner]
                                   : b_[d * stride_ + k.node];
  const T in = incoming<v>(k, fd);
  // The incoming slot f_opp(d)(x): a[d][x + e_d] after an even step, else a[opp d][x].
  const index_t slot = v == View::kAaEven ? d * stride_ + k.partner : o * stride_ + k.node;
  bool written = false;
  reset_slots_[l] = -1;
  if constexpr (particle) {
    const index_t wall_side = wall_side_slot<v>(k);
    const T reset = wall_side_value(k);
    if (writes_in_gather<v>(k)) {
      a_[slot] = in;
      a_[wall_side] = reset;
      written = true;
    } else {
      reset_values_[l] = reset;
      reset_slots_[l] = wall_side;
    }
  }
  link_values_[l] = in;
  link_slots_[l] = written ? -1 : slot;
  const double rest = particle ? 0.0 : kW[d];
  const double f_out = double(fd) + rest, f_in = double(in) + rest;
  Vec3 dp;
  for (int a = 0; a < 3; ++a)
    dp[a] = (kE[d][a] - double(k.wall_velocity[a])) * f_out +
            (kE[d][a] + double(k.wall_velocity[a])) * f_in;
  sum[group] += dp;
  if constexpr (particle) {
    const int torque = group + static_cast<int>(particle_links_.size());
    sum[torque] += Vec3(double(k.arm[0]), double(k.arm[1]), double(k.arm[2])).cross(dp);
  }
}

// The link rule (boundary_links.hpp): f_opp(d)(x, t+1) from f_d^*(x) = fd.
template <class T>
template <typename LatticeSolver<T>::View v, class L>
T LatticeSolver<T>::incoming(const L& k, T fd) const {
  const int d = k.dir;
  const T w = T(kW[d]), q = T(k.q);
  const T eu_w = T(kE[d][0]) * T(k.wall_velocity[0]) + T(kE[d][1]) * T(k.wall_velocity[1]) +
                 T(kE[d][2]) * T(k.wall_velocity[2]);
  const T moving = T(6) * w * eu_w;
  switch (k.rule) {
    case LinkRule::kBounceBack:
      return fd - moving;
    case LinkRule::kInterpolated: {
      // f_d^*(x - e_d) and f_opp(d)^*(x); after an odd kernel they lie at a[d][x] and
      // a[opp d][x - e_d] (no index arithmetic: x - e_d is the stored `minus`).
      if (q < T(0.5) && k.back >= 0) {
        const T behind =
            v == View::kAaOdd ? a_[d * stride_ + k.node] : post_collision(v, d, k.back);
        return T(2) * q * fd + (T(1) - T(2) * q) * behind - moving;
      }
      if (q >= T(0.5)) {
        const T own = v == View::kAaOdd ? a_[kOpp[d] * stride_ + k.minus]
                                        : post_collision(v, kOpp[d], k.node);
        return (fd + (T(2) * q - T(1)) * own - moving) / (T(2) * q);
      }
      return fd - moving;
    }
    case LinkRule::kVelocityInterpolated:
      if constexpr (std::is_same_v<L, BoundaryLink>) return velocity_interpolated<v>(k, fd);
      return fd - moving;  // never: only particle links use it (set_link_groups)
    default:
      if constexpr (std::is_same_v<L, Link>) return anti_bounce_back<v>(k, fd);
      return fd - moving;  // never: only domain faces use it
  }
}

template <class T>
template <typename LatticeSolver<T>::View v>
void LatticeSolver<T>::post_collision_moments(index_t n, T& rho, T (&u)[3]) const {
  T h[kQ];
  if constexpr (v == View::kAaOdd) {  // f_j^*(n) at a[j][n + e_j]: coordinates once
    using detail::wrap;
    const index_t nx = n_[0], ny = n_[1];
    int c[3];
    coordinates(n, c);
    const bool interior = c[0] > 0 && c[0] < n_[0] - 1 && c[1] > 0 && c[1] < n_[1] - 1 &&
                          c[2] > 0 && c[2] < n_[2] - 1;
    for (int j = 0; j < kQ; ++j)
      h[j] = a_[j * stride_ + (interior ? n + kE[j][0] + nx * (kE[j][1] + ny * kE[j][2])
                                        : wrap(c[0] + kE[j][0], n_[0]) +
                                              nx * (wrap(c[1] + kE[j][1], n_[1]) +
                                                    ny * wrap(c[2] + kE[j][2], n_[2])))];
  } else {
    for (int j = 0; j < kQ; ++j) h[j] = post_collision(v, j, n);
  }
  T j3[3] = {0, 0, 0};
  rho = T(1);
  for (int j = 0; j < kQ; ++j) {
    rho += h[j];
    for (int a = 0; a < 3; ++a) j3[a] += T(kE[j][a]) * h[j];
  }
  // Post-collision momentum is rho u + F/2 (Guo): the velocity is (j^* - F/2) / rho.
  for (int a = 0; a < 3; ++a) u[a] = (j3[a] - T(0.5) * params_.force[a]) / rho;
}

// The paper's interpolated bounce-back (Eqs. 23-25; boundary_links.hpp): with the departure
// point x_d = x + (2q - 1) e_d, u_d^* interpolates u(x) and u(x - e_d) (q <= 1/2) or u(x) and u_w
// (q > 1/2), u_d^** interpolates u(x - e_d) and u_w; the non-equilibrium part is that of x.
template <class T>
template <typename LatticeSolver<T>::View v>
T LatticeSolver<T>::velocity_interpolated(const BoundaryLink& k, T fd) const {
  const int d = k.dir;
  const T q = T(k.q), w = T(kW[d]);
  const T uw[3] = {T(k.wall_velocity[0]), T(k.wall_velocity[1]), T(k.wall_velocity[2])};
  const std::array<T, 4>& mf = node_moments_[k.moment_node];
  const T rho = mf[0], uf[3] = {mf[1], mf[2], mf[3]};
  T uff[3] = {0, 0, 0};
  const bool second = k.back >= 0;
  const T eu_w = T(kE[d][0]) * uw[0] + T(kE[d][1]) * uw[1] + T(kE[d][2]) * uw[2];
  const T moving = T(6) * w * rho * eu_w;
  if (!second && q <= T(0.5)) return fd - moving;  // halfway
  if (second)
    for (int a = 0; a < 3; ++a) uff[a] = node_moments_[k.moment_back][a + 1];
  T ud[3];
  for (int a = 0; a < 3; ++a) {
    const T star = q <= T(0.5) ? T(2) * q * uf[a] + (T(1) - T(2) * q) * uff[a]
                               : ((T(1) - q) * uf[a] + (T(2) * q - T(1)) * uw[a]) / q;
    const T star2 = second ? ((T(1) - q) * uff[a] + T(2) * q * uw[a]) / (T(1) + q) : star;
    ud[a] = star / T(3) + T(2) * star2 / T(3);
  }
  // f_d^eq(rho, u_d) - f_d^eq(rho, u_f): the equilibrium difference of Eq. 24.
  T eud = 0, euf = 0, ud2 = 0, uf2 = 0;
  for (int a = 0; a < 3; ++a) {
    eud += T(kE[d][a]) * ud[a];
    euf += T(kE[d][a]) * uf[a];
    ud2 += ud[a] * ud[a];
    uf2 += uf[a] * uf[a];
  }
  const T deq =
      w * rho * (T(3) * (eud - euf) + T(4.5) * (eud * eud - euf * euf) - T(1.5) * (ud2 - uf2));
  return fd + deq - moving;
}

// Anti-bounce-back with the node's own velocity from its post-collision populations.
template <class T>
template <typename LatticeSolver<T>::View v>
T LatticeSolver<T>::anti_bounce_back(const Link& k, T fd) const {
  const int d = k.dir;
  const T w = T(kW[d]);
  T rho = 1, j[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    const T f = post_collision(v, i, k.node);
    rho += f;
    for (int a = 0; a < 3; ++a) j[a] += T(kE[i][a]) * f;
  }
  T u[3];
  for (int a = 0; a < 3; ++a) u[a] = (j[a] - T(0.5) * params_.force[a]) / rho;
  const T eu = T(kE[d][0]) * u[0] + T(kE[d][1]) * u[1] + T(kE[d][2]) * u[2];
  const T u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  return -fd - T(2) * w + T(2) * w * k.wall_density * (T(1) + T(4.5) * eu * eu - T(1.5) * u2);
}

// The incoming values, then the particle links' wall-side resets (slots disjoint from every
// incoming slot, and read by no link).
template <class T>
void LatticeSolver<T>::scatter_links() {
  const index_t count = particle_offset_.back();
  T* a = a_.data();
  detail::chunks(count, count < detail::kSerialLinks, [&](index_t l0, index_t l1) {
    for (index_t l = l0; l < l1; ++l)
      if (link_slots_[l] >= 0) a[link_slots_[l]] = link_values_[l];
    for (index_t l = l0; l < l1; ++l)
      if (reset_slots_[l] >= 0) a[reset_slots_[l]] = reset_values_[l];
  });
}

template <class T>
void LatticeSolver<T>::add_momentum(std::vector<GroupSums>& partials) {
  std::sort(partials.begin(), partials.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& m : wall_momentum_) m.setZero();
  for (auto& m : group_momentum_) m.setZero();
  for (auto& m : group_torque_) m.setZero();
  const int torque0 = detail::kFirstParticleGroup + static_cast<int>(particle_links_.size());
  for (const auto& part : partials)
    for (std::size_t g = 0; g < part.second.size(); ++g) {
      const int gi = static_cast<int>(g);
      if (gi < detail::kFirstParticleGroup)
        wall_momentum_[g] += part.second[g];
      else if (gi < torque0)
        group_momentum_[gi - detail::kFirstParticleGroup] += part.second[g];
      else
        group_torque_[gi - torque0] += part.second[g];
    }
  for (int g = 0; g < detail::kFirstParticleGroup; ++g) wall_momentum_[g] += plain_momentum_[g];
}

}  // namespace rwmi::lbm
