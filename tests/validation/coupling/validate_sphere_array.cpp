// Validation 1 of issue 11: a fixed sphere in a periodic simple cubic array (one sphere in a
// periodic box of side L), the fluid driven by a body acceleration g on the fluid nodes, vs the
// drag coefficient K(Phi) of Zick & Homsy (1982, J. Fluid Mech. 115), F = 6 pi mu a U K:
//  * F is the whole force per sphere, -<grad p> L^3: the link (momentum-exchange) force plus
//    the pressure-gradient share g (4/3) pi a^3 of the sphere's volume
//    (coupling-references.md); U is the superficial velocity, the mean over all nodes with the
//    solid ones at 0.
//  * Phi = 0.001 is the dilute limit, where the table value (one source) equals the
//    Hasimoto / Sangani-Acrivos series (checked below, 1.2124).
//  * TRT, tau = 1 (nu = 1/6), magic Lambda = 3/16: the halfway wall sits at q = 1/2 for any
//    viscosity, and tau = 1 reaches the steady state in ~ L^2 / nu steps. g is set for
//    U ~ 1e-4 (Re = 2 a U / nu < 0.02; the O(Re) term vanishes by the array's symmetry, the
//    O(Re^2) one is < 1e-4).
//  * Steady state: the superficial velocity's geometric tail below 1e-5 relative, and the
//    momentum balance F_links = g N_fluid (steady fluid, no wall but the sphere) to 1e-3.
// Each bounce-back variant (ibb: the paper's Eqs. 23-25, linear: Bouzidi, halfway) runs every
// case; ibb and linear must be within the case's tolerance (set from the convergence measured
// over a = 4 .. 12, docs/fluid_particle.md; coarse full-tier radii are reported only), halfway is
// reported.
// The map of a fixed body never changes: mismatches are checked after its one update.
// The table, the setup and the run: pipelines/pareto/zick_homsy_reference.cpp (the pareto
// study's Zick & Homsy case runs the same).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/zick_homsy_reference.hpp"
#include "solver/common/timer.hpp"
#include "tests/validation/coupling/fluid_particle_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

namespace {
constexpr double kTau = 1.0;
}  // namespace

void validate_sphere_array() {
  Stopwatch clock;
  EXPECT_NEAR(pareto::dilute_series_drag(0.001), pareto::zick_homsy_drag(0.001), 1e-3)
      << "the two dilute sources";
  const auto& tier = kFluidParticleTier;
  std::ofstream csv(output_path("fp_sphere_array_" + tier.name + ".csv"));
  csv << "case,phi,box,radius,rule,tau,steps,K,K_zick_homsy,rel_error,momentum_balance\n";
  const coupling::BounceBack rules[] = {coupling::BounceBack::kVelocityInterpolated,
                                        coupling::BounceBack::kLinear,
                                        coupling::BounceBack::kHalfway};
  double worst[3] = {0, 0, 0};
  for (const ArrayCase& c : tier.array)
    for (int r = 0; r < 3; ++r) {
      const pareto::SphereArrayResult res =
          pareto::run_sphere_array({c.solid_fraction, c.radius, rules[r], kTau});
      EXPECT_EQ(res.mismatches, 0u) << "solid map vs f >= 1 at node centres";
      const double err = res.relative_error();
      csv << "fp_sphere_array," << c.solid_fraction << ',' << res.box << ',' << res.radius << ','
          << coupling::bounce_back_name(rules[r]) << ',' << kTau << ',' << res.steps << ',' << res.k
          << ',' << res.k_reference << ',' << err << ',' << res.balance << '\n';
      std::cout << "  Phi " << c.solid_fraction << " a " << res.radius << " L " << res.box << ' '
                << coupling::bounce_back_name(rules[r]) << " K " << res.k << " err " << err
                << " steps " << res.steps << '\n';
      EXPECT_LT(res.balance, 1e-3) << "not steady: Phi " << c.solid_fraction;
      worst[r] = std::max(worst[r], std::abs(err));
      if (r < 2 && c.tolerance > 0) {
        EXPECT_LT(std::abs(err), c.tolerance) << coupling::bounce_back_name(rules[r]) << " Phi "
                                              << c.solid_fraction << " a " << res.radius;
      }
    }
  std::ostringstream fields;
  fields << "tier=" << tier.name << " N=" << tier.array.size() << " tau=" << kTau
         << " max_err_ibb=" << worst[0] << " max_err_linear=" << worst[1]
         << " max_err_halfway=" << worst[2] << " wall_s=" << clock.seconds();
  write_summary("fp_sphere_array_" + tier.name, fields.str());
}

}  // namespace rwmi::validation
