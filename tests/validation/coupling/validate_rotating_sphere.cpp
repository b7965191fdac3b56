// Validation 3a of issue 11: a sphere spinning in place (fixed centre, angular velocity Omega
// about z: the coupling gives its links the wall velocity Omega x (x_w - x_c) though the body
// never moves) in a periodic simple cubic array, vs Hofmann et al. (1999)'s array correction of
// the Stokes torque (coupling-references.md; one source):
//   T = 8 pi mu a^3 Omega / (1 - phi - 1.95708 phi^(10/3)),  phi = (4/3) pi a^3 / L^3.
// TRT, tau = 1 (as validation 1: steady in ~ L^2 / nu steps, wall place viscosity-independent),
// surface speed Omega a = 1e-3 (rotational Re = Omega a^2 / nu < 0.1; the torque's first
// inertial correction is O(Re^2)). Steady: the torque's geometric tail below 1e-5 relative.
// Every bounce-back variant; ibb and linear must be within the case's tolerance (the torque
// goes as a^3: a wall placed delta off changes it by ~ 3 delta / a, the same error budget as
// validation 1's drag), halfway is reported. The body never re-maps: mismatches checked once.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/sphere_flow.hpp"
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
constexpr double kTau = 1.0;

double hofmann(double phi) {
  return 1.0 / (1.0 - phi - 1.95708 * std::pow(phi, 10.0 / 3.0));
}

struct SpinResult {
  int box;
  double radius, phi, torque_ratio;  // T / (8 pi mu a^3 Omega)
  long steps;
};

SpinResult run_spin(double phi_target, double radius, coupling::BounceBack rule) {
  const double shape = std::cbrt(3.0 * phi_target / (4.0 * kPi));
  const int box = static_cast<int>(std::lround(radius / shape));
  const double a = shape * box, nu = (kTau - 0.5) / 3.0, omega = 1e-3 / a;
  lbm::LbmConfig config =
      lbm::validation::lattice_config({box, box, box}, kTau, lbm::Collision::kTrt);
  config.expected_velocity = 1e-3;
  SphereMotion motion;
  motion.centre = Vec3::Constant(0.5 * box);
  motion.spin = Vec3(0, 0, omega);
  CoupledSphere s(config, a, motion, rule);
  EXPECT_EQ(s.mismatches(), 0u) << "solid map vs f >= 1 at node centres";
  const double e_fold = box * box / (4.0 * kPi * kPi * nu);
  const long interval = std::max(20L, static_cast<long>(e_fold / 4));
  const long steps = run_until_steady(
      s, [](CoupledSphere& c) { return c.torque().z(); }, interval, 1e-5,
      static_cast<long>(400 * e_fold));
  // The torque on the body opposes its spin.
  const double ratio = -s.torque().z() / (8.0 * kPi * nu * a * a * a * omega);
  return {box, a, phi_target, ratio, steps};
}

}  // namespace

void validate_rotating_sphere() {
  Stopwatch clock;
  const auto& tier = kFluidParticleTier;
  std::ofstream csv(output_path("fp_rotating_sphere_" + tier.name + ".csv"));
  csv << "case,phi,box,radius,rule,tau,steps,T_over_T0,hofmann,rel_error\n";
  const coupling::BounceBack rules[] = {coupling::BounceBack::kVelocityInterpolated,
                                        coupling::BounceBack::kLinear,
                                        coupling::BounceBack::kHalfway};
  double worst[3] = {0, 0, 0};
  for (const ArrayCase& c : tier.rotating)
    for (int r = 0; r < 3; ++r) {
      const SpinResult res = run_spin(c.solid_fraction, c.radius, rules[r]);
      const double ref = hofmann(res.phi), err = res.torque_ratio / ref - 1.0;
      csv << "fp_rotating_sphere," << res.phi << ',' << res.box << ',' << res.radius << ','
          << coupling::bounce_back_name(rules[r]) << ',' << kTau << ',' << res.steps << ','
          << res.torque_ratio << ',' << ref << ',' << err << '\n';
      std::cout << "  phi " << res.phi << " a " << res.radius << " L " << res.box << ' '
                << coupling::bounce_back_name(rules[r]) << " T/T0 " << res.torque_ratio << " ref "
                << ref << " err " << err << '\n';
      worst[r] = std::max(worst[r], std::abs(err));
      if (r < 2 && c.tolerance > 0) {
        EXPECT_LT(std::abs(err), c.tolerance)
            << coupling::bounce_back_name(rules[r]) << " phi " << res.phi << " a " << res.radius;
      }
    }
  std::ostringstream fields;
  fields << "tier=" << tier.name << " N=" << tier.rotating.size() << " tau=" << kTau
         << " max_err_ibb=" << worst[0] << " max_err_linear=" << worst[1]
         << " max_err_halfway=" << worst[2] << " wall_s=" << clock.seconds();
  write_summary("fp_rotating_sphere_" + tier.name, fields.str());
}

}  // namespace rwmi::validation
