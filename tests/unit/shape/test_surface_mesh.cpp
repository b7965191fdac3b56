// Surface meshes of f = 1: closed, manifold, genus 0, vertices on the surface, volume and area
// against the analytic sphere and the ray-integrated mass properties; posed copies (the
// metaball mesher of solver/shape/surface_mesh.hpp, the one that scenes, imaging and vis use).
#include <gtest/gtest.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>

#include "solver/shape/mass_properties.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MetaballSurface, SphereMeshIsClosedAndOnTheSurface) {
  const Metaball m({Vec3(0.5, 0, 0)}, {4.0});  // radius 2
  const auto mesh = metaball_surface_mesh(m);
  const MeshTopology t = mesh_topology(mesh);
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_EQ(t.euler_characteristic, 2);
  vtkPoints* pts = mesh->GetPoints();
  for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p) {
    double x[3];
    pts->GetPoint(p, x);
    // Points are stored as float32 by vtkFlyingEdges3D: 2 × 2^-24 relative.
    EXPECT_NEAR((Vec3(x[0], x[1], x[2]) - Vec3(0.5, 0, 0)).norm(), 2.0, 4e-7);
  }
  // Inscribed polyhedron with edges ~h = 4/64: volume deficit ~ (h/R)² / 4 ≈ 2.5e-4.
  EXPECT_NEAR(mesh_volume(mesh), 4.0 / 3.0 * kPi * 8.0, 1e-3 * 33.5);
  EXPECT_NEAR(mesh_area(mesh), 4.0 * kPi * 4.0, 1e-3 * 50.3);
}

TEST(MetaballSurface, AsymmetricShapeMatchesMassProperties) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.3, 0.2, -0.1), Vec3(-0.4, 0.9, 0.5)}, {1.0, 0.6, 0.35});
  const auto mesh = metaball_surface_mesh(m, {96, true});
  const MeshTopology t = mesh_topology(mesh);
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_EQ(t.euler_characteristic, 2);  // one connected genus-0 surface
  const double v = compute_mass_properties(m).volume;
  EXPECT_NEAR(mesh_volume(mesh), v, 1e-3 * v);  // outward-oriented: positive
  // Projected vertices lie on f = 1 (float32 storage); the linearly interpolated ones of
  // plain flying edges do not.
  auto max_misfit = [&](vtkPolyData* p) {
    double worst = 0.0;
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
      double x[3];
      p->GetPoints()->GetPoint(i, x);
      worst = std::max(worst, std::abs(m.value(Vec3(x[0], x[1], x[2])) - 1.0));
    }
    return worst;
  };
  EXPECT_LT(max_misfit(mesh), 1e-5);
  EXPECT_GT(max_misfit(metaball_surface_mesh(m, {96, false})), 1e-3);
}

TEST(MetaballSurface, PosedMeshMovesPointsAndKeepsVolume) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.0, 0, 0)}, {0.5, 0.5});
  const auto mesh = metaball_surface_mesh(m, {32, true});
  Pose pose;
  pose.position = Vec3(3, 2, 1);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Vec3(0, 1, 1).normalized()));
  const auto moved = posed_mesh(mesh, pose);
  double a[3], b[3];
  mesh->GetPoints()->GetPoint(7, a);
  moved->GetPoints()->GetPoint(7, b);
  EXPECT_LE((pose.to_world(Vec3(a[0], a[1], a[2])) - Vec3(b[0], b[1], b[2])).norm(), 1e-6);
  EXPECT_NEAR(mesh_volume(moved), mesh_volume(mesh), 1e-6 * mesh_volume(mesh));
}

}  // namespace
}  // namespace rwmi
