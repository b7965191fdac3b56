// The LBM -> random-walk adapter: the sampler reads the float lattice-unit velocity that the
// collision kernel wrote during the step and scales it to SI; it samples the same SI velocity
// as trilinear interpolation of velocity_si() of the state that step collided (the hand-off
// before the kernel wrote it).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/common/rng.hpp"
#include "solver/coupling/fluid_solute.hpp"
#include "solver/lbm/d3q19.hpp"

namespace rwmi {
namespace {

NodeGrid grid_of(const lbm::LbmConfig& c) {
  NodeGrid grid;
  grid.dx = c.units.dx;
  grid.n = c.cells;
  for (int a = 0; a < 3; ++a) grid.periodic[a] = c.periodic(a);
  return grid;
}

TEST(FluidSolute, SamplerWrapsTheSolverVelocity) {
  lbm::LbmConfig c;
  c.cells = {4, 4, 4};
  c.units.dx = 1e-3;
  c.units.dt = 2e-3;  // 1 lattice velocity = 0.5 m/s
  c.viscosity = 5e-5;
  c.initial_velocity = Vec3(0.02, -0.01, 0.005);
  auto fluid = lbm::LbmSolver::create(c);
  NodeGrid grid = grid_of(c);
  const LatticeVelocityFieldF f = coupling::lbm_velocity_sampler(*fluid, grid);
  EXPECT_EQ(f.ux, fluid->velocity_field().u[0]);  // no copy
  EXPECT_DOUBLE_EQ(f.to_si, 0.5);
  // A uniform initial flow in a periodic box stays uniform: exact up to float rounding
  // (2^-24 of 0.02 m/s).
  const Vec3 u = velocity_at(VelocitySampler(f), Vec3(1.3e-3, 2.7e-3, 0.2e-3));
  EXPECT_NEAR((u - c.initial_velocity).norm(), 0.0, 3e-9);
  grid.n = {4, 4, 5};
  EXPECT_THROW(coupling::lbm_velocity_sampler(*fluid, grid), std::logic_error);
}

// A forced channel with walls and a solid block: after each step the new sampler (kernel
// field) and the old one (velocity_si of the state before the step, double SI arrays) give
// the same SI velocity at random points, within float rounding of |u| (2^-24, and the float
// field's own rounding, 2^-24 |u| per node: 3e-7 relative with margin).
TEST(FluidSolute, KernelFieldSamplesAsVelocitySiDid) {
  lbm::LbmConfig c;
  c.cells = {10, 8, 6};
  c.units = Units{2e-3, 4e-3, 1000.0};  // 1 lattice velocity = 0.5 m/s
  c.viscosity = 0.05 * 4e-6 / 4e-3;     // lattice 0.05
  c.collision = lbm::Collision::kRegularized;
  c.body_acceleration = Vec3(0.5 * 2e-3 / (4e-3 * 4e-3) * 1e-4, 0.0, 0.0);  // lattice 1e-4
  c.faces[kZMinus].kind = c.faces[kZPlus].kind = lbm::BoundaryKind::kNoSlip;
  auto fluid = lbm::LbmSolver::create(c);
  std::vector<std::uint8_t> solid(fluid->node_count(), 0);
  for (int i = 4; i < 6; ++i) solid[fluid->node_index(i, 3, 2)] = 1;
  fluid->set_solid(solid);
  const NodeGrid grid = grid_of(c);
  coupling::lbm_velocity_sampler(*fluid, grid);  // first call: turns the kernel output on
  double largest = 0;
  for (int step = 0; step < 40; ++step) {
    const std::array<std::vector<double>, 3> before = fluid->velocity_si();
    const LatticeVelocityField old{grid, before[0].data(), before[1].data(), before[2].data()};
    fluid->step();
    const LatticeVelocityFieldF now = coupling::lbm_velocity_sampler(*fluid, grid);
    ASSERT_EQ(fluid->velocity_field().state_step, step);
    for (int k = 0; k < 20; ++k) {
      const auto w = philox_words(7, static_cast<std::uint64_t>(step), k);
      const Vec3 p(0.02 * unit_closed_open(w[0]), 0.016 * unit_closed_open(w[1]),
                   0.012 * unit_closed_open(w[2]));
      const Vec3 a = velocity_at(VelocitySampler(old), p), b = velocity_at(VelocitySampler(now), p);
      EXPECT_NEAR((a - b).norm(), 0.0, 3e-7 * a.norm() + 1e-12) << "step " << step;
      largest = std::max(largest, a.norm());
    }
  }
  EXPECT_GT(largest, 1e-4);  // the flow started (m/s)
}

}  // namespace
}  // namespace rwmi
