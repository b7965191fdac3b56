// The LBM -> random-walk adapter: the sampler reads the solver's own SI velocity arrays, and
// trilinear sampling at a node returns that node's velocity.
#include <gtest/gtest.h>

#include "solver/coupling/fluid_solute.hpp"

namespace rwmi {
namespace {

TEST(FluidSolute, SamplerWrapsTheSolverVelocity) {
  lbm::LbmConfig c;
  c.cells = {4, 4, 4};
  c.units.dx = 1e-3;
  c.units.dt = 1e-3;  // 1 lattice velocity = 1 m/s
  c.viscosity = 1e-4;
  c.initial_velocity = Vec3(0.02, -0.01, 0.005);
  auto fluid = lbm::LbmSolver::create(c);
  NodeGrid grid;
  grid.dx = 1e-3;
  grid.n = {4, 4, 4};
  grid.periodic = {true, true, true};
  const LatticeVelocityField f = coupling::lbm_velocity_sampler(*fluid, grid);
  EXPECT_EQ(f.ux, fluid->velocity_si()[0].data());  // no copy
  // A uniform initial flow in a periodic box stays uniform: exact up to round-off.
  const Vec3 u = velocity_at(VelocitySampler(f), Vec3(1.3e-3, 2.7e-3, 0.2e-3));
  EXPECT_NEAR((u - c.initial_velocity).norm(), 0.0, 1e-12);
  grid.n = {4, 4, 5};
  EXPECT_THROW(coupling::lbm_velocity_sampler(*fluid, grid), std::logic_error);
}

}  // namespace
}  // namespace rwmi
