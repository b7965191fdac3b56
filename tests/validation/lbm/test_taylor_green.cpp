// 2D Taylor-Green vortex run in 3D: u = U (sin kx cos ky, -cos kx sin ky, 0) decays as
// exp(-2 nu k^2 t); periodic box, all operators, double and float storage.
#include <gtest/gtest.h>

#include "pipelines/pareto/lbm_reference_cases.hpp"
#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

// The measured decay rate over 2 nu k^2 (the Pareto study's Taylor-Green case runs the same).
double measured_decay_rate(Collision op, Precision precision, int n, double tau) {
  pareto::TaylorGreenSetup setup;
  setup.n = n;
  setup.tau = tau;
  setup.collision = op;
  setup.precision = precision;
  return pareto::taylor_green_decay_ratio(setup);
}

TEST(TaylorGreen, DecayRateIsTwoNuKSquared) {
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized})
    for (Precision p : {Precision::kDouble, Precision::kFloat}) {
      const double ratio = measured_decay_rate(op, p, 32, 0.7);
      std::printf("%s %s: measured decay / (2 nu k^2) = %.5f\n", to_string(op).c_str(),
                  to_string(p).c_str(), ratio);
      // 32 nodes per wavelength: the O(k^2) lattice error of the viscosity is ~1e-3
      // (see the shear-wave test), U = 0.02 adds O(Ma^2) compressibility ~1e-3.
      EXPECT_NEAR(ratio, 1.0, 5e-3) << to_string(op) << " " << to_string(p);
    }
}

// The paper's parameters give tau = 0.5006; the regularized operator runs a Taylor-Green
// vortex with lattice velocity 0.01 (5 cm/s at dx = 1 mm, dt = 0.2 ms) without blowing up,
// and its kinetic energy decays.
TEST(TaylorGreen, PaperTauRunsWithTheRegularizedOperator) {
  LbmConfig c = lattice_config({24, 24, 24}, 0.5006, Collision::kRegularized, Precision::kFloat);
  c.expected_velocity = 0.01;
  auto s = LbmSolver::create(c);
  const double k = 2 * kPi / 24;
  set_velocity_field(*s, [&](int i, int j, int z) {
    const double x = k * (i + 0.5), y = k * (j + 0.5), w = k * (z + 0.5);
    return Vec3(0.01 * std::sin(x) * std::cos(y) * std::cos(w),
                -0.01 * std::cos(x) * std::sin(y) * std::cos(w), 0);
  });
  double e0 = 0;
  for (index_t n = 0; n < s->node_count(); ++n) {
    double r;
    Vec3 u;
    s->moments(n, r, u);
    e0 += u.squaredNorm();
  }
  ASSERT_NO_THROW(s->run(600));
  double e1 = 0;
  for (index_t n = 0; n < s->node_count(); ++n) {
    double r;
    Vec3 u;
    s->moments(n, r, u);
    ASSERT_TRUE(std::isfinite(r) && u.allFinite());
    e1 += u.squaredNorm();
  }
  EXPECT_LT(e1, e0);
}

}  // namespace
}  // namespace rwmi::lbm::validation
