// Validation 3b of issue 12: N solute particles spread uniformly over a spherical shell of
// radius r0 = 2 R around a fixed reflecting sphere of radius R = sigma = sqrt(2 D t_end)
// (shell_case.hpp). The problem is spherically symmetric, so the radial distribution is the 1-D
// problem that radial_reference.cpp solves by finite volumes (its convergence is checked in
// test_radial_reference.cpp: Richardson error < 1e-6 per bin, far below the noise here).
//
// Measured: the histogram of r = |x - c| in bins of 0.1 sigma over [R, R + 5 sigma] at t_end,
// against N times the reference's mass in each bin. Tolerances:
//  * chi^2 over the bins plus one tail bin, below its 1 - 1e-6 quantile (Wilson-Hilferty):
//    pure multinomial sampling noise, as in the rwm validations;
//  * the relative L2 error of the profile below 2 E_noise + kappa, E_noise the expected
//    relative L2 size of Poisson noise, kappa = 0.01 the allowance for the time step of the
//    walk: a specular reflection about the tangent plane at the crossing misplaces the particle
//    by O(l^2 / R) with the step length l = sigma / 10 here, a relative density error of order
//    (l / R)^2 = 0.01 in the layer next to the sphere.
// The same histogram against the free shell solution (no sphere) must fail the L2 tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "solver/common/rng.hpp"
#include "solver/common/timer.hpp"
#include "tests/validation/coupling/coupled_walk.hpp"
#include "tests/validation/coupling/coupling_validation.hpp"
#include "tests/validation/coupling/radial_reference.hpp"
#include "tests/validation/coupling/shell_case.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kZ1e6 = 4.753;  // standard normal upper 1e-6 quantile

double chi2_quantile(int k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

// N points uniform on the sphere |x - centre| = r (normalised Gaussian triples, counter RNG).
void add_shell(SoluteParticles& p, const Vec3& centre, double r, std::uint64_t n) {
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto z = counter_normals3(31, i, 0);
    const Vec3 u = Vec3(z[0], z[1], z[2]).normalized();
    p.push_back(centre + r * u, i);
  }
}

// ∫_a^b 4π r² c_free dr (midpoint rule, 64 sub-intervals).
double free_probability(double a, double b, const ShellCase& c) {
  double sum = 0.0;
  const int m = 64;
  const double h = (b - a) / m;
  for (int k = 0; k < m; ++k) {
    const double r = a + (k + 0.5) * h;
    sum += 4.0 * kPi * r * r * free_shell_density(r, c.shell_radius(), c.diffusion, c.t_end) * h;
  }
  return sum;
}

}  // namespace

void validate_sphere_shell() {
  Stopwatch clock;
  const ShellCase c;
  const RadialSolution reference = solve_radial(c.problem(2400, 2000));
  const double s = c.sigma(), half = c.radius() + 8.0 * s;
  CoupledWalk w;
  const Vec3 centre = Vec3::Zero();
  add_fixed_sphere(w, centre, c.radius());
  w.domain = make_box_domain(Vec3::Constant(-half), Vec3::Constant(half),
                             FaceBoundary::kReflecting);  // 6 sigma beyond the shell
  w.walk = RandomWalkParams{c.diffusion, c.t_end / c.walk_steps, 77, 0};
  const std::uint64_t n = kCouplingTier.shell_particles;
  add_shell(w.particles, centre, c.shell_radius(), n);
  w.ledger.record_injected(n);
  run_coupled(w, c.walk_steps);
  if (::testing::Test::HasFatalFailure()) return;
  const int bins = static_cast<int>(std::lround((c.bins_end() - c.radius()) / c.bin()));
  std::vector<double> count(bins + 1, 0.0);  // the last one: r >= bins_end
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const double r = (w.particles.position(i) - centre).norm();
    count[std::min(bins, static_cast<int>(std::floor((r - c.radius()) / c.bin())))] += 1.0;
  }
  std::ofstream csv(output_path("coupling_sphere_shell.csv"));
  csv << "case,time_s,r_lo_m,r_hi_m,count,expected_reference,expected_free\n";
  double chi2 = 0, d2 = 0, d2_free = 0, e2 = 0, var = 0;
  for (int b = 0; b <= bins; ++b) {
    const double lo = c.radius() + b * c.bin();
    const double hi = b < bins ? lo + c.bin() : c.problem(1, 1).outer_radius;
    const double expected = n * reference.probability(lo, hi);
    const double free = n * free_probability(lo, hi, c);
    chi2 += (count[b] - expected) * (count[b] - expected) / expected;
    if (b < bins) {
      d2 += (count[b] - expected) * (count[b] - expected);
      d2_free += (count[b] - free) * (count[b] - free);
      e2 += expected * expected;
      var += expected;
    }
    csv << "coupling_sphere_shell," << c.t_end << ',' << lo << ',' << hi << ',' << count[b] << ','
        << expected << ',' << free << '\n';
  }
  const double critical = chi2_quantile(bins, kZ1e6);
  const double l2 = std::sqrt(d2 / e2), noise = std::sqrt(var / e2), kappa = 0.01;
  const double l2_free = std::sqrt(d2_free / e2);
  EXPECT_LT(chi2, critical);
  EXPECT_LT(l2, 2.0 * noise + kappa) << "noise " << noise;
  EXPECT_GT(l2_free, 2.0 * noise + kappa) << "the free solution should not pass";
  EXPECT_GT(w.stats.outside_inside, n / 100);
  std::ostringstream fields;
  fields << "tier=" << kCouplingTier.name << " N=" << n << " R_over_sigma=1"
         << " chi2=" << chi2 << " dof=" << bins << " chi2_critical=" << critical
         << " profile_rel_l2_error=" << l2 << " tolerance=" << 2.0 * noise + kappa
         << " free_solution_error=" << l2_free << " reflections=" << w.stats.outside_inside
         << " returned_to_start=" << w.stats.returned_to_start
         << " bisections_mean=" << w.stats.mean_bisections()
         << " bisections_max=" << w.stats.bisection_max << " wall_s=" << clock.seconds();
  write_summary("coupling_sphere_shell", fields.str());
}

}  // namespace rwmi::validation
