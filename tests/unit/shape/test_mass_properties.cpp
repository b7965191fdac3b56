// Mass properties of metaballs: analytic sphere, two-point waist, asymmetric shapes against a
// brute-force voxel count, principal frames.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/shape/mass_properties.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MassProperties, OnePointIsSphereOfRadiusSqrtK) {
  const double k = 2.7, rho = 1800.0;
  const Metaball m({Vec3(0.3, -0.2, 1.1)}, {k});
  const MassProperties p = compute_mass_properties(m, rho);
  const double volume = 4.0 / 3.0 * kPi * std::pow(k, 1.5);  // radius √k
  EXPECT_NEAR(p.volume, volume, 1e-9 * volume);
  EXPECT_NEAR(p.mass, rho * volume, 1e-9 * rho * volume);
  EXPECT_LE((p.centroid - Vec3(0.3, -0.2, 1.1)).norm(), 1e-9);
  const double i_sphere = 0.4 * rho * volume * k;  // (2/5) m R²
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.principal_moments[a], i_sphere, 1e-8 * i_sphere);
  EXPECT_NEAR(p.equivalent_radius(), std::sqrt(k), 1e-9);
}

TEST(MassProperties, OffCentreSphereStaysExact) {
  // Rays from a point that is not the centre: the integrands are still smooth.
  const Metaball m({Vec3(0, 0, 0), Vec3(4, 0, 0)}, {1.0, 1e-12});
  const MassProperties p = compute_mass_properties(m);
  EXPECT_NEAR(p.volume, 4.0 / 3.0 * kPi, 1e-7);
}

TEST(MassProperties, TwoPointWaistRadius) {
  // f(0, ρ, 0) = 2k/(s² + ρ²) = 1 ⇒ ρ = √(2k − s²); connected only if s² < 2k.
  const double k = 1.0, s = 1.2;
  const Metaball m({Vec3(-s, 0, 0), Vec3(s, 0, 0)}, {k, k});
  const double waist = std::sqrt(2 * k - s * s);
  EXPECT_NEAR(m.value(Vec3(0, waist, 0)), 1.0, 1e-14);
  const SurfaceCrossing c = m.crossing_newton(Vec3(0, 2, 0), Vec3(0, 0, 0), 1e-13);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.point.y(), waist, 1e-12);
  // Disconnected: the mid-point is outside when s² > 2k.
  const Metaball apart({Vec3(-1.5, 0, 0), Vec3(1.5, 0, 0)}, {k, k});
  EXPECT_FALSE(apart.inside(Vec3::Zero()));
  EXPECT_TRUE(m.inside(Vec3::Zero()));
  // By symmetry the centroid is the origin and x is a principal axis.
  const MassProperties p = compute_mass_properties(m);
  EXPECT_LE(p.centroid.norm(), 1e-9);
  EXPECT_GT(std::abs(p.principal_axes.col(0).x()), 1.0 - 1e-9);  // smallest moment about x
  // Two disconnected equal points: twice the volume of one point's solid (computed alone).
  const MassProperties pa = compute_mass_properties(apart);
  EXPECT_GT(pa.volume, 2.0 * 4.0 / 3.0 * kPi);  // each blob is fattened by the other one
}

// Brute-force reference: midpoint voxels on an n³ grid over the AABB. The surface cells
// average out; the error is ~1e-4 relative at n = 200 (measured against n = 400).
MassProperties voxel_count(const Metaball& m, int n) {
  const Aabb box = m.aabb();
  const Vec3 h = box.extent() / n;
  const double dv = h.prod();
  double v = 0;
  Vec3 s1 = Vec3::Zero();
  Mat3 s2 = Mat3::Zero();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x = box.lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        if (!m.inside(x)) continue;
        v += dv;
        s1 += dv * x;
        s2 += dv * x * x.transpose();
      }
  MassProperties p;
  p.volume = v;
  p.centroid = s1 / v;
  const Mat3 central = s2 - v * p.centroid * p.centroid.transpose();
  p.inertia = central.trace() * Mat3::Identity() - central;
  return p;
}

TEST(MassProperties, AsymmetricShapeMatchesBruteForce) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.3, 0.2, -0.1), Vec3(-0.4, 0.9, 0.5)}, {1.0, 0.6, 0.35});
  const MassProperties p = compute_mass_properties(m);
  const MassProperties ref = voxel_count(m, 200);
  // Required accuracy 1e-3 relative; the voxel reference itself is good to ~2e-4.
  EXPECT_NEAR(p.volume, ref.volume, 1e-3 * ref.volume);
  const double size = std::cbrt(ref.volume);
  EXPECT_LE((p.centroid - ref.centroid).norm(), 1e-3 * size);
  EXPECT_LE((p.inertia - ref.inertia).norm(), 1e-3 * ref.inertia.norm());
  // Self-convergence of the ray quadrature: doubling the angular resolution changes < 1e-6.
  const MassProperties fine = compute_mass_properties(m, 1.0, {128, 256, 384});
  EXPECT_NEAR(p.volume, fine.volume, 1e-6 * fine.volume);
  EXPECT_LE((p.inertia - fine.inertia).norm(), 1e-6 * fine.inertia.norm());
}

TEST(MassProperties, PrincipalFrameDiagonalisesInertia) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.3, 0.2, -0.1), Vec3(-0.4, 0.9, 0.5)}, {1.0, 0.6, 0.35});
  const PrincipalShape ps = to_principal_frame(m, 2.0);
  const MassProperties q = compute_mass_properties(ps.shape, 2.0);
  EXPECT_LE(q.centroid.norm(), 1e-8);
  const double scale = q.inertia.norm();
  EXPECT_LE(std::abs(q.inertia(0, 1)) + std::abs(q.inertia(0, 2)) + std::abs(q.inertia(1, 2)),
            1e-7 * scale);
  EXPECT_NEAR(q.inertia(0, 0), ps.properties.principal_moments[0], 1e-7 * scale);
  EXPECT_NEAR(q.mass, ps.properties.mass, 1e-8 * q.mass);
  // Mapping back reproduces the input shape's values.
  const Vec3 x(0.4, 0.1, -0.2);
  EXPECT_NEAR(m.value(ps.principal_to_input.to_world(x)), ps.shape.value(x), 1e-10);
}

TEST(MassProperties, ScaledToEquivalentRadius) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.3, 0.2, -0.1)}, {1.0, 0.6});
  const Metaball s = scaled_to_equivalent_radius(m, 5.0);
  EXPECT_NEAR(compute_mass_properties(s).volume, 4.0 / 3.0 * kPi * 125.0, 1e-7 * 523.6);
}

}  // namespace
}  // namespace rwmi
