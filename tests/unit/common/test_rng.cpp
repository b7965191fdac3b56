#include <gtest/gtest.h>

#include <cmath>

#include "solver/common/rng.hpp"

namespace rwmi {
namespace {

TEST(CounterRng, IsAPureFunctionOfSeedIdAndCounter) {
  const auto a = counter_normals3(7, 12345, 99);
  const auto b = counter_normals3(7, 12345, 99);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, counter_normals3(8, 12345, 99));
  EXPECT_NE(a, counter_normals3(7, 12346, 99));
  EXPECT_NE(a, counter_normals3(7, 12345, 100));
}

// Moments of 3e5 x 3 deviates: the sample mean has std 1/sqrt(N) and the sample variance
// std sqrt(2/N); the tolerances are 5 standard deviations.
TEST(CounterRng, NormalsHaveUnitVarianceAndZeroMean) {
  const int n = 300000;
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, cross = 0;
  for (int i = 0; i < n; ++i) {
    const auto z = counter_normals3(1, i, 3);
    for (int d = 0; d < 3; ++d) {
      sum[d] += z[d];
      sum2[d] += z[d] * z[d];
    }
    cross += z[0] * z[2];
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(sum[d] / n, 0.0, 5.0 / std::sqrt(n));
    EXPECT_NEAR(sum2[d] / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  }
  EXPECT_NEAR(cross / n, 0.0, 5.0 / std::sqrt(n));
}

}  // namespace
}  // namespace rwmi
