#pragma once
// The coupled stability map as constant data: the largest lattice velocity u = U dt/dx at which
// a body moving through the lattice-Boltzmann fluid stays stable, per collision operator,
// bounce-back rule (numerics.bounce_back) and relaxation time tau. Measured by
// `rwmi study stability --parts coupled` (pipelines/stability/driven_sphere_stability.hpp: a
// sphere of radius 5 dx driven through fluid at rest in a periodic box, 20 cells and at least
// 3000 steps; docs/stability.md); `rwmi check` and `rwmi run` refuse a scene whose bodies'
// estimated peak lattice velocity exceeds it (solver/scene/body_velocity_estimate.hpp).
#include <vector>

#include "solver/coupling/bounce_back.hpp"
#include "solver/lbm/lbm_config.hpp"

namespace rwmi::coupling {

// The measured limit at tau. Between two measured taus: the smaller of the two entries (the map
// is not monotone in tau for every rule, so no value between them is safe to interpolate to).
// Below the smallest measured tau (0.5006): that entry scaled by (tau - 1/2) / (0.5006 - 1/2),
// to 0 at tau = 1/2 (not measured; the map's limits shrink as tau -> 1/2). Above the largest
// (1.0): that entry (more viscosity damps more). 0 where the map found no stable velocity at
// all (every moving body is refused).
double stable_body_lattice_velocity(lbm::Collision collision, BounceBack rule, double tau);

// The measured taus, smallest first (for tests and advice).
std::vector<double> coupled_stability_taus();

}  // namespace rwmi::coupling
