// The flat stone D (data/particles/D.json, 3.2 dx thick) on the coarse lattice of the paper §4
// quick case (dx = 2 mm, R_eq = 2.5 dx, dt = 8e-4 s, tau = 0.5006, regularized + Smagorinsky
// 0.1, linear bounce-back), alone in a periodic box of fluid at rest (24^3 nodes).
// - Free and shaken by Eq. 37 (the §4 forcing, a = 0.4 cos(2 pi t / 1 s) m/s^2 along x): the
//   hydrodynamic torque comes from the flow relative to the body, whose speed never exceeds the
//   body's peak speed against fluid at rest, U = a T / (2 pi); a spin whose surface moves faster
//   than that has no flow to drive it. With the hydrodynamic force averaged over two lattice
//   steps (numerics.hydro_force_average, the default) the surface speed |w| r stays below U
//   (measured 0.08 U); with the raw force of each step the explicit coupling's period-2 mode
//   grows about 4 % per step and spins the stone up to |w| r = 2.4 U before step 450 (in the
//   §4 quick bed the lattice guard then stops the run, docs/paper_4.md).
// - Driven at a constant angular velocity: the torque, averaged over any 50 steps, opposes the
//   spin (the fluid brakes it, never drives it), and step to step it alternates in sign, the
//   period-2 ringing of the momentum exchange near tau = 1/2 that the averaging removes
//   (docs/fluid_particle.md, "Averaging the hydrodynamic force").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kAmplitude = 0.4;  // Eq. 37 [m/s^2]
constexpr double kPeriod = 1.0;     // [s]

json stone_scene(long steps) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.048, 0.048, 0.048], "dx": 0.002,
               "boundaries": "periodic"},
    "fluid": {"model": "lbm", "density": 1000, "viscosity": 1e-6},
    "particles": {
      "materials": [{"name": "stone", "density": 2650, "normal_stiffness": 20000,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, 0],
      "dilation_fraction": 0.1
    },
    "output": {"dir": "out/thin_stone", "every_steps": 1000000},
    "numerics": {"dt": 0.0008, "collision": "regularized", "bounce_back": "linear",
                 "dem_dt": 8e-6, "smagorinsky": 0.1, "precision": "float"}
  })");
  s["particles"]["shapes"] =
      json::array({{{"name", "D"},
                    {"file", std::string(RWMI_SOURCE_DIR) + "/data/particles/D.json"},
                    {"equivalent_radius", 0.005}}});
  s["particles"]["bodies"] =
      json::array({{{"shape", "D"}, {"material", "stone"}, {"position", {0.024, 0.024, 0.024}}}});
  s["numerics"]["steps"] = steps;
  return s;
}

json shaken_stone_scene(bool average) {
  json s = stone_scene(450);
  s["particles"]["oscillation"] = {
      {"amplitude", kAmplitude}, {"period", kPeriod}, {"direction", {1, 0, 0}}};
  s["numerics"]["hydro_force_average"] = average;
  return s;
}

// The largest distance of a surface point from the centre of mass (D's file frame is its
// principal frame: the centre of mass at the origin) [m].
double outer_radius(const scene::Scene& scene) {
  const Metaball& shape = scene.bodies.shapes[0].shape;
  return shape.bounding_radius() + shape.bounding_centre().norm();
}

// The largest surface speed of the stone's spin over the run, |w| r [m/s].
double peak_spin_surface_speed(const json& j) {
  const scene::Scene scene = scene::build_scene(j, ".");
  scene::Simulation sim(scene);
  double peak = 0.0;
  for (long n = 0; n < scene.numerics.steps; ++n) {
    sim.advance();
    peak = std::max(peak, sim.dem()->bodies().angular_velocity[0].norm());
  }
  return peak * outer_radius(scene);
}

TEST(ThinStone, ShakenStoneSpinsSlowerThanItsFlow) {
  const double u_peak = kAmplitude * kPeriod / (2.0 * kPi);  // 0.064 m/s
  const json j = stone_scene(1);
  EXPECT_TRUE(scene::build_scene(j, ".").bodies.hydro_force_average) << "the default";
  const double peak = peak_spin_surface_speed(shaken_stone_scene(true));
  std::printf("averaged: peak |w| r = %.4g m/s = %.3g U\n", peak, peak / u_peak);
  EXPECT_LT(peak, u_peak);
}

// The case must tell: with the raw force of each step the stone spins up (the instability the
// averaging removes). Should the coupling become stable without it, this case no longer tests
// the averaging and needs a harder one.
TEST(ThinStone, WithoutTheAverageTheShakenStoneSpinsUp) {
  const double u_peak = kAmplitude * kPeriod / (2.0 * kPi);
  const double peak = peak_spin_surface_speed(shaken_stone_scene(false));
  std::printf("raw: peak |w| r = %.4g m/s = %.3g U\n", peak, peak / u_peak);
  EXPECT_GT(peak, u_peak);
}

TEST(ThinStone, AverageKeyIsValidated) {
  json j = stone_scene(1);
  j["numerics"]["hydro_force_average"] = false;
  EXPECT_FALSE(scene::build_scene(j, ".").bodies.hydro_force_average);
  j["numerics"]["hydro_force_average"] = "yes";
  try {
    scene::build_scene(j, ".");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.hydro_force_average");
  }
}

// Driven at constant w in fluid at rest: T.w < 0 over every 50 steps; the raw torque alternates.
TEST(ThinStone, SpunStoneIsBrakedByTheFluid) {
  json j = stone_scene(200);
  const Vec3 w(0.5, 1.0, -0.7);  // [rad/s]
  j["particles"]["bodies"][0]["driven"] = true;
  j["particles"]["bodies"][0]["angular_velocity"] = {w.x(), w.y(), w.z()};
  j["numerics"]["hydro_force_average"] = false;  // the raw torque of each step
  const scene::Scene scene = scene::build_scene(j, ".");
  scene::Simulation sim(scene);
  std::vector<double> power;  // T.w per step [W]
  for (long n = 0; n < scene.numerics.steps; ++n) {
    sim.advance();
    power.push_back(sim.dem()->bodies().external_torque[0].dot(w));
  }
  int sign_changes = 0;
  for (std::size_t n = 1; n < power.size(); ++n) sign_changes += power[n] * power[n - 1] < 0;
  for (std::size_t n0 = 0; n0 < power.size(); n0 += 50) {
    double sum = 0.0;
    for (std::size_t n = n0; n < n0 + 50; ++n) sum += power[n];
    EXPECT_LT(sum, 0.0) << "steps " << n0 << " to " << n0 + 49;
  }
  std::printf("T.w changes sign on %d of %zu steps\n", sign_changes, power.size() - 1);
  // Measured 72 of 199 (the ringing near tau = 1/2 at this body's spin-up).
  EXPECT_GT(sign_changes, 40);
}

}  // namespace
}  // namespace rwmi
