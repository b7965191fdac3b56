// Validation 4 (issue 11): Jeffery orbit. A free, neutrally buoyant prolate metaball (control
// points on its axis, weights fitted to a spheroid of aspect ratio 2) in simple shear between
// two walls moving at +-U (u_x = gamma z), no gravity, particle Re = gamma a^2 / nu << 1. Its
// long axis, started in the flow-gradient plane, tumbles with Jeffery's (1922) period
//   T = (2 pi / gamma) (r + 1/r),
// whose quarters are equal: the axis crosses the flow and gradient directions every T/4. The
// metaball's extent ratio (semi-axis along the axis / across it) and its inertia-equivalent
// spheroid
// are reported; the reference r is fitted from the orbit: Jeffery's rotation rate
//   w(theta) = gamma (r^2 sin^2 theta + cos^2 theta) / (r^2 + 1)      (theta from the flow)
// is linear in sin^2 theta, w = A + B sin^2 theta, so a least-squares line over the timed
// stretch gives r^2 = (A + B) / A (Bretherton's equivalent aspect ratio, which for a metaball
// differs from its extent ratio) and the shear rate the body sees, gamma_fit = 2 A + B; the
// period then follows from the time the axis takes to turn, a separate measurement. Lattice: tau =
// 2 (nu = 0.5), walls at 8 a, periodic 8 a x 5 a.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/jeffery_reference.hpp"
#include "tests/validation/fluid_particle/fluid_particle_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

void validate_jeffery_orbit() {
  const auto start = std::chrono::steady_clock::now();
  pareto::JefferySpec spec;
  spec.half_length = kFluidParticleTier.jeffery_half_length;
  spec.quarter_periods = kFluidParticleTier.jeffery_quarter_periods;
  spec.shape_file = output_path("fluid_particle_prolate.json");
  std::ofstream csv(
      output_path("fluid_particle_jeffery_a" + std::to_string(spec.half_length) + ".csv"));
  csv << "time_s,axis_angle_rad,omega_y_rad_s\n";
  const pareto::JefferyResult r = pareto::run_jeffery_orbit(spec, &csv);
  ASSERT_TRUE(r.completed);
  const double error = r.relative_error();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream f;
  f << "tier=" << kFluidParticleTier.name << " a_cells=" << spec.half_length
    << " Re_p=" << r.reynolds << " T_from_r_extent=" << r.period_from_r_extent
    << " T_from_r_inertia=" << r.period_from_r_inertia << " r_extent=" << r.r_extent
    << " r_inertia=" << r.r_inertia << " r_orbit=" << r.r_orbit
    << " shear_fit/shear=" << r.shear_fit_ratio << " quarter_periods=" << spec.quarter_periods
    << " T=" << r.period << " T_jeffery=" << r.period_reference << " rel_error=" << error
    << " map_mismatches=" << r.mismatches << "/" << r.checks << "checks wall_s=" << wall;
  write_summary("fluid_particle_jeffery", f.str());
  EXPECT_EQ(r.mismatches, 0u);
  EXPECT_LT(r.reynolds, 0.2);
  EXPECT_LT(std::abs(error), 0.03);  // the bound
}

}  // namespace rwmi::validation
