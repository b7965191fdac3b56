// ExactSum (solver/common/exact_sum.hpp): the sum of the body forces over links, threads and
// ranks. Its value must not depend on the order or the grouping of the terms, and must be the
// exact sum of the terms truncated at 2^-72 (checked against a sum in long double of terms that
// need no truncation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "solver/common/exact_sum.hpp"

namespace rwmi {
namespace {

// Terms like a body's momentum exchange over its links: mixed signs, magnitudes 1e-6 to 1,
// with a net sum much smaller than the terms (a body nearly at rest).
std::vector<double> link_like_terms(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-6.0, 0.0);
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = unit(rng) * std::pow(10.0, exponent(rng));
    t.push_back(x);
    t.push_back(-x * (1.0 + 1e-9 * unit(rng)));  // the near-cancelling partner
  }
  return t;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

double exact_value(const std::vector<double>& terms) {
  ExactSum s;
  for (const double x : terms) s.add(x);
  return s.value();
}

TEST(ExactSum, AnyOrderGivesTheSameBits) {
  std::vector<double> terms = link_like_terms(20000, 1);
  const double reference = exact_value(terms);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(terms.begin(), terms.end(), rng);
    EXPECT_TRUE(same_bits(exact_value(terms), reference)) << "trial " << trial;
  }
  // A plain double sum of the same terms does depend on the order (the reason for ExactSum).
  double forward = 0.0, backward = 0.0;
  for (const double x : terms) forward += x;
  for (auto it = terms.rbegin(); it != terms.rend(); ++it) backward += *it;
  EXPECT_FALSE(same_bits(forward, backward));
}

TEST(ExactSum, AnyGroupingGivesTheSameBits) {
  // Chunks (threads) and ranks: partial sums added in another grouping.
  const std::vector<double> terms = link_like_terms(10000, 3);
  const double reference = exact_value(terms);
  for (const std::size_t chunk : {1u, 7u, 64u, 1000u, 3333u}) {
    ExactSum total;
    for (std::size_t i = 0; i < terms.size(); i += chunk) {
      ExactSum part;
      for (std::size_t k = i; k < std::min(terms.size(), i + chunk); ++k) part.add(terms[k]);
      total.add(part);
    }
    EXPECT_TRUE(same_bits(total.value(), reference)) << "chunks of " << chunk;
  }
}

TEST(ExactSum, EqualsTheExactSumRoundedOnce) {
  // Terms that are multiples of 2^-72 lose nothing to the truncation: the value is their exact
  // sum rounded once. Sixty-four-bit long double holds these sums exactly (|sum| < 2^-8
  // needs 64 bits above 2^-72), so it is the reference.
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<std::int64_t> mantissa(-(std::int64_t{1} << 62),
                                                       std::int64_t{1} << 62);
  ExactSum s;
  long double reference = 0.0L;
  for (int i = 0; i < 1000; ++i) {
    const double x = std::ldexp(static_cast<double>(mantissa(rng) >> 10), -72 + 2);
    s.add(x);
    reference += static_cast<long double>(x);
  }
  EXPECT_TRUE(same_bits(s.value(), static_cast<double>(reference)));
}

TEST(ExactSum, TruncatesEachTermBelowTwoToTheMinus72) {
  ExactSum s;
  for (int i = 0; i < 1000; ++i) s.add(0x1p-73);  // each below the resolution: nothing
  EXPECT_EQ(s.value(), 0.0);
  ExactSum t;
  t.add(1.0);
  t.add(-0x1p-72);
  EXPECT_EQ(t.value(), 1.0 - 0x1p-72);  // rounded once: 1 - 2^-72 is 1 in double
  ExactSum u;
  u.add(3.0);
  u.add(-3.0);
  u.add(0x1p-60);
  EXPECT_EQ(u.value(), 0x1p-60);  // cancellation loses nothing
}

TEST(ExactSum, OutOfRangeOrNanTermsMakeTheSumNan) {
  ExactSum a;
  a.add(1.0);
  a.add(std::nan(""));
  EXPECT_TRUE(std::isnan(a.value()));
  ExactSum b;
  b.add(0x1p40);  // beyond 2^31
  EXPECT_TRUE(std::isnan(b.value()));
  ExactSum c;
  c.add(-2.0e9);  // within range
  EXPECT_EQ(c.value(), -2.0e9);
}

}  // namespace
}  // namespace rwmi
