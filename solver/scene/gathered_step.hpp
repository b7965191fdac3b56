#pragma once
// The observers of a distributed run (snapshots, movies) run on rank 0 on the whole scene: on
// each step one of them is due, every rank sends rank 0 its block's interior nodes and its solute
// particles, and rank 0 puts them together on the whole grid (a GatheredStep, observer.hpp).
// The cost is the whole fields and all particles through rank 0 on those steps only.
#include "solver/scene/distribution.hpp"
#include "solver/scene/observer.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::scene {

// Collective: every rank calls it; rank 0 gets the step, the others an empty one.
GatheredStep gather_step(Simulation& sim, const Distribution& d);

}  // namespace rwmi::scene
