// The scene side of the fluid-particle coupling (issue 11): driven bodies in scene files,
// bodies.csv (header, row count, values equal to the DEM state), the force arrays of
// particles_*.vtp, and the parse rules of output.bodies.every_steps and the "solid" field.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include "scene_test_helpers.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/scene/body_series.hpp"
#include "solver/scene/run.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::error_of;
namespace fs = std::filesystem;

namespace {

// Two spheres in a closed 4 x 4 x 8 cm box: one dropped 0.5 mm onto the floor (at rest on it
// well before t = 0.2 s), one driven sideways.
json two_body_scene() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.08], "dx": 0.004,
               "boundaries": {"x": "reflecting", "y": "reflecting", "z": "reflecting"}},
    "particles": {
      "materials": [{"name": "grain", "density": 2500, "normal_stiffness": 1e4,
                     "restitution": 0.5, "friction": 0.4}],
      "bodies": [{"shape": "ball", "position": [0.02, 0.02, 0.0045]},
                 {"shape": "ball", "position": [0.01, 0.02, 0.04], "velocity": [0.05, 0, 0],
                  "angular_velocity": [0, 0, 3], "driven": true}]
    },
    "output": {"every_steps": 100},
    "numerics": {"dt": 1e-3, "steps": 200}
  })");
  s["particles"]["shapes"] = rwmi::scene::testing::one_shape("ball", "sphere", 0.004);
  return s;
}

json lbm_fluid() {
  return {{"model", "lbm"}, {"viscosity", 1e-6}};
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> cells_of(const std::string& line) {
  std::vector<double> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(std::stod(cell));
  return cells;
}

fs::path run_quietly(const Scene& scene, const std::string& name) {
  RunOptions options;
  options.out_dir = fs::temp_directory_path() / ("rwmi_test_body_outputs_" + name);
  options.log = nullptr;
  options.threads = 1;
  fs::remove_all(*options.out_dir);
  run_scene(scene, options);
  return *options.out_dir;
}

}  // namespace

TEST(DrivenBodyScene, ParsesAndMovesAtItsPrescribedVelocity) {
  const Scene s = build_scene(two_body_scene(), ".");
  ASSERT_EQ(s.bodies.initial.size(), 2u);
  EXPECT_FALSE(s.bodies.initial[0].driven);
  EXPECT_TRUE(s.bodies.initial[1].driven);
  Simulation sim(s);
  ASSERT_TRUE(sim.dem()->bodies().driven[1]);
  for (int k = 0; k < 10; ++k) sim.advance();
  const Vec3 expected = Vec3(0.01, 0.02, 0.04) + sim.time() * Vec3(0.05, 0, 0);
  EXPECT_LT((sim.dem()->bodies().position[1] - expected).norm(), 1e-14);  // no gravity on it
  EXPECT_LT((sim.dem()->bodies().angular_velocity_world(1) - Vec3(0, 0, 3)).norm(), 1e-12);
}

TEST(DrivenBodyScene, FixedAndDrivenTogetherAreRefused) {
  json scene = two_body_scene();
  scene["particles"]["bodies"][1]["fixed"] = true;
  const InputError e = error_of(scene);
  EXPECT_EQ(e.key(), "particles.bodies[1].driven");
  scene["particles"]["bodies"][1]["fixed"] = false;
  scene["particles"]["bodies"][1]["driven"] = "yes";
  EXPECT_EQ(error_of(scene).key(), "particles.bodies[1].driven");
}

