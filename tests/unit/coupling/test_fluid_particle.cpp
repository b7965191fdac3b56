// The fluid-particle coupling's mapping and links (fluid_particle.hpp), in lattice units:
//   - every link of a sphere: its fluid node outside, its solid node inside, q the ray-sphere
//     intersection, u_w the rigid velocity at the wall point, and no link missing;
//   - the incremental update (only swept nodes, q started from the last update's) gives the
//     same node map and links as mapping the bodies afresh at the same poses, step after step, for
//     a moving and turning body of shape A crossing a periodic face; and the map matches f >= 1 at
//     node centres;
//   - a node inside two touching bodies stays solid when one of them moves away;
//   - forces are bit-identical on one and two threads (an exact sum over the links);
//   - the classification of many bodies, apart and in close pairs, is the same on 1 and 2
//     threads;
//   - links carried over where nothing changed nearby equal the full visit of every solid node;
//   - the two-step average of the hydrodynamic force (numerics.hydro_force_average).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "solver/common/parallel.hpp"
#include "solver/coupling/fluid_particle.hpp"
#include "solver/lbm/d3q19.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::coupling {
namespace {

lbm::LbmConfig box(std::array<int, 3> n) {
  lbm::LbmConfig c;
  c.cells = n;
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.05;
  c.collision = lbm::Collision::kTrt;
  c.expected_velocity = 0.05;
  return c;
}

// One body whose centre of mass is `centre`; shape_centre is that point in the shape frame.
void add_body(BodyKinematics& k, const Vec3& centre, const Eigen::Quaterniond& q,
              const Vec3& shape_centre, bool moves) {
  Pose p;
  p.orientation = q;
  p.position = centre - q * shape_centre;
  k.pose.push_back(p);
  k.shape.push_back(0);
  k.centre.push_back(centre);
  k.velocity.push_back(Vec3(0.01, -0.004, 0.002));
  k.angular_velocity.push_back(Vec3(0.0, 0.001, 0.003));
  k.moves.push_back(moves ? 1 : 0);
}

TEST(FluidParticle, SphereLinksAreTheRaySphereIntersections) {
  const double a = 4.3;
  const std::vector<Metaball> shapes{Metaball({Vec3::Zero()}, {a * a})};
  auto fluid = lbm::LbmSolver::create(box({16, 16, 16}));
  FluidParticleCoupling cp(shapes, *fluid, FluidParticleParams{});
  const Vec3 c(7.9, 8.3, 8.05);
  BodyKinematics kin;
  add_body(kin, c, Eigen::Quaterniond::Identity(), Vec3::Zero(), false);
  cp.update(kin);
  // Expected: every (fluid node, direction) whose neighbour is inside the sphere.
  std::size_t expected = 0;
  for (index_t n = 0; n < fluid->node_count(); ++n) {
    const Vec3 xf(n % 16 + 0.5, (n / 16) % 16 + 0.5, n / 256 + 0.5);
    if ((xf - c).norm() < a) continue;
    for (int d = 1; d < lbm::kQ; ++d)
      expected += (xf + Vec3(lbm::kE[d][0], lbm::kE[d][1], lbm::kE[d][2]) - c).norm() < a;
  }
  ASSERT_EQ(cp.links()[0].links.size(), expected);
  double worst_q = 0.0, worst_u = 0.0;
  for (const lbm::BoundaryLink& l : cp.links()[0].links) {
    const index_t n = l.node;
    const Vec3 xf(n % 16 + 0.5, (n / 16) % 16 + 0.5, n / 256 + 0.5);
    const Vec3 e(lbm::kE[l.dir][0], lbm::kE[l.dir][1], lbm::kE[l.dir][2]);
    ASSERT_GE((xf - c).norm(), a);
    ASSERT_LT((xf + e - c).norm(), a);
    // |xf + t e - c| = a: the root in (0, 1].
    const Vec3 r = xf - c;
    const double A = e.squaredNorm(), B = 2 * r.dot(e), C = r.squaredNorm() - a * a;
    const double t = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);
    worst_q = std::max(worst_q, std::abs(l.q - t));
    const Vec3 xw = xf + t * e;
    const Vec3 uw = kin.velocity[0] + kin.angular_velocity[0].cross(xw - c);
    worst_u = std::max(worst_u, (l.wall_velocity - uw).norm());
    EXPECT_LT((l.arm - (xw - c)).norm(), 1e-4);
  }
  // Newton to |f - 1| < 1e-7 (or a last step below 1e-5): |dq| = 1e-7 / |df/dq|, and df/dq
  // = grad f . e is ~2/a = 0.47 on a normal link but down to ~0.01 on a nearly tangent one.
  EXPECT_LT(worst_q, 1e-5);
  EXPECT_LT(worst_u, 1e-7);
  EXPECT_EQ(cp.mismatches(kin), 0u);
}

