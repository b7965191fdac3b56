// Validation 2 of issue 11: Galilean invariance of the coupling. In a periodic box,
//   (moving) a sphere translating at +U through fluid at rest, re-mapped every step, and
//   (fixed)  the same sphere fixed, the fluid started at -U (LbmConfig::initial_velocity),
// are one flow seen from two frames, so the drag histories must agree. The moving sphere
// crosses 10 cells (10 / U steps, U = 0.01, a = tier radius, box 6a x 4a x 4a, centre off the
// lattice). Both start impulsively, so the drag rings with the box's sound waves (at tau near
// 1/2 they hardly decay: instantaneous forces of +-40 times the mean); the quantity compared is
// the drag averaged over the crossing (the impulse given to the sphere), within 1 % (the
// issue's tolerance). Reported besides: the largest difference of the running impulse after
// the first cell and of the drag averaged over each cell crossed (1 / U steps).
// The regularized operator (its measured stable lattice velocity at tau = 0.5006 is ~0.06 vs
// ~0.013 for TRT, lbm::stable_lattice_velocity), every bounce-back variant, at
//   * the paper's tau = 0.5006: reported, not asserted -- ibb is unstable there (the run stops
//     after ~270 (a = 5) to ~830 (a = 4) steps at any U tried, 0.0025 .. 0.01: a linear
//     instability of the boundary rule, not of the flow) and the moving halfway sphere's drag
//     is dominated by the noise of its node crossings (docs/fluid_particle.md);
//   * tau = 0.52, the smallest tau of the scan 0.501, 0.505, 0.51, 0.52 at which every variant
//     stays stable over the crossing at a = 4 and 5 (ibb at tau = 0.51: stable at a = 5, stops
//     after ~670 steps at a = 4): asserted.
// Reported: the fluid mass at start and end (cp.fluid_mass()) and the coupling's ledger, the
// sum over the updates after the first of mass_refilled - mass_covered.
// At every step of the moving sphere the solid map must match f >= 1 at node centres exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipelines/pareto/sphere_flow.hpp"
#include "solver/common/error.hpp"
#include "solver/common/timer.hpp"
#include "tests/validation/coupling/fluid_particle_validation.hpp"
#include "tests/validation/lbm/lbm_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

