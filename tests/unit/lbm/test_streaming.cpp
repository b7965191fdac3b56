// The in-place AA kernel (fast path) and the two-lattice reference kernel must produce the
// same populations, step after step, for every operator and boundary kind.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/lbm/d3q19.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "tests/unit/lbm/lbm_test_helpers.hpp"

namespace rwmi::lbm {
namespace {

BoundaryLink moving_link(index_t node, int dir, double q, const Vec3& wall_velocity) {
  BoundaryLink l;
  l.node = node;
  l.dir = dir;
  l.q = q;
  l.wall_velocity = wall_velocity;
  return l;
}

LbmConfig base_config(Collision op, Precision precision) {
  LbmConfig c;
  c.cells = {9, 6, 7};  // odd and even sizes, x short enough to exercise both row ends
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.02;
  c.collision = op;
  c.precision = precision;
  return c;
}

// Deterministic non-equilibrium perturbation so that every population differs.
void perturb(LbmSolver& s) {
  for (index_t n = 0; n < s.node_count(); ++n)
    for (int i = 0; i < kQ; ++i)
      s.set_population(i, n, s.population(i, n) + 2e-3 * std::sin(0.7 * n + 1.3 * i) * kW[i]);
}

// Runs both paths side by side and returns the largest population difference seen at any of
// the checked steps (odd and even step counts, so both AA phases are compared).
double max_difference(LbmConfig c, const std::vector<std::uint8_t>* solid, long steps) {
  c.streaming = Streaming::kFast;
  auto fast = LbmSolver::create(c);
  c.streaming = Streaming::kReference;
  auto ref = LbmSolver::create(c);
  if (solid) {
    fast->set_solid(*solid);
    ref->set_solid(*solid);
  }
  perturb(*fast);
  perturb(*ref);
  double worst = 0;
  for (long s = 1; s <= steps; ++s) {
    fast->step();
    ref->step();
    if (s % 7 != 0 && s != steps && s != steps - 1) continue;
    worst = std::max(worst, testing::largest_population_difference(*fast, *ref));
  }
  for (int f = 0; f < 7; ++f)
    worst =
        std::max(worst, (fast->wall_momentum()[f] - ref->wall_momentum()[f]).cwiseAbs().maxCoeff());
  return worst;
}

// Same arithmetic in both paths; only vectorised versus scalar fused multiply-add contraction
// can differ, so agreement is at rounding level of the storage precision.
constexpr double kDoubleTol = 1e-13, kFloatTol = 1e-5;

TEST(Streaming, FastEqualsReferencePeriodicAllOperators) {
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized}) {
    LbmConfig c = base_config(op, Precision::kDouble);
    c.body_acceleration = Vec3(1e-5, 2e-6, -3e-6);
    EXPECT_LT(max_difference(c, nullptr, 60), kDoubleTol) << to_string(op);
  }
}

TEST(Streaming, FastEqualsReferenceWithWallsInletOutletAndSmagorinsky) {
  LbmConfig c = base_config(Collision::kTrt, Precision::kDouble);
  c.faces[0].kind = BoundaryKind::kVelocityInlet;
  c.faces[0].velocity = Vec3(0.02, 0.0, 0.0);
  c.faces[1].kind = BoundaryKind::kPressureOutlet;
  c.faces[2].kind = c.faces[3].kind = BoundaryKind::kNoSlip;
  c.faces[5].kind = BoundaryKind::kMovingWall;
  c.faces[5].velocity = Vec3(0.03, 0.01, 0.0);
  c.faces[4].kind = BoundaryKind::kNoSlip;
  c.smagorinsky = 0.15;
  EXPECT_LT(max_difference(c, nullptr, 60), kDoubleTol);
  c.collision = Collision::kRegularized;
  EXPECT_LT(max_difference(c, nullptr, 60), kDoubleTol);
}

TEST(Streaming, FastEqualsReferenceWithSolidNodesFloat) {
  LbmConfig c = base_config(Collision::kBgk, Precision::kFloat);
  c.faces[4].kind = c.faces[5].kind = BoundaryKind::kNoSlip;
  c.body_acceleration = Vec3(1e-5, 0, 0);
  std::vector<std::uint8_t> solid(9 * 6 * 7, 0);
  for (int k = 2; k < 5; ++k)
    for (int j = 1; j < 3; ++j)
      for (int i = 0; i < 3; ++i) solid[i + 9 * (j + 6 * k)] = 1;  // touches the x seam
  EXPECT_LT(max_difference(c, &solid, 40), kFloatTol);
}

