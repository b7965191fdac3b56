// Paper §3.1: a point source in a 0.1 m periodic cube, D = 1e-3 m^2/s, dx = 1e-3 m,
// dt = 2e-4 s, with no flow (Eq. 31) and with u = (1, 0, 0) m/s (Eq. 34).
//
// What is compared, and why the tolerances are what they are:
//  * Per-axis variance about the exact centre x0 + u t, from unwrapped positions (each step's
//    periodic wrap is undone by tracking it, so the comparison is with the free-space solution),
//    against sigma^2 = 2 D t (Eq. 31/34). For N independent Gaussian displacements the relative
//    std of this estimator is sqrt(2/N); the tolerance is 5 of them (two-sided false-failure
//    probability 6e-7 per check).
//  * The mean against x0 + u t: std sigma/sqrt(N), tolerance 5 of them.
//  * Concentration profiles (Eq. 16, nearest node, m_s = 1 so C = n / dx^3 as Eq. 32) through
//    the centre along x, y and z: the average of the 2 x 2 node lines nearest to the centre
//    (symmetric about it). The exact expectation of a node's count is N times the Gaussian's
//    integral over its cell (with periodic images), so C_sim - C_cell is pure sampling noise:
//    Poisson with variance = expectation. Its expected relative L2 size E_noise follows from the
//    expectations; E_cell / E_noise is ~ sqrt(chi^2_k / k) with k >= 20 effective cells, and the
//    tolerance 2 E_noise is exceeded with probability < 1e-8. The relative L2 error against the
//    point values of Eq. 31/34 at the nodes is reported (the paper's comparison) and bounded by
//    2 E_noise + 0.01: the cell average differs from the point value by ~dx^2/(24 sigma^2) <
//    0.2 % here.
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

constexpr double kL = 0.1, kD = 1e-3, kDx = 1e-3, kDt = 2e-4;
constexpr int kImages = 2;  // periodic images -2..2: sigma <= 0.015 m, the rest < 1e-40

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// Probability that a 1D Gaussian (centre c, std s) wrapped on [0, L) falls in cell i.
double cell_probability(int i, double c, double s) {
  double p = 0.0;
  for (int m = -kImages; m <= kImages; ++m) {
    const double shift = c + m * kL;
    p += normal_cdf(((i + 1) * kDx - shift) / s) - normal_cdf((i * kDx - shift) / s);
  }
  return p;
}

// Point density of the same wrapped Gaussian at node i (Eq. 31 per axis).
double point_density(int i, double c, double s) {
  double g = 0.0;
  for (int m = -kImages; m <= kImages; ++m) {
    const double d = (i + 0.5) * kDx - c - m * kL;
    g += std::exp(-d * d / (2 * s * s)) / (std::sqrt(2 * M_PI) * s);
  }
  return g;
}

// The two node indices nearest to coordinate c (cell-centred nodes, periodic).
std::array<int, 2> nearest_two_nodes(double c, int n) {
  const int lo = static_cast<int>(std::floor(c / kDx - 0.5));
  return {((lo % n) + n) % n, ((lo + 1) % n + n) % n};
}

struct ProfileErrors {
  double e_cell = 0, e_eq = 0, e_noise = 0;
};

// Profile along `axis` through `centre` at time t; appends CSV rows.
ProfileErrors profile(const std::vector<std::uint32_t>& counts, const NodeGrid& g, int axis,
                      const Vec3& centre, double t, std::uint64_t n_particles, std::ostream& csv,
                      const std::string& case_name) {
  const double s = std::sqrt(2 * kD * t), volume = kDx * kDx * kDx;
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const auto nb = nearest_two_nodes(centre[b], g.n[b]);
  const auto nc = nearest_two_nodes(centre[c], g.n[c]);
  double sum_d2 = 0, sum_cell2 = 0, sum_eq_d2 = 0, sum_eq2 = 0, sum_var = 0;
  for (int i = 0; i < g.n[axis]; ++i) {
    double sim = 0, cell = 0, eq = 0, var = 0;
    for (int jb : nb)
      for (int jc : nc) {
        std::array<int, 3> idx;
        idx[axis] = i, idx[b] = jb, idx[c] = jc;
        const double n = counts[g.linear_index(idx[0], idx[1], idx[2])];
        double p = 1, d = 1;
        for (int a = 0; a < 3; ++a) {
          p *= cell_probability(idx[a], centre[a], s);
          d *= point_density(idx[a], centre[a], s);
        }
        sim += n / (4 * volume);
        cell += n_particles * p / (4 * volume);
        eq += n_particles * d / 4;  // Eq. 31 / 34 with M = N m_s, m_s = 1
        var += n_particles * p / (16 * volume * volume);
      }
    sum_d2 += (sim - cell) * (sim - cell);
    sum_cell2 += cell * cell;
    sum_eq_d2 += (sim - eq) * (sim - eq);
    sum_eq2 += eq * eq;
    sum_var += var;
    csv << case_name << ',' << t << ',' << "xyz"[axis] << ',' << (i + 0.5) * kDx << ',' << sim
        << ',' << cell << ',' << eq << '\n';
  }
  return {std::sqrt(sum_d2 / sum_cell2), std::sqrt(sum_eq_d2 / sum_eq2),
          std::sqrt(sum_var / sum_cell2)};
}

