// The dispersion analysis of the oscillating bed (pipelines/study, paper §4) on synthetic input
// with known answers: a random walk with known D gives the σ² slope 2D within its sampling
// error; the layer-integrated Gaussian fit recovers σ exactly; the linear-range rule finds the
// break of a quadratic-then-linear curve; Spearman (Eq. 45, average ranks for ties) of a
// hand-checked table; realizations with different steps are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pipelines/study/dispersion_fit.hpp"
#include "pipelines/study/profile_fit.hpp"
#include "pipelines/study/realization_files.hpp"
#include "pipelines/study/spearman.hpp"
#include "solver/common/error.hpp"
#include "solver/common/rng.hpp"
#include "tests/support/unique_temp_dir.hpp"
#include "tests/unit/pipelines/study_synthetic.hpp"

namespace fs = std::filesystem;
using namespace rwmi::study;
using namespace study_testing;

namespace {

// Sampling variance of the least-squares slope S of σ̂²(t_i), i = first..last, estimated from
// N independent walkers z(t) = u + B(t) (u uniform in one layer, variance v0 = h²/12; B a
// Brownian motion with variance 2Dt). With the slope weights w_i = (t_i − t̄)/Σ(t_j − t̄)²
// (Σ w_i = 0, so the constant u² drops out) and m_ij = min(t_i, t_j),
//   S = (1/N) Σ_p Σ_i w_i z_p(t_i)²,  Cov(B_i, B_j) = 2D m_ij,  Cov(B_i², B_j²) = 2 (2D m_ij)²,
//   Var S = (1/N) Σ_ij w_i w_j [4 v0 (2D m_ij) + 2 (2D m_ij)²].
// (The estimator is the layer-integrated Gaussian fit rather than the sample variance; for a
// Gaussian band the two agree to O(1/N).)
double slope_variance(const std::vector<double>& t, std::size_t first, std::size_t last,
                      double diffusion, double v0, double walkers) {
  double mean = 0.0, sxx = 0.0;
  for (std::size_t i = first; i <= last; ++i) mean += t[i];
  mean /= double(last - first + 1);
  for (std::size_t i = first; i <= last; ++i) sxx += (t[i] - mean) * (t[i] - mean);
  double var = 0.0;
  for (std::size_t i = first; i <= last; ++i)
    for (std::size_t j = first; j <= last; ++j) {
      const double c = 2.0 * diffusion * std::min(t[i], t[j]);
      var += (t[i] - mean) * (t[j] - mean) / (sxx * sxx) * (4.0 * v0 * c + 2.0 * c * c);
    }
  return var / walkers;
}

TEST(StudyDispersion, RandomWalkGivesTwiceTheDiffusionCoefficient) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_study_walk");
  RandomWalkCase c;
  const int realizations = 4;
  std::vector<fs::path> folders;
  for (int r = 0; r < realizations; ++r) {
    folders.push_back(dir / ("run" + std::to_string(r)));
    write_random_walk(folders.back(), c, 1000 + r);
  }
  const DispersionAnalysis a = analyse_dispersion(folders, 5e-3);
  const std::vector<double> t = c.times();
  const double sd =
      std::sqrt(slope_variance(t, a.range.fit.first, a.range.fit.last, c.diffusion,
                               c.layer * c.layer / 12.0, double(realizations) * c.particles));
  std::printf("sigma^2 slope %.6g (2D = %.6g), sampling sd %.3g, fit range t = %g..%g s\n",
              a.sigma2_slope, 2.0 * c.diffusion, sd, t[a.range.fit.first], t[a.range.fit.last]);
  EXPECT_NEAR(a.sigma2_slope, 2.0 * c.diffusion, 4.0 * sd);
  EXPECT_LT(sd, 0.05 * 2.0 * c.diffusion);  // the test is sharp enough to mean something
  EXPECT_EQ(a.realizations, std::size_t(realizations));
  EXPECT_EQ(a.range.fit.last, t.size() - 1);
  // No bodies: no slip, so K and D_alpha are undefined (NaN) and the solid fraction is 0.
  EXPECT_EQ(a.slip.eq39, 0.0);
  EXPECT_TRUE(std::isnan(a.K));
  EXPECT_EQ(a.slip.phi, 0.0);
  // The band starts one layer thick: unresolved at t = 0 and left out of the fit.
  EXPECT_FALSE(a.sigma.front().fit.resolved);
  EXPECT_GE(a.range.fit.first, 1u);
}

