#pragma once
// The random-walk step, paper Eq. 2 (Euler-Maruyama):
//   x(t + dt) = x(t) + u(x(t)) dt + z sqrt(2 D dt),   z ~ N(0, I),
// z from the counter-based Philox generator keyed by (seed, particle id, step), so the result is
// bit-identical for any thread count and any particle order. Then the domain boundaries:
// periodic wrap, exact image reflection (repeated for steps longer than the box), open faces
// remove the particle and count it in the ledger.
#include <cstdint>

#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi {

struct RandomWalkParams {
  double diffusion = 0.0;  // D, m^2/s
  double dt = 0.0;         // s
  std::uint64_t seed = 0;
  // With a lattice sampler, re-sort the particles by lattice cell every `sort_interval` steps
  // (step % sort_interval == 0) so that interpolation reads memory in order; 0 = never.
  int sort_interval = 16;
};

// One step for every particle; `step` is the step number that keys the random numbers (use each
// value once). Records the exits in the ledger
// (ledger.left up, ledger.present down). When particles.tracks_previous(), the
// pre-move positions are left in particles.{x,y,z}_prev (the coupling hook). Counter values
// with bit 63 set are reserved for other rwm draws (sources), so steps must be < 2^63.
// Throws NumericalError (step + 1, the smallest offending particle id) when a new position is
// not finite or too far out to place in the domain (> 1e15 domain lengths); nothing is removed
// then, and a NaN position is never taken for a removal mark.
void random_walk_step(SoluteParticles& particles, const VelocitySampler& sampler,
                      const SoluteDomain& domain, const RandomWalkParams& params,
                      std::uint64_t step, SoluteLedger& ledger);

// Readable scalar reference of the same step (counter_normals3 from solver/common/rng.hpp, one
// particle at a time, no sorting); tests check the fast kernel against it.
void random_walk_step_reference(SoluteParticles& particles, const VelocitySampler& sampler,
                                const SoluteDomain& domain, const RandomWalkParams& params,
                                std::uint64_t step, SoluteLedger& ledger);

// Applies the boundaries of one axis to coordinate q (after the move). Returns -1 when the
// particle stays, or the face index (2 axis or 2 axis + 1) through which it left an open face.
// Periodic: q wrapped into [lo, hi). Reflecting: q -> 2 lo - q or 2 hi - q, repeated until
// inside [lo, hi]. Open: leaving means q < lo or q > hi.
int apply_axis_boundary(double& q, int axis, const SoluteDomain& domain);

// Counting sort of the particles by lattice cell of `grid` (linear node order); ids move with
// the particles.
void sort_by_cell(SoluteParticles& particles, const NodeGrid& grid);

}  // namespace rwmi
