// Quick tier (issue 15): the solver's coupled stability table (solver/coupling/
// coupled_stability.cpp) cannot drift from the code that measured it. For the pair the shipped
// scenes use (regularized with linear bounce-back) at the paper's tau = 0.5006, and TRT with
// linear there, the measurement's own driven-sphere run (pipelines/stability, the full map's settings)
// is stable at 0.8 x the table's value and unstable at 1.5 x it. The bisection that produced the
// table brackets the limit to 5 %, so both margins are several brackets wide.
#include <gtest/gtest.h>

#include "pipelines/stability/driven_sphere_stability.hpp"
#include "solver/common/log.hpp"
#include "solver/coupling/coupled_stability.hpp"

namespace rwmi::stability {
namespace {

void expect_table_entry_holds(const DrivenSphereCase& c) {
  const double u = coupling::stable_body_lattice_velocity(c.collision, c.rule, c.tau);
  ASSERT_GT(u, 0.0);
  const DrivenSphereSettings settings;  // the full map's
  ASSERT_LT(1.5 * u, settings.u_high) << "an entry below the bracket's top can be checked";
  const LogLevel level = log_level();
  set_log_level(LogLevel::kQuiet);  // the lattice's advice on tau near 1/2, once per run
  const DriveOutcome below = drive_sphere(c, 0.8 * u, settings);
  const DriveOutcome above = drive_sphere(c, 1.5 * u, settings);
  set_log_level(level);
  EXPECT_TRUE(below.stable) << "0.8 x " << u << ": " << below.reason;
  EXPECT_FALSE(above.stable) << "1.5 x " << u << " ran " << above.steps << " steps";
  std::printf("%s %s tau %g: table u %g; 0.8x stable %d (drag ratio %.3g), 1.5x stable %d (%s)\n",
              lbm::to_string(c.collision).c_str(), coupling::bounce_back_name(c.rule), c.tau, u,
              below.stable, below.drag_ratio, above.stable, above.reason.c_str());
}

TEST(CoupledStabilityTable, RegularizedLinearAtThePapersTau) {
  expect_table_entry_holds({lbm::Collision::kRegularized, coupling::BounceBack::kLinear, 0.5006});
}

// TRT, the operator the scenes get by default from tau >= 0.55 on.
TEST(CoupledStabilityTable, TrtLinearAtThePapersTau) {
  expect_table_entry_holds({lbm::Collision::kTrt, coupling::BounceBack::kLinear, 0.5006});
}

}  // namespace
}  // namespace rwmi::stability
