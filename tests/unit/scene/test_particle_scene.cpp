// Scenes with metaball particles (the `particles` section, numerics.dem_*, output.bodies):
// validation names the key, value and valid range; the DEM sub-step respects the critical time
// step; a falling particle follows the exact free-fall parabola through the scene's sub-steps;
// the tight bounding radius really bounds each shipped shape.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/common/error.hpp"
#include "solver/dem/shape_bounds.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/particle_system.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "solver/shape/metaball.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::contains;
using rwmi::scene::testing::error_of;

namespace {

std::string shape_file(const char* name) {
  return std::string(RWMI_SOURCE_DIR) + "/data/particles/" + name + ".json";
}

// A 4 cm x 4 cm x 8 cm box, periodic in x, walls elsewhere; two explicit bodies and a fill.
json particle_scene() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.08], "dx": 0.004,
               "boundaries": {"x": "periodic", "y": "reflecting", "z": "reflecting"}},
    "particles": {
      "materials": [{"name": "grain", "density": 2500, "normal_stiffness": 1e4,
                     "restitution": 0.5, "friction": 0.4}],
      "bodies": [{"shape": "ball", "position": [0.02, 0.02, 0.01]},
                 {"shape": "A", "position": [0.02, 0.02, 0.03], "orientation": [1, 0, 0, 0]}],
      "fill": [{"count": 10, "shapes": ["ball", "A"], "min": [0, 0, 0.04], "seed": 3}]
    },
    "output": {"dir": "out/test_particles", "every_steps": 10},
    "numerics": {"dt": 1e-3, "steps": 10}
  })");
  s["particles"]["shapes"] =
      json::array({{{"name", "ball"}, {"file", shape_file("sphere")}, {"equivalent_radius", 0.004}},
                   {{"name", "A"}, {"file", shape_file("A")}, {"equivalent_radius", 0.004}}});
  return s;
}

}  // namespace

TEST(ParticleScene, ParsesBodiesWallsAndSubSteps) {
  const Scene s = build_scene(particle_scene(), ".");
  const BodiesConfig& p = s.bodies;
  ASSERT_TRUE(p.enabled);
  EXPECT_EQ(p.initial.size(), 12u);
  EXPECT_EQ(p.walls.size(), 4u);  // y and z faces; x is periodic
  EXPECT_EQ(p.materials.size(), 1u);
  // Default sub-step: the largest dt / n within dem_safety x the critical step.
  EXPECT_LE(p.dem_dt, p.safety * p.critical_dt * (1 + 1e-12));
  EXPECT_GT(p.dem_dt, p.safety * p.critical_dt * p.sub_steps / (p.sub_steps + 1.0));
  EXPECT_NEAR(p.dem_dt * static_cast<double>(p.sub_steps), s.numerics.dt, 1e-15);
  // Fill bodies inside their region, bounding spheres disjoint.
  for (std::size_t i = 2; i < p.initial.size(); ++i) {
    const double ri = p.shapes[p.initial[i].shape].contact.bounding_radius;
    EXPECT_GE(p.initial[i].position.z(), 0.04 + ri - 1e-12);
    for (std::size_t j = 0; j < i; ++j) {
      const double rj = p.shapes[p.initial[j].shape].contact.bounding_radius;
      EXPECT_GE((p.initial[i].position - p.initial[j].position).norm(), ri + rj - 1e-12);
    }
  }
}

TEST(ParticleScene, DemStepAboveTheCriticalStepIsRefused) {
  const Scene ok = build_scene(particle_scene(), ".");
  json scene = particle_scene();
  scene["numerics"]["dem_dt"] = 2.0 * ok.bodies.critical_dt;
  const InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "numerics.dem_dt");
  EXPECT_TRUE(contains(e.valid(), "critical")) << e.what();
  // Within the limit but not dividing numerics.dt.
  scene["numerics"]["dem_dt"] = 0.7 * ok.bodies.dem_dt;
  EXPECT_EQ(error_of(scene).key(), "numerics.dem_dt");
  // A valid explicit step.
  scene["numerics"]["dem_dt"] = ok.bodies.dem_dt / 2;
  EXPECT_EQ(build_scene(scene, ".").bodies.sub_steps, 2 * ok.bodies.sub_steps);
}

