// The velocity hand-off: the velocity that the collision kernels write in the same pass as the
// step equals compute_moments' velocity of the state they collided, for both AA phases and the
// reference kernel, float and double, with walls, solid nodes and a body force (Guo's F/2
// shift); and the SI fields (velocity_si, density_si) follow every change of the state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "solver/lbm/d3q19.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm {
namespace {

// 9 x 6 x 7 nodes (odd x exercises both odd-phase row ends), periodic in x, no-slip walls in
// y, a no-slip and a moving wall in z, a body force along x and y.
LbmConfig channel(Collision op, Precision precision, Streaming streaming) {
  LbmConfig c;
  c.cells = {9, 6, 7};
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.02;
  c.collision = op;
  c.precision = precision;
  c.streaming = streaming;
  c.body_acceleration = Vec3(2e-4, -1e-4, 0.0);
  c.faces[kYMinus].kind = c.faces[kYPlus].kind = BoundaryKind::kNoSlip;
  c.faces[kZMinus].kind = BoundaryKind::kNoSlip;
  c.faces[kZPlus].kind = BoundaryKind::kMovingWall;
  c.faces[kZPlus].velocity = Vec3(0.03, 0.0, 0.0);
  return c;
}

// Solid nodes: a block in the interior and single nodes at both x row ends (the odd phase's
// wrapped ends are fixed up separately).
std::vector<std::uint8_t> obstacles(const LbmSolver& s) {
  std::vector<std::uint8_t> solid(s.node_count(), 0);
  for (int k = 2; k < 4; ++k)
    for (int j = 2; j < 4; ++j)
      for (int i = 3; i < 6; ++i) solid[s.node_index(i, j, k)] = 1;
  solid[s.node_index(0, 1, 5)] = solid[s.node_index(8, 4, 1)] = 1;
  return solid;
}

void perturb(LbmSolver& s) {
  for (index_t n = 0; n < s.node_count(); ++n)
    for (int i = 0; i < kQ; ++i)
      s.set_population(i, n, s.population(i, n) + 3e-3 * std::sin(0.7 * n + 1.3 * i) * kW[i]);
}

// Kernel velocity (float) against compute_moments (double) of the same state. Double kernel:
// the only difference is the rounding to float, 2^-24 |u|, plus double summation order.
// Float kernel: additionally the float sums of the 19 shifted populations (|h| < 1e-2 here,
// 19 terms: 19 * 2^-24 * 1e-2 ~ 1e-8) and the float division.
double tolerance(Precision p, double u) {
  return p == Precision::kDouble ? 1.2e-7 * std::abs(u) + 1e-14 : 3e-7 * std::abs(u) + 2e-8;
}

void expect_kernel_velocity_matches(Collision op, Precision precision, Streaming streaming) {
  const std::string what = to_string(op) + " " + to_string(precision) +
                           (streaming == Streaming::kFast ? " fast" : " reference");
  auto s = LbmSolver::create(channel(op, precision, streaming));
  s->set_solid(obstacles(*s));
  perturb(*s);
  std::vector<double> rho;
  std::array<std::vector<double>, 3> u;
  double largest = 0;
  for (long step = 0; step < 6; ++step) {  // three even and three odd AA steps
    s->compute_moments(rho, u);
    s->request_velocity_field();
    s->step();
    const LbmSolver::VelocityView v = s->velocity_field();
    ASSERT_EQ(v.state_step, step) << what;
    for (index_t n = 0; n < s->node_count(); ++n)
      for (int a = 0; a < 3; ++a) {
        if (s->solid()[n]) {
          ASSERT_EQ(v.u[a][n], 0.0f) << what << " solid node " << n;
          continue;
        }
        ASSERT_NEAR(v.u[a][n], u[a][n], tolerance(precision, u[a][n]))
            << what << " step " << step << " node " << n << " component " << a;
        largest = std::max(largest, std::abs(u[a][n]));
      }
  }
  EXPECT_GT(largest, 1e-3) << what;  // the comparison saw a real flow, not zeros
}

TEST(VelocityField, KernelVelocityEqualsComputeMomentsInBothPhasesAndPrecisions) {
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized})
    for (Precision p : {Precision::kFloat, Precision::kDouble})
      for (Streaming st : {Streaming::kFast, Streaming::kReference})
        expect_kernel_velocity_matches(op, p, st);
}