std::vector<Metaball> shape_a(double radius) {
  const Metaball a = read_shape_file(std::string(RWMI_DATA_DIR) + "/particles/A.json").shape;
  return {scaled_to_equivalent_radius(a, radius)};
}

// A moving, turning body crossing the periodic x faces: incremental == afresh, every step.
TEST(FluidParticle, IncrementalMappingEqualsMappingAfresh) {
  const std::vector<Metaball> shapes = shape_a(4.0);
  const lbm::LbmConfig c = box({20, 18, 16});
  auto fluid = lbm::LbmSolver::create(c);
  FluidParticleCoupling cp(shapes, *fluid, FluidParticleParams{});
  const Vec3 sc = shapes[0].bounding_centre();
  Vec3 centre(15.2, 9.1, 8.3);
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  std::uint64_t covered = 0, uncovered = 0;
  for (int step = 0; step < 40; ++step) {
    BodyKinematics kin;
    add_body(kin, centre, q, sc, true);
    cp.update(kin);
    covered += step > 0 ? cp.stats().covered : 0;
    uncovered += cp.stats().uncovered;
    auto fresh_fluid = lbm::LbmSolver::create(c);
    FluidParticleCoupling fresh(shapes, *fresh_fluid, FluidParticleParams{});
    fresh.update(kin);
    ASSERT_EQ(cp.node_owner(), fresh.node_owner()) << "step " << step;
    ASSERT_EQ(cp.links()[0].links.size(), fresh.links()[0].links.size()) << "step " << step;
    for (std::size_t l = 0; l < cp.links()[0].links.size(); ++l) {
      const auto &x = cp.links()[0].links[l], &y = fresh.links()[0].links[l];
      ASSERT_EQ(x.node, y.node);
      ASSERT_EQ(x.dir, y.dir);
      // q: Newton from the last update's q (accepted after a step below 1e-2 on links within
      // 75 degrees of the normal: error ~1.5 s^2 / (a cos^2) <= 6e-4 at a = 4 nodes) vs from the
      // end values (to |f - 1| < 1e-7).
      ASSERT_NEAR(x.q, y.q, 6e-4);
      ASSERT_EQ(x.second_node, y.second_node);
    }
    ASSERT_EQ(cp.mismatches(kin), 0u) << "step " << step;
    centre += Vec3(0.37, 0.05, -0.02);  // crosses x = 20 (periodic) near step 13
    q = (Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Vec3::UnitY())) * q).normalized();
  }
  EXPECT_GT(covered, 100u);  // the body swept ~ 15 cells
  EXPECT_GT(uncovered, 100u);
}

