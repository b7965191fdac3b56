// Body-force Poiseuille flow between halfway bounce-back walls (Ginzburg & d'Humieres 2003):
// the steady LBM profile is the exact parabola plus a uniform slip u_s with
//   u_s / u_max = (16 Lambda - 3) / (3 H^2),  Lambda = (tau+ - 1/2)(tau- - 1/2),
// so BGK (Lambda = (tau - 1/2)^2) is exact only at tau = (2 + sqrt 3)/4 and TRT with
// Lambda = 3/16 is exact for every tau. Checked to near machine precision.
#include <gtest/gtest.h>

#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

constexpr int kH = 8;  // channel width in nodes

// Runs to steady state and returns the largest |u_lbm(y) - u_exact(y) - u_s| / u_max.
double profile_error(Collision op, double tau, double magic, double expected_slip_ratio) {
  LbmConfig c = lattice_config({1, kH, 1}, tau, op);
  c.trt_magic = magic;
  c.faces[2].kind = c.faces[3].kind = BoundaryKind::kNoSlip;
  const double g = 1e-6, nu = c.lattice_viscosity(), u_max = g * kH * kH / (8 * nu);
  c.body_acceleration = Vec3(g, 0, 0);
  auto s = LbmSolver::create(c);
  // Slowest mode decays as exp(-nu pi^2 t / H^2): run until it is below 1e-16.
  const long steps = std::lround(40.0 * kH * kH / (kPi * kPi * nu));
  s->run(steps);
  double worst = 0;
  for (int j = 0; j < kH; ++j) {
    const double y = j + 0.5;  // walls at y = 0 and y = H (domain faces)
    const double exact = g / (2 * nu) * y * (kH - y);
    const double u = velocity(*s, 0, j, 0).x();
    worst = std::max(worst, std::abs(u - exact - expected_slip_ratio * u_max) / u_max);
  }
  return worst;
}

double slip_ratio(double lambda) {
  return (16 * lambda - 3) / (3.0 * kH * kH);
}

// Near machine precision: the steady state is reached to 1e-16 relative, and the remaining
// error is rounding in the ~H^2 accumulated populations of size ~u_max.
constexpr double kMachine = 1e-11;

TEST(Poiseuille, BgkSlipMatchesTheAnalyticLambdaLaw) {
  for (double tau : {0.6, 0.8, (2 + std::sqrt(3.0)) / 4, 1.2, 2.0}) {
    const double lambda = (tau - 0.5) * (tau - 0.5);
    const double e = profile_error(Collision::kBgk, tau, 3.0 / 16, slip_ratio(lambda));
    std::printf("BGK tau=%.6f: u_s/u_max = %.3e, residual %.2e\n", tau, slip_ratio(lambda), e);
    EXPECT_LT(e, kMachine) << "tau " << tau;
  }
  // ... and the slip vanishes at tau = (2 + sqrt 3)/4:
  EXPECT_LT(profile_error(Collision::kBgk, (2 + std::sqrt(3.0)) / 4, 3.0 / 16, 0.0), kMachine);
}

TEST(Poiseuille, TrtWithMagicThreeSixteenthsIsExactForAnyTau) {
  for (double tau : {0.51, 0.6, 1.0, 2.0, 4.0}) {
    const double e = profile_error(Collision::kTrt, tau, 3.0 / 16, 0.0);
    std::printf("TRT tau=%.3f Lambda=3/16: residual %.2e\n", tau, e);
    EXPECT_LT(e, kMachine) << "tau " << tau;
  }
  // Another Lambda follows the same law.
  EXPECT_LT(profile_error(Collision::kTrt, 0.9, 0.25, slip_ratio(0.25)), kMachine);
}

}  // namespace
}  // namespace rwmi::lbm::validation
