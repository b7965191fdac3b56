#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi {
namespace {

// A node field with values f(node position) for a given function.
template <class T, class F>
struct Field {
  NodeGrid grid;
  std::vector<T> ux, uy, uz;
  Field(const NodeGrid& g, F f) : grid(g) {
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const Vec3 u = f(g.node_position(i, j, k));
          ux.push_back(static_cast<T>(u.x()));
          uy.push_back(static_cast<T>(u.y()));
          uz.push_back(static_cast<T>(u.z()));
        }
  }
  LatticeVelocityFieldT<T> sampler() const { return {grid, ux.data(), uy.data(), uz.data()}; }
};

NodeGrid walls_grid() {
  NodeGrid g;
  g.lo = Vec3(-0.2, 0.1, 0.0);
  g.dx = 0.05;
  g.n = {8, 6, 5};
  return g;
}

Vec3 linear(const Vec3& p) {
  return Vec3(1.0 + 2.0 * p.x() - p.y() + 0.5 * p.z(), -3.0 * p.z() + p.x(), 0.25 + p.y());
}

// Trilinear interpolation reproduces a linear field exactly between the outermost nodes
// (including the last cell [n-2, n-1] on every axis); 1e-13 is rounding of O(1) values.
TEST(LatticeSampler, ReproducesALinearFieldExactlyIncludingTheLastCell) {
  const Field<double, decltype(&linear)> f(walls_grid(), &linear);
  const auto s = f.sampler();
  const Vec3 first = f.grid.node_position(0, 0, 0);
  const Vec3 last = f.grid.node_position(7, 5, 4);
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;  // t = 1 is exactly on the last node
    for (const Vec3& p :
         {Vec3(first + t * (last - first)), Vec3(first.x() + t * (last.x() - first.x()),
                                                 last.y() - 0.3 * t * 0.05, last.z() - 0.01 * t)}) {
      Vec3 u;
      s.sample(p.x(), p.y(), p.z(), u.x(), u.y(), u.z());
      EXPECT_NEAR((u - linear(p)).norm(), 0.0, 1e-13) << p.transpose();
    }
  }
}

// In the half cell between the outermost node and a non-periodic face the value is clamped to
// the nearest node (constant extrapolation; documented in docs/rwm.md).
TEST(LatticeSampler, ClampsToTheOutermostNodeNearNonPeriodicFaces) {
  const Field<double, decltype(&linear)> f(walls_grid(), &linear);
  const auto s = f.sampler();
  const NodeGrid& g = f.grid;
  const double hi_x = g.lo.x() + g.n[0] * g.dx;
  const Vec3 mid = g.node_position(3, 2, 2);
  for (double x : {hi_x, hi_x - 0.2 * g.dx, g.lo.x(), g.lo.x() + 0.3 * g.dx}) {
    const Vec3 p(x, mid.y(), mid.z());
    const int node = x > 0.0 ? 7 : 0;
    Vec3 u;
    s.sample(p.x(), p.y(), p.z(), u.x(), u.y(), u.z());
    EXPECT_NEAR((u - linear(Vec3(g.node_position(node, 2, 2)))).norm(), 0.0, 1e-13);
  }
}

// Across a periodic seam the last node n-1 and node 0 are neighbours: a point a quarter cell
// beyond node n-1 (or a quarter cell before node 0) gets 3/4 of node n-1 and 1/4 of node 0 (or
// the reverse); the float variant reads the same values in single precision.
TEST(LatticeSampler, InterpolatesAcrossPeriodicSeams) {
  NodeGrid g = walls_grid();
  g.periodic = {true, false, true};
  auto wave = [](const Vec3& p) { return Vec3(std::sin(40 * p.x()), p.z(), std::cos(30 * p.z())); };
  const Field<double, decltype(wave)> f(g, wave);
  const Field<float, decltype(wave)> ff(g, wave);
  const double hi_x = g.lo.x() + g.n[0] * g.dx;
  const double hi_z = g.lo.z() + g.n[2] * g.dx;
  const Vec3 mid = g.node_position(3, 2, 2);
  const Vec3 ux_last = wave(g.node_position(7, 2, 2)), ux_first = wave(g.node_position(0, 2, 2));
  struct Case {
    double x, weight_last;
  };
  for (const Case c : {Case{hi_x - 0.25 * g.dx, 0.75}, Case{g.lo.x() + 0.25 * g.dx, 0.25},
                       Case{g.lo.x(), 0.5}, Case{hi_x - 0.5 * g.dx, 1.0}}) {
    Vec3 u, uf;
    f.sampler().sample(c.x, mid.y(), mid.z(), u.x(), u.y(), u.z());
    ff.sampler().sample(c.x, mid.y(), mid.z(), uf.x(), uf.y(), uf.z());
    const Vec3 expect = c.weight_last * ux_last + (1 - c.weight_last) * ux_first;
    EXPECT_NEAR((u - expect).norm(), 0.0, 1e-12) << c.x;
    EXPECT_NEAR((uf - expect).norm(), 0.0, 1e-6) << c.x;  // float storage: ~1e-7 relative
  }
  // Seam on z as well.
  Vec3 u;
  const double z = hi_z - 0.25 * g.dx;
  f.sampler().sample(mid.x(), mid.y(), z, u.x(), u.y(), u.z());
  const Vec3 expect = 0.75 * wave(g.node_position(3, 2, 4)) + 0.25 * wave(g.node_position(3, 2, 0));
  // x = node 3 exactly, so only the z weights matter.
  EXPECT_NEAR((u - expect).norm(), 0.0, 1e-12);
}