TEST(ParticleScene, BadInputNamesTheKey) {
  json scene = particle_scene();
  scene["particles"]["fill"][0]["shapes"][1] = "Z";
  InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "particles.fill[0].shapes[1]");
  EXPECT_TRUE(contains(e.valid(), "ball")) << e.what();

  scene = particle_scene();
  scene["particles"]["fill"][0]["count"] = 5000;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "particles.fill[0].count");
  EXPECT_TRUE(contains(e.valid(), "enlarge")) << e.what();

  scene = particle_scene();
  scene["particles"]["bodies"][0]["position"] = {0.02, 0.02, 0.001};  // through the floor
  EXPECT_EQ(error_of(scene).key(), "particles.bodies[0].position");

  scene = particle_scene();
  scene["particles"]["materials"][0]["restitution"] = 0.0;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "particles.materials[0].restitution");
  EXPECT_EQ(e.value(), "0.0");

  scene = particle_scene();
  scene["particles"]["shapes"][1]["file"] = "no/such/shape.json";
  EXPECT_EQ(error_of(scene).key(), "particles.shapes[1].file");

  scene = particle_scene();
  scene["particles"]["shapes"][1]["name"] = "ball";
  EXPECT_EQ(error_of(scene).key(), "particles.shapes[1].name");

  scene = particle_scene();
  scene["particles"]["colour"] = "red";
  EXPECT_EQ(error_of(scene).key(), "particles.colour");
}

TEST(ParticleScene, DemKeysAndCouplingsNeedTheirSections) {
  json scene = particle_scene();
  scene.erase("particles");
  scene["numerics"]["dem_dt"] = 1e-5;
  EXPECT_EQ(error_of(scene).key(), "numerics.dem_dt");

  scene = particle_scene();
  scene["solute"] = json::parse(R"({"diffusion": 1e-9, "sources": [
      {"type": "point", "position": [0.02, 0.02, 0.07], "count": 10}]})");
  EXPECT_TRUE(build_scene(scene, ".").solute.enabled);  // solute-particle coupling (issue 12)

  scene = particle_scene();
  scene["fluid"] = {{"model", "constant"}, {"velocity", {0.01, 0, 0}}};
  EXPECT_EQ(error_of(scene).key(), "fluid.model");

  scene = particle_scene();
  scene["fluid"] = {{"model", "zero"}, {"density", 1000.0}};  // buoyancy only: accepted
  EXPECT_DOUBLE_EQ(build_scene(scene, ".").bodies.forces.fluid_density, 1000.0);
}

// One sphere released from rest far above the floor: velocity Verlet integrates a constant
// acceleration exactly, so after k scene steps (k x sub_steps DEM steps) z = z0 - g t^2 / 2 to
// round-off. This checks the sub-stepping and the time bookkeeping of the scene's time loop.
TEST(ParticleScene, FreeFallFollowsTheParabola) {
  json scene = particle_scene();
  scene["particles"].erase("fill");
  scene["particles"]["bodies"] =
      json::parse(R"([{"shape": "ball", "position": [0.02, 0.02, 0.07]}])");
  scene["particles"]["gravity"] = {0.0, 0.0, -9.81};
  scene["numerics"]["steps"] = 40;
  const Scene s = build_scene(scene, ".");
  Simulation sim(s);
  for (int k = 0; k < 40; ++k) sim.advance();
  const double t = sim.time();
  EXPECT_NEAR(t, 0.04, 1e-15);
  EXPECT_NEAR(sim.dem()->time(), t, 1e-12);
  const double expected = 0.07 - 0.5 * 9.81 * t * t;
  EXPECT_NEAR(sim.dem()->bodies().position[0].z(), expected, 1e-12);
  EXPECT_NEAR(sim.dem()->bodies().velocity[0].z(), -9.81 * t, 1e-12);
  EXPECT_EQ(sim.body_totals().dem_steps, 40 * s.bodies.sub_steps);
}

