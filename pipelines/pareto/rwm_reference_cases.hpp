#pragma once
// The paper's §3.1 point source (a 0.1 m periodic cube, D = 1e-3 m^2/s, the source at the
// centre) with no flow (Eq. 31) and with a constant flow (Eq. 34), run and compared with its
// analytic solution. Shared by the rwm validation (tests/validation/rwm/validate_point_source.cpp)
// and the pareto study's random-walk cases (pareto_cases_rwm.cpp).
#include <cstdint>
#include <ostream>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi::pareto {

struct PointSourceSpec {
  Vec3 velocity = Vec3::Zero();  // u [m/s]: zero for Eq. 31, constant for Eq. 34
  std::uint64_t particles = 100000;
  double dt = 2e-4;               // random-walk step [s]
  double bin_width = 1e-3;        // nearest-node binning cell [m], divides the 0.1 m box
  std::uint64_t seed = 20240531;  // counter RNG key: a setting's result is deterministic
  std::vector<double> times = {0.02, 0.05, 0.1};  // checkpoints [s], multiples of dt
};

constexpr double kPointSourceBox = 0.1, kPointSourceDiffusion = 1e-3;

// One axis at one checkpoint.
struct AxisCheck {
  // Per-axis variance about the exact centre x0 + u t from the unwrapped positions:
  // (var - 2 D t) / (2 D t), and the mean offset from x0 + u t [m].
  double variance_rel_error = 0.0, mean_offset = 0.0;
  // Concentration profile through the centre along the axis (the average of the 2 x 2 node
  // lines nearest to it, Eq. 16 with m_s = 1): relative L2 differences from the exact cell
  // expectation (e_cell, pure sampling noise), from the point values of Eq. 31/34 at the nodes
  // (e_analytic, the paper's comparison) and the expected size of the sampling noise (e_noise).
  double e_cell = 0.0, e_analytic = 0.0, e_noise = 0.0;
  // The plane-averaged concentration along the axis (the node counts summed over the other two
  // axes): relative L2 difference from Eq. 31/34 averaged over the planes (the 1D Gaussian at
  // the nodes, N g(x) / L^2) and the expected size of its sampling noise.
  double e_plane = 0.0, e_plane_noise = 0.0;
};

struct PointSourceCheckpoint {
  double time = 0.0;
  std::vector<AxisCheck> axes;  // x, y, z
};

struct PointSourceResult {
  std::vector<PointSourceCheckpoint> checkpoints;
  bool ledger_balanced = true;
  std::uint64_t particles_left = 0;  // at the end (all of them: the box is periodic)
  // Largest e_analytic over the checkpoints and axes.
  double worst_profile_error() const;
  // Largest e_plane over the checkpoints and axes: the pareto study's error.
  double worst_plane_error() const;
};

// Runs the walk to each checkpoint. profile_csv (optional) receives the profile rows
// "case,time_s,axis,position_m,c_sim,c_cell_exact,c_analytic" under `case_name`.
PointSourceResult run_point_source(const PointSourceSpec& spec, std::ostream* profile_csv = nullptr,
                                   const char* case_name = "");

}  // namespace rwmi::pareto