// Default: a row per body at the output steps 0, 100, 200 of the VTK series.
TEST(BodiesCsv, RowsAtTheOutputStepsAndValuesOfTheDemState) {
  const Scene scene = build_scene(two_body_scene(), ".");
  const fs::path dir = run_quietly(scene, "default");
  const auto lines = lines_of(dir / "bodies.csv");
  ASSERT_EQ(lines.size(), 1u + 3u * 2u);
  EXPECT_EQ(lines[0],
            "step,time,id,x,y,z,vx,vy,vz,wx,wy,wz,fx_hydro,fy_hydro,fz_hydro,tx_hydro,ty_hydro,"
            "tz_hydro,fx_contact,fy_contact,fz_contact");
  EXPECT_EQ(lines[0], body_series_header());
  // The same scene stepped here (one thread, as the run): the last rows are its final state,
  // to the last bit (the numbers are written in round-trip form).
  const ScopedThreadCount threads(1);
  Simulation sim(scene);
  for (int k = 0; k < 200; ++k) sim.advance();
  const dem::RigidBodies& b = sim.dem()->bodies();
  for (std::size_t i = 0; i < 2; ++i) {
    const std::vector<double> row = cells_of(lines[5 + i]);
    ASSERT_EQ(row.size(), 21u);
    EXPECT_EQ(row[0], 200);
    EXPECT_EQ(row[1], sim.time());
    EXPECT_EQ(row[2], static_cast<double>(i));
    std::vector<Vec3> expected = {
        b.position[i],       b.velocity[i],        b.angular_velocity_world(i),
        b.external_force[i], b.external_torque[i], b.contact_force[i]};
    for (std::size_t v = 0; v < expected.size(); ++v)
      for (int a = 0; a < 3; ++a) EXPECT_EQ(row[3 + 3 * v + a], expected[v][a]) << i << " " << v;
  }
  // The body resting on the floor carries its weight (no fluid: no buoyancy); the rolling
  // resistance and friction have stopped it (1 % allows a residual oscillation of the contact).
  const double weight = b.mass[0] * 9.81;
  EXPECT_NEAR(b.contact_force[0].z(), weight, 0.01 * weight);
  EXPECT_EQ(b.contact_force[1], Vec3::Zero());  // the driven body touches nothing
}

// output.bodies.every_steps = 4 over 10 steps: steps 0, 4, 8 and the final step 10.
TEST(BodiesCsv, EveryStepsOfItsOwn) {
  json scene = two_body_scene();
  scene["output"]["bodies"] = {{"every_steps", 4}, {"surfaces", false}};
  scene["numerics"]["steps"] = 10;
  const fs::path dir = run_quietly(build_scene(scene, "."), "every4");
  const auto lines = lines_of(dir / "bodies.csv");
  ASSERT_EQ(lines.size(), 1u + 4u * 2u);
  std::vector<double> steps;
  for (std::size_t k = 1; k < lines.size(); k += 2) steps.push_back(cells_of(lines[k])[0]);
  EXPECT_EQ(steps, (std::vector<double>{0, 4, 8, 10}));
}

TEST(BodiesCsv, EveryStepsIsValidated) {
  for (const json& bad : {json(0), json(-3), json(2.5), json("often")}) {
    json scene = two_body_scene();
    scene["output"]["bodies"] = {{"every_steps", bad}};
    const InputError e = error_of(scene);
    EXPECT_EQ(e.key(), "output.bodies.every_steps") << bad;
  }
}

TEST(ParticlesVtp, WritesHydrodynamicAndContactForces) {
  json scene = two_body_scene();
  scene["output"]["bodies"] = {{"surfaces", false}};
  const Scene s = build_scene(scene, ".");
  const fs::path dir = run_quietly(s, "vtp");
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "particles_000200.vtp").c_str());
  reader->Update();
  vtkPointData* data = reader->GetOutput()->GetPointData();
  const ScopedThreadCount threads(1);
  Simulation sim(s);
  for (int k = 0; k < 200; ++k) sim.advance();
  const dem::RigidBodies& b = sim.dem()->bodies();
  for (const char* name : {"hydro_force", "hydro_torque", "contact_force"}) {
    vtkDataArray* a = data->GetArray(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->GetNumberOfComponents(), 3) << name;
    EXPECT_EQ(a->GetNumberOfTuples(), 2) << name;
  }
  vtkDataArray* contact = data->GetArray("contact_force");
  for (int a = 0; a < 3; ++a)  // float32 in the file
    EXPECT_NEAR(contact->GetComponent(0, a), b.contact_force[0][a],
                1e-6 * b.contact_force[0].norm() + 1e-30);
  EXPECT_GT(contact->GetComponent(0, 2), 0.0);
}

