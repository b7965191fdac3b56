// The boundary-height measurement of the paper's §3.2 (solver/scene/boundary_height.hpp) on
// synthetic concentration fields whose boundary is known exactly: a uniform layer whose top
// lies on cell faces (the half-level crossing between a full and an empty node is the face
// between them), columns of different heights (the projected view averages the columns' heights
// only where each image column sees one height; the 3D variant averages all columns), solid
// nodes (excluded from the projection and, with their columns, from the 3D mean), a linear
// profile (linear interpolation is exact) and columns without a crossing. Then the scene keys:
// output.boundary_height and the broadside release "orientation": "max_projection_down", and
// their errors naming the key.
#include <gtest/gtest.h>

#include "scene_test_helpers.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/scene/boundary_height.hpp"
#include "solver/scene/scene_parser.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;

namespace {

NodeGrid grid_of(int nx, int ny, int nz, double dx) {
  NodeGrid g;
  g.dx = dx;
  g.n = {nx, ny, nz};
  g.lo = Vec3(0.0, 0.0, -0.01);
  return g;
}

// c = value in every node below `cells(i, j)` cells from the bottom, 0 above.
template <class Cells>
std::vector<double> layer(const NodeGrid& g, double value, Cells cells) {
  std::vector<double> c(g.node_count(), 0.0);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        if (k < cells(i, j)) c[g.linear_index(i, j, k)] = value;
  return c;
}

TEST(BoundaryHeight, ColumnCrossingIsLinearBetweenTheStraddlingNodes) {
  const double dx = 0.5;
  // Linear profile v(z) = 10 - z on nodes z = 0.25, 0.75, ...: the crossing of 7 is z = 3.
  std::vector<double> v(12);
  for (int k = 0; k < 12; ++k) v[k] = 10.0 - (k + 0.5) * dx;
  const auto h = column_crossing(v.data(), 12, 1, 7.0, 0.0, dx);
  ASSERT_TRUE(h);
  EXPECT_NEAR(*h, 3.0, 1e-12);
  // Every node above the level: the top face; none reaching it: no crossing.
  EXPECT_NEAR(*column_crossing(v.data(), 12, 1, 1.0, 0.0, dx), 6.0, 1e-12);
  EXPECT_FALSE(column_crossing(v.data(), 12, 1, 20.0, 0.0, dx));
  // The highest crossing counts: a detached dyed node above the layer is the boundary.
  std::vector<double> w = {1, 1, 1, 0, 0, 1, 0, 0};
  EXPECT_NEAR(*column_crossing(w.data(), 8, 1, 0.5, 0.0, 1.0), 6.0, 1e-12);
  // Strided access (a column of a 3D array).
  std::vector<double> s = {1, -1, 1, -1, 0, -1};
  EXPECT_NEAR(*column_crossing(s.data(), 3, 2, 0.5, 0.0, 1.0), 2.0, 1e-12);
}

TEST(BoundaryHeight, UniformLayerTopOnACellFace) {
  const NodeGrid g = grid_of(8, 6, 20, 0.002);
  const auto c = layer(g, 3.0, [](int, int) { return 7; });
  const auto p = project_concentration(g, c, nullptr, 1);
  EXPECT_DOUBLE_EQ(layer_value(p, 8, 20), 3.0);
  // A partly filled interface row (cloud-in-cell binning spreads the top face over two rows)
  // leaves the layer value alone.
  auto spread = c;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 8; ++i) {
      spread[g.linear_index(i, j, 6)] = 3.0 * 0.875;
      spread[g.linear_index(i, j, 7)] = 3.0 * 0.125;
    }
  EXPECT_DOUBLE_EQ(layer_value(project_concentration(g, spread, nullptr, 1), 8, 20), 3.0);
  const BoundaryHeights h = measure_boundary(g, c, nullptr, 1, 1.5);
  EXPECT_NEAR(h.projected, -0.01 + 7 * 0.002, 1e-12);
  EXPECT_NEAR(h.three_d, -0.01 + 7 * 0.002, 1e-12);
  EXPECT_NEAR(h.three_d_std, 0.0, 1e-9);
  EXPECT_EQ(h.projected_columns, 8);
  EXPECT_EQ(h.three_d_columns, 48);
}

TEST(BoundaryHeight, ProjectedAndThreeDAverageTheColumns) {
  // Heights vary along x only (5 + i cells): each image column of the side view along y sees
  // one height, so both variants give the mean of 5..10 cells = 7.5 cells.
  const NodeGrid g = grid_of(6, 4, 16, 1.0);
  const auto c = layer(g, 1.0, [](int i, int) { return 5 + i; });
  const BoundaryHeights h = measure_boundary(g, c, nullptr, 1, 0.5);
  EXPECT_NEAR(h.projected, 7.5 - 0.01, 1e-12);
  EXPECT_NEAR(h.three_d, 7.5 - 0.01, 1e-12);
  EXPECT_NEAR(h.three_d_std, std::sqrt(35.0 / 12.0 * 24.0 / 23.0), 1e-9);  // 24 columns
  // Seen along x instead, every image column averages heights 5..10: row k shows the share
  // of the six x columns dyed there, 3/6 = 0.5 in row 7 (its node centre, z = 7.5 cells).
  const BoundaryHeights hx = measure_boundary(g, c, nullptr, 0, 0.5);
  EXPECT_NEAR(hx.projected, 7.5 - 0.01, 1e-12);
}

