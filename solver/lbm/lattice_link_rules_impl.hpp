#pragma once
// LatticeSolver<T> members: applying the boundary links after each kernel (boundary_links.hpp) --
// the gather of every rule, the scatter, the stationary bounce-back copies, the wall-side resets
// of particle links and the momentum exchange. The links themselves are built in
// lattice_links_impl.hpp. Included by lattice_solver_{float,double}.cpp only.
#include <algorithm>
#include <mutex>
#include <type_traits>
#include <utility>

#include "solver/lbm/lattice_links_impl.hpp"

namespace rwmi::lbm {

// ---------------------------------------------------------------- applying links

// How many links ahead the gather requests a particle link's lattice slots (gather_links):
// about a memory latency's worth of link work (12 and 32 measured alike).
constexpr index_t kPrefetchLinks = 12;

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
// The reference path never does: it stays the plain two-phase form the fast path is tested
// against.
template <class T>
template <typename LatticeSolver<T>::View v, class L>
bool LatticeSolver<T>::writes_in_gather(const L& k) const {
  if constexpr (std::is_same_v<L, BoundaryLink> && v != View::kReference)
    return fuse_particle_writes_ && k.back >= 0;
  return false;
}

// Gather (every rule reads post-collision values only, so all reads precede all writes), then
// scatter, then the momentum per group: the faces' and the solid flags' summed per chunk in
// link order, then over the chunks in order (deterministic for a given thread count); the
// particles' force and torque exactly (ExactSum: the same bits for any thread count).
template <class T>
void LatticeSolver<T>::apply_links(View view) {
  const index_t count = particle_offset_.back();
  link_values_.resize(count);
  link_slots_.resize(count);
  reset_values_.resize(count);
  reset_slots_.resize(count);
  // Per chunk: the momentum of every fixed group, and the exact force and torque of every
  // particle group.
  const int groups = detail::kFirstParticleGroup;
  const std::size_t particle_sums = 6 * particle_links_.size();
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
    GroupSums sum{l0, std::vector<Vec3>(groups, Vec3::Zero()),
                  std::vector<ExactSum>(particle_sums)};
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
    partials.push_back(std::move(sum));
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
void LatticeSolver<T>::gather_links(index_t l0, index_t l1, GroupSums& sum) {
  const index_t fixed = static_cast<index_t>(fixed_links_.size());
  for (index_t l = l0; l < std::min(l1, fixed); ++l)
    gather_link<v>(fixed_links_[l], l, fixed_links_[l].group, sum);
  if (l1 <= fixed) return;
  // The slots a particle link will touch, requested kPrefetchLinks links ahead of its gather:
  // after the kernel's sweep of the whole lattice they are out of cache, and the gather's loads
  // are scattered over the 19 population arrays (measured: the link rule waited on its first
  // load more than half its time). f_d^* and the wall-side reset share one slot; the incoming
  // slot; the second population of the interpolated rule (f_d^*(x - e_d) for q < 1/2, else
  // f_opp(d)^*(x)). Written in the loop itself: GCC deletes calls of a function (or lambda) that
  // only prefetches, as if it had no effect.
  const T* a = a_.data();
  constexpr bool even = v == View::kAaEven, aa = v != View::kReference;
  for_particle_links(
      std::max(l0, fixed) - fixed, l1 - fixed, [&](index_t g, index_t j0, index_t j1) {
        const auto& list = particle_links_[g].links;
        const index_t l = particle_offset_[g];
        const int group = detail::kFirstParticleGroup + static_cast<int>(g);
        for (index_t j = j0; j < j1; ++j) {
          if (aa && j + kPrefetchLinks < j1) {
            const BoundaryLink& k = list[j + kPrefetchLinks];
            const index_t d = k.dir, o = kOpp[d];
            const index_t own = even ? o * stride_ + k.node : d * stride_ + k.partner;
            const index_t in = even ? d * stride_ + k.partner : o * stride_ + k.node;
            const index_t second = k.q < 0.5
                                       ? (even ? o * stride_ + k.back : d * stride_ + k.node)
                                       : (even ? d * stride_ + k.node : o * stride_ + k.minus);
            __builtin_prefetch(a + own, 1);
            __builtin_prefetch(a + in, 1);
            if (k.back >= 0 || k.q >= 0.5) __builtin_prefetch(a + second);
          }
          gather_link<v>(list[j], l + j, group, sum);
        }
      });
}

// Link l's incoming value and slot, and its momentum exchange (Wen et al. 2014):
// dp = (e_d - u_w) f_d^* + (e_d + u_w) f_opp(d)(t+1); particle links without the rest part w_d
// of both populations (boundary_links.hpp) and with their torque arm x dp.
template <class T>
template <typename LatticeSolver<T>::View v, class L>
void LatticeSolver<T>::gather_link(const L& k, index_t l, int group, GroupSums& sum) {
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
  if constexpr (particle) {
    if (!k.counted) return;
    const Vec3 torque = Vec3(double(k.arm[0]), double(k.arm[1]), double(k.arm[2])).cross(dp);
    ExactSum* s = &sum.particle[6 * static_cast<std::size_t>(group - detail::kFirstParticleGroup)];
    for (int a = 0; a < 3; ++a) {
      s[a].add(dp[a]);
      s[3 + a].add(torque[a]);
    }
  } else {
    sum.group[group] += dp;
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
  particle_exact_.assign(particle_links_.size(), {});
  for (const auto& part : partials) {
    for (int g = 0; g < detail::kFirstParticleGroup; ++g) wall_momentum_[g] += part.group[g];
    for (std::size_t p = 0; p < particle_exact_.size(); ++p)
      for (int c = 0; c < 6; ++c) particle_exact_[p][c].add(part.particle[6 * p + c]);
  }
  for (int g = 0; g < detail::kFirstParticleGroup; ++g) wall_momentum_[g] += plain_momentum_[g];
  particle_momentum_from_exact();
}

}  // namespace rwmi::lbm
