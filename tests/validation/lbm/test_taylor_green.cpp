// 2D Taylor-Green vortex run in 3D: u = U (sin kx cos ky, -cos kx sin ky, 0) decays as
// exp(-2 nu k^2 t); periodic box, all operators, double and float storage.
#include <gtest/gtest.h>

#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

double kinetic_amplitude(const LbmSolver& s, int n) {
  double e = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) e += velocity(s, i, j, 1).squaredNorm();
  return std::sqrt(4 * e / (n * n));  // mean |u|^2 of the mode is U^2 / 4
}

double measured_decay_rate(Collision op, Precision precision, int n, double tau) {
  LbmConfig c = lattice_config({n, n, 3}, tau, op, precision);
  auto s = LbmSolver::create(c);
  const double k = 2 * kPi / n, nu = c.lattice_viscosity();
  set_velocity_field(*s, [&](int i, int j, int) {
    const double x = k * (i + 0.5), y = k * (j + 0.5);
    return Vec3(0.02 * std::sin(x) * std::cos(y), -0.02 * std::cos(x) * std::sin(y), 0);
  });
  const long t1 = std::lround(0.05 / (nu * k * k)), t2 = std::lround(0.35 / (nu * k * k));
  s->run(t1);
  const double a1 = kinetic_amplitude(*s, n);
  s->run(t2 - t1);
  const double a2 = kinetic_amplitude(*s, n);
  return std::log(a1 / a2) / (t2 - t1) / (2 * nu * k * k);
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
