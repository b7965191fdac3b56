// Mesh I/O: a metaball surface mesh written as .vtp and read back keeps its triangles and its
// enclosed volume.
#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include <cstdio>
#include <string>

#include "solver/imaging/mesh_io.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

TEST(MeshIo, VtpRoundTripKeepsTrianglesAndVolume) {
  const Metaball m({Vec3(0, 0, 0), Vec3(1.0, 0, 0)}, {0.5, 0.5});
  Pose pose;
  pose.position = Vec3(3, 2, 1);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Vec3(0, 1, 1).normalized()));
  const auto moved = posed_mesh(metaball_surface_mesh(m, {32, true}), pose);
  const std::string path = ::testing::TempDir() + "/metaball_surface_test.vtp";
  write_surface_mesh(path, moved);
  const auto back = read_surface_mesh(path);
  EXPECT_EQ(back->GetNumberOfPolys(), moved->GetNumberOfPolys());
  // float32 points on a body of size ~2: volume to ~1e-6.
  EXPECT_NEAR(mesh_volume(back), mesh_volume(moved), 1e-6);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rwmi
