// Scene validation: every class of bad input (unknown key, wrong type, missing key, value out
// of range, inconsistent values) gives one InputError naming the JSON path, the value and what
// is valid; --set overrides; defaults.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "solver/common/error.hpp"
#include "solver/scene/scene_parser.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::contains;
using rwmi::scene::testing::error_of;

namespace {

// A small valid scene: 1 cm periodic cube, point source, constant flow.
json valid_scene() {
  return json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "dx": 1e-3},
    "fluid": {"model": "constant", "velocity": [1, 0, 0]},
    "solute": {"diffusion": 1e-3, "sources": [
      {"type": "point", "position": [0.005, 0.005, 0.005], "count": 100}]},
    "output": {"dir": "out/test", "every_steps": 5},
    "numerics": {"dt": 2e-4, "steps": 20}
  })");
}

InputError error_of_override(const std::string& assignment) {
  json scene = valid_scene();
  try {
    apply_override(scene, assignment);
    build_scene(scene, ".");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "override was accepted: " << assignment;
  return InputError("", "", "");
}

}  // namespace

TEST(SceneParser, ValidSceneAndDefaults) {
  const Scene s = build_scene(valid_scene(), ".");
  EXPECT_EQ(s.domain.cells[0], 10);
  EXPECT_EQ(s.domain.cells[2], 10);
  EXPECT_EQ(s.domain.faces[kXMinus], FaceBoundary::kPeriodic);
  EXPECT_EQ(s.fluid.model, FlowModel::kConstant);
  EXPECT_EQ(s.solute.particle_count(), 100);
  EXPECT_DOUBLE_EQ(s.solute.total_mass, 1.0);  // default total_mass
  EXPECT_DOUBLE_EQ(s.solute.mass_per_particle, 0.01);
  EXPECT_EQ(s.solute.binning, Binning::kNearestNode);
  EXPECT_EQ(s.solute.concentration_volume, ConcentrationVolume::kCell);
  EXPECT_EQ(s.solute.seed, 1u);
  EXPECT_EQ(s.numerics.steps, 20);
  EXPECT_DOUBLE_EQ(s.numerics.end_time, 20 * 2e-4);
  EXPECT_TRUE(s.output.write_concentration);
  EXPECT_TRUE(s.output.write_velocity);  // a flow is prescribed
  EXPECT_TRUE(s.output.solute_cloud_enabled);
}

TEST(SceneParser, ConcentrationVolumeFluid) {
  json scene = valid_scene();
  scene["solute"]["concentration_volume"] = "fluid";
  EXPECT_EQ(build_scene(scene, ".").solute.concentration_volume, ConcentrationVolume::kFluid);
}

TEST(SceneParser, EndTimeIsConvertedToSteps) {
  json scene = valid_scene();
  scene["numerics"] = {{"dt", 2e-4}, {"end_time", 0.05}};
  EXPECT_EQ(build_scene(scene, ".").numerics.steps, 250);
}

TEST(SceneParser, UnknownKeyNamesPathValueAndValidKeys) {
  json scene = valid_scene();
  scene["solute"]["difusion"] = 1e-3;
  const InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.difusion");
  EXPECT_EQ(e.value(), "0.001");
  EXPECT_TRUE(contains(e.valid(), "diffusion")) << e.what();

  json top = valid_scene();
  top["extra"] = true;
  EXPECT_EQ(error_of(top).key(), "extra");

  json source = valid_scene();
  source["solute"]["sources"][0]["radius"] = 0.001;  // not a key of a point source
  const InputError s = error_of(source);
  EXPECT_EQ(s.key(), "solute.sources[0].radius");
  EXPECT_TRUE(contains(s.valid(), "position")) << s.what();
}

TEST(SceneParser, WrongTypeNamesPathValueAndType) {
  json scene = valid_scene();
  scene["domain"]["dx"] = "fine";
  InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.dx");
  EXPECT_EQ(e.value(), "\"fine\"");
  EXPECT_TRUE(contains(e.valid(), "> 0 [m]")) << e.what();

  scene = valid_scene();
  scene["domain"]["min"] = {0, 0};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.min");
  EXPECT_TRUE(contains(e.valid(), "3 numbers")) << e.what();

  scene = valid_scene();
  scene["solute"]["sources"][0]["count"] = 10.5;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.sources[0].count");
  EXPECT_EQ(e.value(), "10.5");
  EXPECT_TRUE(contains(e.valid(), "integer")) << e.what();

  scene = valid_scene();
  scene["particles"] = json::object();
  EXPECT_EQ(error_of(scene).key(), "particles.shapes");
}