// Two overlapping spheres: the shared nodes stay solid when the first one leaves.
TEST(FluidParticle, NodeInsideTwoBodiesStaysSolidWhenOneLeaves) {
  const std::vector<Metaball> shapes{Metaball({Vec3::Zero()}, {9.0})};  // radius 3
  auto fluid = lbm::LbmSolver::create(box({24, 14, 14}));
  FluidParticleCoupling cp(shapes, *fluid, FluidParticleParams{});
  BodyKinematics kin;
  add_body(kin, Vec3(10.0, 7.0, 7.0), Eigen::Quaterniond::Identity(), Vec3::Zero(), true);
  add_body(kin, Vec3(14.5, 7.0, 7.0), Eigen::Quaterniond::Identity(), Vec3::Zero(), true);
  cp.update(kin);
  ASSERT_EQ(cp.mismatches(kin), 0u);
  for (int step = 0; step < 10; ++step) {
    kin.centre[0].x() -= 0.5;
    kin.pose[0].position.x() -= 0.5;
    cp.update(kin);
    ASSERT_EQ(cp.mismatches(kin), 0u) << "step " << step;
  }
}

// A large body moving through the fluid on one and on two threads: the same forces, bit for
// bit. Its links are more than the lattice's serial threshold (detail::kSerialLinks = 8192), so
// two threads split them between chunks; the force is an exact sum (ExactSum), whatever the
// chunks -- the property that also makes a distributed run's bodies those of one rank.
TEST(FluidParticle, ForcesAreTheSameBitsOnAnyThreadCount) {
  const std::vector<Metaball> shapes = shape_a(16.0);
  std::vector<Vec3> force[2], torque[2];
  for (int run = 0; run < 2; ++run) {
    const ScopedThreadCount threads(run + 1);
    auto fluid = lbm::LbmSolver::create(box({48, 48, 48}));
    FluidParticleCoupling cp(shapes, *fluid, FluidParticleParams{});
    BodyKinematics kin;
    add_body(kin, Vec3(24.0, 24.0, 24.0), Eigen::Quaterniond::Identity(),
             shapes[0].bounding_centre(), true);
    for (int step = 0; step < 12; ++step) {
      cp.update(kin);
      EXPECT_GT(cp.stats().links, 8192u);
      fluid->step();
      cp.forces(force[run], torque[run]);
      kin.centre[0] += kin.velocity[0];
      kin.pose[0].position += kin.velocity[0];
    }
    EXPECT_GT(force[run][0].norm(), 0.0);
  }
  EXPECT_EQ(force[0][0], force[1][0]);
  EXPECT_EQ(torque[0][0], torque[1][0]);
}

