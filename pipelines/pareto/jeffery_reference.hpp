#pragma once
// Jeffery orbit through the scene time loop (scene::Simulation). A free, neutrally buoyant
// prolate metaball (control points on its axis, weights fitted to a spheroid of aspect ratio 2)
// in simple shear between two walls moving at +-U (u_x = gamma z), no gravity, particle Re =
// gamma a^2 / nu << 1. Its long axis, started in the flow-gradient plane, tumbles with
// Jeffery's (1922) period
//   T = (2 pi / gamma) (r + 1/r),
// whose quarters are equal: the axis crosses the flow and gradient directions every T/4. The
// reference r is fitted from the orbit: Jeffery's rotation rate
//   w(theta) = gamma (r^2 sin^2 theta + cos^2 theta) / (r^2 + 1)      (theta from the flow)
// is linear in sin^2 theta, w = A + B sin^2 theta, so a least-squares line over the timed
// stretch gives r^2 = (A + B) / A (Bretherton's equivalent aspect ratio, which for a metaball
// differs from its extent ratio) and the shear rate the body sees, gamma_fit = 2 A + B; the
// period then follows from the time the axis takes to turn, a separate measurement. Lattice:
// tau = 2 (nu = 0.5), walls at 8 a, periodic 8 a x 5 a, Re_p = 0.125 on every lattice.
// Shared by the fluid-particle validation (tests/validation/fluid_particle/jeffery_orbit.cpp)
// and the pareto study's coupled cases (pareto_cases_coupled.cpp).
#include <ostream>
#include <string>

namespace rwmi::pareto {

struct JefferySpec {
  int half_length = 5;      // the spheroid's semi-major axis a in cells
  int quarter_periods = 1;  // quarter periods timed (after the start-up)
  // Where the prolate shape file is written (a path in a folder that exists).
  std::string shape_file = "fluid_particle_prolate.json";
};

struct JefferyResult {
  bool completed = false;  // the axis crossed quarter_periods + 1 levels within the run
  double period = 0.0, period_reference = 0.0;  // measured T and Jeffery's with r_orbit [s]
  double r_orbit = 0.0, r_extent = 0.0, r_inertia = 0.0;
  double shear = 0.0, shear_fit_ratio = 0.0;  // gamma [1/s] and gamma_fit / gamma
  double period_from_r_extent = 0.0, period_from_r_inertia = 0.0;
  double reynolds = 0.0;  // gamma a^2 / nu
  unsigned long mismatches = 0;
  int checks = 0;
  double relative_error() const { return period / period_reference - 1.0; }
};

// trace_csv (optional) receives "time_s,axis_angle_rad,omega_y_rad_s" every 25 steps.
// Throws NumericalError from the lattice guard.
JefferyResult run_jeffery_orbit(const JefferySpec& spec, std::ostream* trace_csv = nullptr);

}  // namespace rwmi::pareto
