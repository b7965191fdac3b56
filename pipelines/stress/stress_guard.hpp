#pragma once
// The `rwmi check` warnings that come from the stability stress measurements (docs/stress.md):
//  - DEM: numerics.dem_dt / the critical step where the measured binary-collision error
//    (worst over the stiffnesses 1e3-1e6 N/m: restitution of a damped contact, e = 0.5; energy
//    of an elastic one, e = 1) passes 5 % (a note from 1 %; dem_error_at);
//  - solute near bodies: a step length sqrt(2 D dt_s) above kWalkStepLimit x the smallest
//    body's equivalent radius, where a uniform solute between two bodies stopped staying
//    uniform.
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace rwmi::stress {

// The worst measured binary-collision error (fraction) at dt / dt_crit = ratio: the value at
// the smallest swept ratio >= ratio (sphere, k_n 1e3-1e6 N/m; docs/stress.md); damped: the
// restitution error of e = 0.5, else the energy error of e = 1. 1 (100 %) beyond the sweep.
double dem_error_at(double ratio, bool damped);
// Above this measured error `rwmi check` warns; from 1 % up to it, it prints a note.
inline constexpr double kDemWarnError = 0.05;
// The largest swept ratio whose damped error stays within 1 %.
inline constexpr double kDemAccurateRatio = 0.03;
// sqrt(2 D dt) / R_eq up to which the two-body gap walk stayed uniform at every gap swept
// (0.1-0.5 R_eq): spheres to 0.5, the flat stone D to 0.3 (clear failures from 0.5-0.75).
inline constexpr double kWalkStepLimit = 0.3;

// The warning and note lines ("warning: ...", "note: ...") for `scene`; empty when none applies.
std::vector<std::string> stress_warnings(const scene::Scene& scene);

}  // namespace rwmi::stress
