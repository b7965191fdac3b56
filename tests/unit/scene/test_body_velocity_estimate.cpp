// The pre-run estimate of the bodies' peak velocity (rwmi check, issue 11): the terminal speed
// against the Stokes law at Re << 1 and Newton's drag at large Re, the oscillation's peak
// speed, and the scene-level check (refusal above the coupled stability map's limit for the
// scene's operator, bounce-back rule and tau, a warning above 80 % of it).
#include <gtest/gtest.h>

#include "scene_test_helpers.hpp"

#include <cmath>

#include "solver/common/error.hpp"
#include "solver/coupling/coupled_stability.hpp"
#include "solver/lbm/lbm_config.hpp"
#include "solver/scene/body_velocity_estimate.hpp"
#include "solver/scene/scene_parser.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::contains;
using rwmi::scene::testing::error_of;

namespace {

constexpr double kG = 9.81, kRhoF = 1000.0, kNu = 1e-6;

// Stokes: U = 2 (rho_p - rho_f) g a^2 / (9 mu), a = d / 2.
double stokes_speed(double rho_p, double d) {
  const double a = 0.5 * d;
  return 2.0 * (rho_p - kRhoF) * kG * a * a / (9.0 * kRhoF * kNu);
}

TEST(TerminalSpeed, StokesLimitAtSmallReynoldsNumber) {
  const double rho_p = 1100.0;
  // d^3 = 18 nu^2 Re / ((rho_p/rho_f - 1) g) at Re = 0.01 (Stokes speed).
  const double d = std::cbrt(18.0 * kNu * kNu * 0.01 / (0.1 * kG));
  const double u = terminal_speed(rho_p, kRhoF, kNu, kG, d);
  const double re = u * d / kNu;
  EXPECT_NEAR(re, 0.01, 1e-4);
  // Within 1 %: the Schiller-Naumann correction 0.15 Re^0.687 is 0.63 % at Re = 0.01 ...
  EXPECT_NEAR(u, stokes_speed(rho_p, d), 0.01 * stokes_speed(rho_p, d));
  EXPECT_LT(u, stokes_speed(rho_p, d));
  // ... and the balance is exact: U (1 + 0.15 Re^0.687) = U_Stokes (to the bisection's 1e-15).
  EXPECT_NEAR(u * (1.0 + 0.15 * std::pow(re, 0.687)), stokes_speed(rho_p, d),
              1e-12 * stokes_speed(rho_p, d));
  // Light bodies rise at the same speed for the same |rho_p - rho_f|.
  EXPECT_NEAR(terminal_speed(900.0, kRhoF, kNu, kG, d), u, 1e-12 * u);
}

TEST(TerminalSpeed, NewtonRegimeAtLargeReynoldsNumber) {
  // A 5 cm steel ball in water: U = sqrt(4/3 (rho_p/rho_f - 1) g d / 0.44), Re ~ 1.6e5.
  const double rho_p = 7800.0, d = 0.05;
  const double newton = std::sqrt(4.0 / 3.0 * (rho_p / kRhoF - 1.0) * kG * d / 0.44);
  const double u = terminal_speed(rho_p, kRhoF, kNu, kG, d);
  EXPECT_GT(u * d / kNu, 1000.0);
  EXPECT_NEAR(u, newton, 1e-12 * newton);
}

TEST(TerminalSpeed, DragLawAndDegenerateCases) {
  EXPECT_DOUBLE_EQ(schiller_naumann_drag(1.0), 24.0 * 1.15);
  EXPECT_DOUBLE_EQ(schiller_naumann_drag(2000.0), 0.44);
  // Continuous to 0.3 % at Re = 1000, so the drag force stays monotonic in U.
  EXPECT_NEAR(schiller_naumann_drag(999.999), 0.44, 0.003);
  EXPECT_EQ(terminal_speed(kRhoF, kRhoF, kNu, kG, 0.01), 0.0);    // neutrally buoyant
  EXPECT_EQ(terminal_speed(2500.0, kRhoF, kNu, 0.0, 0.01), 0.0);  // no gravity
}

TEST(OscillationPeakSpeed, IsAmplitudeTimesPeriodOverTwoPi) {
  dem::PrescribedAcceleration a;
  a.amplitude = 2.0;
  a.period = 0.5;
  EXPECT_DOUBLE_EQ(oscillation_peak_speed(a), 1.0 / (2.0 * M_PI));
}

// A 4 x 4 x 8 cm box of water on a 1 mm lattice, dt = 1 ms (tau = 0.503), one sphere of
// R_eq = 4 mm.
json lbm_particle_scene(double density) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.08], "dx": 0.001,
               "boundaries": {"x": "reflecting", "y": "reflecting", "z": "reflecting"}},
    "fluid": {"model": "lbm", "viscosity": 1e-6},
    "particles": {"bodies": [{"shape": "ball", "position": [0.02, 0.02, 0.04]}]},
    "output": {"every_steps": 10},
    "numerics": {"dt": 1e-3, "steps": 10, "collision": "regularized"}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("ball", "sphere", 0.004);
  s["particles"]["materials"] = json::array({{{"name", "grain"}, {"density", density}}});
  return s;
}

