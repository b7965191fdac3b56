// The paper's §3.2 case through rwmi's time loop: a metaball particle settling through water
// into a dyed solute layer (pipelines/scenes/default.json, the reduced case; the full tier runs
// pipelines/scenes/paper_3_2_{A,B,C}.json at the paper's resolution).
// Asserted, quick tier (the default scene released 30 mm lower, 0.3 s, 20 000 solute particles):
//  - the solute ledger is exact (injected = present, nothing removed or lost: the body starts
//    outside the layer) and no solute particle is ever inside the body (checked by an observer
//    every 10 steps against the metaball f > 1);
//  - the fluid mass drift stays below 1e-3 (the refill/cover exchange of the moving boundary);
//  - boundary_height.csv starts with `time,height` and has a row per output step; while the
//    body is still above the boundary (approach stage) h(t) stays within diffusion's reach of
//    h(0): |h(t) - h(0)| <= sqrt(2 D t) (measured: at most 4e-6 m, 1/8 of it at t = 0.26 s);
//    h(0) is the layer top (50 mm) to within the resolution of the particle count
//    (dx / (particles per image pixel), see below); the 3D variant agrees with the projected
//    one to a cell.
// Full tier (each shape A, B, C at dx = 1 mm, tau = 0.5006, the scenes as shipped but without
// snapshots): the body reaches the floor (its lowest surface point below 4 mm: the scene's DEM
// floor is raised to 2 mm, plus 2 cells for the surface mesh and the resting body's rocking;
// measured 2.0-2.7 mm at t = 1.5 s, released at 100 mm), the interaction stage starts, and h rises
// in it by more than half the rise the body's volume alone causes (V / A = 2.6 mm); the ledger
// stays exact and no solute enters the body.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solver/scene/observer.hpp"
#include "solver/scene/run.hpp"
#include "solver/scene/run_summary.hpp"
#include "solver/scene/scene_parser.hpp"

using namespace rwmi;
using namespace rwmi::scene;
namespace fs = std::filesystem;

namespace {

const fs::path kScenes = fs::path(RWMI_SOURCE_DIR) / "pipelines/scenes";

// Counts solute particles inside any body (f > 1 at its position) every `every` steps.
class InsideCounter : public Observer {
 public:
  explicit InsideCounter(long long every) : every_(every) {}
  const char* stage_name() const override { return "inside check"; }
  bool due(long long step) const override { return step % every_ == 0; }
  void observe(const StepView& view) override {
    const SoluteParticles& p = view.solutes();
    for (std::size_t b = 0; b < view.body_count(); ++b) {
      const Pose pose = view.body_shape_pose(b);
      const Metaball& shape = view.scene().bodies.shapes[view.body_shape(b)].shape;
      for (std::size_t i = 0; i < p.size(); ++i)
        inside_ += shape.value(pose.to_body(Vec3(p.x[i], p.y[i], p.z[i]))) > 1.0;
    }
    ++checks_;
  }
  long long inside() const { return inside_; }
  long long checks() const { return checks_; }

