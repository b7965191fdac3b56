#pragma once
// Pre-run estimate of the bodies' peak velocity in a scene with fluid.model = "lbm" and
// particles (issue 11, "Stability"), for `rwmi check` and `rwmi run`: the coupled run stays
// stable only while the bodies' lattice velocity u = U dt/dx is below the limit that the coupled
// stability map measured for the scene's operator, bounce-back rule and tau
// (coupling::stable_body_lattice_velocity, issue 15; docs/stability.md).
//
// Per free body (each shape and material once):
//  - terminal settling velocity of the volume-equivalent sphere (diameter d): the apparent
//    weight balances the drag, (rho_p - rho_f) V g = 1/2 rho_f C_d A U^2, A = pi d^2 / 4, with
//    the Schiller-Naumann drag C_d = 24/Re (1 + 0.15 Re^0.687) for Re = U d / nu < 1000 and
//    0.44 above (Clift, Grace & Weber 1978);
//  - with the Eq. 37 oscillation (particles.oscillation: acceleration amplitude a, period P)
//    the peak speed a P / (2 pi) of the prescribed motion;
//  the larger of the two. Per driven body: |v| + |omega| R_bound. Fixed bodies do not move.
#include <string>
#include <vector>

#include "solver/dem/forces.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// Schiller-Naumann drag coefficient of a sphere at Reynolds number Re > 0.
double schiller_naumann_drag(double reynolds);

// Terminal speed [m/s] of a sphere of diameter d [m] and density rho_p in a fluid of density
// rho_f and kinematic viscosity nu under gravity g [m/s^2] (|rho_p - rho_f| drives it: heavy
// bodies sink, light ones rise). Solved by bisection between 0 and the Stokes speed, which
// bounds it (C_d >= 24/Re at every Re). 0 when rho_p = rho_f or g = 0.
double terminal_speed(double particle_density, double fluid_density, double viscosity,
                      double gravity, double diameter);

// Peak speed a P / (2 pi) of the motion under the acceleration a cos(2 pi t / P + phase).
double oscillation_peak_speed(const dem::PrescribedAcceleration& oscillation);

struct BodySpeedEstimate {
  std::string what;      // e.g. "shape A, material grain: terminal settling (Re 12.3)"
  double speed = 0.0;    // [m/s]
  double lattice = 0.0;  // U dt / dx
};

struct BodySpeedReport {
  std::vector<BodySpeedEstimate> estimates;  // empty unless lbm with particles
  // coupling::stable_body_lattice_velocity(collision, bounce_back, tau)
  double stable_limit = 0.0;
  double tau = 0.0;
  // The largest estimate (null when there is none).
  const BodySpeedEstimate* largest() const;
};

BodySpeedReport estimate_body_speeds(const Scene& scene);

// Fraction of the stable limit above which check_body_speeds warns.
inline constexpr double kBodySpeedWarning = 0.8;

// Throws InputError("numerics.dt", ...) when the largest estimate exceeds the stable limit
// (naming the estimate, the limit and the keys to change: numerics.dt, domain.dx,
// numerics.collision, numerics.bounce_back); returns the warnings (above kBodySpeedWarning of
// the limit) and the estimate lines otherwise.
std::vector<std::string> check_body_speeds(const Scene& scene);

}  // namespace rwmi::scene
