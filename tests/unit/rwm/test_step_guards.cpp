// Guards of the solute step (DESIGN.md "Failure"): a non-finite position is reported every
// step as a blow-up (NumericalError, exit 3) and never taken for a removal mark; a step so long
// that the periodic wrap cannot place it ends the same way instead of looping (../shared/repro
// bad-input hang_velocity_1e30, hang_diffusion_1e60); the lattice sampler indexes nodes in 64
// bits.
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "solver/common/error.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi {
namespace {

SoluteDomain open_x_domain() {
  SoluteDomain d;
  d.faces = {FaceBoundary::kOpen,       FaceBoundary::kOpen,       FaceBoundary::kReflecting,
             FaceBoundary::kReflecting, FaceBoundary::kReflecting, FaceBoundary::kReflecting};
  return d;
}

TEST(StepGuards, NonFinitePositionIsReportedNotRemoved) {
  const SoluteDomain d = open_x_domain();
  for (bool reference : {false, true}) {
    SoluteParticles p;
    p.push_back(Vec3(0.5, 0.5, 0.5), 0);
    p.push_back(Vec3(0.999999, 0.5, 0.5), 1);  // leaves through x_max this step
    p.push_back(Vec3(0.5, std::numeric_limits<double>::quiet_NaN(), 0.5), 7);
    SoluteLedger ledger;
    ledger.record_injected(p.size());
    const ConstantFlow flow{Vec3(10.0, 0, 0)};
    const RandomWalkParams params{0.0, 1e-3, 1, 0};
    try {
      if (reference)
        random_walk_step_reference(p, flow, d, params, 4, ledger);
      else
        random_walk_step(p, flow, d, params, 4, ledger);
      ADD_FAILURE() << "a NaN position passed the step";
    } catch (const NumericalError& e) {
      EXPECT_EQ(e.step(), 5);  // step 4 keys the random numbers of the 5th step
      EXPECT_NE(std::string(e.what()).find("solute particle id 7"), std::string::npos) << e.what();
    }
    // Before the guard, the NaN particle was deleted along with the one that left, with no
    // ledger entry: now nothing is removed before the error.
    EXPECT_EQ(p.size(), 3u) << reference;
  }
}

TEST(StepGuards, RemovalMarkIsNotAnArithmeticNaN) {
  SoluteParticles p;
  p.push_back(Vec3(0.1, 0.1, 0.1), 0);
  p.push_back(Vec3(0.2, 0.2, 0.2), 1);
  p.mark_for_removal(1);
  EXPECT_TRUE(SoluteParticles::is_marked(p.x[1]));
  EXPECT_TRUE(std::isnan(p.x[1]));
  const double zero = 0.0;
  EXPECT_FALSE(SoluteParticles::is_marked(zero / zero));
  EXPECT_FALSE(SoluteParticles::is_marked(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(SoluteParticles::is_marked(std::numeric_limits<double>::infinity()));
  p.x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.remove_marked(), 1u);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.id[0], 0u);
}

TEST(StepGuards, HugeStepEndsAsBlowUpNotHang) {
  SoluteDomain periodic;  // all periodic, unit cube
  periodic.hi = Vec3::Constant(0.01);
  SoluteDomain walls = open_x_domain();
  walls.faces[0] = walls.faces[1] = FaceBoundary::kReflecting;
  for (const SoluteDomain& d : {periodic, walls}) {
    for (const RandomWalkParams& params :
         {RandomWalkParams{0.0, 1e-3, 1, 0}, RandomWalkParams{1e60, 1e-3, 1, 0}}) {
      SoluteParticles p;
      for (std::uint64_t i = 0; i < 100; ++i) p.push_back(d.lo + 0.5 * (d.hi - d.lo), i);
      SoluteLedger ledger;
      ledger.record_injected(p.size());
      const ConstantFlow flow{Vec3(params.diffusion > 0 ? 0.0 : 1e30, 0, 0)};
      EXPECT_THROW(random_walk_step(p, flow, d, params, 1, ledger), NumericalError);
    }
  }
  // A long but meaningful step still wraps exactly: 10.25 periods.
  SoluteParticles p;
  p.push_back(Vec3(0.005, 0.005, 0.005), 0);
  SoluteLedger ledger;
  ledger.record_injected(1);
  random_walk_step(p, ConstantFlow{Vec3(0.1025 / 1e-3, 0, 0)}, periodic,
                   RandomWalkParams{0.0, 1e-3, 1, 0}, 1, ledger);
  EXPECT_NEAR(p.x[0], 0.0075, 1e-12);
}

// Lattice of 2048 x 2048 x 1024 = 2^32 nodes (float components, 16 GiB each, mapped without
// backing: only the pages the test touches are ever allocated). A point near the top of the
// lattice has node indices beyond 2^31; with int arithmetic they wrapped negative.
TEST(StepGuards, SampleBlockIndexesBeyondTwoToThe31) {
  NodeGrid grid;
  grid.dx = 1.0;
  grid.n = {2048, 2048, 1024};
  const std::size_t nodes = grid.node_count();
  ASSERT_GT(nodes, std::size_t{1} << 31);
  const std::size_t bytes = nodes * sizeof(float);
  float* field[3];
  for (auto& f : field) {
    void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (m == MAP_FAILED) GTEST_SKIP() << "cannot map 16 GiB of address space";
    f = static_cast<float*>(m);
  }
  // Linear field u_x = i + 2 j + 3 k on the 8 nodes around (1000.5, 2000.5, 1000.5): the
  // trilinear interpolation reproduces it exactly.
  const int i0 = 1000, j0 = 2000, k0 = 1000;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const std::size_t n = grid.linear_index(i0 + di, j0 + dj, k0 + dk);
        ASSERT_GT(n, std::size_t{1} << 31);
        field[0][n] = static_cast<float>((i0 + di) + 2 * (j0 + dj) + 3 * (k0 + dk));
        field[1][n] = 1.0f;
        field[2][n] = -2.0f;
      }
  const LatticeVelocityFieldF sampler{grid, field[0], field[1], field[2], 1.0};
  // Node (i, j, k) sits at i + 0.5: the point 0.25 cells past node (i0, j0, k0).
  double x[2] = {i0 + 0.75, i0 + 1.25}, y[2] = {j0 + 0.75, j0 + 1.0}, z[2] = {k0 + 0.75, k0 + 1.5};
  double vx[2], vy[2], vz[2];
  sampler.sample_block(x, y, z, 2, vx, vy, vz);
  for (int k = 0; k < 2; ++k) {
    const double gi = x[k] - 0.5, gj = y[k] - 0.5, gk = z[k] - 0.5;
    EXPECT_NEAR(vx[k], gi + 2 * gj + 3 * gk, 1e-9 * vx[k]) << k;
    EXPECT_DOUBLE_EQ(vy[k], 1.0);
    EXPECT_DOUBLE_EQ(vz[k], -2.0);
    double sx, sy, sz;
    sampler.sample(x[k], y[k], z[k], sx, sy, sz);
    EXPECT_DOUBLE_EQ(sx, vx[k]);
  }
  for (auto& f : field) munmap(f, bytes);
}

}  // namespace
}  // namespace rwmi
