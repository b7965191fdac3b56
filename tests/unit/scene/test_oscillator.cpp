// The paper's §4 pieces in the time loop: the dispersion observer (output.dispersion) on a
// small oscillating bed -- its z profile is the solute present, layer by layer; its velocities
// are the fluid's liquid-volume mean and the bodies' particle-volume mean (Eq. 39); and during
// the run no solute is inside a body, the ledger balances and the bodies never overlap beyond
// the contact bound -- and the random walk's own step (numerics.solute_every).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "scene_test_helpers.hpp"
#include "solver/scene/dispersion_observer.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;

namespace {

// Six spheres of R = 3 mm oscillating along x (Eq. 37, no gravity) in a 24 x 24 x 36 mm box,
// periodic in x and y, walls in z; a one-layer solute band at mid-height.
json small_bed() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.024, 0.024, 0.036], "dx": 0.001,
               "boundaries": {"x": "periodic", "y": "periodic", "z": "reflecting"}},
    "fluid": {"model": "lbm", "density": 1000, "viscosity": 1e-5,
              "boundaries": {"z_min": "no_slip", "z_max": "no_slip"}},
    "particles": {
      "materials": [{"name": "stone", "density": 2650, "normal_stiffness": 2e4,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, 0],
      "oscillation": {"amplitude": 2.0, "period": 0.2, "direction": [1, 0, 0]},
      "fill": [{"count": 6, "shapes": ["ball"], "material": "stone", "seed": 3}]
    },
    "solute": {"diffusion": 2e-9, "mass_per_particle": 1e-9, "seed": 2,
               "sources": [{"type": "box", "min": [0, 0, 0.018], "max": [0.024, 0.024, 0.019],
                            "count": 20000}]},
    "output": {"every_steps": 1000, "dispersion": {"every_steps": 10}},
    "numerics": {"dt": 1e-3, "steps": 60, "collision": "regularized", "solute_every": 2}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("ball", "sphere", 0.003);
  return s;
}

TEST(Oscillator, DispersionSamplesAreTheStateAndTheInvariantsHold) {
  const Scene scene = build_scene(small_bed(), ".");
  ASSERT_TRUE(scene.output.dispersion.enabled);
  EXPECT_EQ(scene.output.dispersion.direction, Vec3::UnitX());  // from particles.oscillation
  Simulation sim(scene);
  const std::vector<ShapeMesh> no_meshes;
  double peak_speed = 0.0;
  for (long step = 0; step < scene.numerics.steps; ++step) {
    sim.advance();
    sim.check_state();  // ledger balanced, positions finite
    ASSERT_EQ(scene::testing::solute_inside_bodies(sim, scene), 0u) << "step " << step;
    ASSERT_LT(sim.dem()->stats().max_overlap_ratio, 0.5) << "step " << step;  // m|a|/k_n bound
    const StepView view(sim, no_meshes);
    // The profile: every present particle in its layer, mass m_s each.
    const std::vector<double> layers = solute_mass_per_layer(view);
    ASSERT_EQ(layers.size(), 36u);
    std::vector<double> expected(36, 0.0);
    const SoluteParticles& p = sim.solutes();
    for (std::size_t i = 0; i < p.size(); ++i)
      expected[static_cast<std::size_t>(std::floor(p.z[i] * (1.0 / 0.001)))] += 1.0;
    for (std::size_t k = 0; k < layers.size(); ++k) ASSERT_EQ(layers[k], expected[k] * 1e-9);
    // Eq. 39's velocities: equal spheres, so <u_p> is the plain mean of the body velocities.
    const DispersionSample s = sample_dispersion(view, Vec3::UnitX());
    double mean = 0.0;
    for (std::size_t b = 0; b < 6; ++b) mean += sim.dem()->bodies().velocity[b].x() / 6.0;
    ASSERT_NEAR(s.u_particle, mean, 1e-15 + 1e-12 * std::abs(mean));
    EXPECT_NEAR(s.solid_fraction, 6 * 4.0 / 3.0 * M_PI * 27e-9 / (0.024 * 0.024 * 0.036),
                1e-3 * s.solid_fraction);
    EXPECT_DOUBLE_EQ(s.solute_mass, static_cast<double>(p.size()) * 1e-9);
    peak_speed = std::max(peak_speed, std::abs(s.u_particle));
  }
  // The bed moved (free-body peak a T / 2 pi = 0.064 m/s; after 0.06 s of drag-limited motion
  // well above 1 mm/s) and dragged the fluid the same way, more slowly.
  const StepView view(sim, no_meshes);
  const DispersionSample s = sample_dispersion(view, Vec3::UnitX());
  EXPECT_GT(peak_speed, 1e-3);
  EXPECT_GT(s.u_fluid, 0.0);
  EXPECT_LT(s.u_fluid, s.u_particle);
  // The fluid mass change is the coupling's own account, in kg.
  const FluidBodyTotals t = sim.fluid_body_totals();
  EXPECT_DOUBLE_EQ(s.fluid_mass_change, (t.fluid_mass_end - t.fluid_mass_start) * 1000.0 * 1e-9);
}

