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

// Collides one node's 19 shifted populations in place and returns in `u` the node's velocity
// before the collision (Eq. 15 with Guo's F/2 shift, lattice units). Returns 1 when the node
// fails the guard (density not positive, |u|^2 above the limit, or NaN), else 0.
template <Collision kOp, bool kSmagorinsky, class T>
[[gnu::always_inline]] inline int collide_node(T (&h)[kQ], const CollisionParams<T>& p, T (&u)[3]) {
  constexpr T c3 = T(3), c45 = T(4.5), c15 = T(1.5);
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
  const T rho = T(1) + drho, inv_rho = T(1) / rho;
  T ux = jx + T(0.5) * p.force[0], uy = jy + T(0.5) * p.force[1], uz = jz + T(0.5) * p.force[2];
  ux *= inv_rho;
  uy *= inv_rho;
  uz *= inv_rho;
  u[0] = ux;
  u[1] = uy;
  u[2] = uz;
  const T u2 = ux * ux + uy * uy + uz * uz;
  const int bad = !(rho > T(0)) | !(u2 <= p.u2_limit);

  // Non-equilibrium second moment Pi^neq = sum e e h - drho cs^2 I - rho u u (regularized and
  // Smagorinsky only).
  T pxx = 0, pyy = 0, pzz = 0, pxy = 0, pxz = 0, pyz = 0;
  constexpr bool kNeedPi = kOp == Collision::kRegularized || kSmagorinsky;
  if constexpr (kNeedPi) {
#pragma GCC unroll 9
    for (int q = 0; q < kPairs; ++q) {
      const int i = 2 * q + 1;
      const T s = h[i] + h[i + 1];
      pxx += T(kE[i][0] * kE[i][0]) * s;
      pyy += T(kE[i][1] * kE[i][1]) * s;
      pzz += T(kE[i][2] * kE[i][2]) * s;
      pxy += T(kE[i][0] * kE[i][1]) * s;
      pxz += T(kE[i][0] * kE[i][2]) * s;
      pyz += T(kE[i][1] * kE[i][2]) * s;
    }
    const T iso = drho * T(kCs2);
    pxx -= iso + rho * ux * ux;
    pyy -= iso + rho * uy * uy;
    pzz -= iso + rho * uz * uz;
    pxy -= rho * ux * uy;
    pxz -= rho * ux * uz;
    pyz -= rho * uy * uz;
  }
  T wp = p.omega_plus, wm = p.omega_minus;
  if constexpr (kSmagorinsky) {
    // tau_eff = (tau + sqrt(tau^2 + 18 sqrt2 C^2 |Pi^neq| / rho)) / 2 (Hou et al. 1996).
    const T q2 = pxx * pxx + pyy * pyy + pzz * pzz + T(2) * (pxy * pxy + pxz * pxz + pyz * pyz);
    const T tau_eff =
        T(0.5) *
        (p.tau + std::sqrt(p.tau * p.tau + p.smagorinsky_factor * std::sqrt(q2) * inv_rho));
    wp = T(1) / tau_eff;
    if constexpr (kOp == Collision::kTrt)
      wm = T(1) / (p.trt_magic / (tau_eff - T(0.5)) + T(0.5));
    else if constexpr (kOp == Collision::kBgk)
      wm = wp;
  }
  // Guo source factors per part: (1 - omega/2) times the source moments.
  // (With zero force every source term is an exact +0, so unforced runs are unaffected.)
  const T fx = p.force[0], fy = p.force[1], fz = p.force[2];
  const T uf = ux * fx + uy * fy + uz * fz;
  const T sp = T(1) - T(0.5) * wp, sm = T(1) - T(0.5) * wm;
  const T rho_u2 = c15 * u2;

  // Rest population.
  {
    constexpr T w = T(kW[0]);
    const T eq = w * (drho - rho * rho_u2);
    T out;
    if constexpr (kOp == Collision::kRegularized) {
      const T neq = T(-0.5) * w * (pxx + pyy + pzz) * T(3);  // (9/2) w (-cs^2 tr Pi^neq)
      out = eq + (T(1) - wp) * neq;
    } else {
      out = h[0] - wp * (h[0] - eq);
    }
    out -= sp * w * c3 * uf;
    h[0] = out;
  }
#pragma GCC unroll 9
  for (int q = 0; q < kPairs; ++q) {
    const int i = 2 * q + 1;
    const T w = T(kW[i]);
    const T ex = T(kE[i][0]), ey = T(kE[i][1]), ez = T(kE[i][2]);
    const T eu = ex * ux + ey * uy + ez * uz;
    const T eq_plus = w * (drho + rho * (c45 * eu * eu - rho_u2));
    const T eq_minus = w * rho * c3 * eu;
    T plus, minus;
    if constexpr (kOp == Collision::kRegularized) {
      const T epe = ex * ex * pxx + ey * ey * pyy + ez * ez * pzz +
                    T(2) * (ex * ey * pxy + ex * ez * pxz + ey * ez * pyz);
      const T neq = T(4.5) * w * (epe - T(kCs2) * (pxx + pyy + pzz));
      plus = eq_plus + (T(1) - wp) * neq;
      minus = eq_minus;  // antisymmetric non-equilibrium part is a ghost: filtered
    } else {
      const T hp = T(0.5) * (h[i] + h[i + 1]), hm = T(0.5) * (h[i] - h[i + 1]);
      plus = hp - wp * (hp - eq_plus);
      minus = hm - wm * (hm - eq_minus);
    }
    const T ef = ex * fx + ey * fy + ez * fz;
    plus += sp * w * (T(9) * eu * ef - c3 * uf);
    minus += sm * w * c3 * ef;
    h[i] = plus + minus;
    h[i + 1] = plus - minus;
  }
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
