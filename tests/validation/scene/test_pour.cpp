// Dry pours through the scene time loop (pipelines/scenes/dem_pour.json, paper §2.2, issue 5):
// metaball particles of shapes sphere and A-C dropped into a box under gravity come to rest.
// Asserted: at rest (kinetic energy < 1e-4 of sum m g R_eq, i.e. a mean speed below ~1.4 mm/s);
// overlaps below R_s during the whole run (the dilated cores never interpenetrate: the
// sphero-metaball contact model's own condition) and below 5 % of R_s at rest (the static
// overlap under a few layers of grains is m g n / k_n ~ 0.4 % of R_s here); no failed contact
// solve; every centre inside the box above the floor; and the .vtp/.pvd series complete
// (every output step listed, every body in the last file). The full tier runs the 500-particle
// demo and checks its packing fraction against the range of poured frictional grains.
#include <gtest/gtest.h>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "solver/scene/run.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/support/unique_temp_dir.hpp"

using namespace rwmi;
using namespace rwmi::scene;
namespace fs = std::filesystem;

namespace {

const fs::path kSceneFile = fs::path(RWMI_SOURCE_DIR) / "pipelines/scenes/dem_pour.json";

struct Pour {
  Scene scene;
  RunSummary summary;
  fs::path dir;
};

Pour run_pour(const std::vector<std::string>& overrides, const std::string& name) {
  Pour p;
  p.dir = rwmi_testing::unique_temp_dir("rwmi_pour_" + name);
  std::vector<std::string> all = overrides;
  all.push_back("output.render=false");
  p.scene = load_scene_file(kSceneFile, all);
  RunOptions options;
  options.out_dir = p.dir;
  options.log = nullptr;
  p.summary = run_scene(p.scene, options);
  return p;
}

// Number of <DataSet> entries of a .pvd and the file of the last one.
long count_entries(const fs::path& pvd, std::string* last_file = nullptr) {
  std::ifstream in(pvd);
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    if (line.find("<DataSet") == std::string::npos) continue;
    ++n;
    const auto at = line.find("file=\"");
    if (last_file && at != std::string::npos)
      *last_file = line.substr(at + 6, line.find('"', at + 6) - at - 6);
  }
  return n;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& vtp) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(vtp.c_str());
  reader->Update();
  return reader->GetOutput();
}

void expect_at_rest(const Pour& p) {
  ASSERT_TRUE(p.summary.bodies);
  const BodyTotals& r = *p.summary.bodies;
  double mgr = 0.0;
  for (const BodyConfig& b : p.scene.bodies.initial) {
    const BodyShapeConfig& s = p.scene.bodies.shapes[b.shape];
    const double mass = p.scene.bodies.materials[b.material].density * s.contact.volume;
    mgr += mass * 9.81 * s.equivalent_radius;
  }
  EXPECT_LT(r.kinetic_energy_j, 1e-4 * mgr);
  EXPECT_LT(r.max_overlap_ratio, 1.0);
  EXPECT_LT(r.final_overlap_ratio, 0.05);
  EXPECT_EQ(r.failed, 0u);
  EXPECT_GT(r.bed_height_m, 0.0);
  // Outputs: one entry per output step in each .pvd, all bodies in the last centres file.
  std::string last;
  EXPECT_EQ(count_entries(p.dir / "particles.pvd", &last), p.summary.outputs);
  EXPECT_EQ(count_entries(p.dir / "particle_surfaces.pvd"), p.summary.outputs);
  const auto centres = read_vtp(p.dir / last);
  ASSERT_EQ(centres->GetNumberOfPoints(), static_cast<vtkIdType>(p.scene.bodies.initial.size()));
  // Every centre inside the box, above the floor by at least the smallest half-thickness.
  const DomainConfig& d = p.scene.domain;
  for (vtkIdType i = 0; i < centres->GetNumberOfPoints(); ++i) {
    double x[3];
    centres->GetPoint(i, x);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(x[a], d.min[a]) << "particle " << i;
      EXPECT_LT(x[a], d.max[a]) << "particle " << i;
    }
    EXPECT_GT(x[2], d.min.z() + 0.5 * p.scene.bodies.dilation_fraction * 0.005) << i;
  }
}

}  // namespace

#ifdef RWMI_POUR_TIER_QUICK
// 24 particles (6 of each shape) in a 5 cm x 5 cm x 15 cm box, 1.5 s (with the damped critical
// step of issue 15 the last grain still crept at 1 s: 7e-7 J; 1.2e-7 J at 1.25 s, 7e-8 J at 1.5 s).
TEST(DemPourQuick, SettlesToRest) {
  const Pour p = run_pour(
      {"particles.fill.0.count=24", "domain.max=[0.05,0.05,0.15]",
       "particles.fill.0.max=[0.05,0.05,0.15]", "numerics.end_time=1.5", "output.every_time=0.25"},
      "quick");
  expect_at_rest(p);
}
#endif

#ifdef RWMI_POUR_TIER_FULL
// The 500-particle demo as shipped. Poured frictional grains settle between random loose and
// random close packing: 0.55-0.64 for spheres (Onoda & Liniger 1990, Scott & Kilgour 1969), up
// to ~0.70 for mildly aspherical grains (Donev et al. 2004); the sampled column of a bed only
// ~5 diameters deep (loose top layer, wall-ordered first layer) reads up to a few percent lower.
// Measured: 0.609. Sampling error of the estimate: sqrt(phi(1-phi)/40000) = 0.0024.
TEST(DemPourFull, FiveHundredParticlesSettle) {
  const Pour p = run_pour({}, "full");
  expect_at_rest(p);
  EXPECT_GT(p.summary.bodies->packing_fraction, 0.52);
  EXPECT_LT(p.summary.bodies->packing_fraction, 0.70);
}
#endif
