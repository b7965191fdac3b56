// Metaball shape: value/gradient/Hessian against the scalar reference and finite differences,
// bounds, crossings (Algorithm 1 and safeguarded Newton), projection, poses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/common/error.hpp"
#include "solver/common/pose.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi {
namespace {

Metaball asymmetric_shape() {
  return Metaball({Vec3(0, 0, 0), Vec3(1.3, 0.2, -0.1), Vec3(-0.4, 0.9, 0.5)}, {1.0, 0.6, 0.35});
}

Metaball forty_point_shape() {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.05, 0.2);
  std::vector<Vec3> c;
  std::vector<double> k;
  for (int i = 0; i < 40; ++i) {
    c.emplace_back(u(gen), u(gen), u(gen));
    k.push_back(w(gen));
  }
  return Metaball(c, k);
}

TEST(Metaball, SinglePointIsSphereOfRadiusSqrtK) {
  const Metaball m({Vec3(1, 2, 3)}, {4.0});
  EXPECT_NEAR(m.value(Vec3(3, 2, 3)), 1.0, 1e-15);  // |x − c| = 2 = √k
  EXPECT_TRUE(m.inside(Vec3(2.9, 2, 3)));
  EXPECT_FALSE(m.inside(Vec3(3.1, 2, 3)));
  // The bound equations are exact for one point.
  EXPECT_NEAR(m.bounding_radius(), 2.0, 1e-12);
  EXPECT_NEAR(m.aabb().lo.x(), -1.0, 1e-12);
  EXPECT_NEAR(m.aabb().hi.z(), 5.0, 1e-12);
}

TEST(Metaball, VectorisedKernelsMatchReference) {
  const Metaball m = forty_point_shape();
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int n = 0; n < 200; ++n) {
    const Vec3 x(u(gen), u(gen), u(gen));
    const ValueGradient vg = m.value_gradient(x);
    const double ref = m.value_reference(x);
    // Only the summation order differs: relative round-off ~ 40 ε.
    EXPECT_NEAR(m.value(x), ref, 1e-13 * ref);
    EXPECT_NEAR(vg.value, ref, 1e-13 * ref);
    const Vec3 gref = m.gradient_reference(x);
    EXPECT_LE((vg.gradient - gref).norm(), 1e-13 * gref.norm() + 1e-300);
  }
}

TEST(Metaball, GradientAndHessianMatchFiniteDifferences) {
  const Metaball m = asymmetric_shape();
  const Vec3 x(0.7, -0.6, 0.4);
  const double h = 1e-5;  // central differences: error ~ h² f''' ~ 1e-9 here
  const Vec3 g = m.gradient(x);
  const Mat3 hess = m.hessian(x);
  for (int a = 0; a < 3; ++a) {
    Vec3 e = Vec3::Zero();
    e[a] = h;
    EXPECT_NEAR(g[a], (m.value(x + e) - m.value(x - e)) / (2 * h), 1e-7);
    const Vec3 dg = (m.gradient(x + e) - m.gradient(x - e)) / (2 * h);
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(hess(b, a), dg[b], 1e-6);
  }
  EXPECT_LE((hess - hess.transpose()).norm(), 1e-12);
}

TEST(Metaball, BoundsContainTheSolid) {
  const Metaball m = asymmetric_shape();
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  int inside = 0;
  for (int n = 0; n < 200000; ++n) {
    const Vec3 x(u(gen), u(gen), u(gen));
    if (!m.inside(x)) continue;
    ++inside;
    EXPECT_LE((x - m.bounding_centre()).norm(), m.bounding_radius());
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(x[a], m.aabb().lo[a]);
      EXPECT_LE(x[a], m.aabb().hi[a]);
    }
  }
  EXPECT_GT(inside, 1000);
  // The bounds are tight along the direction of the dominant point: the solid reaches within
  // 30% of the bounding radius (not a loose "sum of everything" bound).
  const SurfaceProjection far = m.project_to_surface(Vec3(3.0, 0.3, -0.1));
  ASSERT_TRUE(far.converged);
  EXPECT_GT(far.point.x(), m.aabb().hi.x() - 0.3 * m.bounding_radius());
}

TEST(Metaball, BisectionFollowsAlgorithmOne) {
  const Metaball m({Vec3::Zero()}, {1.0});
  const SurfaceCrossing c = m.crossing_bisection(Vec3(2, 0, 0), Vec3(0.5, 0, 0));
  ASSERT_TRUE(c.found);
  EXPECT_LT(std::abs(c.value - 1.0), 1e-3);
  EXPECT_NEAR(c.point.x(), 1.0, 1e-3);  // |f − 1| < 1e-3 ⇒ |r − 1| < 5e-4 for f = 1/r²
  EXPECT_LE(c.iterations, 200);
  // Not a bracket: both ends outside.
  EXPECT_FALSE(m.crossing_bisection(Vec3(2, 0, 0), Vec3(3, 0, 0)).found);
}