TEST(StudyDispersion, GaussianFitRecoversSigmaOfAnExactProfile) {
  const double h = 1e-3;
  const std::vector<double> z = layer_centres(120, h);
  for (double sigma : {0.7e-3, 2.7e-3, 20e-3}) {
    const double mean = 0.0603, mass = 0.25;
    const GaussianFit f = fit_binned_gaussian(z, gaussian_layers(z, h, mass, mean, sigma), h);
    ASSERT_TRUE(f.resolved) << sigma;
    EXPECT_NEAR(f.sigma, sigma, 1e-8 * sigma);
    EXPECT_NEAR(f.mean, mean, 1e-8 * h);
    EXPECT_NEAR(f.mass, mass, 1e-8 * mass);
    EXPECT_LT(f.relative_residual, 1e-8);
  }
  // A band within one or two layers does not resolve σ.
  std::vector<double> one(z.size(), 0.0);
  one[60] = 1.0;
  EXPECT_FALSE(fit_binned_gaussian(z, one, h).resolved);
}

TEST(StudyDispersion, GaussianFitReportsTheResidualOfANonGaussianProfile) {
  const double h = 1e-3;
  const std::vector<double> z = layer_centres(60, h);
  std::vector<double> box(z.size(), 0.0);  // a top hat 10 layers wide
  for (int k = 25; k < 35; ++k) box[k] = 1.0;
  const GaussianFit f = fit_binned_gaussian(z, box, h);
  EXPECT_TRUE(f.resolved);
  EXPECT_GT(f.relative_residual, 0.02);
  EXPECT_NEAR(f.mean, 0.030, 1e-9);
}

// y = x² up to x = 1, then the tangent 2x − 1: the rule must start the fit at the break.
std::vector<double> quadratic_then_linear(const std::vector<double>& x, double noise) {
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double n = noise * rwmi::counter_normals3(7, i, 0)[0];
    y.push_back((x[i] < 1.0 ? x[i] * x[i] : 2.0 * x[i] - 1.0) + n);
  }
  return y;
}

TEST(StudyDispersion, LinearRangeStartsAtTheBreak) {
  std::vector<double> x;
  for (int i = 0; i <= 100; ++i) x.push_back(0.05 * i);
  const LinearRange exact = find_linear_range(x, quadratic_then_linear(x, 0.0), 0);
  EXPECT_EQ(exact.fit.first, 20u);  // x = 1
  EXPECT_NEAR(exact.fit.slope, 2.0, 1e-12);
  EXPECT_NEAR(exact.fit.offset, -1.0, 1e-12);
  // With noise (sd 0.01, 0.4 % of the rise): the break within the range where the quadratic
  // part's deviation from the line stays below the noise, and the slope within 1 %.
  const LinearRange noisy = find_linear_range(x, quadratic_then_linear(x, 0.01), 0);
  std::printf("noisy: fit from x = %g, slope %.5f, noise %.4g\n", x[noisy.fit.first],
              noisy.fit.slope, noisy.noise);
  EXPECT_GE(x[noisy.fit.first], 0.7);
  EXPECT_LE(x[noisy.fit.first], 1.3);
  EXPECT_NEAR(noisy.fit.slope, 2.0, 0.02);
  // A straight line throughout: the fit starts at the first usable point.
  const std::vector<double> line(x.begin(), x.end());
  EXPECT_EQ(find_linear_range(x, line, 3).fit.first, 3u);
  // The straight ranges are reported straight: slope change 0 exactly, and within the noise
  // (sd 0.01 on a line of slope 2 over >= 1.3 units per half: slope error ~0.01/(1.3^1.5 sqrt
  // (n/12)) ~ 0.3 %, so 5 % is > 10 sd).
  EXPECT_NEAR(exact.slope_change, 0.0, 1e-9);
  EXPECT_LT(std::abs(noisy.slope_change), 0.05);
  EXPECT_FALSE(curving(exact));
  EXPECT_FALSE(curving(noisy));
}

