// The paper's §3.2 release orientation (solver/imaging/release_orientation.hpp): the shape's
// maximum projected area perpendicular to gravity. Asserted for the shipped particles A-C:
// after the rotation the silhouette seen along gravity is the largest one (no other of 120
// directions on the sphere sees a larger one, up to the raster's 0.3 %), it equals A_m, and the
// rotation is the smallest that does it (the A_m direction lands on gravity). For the prolate
// A (two points on x) the A_m direction is perpendicular to x; for the flat B and C it is the
// normal of the control points' plane (z in their files), i.e. the principal axis of the
// largest moment, found exactly by the snap.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solver/imaging/release_orientation.hpp"
#include "solver/imaging/shape_features.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi {
namespace {

Metaball shape_of(const std::string& name) {
  return read_shape_file(std::string(RWMI_DATA_DIR) + "/particles/" + name + ".json").shape;
}

// Largest silhouette area over `n` directions of a Fibonacci sphere.
double largest_area_over_directions(const Metaball& m, int n, int grid) {
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    const Vec3 d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    best = std::max(best, projected_silhouette(m, d, grid).area);
  }
  return best;
}

void expect_broadside(const std::string& name, const Vec3& gravity) {
  const Metaball m = shape_of(name);
  const MassProperties mp = compute_mass_properties(m);
  const ReleaseOrientation r = max_projection_release(m, gravity, mp.principal_axes);
  const Vec3 g = gravity.normalized();
  // Seen along gravity, the rotated shape shows its A_m: the direction in the file frame.
  const Vec3 seen = r.shape_to_world.conjugate() * g;
  EXPECT_NEAR(std::abs(seen.dot(r.projection_direction)), 1.0, 1e-12) << name;
  const double along_gravity = projected_silhouette(m, seen, 96).area;
  EXPECT_NEAR(along_gravity, r.max_projected_area, 1e-9 * along_gravity) << name;
  EXPECT_GE(along_gravity, largest_area_over_directions(m, 120, 96) * (1 - 3e-3)) << name;
  // The smallest rotation: its angle equals the angle between the A_m direction and gravity.
  const double angle = Eigen::AngleAxisd(r.shape_to_world).angle();
  const double between = std::acos(std::min(1.0, std::abs(r.projection_direction.dot(g))));
  EXPECT_NEAR(angle, between, 1e-9) << name;
}

TEST(ReleaseOrientation, ShapesAToCFallBroadside) {
  expect_broadside("A", Vec3(0, 0, -9.81));
  expect_broadside("B", Vec3(0, 0, -9.81));
  expect_broadside("C", Vec3(0, 0, -9.81));
  expect_broadside("B", Vec3(1, -2, 0.5));  // any gravity direction
}

TEST(ReleaseOrientation, DirectionsOfTheShippedShapes) {
  const Metaball a = shape_of("A");
  const ReleaseOrientation ra =
      max_projection_release(a, Vec3(0, 0, -1), compute_mass_properties(a).principal_axes);
  EXPECT_LT(std::abs(ra.projection_direction.x()), 1e-9);  // perpendicular to the long axis
  EXPECT_TRUE(ra.snapped_to_principal_axis);
  for (const char* name : {"B", "C"}) {
    const Metaball m = shape_of(name);
    const ReleaseOrientation r =
        max_projection_release(m, Vec3(0, 0, -1), compute_mass_properties(m).principal_axes);
    EXPECT_GT(std::abs(r.projection_direction.z()), std::cos(3.0 * 3.14159265358979 / 180)) << name;
    EXPECT_TRUE(r.snapped_to_principal_axis) << name;
  }
}

}  // namespace
}  // namespace rwmi