TEST(BoundaryHeight, SolidNodesAreLeftOut) {
  const NodeGrid g = grid_of(10, 10, 30, 1.0);
  auto c = layer(g, 2.0, [](int, int) { return 12; });
  // A "body": nodes (3..5, 3..5, 8..14) are solid with no solute in them.
  std::vector<std::int32_t> solid(g.node_count(), -1);
  for (int k = 8; k <= 14; ++k)
    for (int j = 3; j <= 5; ++j)
      for (int i = 3; i <= 5; ++i) {
        solid[g.linear_index(i, j, k)] = 0;
        c[g.linear_index(i, j, k)] = 0.0;
      }
  const BoundaryHeights h = measure_boundary(g, c, &solid, 1, 1.0);
  EXPECT_NEAR(h.projected, 12.0 - 0.01, 1e-12);  // the body does not dilute the side view
  EXPECT_NEAR(h.three_d, 12.0 - 0.01, 1e-12);
  EXPECT_EQ(h.three_d_columns, 100 - 9);  // the body's columns are left out
  // Without the solid map the body's empty nodes dilute the image columns through it.
  const BoundaryHeights diluted = measure_boundary(g, c, nullptr, 1, 1.0);
  EXPECT_EQ(diluted.three_d_columns, 100);
  EXPECT_LT(diluted.projected, 12.0 - 0.01);
}

TEST(BoundaryHeight, NoCrossingGivesNaN) {
  const NodeGrid g = grid_of(4, 4, 8, 1.0);
  const std::vector<double> c(g.node_count(), 0.0);
  const BoundaryHeights h = measure_boundary(g, c, nullptr, 1, 0.5);
  EXPECT_TRUE(std::isnan(h.projected));
  EXPECT_TRUE(std::isnan(h.three_d));
  EXPECT_EQ(h.three_d_columns, 0);
  EXPECT_EQ(layer_value(project_concentration(g, c, nullptr, 1), 4, 8), 0.0);
}

}  // namespace

// --- scene keys: output.boundary_height and "orientation": "max_projection_down" ---------------

namespace {

using nlohmann::json;
using rwmi::scene::testing::contains;
using rwmi::scene::testing::error_of;

json layer_scene() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.02, 0.02, 0.04], "dx": 0.001,
               "boundaries": "reflecting"},
    "particles": {"gravity": [0, 0, -9.81],
                  "bodies": [{"shape": "a", "position": [0.01, 0.01, 0.03],
                              "orientation": "max_projection_down"}]},
    "solute": {"diffusion": 1e-9, "sources": [{"type": "box", "min": [0, 0, 0],
                                                "max": [0.02, 0.02, 0.01], "count": 100}]},
    "output": {"boundary_height": {"camera_axis": "x", "level": 0.4}},
    "numerics": {"dt": 1e-3, "steps": 2}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("a", "A", 0.004);
  return s;
}

TEST(BoundaryHeightScene, ParsesTheKeysAndTurnsTheBodyBroadside) {
  const Scene scene = build_scene(layer_scene(), ".");
  EXPECT_TRUE(scene.output.boundary_height.enabled);
  EXPECT_EQ(scene.output.boundary_height.camera_axis, 0);
  EXPECT_DOUBLE_EQ(scene.output.boundary_height.level, 0.4);
  // Shape A is prolate along its file frame's x: released broadside, x stays horizontal.
  const BodyConfig& b = scene.bodies.initial[0];
  const dem::ContactShape& c = scene.bodies.shapes[0].contact;
  const Eigen::Quaterniond file_to_world = b.orientation * c.shape_to_principal;
  EXPECT_NEAR((file_to_world * Vec3::UnitX()).z(), 0.0, 1e-9);
}

TEST(BoundaryHeightScene, BadInputNamesTheKey) {
  json no_solute = layer_scene();
  no_solute.erase("solute");
  EXPECT_TRUE(contains(error_of(no_solute).what(), "output.boundary_height"));
  json axis = layer_scene();
  axis["output"]["boundary_height"]["camera_axis"] = "z";
  EXPECT_TRUE(contains(error_of(axis).what(), "output.boundary_height.camera_axis"));
  json level = layer_scene();
  level["output"]["boundary_height"]["level"] = 1.0;
  EXPECT_TRUE(contains(error_of(level).what(), "output.boundary_height.level"));
  json tilted = layer_scene();
  tilted["particles"]["gravity"] = json::array({1.0, 0.0, -9.81});
  EXPECT_TRUE(contains(error_of(tilted).what(), "output.boundary_height"));
  json orientation = layer_scene();
  orientation["particles"]["bodies"][0]["orientation"] = "sideways";
  EXPECT_TRUE(contains(error_of(orientation).what(), "particles.bodies[0].orientation"));
  json weightless = layer_scene();
  weightless["particles"]["gravity"] = json::array({0.0, 0.0, 0.0});
  weightless["output"].erase("boundary_height");
  EXPECT_TRUE(contains(error_of(weightless).what(), "particles.bodies[0].orientation"));
}

}  // namespace
