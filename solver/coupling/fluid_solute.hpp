#pragma once
// Fluid -> solute coupling: the lattice Boltzmann velocity (SI, on the node grid) as the random
// walk's trilinear velocity sampler (paper Eq. 2 with u interpolated from the LBM nodes).
#include "solver/lbm/lbm_solver.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi::coupling {

// Samples `fluid`'s SI velocity on `grid` (which must have the fluid's cells). Calls
// fluid.velocity_si() once (the solver caches it per step), so call this after each
// LbmSolver::step() and before the solute step; the arrays stay owned by the solver.
LatticeVelocityField lbm_velocity_sampler(lbm::LbmSolver& fluid, const NodeGrid& grid);

}  // namespace rwmi::coupling