// compute_moments (row-wise slots) against the readable definition through population(i, n),
// in both AA phases: the same sums in the same order, so equal bit for bit.
TEST(VelocityField, ComputeMomentsEqualsThePopulationSumsExactly) {
  for (Precision p : {Precision::kFloat, Precision::kDouble}) {
    auto s = LbmSolver::create(channel(Collision::kRegularized, p, Streaming::kFast));
    s->set_solid(obstacles(*s));
    perturb(*s);
    std::vector<double> rho;
    std::array<std::vector<double>, 3> u;
    for (int step = 0; step < 2; ++step, s->step()) {
      s->compute_moments(rho, u);
      for (index_t n = 0; n < s->node_count(); ++n) {
        if (s->solid()[n]) continue;
        double r = 0, j[3] = {0, 0, 0};
        for (int i = 0; i < kQ; ++i) {
          const double f = s->population(i, n);
          r += f;
          for (int a = 0; a < 3; ++a) j[a] += kE[i][a] * f;
        }
        ASSERT_EQ(rho[n], r) << "node " << n << " step " << step;
        const Vec3 force = s->config().body_acceleration;  // units 1: lattice = SI
        for (int a = 0; a < 3; ++a)
          ASSERT_EQ(u[a][n], (j[a] + 0.5 * force[a]) / r) << "node " << n << " component " << a;
      }
    }
  }
}

TEST(VelocityField, OffByDefaultAndOneStepPerRequest) {
  auto s = LbmSolver::create(channel(Collision::kTrt, Precision::kDouble, Streaming::kFast));
  perturb(*s);
  s->step();
  // Not requested: the field is computed now, from the current state.
  EXPECT_EQ(s->velocity_field().state_step, 1);
  s->request_velocity_field();
  s->step();
  EXPECT_EQ(s->velocity_field().state_step, 1);  // written by the kernel of step 1 -> 2
  s->step();                                     // request consumed: not written
  EXPECT_EQ(s->velocity_field().state_step, 3);
  s->keep_velocity_field(true);
  s->run(2);
  EXPECT_EQ(s->velocity_field().state_step, 4);
}

// Defect (issue 10, part 7): the SI fields were cached by step count only, so changing the
// state between steps left them stale.
TEST(VelocityField, SiFieldsFollowEveryMutation) {
  LbmConfig c = channel(Collision::kTrt, Precision::kDouble, Streaming::kFast);
  c.units = Units{1e-3, 1e-3, 1000.0};  // 1 lattice velocity = 1 m/s, rho0 = 1000 kg/m^3
  c.viscosity = 2e-5;                   // lattice 0.02 as in channel()
  c.body_acceleration = Vec3::Zero();   // moments of an equilibrium are then exact
  auto s = LbmSolver::create(c);
  s->step();  // odd step count: population slots are the swapped ones
  const index_t n = s->node_index(4, 2, 3);
  ASSERT_LT(std::abs(s->velocity_si()[0][n]), 1e-3);  // cached now: a fluid nearly at rest
  s->set_equilibrium(n, 1.02, Vec3(0.04, -0.01, 0.02));
  EXPECT_NEAR(s->density_si()[n], 1020.0, 1e-9);
  EXPECT_NEAR(s->velocity_si()[0][n], 0.04, 1e-12);
  EXPECT_NEAR(s->velocity_si()[2][n], 0.02, 1e-12);
  s->set_population(0, n, s->population(0, n) + 0.01);
  EXPECT_NEAR(s->density_si()[n], 1030.0, 1e-9);
  std::vector<std::uint8_t> solid(s->node_count(), 0);
  solid[n] = 1;
  s->set_solid(solid);
  EXPECT_EQ(s->density_si()[n], 1000.0);  // solid nodes report rho0 and zero velocity
  EXPECT_EQ(s->velocity_si()[0][n], 0.0);
}

}  // namespace
}  // namespace rwmi::lbm
