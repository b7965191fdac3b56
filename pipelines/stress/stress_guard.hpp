#pragma once
// The `rwmi check` warnings that come from the stability stress measurements (docs/stress.md):
//  - DEM: numerics.dem_dt above kDemAccurateRatio x the critical step, where the measured
//    binary-collision errors (restitution of a damped contact, energy of an elastic one) pass
//    1 % (up to 6 % at the default dem_safety 0.2);
//  - solute near bodies: a step length sqrt(2 D dt_s) above kWalkStepLimit x the smallest
//    body's equivalent radius, where a uniform solute between two bodies stopped staying
//    uniform.
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace rwmi::stress {

// dt / dt_crit up to which every measured binary collision (sphere, e = 1 and 0.5) kept its
// energy / restitution error within 1 %.
inline constexpr double kDemAccurateRatio = 0.1;
// sqrt(2 D dt) / R_eq up to which the two-body gap walk stayed uniform (every gap swept).
inline constexpr double kWalkStepLimit = 0.5;

// The warning lines ("warning: ...") for `scene`; empty when none applies.
std::vector<std::string> stress_warnings(const scene::Scene& scene);

}  // namespace rwmi::stress
