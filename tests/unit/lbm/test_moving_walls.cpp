// Particle links (boundary_links.hpp) as walls at an arbitrary distance q: plane Couette flow
// between a wall at rest and a moving wall, each placed off the lattice by links only. The
// interpolated rules reproduce a linear profile exactly (Bouzidi et al. 2001 by construction;
// the paper's Eqs. 23-25 interpolate velocities linearly and take the non-equilibrium part,
// constant in a linear flow, from the fluid node), so the steady profile must be the analytic
// line through the two wall positions to round-off; halfway bounce-back puts both walls at
// q = 1/2 whatever q says. Also: the fast and reference kernels agree with every rule, and a
// wall at rest in fluid at rest feels exactly no force (rest populations subtracted).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "solver/common/error.hpp"
#include "solver/lbm/d3q19.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "tests/unit/lbm/lbm_test_helpers.hpp"

namespace rwmi::lbm {
namespace {

constexpr int kNz = 12;  // nodes k = 1..10 fluid; k = 0 and 11 behind the walls

LbmConfig channel(Collision op, Streaming streaming) {
  LbmConfig c;
  c.cells = {3, 2, kNz};
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.1;  // tau = 0.8
  c.collision = op;
  c.streaming = streaming;
  c.precision = Precision::kDouble;
  return c;
}

// Links from the first and last fluid layers into the two walls: the bottom wall at rest at
// z = 1 - q_bottom, the top wall at z = 10 + q_top moving at u_top (node centres at z = k).
std::vector<LinkGroup> walls(const LbmSolver& s, LinkRule rule, double q_bottom, double q_top,
                             const Vec3& u_top) {
  std::vector<LinkGroup> g(2);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i)
      for (int d = 1; d < kQ; ++d) {
        BoundaryLink l;
        l.dir = d;
        l.rule = rule;
        if (kE[d][2] == -1) {
          l.node = s.node_index(i, j, 1);
          l.q = q_bottom;
          g[0].links.push_back(l);
        } else if (kE[d][2] == 1) {
          l.node = s.node_index(i, j, kNz - 2);
          l.q = q_top;
          l.wall_velocity = u_top;
          g[1].links.push_back(l);
        }
      }
  return g;
}

// Largest deviation of the steady u_x from the line through (z_b, 0) and (z_t, U), over U.
double couette_error(LinkRule rule, double qb, double qt, Collision op) {
  auto s = LbmSolver::create(channel(op, Streaming::kFast));
  const double u = 0.01;
  s->set_link_groups(walls(*s, rule, qb, qt, Vec3(u, 0, 0)));
  s->run(8000);  // ~ 8 diffusion times H^2 / nu
  const double zb = 1.0 - qb, zt = kNz - 2 + qt;
  double worst = 0.0;
  for (int k = 1; k <= kNz - 2; ++k) {
    double rho;
    Vec3 v;
    s->moments(s->node_index(1, 1, k), rho, v);
    worst = std::max(worst, std::abs(v.x() - u * (k - zb) / (zt - zb)) / u);
  }
  return worst;
}

TEST(MovingWalls, InterpolatedRulesAreExactForCouetteFlowAtAnyQ) {
  for (Collision op : {Collision::kTrt, Collision::kBgk, Collision::kRegularized})
    for (LinkRule rule : {LinkRule::kVelocityInterpolated, LinkRule::kInterpolated})
      for (const auto& q : {std::pair{0.3, 0.7}, std::pair{0.8, 0.15}, std::pair{0.5, 1.0}})
        EXPECT_LT(couette_error(rule, q.first, q.second, op), 1e-9)
            << "rule " << static_cast<int>(rule) << " q " << q.first << ", " << q.second;
}

TEST(MovingWalls, HalfwayBounceBackIgnoresQ) {
  // Both walls at q = 1/2 instead of 0.3 and 0.7: the profile is off by O(0.2 / H).
  const double err = couette_error(LinkRule::kBounceBack, 0.3, 0.7, Collision::kTrt);
  EXPECT_GT(err, 1e-3);
  EXPECT_LT(couette_error(LinkRule::kBounceBack, 0.5, 0.5, Collision::kTrt), 1e-9);
}

// The fast path writes a link's values during the gather where x - e_d is fluid and through the
// two-phase buffers otherwise (writes_in_gather); the reference path always uses the buffers.
// With every third link stripped of its second node, both forms act in one step.
TEST(MovingWalls, FastEqualsReferenceForEveryRule) {
  for (LinkRule rule :
       {LinkRule::kVelocityInterpolated, LinkRule::kInterpolated, LinkRule::kBounceBack})
    for (bool mixed : {false, true}) {
      std::unique_ptr<LbmSolver> s[2];
      for (int v = 0; v < 2; ++v) {
        LbmConfig c = channel(Collision::kTrt, v == 0 ? Streaming::kFast : Streaming::kReference);
        c.body_acceleration = Vec3(1e-5, 2e-6, 0);
        s[v] = LbmSolver::create(c);
        auto g = walls(*s[v], rule, 0.35, 0.6, Vec3(0.01, -0.004, 0));
        for (auto& l : g[0].links) l.arm = Vec3(0.5, 1.0, -2.0);
        if (mixed)
          for (auto& group : g)
            for (std::size_t k = 0; k < group.links.size(); k += 3)
              group.links[k].second_node = false;
        s[v]->set_link_groups(g);
      }
      for (int step = 0; step < 25; ++step) {
        s[0]->step();
        s[1]->step();
      }
      const double worst = testing::largest_population_difference(*s[0], *s[1]);
      EXPECT_LT(worst, 1e-13) << static_cast<int>(rule);
      for (int g = 0; g < 2; ++g) {
        EXPECT_LT((s[0]->link_momentum()[g] - s[1]->link_momentum()[g]).norm(), 1e-13);
        EXPECT_LT((s[0]->link_torque()[g] - s[1]->link_torque()[g]).norm(), 1e-13);
      }
      // The torque of a group is the sum of arm x dp: with one arm for all its links, arm x F.
      const Vec3 arm_cross_force = Vec3(0.5, 1.0, -2.0).cross(s[0]->link_momentum()[0]);
      EXPECT_LT((s[0]->link_torque()[0] - arm_cross_force).norm(), 1e-15);
    }
}

TEST(MovingWalls, WallAtRestInFluidAtRestFeelsNoForce) {
  for (LinkRule rule : {LinkRule::kVelocityInterpolated, LinkRule::kInterpolated}) {
    auto s = LbmSolver::create(channel(Collision::kTrt, Streaming::kFast));
    s->set_link_groups(walls(*s, rule, 0.3, 0.6, Vec3::Zero()));
    s->run(5);
    EXPECT_EQ(s->link_momentum()[0].norm(), 0.0);
    EXPECT_EQ(s->link_momentum()[1].norm(), 0.0);
  }
}

// The in-place form (the coupling's): links edited in the solver's own groups, then committed.
TEST(MovingWalls, CommittedLinksActAndABadOneClearsThem) {
  auto s = LbmSolver::create(channel(Collision::kTrt, Streaming::kFast));
  s->particle_link_groups() = walls(*s, LinkRule::kInterpolated, 0.3, 0.6, Vec3(0.01, 0, 0));
  s->commit_link_groups();
  ASSERT_EQ(s->link_groups().size(), 2u);
  s->run(2);
  EXPECT_LT(s->link_momentum()[1].x(), 0.0);  // the moving top wall drags the fluid
  s->particle_link_groups()[0].links[5].dir = 19;
  EXPECT_THROW(s->commit_link_groups(), InputError);
  EXPECT_TRUE(s->link_groups().empty());
  s->run(1);
  EXPECT_TRUE(s->link_momentum().empty());
}

// The coupling's parallel form: each link prepared as it is built, then committed without the
// checking pass; the same completed links and the same flow as the checked commit, for the two
// rules the coupling uses (velocity_interpolated also reads the moments table).
TEST(MovingWalls, PreparedLinksAreTheCheckedCommitsLinks) {
  for (LinkRule rule : {LinkRule::kVelocityInterpolated, LinkRule::kInterpolated}) {
    auto checked = LbmSolver::create(channel(Collision::kTrt, Streaming::kFast));
    auto prepared = LbmSolver::create(channel(Collision::kTrt, Streaming::kFast));
    checked->particle_link_groups() = walls(*checked, rule, 0.3, 0.6, Vec3(0.01, 0, 0));
    checked->commit_link_groups();
    prepared->particle_link_groups() = walls(*prepared, rule, 0.3, 0.6, Vec3(0.01, 0, 0));
    for (LinkGroup& g : prepared->particle_link_groups())
      for (BoundaryLink& l : g.links) ASSERT_TRUE(prepared->prepare_particle_link(l));
    prepared->commit_prepared_link_groups();
    const auto &a = checked->link_groups(), &b = prepared->link_groups();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t g = 0; g < a.size(); ++g) {
      ASSERT_EQ(a[g].links.size(), b[g].links.size());
      for (std::size_t k = 0; k < a[g].links.size(); ++k) {
        EXPECT_EQ(a[g].links[k].back, b[g].links[k].back);
        EXPECT_EQ(a[g].links[k].partner, b[g].links[k].partner);
        EXPECT_EQ(a[g].links[k].minus, b[g].links[k].minus);
        EXPECT_EQ(a[g].links[k].moment_node, b[g].links[k].moment_node);
        EXPECT_EQ(a[g].links[k].moment_back, b[g].links[k].moment_back);
      }
    }
    checked->run(4);
    prepared->run(4);
    for (std::size_t g = 0; g < 2; ++g)
      EXPECT_EQ(checked->link_momentum()[g], prepared->link_momentum()[g]);
    BoundaryLink bad = b[0].links[0];
    bad.dir = 19;
    EXPECT_FALSE(prepared->prepare_particle_link(bad));
  }
}

TEST(MovingWalls, BadLinkIsRefusedAndTheOldLinksStay) {
  auto s = LbmSolver::create(channel(Collision::kTrt, Streaming::kFast));
  s->set_link_groups(walls(*s, LinkRule::kInterpolated, 0.3, 0.6, Vec3(0.01, 0, 0)));
  auto bad = walls(*s, LinkRule::kInterpolated, 0.3, 0.6, Vec3(0.01, 0, 0));
  bad[1].links[3].q = 0.0;  // q must be in (0, 1]
  try {
    s->set_link_groups(bad);
    FAIL() << "q = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coupling.links"), std::string::npos) << e.what();
  }
  s->run(2);  // the old links still act: the moving top wall drags the fluid
  EXPECT_LT(s->link_momentum()[1].x(), 0.0);
}

}  // namespace
}  // namespace rwmi::lbm
