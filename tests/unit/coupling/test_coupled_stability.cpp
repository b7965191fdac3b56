// The coupled stability table (solver/coupling/coupled_stability.hpp, issue 15): its lookup
// returns the measured entries at the measured taus, the smaller neighbour between them, a
// linear approach to 0 as tau -> 1/2 below the smallest and the last entry above the largest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/coupling/coupled_stability.hpp"

using namespace rwmi;
using coupling::BounceBack;
using coupling::stable_body_lattice_velocity;
using lbm::Collision;

namespace {

const Collision kCollisions[] = {Collision::kBgk, Collision::kTrt, Collision::kRegularized};
const BounceBack kRules[] = {BounceBack::kLinear, BounceBack::kVelocityInterpolated,
                             BounceBack::kHalfway};

TEST(CoupledStability, TableCoversTheMeasuredTaus) {
  const std::vector<double> taus = coupling::coupled_stability_taus();
  ASSERT_GE(taus.size(), 2u);
  EXPECT_DOUBLE_EQ(taus.front(), 0.50015);  // the default scene's tau
  EXPECT_DOUBLE_EQ(taus.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(taus.begin(), taus.end()));
  for (double tau : taus)
    for (Collision c : kCollisions)
      for (BounceBack r : kRules) {
        const double u = stable_body_lattice_velocity(c, r, tau);
        // Within the bisection bracket (0: unstable at its bottom) and below the guard's Mach.
        EXPECT_TRUE(u == 0.0 || (u >= 0.005 && u <= 0.289)) << tau << ' ' << u;
      }
  // The shipped scenes' pair (regularized, linear) is stable at the paper's tau.
  EXPECT_GT(stable_body_lattice_velocity(Collision::kRegularized, BounceBack::kLinear, 0.5006),
            0.0);
}

TEST(CoupledStability, BetweenTableTausTheSmallerNeighbour) {
  const std::vector<double> taus = coupling::coupled_stability_taus();
  for (std::size_t k = 1; k < taus.size(); ++k)
    for (Collision c : kCollisions)
      for (BounceBack r : kRules) {
        const double a = stable_body_lattice_velocity(c, r, taus[k - 1]);
        const double b = stable_body_lattice_velocity(c, r, taus[k]);
        for (double s : {1e-9, 0.3, 0.5, 0.99})
          EXPECT_EQ(stable_body_lattice_velocity(c, r, taus[k - 1] + s * (taus[k] - taus[k - 1])),
                    std::min(a, b))
              << taus[k - 1] << " + " << s;
      }
}

TEST(CoupledStability, OutsideTheTableConservative) {
  for (Collision c : kCollisions)
    for (BounceBack r : kRules) {
      const double first = stable_body_lattice_velocity(c, r, 0.50015);
      // Below the first measured tau (0.50015): in proportion to tau - 1/2.
      EXPECT_NEAR(stable_body_lattice_velocity(c, r, 0.500075), 0.5 * first, 1e-12);
      EXPECT_EQ(stable_body_lattice_velocity(c, r, 0.5), 0.0);
      EXPECT_EQ(stable_body_lattice_velocity(c, r, 0.4), 0.0);
      // Above 1: the last entry.
      EXPECT_EQ(stable_body_lattice_velocity(c, r, 1.7), stable_body_lattice_velocity(c, r, 1.0));
    }
}

}  // namespace
