// SnapshotRenderer: in-situ wrapping (no copy), files and index, poses, slices.
#include <gtest/gtest.h>
#include <vtkImageData.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "solver/shape/surface_mesh.hpp"
#include "vis/snapshot.hpp"

using namespace rwmi;
namespace fs = std::filesystem;

namespace {

vis::GridGeometry small_grid() {
  return {{16, 16, 16}, Vec3::Zero(), 0.01 / 16};
}

std::vector<double> gaussian(const vis::GridGeometry& g, const Vec3& x0, double width) {
  std::vector<double> c(g.node_count());
  for (int k = 0; k < g.cells[2]; ++k)
    for (int j = 0; j < g.cells[1]; ++j)
      for (int i = 0; i < g.cells[0]; ++i) {
        const Vec3 x = g.lo + g.dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
        c[i + g.cells[0] * (j + g.cells[1] * k)] =
            std::exp(-(x - x0).squaredNorm() / (width * width));
      }
  return c;
}

// Centroid (x, y in pixels) of the pixels that differ from the background colour.
std::array<double, 3> foreground_centroid(vtkImageData* image, const std::array<double, 3>& bg) {
  int d[3];
  image->GetDimensions(d);
  const auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < d[1]; ++y)
    for (int x = 0; x < d[0]; ++x) {
      const unsigned char* p = px + 3 * (std::size_t(y) * d[0] + x);
      int diff = 0;
      for (int c = 0; c < 3; ++c) diff += std::abs(int(p[c]) - int(std::lround(255 * bg[c])));
      if (diff > 30) sx += x, sy += y, n += 1;
    }
  return {n ? sx / n : -1, n ? sy / n : -1, n};
}

RenderSettings plain_settings() {
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  s.outline = s.scalar_bar = s.time_label = false;
  s.background = {0, 0, 0};
  return s;
}

}  // namespace

TEST(Snapshot, WrapsTheSolverArrayWithoutCopy) {
  const auto g = small_grid();
  std::vector<double> c = gaussian(g, Vec3(0.005, 0.005, 0.005), 0.002);
  vis::SnapshotRenderer r(plain_settings(), g, "unused");
  vis::Frame f;
  f.concentration = c;
  r.render(f);
  EXPECT_EQ(r.wrapped_concentration(), static_cast<const void*>(c.data()));
  std::vector<float> cf(c.begin(), c.end());
  f.concentration = cf;
  r.render(f);
  EXPECT_EQ(r.wrapped_concentration(), static_cast<const void*>(cf.data()));
}

TEST(Snapshot, IsosurfaceFollowsTheField) {
  // A blob moved by +x in the solver's array moves right in a front view (x to the right).
  const auto g = small_grid();
  auto s = plain_settings();
  s.camera.preset = CameraPreset::kFront;
  s.isosurface.opacity = 1.0;
  vis::SnapshotRenderer r(s, g, "unused");
  std::vector<double> c = gaussian(g, Vec3(0.003, 0.005, 0.005), 0.0015);
  vis::Frame f;
  f.concentration = c;
  const auto left = foreground_centroid(r.render(f), s.background);
  const auto moved = gaussian(g, Vec3(0.007, 0.005, 0.005), 0.0015);
  std::copy(moved.begin(), moved.end(), c.begin());  // same memory, new values
  const auto right = foreground_centroid(r.render(f), s.background);
  ASSERT_GT(left[2], 50);
  EXPECT_GT(right[0] - left[0], 20.0);  // moved right
  EXPECT_NEAR(right[1], left[1], 2.0);  // not up or down
}

