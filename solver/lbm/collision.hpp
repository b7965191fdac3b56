#pragma once
// Per-node collision operators on shifted populations h_i = f_i - w_i (rho0 = 1 in lattice
// units; the shift keeps float storage accurate at low Mach). All operators share the pair
// form: directions i = 2p+1 and ibar = 2p+2 are opposite, so the symmetric and antisymmetric
// parts h+- = (h_i +- h_ibar)/2 relax with omega+ and omega- (TRT). BGK (paper Eqs. 12-13) is
// the case omega+ = omega-. The regularized operator rebuilds the non-equilibrium part from its
// second-order moment Pi^neq before relaxing it. Body force: Guo's scheme, velocity shifted by
// F/2 and a source relaxed with (1 - omega/2) per part. Optional Smagorinsky eddy viscosity.
#include <cmath>

#include "solver/lbm/d3q19.hpp"
#include "solver/lbm/lbm_config.hpp"

namespace rwmi::lbm {

template <class T>
struct CollisionParams {
  T omega_plus = 1;   // 1/tau, the shear-viscosity rate
  T omega_minus = 1;  // antisymmetric rate: TRT from Lambda, BGK = omega_plus, regularized 1
  T tau = 1;          // molecular tau (Smagorinsky)
  T trt_magic = T(3) / T(16);
  T smagorinsky_factor = 0;  // 18 sqrt(2) C_s^2 (Smagorinsky), 0 = off
  T force[3] = {0, 0, 0};    // lattice force density
  T u2_limit = 1;            // guard: |u|^2 above this counts as a failure
};

// The collision of one node in steps; all always inlined into the kernels' vectorised loops.
namespace collision_detail {

// Density and Guo-shifted velocity of the node (Eqs. 14-15), from the pair sums.
template <class T>
struct NodeMoments {
  T drho, rho, inv_rho, ux, uy, uz, u2;
};

template <class T>
[[gnu::always_inline]] inline NodeMoments<T> moments(const T (&h)[kQ],
                                                     const CollisionParams<T>& p) {
  T drho = h[0], jx = 0, jy = 0, jz = 0;
#pragma GCC unroll 9
  for (int q = 0; q < kPairs; ++q) {
    const int i = 2 * q + 1;
    const T s = h[i] + h[i + 1], d = h[i] - h[i + 1];
    drho += s;
    jx += T(kE[i][0]) * d;
    jy += T(kE[i][1]) * d;
    jz += T(kE[i][2]) * d;
  }
  NodeMoments<T> m;
  m.drho = drho;
  m.rho = T(1) + drho;
  m.inv_rho = T(1) / m.rho;
  m.ux = (jx + T(0.5) * p.force[0]) * m.inv_rho;
  m.uy = (jy + T(0.5) * p.force[1]) * m.inv_rho;
  m.uz = (jz + T(0.5) * p.force[2]) * m.inv_rho;
  m.u2 = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
  return m;
}

// Non-equilibrium second moment Pi^neq = sum e e h - drho cs^2 I - rho u u.
template <class T>
struct Stress {
  T xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

template <class T>
[[gnu::always_inline]] inline Stress<T> non_equilibrium_stress(const T (&h)[kQ],
                                                               const NodeMoments<T>& m) {
  Stress<T> s;
#pragma GCC unroll 9
  for (int q = 0; q < kPairs; ++q) {
    const int i = 2 * q + 1;
    const T sum = h[i] + h[i + 1];
    s.xx += T(kE[i][0] * kE[i][0]) * sum;
    s.yy += T(kE[i][1] * kE[i][1]) * sum;
    s.zz += T(kE[i][2] * kE[i][2]) * sum;
    s.xy += T(kE[i][0] * kE[i][1]) * sum;
    s.xz += T(kE[i][0] * kE[i][2]) * sum;
    s.yz += T(kE[i][1] * kE[i][2]) * sum;
  }
  const T iso = m.drho * T(kCs2);
  s.xx -= iso + m.rho * m.ux * m.ux;
  s.yy -= iso + m.rho * m.uy * m.uy;
  s.zz -= iso + m.rho * m.uz * m.uz;
  s.xy -= m.rho * m.ux * m.uy;
  s.xz -= m.rho * m.ux * m.uz;
  s.yz -= m.rho * m.uy * m.uz;
  return s;
}

// Smagorinsky: tau_eff = (tau + sqrt(tau^2 + 18 sqrt2 C^2 |Pi^neq| / rho)) / 2 (Hou et al.
// 1996); the antisymmetric rate follows (TRT: same Lambda; BGK: equal).
template <Collision kOp, class T>
[[gnu::always_inline]] inline void smagorinsky_rates(const Stress<T>& s, T inv_rho,
                                                     const CollisionParams<T>& p, T& wp, T& wm) {
  // Sums of two products written as explicit fused multiply-adds: left to the compiler, a * b +
  // c * d is contracted as fma(a, b, c d) in one loop and fma(c, d, a b) in another (the
  // kernels' vector and remainder loops), and a node would round differently depending on where
  // it falls in its row -- in a distributed block split along x, rows of another length
  // (docs/distributed.md, "Rounding alike everywhere in a row").
  const T off_diagonal = std::fma(s.xy, s.xy, std::fma(s.xz, s.xz, s.yz * s.yz));
  const T q2 =
      std::fma(s.xx, s.xx, std::fma(s.yy, s.yy, std::fma(s.zz, s.zz, T(2) * off_diagonal)));
  const T eddy = p.smagorinsky_factor * std::sqrt(q2) * inv_rho;
  const T tau_eff = T(0.5) * (p.tau + std::sqrt(std::fma(p.tau, p.tau, eddy)));
  wp = T(1) / tau_eff;
  if constexpr (kOp == Collision::kTrt)
    wm = T(1) / (p.trt_magic / (tau_eff - T(0.5)) + T(0.5));
  else if constexpr (kOp == Collision::kBgk)
    wm = wp;
}

// Relaxation rates and Guo source factors per part, (1 - omega/2) times the source moments.
// (With zero force every source term is an exact +0, so unforced runs are unaffected.)
template <class T>
struct Relaxation {
  T wp, wm, sp, sm, fx, fy, fz, uf;
};

// Rest population h_0^*.
template <Collision kOp, class T>
[[gnu::always_inline]] inline T relax_rest(T h0, const NodeMoments<T>& m, const Stress<T>& s,
                                           const Relaxation<T>& r) {
  constexpr T w = T(kW[0]);
  const T eq = w * (m.drho - m.rho * (T(1.5) * m.u2));
  T out;
  if constexpr (kOp == Collision::kRegularized) {
    const T neq = T(-0.5) * w * (s.xx + s.yy + s.zz) * T(3);  // (9/2) w (-cs^2 tr Pi^neq)
    out = eq + (T(1) - r.wp) * neq;
  } else {
    out = h0 - r.wp * (h0 - eq);
  }
  return out - r.sp * w * T(3) * r.uf;
}

// The pair i = 2q+1, i + 1 (opposite directions) by its symmetric and antisymmetric parts.
template <Collision kOp, class T>
[[gnu::always_inline]] inline void relax_pair(int i, T& hi, T& hj, const NodeMoments<T>& m,
                                              const Stress<T>& s, const Relaxation<T>& r) {
  const T w = T(kW[i]);
  const T ex = T(kE[i][0]), ey = T(kE[i][1]), ez = T(kE[i][2]);
  const T eu = ex * m.ux + ey * m.uy + ez * m.uz;
  const T eq_plus = w * (m.drho + m.rho * (T(4.5) * eu * eu - T(1.5) * m.u2));
  const T eq_minus = w * m.rho * T(3) * eu;
  T plus, minus;
  if constexpr (kOp == Collision::kRegularized) {
    const T epe = ex * ex * s.xx + ey * ey * s.yy + ez * ez * s.zz +
                  T(2) * (ex * ey * s.xy + ex * ez * s.xz + ey * ez * s.yz);
    const T neq = T(4.5) * w * (epe - T(kCs2) * (s.xx + s.yy + s.zz));
    plus = eq_plus + (T(1) - r.wp) * neq;
    minus = eq_minus;  // antisymmetric non-equilibrium part is a ghost: filtered
  } else {
    const T hp = T(0.5) * (hi + hj), hm = T(0.5) * (hi - hj);
    plus = hp - r.wp * (hp - eq_plus);
    minus = hm - r.wm * (hm - eq_minus);
  }
  const T ef = ex * r.fx + ey * r.fy + ez * r.fz;
  plus += r.sp * w * (T(9) * eu * ef - T(3) * r.uf);
  minus += r.sm * w * T(3) * ef;
  hi = plus + minus;
  hj = plus - minus;
}

}  // namespace collision_detail

// Collides one node's 19 shifted populations in place and returns in `u` the node's velocity
// before the collision (Eq. 15 with Guo's F/2 shift, lattice units). Returns 1 when the node
// fails the guard (density not positive, |u|^2 above the limit, or NaN), else 0.
template <Collision kOp, bool kSmagorinsky, class T>
[[gnu::always_inline]] inline int collide_node(T (&h)[kQ], const CollisionParams<T>& p, T (&u)[3]) {
  using namespace collision_detail;
  const NodeMoments<T> m = moments(h, p);
  u[0] = m.ux;
  u[1] = m.uy;
  u[2] = m.uz;
  const int bad = !(m.rho > T(0)) | !(m.u2 <= p.u2_limit);
  Stress<T> s;  // regularized and Smagorinsky only
  if constexpr (kOp == Collision::kRegularized || kSmagorinsky) s = non_equilibrium_stress(h, m);
  Relaxation<T> r;
  r.wp = p.omega_plus;
  r.wm = p.omega_minus;
  if constexpr (kSmagorinsky) smagorinsky_rates<kOp>(s, m.inv_rho, p, r.wp, r.wm);
  r.fx = p.force[0];
  r.fy = p.force[1];
  r.fz = p.force[2];
  r.uf = m.ux * r.fx + m.uy * r.fy + m.uz * r.fz;
  r.sp = T(1) - T(0.5) * r.wp;
  r.sm = T(1) - T(0.5) * r.wm;
  h[0] = relax_rest<kOp>(h[0], m, s, r);
#pragma GCC unroll 9
  for (int q = 0; q < kPairs; ++q) relax_pair<kOp>(2 * q + 1, h[2 * q + 1], h[2 * q + 2], m, s, r);
  return bad;
}

// The same without the velocity (unused outputs vanish when inlined).
template <Collision kOp, bool kSmagorinsky, class T>
[[gnu::always_inline]] inline int collide_node(T (&h)[kQ], const CollisionParams<T>& p) {
  T u[3];
  return collide_node<kOp, kSmagorinsky>(h, p, u);
}

// Equilibrium (paper Eq. 13) in shifted form, h_i^eq = f_i^eq - w_i.
template <class T>
inline T equilibrium_shifted(int i, double rho, double ux, double uy, double uz) {
  const double eu = kE[i][0] * ux + kE[i][1] * uy + kE[i][2] * uz;
  const double u2 = ux * ux + uy * uy + uz * uz;
  return static_cast<T>(kW[i] * ((rho - 1.0) + rho * (3.0 * eu + 4.5 * eu * eu - 1.5 * u2)));
}

// Collision parameters from the configuration (lattice units).
template <class T>
CollisionParams<T> make_collision_params(const LbmConfig& c) {
  CollisionParams<T> p;
  const double tau = c.tau();
  p.tau = static_cast<T>(tau);
  p.omega_plus = static_cast<T>(1.0 / tau);
  p.trt_magic = static_cast<T>(c.trt_magic);
  // The regularized operator drops the antisymmetric non-equilibrium part, i.e. relaxes it
  // with rate 1; its Guo source then carries the factor 1 - 1/2.
  p.omega_minus = c.collision == Collision::kTrt
                      ? static_cast<T>(1.0 / (c.trt_magic / (tau - 0.5) + 0.5))
                  : c.collision == Collision::kBgk ? p.omega_plus
                                                   : T(1);
  p.smagorinsky_factor = static_cast<T>(18.0 * std::sqrt(2.0) * c.smagorinsky * c.smagorinsky);
  for (int a = 0; a < 3; ++a)
    p.force[a] = static_cast<T>(c.units.acceleration_to_lattice(c.body_acceleration[a]));
  const double u_lim = c.mach_limit * std::sqrt(kCs2);
  p.u2_limit = static_cast<T>(u_lim * u_lim);
  return p;
}

}  // namespace rwmi::lbm
