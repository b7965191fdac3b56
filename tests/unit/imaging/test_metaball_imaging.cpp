// Metaball-Imaging: a synthetic metaball mesh is recovered, and the Stanford bunny (real scan,
// data/meshes/bunny.ply) is reconstructed with <= 40 control points to a mean surface error
// <= 2% of the volume-equivalent diameter and a volume error <= 3% (issue acceptance); the
// scanned stone E34 (data/meshes/E34.ply) gives particle D with 16 points.
#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include <cstdio>
#include <string>

#include "solver/imaging/mesh_io.hpp"
#include "solver/imaging/metaball_imaging.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

TEST(MetaballImaging, RecoversASyntheticMetaball) {
  const Metaball truth({Vec3(-1.0, 0, 0), Vec3(1.0, 0.3, 0)}, {1.2, 0.9});
  const auto mesh = metaball_surface_mesh(truth, {48, true});
  ImagingOptions opt;
  opt.control_points = 4;
  opt.surface_samples = 1500;
  opt.interior_grid = 24;
  const ImagingResult r = metaball_imaging(mesh, opt);
  std::printf("synthetic: mean %.3f%%  max %.3f%%  volume %.3f%%\n", 100 * r.mean_distance,
              100 * r.max_distance, 100 * r.volume_error());
  EXPECT_LT(r.mean_distance, 0.01);
  EXPECT_LT(r.volume_error(), 0.01);
}

TEST(MetaballImaging, StanfordBunnyWithFortyPoints) {
  const auto mesh = read_surface_mesh(std::string(RWMI_DATA_DIR) + "/meshes/bunny.ply");
  MeshRepair repair;
  const auto closed = repair_surface_mesh(mesh, &repair);
  ASSERT_EQ(repair.boundary_edges_after, 0);
  ImagingOptions opt;
  opt.control_points = 40;
  // 1500 surface samples (~9 per fitted parameter) fit as well as the default 3000 (mean 1.79%
  // vs 1.93% of D_eq) in ~3.6 s instead of ~14 s CPU; the errors are still measured on 1500
  // samples of each surface, both ways.
  opt.surface_samples = 1500;
  const ImagingResult r = metaball_imaging(closed, opt);
  std::printf("bunny: %zu points  mean %.3f%%  max %.3f%%  volume %.3f%% of D_eq %.4g\n",
              r.shape.size(), 100 * r.mean_distance, 100 * r.max_distance, 100 * r.volume_error(),
              r.equivalent_diameter);
  EXPECT_LE(r.shape.size(), 40u);
  EXPECT_LE(r.mean_distance, 0.02);
  EXPECT_LE(r.volume_error(), 0.03);
}

TEST(MetaballImaging, StanfordBunnyWithEightPointsKeepsItsVolume) {
  // Few points: dropping detached points removes a sizeable share of the volume, which the
  // final common weight factor must be free to restore (it was capped at ±20%, which left 8.6%).
  const auto closed = repair_surface_mesh(
      read_surface_mesh(std::string(RWMI_DATA_DIR) + "/meshes/bunny.ply"), nullptr);
  ImagingOptions opt;
  opt.control_points = 8;
  opt.surface_samples = 1000;
  const ImagingResult r = metaball_imaging(closed, opt);
  std::printf("bunny, 8 requested: %zu points  mean %.3f%%  max %.3f%%  volume %.3f%%\n",
              r.shape.size(), 100 * r.mean_distance, 100 * r.max_distance, 100 * r.volume_error());
  EXPECT_LE(r.shape.size(), 8u);
  // The volume correction bisects the weight factor to 30 halvings on the coarse quadrature
  // (~1e-3); 3% is the volume tolerance.
  EXPECT_LE(r.volume_error(), 0.03);
}

TEST(MetaballImaging, ScannedStoneE34IsParticleD) {
  // data/particles/D.json is `rwmi image data/meshes/E34.ply --points 16 --radius 5` (default
  // 3000 samples): 16 points kept, mean 1.34 %, max 5.88 %, volume 0.08 % (docs/shapes.md).
  const auto closed = repair_surface_mesh(
      read_surface_mesh(std::string(RWMI_DATA_DIR) + "/meshes/E34.ply"), nullptr);
  ImagingOptions opt;
  opt.control_points = 16;
  const ImagingResult r = metaball_imaging(closed, opt);
  std::printf("stone E34, 16 requested: %zu points  mean %.3f%%  max %.3f%%  volume %.3f%%\n",
              r.shape.size(), 100 * r.mean_distance, 100 * r.max_distance, 100 * r.volume_error());
  EXPECT_EQ(r.shape.size(), 16u);
  EXPECT_LE(r.mean_distance, 0.015);
  EXPECT_LE(r.max_distance, 0.07);
  EXPECT_LE(r.volume_error(), 0.005);
}

}  // namespace
}  // namespace rwmi