// sigma^2 = t^2 (ballistic spreading: never linear) passes the range rule, whose noise level
// is the tail's own curvature (it picks [3.8, 5]), but is reported as curving: each half's slope
// is 2 t at the mean of its points, so the change is (t_m + b) / (a + t_m) - 1 ~ 0.15.
TEST(StudyDispersion, QuadraticSigmaSquaredIsReportedCurving) {
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(0.05 * i);
    y.push_back(x.back() * x.back());
  }
  const LinearRange r = find_linear_range(x, y, 0);
  const double a = x[r.fit.first], b = x[r.fit.last];
  // The halves share the middle point: slopes exactly 2 x (mean of each half's points).
  const std::size_t m = (r.fit.first + r.fit.last) / 2;
  EXPECT_NEAR(r.slope_change, (x[m] + b) / (a + x[m]) - 1.0, 1e-9);
  EXPECT_GT(r.slope_change, kCurvingSlopeChange) << "range " << a << " to " << b;
  EXPECT_TRUE(curving(r));
}

TEST(StudySpearman, HandCheckedTableWithTies) {
  // a: 1 2 2 3 5 -> ranks 1 2.5 2.5 4 5;  b: 10 30 20 20 40 -> ranks 1 4 2.5 2.5 5.
  const std::vector<double> a = {1, 2, 2, 3, 5}, b = {10, 30, 20, 20, 40};
  EXPECT_EQ(average_ranks(a), (std::vector<double>{1, 2.5, 2.5, 4, 5}));
  EXPECT_EQ(average_ranks(b), (std::vector<double>{1, 4, 2.5, 2.5, 5}));
  // Pearson on the ranks: deviations from 3: a (-2,-.5,-.5,1,2), b (-2,1,-.5,-.5,2);
  // Σ products = 4 - .5 + .25 - .5 + 4 = 7.25, Σ a² = Σ b² = 9.5 -> 7.25/9.5.
  EXPECT_NEAR(spearman(a, b), 7.25 / 9.5, 1e-15);
  // Eq. 45 with these ranks: Σ d² = 0 + 2.25 + 0 + 2.25 + 0 = 4.5 -> 1 - 27/120 (differs with
  // ties).
  EXPECT_NEAR(spearman_eq45(a, b), 1.0 - 6.0 * 4.5 / 120.0, 1e-15);
  // Without ties both forms agree: c = 5 1 4 2 3 against 1..5: Σ d² = 16+1+1+4+4 = 26.
  const std::vector<double> c = {5, 1, 4, 2, 3}, n = {1, 2, 3, 4, 5};
  EXPECT_NEAR(spearman(c, n), 1.0 - 6.0 * 26.0 / 120.0, 1e-15);
  EXPECT_NEAR(spearman_eq45(c, n), spearman(c, n), 1e-15);
  // Monotonic, not linear: 1; reversed: -1; constant: undefined.
  EXPECT_NEAR(spearman(n, {1, 8, 27, 64, 125}), 1.0, 1e-15);
  EXPECT_NEAR(spearman(n, {9, 7, 5, 3, 1}), -1.0, 1e-15);
  EXPECT_TRUE(std::isnan(spearman(n, {2, 2, 2, 2, 2})));
  EXPECT_TRUE(std::isnan(spearman(n, {1, 2, std::nan(""), 4, 5})));
  const auto m = spearman_matrix({a, b, c});
  EXPECT_EQ(m[0][0], 1.0);
  EXPECT_EQ(m[0][1], m[1][0]);
}

TEST(StudySpearman, PaperTable1) {
  // The correlations of the paper's Table 1 with D_alpha, by hand. Ranks of D_alpha (sphere,
  // A-D): 4 1 3 5 2. C_c 1.00 0.99 0.98 0.99 0.97 has a tie: ranks 5 3.5 2 3.5 1, deviations
  // from 3 (2 .5 -1 .5 -2) against (1 -2 0 2 -1): 4 / sqrt(9.5 x 10). phi 1.00 0.99 0.97 0.98
  // 0.91: ranks 5 4 2 3 1, Σ d² = 1+9+1+4+1 = 16 -> 1 - 96/120 = 0.2. A_m increasing: ranks
  // 1..5, Σ d² = 9+1+0+1+9 = 20 -> 0.
  const std::vector<double> cc = {1.00, 0.99, 0.98, 0.99, 0.97};
  const std::vector<double> phi = {1.00, 0.99, 0.97, 0.98, 0.91};
  const std::vector<double> am = {78.54, 84.51, 93.28, 95.89, 118.49};
  const std::vector<double> da = {42738.54, 33778.02, 40102.24, 43746.82, 34747.87};
  EXPECT_NEAR(spearman(cc, da), 4.0 / std::sqrt(95.0), 1e-15);
  EXPECT_NEAR(spearman(phi, da), 0.2, 1e-15);
  EXPECT_NEAR(spearman(am, da), 0.0, 1e-15);
  EXPECT_NEAR(spearman(am, phi), -0.9, 1e-15);  // ranks 1..5 vs 5 4 2 3 1: Σ d² = 38
}

