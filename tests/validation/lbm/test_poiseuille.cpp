// Body-force Poiseuille flow between halfway bounce-back walls (Ginzburg & d'Humieres 2003):
// the steady LBM profile is the exact parabola plus a uniform slip u_s with
//   u_s / u_max = (16 Lambda - 3) / (3 H^2),  Lambda = (tau+ - 1/2)(tau- - 1/2),
// so BGK (Lambda = (tau - 1/2)^2) is exact only at tau = (2 + sqrt 3)/4 and TRT with
// Lambda = 3/16 is exact for every tau. Checked to near machine precision.
#include <gtest/gtest.h>

#include "pipelines/pareto/lbm_reference_cases.hpp"

namespace rwmi::lbm::validation {
namespace {

constexpr int kH = 8;  // channel width in nodes

// Runs to steady state and returns the largest |u_lbm(y) - u_exact(y) - u_s| / u_max.
double profile_error(Collision op, double tau, double magic, double expected_slip_ratio) {
  pareto::PoiseuilleSetup setup;
  setup.width = kH;
  setup.tau = tau;
  setup.collision = op;
  setup.trt_magic = magic;
  setup.acceleration = 1e-6;
  return pareto::profile_deviation(pareto::poiseuille_profile(setup), expected_slip_ratio);
}

double slip_ratio(double lambda) {
  return pareto::poiseuille_slip_ratio(lambda, kH);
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
