// `rwmi check` against the coupled stability map (issue 15): a scene whose driven body moves
// faster than the map's limit for its operator, bounce-back rule and tau is refused with exit 2
// and a message naming the keys to change (by `rwmi run` too, before it writes anything); above
// 80 % of the limit it passes with a warning,
// well below it without one. And `rwmi study stability` refuses an unknown part (exit 2).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/coupling/coupled_stability.hpp"
#include "tests/support/rwmi_process.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rwmi_testing::run_rwmi;

namespace {

// Water in a 4 x 4 x 8 cm box on a 1 mm lattice, dt = 1 ms: tau = 0.503. One neutrally buoyant
// sphere (no settling) driven at `speed` m/s = `speed` dx/dt.
fs::path driven_scene(const fs::path& dir, double speed, const std::string& rule) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.08], "dx": 0.001,
               "boundaries": {"x": "periodic", "y": "periodic", "z": "periodic"}},
    "fluid": {"model": "lbm", "viscosity": 1e-6},
    "particles": {"materials": [{"name": "grain", "density": 1000}],
                  "bodies": [{"shape": "ball", "position": [0.02, 0.02, 0.04], "driven": true}]},
    "output": {"every_steps": 10},
    "numerics": {"dt": 1e-3, "steps": 10, "collision": "regularized"}
  })");
  s["particles"]["shapes"] =
      json::array({{{"name", "ball"},
                    {"file", std::string(RWMI_SOURCE_DIR) + "/data/particles/sphere.json"},
                    {"equivalent_radius", 0.004}}});
  s["particles"]["bodies"][0]["velocity"] = {0.0, 0.0, speed};
  s["numerics"]["bounce_back"] = rule;
  const fs::path path = dir / ("scene_" + rule + ".json");
  std::ofstream(path) << s.dump(2);
  return path;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StabilityCheck, RefusesWarnsAndAcceptsFromTheCoupledMap) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_stability_check");
  const double tau = 0.5 + 3.0 * 1e-6 * 1e-3 / (1e-3 * 1e-3);
  const double limit = rwmi::coupling::stable_body_lattice_velocity(
      rwmi::lbm::Collision::kRegularized, rwmi::coupling::BounceBack::kLinear, tau);
  ASSERT_GT(limit, 0.0);
  const auto check = [&](double fraction) {
    return run_rwmi("check '" + driven_scene(dir, fraction * limit, "linear").string() + "'", dir);
  };
  const rwmi_testing::ProcessResult refused = check(1.2);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  for (const char* key : {"numerics.dt", "domain.dx", "numerics.collision", "coupled stability"})
    EXPECT_TRUE(has(refused.output, key)) << key << ": " << refused.output;
  // `rwmi run` makes the same check before it writes anything.
  const fs::path refused_scene = driven_scene(dir, 1.2 * limit, "linear");
  const rwmi_testing::ProcessResult run =
      run_rwmi("run '" + refused_scene.string() + "' --out run_out", dir);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(has(run.output, "numerics.dt")) << run.output;
  EXPECT_FALSE(fs::exists(dir / "run_out"));
  const rwmi_testing::ProcessResult warned = check(0.9);
  EXPECT_EQ(warned.exit_code, 0) << warned.output;
  EXPECT_TRUE(has(warned.output, "warning: the bodies' estimated peak lattice velocity"))
      << warned.output;
  const rwmi_testing::ProcessResult fine = check(0.5);
  EXPECT_EQ(fine.exit_code, 0) << fine.output;
  EXPECT_FALSE(has(fine.output, "warning: the bodies'")) << fine.output;
  EXPECT_TRUE(has(fine.output, "coupled stability map")) << fine.output;
}

// The rule is part of the key: where the map has a rule with a higher limit at this tau, the
// refusal names numerics.bounce_back.
TEST(StabilityCheck, RefusalNamesTheBounceBackRuleWhenAnotherIsMoreStable) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_stability_rule");
  const double tau = 0.5 + 3.0 * 1e-6 * 1e-3 / (1e-3 * 1e-3);
  using rwmi::coupling::BounceBack;
  const double linear = rwmi::coupling::stable_body_lattice_velocity(
      rwmi::lbm::Collision::kRegularized, BounceBack::kLinear, tau);
  const double halfway = rwmi::coupling::stable_body_lattice_velocity(
      rwmi::lbm::Collision::kRegularized, BounceBack::kHalfway, tau);
  ASSERT_GT(linear, halfway) << "the test assumes linear beats halfway at tau " << tau;
  const double speed = 0.5 * (linear + halfway);  // stable with linear, not with halfway
  const auto r = run_rwmi("check '" + driven_scene(dir, speed, "halfway").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "numerics.bounce_back")) << r.output;
  const auto ok = run_rwmi("check '" + driven_scene(dir, speed, "linear").string() + "'", dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(StabilityStudy, UnknownPartIsAnInputError) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_stability_parts");
  const auto r = run_rwmi("study stability --parts coupled,nonsense --out out", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "--parts")) << r.output;
  EXPECT_TRUE(has(r.output, "coupled")) << r.output;
}

}  // namespace
