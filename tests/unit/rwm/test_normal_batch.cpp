#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "solver/common/rng.hpp"
#include "solver/rwm/normal_batch.hpp"

namespace rwmi {
namespace {

// Ids with high bits set too, so both halves of the 64-bit id reach the counter.
std::uint64_t test_id(int block, int lane) {
  return 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(block * kNormalBatch + lane + 1);
}

TEST(NormalBatch, PhiloxWordsAreBitIdenticalToTheReference) {
  for (int block = 0; block < 200; ++block) {
    std::uint64_t ids[kNormalBatch];
    for (int i = 0; i < kNormalBatch; ++i) ids[i] = test_id(block, i);
    const std::uint64_t seed = 0x123456789ABCDEFull + block;
    const std::uint64_t counter = (block % 2 ? (1ull << 40) : 0) + block;
    std::uint32_t words[4][kNormalBatch];
    philox_words_batch(seed, ids, counter, words);
    for (int i = 0; i < kNormalBatch; ++i) {
      const auto ref = philox_words(seed, ids[i], counter);
      for (int r = 0; r < 4; ++r) ASSERT_EQ(words[r][i], ref[r]) << "block " << block;
    }
  }
}

// log(u) for u = (w + 1) 2^-32, the generator's inputs, across the whole range (including
// u = 1 and the smallest u = 2^-32): the series is accurate to ~1e-16 relative, so 4e-16
// relative (a couple of ulp of the result) is the bound; the absolute bound 1e-16 covers
// log(u) ~ 0 near u = 1.
TEST(NormalBatch, LogApproximationMatchesStdLog) {
  for (std::uint64_t k = 0; k <= 200000; ++k) {
    const std::uint64_t w = (k * 21474ull) & 0xFFFFFFFFull;
    for (double u : {(static_cast<double>(w) + 1.0) / 4294967296.0, 1.0 - k * 1e-16,
                     std::ldexp(1.0, -static_cast<int>(k % 33))}) {
      if (!(u > 0.0 && u <= 1.0)) continue;
      const double ref = std::log(u);
      ASSERT_NEAR(fast_log_unit(u), ref, 4e-16 * std::fabs(ref) + 1e-16) << u;
    }
  }
}

// sin/cos of 2 pi v: the reduction is exact and the series error is < 5e-17, so the result is
// within ~2 ulp of std:: applied to the rounded argument 2 pi v, which itself is off by up to
// half an ulp of 2 pi (~4.4e-16): bound 1e-15 absolute.
TEST(NormalBatch, SinCosApproximationMatchesStd) {
  for (int k = 0; k < 100000; ++k) {
    const double v = (static_cast<double>(k) * 42949.0 + 0.5 * k) / 4294967296.0;
    const double vv = v - std::floor(v);
    double s, c;
    fast_sincos_turns(vv, s, c);
    ASSERT_NEAR(s, std::sin(6.283185307179586 * vv), 1e-15) << vv;
    ASSERT_NEAR(c, std::cos(6.283185307179586 * vv), 1e-15) << vv;
  }
  for (double v : {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0 - 1.0 / 4294967296.0}) {
    double s, c;
    fast_sincos_turns(v, s, c);
    EXPECT_NEAR(s, std::sin(6.283185307179586 * v), 1e-15) << v;
    EXPECT_NEAR(c, std::cos(6.283185307179586 * v), 1e-15) << v;
  }
}

// Normals = r cos/sin with r <= sqrt(2 * 32 ln 2) = 6.7: the radius is within ~1e-15 relative
// and the angle terms within 1e-15 absolute, so the normals agree with the reference to better
// than 1e-13 absolute -- the batch generator is the reference up to rounding.
TEST(NormalBatch, NormalsMatchTheScalarReference) {
  double worst = 0.0;
  for (int block = 0; block < 20000; ++block) {
    std::uint64_t ids[kNormalBatch];
    for (int i = 0; i < kNormalBatch; ++i) ids[i] = block * kNormalBatch + i;
    double n0[kNormalBatch], n1[kNormalBatch], n2[kNormalBatch];
    counter_normals3_batch(42, ids, 7 + block % 3, n0, n1, n2);
    for (int i = 0; i < kNormalBatch; ++i) {
      const auto ref = counter_normals3(42, ids[i], 7 + block % 3);
      worst = std::max(
          {worst, std::fabs(n0[i] - ref[0]), std::fabs(n1[i] - ref[1]), std::fabs(n2[i] - ref[2])});
    }
  }
  EXPECT_LT(worst, 1e-13);
}

// Moments of 3.2e5 x 3 batch normals: mean std 1/sqrt(N), variance std sqrt(2/N), fourth
// moment 3 with std sqrt(96/N); tolerances 5 standard deviations.
TEST(NormalBatch, NormalsHaveGaussianMoments) {
  const int blocks = 20000;
  const double n = blocks * kNormalBatch;
  double s1[3] = {0, 0, 0}, s2[3] = {0, 0, 0}, s4[3] = {0, 0, 0};
  for (int block = 0; block < blocks; ++block) {
    std::uint64_t ids[kNormalBatch];
    for (int i = 0; i < kNormalBatch; ++i) ids[i] = block * kNormalBatch + i;
    double z[3][kNormalBatch];
    counter_normals3_batch(3, ids, 11, z[0], z[1], z[2]);
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < kNormalBatch; ++i) {
        s1[d] += z[d][i];
        s2[d] += z[d][i] * z[d][i];
        s4[d] += std::pow(z[d][i], 4);
      }
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(s1[d] / n, 0.0, 5.0 / std::sqrt(n));
    EXPECT_NEAR(s2[d] / n, 1.0, 5.0 * std::sqrt(2.0 / n));
    EXPECT_NEAR(s4[d] / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  }
}

}  // namespace
}  // namespace rwmi