// The vectorised block interpolation (used by the step kernel) against the scalar reference
// `sample`, on points all over the box including the half cells at faces and seams, for walls
// and periodic axes, double and float storage. Both evaluate the same weights in a different
// order, so they agree to rounding: 1e-12 for O(1) values.
TEST(LatticeSampler, BlockInterpolationMatchesScalarReference) {
  for (bool periodic : {false, true}) {
    NodeGrid g = walls_grid();
    g.periodic = {periodic, !periodic, periodic};
    auto wave = [](const Vec3& p) {
      return Vec3(std::sin(40 * p.x() + 3 * p.y()), p.z() * p.x(), std::cos(30 * p.z()));
    };
    const Field<double, decltype(wave)> f(g, wave);
    const Field<float, decltype(wave)> ff(g, wave);
    const Vec3 size(g.n[0] * g.dx, g.n[1] * g.dx, g.n[2] * g.dx);
    constexpr int m = 16;
    for (int block = 0; block < 200; ++block) {
      double x[m], y[m], z[m], u[3][m], uf[3][m];
      for (int k = 0; k < m; ++k) {
        // Low-discrepancy points in [lo, hi); every 4th block pushes them to the faces.
        const double a = std::fmod(0.618034 * (block * m + k), 1.0);
        const double b = std::fmod(0.754878 * (block * m + k), 1.0);
        const double c = std::fmod(0.569840 * (block * m + k), 1.0);
        const double squash = block % 4 == 0 ? 0.02 : 1.0;
        x[k] = g.lo.x() + size.x() * (k % 2 ? 1.0 - squash * a : squash * a);
        y[k] = g.lo.y() + size.y() * b;
        z[k] = g.lo.z() + size.z() * (k % 3 ? c : 1.0 - squash * c);
        if (x[k] >= g.lo.x() + size.x()) x[k] = g.lo.x();
      }
      f.sampler().sample_block(x, y, z, m, u[0], u[1], u[2]);
      ff.sampler().sample_block(x, y, z, m, uf[0], uf[1], uf[2]);
      for (int k = 0; k < m; ++k) {
        Vec3 r, rf;
        f.sampler().sample(x[k], y[k], z[k], r.x(), r.y(), r.z());
        ff.sampler().sample(x[k], y[k], z[k], rf.x(), rf.y(), rf.z());
        for (int d = 0; d < 3; ++d) {
          ASSERT_NEAR(u[d][k], r[d], 1e-12) << x[k] << ' ' << y[k] << ' ' << z[k];
          ASSERT_NEAR(uf[d][k], rf[d], 1e-12);
        }
      }
    }
  }
}

TEST(AnalyticSamplers, PoiseuilleAndShearHaveTheirProfiles) {
  const PlanePoiseuille pp{1, 2, -1.0, 3.0, 2.0};
  double ux, uy, uz;
  pp.sample(0.3, 1.0, 0.0, ux, uy, uz);
  EXPECT_DOUBLE_EQ(uz, 2.0);
  EXPECT_EQ(ux, 0.0);
  EXPECT_EQ(uy, 0.0);
  pp.sample(0.3, 0.0, 0.0, ux, uy, uz);  // s = 1/4: 4 * 2 * 1/4 * 3/4
  EXPECT_DOUBLE_EQ(uz, 1.5);
  pp.sample(0.3, -1.0, 0.0, ux, uy, uz);
  EXPECT_EQ(uz, 0.0);
  pp.sample(0.3, 3.5, 0.0, ux, uy, uz);
  EXPECT_EQ(uz, 0.0);
  const UniformShear sh{2, 0, 10.0, 0.5};
  sh.sample(9.0, 9.0, 0.75, ux, uy, uz);
  EXPECT_DOUBLE_EQ(ux, 2.5);
  EXPECT_EQ(uy, 0.0);
  const Vec3 v = velocity_at(VelocitySampler(sh), Vec3(0, 0, 0.25));
  EXPECT_DOUBLE_EQ(v.x(), -2.5);
  EXPECT_FALSE(is_lattice_sampler(VelocitySampler(sh)));
  EXPECT_EQ(velocity_at(VelocitySampler(ConstantFlow{Vec3(1, 2, 3)}), Vec3(5, 5, 5)),
            Vec3(1, 2, 3));
}

}  // namespace
}  // namespace rwmi
