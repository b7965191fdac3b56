// Validation 3a of issue 12: a point source at distance h = 0.5 sigma from a fixed reflecting
// sphere of radius R = 50 sigma, sigma = sqrt(2 D t) at the checkpoints (D = 1e-3 m^2/s,
// dt = 2e-4 s). To the cloud the sphere is nearly its tangent plane x = 0, and the solution is
// the method of images, C = C_free(x - x_s) + C_free(x - x_s'), x_s' = -x_s.
//
// Measured: the histogram of the axial coordinate x (distance from the tangent plane) of the
// particles within a cylinder of radius sigma around the normal through the source, in bins of
// 0.25 sigma over [0, 4 sigma]. With images the expectation factorises exactly:
//   E n_b = N (1 - exp(-1/2)) [Phi((b-h)/s) - Phi((a-h)/s) + Phi((b+h)/s) - Phi((a+h)/s)].
// Tolerance of the relative L2 error of the profile: 2 E_noise + kappa.
//  * E_noise: the counts are Poisson (multinomial), relative std 1/sqrt(E n_b) per bin, and the
//    expected relative L2 size of the noise is sqrt(sum E n_b) / sqrt(sum (E n_b)^2); the error
//    exceeds 2 E_noise with negligible probability (chi^2 of >= 16 bins, as in the rwm
//    validations).
//  * kappa = 2 sigma / R = 0.04, the curvature correction: the sphere falls below its tangent
//    plane by rho^2 / (2 R); over the cloud's lateral spread (mean rho^2 = 2 sigma^2) the
//    reflecting surface is on average ~sigma^2 / R farther than the plane, and the profile,
//    whose scale is sigma, changes by O(sigma / R) relative.
// The free solution (no image) is also compared and must fail by far: the test can fail.
// The specular reflection of a Gaussian step off a plane samples the reflected transition
// density exactly, so the time step adds no error beyond the curvature one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "solver/common/timer.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "tests/validation/coupling/coupled_walk.hpp"
#include "tests/validation/coupling/coupling_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

namespace {

constexpr double kD = 1e-3, kDt = 2e-4;

struct ProfileError {
  double images = 0.0, free = 0.0, noise = 0.0;
};

// Axial profile of the particles within `cylinder` of the axis at time t; CSV rows appended.
ProfileError axial_profile(const SoluteParticles& p, double h, double t, double cylinder,
                           std::ostream& csv) {
  const double s = std::sqrt(2.0 * kD * t), bin = 0.25 * s;
  const int bins = 16;
  std::vector<double> count(bins, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] * p.y[i] + p.z[i] * p.z[i] >= cylinder * cylinder) continue;
    const int b = static_cast<int>(std::floor(std::max(p.x[i], 0.0) / bin));
    if (b < bins) count[b] += 1.0;
  }
  const double lateral = 1.0 - std::exp(-cylinder * cylinder / (2.0 * s * s));
  const double n = static_cast<double>(p.size());
  double d_img = 0, d_free = 0, e2 = 0, var = 0;
  for (int b = 0; b < bins; ++b) {
    const double lo = b * bin, hi = lo + bin;
    const double direct = normal_cdf((hi - h) / s) - normal_cdf((lo - h) / s);
    const double image = normal_cdf((hi + h) / s) - normal_cdf((lo + h) / s);
    const double expected = n * lateral * (direct + image), free = n * lateral * direct;
    d_img += (count[b] - expected) * (count[b] - expected);
    d_free += (count[b] - free) * (count[b] - free);
    e2 += expected * expected;
    var += expected;
    csv << "coupling_sphere_images," << t << ',' << lo << ',' << hi << ',' << count[b] << ','
        << expected << ',' << free << '\n';
  }
  return {std::sqrt(d_img / e2), std::sqrt(d_free / e2), std::sqrt(var / e2)};
}

}  // namespace

void validate_large_sphere_images() {
  Stopwatch clock;
  const double s_end = std::sqrt(2.0 * kD * 250 * kDt);  // sigma at the last checkpoint
  const double radius = 50.0 * s_end, h = 0.5 * std::sqrt(2.0 * kD * 50 * kDt);
  CoupledWalk w;
  add_fixed_sphere(w, Vec3(-radius, 0.0, 0.0), radius);  // tangent plane x = 0
  // Reflecting faces 10 sigma away from the source (never reached); x- inside the sphere.
  w.domain =
      make_box_domain(Vec3(-2.0 * s_end, -10.0 * s_end, -10.0 * s_end),
                      Vec3(12.0 * s_end, 10.0 * s_end, 10.0 * s_end), FaceBoundary::kReflecting);
  w.walk = RandomWalkParams{kD, kDt, 2024, 0};
  const std::uint64_t n = kCouplingTier.image_particles;
  w.ledger.record_injected(add_point_source(w.particles, Vec3(h, 0.0, 0.0), n, 0));
  std::ofstream csv(output_path("coupling_sphere_images.csv"));
  csv << "case,time_s,x_lo_m,x_hi_m,count,expected_images,expected_free\n";
  double worst = 0.0, worst_ratio = 0.0, free_min = 1e300, tolerance = 0.0;
  for (const int checkpoint : {50, 250}) {
    run_coupled(w, checkpoint - static_cast<int>(w.step));
    if (::testing::Test::HasFatalFailure()) return;
    const double t = w.step * kDt, s = std::sqrt(2.0 * kD * t);
    const ProfileError e = axial_profile(w.particles, h, t, s, csv);
    const double kappa = 2.0 * s / radius;
    tolerance = 2.0 * e.noise + kappa;
    EXPECT_LT(e.images, tolerance) << "t " << t << " noise " << e.noise << " kappa " << kappa;
    EXPECT_GT(e.free, 3.0 * tolerance) << "the plain free solution should not pass";
    worst = std::max(worst, e.images);
    worst_ratio = std::max(worst_ratio, e.images / tolerance);
    free_min = std::min(free_min, e.free);
  }
  EXPECT_GT(w.stats.outside_inside, n / 10);  // the sphere did reflect (type IV)
  std::ostringstream fields;
  fields << "tier=" << kCouplingTier.name << " N=" << n << " R_over_sigma=50"
         << " profile_rel_l2_error_max=" << worst << " tolerance_last=" << tolerance
         << " error_over_tolerance_max=" << worst_ratio << " free_solution_error_min=" << free_min
         << " reflections=" << w.stats.outside_inside
         << " returned_to_start=" << w.stats.returned_to_start
         << " bisections_mean=" << w.stats.mean_bisections()
         << " bisections_max=" << w.stats.bisection_max << " wall_s=" << clock.seconds();
  write_summary("coupling_sphere_images", fields.str());
}

}  // namespace rwmi::validation
