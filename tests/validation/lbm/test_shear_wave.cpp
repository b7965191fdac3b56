// Decaying shear wave u_x = U sin(k z) exp(-nu k^2 t): the measured viscosity converges to nu
// at second order in the grid spacing, for every operator.
#include <gtest/gtest.h>

#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

// Amplitude of the sin(k z) mode of u_x.
double amplitude(const LbmSolver& s, int n) {
  double a = 0;
  for (int k = 0; k < n; ++k) a += velocity(s, 0, 0, k).x() * std::sin(2 * kPi * (k + 0.5) / n);
  return 2 * a / n;
}

// Relative viscosity error measured on an N-node wave: the decay is fitted between t1 and t2
// (after the initial equilibrium-start transient), with times scaled diffusively (t ~ N^2).
double viscosity_error(Collision op, int n, double tau) {
  LbmConfig c = lattice_config({1, 1, n}, tau, op);
  auto s = LbmSolver::create(c);
  const double nu = c.lattice_viscosity(), k = 2 * kPi / n;
  set_velocity_field(*s,
                     [&](int, int, int z) { return Vec3(1e-3 * std::sin(k * (z + 0.5)), 0, 0); });
  const long t1 = std::lround(0.1 / (nu * k * k)), t2 = std::lround(0.6 / (nu * k * k));
  s->run(t1);
  const double a1 = amplitude(*s, n);
  s->run(t2 - t1);
  const double a2 = amplitude(*s, n);
  const double nu_measured = std::log(a1 / a2) / (k * k * (t2 - t1));
  return std::abs(nu_measured / nu - 1);
}

TEST(ShearWave, ViscosityConvergesAtSecondOrder) {
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized}) {
    const double e16 = viscosity_error(op, 16, 0.8), e32 = viscosity_error(op, 32, 0.8),
                 e64 = viscosity_error(op, 64, 0.8);
    const double order1 = std::log2(e16 / e32), order2 = std::log2(e32 / e64);
    std::printf("%s: |nu_meas/nu - 1| = %.3e (N=16), %.3e (32), %.3e (64); order %.3f, %.3f\n",
                to_string(op).c_str(), e16, e32, e64, order1, order2);
    // Second order: halving dx divides the error by four; 1.8..2.2 leaves room for the
    // residual of the integer step counts.
    EXPECT_GT(order2, 1.8) << to_string(op);
    EXPECT_LT(order2, 2.2) << to_string(op);
    EXPECT_LT(e64, 2e-3) << to_string(op);  // already sub-percent at 64 nodes per wavelength
  }
}

}  // namespace
}  // namespace rwmi::lbm::validation
