// Validation 3b of issue 11: a sphere translating parallel to two plane walls on their
// mid-plane, vs Faxen's wall-correction factor (coupling-references.md; one source),
//   1/K = 1 - 1.004 l + 0.418 l^3 + 0.210 l^4 - 0.169 l^5,  l = a / (H / 2),
// drag = 6 pi mu a U K. The lattice set-up, in the sphere's frame: the sphere fixed at the
// centre, the z faces moving walls at -U (LbmConfig faces, halfway bounce-back: the walls lie
// on the domain faces, H = N_z exactly for TRT with Lambda = 3/16), the fluid started at -U,
// x and y periodic with side W. The periodic images and the flux deficit they share (the
// drag is carried by wall shear of a Poiseuille-like lag of mean F H / (12 mu W^2)) change the
// drag by O(a H / W^2); the factor is taken from two widths W1 < W2 by extrapolating in 1/W^2,
//   F_inf = (W2^2 F2 - W1^2 F1) / (W2^2 - W1^2),
// and a third width (full tier) checks that the 1/W^2 law holds.
// TRT, tau = 1, U = 1e-3 (Re = 2 a U / nu ~ 0.05). Steady: the drag's geometric tail below 1e-5.
// Every bounce-back variant; ibb and linear must be within the tier's tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/sphere_flow.hpp"
#include "solver/common/domain_faces.hpp"
#include "solver/common/timer.hpp"
#include "tests/validation/coupling/fluid_particle_validation.hpp"
#include "tests/validation/lbm/lbm_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

using pareto::CoupledSphere;
using pareto::run_until_steady;
using pareto::SphereMotion;
namespace {

using lbm::validation::kPi;
constexpr double kTau = 1.0, kU = 1e-3;

double faxen_mid_plane(double l) {
  return 1.0 /
         (1 - 1.004 * l + 0.418 * l * l * l + 0.210 * std::pow(l, 4) - 0.169 * std::pow(l, 5));
}

// Drag factor F / (6 pi mu a U) in a box W x W x H.
double channel_drag(double a, int height, int width, coupling::BounceBack rule, long& steps) {
  lbm::LbmConfig config =
      lbm::validation::lattice_config({width, width, height}, kTau, lbm::Collision::kTrt);
  config.initial_velocity = Vec3(-kU, 0, 0);
  config.expected_velocity = kU;
  for (int f : {kZMinus, kZPlus}) {
    config.faces[f].kind = lbm::BoundaryKind::kMovingWall;
    config.faces[f].velocity = Vec3(-kU, 0, 0);
  }
  SphereMotion motion;
  motion.centre = Vec3(0.5 * width, 0.5 * width, 0.5 * height);
  CoupledSphere s(config, a, motion, rule);
  EXPECT_EQ(s.mismatches(), 0u) << "solid map vs f >= 1 at node centres";
  const double nu = (kTau - 0.5) / 3.0, e_fold = height * height / (kPi * kPi * nu);
  const long interval = std::max(20L, static_cast<long>(e_fold / 4));
  steps = run_until_steady(
      s, [](CoupledSphere& c) { return c.force().x(); }, interval, 1e-5,
      static_cast<long>(400 * e_fold));
  return -s.force().x() / (6.0 * kPi * nu * a * kU);
}

}  // namespace

void validate_sphere_between_walls() {
  Stopwatch clock;
  const auto& tier = kFluidParticleTier;
  const ChannelCase& c = tier.channel;
  ASSERT_GE(c.widths.size(), 2u);
  const int height = static_cast<int>(std::lround(2.0 * c.radius / c.lambda));
  const double a = c.radius, lambda = 2.0 * a / height, k_ref = faxen_mid_plane(lambda);
  std::ofstream csv(output_path("fp_sphere_walls_" + tier.name + ".csv"));
  csv << "case,lambda,radius,height,width,rule,tau,steps,K,K_faxen,rel_error\n";
  const coupling::BounceBack rules[] = {coupling::BounceBack::kVelocityInterpolated,
                                        coupling::BounceBack::kLinear,
                                        coupling::BounceBack::kHalfway};
  std::ostringstream fields;
  fields << "tier=" << tier.name << " lambda=" << lambda << " radius=" << a << " K_faxen=" << k_ref;
  for (int r = 0; r < 3; ++r) {
    std::vector<double> w2, k;
    for (double ratio : c.widths) {
      const int width = static_cast<int>(std::lround(ratio * height));
      long steps = 0;
      k.push_back(channel_drag(a, height, width, rules[r], steps));
      w2.push_back(double(width) * width);
      csv << "fp_sphere_walls," << lambda << ',' << a << ',' << height << ',' << width << ','
          << coupling::bounce_back_name(rules[r]) << ',' << kTau << ',' << steps << ',' << k.back()
          << ',' << k_ref << ',' << k.back() / k_ref - 1.0 << '\n';
    }
    const std::size_t n = k.size();
    const double k_inf = (w2[n - 1] * k[n - 1] - w2[n - 2] * k[n - 2]) / (w2[n - 1] - w2[n - 2]);
    const double err = k_inf / k_ref - 1.0;
    csv << "fp_sphere_walls," << lambda << ',' << a << ',' << height << ",inf,"
        << coupling::bounce_back_name(rules[r]) << ',' << kTau << ",0," << k_inf << ',' << k_ref
        << ',' << err << '\n';
    std::cout << "  lambda " << lambda << " a " << a << ' ' << coupling::bounce_back_name(rules[r])
              << " K(W) " << k[0] << " .. " << k[n - 1] << " K_inf " << k_inf << " Faxen " << k_ref
              << " err " << err << '\n';
    fields << ' ' << coupling::bounce_back_name(rules[r]) << "_err=" << err;
    if (n >= 3) {  // the smallest width predicted from the two largest by the 1/W^2 law
      const double predicted = k_inf + (k[n - 1] - k_inf) * w2[n - 1] / w2[0];
      EXPECT_NEAR(k[0], predicted, 0.2 * std::abs(k[0] - k_inf) + 1e-3) << "1/W^2 law";
    }
    if (r < 2) {
      EXPECT_LT(std::abs(err), tier.channel_tolerance) << coupling::bounce_back_name(rules[r]);
    }
  }
  fields << " tol=" << tier.channel_tolerance << " wall_s=" << clock.seconds();
  write_summary("fp_sphere_walls_" + tier.name, fields.str());
}

}  // namespace rwmi::validation
