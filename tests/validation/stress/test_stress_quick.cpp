// Stability stress, quick tier (issue 15; measurements in docs/stress.md):
//  - DEM binary collisions: at the default safety (dt = 0.2 dt_crit) an elastic collision keeps
//    its energy within 1.5 % (sphere; measured 1.03 %) and 0.5 % (stone D with a tight contact
//    tolerance; measured 0.07 %), and goes unstable (kinetic energy x 2 or more) above the
//    undamped Verlet bound (sphere: dt_crit x sqrt(3.5) = 1.87 dt_crit; measured E x 12.8 at 2);
//  - DEM resting pack of spheres: no energy gain at 0.2 dt_crit, blow-up at 2 dt_crit; a pack
//    of D stones gains nothing beyond its settling creep at 0.2 dt_crit;
//  - random walk between two bodies 0.2 R apart: the ledger is exact and no solute ends in a
//    body at every step length, including steps 5x the gap next to a reflecting domain face
//    (which once mirrored reflected solute back into the bodies); a uniform solute stays
//    uniform (chi^2 below its 0.999 quantile) for step lengths up to 0.3 R_eq;
//  - the `rwmi check` warnings of stress_guard.hpp.
#include <gtest/gtest.h>

#include <cmath>

#include "pipelines/stress/dem_stress.hpp"
#include "pipelines/stress/stress_guard.hpp"
#include "pipelines/stress/walk_stress.hpp"

