#pragma once
// Independent reference for the solute-body validation (issue 12, validation 3b): spherically
// symmetric diffusion outside a reflecting (no-flux) sphere of radius R,
//   ∂c/∂t = D (1/r²) ∂/∂r (r² ∂c/∂r),  r > R,  ∂c/∂r = 0 at r = R,
// from a spherical shell source of radius r0. Finite volumes on shells [r_i, r_{i+1}] (volume
// 4π/3 (r_{i+1}³ − r_i³), face areas 4π r²), Crank–Nicolson in time (second order in both, mass
// conserved to round-off), no flux at r = R and at the far radius r_out. The delta shell at t = 0
// cannot be resolved, so the solver starts at t0 > 0 from the free-space shell solution, exact
// there as long as the cloud has not reached the sphere ((r0 − R)² ≫ 2 D t0).
#include <vector>

namespace rwmi::validation {

struct RadialProblem {
  double radius = 1.0;        // R, the reflecting sphere
  double shell_radius = 2.0;  // r0, the source shell (unit total mass)
  double diffusion = 1.0;     // D
  double t0 = 0.01;           // start time of the solver (free-space solution there)
  double t_end = 1.0;
  double outer_radius = 10.0;  // r_out, far enough that no mass gets there
  int cells = 1000;
  int steps = 1000;
};

// Free-space solution of a unit-mass shell source of radius r0 at time t (mass per volume):
//   c = [exp(−(r − r0)²/4Dt) − exp(−(r + r0)²/4Dt)] / (4π r r0 √(4πDt)).
double free_shell_density(double r, double r0, double diffusion, double t);

class RadialSolution {
 public:
  RadialSolution(std::vector<double> edges, std::vector<double> mass);
  // Mass (fraction of the total) in the shell a <= r < b; partial cells by volume fraction.
  double probability(double a, double b) const;
  double total_mass() const;
  int cells() const { return static_cast<int>(mass_.size()); }

 private:
  std::vector<double> edges_, mass_;
};

RadialSolution solve_radial(const RadialProblem& problem);

}  // namespace rwmi::validation
