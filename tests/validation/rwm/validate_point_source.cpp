// Paper §3.1: a point source in a 0.1 m periodic cube, D = 1e-3 m^2/s, dx = 1e-3 m,
// dt = 2e-4 s, with no flow (Eq. 31) and with u = (1, 0, 0) m/s (Eq. 34).
//
// What is compared, and why the tolerances are what they are:
//  * Per-axis variance about the exact centre x0 + u t, from unwrapped positions (each step's
//    periodic wrap is undone by tracking it, so the comparison is with the free-space solution),
//    against sigma^2 = 2 D t (Eq. 31/34). For N independent Gaussian displacements the relative
//    std of this estimator is sqrt(2/N); the tolerance is 5 of them (two-sided false-failure
//    probability 6e-7 per check).
//  * The mean against x0 + u t: std sigma/sqrt(N), tolerance 5 of them.
//  * Concentration profiles (Eq. 16, nearest node, m_s = 1 so C = n / dx^3 as Eq. 32) through
//    the centre along x, y and z: the average of the 2 x 2 node lines nearest to the centre
//    (symmetric about it). The exact expectation of a node's count is N times the Gaussian's
//    integral over its cell (with periodic images), so C_sim - C_cell is pure sampling noise:
//    Poisson with variance = expectation. Its expected relative L2 size E_noise follows from the
//    expectations; E_cell / E_noise is ~ sqrt(chi^2_k / k) with k >= 20 effective cells, and the
//    tolerance 2 E_noise is exceeded with probability < 1e-8. The relative L2 error against the
//    point values of Eq. 31/34 at the nodes is reported (the paper's comparison) and bounded by
//    2 E_noise + 0.01: the cell average differs from the point value by ~dx^2/(24 sigma^2) <
//    0.2 % here.
// The run and the comparison: pipelines/pareto/rwm_reference_cases.cpp (the pareto study's
// random-walk cases use the same).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/rwm_reference_cases.hpp"
#include "solver/common/timer.hpp"
#include "tests/validation/rwm/validation_cases.hpp"
#include "tests/validation/rwm/validation_output.hpp"
#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {
namespace {

void run_point_source(const std::string& case_name, const Vec3& u, std::uint64_t seed) {
  Stopwatch clock;
  pareto::PointSourceSpec spec;  // dx = 1e-3 m, dt = 2e-4 s, t = 0.02, 0.05, 0.1 s
  spec.velocity = u;
  spec.particles = kTier.point_source_particles;
  spec.seed = seed;
  const std::uint64_t n = spec.particles;
  std::ofstream csv(output_path(case_name + ".csv"));
  csv << "case,time_s,axis,position_m,c_sim,c_cell_exact,c_analytic\n";
  const pareto::PointSourceResult r = pareto::run_point_source(spec, &csv, case_name.c_str());
  ASSERT_TRUE(r.ledger_balanced);
  ASSERT_EQ(r.particles_left, n);
  double worst_var = 0, worst_cell_ratio = 0, first_eq = 0;
  for (const pareto::PointSourceCheckpoint& cp : r.checkpoints)
    for (int a = 0; a < 3; ++a) {
      const pareto::AxisCheck& e = cp.axes[a];
      const double s2 = 2 * pareto::kPointSourceDiffusion * cp.time;
      EXPECT_LT(std::fabs(e.variance_rel_error), 5 * std::sqrt(2.0 / n))
          << "axis " << a << " t " << cp.time;
      EXPECT_LT(std::fabs(e.mean_offset), 5 * std::sqrt(s2 / n))
          << "axis " << a << " t " << cp.time;
      EXPECT_LT(e.e_cell, 2 * e.e_noise) << "axis " << a << " t " << cp.time;
      EXPECT_LT(e.e_analytic, 2 * e.e_noise + 0.01) << "axis " << a << " t " << cp.time;
      worst_var = std::max(worst_var, std::fabs(e.variance_rel_error));
      if (&cp == &r.checkpoints.front()) first_eq = std::max(first_eq, e.e_analytic);
      worst_cell_ratio = std::max(worst_cell_ratio, e.e_cell / e.e_noise);
    }
  std::ostringstream fields;
  fields << "tier=" << kTier.name << " N=" << n << " profile_rel_l2_error_t0.02=" << first_eq
         << " profile_rel_l2_error_max=" << r.worst_profile_error()
         << " error_over_sampling_noise_max=" << worst_cell_ratio
         << " variance_rel_error_max=" << worst_var
         << " variance_tolerance=" << 5 * std::sqrt(2.0 / n) << " wall_s=" << clock.seconds();
  write_summary(case_name, fields.str());
}

}  // namespace

void validate_point_source_no_flow() {
  run_point_source("rwm_point_source_no_flow", Vec3::Zero(), 20240531);
}

void validate_point_source_constant_flow() {
  run_point_source("rwm_point_source_constant_flow", Vec3(1.0, 0.0, 0.0), 20240601);
}
}  // namespace rwmi::validation