void run_point_source(const std::string& case_name, const Vec3& u, std::uint64_t seed) {
  Stopwatch clock;
  const std::uint64_t n = kTier.point_source_particles;
  const SoluteDomain domain =
      make_box_domain(Vec3::Zero(), Vec3::Constant(kL), FaceBoundary::kPeriodic);
  const NodeGrid grid = node_grid_for(domain, kDx);
  const Vec3 x0 = Vec3::Constant(0.5 * kL);
  SoluteParticles p;
  SoluteLedger ledger;
  ledger.record_injected(add_point_source(p, x0, n, 0));
  p.track_previous(true);  // to unwrap periodic crossings step by step
  std::vector<std::int32_t> wraps[3];
  for (auto& w : wraps) w.assign(n, 0);
  const RandomWalkParams params{kD, kDt, seed, 0};
  const VelocitySampler sampler = u.isZero() ? VelocitySampler(ZeroFlow{}) : ConstantFlow{u};
  std::ofstream csv(output_path(case_name + ".csv"));
  csv << "case,time_s,axis,position_m,c_sim,c_cell_exact,c_analytic\n";
  double worst_var = 0, worst_eq = 0, worst_cell_ratio = 0, first_eq = 0;
  int step = 0;
  for (const int checkpoint : {100, 250, 500}) {
    for (; step < checkpoint; ++step) {
      random_walk_step(p, sampler, domain, params, step, ledger);
      const std::vector<double>* now[3] = {&p.x, &p.y, &p.z};
      const std::vector<double>* before[3] = {&p.x_prev, &p.y_prev, &p.z_prev};
      for (int a = 0; a < 3; ++a)
        for (std::size_t i = 0; i < n; ++i) {
          const double d = (*now[a])[i] - (*before[a])[i];
          wraps[a][i] += (d < -0.5 * kL) - (d > 0.5 * kL);
        }
    }
    ASSERT_TRUE(ledger.balanced()) << ledger.summary();
    ASSERT_EQ(p.size(), n);
    const double t = step * kDt, s2 = 2 * kD * t;
    const Vec3 centre_unwrapped = x0 + u * t;
    const std::vector<double>* coord[3] = {&p.x, &p.y, &p.z};
    for (int a = 0; a < 3; ++a) {
      double sum = 0, sum2 = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = (*coord[a])[i] + kL * wraps[a][i] - centre_unwrapped[a];
        sum += d;
        sum2 += d * d;
      }
      const double var_err = (sum2 / n - s2) / s2;
      EXPECT_LT(std::fabs(var_err), 5 * std::sqrt(2.0 / n)) << "axis " << a << " t " << t;
      EXPECT_LT(std::fabs(sum / n), 5 * std::sqrt(s2 / n)) << "axis " << a << " t " << t;
      worst_var = std::max(worst_var, std::fabs(var_err));
    }
    std::vector<std::uint32_t> counts;
    count_per_node(p, grid, counts);
    Vec3 centre;
    for (int a = 0; a < 3; ++a)
      centre[a] = centre_unwrapped[a] - kL * std::floor(centre_unwrapped[a] / kL);
    for (int a = 0; a < 3; ++a) {
      const ProfileErrors e = profile(counts, grid, a, centre, t, n, csv, case_name);
      EXPECT_LT(e.e_cell, 2 * e.e_noise) << "axis " << a << " t " << t;
      EXPECT_LT(e.e_eq, 2 * e.e_noise + 0.01) << "axis " << a << " t " << t;
      worst_eq = std::max(worst_eq, e.e_eq);
      if (checkpoint == 100) first_eq = std::max(first_eq, e.e_eq);
      worst_cell_ratio = std::max(worst_cell_ratio, e.e_cell / e.e_noise);
    }
  }
  std::ostringstream fields;
  fields << "tier=" << kTier.name << " N=" << n << " profile_rel_l2_error_t0.02=" << first_eq
         << " profile_rel_l2_error_max=" << worst_eq
         << " error_over_sampling_noise_max=" << worst_cell_ratio
         << " variance_rel_error_max=" << worst_var
         << " variance_tolerance=" << 5 * std::sqrt(2.0 / n) << " wall_s=" << clock.seconds();
  write_summary(case_name, fields.str());
}

}  // namespace

void validate_point_source_no_flow() {
  run_point_source("rwm_point_source_no_flow", Vec3::Zero(), 20240531);
}

void validate_point_source_constant_flow() {
  run_point_source("rwm_point_source_constant_flow", Vec3(1.0, 0.0, 0.0), 20240601);
}
}  // namespace rwmi::validation
