// All couplings in one time step (paper §2.4): a sphere driven through a lattice-Boltzmann fluid
// at rest that holds a solute cloud. At every step: the fluid sees the body (the solid map
// matches f >= 1 at the node centres), no solute particle is inside it, the solute ledger
// balances and the fluid mass stays put; and the hydrodynamic force on the body opposes its
// motion (drag) while the fluid around it is set moving.
#include <gtest/gtest.h>

#include "scene_test_helpers.hpp"

#include <cmath>
#include <string>

#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;

namespace {

json driven_sphere_in_solute() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.032, 0.024, 0.024], "dx": 0.001,
               "boundaries": {"x": "periodic", "y": "reflecting", "z": "reflecting"}},
    "fluid": {"model": "lbm", "viscosity": 1e-5, "density": 1000,
              "boundaries": {"y_min": "no_slip", "y_max": "no_slip", "z_min": "no_slip",
                             "z_max": "no_slip"}},
    "particles": {
      "materials": [{"name": "grain", "density": 2500, "normal_stiffness": 1e4,
                     "restitution": 0.5, "friction": 0.4}],
      "bodies": [{"shape": "ball", "position": [0.01, 0.012, 0.012], "velocity": [0.02, 0, 0],
                  "driven": true}]
    },
    "solute": {"diffusion": 1e-9, "total_mass": 1e-6, "seed": 5,
               "sources": [{"type": "box", "min": [0.0, 0.004, 0.004],
                            "max": [0.032, 0.02, 0.02], "count": 40000}]},
    "output": {"every_steps": 100},
    "numerics": {"dt": 2e-3, "steps": 60}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("ball", "sphere", 0.004);
  return s;
}

TEST(AllCouplings, DrivenSphereThroughFluidAndSolute) {
  const Scene scene = build_scene(driven_sphere_in_solute(), ".");
  Simulation sim(scene);
  ASSERT_NE(sim.fluid_bodies(), nullptr);
  ASSERT_NE(sim.solute_body_stats(), nullptr);
  const double mass0 = sim.fluid_bodies()->fluid_mass();
  for (long step = 0; step < scene.numerics.steps; ++step) {
    sim.advance();
    sim.check_state();  // ledger balanced, positions finite
    ASSERT_EQ(sim.fluid_bodies()->mismatches(sim.body_kinematics()), 0u) << "step " << step;
    ASSERT_EQ(scene::testing::solute_inside_bodies(sim, scene), 0u) << "step " << step;
  }
  // The body swept 2.4 mm (60 x 0.04 mm): nodes were covered and refilled.
  const FluidBodyTotals t = sim.fluid_body_totals();
  EXPECT_GT(t.covered, 0u);
  EXPECT_GT(t.uncovered, 0u);
  // The solute-body interaction worked on this cloud: solute removed from inside the body at
  // the start, swept particles refilled (type II) or reflected (type IV).
  const coupling::SoluteBodyStats& sb = *sim.solute_body_stats();
  EXPECT_GT(sb.removed_at_start, 0u);
  EXPECT_GT(sb.inside_inside + sb.outside_inside, 0u);
  // Drag: the fluid pushes back against the motion along x.
  EXPECT_LT(sim.dem()->bodies().external_force[0].x(), 0.0);
  // Fluid set moving ahead of the body; mass kept within the refill/cover exchange.
  const auto& u = sim.fluid()->velocity_si();
  const index_t ahead = sim.fluid()->node_index(16, 12, 12);
  EXPECT_GT(u[0][ahead], 1e-4);
  EXPECT_LT(std::abs(sim.fluid_bodies()->fluid_mass() / mass0 - 1.0), 1e-3);
}

}  // namespace
