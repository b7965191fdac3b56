#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "solver/rwm/concentration.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace rwmi {
namespace {

// Particles everywhere in the box, including on faces, corners and the half cells next to the
// faces, where the periodic wrap or the fold-back matters.
SoluteParticles awkward_cloud(const SoluteDomain& d) {
  SoluteParticles p;
  add_uniform_box(p, d.lo, d.hi, 20000, 0, 11);
  std::uint64_t id = p.size();
  for (double fx : {0.0, 1e-9, 0.01, 0.5, 0.99, 1.0 - 1e-12})
    for (double fy : {0.0, 0.005, 0.995})
      for (double fz : {0.0, 0.02, 0.98}) {
        const Vec3 q = d.lo + Vec3(fx, fy, fz).cwiseProduct(d.hi - d.lo);
        p.push_back(q, id++);
      }
  return p;
}

double total(const std::vector<double>& c) {
  return std::accumulate(c.begin(), c.end(), 0.0);
}

// Eq. 16: sum over nodes of C dx^3 = N m_s. Nearest node: integer counts, exact. Cloud in cell:
// each particle's 8 weights sum to 1 up to rounding, so the total is exact to ~N eps; 1e-12
// relative.
TEST(Concentration, BothSchemesConserveMassWithWallsAndPeriodicAxes) {
  for (FaceBoundary kind : {FaceBoundary::kPeriodic, FaceBoundary::kReflecting}) {
    SoluteDomain d = make_box_domain(Vec3(-0.1, 0.0, 0.2), Vec3(0.1, 0.3, 0.5), kind);
    d.faces[kZMinus] = d.faces[kZPlus] =
        kind == FaceBoundary::kPeriodic ? FaceBoundary::kReflecting : FaceBoundary::kPeriodic;
    const NodeGrid g = node_grid_for(d, 0.02);
    ASSERT_EQ(g.n[0], 10);
    ASSERT_EQ(g.n[1], 15);
    const SoluteParticles p = awkward_cloud(d);
    const double m = 2.5e-9, cell = g.dx * g.dx * g.dx;
    std::vector<std::uint32_t> counts;
    count_per_node(p, g, counts);
    EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}), p.size());
    std::vector<double> c;
    bin_concentration(p, m, g, Binning::kNearestNode, c);
    EXPECT_NEAR(total(c) * cell, p.size() * m, 1e-12 * p.size() * m);
    bin_concentration(p, m, g, Binning::kCloudInCell, c);
    EXPECT_NEAR(total(c) * cell, p.size() * m, 1e-12 * p.size() * m);
    for (double v : c) EXPECT_GE(v, 0.0);
  }
}

// One particle a quarter cell inside the low x face: cloud in cell gives 3/4 to node 0 and 1/4
// to node n-1 on a periodic axis, everything to node 0 next to a wall; nearest node gives it
// to node 0 in both cases.
TEST(Concentration, CloudInCellWrapsAtSeamsAndFoldsAtWalls) {
  for (bool periodic : {true, false}) {
    NodeGrid g;
    g.lo = Vec3(0, 0, 0);
    g.dx = 1.0;
    g.n = {4, 3, 3};
    g.periodic = {periodic, false, false};
    SoluteParticles p;
    p.push_back(Vec3(0.25, 1.5, 1.5), 0);  // y, z at node 1 exactly
    std::vector<double> c;
    bin_concentration(p, 1.0, g, Binning::kCloudInCell, c);
    EXPECT_DOUBLE_EQ(c[g.linear_index(0, 1, 1)], periodic ? 0.75 : 1.0);
    EXPECT_DOUBLE_EQ(c[g.linear_index(3, 1, 1)], periodic ? 0.25 : 0.0);
    EXPECT_DOUBLE_EQ(total(c), 1.0);
    bin_concentration(p, 1.0, g, Binning::kNearestNode, c);
    EXPECT_DOUBLE_EQ(c[g.linear_index(0, 1, 1)], 1.0);
  }
}

TEST(Concentration, NearestNodeIsCountTimesMassOverCellVolume) {
  NodeGrid g;
  g.lo = Vec3(0, 0, 0);
  g.dx = 0.5;
  g.n = {2, 2, 2};
  SoluteParticles p;
  p.push_back(Vec3(0.1, 0.1, 0.1), 0);
  p.push_back(Vec3(0.4, 0.2, 0.3), 1);
  p.push_back(Vec3(0.9, 0.6, 0.7), 2);
  std::vector<double> c;
  bin_concentration(p, 3.0, g, Binning::kNearestNode, c);
  EXPECT_DOUBLE_EQ(c[g.linear_index(0, 0, 0)], 2 * 3.0 / 0.125);
  EXPECT_DOUBLE_EQ(c[g.linear_index(1, 1, 1)], 3.0 / 0.125);
}

}  // namespace
}  // namespace rwmi
