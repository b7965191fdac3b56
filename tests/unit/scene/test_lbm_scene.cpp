// Scenes with fluid.model = "lbm": the lattice Boltzmann flow at scene level (Poiseuille between
// walls against the analytic profile) and the solute it carries (the random walk samples the
// LBM velocity through solver/coupling), plus key validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::scene {
namespace {

// Channel of H = 16 dx between no-slip walls at z = 0 and z = H, periodic in x and y.
// dx = 1 mm, dt = 0.1 s, nu = 1e-6 m^2/s: nu_lb = 0.1, tau = 0.8 (TRT chosen automatically).
// g = 1.5625e-5 m/s^2 gives u_max = g H^2 / (8 nu) = 5e-4 m/s (0.05 lattice units).
constexpr double kH = 0.016, kNu = 1e-6, kG = 1.5625e-5, kDt = 0.1;
const char* kChannel = R"({
  "domain": {"min": [0, 0, 0], "max": [0.004, 0.004, 0.016], "dx": 1e-3,
             "boundaries": {"x": "periodic", "y": "periodic", "z": "reflecting"}},
  "fluid": {"model": "lbm", "viscosity": 1e-6, "body_force": [1.5625e-5, 0, 0]},
  "solute": {"diffusion": 1e-10, "total_mass": 1e-9, "seed": 3, "sources": [
    {"type": "box", "min": [0, 0, 0], "max": [0.004, 0.004, 0.016], "count": 20000}]},
  "output": {"dir": "unused", "every_steps": 2000},
  "numerics": {"dt": 0.1, "steps": 2000}
})";

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

TEST(LbmScene, PoiseuilleProfileAndSoluteDrift) {
  // One thread: the lattice is tiny (256 nodes), per-step fork/join would dominate.
  set_thread_count(1);
  const Scene scene = load_scene_text(kChannel, "channel");
  ASSERT_EQ(scene.fluid.model, FlowModel::kLbm);
  EXPECT_EQ(scene.fluid.lbm.collision, lbm::Collision::kTrt);
  EXPECT_EQ(scene.fluid.lbm.faces[4].kind, lbm::BoundaryKind::kNoSlip);  // from "reflecting"
  EXPECT_EQ(scene.fluid.lbm.faces[0].kind, lbm::BoundaryKind::kPeriodic);
  Simulation sim(scene);
  const auto& p = sim.solutes();
  // Expected mean solute displacement: the time integral of the fluid's mean velocity (node
  // average, recorded each step after the lbm step, as the walk sees it). The measured one is
  // unwrapped step by step across the periodic x faces (a step moves < 1e-4 m << L = 4 mm).
  constexpr double kL = 0.004;
  double expected_shift = 0, measured_shift = 0;
  // Indexed by particle id: the walk reorders particles by cell now and then.
  std::vector<double> before(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) before[p.id[i]] = p.x[i];
  for (long long s = 0; s < scene.numerics.steps; ++s) {
    sim.advance();
    expected_shift += kDt * mean(sim.fluid()->velocity_si()[0]);
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double d = p.x[i] - before[p.id[i]];
      d -= kL * std::round(d / kL);
      sum += d;
      before[p.id[i]] = p.x[i];
    }
    measured_shift += sum / static_cast<double>(p.size());
  }
  // After t = 200 s the slowest start-up mode has decayed to exp(-pi^2 nu t / H^2) = 4.5e-4 of
  // u_max; TRT with Lambda = 3/16 puts the walls exactly on the faces, so the node values follow
  // u(z) = g z (H - z) / (2 nu) up to that transient: tolerance 1e-3 of u_max.
  const double u_max = kG * kH * kH / (8 * kNu);
  const auto& u = sim.fluid()->velocity_si();
  const auto& c = scene.domain.cells;
  for (int k = 0; k < c[2]; ++k) {
    const double z = (k + 0.5) * 1e-3;
    const double analytic = kG * z * (kH - z) / (2 * kNu);
    const std::size_t n = sim.grid().linear_index(1, 2, k);
    EXPECT_NEAR(u[0][n], analytic, 1e-3 * u_max) << "k = " << k;
    EXPECT_NEAR(u[2][n], 0.0, 1e-6 * u_max);
  }
  const std::size_t centre = sim.grid().linear_index(0, 0, 7);  // z = 7.5 dx: 1 - (1/16)^2
  EXPECT_NEAR(u[0][centre], u_max * (1 - 1.0 / 256), 1e-3 * u_max);
  // Mean solute displacement: the walkers sample the trilinear LBM field, equal to the node
  // average except in the half cells next to the walls (constant there instead of going to 0):
  // 2 of 32 half cells carry ~6% of u_max instead of ~3%, i.e. ~1% of the mean. Diffusion
  // noise: sqrt(2 D t / N) = 1.4e-6 m, negligible next to the shift (~6 cm). Tolerance 3%.
  EXPECT_GT(expected_shift, 0.3 * u_max * 200.0);  // the flow did start up
  EXPECT_NEAR(measured_shift, expected_shift, 0.03 * expected_shift);
  std::printf(
      "solute shift %.6g m, integral of the mean fluid velocity %.6g m, u_centre %.6g m/s "
      "(analytic %.6g)\n",
      measured_shift, expected_shift, u[0][centre], u_max * (1 - 1.0 / 256));
}

TEST(LbmScene, KeysAreValidated) {
  const std::string good = kChannel;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  auto key_of = [](const std::string& text) {
    try {
      load_scene_text(text, "t");
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(key_of(with("\"viscosity\": 1e-6", "\"viscosity\": 0")), "fluid.viscosity");
  EXPECT_EQ(key_of(with("\"viscosity\": 1e-6", "\"viscosity\": 1e-6, \"visc\": 1")), "fluid.visc");
  // A fluid wall where the solute face is periodic (x): both fields share one torus.
  EXPECT_EQ(
      key_of(with("\"body_force\"", "\"boundaries\": {\"x_min\": \"no_slip\"}, \"body_force\"")),
      "fluid.boundaries.x_min");
  EXPECT_EQ(key_of(with("\"steps\": 2000", "\"steps\": 2000, \"collision\": \"mrt\"")),
            "numerics.collision");
  EXPECT_EQ(key_of(with("\"steps\": 2000", "\"steps\": 2000, \"mach_limit\": 5")),
            "numerics.mach_limit");
  // The bodies' force averaging without bodies.
  EXPECT_EQ(key_of(with("\"steps\": 2000", "\"steps\": 2000, \"hydro_force_average\": true")),
            "numerics.hydro_force_average");
  // An lbm key in a prescribed-flow scene.
  const std::string constant =
      with("\"model\": \"lbm\", \"viscosity\": 1e-6, \"body_force\": [1.5625e-5, 0, 0]",
           "\"model\": \"zero\"");
  EXPECT_EQ(key_of(constant), "(accepted)");
  EXPECT_EQ(key_of(with("\"steps\": 2000", "\"steps\": 2000, \"precision\": \"float\"")),
            "(accepted)");
  std::string c2 = constant;
  c2.replace(c2.find("\"steps\": 2000"), 13, "\"steps\": 2000, \"precision\": \"float\"");
  EXPECT_EQ(key_of(c2), "numerics.precision");
  // The paper's settings (tau = 0.5006) pick the regularized operator automatically.
  const Scene paper = load_scene_text(with("\"dt\": 0.1", "\"dt\": 2e-4"), "paper");
  EXPECT_EQ(paper.fluid.lbm.collision, lbm::Collision::kRegularized);
}

}  // namespace
}  // namespace rwmi::scene
