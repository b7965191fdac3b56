#pragma once
// Fluid -> solute coupling: the lattice Boltzmann velocity (on the node grid) as the random
// walk's trilinear velocity sampler (paper Eq. 2 with u interpolated from the LBM nodes).
#include "solver/lbm/lbm_solver.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi::coupling {

// Samples `fluid`'s velocity on `grid` (which must have the fluid's cells): the float
// lattice-unit field that the collision kernel writes in the same pass as the step (the
// sampler scales it by dx/dt), so that the hand-off costs no pass over the populations.
// Call it after each LbmSolver::step() and before the solute step: it then samples u(t) of
// the fluid step t -> t + dt just taken, the velocity of Eq. 2's explicit step. The first call
// turns the kernel output on for every later step (keep_velocity_field) and, having no kernel
// output yet, samples the current state, computed by one separate pass. The arrays stay owned
// by the solver and change with its next step.
LatticeVelocityFieldF lbm_velocity_sampler(lbm::LbmSolver& fluid, const NodeGrid& grid);

}  // namespace rwmi::coupling
