#pragma once
// Validation 3b of issue 12: a uniform spherical shell source of radius r0 around a fixed
// reflecting sphere of radius R = sqrt(2 D t_end) (comparable to the diffusion length), r0 =
// 2 R. Shared by the random-walk validation and the reference's own convergence test.
#include <cmath>

#include "tests/validation/coupling/radial_reference.hpp"

namespace rwmi::validation {

struct ShellCase {
  double diffusion = 1e-3;  // m^2/s
  double t_end = 0.02;      // s
  int walk_steps = 100;     // random-walk steps to t_end
  double sigma() const { return std::sqrt(2.0 * diffusion * t_end); }
  double radius() const { return sigma(); }
  double shell_radius() const { return 2.0 * sigma(); }
  double bin() const { return 0.1 * sigma(); }                  // radial histogram bin width
  double bins_end() const { return radius() + 5.0 * sigma(); }  // beyond: one tail bin
  // The reference on `cells` shells over [R, R + 12 sigma] (cells a multiple of 120 puts the bin
  // edges on cell faces) (no mass reaches r_out: the cloud is
  // within 5 sigma of r0 to 1e-6) with `steps` Crank-Nicolson steps from t0 = t_end / 100 (the
  // shell is then 10 free-space standard deviations from the sphere).
  RadialProblem problem(int cells, int steps) const {
    RadialProblem p;
    p.radius = radius();
    p.shell_radius = shell_radius();
    p.diffusion = diffusion;
    p.t0 = t_end / 100.0;
    p.t_end = t_end;
    p.outer_radius = radius() + 12.0 * sigma();
    p.cells = cells;
    p.steps = steps;
    return p;
  }
};

}  // namespace rwmi::validation
