#pragma once
// Random walk near bodies (issue 15): two fixed bodies a surface gap g apart along x in a
// reflecting box, solute uniform in the fluid, and the step length sigma = sqrt(2 D dt) swept
// against g. A uniform distribution is the steady state of the exact no-flux walk, so after
// the walk it must still be uniform: measured by a two-sample chi^2 of the occupancy of bins
// over the region between the bodies against an independent uniform sample, and by the bias of
// the fraction in the gap itself. The ledger must be exact and no particle may end inside a
// body at every ratio; the interaction's counts give the reflected (case IV) and
// returned-to-start steps per particle step (solver/coupling/solute_particle.hpp).
#include <cstdint>
#include <filesystem>
#include <string>

#include "pipelines/stress/stress_report.hpp"

namespace rwmi::stress {

struct GapSettings {
  std::string shape = "sphere";  // "sphere" or a shape of data/particles (e.g. "D")
  double gap = 0.2;              // surface gap along the axis / R_eq
  double step_ratio = 0.5;       // sqrt(2 D dt) / gap
  long particles = 50000;
  int max_steps = 100;  // steps = clamp((R_eq / sqrt(2 D dt))^2, 10, max_steps): rms travel R_eq
  std::uint64_t seed = 7;
};

struct GapResult {
  GapSettings settings;
  double step_over_radius = 0.0;  // sigma / R_eq
  int steps = 0;
  bool ledger_exact = true;      // ledger.matches() after every step
  std::uint64_t inside_max = 0;  // most particles inside a body after any step
  double reflected_per_step = 0.0, returned_per_step = 0.0;  // per particle step
  double chi2 = 0.0, chi2_critical = 0.0;  // two-sample chi^2 and its 0.999 quantile
  int dof = 0;
  double gap_bias = 0.0, gap_bias_sigma = 0.0;  // n_gap / expected - 1 and its 1-sigma error
};

GapResult run_gap_walk(const GapSettings& s);

// Upper quantile of the chi^2 distribution with `dof` degrees of freedom for standard normal
// quantile z (Wilson-Hilferty; z = 3.09 for 0.999).
double chi2_quantile(int dof, double z);

StressReport run_walk_stress(Sweep sweep, const std::filesystem::path& out_dir);

}  // namespace rwmi::stress