using pareto::CoupledSphere;
using pareto::SphereMotion;
namespace {

constexpr double kPaperTau = 0.5006, kStableTau = 0.52;
constexpr double kU = 0.01, kCells = 10.0;  // cells the moving sphere crosses

struct DragHistory {
  std::vector<double> drag;  // x force per step
  double mass_start = 0, mass_end = 0, ledger = 0;
  std::uint64_t mismatches = 0;
  long failed_at = -1;  // the step where the lattice guard stopped the run, -1: stable
};

DragHistory run_sphere(double tau, double u, double radius, bool moving, coupling::BounceBack rule,
                       long steps) {
  const int nx = static_cast<int>(std::ceil(6 * radius)), ny = static_cast<int>(4 * radius);
  lbm::LbmConfig config =
      lbm::validation::lattice_config({nx, ny, ny}, tau, lbm::Collision::kRegularized);
  config.initial_velocity = moving ? Vec3::Zero() : Vec3(-u, 0, 0);
  config.expected_velocity = u;
  SphereMotion motion;
  motion.centre = Vec3(0.5 * nx, 0.5 * ny, 0.5 * ny) + Vec3(0.1, 0.2, 0.3);  // off-lattice
  motion.velocity = moving ? Vec3(u, 0, 0) : Vec3::Zero();
  motion.translates = moving;
  CoupledSphere s(config, radius, motion, rule);
  DragHistory h;
  h.mass_start = s.coupling().fluid_mass();
  try {
    for (long k = 0; k < steps; ++k) {
      s.step();
      h.drag.push_back(s.force().x());
    }
  } catch (const NumericalError& e) {
    h.failed_at = e.step();
  }
  h.mass_end = s.coupling().fluid_mass();
  h.ledger = s.mass_change();
  h.mismatches = s.mismatches();
  return h;
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double sum = 0;
  for (std::size_t i = from; i < to; ++i) sum += v[i];
  return sum / static_cast<double>(to - from);
}

struct Comparison {
  double mean_error = 0, running_error = 0, cell_error = 0;
};

// Relative difference of the mean drag over the crossing, the largest one of the running
// impulse after the first cell, and of the per-cell means (cells after the first).
Comparison compare(const DragHistory& moving, const DragHistory& fixed, double u) {
  const std::size_t n = moving.drag.size(), cell = static_cast<std::size_t>(std::lround(1 / u));
  Comparison c;
  c.mean_error = mean(moving.drag, 0, n) / mean(fixed.drag, 0, n) - 1.0;
  double im = 0, jf = 0;
  for (std::size_t k = 0; k < n; ++k) {
    im += moving.drag[k];
    jf += fixed.drag[k];
    if (k >= cell) c.running_error = std::max(c.running_error, std::abs(im / jf - 1.0));
  }
  for (std::size_t from = cell; from + cell <= n; from += cell) {
    const double e = mean(moving.drag, from, from + cell) / mean(fixed.drag, from, from + cell);
    c.cell_error = std::max(c.cell_error, std::abs(e - 1.0));
  }
  return c;
}

// Both frames at one tau and rule: a CSV row, the summary fields; asserted when `assert_it`.
void galilean_pair(double tau, coupling::BounceBack rule, double a, bool assert_it,
                   std::ostream& csv, std::ostream& fields) {
  const long steps = static_cast<long>(std::ceil(kCells / kU));
  const DragHistory fixed = run_sphere(tau, kU, a, false, rule, steps);
  const DragHistory moving = run_sphere(tau, kU, a, true, rule, steps);
  const bool stable = fixed.failed_at < 0 && moving.failed_at < 0;
  const Comparison c = stable ? compare(moving, fixed, kU) : Comparison{NAN, NAN, NAN};
  const double drift = moving.mass_end / moving.mass_start - 1.0;
  std::ostringstream name;
  name << "tau" << tau << '_' << coupling::bounce_back_name(rule);
  const long failed = std::max(fixed.failed_at, moving.failed_at);
  csv << "fp_galilean,regularized," << coupling::bounce_back_name(rule) << ',' << tau << ',' << kU
      << ',' << a << ',' << steps << ',' << failed << ','
      << (stable ? mean(fixed.drag, 0, steps) : NAN) << ','
      << (stable ? mean(moving.drag, 0, steps) : NAN) << ',' << c.mean_error << ','
      << c.running_error << ',' << c.cell_error << ',' << moving.mass_start << ','
      << moving.mass_end << ',' << moving.ledger << ',' << moving.mismatches + fixed.mismatches
      << '\n';
  std::cout << "  " << name.str() << (stable ? "" : " UNSTABLE at step " + std::to_string(failed))
            << " mean diff " << c.mean_error << " running " << c.running_error << " per cell "
            << c.cell_error << " mass drift " << drift << " ledger " << moving.ledger << '\n';
  fields << ' ' << name.str() << "_diff=" << c.mean_error;
  if (!stable) fields << ' ' << name.str() << "_unstable_at=" << failed;
  EXPECT_EQ(moving.mismatches + fixed.mismatches, 0u) << name.str();
  if (!assert_it) return;
  fields << ' ' << name.str() << "_mass_drift=" << drift;
  ASSERT_TRUE(stable) << name.str();
  EXPECT_LT(std::abs(c.mean_error), 0.01) << name.str();
}

}  // namespace

void validate_galilean_invariance() {
  Stopwatch clock;
  const auto& tier = kFluidParticleTier;
  std::ofstream csv(output_path("fp_galilean_" + tier.name + ".csv"));
  csv << "case,collision,rule,tau,U,radius,steps,unstable_at,drag_fixed,drag_moving,"
         "mean_rel_diff,max_running_rel_diff,max_cell_rel_diff,mass_start,mass_end,"
         "mass_ledger,mismatches\n";
  std::ostringstream fields;
  fields << "tier=" << tier.name << " U=" << kU << " radius=" << tier.moving_radius;
  for (double tau : {kPaperTau, kStableTau})
    for (coupling::BounceBack rule :
         {coupling::BounceBack::kVelocityInterpolated, coupling::BounceBack::kLinear,
          coupling::BounceBack::kHalfway})
      galilean_pair(tau, rule, tier.moving_radius, tau == kStableTau, csv, fields);
  fields << " wall_s=" << clock.seconds();
  write_summary("fp_galilean_" + tier.name, fields.str());
}

}  // namespace rwmi::validation
