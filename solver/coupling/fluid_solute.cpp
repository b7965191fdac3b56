#include "solver/coupling/fluid_solute.hpp"

#include <stdexcept>

namespace rwmi::coupling {

LatticeVelocityField lbm_velocity_sampler(lbm::LbmSolver& fluid, const NodeGrid& grid) {
  const auto& cells = fluid.config().cells;
  if (cells[0] != grid.n[0] || cells[1] != grid.n[1] || cells[2] != grid.n[2])
    throw std::logic_error("lbm_velocity_sampler: fluid lattice and solute node grid differ");
  const auto& u = fluid.velocity_si();
  return LatticeVelocityField{grid, u[0].data(), u[1].data(), u[2].data()};
}

}  // namespace rwmi::coupling