 private:
  long long every_;
  long long inside_ = 0, checks_ = 0;
};

struct Row {
  double time, height, height_3d, body_bottom;
  int stage;
};

std::vector<Row> read_boundary_csv(const fs::path& csv, std::string& header) {
  std::ifstream in(csv);
  std::getline(in, header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> v;
    std::string f;
    while (std::getline(s, f, ',')) v.push_back(std::stod(f));
    if (v.size() < 8) continue;
    rows.push_back({v[0], v[1], v[2], v[5], static_cast<int>(v[6])});
  }
  return rows;
}

struct Settling {
  Scene scene;
  RunSummary summary;
  std::vector<Row> rows;
  std::string header;
  long long inside = 0, checks = 0;
};

Settling run_settling(const fs::path& scene_file, std::vector<std::string> overrides,
                      const std::string& name, long long check_every) {
  Settling s;
  const fs::path dir = fs::temp_directory_path() / ("rwmi_settling_" + name);
  fs::remove_all(dir);
  overrides.push_back("output.render=false");
  s.scene = load_scene_file(scene_file, overrides);
  RunOptions options;
  options.out_dir = dir;
  options.log = nullptr;
  InsideCounter counter(check_every);
  s.summary = run_scene(s.scene, options, {&counter});
  s.inside = counter.inside();
  s.checks = counter.checks();
  s.rows = read_boundary_csv(dir / "boundary_height.csv", s.header);
  return s;
}

void expect_invariants(const Settling& s) {
  EXPECT_TRUE(s.summary.ledger.balanced());
  EXPECT_EQ(s.summary.ledger.present, s.summary.ledger.injected);
  EXPECT_EQ(s.summary.ledger.removed, 0u);
  EXPECT_GT(s.checks, 2);
  EXPECT_EQ(s.inside, 0);
  ASSERT_TRUE(s.summary.fluid_bodies);
  const FluidBodyTotals& f = *s.summary.fluid_bodies;
  EXPECT_LT(std::abs(f.fluid_mass_end / f.fluid_mass_start - 1.0), 1e-3);
  EXPECT_EQ(s.header.rfind("time,height", 0), 0u) << s.header;
  ASSERT_FALSE(s.rows.empty());
  EXPECT_TRUE(s.summary.to_json().contains("boundary_height"));
}

#ifdef RWMI_SETTLING_TIER_QUICK
TEST(SettlingLayer, QuickApproachStaysWithinDiffusionReach) {
  const Settling s =
      run_settling(kScenes / "default.json",
                   {"solute.sources.0.count=20000", "numerics.end_time=0.3",
                    "output.every_time=0.02", "particles.bodies.0.position=[0.02,0.02,0.08]"},
                   "quick", 10);
  expect_invariants(s);
  EXPECT_EQ(static_cast<long long>(s.rows.size()), 16);  // t = 0, 0.02, ..., 0.3
  const double dx = s.scene.domain.dx, d = s.scene.solute.diffusion;
  // A frozen particle set measures h to about dx / N_pixel, N_pixel = particles per image
  // pixel of the side view (20 000 particles over 20 x 25 pixels of the layer: 40).
  const double resolution = dx / 40.0;
  const double h0 = s.rows.front().height;
  EXPECT_NEAR(h0, 0.05, resolution);
  int approach = 0;
  for (const Row& r : s.rows) {
    EXPECT_NEAR(r.height_3d, r.height, dx) << "t = " << r.time;
    if (r.stage != 1 || r.body_bottom <= r.height) continue;
    ++approach;
    EXPECT_LE(std::abs(r.height - h0), std::sqrt(2 * d * r.time)) << "t = " << r.time;
  }
  EXPECT_GE(approach, 8);
}
#endif

#ifdef RWMI_SETTLING_TIER_FULL
class SettlingFull : public ::testing::TestWithParam<const char*> {};

TEST_P(SettlingFull, BodyReachesTheFloorAndLiftsTheBoundary) {
  const std::string shape = GetParam();
  const Settling s = run_settling(kScenes / ("paper_3_2_" + shape + ".json"),
                                  {"output.fields=[\"concentration\"]"}, "full_" + shape, 500);
  expect_invariants(s);
  const Row& last = s.rows.back();
  EXPECT_LT(last.body_bottom, 0.004) << shape;
  ASSERT_TRUE(s.summary.to_json()["boundary_height"]["interaction_start_s"].is_number());
  const double rise = last.height - s.rows.front().height;
  const double volume = 4.0 / 3.0 * 3.14159265358979 * 1e-6;  // R_eq = 0.01 m
  EXPECT_GT(rise, 0.5 * volume / (0.04 * 0.04)) << shape;
  std::printf("%s: h(0) %.5f m, h(end) %.5f m, rise %.2f mm, wall %.0f s\n", shape.c_str(),
              s.rows.front().height, last.height, rise * 1e3, s.summary.wall_s);
}

INSTANTIATE_TEST_SUITE_P(PaperShapes, SettlingFull, ::testing::Values("A", "B", "C"));
#endif

}  // namespace