// Rows long enough for the vectorised x loop (16 floats or 8 doubles per vector, plus the
// remainder loop) with solid nodes scattered through them, so that the masked (blend) form of
// the AA kernels is compared node by node with the reference in both phases.
TEST(Streaming, FastEqualsReferenceWithScatteredSolidsInLongRows) {
  for (Precision precision : {Precision::kFloat, Precision::kDouble}) {
    for (Collision op : {Collision::kTrt, Collision::kRegularized}) {
      LbmConfig c = base_config(op, precision);
      c.cells = {37, 4, 3};
      c.body_acceleration = Vec3(1e-5, -2e-6, 0);
      std::vector<std::uint8_t> solid(37 * 4 * 3, 0);
      for (std::size_t n = 0; n < solid.size(); ++n) solid[n] = (n * 7) % 11 == 0;  // ~9 %
      solid[0] = solid[36] = 1;  // both row ends (the x-wrapped nodes of the odd step)
      const double tol = precision == Precision::kFloat ? kFloatTol : kDoubleTol;
      EXPECT_LT(max_difference(c, &solid, 30), tol) << to_string(op);
    }
  }
}

// Degenerate rows: N_x = 1 (every node is both row ends) and N_x = 2 (no interior), as used by
// the quasi-1D validation cases.
TEST(Streaming, FastEqualsReferenceForOneAndTwoNodeRows) {
  for (int nx : {1, 2}) {
    LbmConfig c = base_config(Collision::kTrt, Precision::kDouble);
    c.cells = {nx, 5, 6};
    c.faces[4].kind = BoundaryKind::kNoSlip;
    c.faces[5].kind = BoundaryKind::kMovingWall;
    c.faces[5].velocity = Vec3(0.02, 0.01, 0.0);
    EXPECT_LT(max_difference(c, nullptr, 30), kDoubleTol) << "N_x = " << nx;
  }
}

TEST(Streaming, ParticleLinksAgreeAndReportMomentum) {
  for (Streaming scheme : {Streaming::kFast, Streaming::kReference}) {
    LbmConfig c = base_config(Collision::kTrt, Precision::kDouble);
    c.streaming = scheme;
    auto s = LbmSolver::create(c);
    // A plane of links in direction +x from the nodes at i = 4 (wall between i = 4 and 5)
    // with q = 0.3, moving along y: a thin moving plate seen from one side.
    LinkGroup g;
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 6; ++j)
        for (int d = 1; d < kQ; ++d)
          if (kE[d][0] == 1)
            g.links.push_back(moving_link(s->node_index(4, j, k), d, 0.3, Vec3(0, 0.01, 0)));
    s->set_link_groups({g});
    s->run(3);
    // The plate drags the fluid along +y, so the fluid pushes the plate towards -y.
    EXPECT_LT(s->link_momentum()[0].y(), 0.0);
    EXPECT_TRUE(std::isfinite(s->link_momentum()[0].x()));
  }
}

TEST(Streaming, FastEqualsReferenceWithParticleLinks) {
  LbmConfig c = base_config(Collision::kRegularized, Precision::kDouble);
  std::unique_ptr<LbmSolver> s[2];
  for (int v = 0; v < 2; ++v) {
    c.streaming = v == 0 ? Streaming::kFast : Streaming::kReference;
    s[v] = LbmSolver::create(c);
    LinkGroup g;
    for (int k = 0; k < 7; ++k)
      for (int d = 1; d < kQ; ++d)
        if (kE[d][1] == 1)
          g.links.push_back(
              moving_link(s[v]->node_index(3, 2, k), d, 0.2 + 0.1 * k, Vec3(0.01, 0, 0.005)));
    s[v]->set_link_groups({g});
    perturb(*s[v]);
  }
  for (int step = 0; step < 25; ++step) {
    s[0]->step();
    s[1]->step();
  }
  const double worst = testing::largest_population_difference(*s[0], *s[1]);
  EXPECT_LT(worst, kDoubleTol);
  EXPECT_LT((s[0]->link_momentum()[0] - s[1]->link_momentum()[0]).norm(), kDoubleTol);
}

}  // namespace
}  // namespace rwmi::lbm