TEST(Metaball, NewtonCrossingAgreesAndIsFaster) {
  const Metaball m = forty_point_shape();
  std::mt19937 gen(5);
  std::normal_distribution<double> n(0.0, 1.0);
  int tested = 0, newton_evals = 0, bisection_evals = 0;
  for (int s = 0; s < 300; ++s) {
    const Vec3 dir = Vec3(n(gen), n(gen), n(gen)).normalized();
    const Vec3 out = m.bounding_centre() + 1.01 * m.bounding_radius() * dir;
    const SurfaceCrossing f = m.first_crossing(out, m.centre(0), 64, 1e-10);
    if (!f.found) continue;
    // A short segment across the surface near the crossing.
    const Vec3 a = f.point + 0.07 * dir, b = f.point - 0.03 * dir;  // off-centre
    if (!(m.value(a) < 1.0 && m.value(b) > 1.0)) continue;
    const SurfaceCrossing bi = m.crossing_bisection(a, b, 1e-9);
    const SurfaceCrossing nt = m.crossing_newton(a, b, 1e-9);
    ASSERT_TRUE(bi.found);
    ASSERT_TRUE(nt.found);
    EXPECT_LT(std::abs(nt.value - 1.0), 1e-9);
    // Both lie on the surface on the same short segment: |Δf| < 2e-9 and |∇f| > 0.1 bound
    // their separation; a steep side allows more. Compare through f along the segment.
    EXPECT_NEAR(bi.t, nt.t, 1e-6);
    newton_evals += nt.iterations;
    bisection_evals += bi.iterations;
    ++tested;
  }
  EXPECT_GT(tested, 100);
  EXPECT_LT(newton_evals, bisection_evals / 2);
}

TEST(Metaball, ProjectionLandsOnTheSurfaceAlongTheGradient) {
  const Metaball m({Vec3::Zero()}, {2.0});
  const SurfaceProjection p = m.project_to_surface(Vec3(3, 1, 0));
  ASSERT_TRUE(p.converged);
  EXPECT_NEAR(p.point.norm(), std::sqrt(2.0), 1e-9);
  EXPECT_LT(p.point.normalized().cross(Vec3(3, 1, 0).normalized()).norm(), 1e-9);
  EXPECT_LT(p.iterations, 30);
  const Metaball a = asymmetric_shape();
  const SurfaceProjection q = a.project_to_surface(Vec3(0.2, 0.3, 1.4));
  ASSERT_TRUE(q.converged);
  EXPECT_NEAR(a.value(q.point), 1.0, 1e-10);
}

TEST(Metaball, ScaledAndTransformedShapes) {
  const Metaball m = asymmetric_shape();
  const Vec3 x(0.7, -0.6, 0.4);
  EXPECT_NEAR(m.scaled(2.5).value(2.5 * x), m.value(x), 1e-12);
  Pose pose;
  pose.position = Vec3(1, -2, 3);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Metaball moved = m.transformed(pose);
  EXPECT_NEAR(moved.value(pose.to_world(x)), m.value(x), 1e-12);
  EXPECT_NEAR(value_world(m, pose, pose.to_world(x)), m.value(x), 1e-12);
  const ValueGradient w = value_gradient_world(m, pose, pose.to_world(x));
  EXPECT_LE((w.gradient - moved.gradient(pose.to_world(x))).norm(), 1e-12);
  EXPECT_LE((pose.to_body(pose.to_world(x)) - x).norm(), 1e-14);
  EXPECT_LE((pose.inverse().to_world(pose.to_world(x)) - x).norm(), 1e-14);
  const Aabb box = aabb_world(m, pose);
  EXPECT_TRUE(((pose.to_world(m.centre(0)).array() > box.lo.array()) &&
               (pose.to_world(m.centre(0)).array() < box.hi.array()))
                  .all());
}

TEST(Metaball, RejectsBadInput) {
  EXPECT_THROW(Metaball({}, {}), InputError);
  EXPECT_THROW(Metaball({Vec3::Zero()}, {-1.0}), InputError);
  EXPECT_THROW(Metaball({Vec3::Zero()}, {1.0, 2.0}), InputError);
  EXPECT_THROW(Metaball({Vec3(NAN, 0, 0)}, {1.0}), InputError);
}

}  // namespace
}  // namespace rwmi