TEST(BodySpeedCheck, FreeBodyUsesTheTerminalSpeedInLatticeUnits) {
  const Scene s = build_scene(lbm_particle_scene(1001.0), ".");
  const BodySpeedReport r = estimate_body_speeds(s);
  ASSERT_EQ(r.estimates.size(), 1u);
  const double u = terminal_speed(1001.0, s.fluid.density, 1e-6, 9.81, 0.008);
  EXPECT_DOUBLE_EQ(r.estimates[0].speed, u);
  EXPECT_DOUBLE_EQ(r.estimates[0].lattice, u * 1e-3 / 1e-3);
  EXPECT_DOUBLE_EQ(r.stable_limit, coupling::stable_body_lattice_velocity(
                                       lbm::Collision::kRegularized, coupling::BounceBack::kLinear,
                                       s.fluid.lbm.tau()));
  // Without the lbm fluid there is nothing to estimate.
  json dry = lbm_particle_scene(1001.0);
  dry.erase("fluid");
  dry["numerics"].erase("collision");
  EXPECT_TRUE(estimate_body_speeds(build_scene(dry, ".")).estimates.empty());
}

TEST(BodySpeedCheck, HeavySphereIsRefusedNamingTheKeys) {
  // A glass sphere in water falls at ~0.6 m/s = 0.6 dx/dt: far above the limit.
  const InputError e = [] {
    try {
      check_body_speeds(build_scene(lbm_particle_scene(2500.0), "."));
    } catch (const InputError& error) {
      return error;
    }
    ADD_FAILURE() << "accepted";
    return InputError("", "", "");
  }();
  EXPECT_EQ(e.key(), "numerics.dt");
  for (const char* part : {"domain.dx", "numerics.collision", "terminal settling", "stable"})
    EXPECT_TRUE(contains(e.what(), part)) << part << ": " << e.what();
}

// A driven body at a chosen fraction of the stable limit: |v| + |omega| R_bound exactly.
TEST(BodySpeedCheck, DrivenBodyWarnsAboveEightyPercent) {
  json scene = lbm_particle_scene(1000.0);  // neutrally buoyant: the free estimate is 0
  const Scene probe = build_scene(scene, ".");
  const double limit = estimate_body_speeds(probe).stable_limit;
  const double r_bound = probe.bodies.shapes[0].contact.bounding_radius;
  const double omega = 2.0;  // rad/s
  auto with_speed = [&](double fraction) {
    json s = scene;
    const double v = fraction * limit /* dx/dt = 1 m/s */ - omega * r_bound;
    s["particles"]["bodies"].push_back({{"shape", "ball"},
                                        {"position", {0.02, 0.02, 0.015}},
                                        {"driven", true},
                                        {"velocity", {0, v, 0}},
                                        {"angular_velocity", {0, 0, omega}}});
    return build_scene(s, ".");
  };
  const Scene slow = with_speed(0.5);
  const BodySpeedReport r = estimate_body_speeds(slow);
  ASSERT_EQ(r.estimates.size(), 2u);
  EXPECT_NEAR(r.largest()->lattice, 0.5 * limit, 1e-12);
  auto warned = [](const std::vector<std::string>& lines) {
    for (const std::string& l : lines)
      if (contains(l, "warning")) return true;
    return false;
  };
  EXPECT_FALSE(warned(check_body_speeds(slow)));
  EXPECT_FALSE(warned(check_body_speeds(with_speed(0.75))));
  EXPECT_TRUE(warned(check_body_speeds(with_speed(0.85))));
  EXPECT_THROW(check_body_speeds(with_speed(1.2)), InputError);
}

}  // namespace
