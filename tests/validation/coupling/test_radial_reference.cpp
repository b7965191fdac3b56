// The reference of validation 3b checked on its own: against the free-space shell solution when
// the sphere is out of the cloud's reach, mass conservation, and second-order convergence on the
// validation case itself (the fine solution's error estimate must be far below the sampling
// noise the random walk is compared with).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/validation/coupling/radial_reference.hpp"
#include "tests/validation/coupling/shell_case.hpp"

namespace rwmi::validation {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ∫_a^b 4π r² c_free dr by the midpoint rule on 200 sub-intervals (error ~1e-9 here).
double free_probability(double a, double b, double r0, double d, double t) {
  const int m = 200;
  const double h = (b - a) / m;
  double sum = 0.0;
  for (int k = 0; k < m; ++k) {
    const double r = a + (k + 0.5) * h;
    sum += 4.0 * kPi * r * r * free_shell_density(r, r0, d, t) * h;
  }
  return sum;
}

TEST(RadialReference, MatchesTheFreeShellSolutionAwayFromTheSphere) {
  RadialProblem p;  // R = 1, r0 = 10, sigma(t_end) = sqrt(2): the sphere is 6.4 sigma away
  p.shell_radius = 10.0;
  p.outer_radius = 20.0;
  p.t0 = 0.01;
  p.cells = 1900;
  p.steps = 800;
  const RadialSolution s = solve_radial(p);
  EXPECT_NEAR(s.total_mass(), 1.0, 1e-12);
  double worst = 0.0;
  for (double a = 6.0; a < 14.0; a += 0.25) {
    const double exact = free_probability(a, a + 0.25, p.shell_radius, p.diffusion, p.t_end);
    worst = std::max(worst, std::abs(s.probability(a, a + 0.25) - exact));
  }
  // Bins hold up to 0.07 of the mass; O(dr^2 + dt^2) errors with dr = 1/100, dt = 1/800.
  EXPECT_LT(worst, 1e-5);
  RecordProperty("max_abs_bin_error", std::to_string(worst));
}

// Bin probabilities of the validation case at three resolutions (cells and steps doubled each
// time): the observed order is ~2 and the Richardson estimate of the finest solution's error,
// |P_2 - P_4| / 3, is below 1e-6 absolute per bin, against a bin mass of ~1e-2 whose sampling
// noise is >= 3e-5 even at 10^7 particles.
TEST(RadialReference, ConvergesAtSecondOrderOnTheShellCase) {
  const ShellCase c;
  const int base_cells = 1200, base_steps = 1000;
  std::vector<RadialSolution> s;
  for (int level = 0; level < 3; ++level)
    s.push_back(solve_radial(c.problem(base_cells << level, base_steps << level)));
  double d01 = 0.0, d12 = 0.0;
  for (double a = c.radius(); a < c.bins_end() - 1e-12; a += c.bin()) {
    const double b = a + c.bin();
    d01 = std::max(d01, std::abs(s[0].probability(a, b) - s[1].probability(a, b)));
    d12 = std::max(d12, std::abs(s[1].probability(a, b) - s[2].probability(a, b)));
  }
  for (const auto& x : s) EXPECT_NEAR(x.total_mass(), 1.0, 1e-11);
  const double order = std::log2(d01 / d12);
  EXPECT_GT(order, 1.7);
  EXPECT_LT(order, 2.5);
  EXPECT_LT(d12 / 3.0, 1e-6);
  RecordProperty("observed_order", std::to_string(order));
  RecordProperty("richardson_error", std::to_string(d12 / 3.0));
  std::printf("radial reference: max bin change %.3g -> %.3g, order %.2f\n", d01, d12, order);
}

}  // namespace
}  // namespace rwmi::validation