namespace rwmi::stress {
namespace {

constexpr double kRadius = 5e-3;

double energy_ratio(const dem::ContactShape& shape, double ratio, double tolerance = 0.0,
                    std::uint64_t orientation = 0) {
  CollisionSettings s;
  s.stiffness = 1e4;
  s.restitution = 1.0;
  s.ratio = ratio;
  s.contact_tolerance = tolerance;
  s.orientation_seed = orientation;
  const CollisionResult r = run_collision(shape, s);
  EXPECT_TRUE(r.separated || r.blew_up) << "ratio " << ratio;
  return r.energy_ratio;
}

TEST(StressDem, SphereCollisionKeepsEnergyAtTheDefaultSafety) {
  const dem::ContactShape sphere = stress_contact_shape("sphere", kRadius);
  EXPECT_NEAR(energy_ratio(sphere, 0.05), 1.0, 1e-3);  // measured 5.1e-4
  EXPECT_NEAR(energy_ratio(sphere, 0.2), 1.0, 0.015);  // measured 1.03e-2
  EXPECT_GT(energy_ratio(sphere, 2.0), 2.0);           // measured 12.8
}

TEST(StressDem, StoneCollisionKeepsEnergyAtTheDefaultSafety) {
  const dem::ContactShape stone = stress_contact_shape("D", kRadius);
  double worst_low = 0.0, worst_high = 0.0;
  for (std::uint64_t o = 1000; o < 1003; ++o) {
    worst_low = std::max(worst_low, std::abs(energy_ratio(stone, 0.2, 1e-8, o) - 1.0));
    worst_high = std::max(worst_high, energy_ratio(stone, 3.0, 1e-8, o));
  }
  EXPECT_LT(worst_low, 5e-3);  // measured 7e-4
  EXPECT_GT(worst_high, 2.0);  // measured 6.6
}

TEST(StressDem, SpherePackRestsAtTheDefaultSafetyAndBlowsUpAboveTheBound) {
  PackSettings s;
  s.count = 12;
  s.settle_time = 0.3;
  s.measure_time = 0.03;
  const std::vector<PackResult> r =
      run_pack(stress_contact_shape("sphere", kRadius), s, {0.2, 2.0});
  EXPECT_FALSE(r[0].blew_up);
  EXPECT_LE(r[0].energy_growth_rate, 0.0);
  EXPECT_LT(r[0].max_overlap_ratio, 0.05);  // measured 0.006 (20 spheres)
  EXPECT_TRUE(r[1].blew_up || r[1].energy_growth_rate > 1.0)
      << "growth " << r[1].energy_growth_rate;
}

TEST(StressDem, StonePackRestsAtTheDefaultSafety) {
  PackSettings s;
  s.count = 8;
  s.settle_time = 0.25;
  s.measure_time = 0.02;
  const std::vector<PackResult> r = run_pack(stress_contact_shape("D", kRadius), s, {0.2});
  EXPECT_FALSE(r[0].blew_up);
  // Creep of a pack still settling stays within +-0.5 N m g R_eq / s (measured, 50 stones).
  EXPECT_LT(r[0].energy_growth_rate, 0.5);
  EXPECT_LT(r[0].max_overlap_ratio, 0.5);  // measured 0.21 R_s (50 stones)
}

GapResult gap_walk(const std::string& shape, double step_ratio, long particles) {
  GapSettings s;
  s.shape = shape;
  s.gap = 0.2;
  s.step_ratio = step_ratio;
  s.particles = particles;
  s.max_steps = 30;
  return run_gap_walk(s);
}

TEST(StressWalk, LedgerExactAndNothingInsideAtEveryStepLength) {
  for (const char* shape : {"sphere", "D"})
    for (double ratio : {0.1, 1.0, 5.0}) {
      const GapResult r = gap_walk(shape, ratio, 20000);
      EXPECT_TRUE(r.ledger_exact) << shape << " step/gap " << ratio;
      EXPECT_EQ(r.inside_max, 0u) << shape << " step/gap " << ratio;
      if (ratio >= 1.0) {
        EXPECT_GT(r.reflected_per_step, 0.0) << shape;
      }
    }
}

TEST(StressWalk, UniformSoluteStaysUniformBelowTheLimit) {
  for (const char* shape : {"sphere", "D"})
    for (double ratio : {0.5, 1.5}) {  // step 0.1 R and 0.3 R (kWalkStepLimit)
      const GapResult r = gap_walk(shape, ratio, 40000);
      EXPECT_LT(r.chi2, r.chi2_critical) << shape << " step/gap " << ratio << " dof " << r.dof;
      EXPECT_LT(std::abs(r.gap_bias), 3.3 * r.gap_bias_sigma) << shape << " step/gap " << ratio;
    }
}

TEST(StressWalk, ChiSquareQuantileMatchesTables) {
  EXPECT_NEAR(chi2_quantile(100, 3.0902), 149.45, 0.3);  // 0.999 quantile, dof 100
  EXPECT_NEAR(chi2_quantile(10, 1.6449), 18.31, 0.1);    // 0.95, dof 10
}

scene::Scene scene_with_bodies(double dem_ratio, double step_over_radius) {
  scene::Scene s;
  s.bodies.enabled = true;
  s.bodies.critical_dt = 1e-4;
  s.bodies.dem_dt = dem_ratio * 1e-4;
  s.bodies.materials = {dem::Material{}};  // e = 0.5: damped
  scene::BodyShapeConfig shape;
  shape.name = "D";
  shape.equivalent_radius = 1e-3;
  s.bodies.shapes = {shape};
  s.solute.enabled = true;
  s.solute.diffusion = 1e-9;
  s.numerics.dt = std::pow(step_over_radius * 1e-3, 2) / (2.0 * 1e-9);
  return s;
}

bool mentions(const std::vector<std::string>& lines, const std::string& key) {
  for (const std::string& l : lines)
    if (l.find(key) != std::string::npos) return true;
  return false;
}

TEST(StressGuard, WarnsFromTheMeasuredLimits) {
  EXPECT_TRUE(stress_warnings(scene_with_bodies(0.03, 0.1)).empty());
  EXPECT_DOUBLE_EQ(dem_error_at(0.2, true), 0.066);  // the pareto sphere pair, e = 0.2-0.8
  EXPECT_DOUBLE_EQ(dem_error_at(0.12, false), 0.0063);  // the next swept ratio, 0.15
  EXPECT_DOUBLE_EQ(dem_error_at(5.0, true), 1.0);
  const auto dem = stress_warnings(scene_with_bodies(0.2, 0.1));
  EXPECT_TRUE(mentions(dem, "numerics.dem_dt"));
  EXPECT_FALSE(mentions(dem, "solute.diffusion"));
  EXPECT_TRUE(stress_warnings(scene_with_bodies(0.03, 0.29)).empty());
  const auto walk = stress_warnings(scene_with_bodies(0.03, 0.31));
  EXPECT_TRUE(mentions(walk, "numerics.dt"));
  EXPECT_TRUE(mentions(walk, "solute.diffusion"));
  EXPECT_TRUE(mentions(walk, "(D, "));
}

}  // namespace
}  // namespace rwmi::stress