// Many moving, turning bodies, some far apart and some in close pairs (whose swept boxes
// overlap, so their classification is applied in body order), on one and on two threads: the
// same node map and links, bit for bit, every step, and the map matches f >= 1.
TEST(FluidParticle, ParallelClassificationEqualsOneThread) {
  const std::vector<Metaball> shapes = shape_a(3.0);
  const Vec3 sc = shapes[0].bounding_centre();
  auto bodies_at = [&](int step) {
    BodyKinematics kin;
    for (int b = 0; b < 12; ++b) {
      // Four bodies alone at y = 10 and four close pairs (6 nodes apart in z) at y = 30, all
      // 20 nodes apart in x and y: 2.5 bounding radii, apart; the pairs' boxes overlap.
      const bool paired = b >= 4;
      const int slot = paired ? (b - 4) / 2 : b;
      const Vec3 base(10.0 + 20.0 * slot, paired ? 30.0 : 10.0, paired && b % 2 ? 19.0 : 13.0);
      const Vec3 centre = base + step * Vec3(0.31, -0.17, 0.23);
      const Eigen::Quaterniond q(
          Eigen::AngleAxisd(0.3 * b + 0.07 * step, Vec3(1, b, 2).normalized()));
      add_body(kin, centre, q, sc, true);
    }
    return kin;
  };
  std::unique_ptr<lbm::LbmSolver> fluid[2];
  std::unique_ptr<FluidParticleCoupling> cp[2];
  for (int t = 0; t < 2; ++t) {
    fluid[t] = lbm::LbmSolver::create(box({80, 40, 32}));
    cp[t] = std::make_unique<FluidParticleCoupling>(shapes, *fluid[t], FluidParticleParams{});
  }
  std::uint64_t changes = 0;
  for (int step = 0; step < 12; ++step) {
    const BodyKinematics kin = bodies_at(step);
    for (int t = 0; t < 2; ++t) {
      const ScopedThreadCount threads(t + 1);
      cp[t]->update(kin);
    }
    ASSERT_EQ(cp[0]->node_owner(), cp[1]->node_owner()) << "step " << step;
    EXPECT_EQ(cp[0]->stats().covered, cp[1]->stats().covered);
    EXPECT_EQ(cp[0]->stats().uncovered, cp[1]->stats().uncovered);
    changes += cp[1]->stats().covered + cp[1]->stats().uncovered;
    for (std::size_t b = 0; b < kin.size(); ++b) {
      const auto &x = cp[0]->links()[b].links, &y = cp[1]->links()[b].links;
      ASSERT_EQ(x.size(), y.size()) << "step " << step << " body " << b;
      for (std::size_t l = 0; l < x.size(); ++l) {
        ASSERT_EQ(x[l].node, y[l].node);
        ASSERT_EQ(x[l].dir, y[l].dir);
        ASSERT_EQ(x[l].q, y[l].q);
        ASSERT_EQ(x[l].back, y[l].back);
      }
    }
    ASSERT_EQ(cp[1]->mismatches(kin), 0u) << "step " << step;
  }
  EXPECT_LT(shapes[0].bounding_radius(), 8.0);  // the spacing above: apart and close
  EXPECT_GT(changes, 1000u);                    // 12 bodies swept ~4 nodes each
}