// numerics.solute_every = 2 at dt is the walk at 2 dt, step for step: the same step length, the
// same random numbers (keyed by the walk's own step), the same flow.
TEST(Oscillator, SoluteEveryTwoStepsIsTheWalkAtTwiceTheStep) {
  json base = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "dx": 0.001, "boundaries": "periodic"},
    "fluid": {"model": "constant", "velocity": [1e-3, -2e-4, 5e-4]},
    "solute": {"diffusion": 1e-7, "total_mass": 1e-6, "seed": 9,
               "sources": [{"type": "box", "min": [0.002, 0.002, 0.002], "max": [0.008, 0.008, 0.008],
                            "count": 5000}]},
    "output": {"every_steps": 1000}
  })");
  json every_two = base, twice = base;
  every_two["numerics"] = {{"dt", 0.01}, {"steps", 40}, {"solute_every", 2}};
  twice["numerics"] = {{"dt", 0.02}, {"steps", 20}};
  Simulation a(build_scene(every_two, ".")), b(build_scene(twice, "."));
  for (int s = 0; s < 40; ++s) a.advance();
  for (int s = 0; s < 20; ++s) b.advance();
  EXPECT_DOUBLE_EQ(a.time(), b.time());
  EXPECT_EQ(a.solute_steps(), b.solute_steps());
  ASSERT_EQ(a.solutes().size(), b.solutes().size());
  for (std::size_t i = 0; i < a.solutes().size(); ++i) {
    ASSERT_EQ(a.solutes().x[i], b.solutes().x[i]) << i;
    ASSERT_EQ(a.solutes().y[i], b.solutes().y[i]) << i;
    ASSERT_EQ(a.solutes().z[i], b.solutes().z[i]) << i;
  }
}

// Ten spheres of R = 3 mm shaken along x (Eq. 37) in water at tau = 0.5006 (dx = 1 mm,
// dt = 2e-4 s, the regime of the paper 4 cases: regularized, Smagorinsky 0.1, linear moving
// walls): 24 x 24 x 36 nodes, a one-layer solute band at mid-height, 1000 steps.
json shaken_bed_in_water(long long solute_every) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.024, 0.024, 0.036], "dx": 0.001,
               "boundaries": {"x": "periodic", "y": "periodic", "z": "reflecting"}},
    "fluid": {"model": "lbm", "density": 1000, "viscosity": 1e-6,
              "boundaries": {"z_min": "no_slip", "z_max": "no_slip"}},
    "particles": {
      "materials": [{"name": "stone", "density": 2650, "normal_stiffness": 2e4,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, 0],
      "oscillation": {"amplitude": 3.2, "period": 0.25, "direction": [1, 0, 0]},
      "fill": [{"count": 10, "shapes": ["ball"], "material": "stone", "seed": 3,
                "min": [0, 0, 0.002], "max": [0.024, 0.024, 0.034]}],
      "walls": [{"point": [0, 0, 0.002], "normal": [0, 0, 1]},
                {"point": [0, 0, 0.034], "normal": [0, 0, -1]}]
    },
    "solute": {"diffusion": 2e-9, "mass_per_particle": 1e-9, "seed": 2,
               "sources": [{"type": "box", "min": [0, 0, 0.0175], "max": [0.024, 0.024, 0.0185],
                            "count": 20000}]},
    "output": {"every_steps": 100000},
    "numerics": {"dt": 2e-4, "steps": 1000, "collision": "regularized", "smagorinsky": 0.1,
                 "bounce_back": "linear", "dem_dt": 2e-6}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("ball", "sphere", 0.003);
  s["numerics"]["solute_every"] = solute_every;
  return s;
}

double band_sigma_z(const SoluteParticles& p) {
  double mean = 0.0, square = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) mean += p.z[i] / static_cast<double>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) square += (p.z[i] - mean) * (p.z[i] - mean);
  return std::sqrt(square / static_cast<double>(p.size()));
}

// The walk every second step near moving bodies is the walk every step (docs/paper_4.md, "The
// random walk's step"). In this flow the lattice velocity grows an even/odd oscillation
// (u(t_n) = U + (-1)^n a, a of the order of U after ~600 steps); a walk with the field of every
// second step alone integrated it as a steady drift and pressed the solute onto the bodies:
// 63x the reflections and sigma +18 % here at 1000 steps. With the interval's mean field:
// reflections within a factor 2 of the walk every step (pure diffusion crosses a wall
// 1/sqrt(2) as often per unit time with the step sqrt(2 D 2 dt); two seeds of the walk every
// step differ by 15 %), sigma within 5 % (two seeds: 1.7 %; at 1000 steps the old bias: 18 %).
TEST(Oscillator, SoluteEveryTwoStepsNearMovingBodiesIsTheWalkEveryStep) {
  Simulation every(build_scene(shaken_bed_in_water(1), ".")),
      second(build_scene(shaken_bed_in_water(2), "."));
  for (long long s = 0; s < every.scene().numerics.steps; ++s) {
    every.advance();
    second.advance();
  }
  second.check_state();
  const double reflected_every = static_cast<double>(every.solute_body_stats()->outside_inside);
  const double reflected_second = static_cast<double>(second.solute_body_stats()->outside_inside);
  ASSERT_GT(reflected_every, 100.0);  // the bodies do meet the band
  EXPECT_GT(reflected_second, 0.5 * reflected_every);
  EXPECT_LT(reflected_second, 2.0 * reflected_every);
  const double sigma_every = band_sigma_z(every.solutes());
  EXPECT_NEAR(band_sigma_z(second.solutes()), sigma_every, 0.05 * sigma_every);
  EXPECT_GT(sigma_every, 1.5 * 0.001 / std::sqrt(12.0));  // the flow did spread the band
}

TEST(Oscillator, RefusesDispersionWithoutSoluteAndAStepCountTheWalkDoesNotDivide) {
  json no_solute = small_bed();
  no_solute.erase("solute");
  EXPECT_TRUE(
      scene::testing::contains(scene::testing::error_of(no_solute).what(), "output.dispersion"));
  json odd = small_bed();
  odd["numerics"]["steps"] = 61;
  const std::string message = scene::testing::error_of(odd).what();
  EXPECT_TRUE(scene::testing::contains(message, "numerics.solute_every")) << message;
  EXPECT_TRUE(scene::testing::contains(message, "61")) << message;
}

}  // namespace
