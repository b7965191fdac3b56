// Broad phase: the cell list finds exactly the brute-force pairs (open and periodic boxes,
// bodies outside the box), in the same order, for any thread count.
#include <gtest/gtest.h>

#include <random>

#include "solver/common/parallel.hpp"
#include "solver/dem/broad_phase.hpp"

namespace rwmi::dem {
namespace {

void random_bodies(int n, const Domain& d, double spill, unsigned seed, std::vector<Vec3>& x,
                   std::vector<double>& r) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  x.resize(n);
  r.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double l = d.hi[a] - d.lo[a];
      x[i][a] = d.periodic[a] ? d.lo[a] + l * u(rng) : d.lo[a] - spill + (l + 2 * spill) * u(rng);
    }
    r[i] = 0.02 + 0.03 * u(rng);
  }
}

void expect_same(const std::vector<CandidatePair>& a, const std::vector<CandidatePair>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_EQ(a[p].i, b[p].i);
    ASSERT_EQ(a[p].j, b[p].j);
    ASSERT_EQ(a[p].shift, b[p].shift);
  }
}

TEST(BroadPhase, MatchesBruteForceInOpenBox) {
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = Vec3(1.0, 0.7, 0.5);
  std::vector<Vec3> x;
  std::vector<double> r;
  random_bodies(3000, d, 0.2, 1, x, r);  // some bodies outside the box (clamped cells)
  std::vector<CandidatePair> cells, brute;
  BroadPhase bp;
  bp.find_pairs(d, x, r, 0.01, cells);
  BroadPhase::find_pairs_brute_force(d, x, r, 0.01, brute);
  EXPECT_GT(brute.size(), 1000u);
  expect_same(cells, brute);
}

TEST(BroadPhase, MatchesBruteForceWithPeriodicAxes) {
  for (int small = 0; small < 2; ++small) {
    Domain d;
    d.lo = Vec3(-0.5, -0.5, 0.0);
    // small: only 2-3 cells on the periodic axes (neighbour cells coincide after wrapping).
    d.hi = small ? Vec3(-0.5 + 0.25, -0.5 + 0.3, 0.6) : Vec3(0.5, 0.5, 0.6);
    d.periodic = {true, true, false};
    std::vector<Vec3> x;
    std::vector<double> r;
    random_bodies(small ? 200 : 2000, d, 0.0, 2 + small, x, r);
    std::vector<CandidatePair> cells, brute;
    BroadPhase bp;
    bp.find_pairs(d, x, r, 0.0, cells);
    BroadPhase::find_pairs_brute_force(d, x, r, 0.0, brute);
    bool wrapped = false;
    for (const auto& p : brute) wrapped |= !p.shift.isZero();
    EXPECT_TRUE(wrapped);
    expect_same(cells, brute);
  }
}

TEST(BroadPhase, SameOrderForAnyThreadCount) {
  Domain d;
  d.hi = Vec3(1.5, 1.5, 1.5);
  std::vector<Vec3> x;
  std::vector<double> r;
  random_bodies(5000, d, 0.0, 7, x, r);
  std::vector<CandidatePair> one, two;
  BroadPhase bp;
  set_thread_count(1);
  bp.find_pairs(d, x, r, 0.0, one);
  set_thread_count(2);
  bp.find_pairs(d, x, r, 0.0, two);
  expect_same(one, two);
}

}  // namespace
}  // namespace rwmi::dem