// Links carried over where no owner changed within two nodes (incremental_links; an isolated
// body's built in the classification loop from its own changes) against the reference that
// visits every solid node's 18 neighbours: moving, turning bodies of shape A, isolated and in
// close pairs, two of them crossing a periodic face, and one at rest next to a moving one
// (rebuilt when a change comes near it): the same links, bit for bit (node, dir, q, wall
// velocity, arm, second node), and the same metaball evaluations, every step.
TEST(FluidParticle, IncrementalLinksEqualTheFullVisit) {
  std::vector<Metaball> shapes = shape_a(3.0);
  // A dumbbell with a waist about one node deep (f = 1.24 at its middle): its concave surface
  // has fluid nodes between two solid ones, where a change two nodes away matters.
  shapes.push_back(Metaball({Vec3(-2.2, 0.0, 0.0), Vec3(2.2, 0.0, 0.0)}, {3.0, 3.0}));
  const Vec3 sc = shapes[0].bounding_centre();
  auto bodies_at = [&](int step) {
    BodyKinematics kin;
    for (int b = 0; b < 9; ++b) {
      const bool paired = b >= 4 && b < 8;
      const int slot = paired ? (b - 4) / 2 : b;
      Vec3 base(10.0 + 20.0 * slot, paired ? 30.0 : 10.0, paired && b % 2 ? 19.0 : 13.0);
      if (b == 0) base.x() = 0.6;                 // crosses the periodic face x = 0
      if (b == 3) base.y() = 39.4;                // and y = 40
      if (b == 8) base = Vec3(50.0, 30.0, 25.5);  // at rest, next to the pair at x = 50
      // The speeds of the paper's cases (a few hundredths of a node per step), and one body
      // ten times faster.
      const Vec3 drift = b == 0   ? Vec3(-0.05, 0.01, 0.0)
                         : b == 3 ? Vec3(0.0, 0.04, 0.01)
                         : b == 5 ? Vec3(0.31, -0.17, 0.23)
                                  : Vec3(0.031, -0.017, 0.023);
      const Vec3 centre = base + (b == 8 ? 0 : step) * drift;
      const Eigen::Quaterniond q(
          Eigen::AngleAxisd(0.3 * b + (b == 8 ? 0.0 : 0.004 * step), Vec3(1, b, 2).normalized()));
      const bool dumbbell = b == 1 || b == 2;  // alone, turning faster
      const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.05 * step, Vec3(0.3, 1, 0.5).normalized()));
      add_body(kin, centre, dumbbell ? turn * q : q, dumbbell ? Vec3::Zero() : sc, b != 8);
      if (dumbbell) kin.shape.back() = 1;
    }
    return kin;
  };
  std::unique_ptr<lbm::LbmSolver> fluid[2];
  std::unique_ptr<FluidParticleCoupling> cp[2];
  for (int t = 0; t < 2; ++t) {
    FluidParticleParams params;
    params.incremental_links = t == 1;
    fluid[t] = lbm::LbmSolver::create(box({80, 40, 32}));
    cp[t] = std::make_unique<FluidParticleCoupling>(shapes, *fluid[t], params);
  }
  std::uint64_t carried = 0, links = 0;
  for (int step = 0; step < 14; ++step) {
    const BodyKinematics kin = bodies_at(step);
    for (int t = 0; t < 2; ++t) cp[t]->update(kin);
    ASSERT_EQ(cp[0]->node_owner(), cp[1]->node_owner()) << "step " << step;
    EXPECT_EQ(cp[0]->stats().f_evaluations, cp[1]->stats().f_evaluations) << "step " << step;
    EXPECT_EQ(cp[0]->stats().links_carried, 0u);
    carried += cp[1]->stats().links_carried;
    links += cp[1]->stats().links;
    for (std::size_t b = 0; b < kin.size(); ++b) {
      const auto &x = cp[0]->links()[b].links, &y = cp[1]->links()[b].links;
      ASSERT_EQ(x.size(), y.size()) << "step " << step << " body " << b;
      for (std::size_t l = 0; l < x.size(); ++l) {
        ASSERT_EQ(x[l].node, y[l].node) << "step " << step << " body " << b << " link " << l;
        ASSERT_EQ(x[l].dir, y[l].dir);
        ASSERT_EQ(x[l].q, y[l].q);
        ASSERT_EQ(x[l].wall_velocity, y[l].wall_velocity);
        ASSERT_EQ(x[l].arm, y[l].arm);
        ASSERT_EQ(x[l].back, y[l].back);
        ASSERT_EQ(x[l].second_node, y[l].second_node);
      }
    }
    ASSERT_EQ(cp[1]->mismatches(kin), 0u) << "step " << step;
  }
  // Both paths taken: most links carried over, and the rest found by the full visit.
  EXPECT_GT(carried, links / 4);
  EXPECT_LT(carried, links);
}

// The first step passes the raw value; then each step gives (now + previous) / 2 of the raw
// values: a period-2 alternation about a mean averages to the mean exactly, a linear ramp to
// its value half a step back.
TEST(FluidParticle, TwoStepAverageRemovesThePeriodTwoPart) {
  std::vector<Vec3> previous;
  const Vec3 mean(1.0, -2.0, 0.5), ring(0.25, 0.75, -1.0);
  for (int n = 0; n < 6; ++n) {
    const Vec3 raw = mean + (n % 2 == 0 ? 1.0 : -1.0) * ring;
    std::vector<Vec3> now = {raw, Vec3(n, 2.0 * n, -n)};
    average_with_previous(now, previous);
    ASSERT_EQ(previous.size(), 2u);
    EXPECT_EQ(previous[0], raw);  // the raw value is kept, not the average
    if (n == 0) {
      EXPECT_EQ(now[0], raw);
      EXPECT_EQ(now[1], Vec3::Zero());
    } else {
      EXPECT_EQ(now[0], mean);  // binary fractions: exact
      EXPECT_EQ(now[1], Vec3(n - 0.5, 2.0 * n - 1.0, 0.5 - n));
    }
  }
}

}  // namespace
}  // namespace rwmi::coupling
