// Guards of issue 16 at the scene level: explicit bodies that start inside each other, a weight
// the contact springs cannot hold and sub-step counts that overflow are refused naming the key;
// a failed DEM contact solve stops the run (exit 3) naming the bodies unless
// numerics.dem_max_failed_solves allows it, and the count stays in the totals; duplicate keys
// and --set paths are refused; a fill of tiny bodies in a large region is placed with bounded
// memory.
#include <gtest/gtest.h>

#include "scene_test_helpers.hpp"

#include <string>

#include "solver/common/error.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::contains;
using rwmi::scene::testing::error_of;

namespace {

// Two spheres of radius 5 mm in a 4 cm box with walls (bad-input reproducers' base).
json two_bodies(double z0 = 0.01, double z1 = 0.025) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.04], "dx": 0.005,
               "boundaries": "reflecting"},
    "particles": {"bodies": [{"shape": "s", "position": [0.02, 0.02, 0.01]},
                             {"shape": "s", "position": [0.02, 0.02, 0.025]}]},
    "numerics": {"dt": 0.001, "steps": 10}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("s", "sphere", 0.005);
  s["particles"]["bodies"][0]["position"][2] = z0;
  s["particles"]["bodies"][1]["position"][2] = z1;
  return s;
}

}  // namespace

TEST(SceneGuards, CoincidentExplicitBodiesAreRefused) {
  const InputError e = error_of(two_bodies(0.01, 0.01));
  EXPECT_EQ(e.key(), "particles.bodies[1].position") << e.what();
  EXPECT_TRUE(contains(e.what(), "particles.bodies[0]")) << e.what();
  // Overlapping by a few percent of a radius (contacts resolve it): accepted.
  EXPECT_NO_THROW(build_scene(two_bodies(0.01, 0.01 + 0.0095 * 1.2), "."));
}

TEST(SceneGuards, WeightBeyondTheContactSpringIsRefused) {
  json s = two_bodies();
  s["particles"]["gravity"] = json::array({0, 0, -1e306});
  InputError e = error_of(s);
  EXPECT_EQ(e.key(), "particles.gravity");
  // The limit it names is accepted and 10 % above it is not: m |a| / k_n = R_s / 2.
  const std::string m = e.what();
  const auto at = m.find("of at most ");
  ASSERT_NE(at, std::string::npos) << m;
  const double limit = std::stod(m.substr(at + 11));
  s["particles"]["gravity"] = json::array({0, 0, -0.99 * limit});
  EXPECT_NO_THROW(build_scene(s, "."));
  s["particles"]["gravity"] = json::array({0, 0, -1.1 * limit});
  EXPECT_THROW(build_scene(s, "."), InputError);
}

TEST(SceneGuards, SubStepCountsThatOverflowAreRefused) {
  json s = two_bodies();
  s["numerics"]["dem_dt"] = 1e-15;  // 1e12 sub-steps: the int wrapped to -2147483648
  EXPECT_EQ(error_of(s).key(), "numerics.dem_dt");
  json t = two_bodies();
  t["numerics"]["dt"] = 1e30;  // no dem_dt: the count from the critical step overflowed
  const InputError e = error_of(t);
  EXPECT_EQ(e.key(), "numerics.dt") << e.what();
  EXPECT_FALSE(contains(e.what(), "2147483648")) << "an overflow artefact: " << e.what();
}

TEST(SceneGuards, FailedContactSolveStopsTheRunNamingTheBodies) {
  Scene scene = build_scene(two_bodies(), ".");
  // Coincident bodies (what the parser now refuses): no contact normal exists, the narrow phase
  // fails. Placed here directly to test the run-time guard.
  scene.bodies.initial[1].position = scene.bodies.initial[0].position;
  {
    Simulation sim(scene);
    try {
      for (int k = 0; k < 3; ++k) sim.advance();
      FAIL() << "the failed solves passed silently";
    } catch (const NumericalError& e) {
      EXPECT_TRUE(contains(e.what(), "bodies 0 and 1")) << e.what();
      EXPECT_TRUE(contains(e.what(), "numerics.dem_max_failed_solves")) << e.what();
      EXPECT_EQ(e.step(), 1);
    }
  }
  scene.bodies.max_failed_solves = 1000000;  // accepted: counted, not fatal
  Simulation sim(scene);
  sim.advance();
  EXPECT_GT(sim.body_totals().failed, 0u);
}

TEST(SceneGuards, MaxFailedSolvesKeyIsRangeChecked) {
  json s = two_bodies();
  s["numerics"]["dem_max_failed_solves"] = 25;
  EXPECT_EQ(build_scene(s, ".").bodies.max_failed_solves, 25);
  s["numerics"]["dem_max_failed_solves"] = -1;
  EXPECT_EQ(error_of(s).key(), "numerics.dem_max_failed_solves");
  s["numerics"]["dem_max_failed_solves"] = 2.5;
  EXPECT_EQ(error_of(s).key(), "numerics.dem_max_failed_solves");
}

TEST(SceneGuards, DuplicateKeysAndDeepSetPaths) {
  try {
    load_scene_text(R"({"numerics": {"dt": -5, "dt": 0.001, "steps": 10}})", "scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.dt");
  }
  json value = json::object();
  std::string deep;
  for (int i = 0; i < 65000; ++i) deep += "a.";
  EXPECT_THROW(apply_override(value, deep + "b=1"), InputError);
  EXPECT_THROW(apply_override(value, "x={\"k\": 1, \"k\": 2}"), InputError);
  apply_override(value, "output.dir=run1");  // a bare word stays a string
  EXPECT_EQ(value["output"]["dir"], "run1");
}

TEST(SceneGuards, TinyBodiesInALargeRegionArePlacedWithBoundedMemory) {
  // 0.1 mm spheres in a 10 m box: the placement grid had (10 m / 0.2 mm)^3 = 1.25e14 cells.
  json s = two_bodies();
  s["domain"]["max"] = json::array({10, 10, 10});
  s["domain"]["dx"] = 0.1;
  s["particles"].erase("bodies");
  s["particles"]["shapes"][0]["equivalent_radius"] = 1e-4;
  s["particles"]["fill"] = json::array({{{"count", 20}, {"shapes", {"s"}}}});
  const Scene scene = build_scene(s, ".");
  ASSERT_EQ(scene.bodies.initial.size(), 20u);
  for (const auto& b : scene.bodies.initial)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(b.position[a], 0.0);
      EXPECT_LT(b.position[a], 10.0);
    }
}