TEST(SceneParser, MissingRequiredKey) {
  json scene = valid_scene();
  scene["solute"].erase("diffusion");
  InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.diffusion");
  EXPECT_EQ(e.value(), "missing");
  EXPECT_TRUE(contains(e.valid(), "m^2/s")) << e.what();

  scene = valid_scene();
  scene.erase("domain");
  EXPECT_EQ(error_of(scene).key(), "domain");

  scene = valid_scene();
  scene["numerics"].erase("steps");
  e = error_of(scene);
  EXPECT_EQ(e.key(), "numerics.end_time");
  EXPECT_TRUE(contains(e.valid(), "exactly one")) << e.what();
}

TEST(SceneParser, OutOfRangeNamesTheRange) {
  json scene = valid_scene();
  scene["solute"]["diffusion"] = -1;
  InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.diffusion");
  EXPECT_EQ(e.value(), "-1");
  EXPECT_TRUE(contains(e.valid(), ">= 0 [m^2/s]")) << e.what();

  scene = valid_scene();
  scene["numerics"]["dt"] = 0;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "numerics.dt");
  EXPECT_TRUE(contains(e.valid(), "> 0 [s]")) << e.what();

  scene = valid_scene();
  scene["numerics"]["threads"] = -2;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "numerics.threads");
  EXPECT_TRUE(contains(e.valid(), "[0, 1024]")) << e.what();

  scene = valid_scene();
  scene["solute"]["binning"] = "linear";
  e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.binning");
  EXPECT_TRUE(contains(e.valid(), "nearest, cic")) << e.what();

  scene = valid_scene();
  scene["solute"]["concentration_volume"] = "solid";
  e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.concentration_volume");
  EXPECT_TRUE(contains(e.what(), "solid")) << e.what();
  EXPECT_TRUE(contains(e.valid(), "cell, fluid")) << e.what();

  scene = valid_scene();
  scene["domain"]["boundaries"] = "sticky";
  e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.boundaries");
  EXPECT_TRUE(contains(e.valid(), "periodic, reflecting, open")) << e.what();
}

TEST(SceneParser, InconsistentValues) {
  // A source outside the domain.
  json scene = valid_scene();
  scene["solute"]["sources"][0]["position"] = {0.02, 0.005, 0.005};
  InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.sources[0].position");
  EXPECT_TRUE(contains(e.value(), "0.02")) << e.what();
  EXPECT_TRUE(contains(e.valid(), "inside the domain")) << e.what();
  EXPECT_TRUE(contains(e.valid(), "0.01")) << e.what();

  // A time step larger than the output interval.
  scene = valid_scene();
  scene["output"] = {{"every_time", 1e-4}};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "output.every_time");
  EXPECT_EQ(e.value(), "0.0001");
  EXPECT_TRUE(contains(e.valid(), "numerics.dt = 0.0002")) << e.what();

  // max <= min.
  scene = valid_scene();
  scene["domain"]["max"] = {0.01, 0.0, 0.01};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.max[1]");

  // dx does not divide the extent.
  scene = valid_scene();
  scene["domain"]["dx"] = 3e-3;
  e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.dx");
  EXPECT_TRUE(contains(e.valid(), "whole number")) << e.what();

  // Periodic faces must be paired.
  scene = valid_scene();
  scene["domain"]["boundaries"] = {{"x_min", "periodic"}, {"x_max", "open"}};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "domain.boundaries.x_max");
  EXPECT_TRUE(contains(e.valid(), "pairs")) << e.what();

  // end_time not a multiple of dt.
  scene = valid_scene();
  scene["numerics"] = {{"dt", 2e-4}, {"end_time", 0.00105}};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "numerics.end_time");
  EXPECT_TRUE(contains(e.valid(), "multiple")) << e.what();

  // A Poiseuille flow needs walls across the channel.
  scene = valid_scene();
  scene["fluid"] = {{"model", "poiseuille"}, {"max_velocity", 0.1}};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "fluid.wall_axis");
  EXPECT_TRUE(contains(e.valid(), "reflecting")) << e.what();
  scene["domain"]["boundaries"] = {{"z", "reflecting"}};
  EXPECT_EQ(build_scene(scene, ".").fluid.model, FlowModel::kPoiseuille);

  // Both mass keys.
  scene = valid_scene();
  scene["solute"]["total_mass"] = 1.0;
  scene["solute"]["mass_per_particle"] = 0.1;
  EXPECT_EQ(error_of(scene).key(), "solute.mass_per_particle");

  // A sphere sticking out of the domain.
  scene = valid_scene();
  scene["solute"]["sources"][0] = {
      {"type", "sphere"}, {"center", {0.005, 0.005, 0.005}}, {"radius", 0.006}, {"count", 10}};
  e = error_of(scene);
  EXPECT_EQ(e.key(), "solute.sources[0].radius");
  EXPECT_EQ(e.value(), "0.006");
}

TEST(SceneParser, ParticlesSectionIsAnObject) {
  json scene = valid_scene();
  scene["particles"] = json::array();
  const InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "particles");
  EXPECT_TRUE(contains(e.valid(), "object")) << e.what();
}

