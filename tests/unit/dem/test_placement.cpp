// Placement of bodies for scenes (solver/dem/placement.hpp), drawn from the counter RNG:
// random sequential fills are disjoint and inside the region (also around occupied spheres),
// report a failure when the region is full, and are a pure function of the seed; orientations
// are uniform on SO(3) and velocities Gaussian, checked statistically.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/dem/placement.hpp"

namespace rwmi::dem {
namespace {

std::vector<double> mixed_radii(int n) {
  std::vector<double> r;
  for (int k = 0; k < n; ++k) r.push_back(0.03 + 0.02 * (k % 3));  // 0.03, 0.05, 0.07
  return r;
}

void expect_disjoint_and_inside(const std::vector<Vec3>& x, const std::vector<double>& r,
                                const Vec3& lo, const Vec3& hi,
                                const std::vector<Sphere>& occupied) {
  ASSERT_EQ(x.size(), r.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(x[i][a] - r[i], lo[a]) << i;
      EXPECT_LE(x[i][a] + r[i], hi[a]) << i;
    }
    for (std::size_t j = i + 1; j < x.size(); ++j)
      EXPECT_GE((x[i] - x[j]).norm(), r[i] + r[j]) << i << " " << j;
    for (const Sphere& s : occupied) EXPECT_GE((x[i] - s.centre).norm(), r[i] + s.radius) << i;
  }
}

TEST(Placement, FillIsDisjointInsideTheRegionAndAroundOccupiedSpheres) {
  const Vec3 lo(0.0, 0.0, 0.0), hi(1.0, 1.0, 0.6);
  const std::vector<double> r = mixed_radii(150);  // 17 % of the region's volume
  const std::vector<Sphere> occupied = {{Vec3(0.5, 0.5, 0.3), 0.2}, {Vec3(0.0, 0.0, 0.0), 0.1}};
  const std::vector<Vec3> x = random_sequential_fill(lo, hi, r, 7, occupied);
  expect_disjoint_and_inside(x, r, lo, hi, occupied);
}

TEST(Placement, FillIsAPureFunctionOfTheSeed) {
  const Vec3 lo(-1.0, -1.0, -1.0), hi(1.0, 1.0, 1.0);
  const std::vector<double> r = mixed_radii(100);
  EXPECT_EQ(random_sequential_fill(lo, hi, r, 3), random_sequential_fill(lo, hi, r, 3));
  EXPECT_NE(random_sequential_fill(lo, hi, r, 3), random_sequential_fill(lo, hi, r, 4));
}

TEST(Placement, FullRegionReturnsFewerCentres) {
  // 30 spheres of radius 0.3 in a unit cube: at most 8 fit (a sphere of diameter 0.6 per
  // octant at best), so the fill must stop short and report it by returning fewer.
  const std::vector<double> r(30, 0.3);
  const std::vector<Vec3> x = random_sequential_fill(Vec3::Zero(), Vec3::Ones(), r, 1, {}, 200);
  EXPECT_LT(x.size(), r.size());
  EXPECT_GE(x.size(), 1u);
  const std::vector<double> placed(r.begin(), r.begin() + x.size());
  expect_disjoint_and_inside(x, placed, Vec3::Zero(), Vec3::Ones(), {});
}

// Haar measure on SO(3): every matrix entry has mean 0, and E[R_ij R_kl] = delta_ik delta_jl / 3
// (the columns are orthonormal, each uniform on the sphere, and rows likewise). Together these
// are the averages of the representations of degree 1 and 2, which vanish only for the uniform
// distribution among the distributions they can tell apart. Each sample mean is compared with
// its expectation to 5 standard errors (sample standard deviation / sqrt(N)); a correct
// generator fails one of the 90 checks with probability ~1e-4.
TEST(Placement, OrientationsAreUniformOnSO3) {
  const int n = 20000;
  double mean[3][3] = {}, mean2[3][3][3][3] = {}, sq2[3][3][3][3] = {};
  for (int s = 0; s < n; ++s) {
    const Eigen::Quaterniond q = random_orientation(11, static_cast<std::uint64_t>(s));
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
    const Mat3 m = q.toRotationMatrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        mean[i][j] += m(i, j) / n;
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) {
            const double p = m(i, j) * m(k, l);
            mean2[i][j][k][l] += p / n;
            sq2[i][j][k][l] += p * p / n;
          }
      }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      // Var R_ij = E[R_ij^2] = 1/3.
      EXPECT_NEAR(mean[i][j], 0.0, 5.0 * std::sqrt(1.0 / 3.0 / n)) << i << j;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          const double expected = (i == k && j == l) ? 1.0 / 3.0 : 0.0;
          const double m = mean2[i][j][k][l];
          const double se = std::sqrt(std::max(0.0, sq2[i][j][k][l] - m * m) / n);
          EXPECT_NEAR(m, expected, 5.0 * se + 1e-12) << i << j << k << l;
        }
    }
}

// Velocity components: mean 0 and variance speed^2, to 5 standard errors (se of the mean
// speed / sqrt(N), of the variance speed^2 sqrt(2 / N) for a normal).
TEST(Placement, VelocitiesAreGaussianWithTheGivenSpread) {
  const int n = 20000;
  const double speed = 0.3;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (int s = 0; s < n; ++s) {
    const Vec3 v = random_velocity(5, static_cast<std::uint64_t>(s), speed);
    sum += v;
    sum2 += v.cwiseProduct(v);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sum[a] / n, 0.0, 5.0 * speed / std::sqrt(n)) << a;
    EXPECT_NEAR(sum2[a] / n, speed * speed, 5.0 * speed * speed * std::sqrt(2.0 / n)) << a;
  }
  EXPECT_EQ(random_velocity(5, 3, 0.0), Vec3::Zero());
}

}  // namespace
}  // namespace rwmi::dem
