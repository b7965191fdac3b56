// Lid-driven square cavity at Re = 100 against Ghia, Ghia & Shin (1982), J. Comput. Phys. 48,
// 387-411, Table I: u/U on the vertical centre line (values checked against several public
// transcriptions of the table; the table and the run are pipelines/pareto's, shared with the
// Pareto study).
#include <gtest/gtest.h>

#include <cstdio>

#include "pipelines/pareto/lbm_reference_cases.hpp"

namespace rwmi::pareto {
namespace {

TEST(Cavity, Re100CentrelineMatchesGhia) {
  CavitySetup setup;
  setup.n = 64;
  setup.reynolds = 100;
  setup.lid = 0.1;
  setup.collision = lbm::Collision::kTrt;
  // 40 lid transits: steady to better than 1e-4 at Re = 100.
  setup.transits = 40;
  const double worst = cavity_ghia_deviation(setup);
  std::printf("cavity Re=100, 64^2: max |u/U - Ghia| = %.4f\n", worst);
  // Ghia's 129^2 multigrid solution itself carries ~1e-3 errors; 64^2 LBM with Mach 0.17 adds
  // O(dx^2) and O(Ma^2) errors of a few 1e-3: 0.02 U is a clear pass/fail line.
  EXPECT_LT(worst, 0.02);
}

TEST(Cavity, GhiaTableHasTheThreeReynoldsNumbers) {
  for (int re : {100, 400, 1000}) {
    const auto& t = ghia_centreline(re);
    ASSERT_EQ(t.size(), 15u);
    // Table I's y values fall from the lid to the bottom; u/U < 1 inside.
    for (std::size_t k = 1; k < t.size(); ++k) EXPECT_LT(t[k].y, t[k - 1].y);
    for (const auto& p : t) EXPECT_LT(std::abs(p.u), 1.0);
  }
  EXPECT_THROW(ghia_centreline(200), std::invalid_argument);
}

}  // namespace
}  // namespace rwmi::pareto
