// Issue 12, validation 4: a sphere driven at constant velocity (zero gravity, no contacts)
// through a solute cloud, D = 0 and D > 0. After every step: no solute inside the body, the
// ledger exact (Simulation::check_state), and every particle the body swept over this step
// (x_p inside the body at t + dt) ends outside within sqrt(2 D dt) of the surface (D > 0) or on
// it (D = 0: surface + 1e-6 R) -- unless its own step already took it out (type III, free:
// then within that step of the surface). Validation 5: a coupled scene with >= 100000 solute
// particles gives bit-identical solute positions on 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/common/parallel.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;

namespace {

constexpr double kRadius = 0.003;  // body radius [m]

// A 2 cm x 2 cm x 4 cm box (periodic in x, y; reflecting in z), a sphere of radius 3 mm moving
// up at 0.1 m/s (0.1 mm per step) through a box cloud of solute.
json driven_scene(double diffusion, long long count, int steps) {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.02, 0.02, 0.04], "dx": 0.001,
               "boundaries": {"x": "periodic", "y": "periodic", "z": "reflecting"}},
    "particles": {
      "materials": [{"name": "grain", "density": 2500, "normal_stiffness": 1e4,
                     "restitution": 0.5, "friction": 0.4}],
      "gravity": [0, 0, 0],
      "bodies": [{"shape": "ball", "position": [0.01, 0.01, 0.008], "velocity": [0, 0, 0.1]}]
    },
    "solute": {"sources": [{"type": "box", "min": [0.005, 0.005, 0.010],
                            "max": [0.015, 0.015, 0.030]}], "seed": 5},
    "output": {"dir": "out/test_driven_body", "every_steps": 1000},
    "numerics": {"dt": 1e-3}
  })");
  s["particles"]["shapes"] =
      json::array({{{"name", "ball"},
                    {"file", std::string(RWMI_SOURCE_DIR) + "/data/particles/sphere.json"},
                    {"equivalent_radius", kRadius}}});
  s["solute"]["diffusion"] = diffusion;
  s["solute"]["sources"][0]["count"] = count;
  s["numerics"]["steps"] = steps;
  return s;
}

struct SweepCheck {
  long long swept = 0;
  double worst_excess = 0.0;  // max over swept particles of (distance to surface - allowed)
  long long inside = 0;
};

// One step of the driven scene with the checks of validation 4.
void step_and_check(Simulation& sim, double allowed, SweepCheck& check) {
  sim.advance();
  sim.check_state();  // ledger exact, positions finite
  const Vec3 centre = sim.dem()->bodies().position[0];
  const SoluteParticles& p = sim.solutes();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = (p.position(i) - centre).norm();
    if (r <= kRadius) ++check.inside;
    const Vec3 start(p.x_prev[i], p.y_prev[i], p.z_prev[i]);
    if ((start - centre).norm() >= kRadius) continue;  // not swept this step
    ++check.swept;
    // Type II (x_f inside too): refilled within `allowed` of the surface. Type III (its own
    // step took it out): free, so within its step |x - x_p| of the surface.
    const double bound = std::max(allowed, (p.position(i) - start).norm() + 1e-12);
    check.worst_excess = std::max(check.worst_excess, (r - kRadius) - bound);
  }
}

void run_driven(double diffusion) {
  const int steps = 60;  // the body moves 6 mm: through the lower half of the cloud
  const Scene scene = build_scene(driven_scene(diffusion, 20000, steps), ".");
  Simulation sim(scene);
  ASSERT_NE(sim.solute_body_stats(), nullptr);
  const double dt = scene.numerics.dt;
  // Refill radius, plus the fallback epsilon and the projection tolerance (|f - 1| < 1e-10).
  const double allowed = std::sqrt(2.0 * diffusion * dt) + 2e-6 * kRadius;
  SweepCheck check;
  for (int k = 0; k < steps; ++k) {
    step_and_check(sim, allowed, check);
    ASSERT_EQ(check.inside, 0) << "step " << k;
  }
  EXPECT_GT(check.swept, 1000);  // the body really swept through the cloud
  EXPECT_LE(check.worst_excess, 0.0);
  EXPECT_EQ(sim.ledger().removed, sim.solute_body_stats()->removed_at_start);
  EXPECT_GT(sim.solute_body_stats()->inside_inside, 0u);
}

}  // namespace

TEST(DrivenBody, NoDiffusionSweptParticlesLieOnTheSurface) {
  run_driven(0.0);
}

TEST(DrivenBody, DiffusionSweptParticlesWithinTheRefillRadius) {
  run_driven(1e-9);
}

// Validation 5: 1 vs 2 threads, the whole coupled scene (walk, bodies, interaction).
TEST(DrivenBody, ThreadCountBitIdentical) {
  const Scene scene = build_scene(driven_scene(1e-8, 120000, 8), ".");
  SoluteParticles result[2];
  std::uint64_t reflected[2] = {0, 0};
  for (int t = 0; t < 2; ++t) {
    const ScopedThreadCount threads(t + 1);
    Simulation sim(scene);
    for (int k = 0; k < 8; ++k) sim.advance();
    sim.check_state();
    result[t] = sim.solutes();
    reflected[t] = sim.solute_body_stats()->outside_inside + sim.solute_body_stats()->inside_inside;
  }
  ASSERT_GE(result[0].size(), 100000u);
  EXPECT_GT(reflected[0], 0u);
  EXPECT_EQ(reflected[0], reflected[1]);
  EXPECT_EQ(result[0].id, result[1].id);
  EXPECT_EQ(result[0].x, result[1].x);
  EXPECT_EQ(result[0].y, result[1].y);
  EXPECT_EQ(result[0].z, result[1].z);
}