TEST(SceneParser, SourcesOfEveryKind) {
  const auto dir = std::filesystem::temp_directory_path() / "rwmi_test_scene_sources";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "points.txt") << "# x y z\n0.001 0.002 0.003\n0.004,0.005,0.006\n";
  json scene = valid_scene();
  scene["solute"]["sources"] = json::parse(R"([
    {"type": "box", "min": [0, 0, 0], "max": [0.01, 0.01, 0.002], "count": 10},
    {"type": "band", "axis": "y", "center": 0.005, "thickness": 0.002, "count": 20},
    {"type": "sphere", "center": [0.005, 0.005, 0.005], "radius": 0.002, "count": 30},
    {"type": "file", "path": "points.txt"}
  ])");
  const Scene s = build_scene(scene, dir);
  ASSERT_EQ(s.solute.sources.size(), 4u);
  EXPECT_EQ(s.solute.particle_count(), 62);
  const SourceConfig& band = s.solute.sources[1];
  EXPECT_DOUBLE_EQ(band.min.y(), 0.004);
  EXPECT_DOUBLE_EQ(band.max.y(), 0.006);
  EXPECT_DOUBLE_EQ(band.max.x(), 0.01);  // spans the domain across the band
  ASSERT_EQ(s.solute.sources[3].positions.size(), 2u);
  EXPECT_DOUBLE_EQ(s.solute.sources[3].positions[1].z(), 0.006);

  scene["solute"]["sources"][3]["count"] = 5;
  const InputError e = error_of_override("solute.sources.0.type=ring");
  EXPECT_EQ(e.key(), "solute.sources[0].type");
  try {
    build_scene(scene, dir);
    ADD_FAILURE() << "count mismatch accepted";
  } catch (const InputError& mismatch) {
    EXPECT_EQ(mismatch.key(), "solute.sources[3].count");
    EXPECT_TRUE(contains(mismatch.valid(), "(2)")) << mismatch.what();
  }
}

TEST(SceneOverrides, SetsNumbersStringsAndArrays) {
  json scene = valid_scene();
  apply_override(scene, "solute.diffusion=2e-3");
  apply_override(scene, "output.dir=run 7");  // not JSON: taken as a string
  apply_override(scene, "fluid.velocity=[0,1,0]");
  apply_override(scene, "solute.sources.0.count=42");
  apply_override(scene, "numerics.threads=2");  // absent from the file, valid in the schema
  const Scene s = build_scene(scene, ".");
  EXPECT_DOUBLE_EQ(s.solute.diffusion, 2e-3);
  EXPECT_EQ(s.output.dir, "run 7");
  EXPECT_DOUBLE_EQ(s.fluid.velocity.y(), 1.0);
  EXPECT_EQ(s.solute.particle_count(), 42);
  EXPECT_EQ(s.numerics.threads, 2);
}

TEST(SceneOverrides, UnknownPathOrBadSyntaxFails) {
  EXPECT_EQ(error_of_override("numerics.dtt=1").key(), "numerics.dtt");
  EXPECT_EQ(error_of_override("solver.dt=1").key(), "solver");
  EXPECT_EQ(error_of_override("solute.sources.3.count=1").key(), "solute.sources.3");
  EXPECT_EQ(error_of_override("numerics.dt.value=1").key(), "numerics.dt");
  EXPECT_EQ(error_of_override("no_equals_sign").key(), "--set");
}

TEST(SceneText, SyntaxErrorIsAnInputError) {
  try {
    load_scene_text("{\"domain\": ", "broken.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "broken.json");
    EXPECT_TRUE(contains(e.value(), "parse error")) << e.what();
  }
}

// numerics.blocks (distributed runs): three whole numbers of blocks per axis; its product is
// checked against the rank count when a distributed run starts (tests/mpi: mpi.refusals).
TEST(SceneParser, BlocksAreThreePositiveWholeNumbers) {
  for (const char* bad :
       {"numerics.blocks=[1, 2]", "numerics.blocks=[1, 0, 2]", "numerics.blocks=[1.5, 1, 1]",
        "numerics.blocks=\"auto\"", "numerics.blocks=[1, 1, 70000]"}) {
    const InputError e = error_of_override(bad);
    EXPECT_EQ(e.key(), "numerics.blocks") << bad;
    EXPECT_TRUE(contains(e.valid(), "blocks per axis")) << e.what();
  }
  json scene = valid_scene();
  scene["numerics"]["blocks"] = {1, 2, 1};
  EXPECT_EQ(build_scene(scene, ".").numerics.blocks, (std::array<int, 3>{1, 2, 1}));
  EXPECT_EQ(build_scene(valid_scene(), ".").numerics.blocks, (std::array<int, 3>{0, 0, 0}));
}