TEST(StudyFiles, RealizationsWithDifferentStepsAreRefusedByName) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_study_steps");
  const std::vector<double> z = layer_centres(10, 1e-3);
  const std::vector<std::vector<double>> mass(3, gaussian_layers(z, 1e-3, 1.0, 5e-3, 2e-3));
  write_profile_text(dir / "a", {0.0, 1.0, 2.0}, z, mass, 10);
  write_profile_text(dir / "b", {0.0, 1.0, 2.0}, z, mass, 20);
  try {
    average_profile_folders({dir / "a", dir / "b"});
    FAIL() << "no error";
  } catch (const rwmi::InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "b" / "profile_z.csv").string()), std::string::npos)
        << e.what();
  }
  // A missing column names the file and the header it needs.
  fs::create_directories(dir / "c");
  std::ofstream(dir / "c" / "profile_z.csv") << "step,time,z\n0,0,0.001\n";
  EXPECT_THROW(read_profile_z(dir / "c"), rwmi::InputError);
}

TEST(StudyFiles, WrittenFilesReadBack) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_study_io");
  std::vector<ProfileFrame> frames = {{0, 0.0, {0.0005, 0.0015}, {1.5e-7, 0.0}},
                                      {20, 0.125, {0.0005, 0.0015}, {1e-7, 5e-8}}};
  write_profile_z(dir, frames);
  const std::vector<ProfileFrame> back = read_profile_z(dir);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].step, 20);
  EXPECT_EQ(back[1].time, 0.125);
  EXPECT_EQ(back[1].z, frames[1].z);
  EXPECT_EQ(back[1].mass, frames[1].mass);
  DispersionSeries d{{0, 20},     {0.0, 0.125},     {0.1, -0.2},  {0.3, 0.4},
                     {0.1, 0.11}, {1.5e-7, 1.5e-7}, {0.0, -1e-12}};
  write_dispersion(dir, d);
  const DispersionSeries e = read_dispersion(dir);
  EXPECT_EQ(e.step, d.step);
  EXPECT_EQ(e.u_fluid, d.u_fluid);
  EXPECT_EQ(e.fluid_mass_change, d.fluid_mass_change);
  EXPECT_EQ(std::string(kDispersionHeader),
            "step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change");
  EXPECT_EQ(std::string(kProfileHeader), "step,time,z,mass");
}

TEST(StudyDispersion, SlipVelocityOfAnOscillatingBed) {
  // u_p = 0.02 sin(ωt), u = 0.015 sin(ωt − 0.3): amplitudes 0.02 and 0.015, so Eq. 39 (as the
  // paper simplifies it, magnitudes) gives 0.005; the rms of u − u_p over whole periods is
  // |0.015 e^{-0.3i} − 0.02| / √2.
  DispersionSeries d;
  const double w = 2.0 * 3.141592653589793 / 5.0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.01 * i;  // two periods
    d.step.push_back(i);
    d.time.push_back(t);
    d.u_particle.push_back(0.02 * std::sin(w * t));
    d.u_fluid.push_back(0.015 * std::sin(w * t - 0.3));
    d.solid_fraction.push_back(0.1 + 0.01 * std::sin(w * t));
    d.solute_mass.push_back(1.0);
    d.fluid_mass_change.push_back(0.0);
  }
  const SlipVelocity s = slip_velocity(d);
  EXPECT_NEAR(s.particle_amplitude, 0.02, 1e-6);
  EXPECT_NEAR(s.fluid_amplitude, 0.015, 1e-6);
  EXPECT_NEAR(s.eq39, 0.005, 2e-6);
  const double re = 0.015 * std::cos(0.3) - 0.02, im = -0.015 * std::sin(0.3);
  EXPECT_NEAR(s.time_averaged, std::sqrt((re * re + im * im) / 2.0), 1e-9);
  EXPECT_NEAR(s.phi, 0.1, 1e-12);
}

}  // namespace