TEST(SolidField, NeedsLbmAndParticles) {
  json scene = two_body_scene();
  scene["fluid"] = lbm_fluid();
  scene["output"]["fields"] = {"velocity", "solid"};
  const Scene s = build_scene(scene, ".");
  EXPECT_TRUE(s.output.write_solid);
  EXPECT_TRUE(s.output.write_velocity);
  EXPECT_FALSE(s.output.write_density);

  scene["output"]["fields"] = {"velocity"};
  EXPECT_FALSE(build_scene(scene, ".").output.write_solid);  // not written unless asked

  scene["output"]["fields"] = {"solid", "solid"};
  EXPECT_EQ(error_of(scene).key(), "output.fields[1]");

  json dry = two_body_scene();  // particles without lbm
  dry["output"]["fields"] = {"solid"};
  EXPECT_EQ(error_of(dry).key(), "output.fields");

  json fluid_only = two_body_scene();  // lbm without particles
  fluid_only.erase("particles");
  fluid_only["fluid"] = lbm_fluid();
  fluid_only["output"]["fields"] = {"velocity", "solid"};
  EXPECT_EQ(error_of(fluid_only).key(), "output.fields");
}

// Until the coupling provides the solid map (Simulation::solid_map() is null), "solid" writes
// no array; the other fields are written as before.
// With lbm and bodies the map is the fluid-particle coupling's node owners: one entry per node,
// the bodies' solid nodes carry their ids and match f >= 1 at the node centres exactly.
TEST(SolidField, MapIsTheCouplingsNodeOwners) {
  json scene = two_body_scene();
  scene["fluid"] = lbm_fluid();
  scene["output"]["fields"] = {"density", "solid"};
  scene["numerics"]["steps"] = 2;
  const Scene s = build_scene(scene, ".");
  Simulation sim(s);
  ASSERT_NE(sim.solid_map(), nullptr);
  EXPECT_EQ(sim.fluid_fields().solid, sim.solid_map());
  const std::vector<std::int32_t>& map = *sim.solid_map();
  ASSERT_EQ(map.size(), static_cast<std::size_t>(sim.grid().node_count()));
  std::size_t owned = 0;
  for (const std::int32_t o : map) owned += o >= 0 ? 1 : 0;
  EXPECT_EQ(owned, sim.fluid_bodies()->stats().solid_nodes);
  EXPECT_GT(owned, 0u);
  EXPECT_EQ(sim.fluid_bodies()->mismatches(sim.body_kinematics()), 0u);
}

// With a map (what the coupling will provide through Simulation::solid_map) the field is an
// Int32 point array `solid` of fields_*.vti, node for node.
TEST(SolidField, WrittenAsInt32WhenTheMapExists) {
  json scene = two_body_scene();
  scene["fluid"] = lbm_fluid();
  scene["output"]["fields"] = {"solid"};
  const Scene s = build_scene(scene, ".");
  Simulation sim(s);
  const fs::path dir = fs::temp_directory_path() / "rwmi_test_body_outputs_solid";
  fs::remove_all(dir);
  SceneOutput output(s, dir, sim.grid(), sim.sampler());
  std::vector<std::int32_t> solid(sim.grid().node_count(), -1);
  solid[3] = 0;
  solid[solid.size() - 1] = 1;
  FluidFields fields;
  fields.solid = &solid;
  output.write(0, 0.0, sim.solutes(), {}, fields);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "fields_000000.vti").c_str());
  reader->Update();
  vtkDataArray* a = reader->GetOutput()->GetPointData()->GetArray("solid");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_INT);
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(solid.size()));
  for (vtkIdType n = 0; n < a->GetNumberOfTuples(); ++n) ASSERT_EQ(a->GetTuple1(n), solid[n]) << n;
}