TEST(Snapshot, BodyPoseMovesAndRotatesTheMesh) {
  const auto g = small_grid();
  auto s = plain_settings();
  s.camera.preset = CameraPreset::kFront;
  vis::SnapshotRenderer r(s, g, "unused");
  // An elongated two-ball particle along its body x axis.
  const int shape = r.add_shape(
      metaball_surface_mesh(Metaball({{-0.0012, 0, 0}, {0.0012, 0, 0}}, {6e-7, 6e-7}), {32, true}));
  r.add_body(shape);
  vis::Frame f;
  f.body_poses = {{Vec3(0.005, 0.005, 0.004), Eigen::Quaterniond::Identity()}};
  const auto low = foreground_centroid(r.render(f), s.background);
  f.body_poses[0].position.z() = 0.006;
  const auto high = foreground_centroid(r.render(f), s.background);
  EXPECT_GT(high[1] - low[1], 10.0);  // +z is up in the front view
  // A 90 deg rotation about y turns the long axis from x to z: same area, tall not wide.
  auto extent = [&](vtkImageData* image) {
    int d[3];
    image->GetDimensions(d);
    const auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
    int x0 = d[0], x1 = -1, y0 = d[1], y1 = -1;
    for (int y = 0; y < d[1]; ++y)
      for (int x = 0; x < d[0]; ++x)
        if (px[3 * (std::size_t(y) * d[0] + x)] > 30)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    return std::array<int, 2>{x1 - x0, y1 - y0};
  };
  const auto wide = extent(r.render(f));
  f.body_poses[0].orientation = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY());
  const auto tall = extent(r.render(f));
  EXPECT_GT(wide[0], 1.5 * wide[1]);
  EXPECT_GT(tall[1], 1.5 * tall[0]);
  // Wrong number of poses is a programming error.
  f.body_poses.push_back(f.body_poses[0]);
  EXPECT_THROW(r.render(f), std::invalid_argument);
}

TEST(Snapshot, WritesFramesAndIndex) {
  const fs::path out = fs::temp_directory_path() / "rwmi_vis_snapshot_test";
  fs::remove_all(out);
  const auto g = small_grid();
  auto s = plain_settings();
  s.every = 10;
  s.solute_points = 50;  // subsample of the 1000 below
  vis::SnapshotRenderer r(s, g, out.string());
  std::vector<double> c = gaussian(g, Vec3(0.005, 0.005, 0.005), 0.002);
  std::vector<double> x(1000), y(1000), z(1000);
  for (int i = 0; i < 1000; ++i) x[i] = y[i] = z[i] = 0.01 * i / 1000.0;
  EXPECT_TRUE(r.due(0));
  EXPECT_FALSE(r.due(5));
  for (long step : {0L, 10L, 20L}) {
    vis::Frame f;
    f.step = step;
    f.time = 0.001 * step;
    f.concentration = c;
    f.solute = {x.data(), y.data(), z.data(), x.size()};
    const std::string path = r.write(f);
    EXPECT_EQ(fs::path(path).filename().string(), vis::snapshot_file_name(step));
  }
  EXPECT_TRUE(fs::exists(out / "snapshots" / "frame_00000020.png"));
  EXPECT_FALSE(fs::exists(out / "snapshots" / "frame_00000020.png.tmp"));
  std::ifstream index(out / "snapshots" / "frames.csv");
  std::string line, all;
  int lines = 0;
  while (std::getline(index, line)) ++lines, all += line + "\n";
  EXPECT_EQ(lines, 4) << all;
  EXPECT_NE(all.find("20,0.02"), std::string::npos) << all;
  EXPECT_EQ(r.frames_rendered(), 3);
  fs::remove_all(out);
}

TEST(Snapshot, VelocityMagnitudeSlice) {
  // u = (x, 0, 0) scaled: the slice z = mid is dark (cool-warm low end) on the left and
  // red on the right in a top view.
  const auto g = small_grid();
  auto s = plain_settings();
  s.isosurface.enabled = false;
  s.slice.field = SliceField::kVelocityMagnitude;
  s.slice.axis = 2;
  s.camera.preset = CameraPreset::kTop;
  vis::SnapshotRenderer r(s, g, "unused");
  std::vector<float> ux(g.node_count()), zero(g.node_count(), 0.0f);
  for (std::size_t n = 0; n < ux.size(); ++n) ux[n] = float(n % 16) / 15.0f;
  vis::Frame f;
  f.velocity = {vis::FieldView(ux), vis::FieldView(zero), vis::FieldView(zero)};
  auto image = r.render(f);
  const auto* left = static_cast<unsigned char*>(image->GetScalarPointer(62, 60, 0));
  const auto* right = static_cast<unsigned char*>(image->GetScalarPointer(98, 60, 0));
  EXPECT_GT(left[2], left[0]);    // blue end
  EXPECT_GT(right[0], right[2]);  // red end
}
