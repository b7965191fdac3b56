// Reflecting walls (exact image reflection):
//  1. An initially uniform cloud in a closed box stays uniform. Uniform positions are iid, the
//     reflected walk preserves the uniform density, so the node counts are multinomial; the
//     chi-square statistic over the 1000 cells is compared with its 1 - 1e-6 quantile
//     (Wilson-Hilferty). The step length is 0.3 box lengths, so single and multiple reflections
//     happen every step; any leak or pile-up at the walls (e.g. clamping) fails by far.
//  2. A point source 0.5 sigma from a wall against the method-of-images solution
//     c(x) = G(x - x0) + G(x + x0) (the far wall's images are included but negligible). The
//     reflected Gaussian step samples the reflected Brownian transition density exactly, so the
//     only error is sampling: chi-square of the x histogram (bins with >= 15 expected counts,
//     the tail merged into one bin) against its 1 - 1e-6 quantile, and the relative L2 error of
//     the profile against 2x its expected sampling size (as in validate_point_source.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "solver/common/timer.hpp"
#include "solver/rwm/concentration.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "tests/validation/rwm/validation_cases.hpp"
#include "tests/validation/rwm/validation_output.hpp"
#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {
namespace {

// Upper quantile of chi^2 with k degrees of freedom for the standard normal quantile z
// (Wilson-Hilferty; relative accuracy ~1e-3 for k >= 10, far better than needed here).
double chi2_quantile(int k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}
constexpr double kZ1e6 = 4.753;  // standard normal upper 1e-6 quantile

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace

void validate_closed_box_uniform() {
  Stopwatch clock;
  const double L = 0.01;
  const SoluteDomain domain =
      make_box_domain(Vec3::Zero(), Vec3::Constant(L), FaceBoundary::kReflecting);
  const std::uint64_t n = kTier.uniform_particles;
  SoluteParticles p;
  SoluteLedger ledger;
  ledger.record_injected(add_uniform_box(p, domain.lo, domain.hi, n, 0, 77));
  const double sigma = 0.3 * L, dt = 1e-3;
  const RandomWalkParams params{sigma * sigma / (2 * dt), dt, 5, 0};
  const NodeGrid grid = node_grid_for(domain, L / 10);
  std::ofstream csv(output_path("rwm_closed_box_uniform.csv"));
  csv << "case,step,chi2,dof,critical\n";
  double worst = 0, critical = 0;
  for (int step = 0; step < 50; ++step) {
    random_walk_step(p, ZeroFlow{}, domain, params, step, ledger);
    if ((step + 1) % 10 != 0) continue;
    ASSERT_EQ(p.size(), n);
    ASSERT_TRUE(ledger.balanced()) << ledger.summary();
    std::vector<std::uint32_t> counts;
    count_per_node(p, grid, counts);
    const double expected = static_cast<double>(n) / counts.size();
    double chi2 = 0;
    for (auto c : counts) chi2 += (c - expected) * (c - expected) / expected;
    const int dof = static_cast<int>(counts.size()) - 1;
    critical = chi2_quantile(dof, kZ1e6);
    EXPECT_LT(chi2, critical) << "step " << step + 1;
    worst = std::max(worst, chi2);
    csv << "rwm_closed_box_uniform," << step + 1 << ',' << chi2 << ',' << dof << ',' << critical
        << '\n';
  }
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_TRUE(domain.contains(p.position(i)));
  std::ostringstream fields;
  fields << "tier=" << kTier.name << " N=" << n << " chi2_max=" << worst << " dof=999"
         << " chi2_critical=" << critical << " wall_s=" << clock.seconds();
  write_summary("rwm_closed_box_uniform", fields.str());
}

void validate_wall_images() {
  Stopwatch clock;
  const double D = 1e-3, dt = 2e-4, x0 = 0.005, width = 0.12, bin = 1e-3;
  SoluteDomain domain =
      make_box_domain(Vec3::Zero(), Vec3(width, 0.02, 0.02), FaceBoundary::kPeriodic);
  domain.faces[kXMinus] = domain.faces[kXPlus] = FaceBoundary::kReflecting;
  const std::uint64_t n = kTier.wall_source_particles;
  SoluteParticles p;
  SoluteLedger ledger;
  ledger.record_injected(add_point_source(p, Vec3(x0, 0.01, 0.01), n, 0));
  const RandomWalkParams params{D, dt, 99, 0};
  std::ofstream csv(output_path("rwm_wall_images.csv"));
  csv << "case,time_s,x_lo_m,x_hi_m,count,expected_images,expected_free\n";
  double worst_l2 = 0, worst_ratio = 0;
  int step = 0;
  for (const int checkpoint : {50, 250}) {
    for (; step < checkpoint; ++step) random_walk_step(p, ZeroFlow{}, domain, params, step, ledger);
    ASSERT_EQ(p.size(), n);
    const double t = step * dt, s = std::sqrt(2 * D * t);
    // P(x in [a, b)) for the reflected Gaussian: images at 2 k width +- x0.
    auto probability = [&](double a, double b) {
      double q = 0;
      for (int k = -1; k <= 1; ++k)
        for (double c : {2 * k * width + x0, 2 * k * width - x0})
          q += normal_cdf((b - c) / s) - normal_cdf((a - c) / s);
      return q;
    };
    // Bins of 1 mm while the expectation is >= 15, then one tail bin to the far wall.
    std::vector<double> edges = {0.0};
    while (n * probability(edges.back(), edges.back() + bin) >= 15.0)
      edges.push_back(edges.back() + bin);
    edges.push_back(width);
    const int bins = static_cast<int>(edges.size()) - 1;
    std::vector<double> counts(bins, 0.0);
    for (double x : p.x) {
      const int b = std::min(bins - 1, static_cast<int>(x / bin));
      counts[b] += 1;
    }
    double chi2 = 0, d2 = 0, e2 = 0, var = 0;
    for (int b = 0; b < bins; ++b) {
      const double expected = n * probability(edges[b], edges[b + 1]);
      const double free =
          n * (normal_cdf((edges[b + 1] - x0) / s) - normal_cdf((edges[b] - x0) / s));
      chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
      if (b < bins - 1) {  // profile error over the 1 mm bins
        d2 += (counts[b] - expected) * (counts[b] - expected);
        e2 += expected * expected;
        var += expected;
      }
      csv << "rwm_wall_images," << t << ',' << edges[b] << ',' << edges[b + 1] << ',' << counts[b]
          << ',' << expected << ',' << free << '\n';
    }
    EXPECT_LT(chi2, chi2_quantile(bins - 1, kZ1e6)) << "t " << t << " bins " << bins;
    const double l2 = std::sqrt(d2 / e2), noise = std::sqrt(var / e2);
    EXPECT_LT(l2, 2 * noise) << "t " << t;
    worst_l2 = std::max(worst_l2, l2);
    worst_ratio = std::max(worst_ratio, l2 / noise);
  }
  std::ostringstream fields;
  fields << "tier=" << kTier.name << " N=" << n << " profile_rel_l2_error_max=" << worst_l2
         << " error_over_sampling_noise_max=" << worst_ratio << " wall_s=" << clock.seconds();
  write_summary("rwm_wall_images", fields.str());
}
}  // namespace rwmi::validation
