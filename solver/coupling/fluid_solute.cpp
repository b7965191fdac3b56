#include "solver/coupling/fluid_solute.hpp"

#include <stdexcept>

namespace rwmi::coupling {

LatticeVelocityFieldF lbm_velocity_sampler(lbm::LbmSolver& fluid, const NodeGrid& grid) {
  const auto& cells = fluid.config().cells;
  if (cells[0] != grid.n[0] || cells[1] != grid.n[1] || cells[2] != grid.n[2])
    throw std::logic_error("lbm_velocity_sampler: fluid lattice and solute node grid differ");
  fluid.keep_velocity_field(true);
  const lbm::LbmSolver::VelocityView v = fluid.velocity_field();
  return LatticeVelocityFieldF{grid, v.u[0], v.u[1], v.u[2], v.to_si};
}

}  // namespace rwmi::coupling