// Only fixed bodies (e.g. obstacles in a solute cloud): the critical DEM step is infinite, so the
// default DEM step is one sub-step per step (it was dt / 0 = inf, and the scene was refused).
TEST(ParticleScene, OnlyFixedBodiesTakeOneSubStep) {
  json scene = particle_scene();
  scene["particles"].erase("fill");
  scene["particles"]["bodies"] =
      json::parse(R"([{"shape": "ball", "position": [0.02, 0.02, 0.03], "fixed": true}])");
  const Scene s = build_scene(scene, ".");
  EXPECT_EQ(s.bodies.sub_steps, 1);
  EXPECT_DOUBLE_EQ(s.bodies.dem_dt, s.numerics.dt);
  Simulation sim(s);
  for (int k = 0; k < 5; ++k) sim.advance();
  EXPECT_EQ(sim.dem()->bodies().position[0], Vec3(0.02, 0.02, 0.03));  // fixed: never moves
  sim.check_state();
}

// The tightened bounding radius must still contain every core surface point: checked on 20000
// random directions (not the Fibonacci rays it was computed from) for the shipped shapes.
TEST(ParticleScene, TightBoundingRadiusBoundsTheShapes) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (const char* name : {"A", "B", "C", "D"}) {
    const Scene s = [&] {
      json scene = particle_scene();
      scene["particles"]["shapes"][1]["file"] = shape_file(name);
      scene["domain"]["max"] = {0.1, 0.1, 0.2};
      if (std::string(name) == "D") scene["particles"]["dilation_fraction"] = 0.1;  // flat stone
      return build_scene(scene, ".");
    }();
    const dem::ContactShape& c = s.bodies.shapes[1].contact;
    dem::ContactShape loose = c;
    dem::finish_contact_shape(loose);  // the rigorous bound
    EXPECT_LE(c.bounding_radius, loose.bounding_radius) << name;
    const double core_bound = c.bounding_radius - c.dilation;
    const Metaball core(c.points, c.weights);
    for (int k = 0; k < 20000; ++k) {
      const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
      // f < 1 beyond the bound along d (sampled out to the rigorous bound).
      for (double r = core_bound; r <= loose.bounding_radius; r += 0.01 * core_bound)
        ASSERT_LT(core.value(r * d), 1.0) << name << " direction " << d.transpose();
    }
  }
}

// Solute with bodies (issue 12): solute inside a body before the first step is removed and
// counted; later steps keep the ledger exact and no solute inside; the plan and the summary
// report the solute-body coupling.
TEST(ParticleScene, SoluteInsideBodiesIsRemovedAtStartAndReported) {
  json scene = particle_scene();
  scene["particles"].erase("fill");
  scene["particles"]["gravity"] = {0.0, 0.0, 0.0};
  scene["particles"]["bodies"] =
      json::parse(R"([{"shape": "ball", "position": [0.02, 0.02, 0.04]}])");  // at rest
  scene["solute"] = json::parse(R"({"diffusion": 1e-9, "sources": [
      {"type": "sphere", "center": [0.02, 0.02, 0.04], "radius": 0.006, "count": 8000}]})");
  const Scene s = build_scene(scene, ".");
  EXPECT_TRUE(make_plan(s).solute_particle_coupling);
  Simulation sim(s);
  ASSERT_NE(sim.solute_body_stats(), nullptr);
  // Uniform in a sphere of radius 6 mm around a body of radius 4 mm: (4/6)^3 = 30 % inside;
  // binomial standard deviation sqrt(8000 * 0.3 * 0.7) = 41.
  const double removed = static_cast<double>(sim.solute_body_stats()->removed_at_start);
  EXPECT_NEAR(removed, 8000.0 * 8.0 / 27.0, 5.0 * 41.0);
  EXPECT_EQ(sim.ledger().removed, sim.solute_body_stats()->removed_at_start);
  for (int k = 0; k < 5; ++k) {
    sim.advance();
    sim.check_state();
  }
  const Vec3 c = sim.dem()->bodies().position[0];
  for (std::size_t i = 0; i < sim.solutes().size(); ++i)
    ASSERT_GT((sim.solutes().position(i) - c).norm(), 0.004);
  EXPECT_GT(sim.solute_body_stats()->outside_inside, 0u);
  RunSummary summary;
  summary.solute_bodies = *sim.solute_body_stats();
  const json j = summary.to_json();
  ASSERT_TRUE(j.contains("solute_bodies"));
  EXPECT_EQ(j["solute_bodies"]["removed_at_start"].get<double>(), removed);
  EXPECT_TRUE(contains(summary.text(), "solute at bodies"));
}
