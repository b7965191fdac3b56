// Checkpoint and restart (output.checkpoint, RunOptions::restart_dir; issue 16): a run continued
// from a checkpoint ends bit-identical to the same run done in one go -- the final state
// (populations, body states with their contact history, solute positions by id) and every
// output file (VTK series, .pvd lists, bodies.csv) -- for LBM + solute, for bodies with DEM
// contacts and solute, and for all couplings on. Continued both ways: a finished run whose
// numerics.steps is raised, and a run cut off mid-way (its later files and checkpoints
// deleted, a partial row left in bodies.csv). A changed scene key, a truncated, corrupt
// (one flipped byte) or foreign checkpoint is refused naming the key or the file.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "solver/common/error.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/scene/run.hpp"
#include "solver/scene/run_checkpoint.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/support/settling_pair_scene.hpp"
#include "tests/support/unique_temp_dir.hpp"
#include "tests/unit/scene/scene_test_helpers.hpp"

using namespace rwmi;
using namespace rwmi::scene;
using nlohmann::json;
using rwmi::scene::testing::contains;
namespace fs = std::filesystem;

namespace {

json shape(const char* name, const char* file, double radius) {
  return {{"name", name},
          {"file", std::string(RWMI_SOURCE_DIR) + "/data/particles/" + file + ".json"},
          {"equivalent_radius", radius}};
}

// LBM channel flow carrying a solute band (float populations, AA streaming).
json lbm_solute_scene() {
  return json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.016, 0.004, 0.012], "dx": 1e-3,
               "boundaries": {"x": "periodic", "y": "periodic", "z": "reflecting"}},
    "fluid": {"model": "lbm", "viscosity": 1e-6, "density": 1000,
              "body_force": [1.953125e-5, 0, 0],
              "boundaries": {"z_min": "no_slip", "z_max": "no_slip"}},
    "solute": {"diffusion": 1e-8, "total_mass": 1e-6, "seed": 1, "binning": "cic",
               "sources": [{"type": "band", "axis": "x", "center": 0.008, "thickness": 0.004,
                            "count": 3000}]},
    "output": {"every_steps": 10, "fields": ["concentration", "velocity", "density"],
               "checkpoint": {"every_steps": 15, "keep": 10}},
    "numerics": {"dt": 0.02, "steps": 60, "precision": "float"}
  })");
}

// Three bodies dropped onto each other and the floor through a solute cloud, no fluid: DEM
// pair and wall contacts (tangential springs and warm starts carried over the restart).
json dem_solute_scene() {
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.02, 0.02, 0.03], "dx": 1e-3,
               "boundaries": "reflecting"},
    "particles": {
      "materials": [{"name": "grain", "density": 2500, "normal_stiffness": 1e4,
                     "restitution": 0.5, "friction": 0.4}],
      "gravity": [0, 0, -9.81],
      "bodies": [{"shape": "ball", "position": [0.01, 0.01, 0.0031]},
                 {"shape": "A", "position": [0.0105, 0.0098, 0.0095], "velocity": [0, 0, -0.2]},
                 {"shape": "ball", "position": [0.0095, 0.0102, 0.0158],
                  "velocity": [0, 0, -0.3]}]
    },
    "solute": {"diffusion": 1e-7, "total_mass": 1e-6, "seed": 4,
               "sources": [{"type": "box", "min": [0.001, 0.001, 0.001],
                            "max": [0.019, 0.019, 0.029], "count": 3000}]},
    "output": {"every_steps": 10, "checkpoint": {"every_steps": 15, "keep": 10}},
    "numerics": {"dt": 1e-3, "steps": 60}
  })");
  s["particles"]["shapes"] = json::array({shape("ball", "sphere", 0.003), shape("A", "A", 0.003)});
  return s;
}

// Two free bodies settling through a lattice-Boltzmann fluid with solute, onto each other:
// fluid-particle (links, q warm starts, refill) and solute-particle couplings, DEM contacts.
json all_couplings_scene() {
  json s = rwmi_testing::settling_pair_scene(std::string(RWMI_SOURCE_DIR) + "/data/particles");
  s["output"]["checkpoint"] = {{"every_steps", 15}, {"keep", 10}};
  return s;
}

Scene with_steps(json j, long long steps) {
  j["numerics"]["steps"] = steps;
  return build_scene(j, ".");
}

RunSummary run_in(const Scene& scene, const fs::path& dir, bool restart = false) {
  RunOptions options;
  options.out_dir = dir;
  options.log = nullptr;
  if (restart) options.restart_dir = dir;
  return run_scene(scene, options);
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The output files a continued run must reproduce exactly: all but summary.json (wall times)
// and the checkpoints (their stage times).
std::set<std::string> output_files(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "summary.json")
      names.insert(e.path().filename().string());
  return names;
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  const std::set<std::string> names = output_files(a);
  EXPECT_EQ(names, output_files(b));
  EXPECT_GT(names.size(), 10u);
  for (const std::string& name : names)
    EXPECT_TRUE(bytes_of(a / name) == bytes_of(b / name)) << name << " differs";
}

bool same_bits(double x, double y) {
  return std::memcmp(&x, &y, sizeof x) == 0;
}

bool same_bits(const Vec3& x, const Vec3& y) {
  return same_bits(x.x(), y.x()) && same_bits(x.y(), y.y()) && same_bits(x.z(), y.z());
}

// The final states, restored from the two runs' last checkpoints, compared bit for bit.
void expect_same_state(const Scene& scene, const fs::path& a, const fs::path& b) {
  Simulation sa(scene), sb(scene);
  const io::Checkpoint ca = io::read_newest_checkpoint(a), cb = io::read_newest_checkpoint(b);
  read_section(ca, "simulation", [&](StateReader& in) { sa.restore_state(in); });
  read_section(cb, "simulation", [&](StateReader& in) { sb.restore_state(in); });
  ASSERT_EQ(sa.step(), scene.numerics.steps);
  ASSERT_EQ(sb.step(), scene.numerics.steps);
  if (sa.fluid()) {
    std::size_t differ = 0;
    for (index_t n = 0; n < sa.fluid()->node_count(); ++n)
      for (int i = 0; i < 19; ++i)
        differ += !same_bits(sa.fluid()->population(i, n), sb.fluid()->population(i, n));
    EXPECT_EQ(differ, 0u) << "populations differ";
    if (sa.solid_map()) {
      EXPECT_EQ(*sa.solid_map(), *sb.solid_map());
    }
  }
  if (sa.dem()) {
    const dem::RigidBodies &x = sa.dem()->bodies(), &y = sb.dem()->bodies();
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_TRUE(same_bits(x.position[i], y.position[i])) << "body " << i;
      EXPECT_TRUE(same_bits(x.velocity[i], y.velocity[i])) << "body " << i;
      EXPECT_TRUE(same_bits(x.angular_velocity[i], y.angular_velocity[i])) << "body " << i;
      EXPECT_TRUE(x.orientation[i].coeffs() == y.orientation[i].coeffs()) << "body " << i;
    }
  }
  std::map<std::uint64_t, Vec3> pa, pb;
  for (std::size_t i = 0; i < sa.solutes().size(); ++i)
    pa[sa.solutes().id[i]] = sa.solutes().position(i);
  for (std::size_t i = 0; i < sb.solutes().size(); ++i)
    pb[sb.solutes().id[i]] = sb.solutes().position(i);
  ASSERT_EQ(pa.size(), pb.size());
  std::size_t differ = 0;
  for (const auto& [id, x] : pa) differ += !(pb.count(id) && same_bits(x, pb.at(id)));
  EXPECT_EQ(differ, 0u) << "solute positions differ";
  EXPECT_EQ(sa.ledger().summary(), sb.ledger().summary());
}

// As if the run had been killed after step 30: the later checkpoints and VTK files gone, the
// .pvd lists and bodies.csv longer than at the checkpoint (plus a partial row).
void cut_after_step_30(const fs::path& dir) {
  for (const char* step : {"step_00000045", "step_00000060"})
    fs::remove_all(dir / "checkpoints" / step);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    for (const char* later : {"_000040.", "_000050.", "_000060."})
      if (name.find(later) != std::string::npos) fs::remove(e.path());
  }
  if (fs::exists(dir / "bodies.csv")) std::ofstream(dir / "bodies.csv", std::ios::app) << "40,0.0";
  fs::remove(dir / "summary.json");
}

// One go, then (1) 30 steps continued to 60 by raising numerics.steps and (2) 60 steps cut
// off after the checkpoint of step 30 and restarted: all three end the same.
void expect_restarts_bit_identical(const json& scene_json) {
  const Scene full = with_steps(scene_json, 60);
  const fs::path one_go = rwmi_testing::unique_temp_dir("rwmi_ckpt_one_go");
  const fs::path raised = rwmi_testing::unique_temp_dir("rwmi_ckpt_raised");
  const fs::path cut = rwmi_testing::unique_temp_dir("rwmi_ckpt_cut");
  const RunSummary reference = run_in(full, one_go);
  run_in(with_steps(scene_json, 30), raised);
  const RunSummary continued = run_in(full, raised, true);
  run_in(full, cut);
  cut_after_step_30(cut);
  run_in(full, cut, true);
  expect_same_files(one_go, raised);
  expect_same_files(one_go, cut);
  expect_same_state(full, one_go, raised);
  expect_same_state(full, one_go, cut);
  EXPECT_EQ(continued.outputs, reference.outputs);
  EXPECT_EQ(continued.ledger.summary(), reference.ledger.summary());
  if (reference.bodies) {
    EXPECT_EQ(continued.bodies->contacts, reference.bodies->contacts);
    EXPECT_EQ(continued.bodies->dem_steps, reference.bodies->dem_steps);
  }
}

}  // namespace

TEST(Checkpoint, LbmAndSoluteContinueBitIdentical) {
  expect_restarts_bit_identical(lbm_solute_scene());
}

TEST(Checkpoint, BodiesWithContactsContinueBitIdentical) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_ckpt_contacts");
  const RunSummary s = run_in(with_steps(dem_solute_scene(), 60), dir);
  ASSERT_TRUE(s.bodies);
  EXPECT_GT(s.bodies->contacts, 0.0);  // the restart must carry contact history
  EXPECT_GT(s.bodies->max_overlap_ratio, 0.0);
  expect_restarts_bit_identical(dem_solute_scene());
}

TEST(Checkpoint, AllCouplingsContinueBitIdentical) {
  expect_restarts_bit_identical(all_couplings_scene());
}

// The §4 additions: the dispersion observer's series and a walk stepping every 4 steps, cut off
// after the checkpoint of step 30 -- inside a walk interval (28 to 32), whose start poses and
// lattice velocity the checkpoint must carry.
TEST(Checkpoint, DispersionSeriesAndAWalkIntervalContinueBitIdentical) {
  json j = all_couplings_scene();
  j["numerics"]["solute_every"] = 4;
  j["output"]["dispersion"] = {{"every_steps", 5}};
  const Scene full = with_steps(j, 60);
  const fs::path one_go = rwmi_testing::unique_temp_dir("rwmi_ckpt_disp_one_go");
  const fs::path cut = rwmi_testing::unique_temp_dir("rwmi_ckpt_disp_cut");
  run_in(full, one_go);
  run_in(full, cut);
  cut_after_step_30(cut);
  // The series rows written after step 30 go too (a run killed at step 40 had written them).
  std::ofstream(cut / "dispersion.csv", std::ios::app) << "40,0.02,1,2";
  run_in(full, cut, true);
  expect_same_files(one_go, cut);
  expect_same_state(full, one_go, cut);
}

TEST(Checkpoint, KeepsTheNewestCompleteCheckpoints) {
  json j = lbm_solute_scene();
  j["output"]["checkpoint"] = {{"every_steps", 10}};  // keep defaults to 2
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_ckpt_keep");
  run_in(build_scene(j, "."), dir);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"step_00000050", "step_00000060"}));
  for (const char* name : {"state.bin", "scene.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / "checkpoints" / "step_00000060" / name));
  // A new run in the folder overwrites its series: the earlier run's checkpoints go.
  j["numerics"]["steps"] = 30;
  run_in(build_scene(j, "."), dir);
  names.clear();
  for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"step_00000020", "step_00000030"}));
}

TEST(Checkpoint, ChangedSceneKeyIsRefusedNamingIt) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_ckpt_changed");
  run_in(with_steps(lbm_solute_scene(), 30), dir);
  json changed = lbm_solute_scene();
  changed["solute"]["diffusion"] = 2e-8;
  try {
    run_in(build_scene(changed, "."), dir, true);
    ADD_FAILURE() << "a changed scene was continued";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "solute.diffusion") << e.what();
  }
  changed = lbm_solute_scene();
  changed["domain"]["max"][2] = 0.013;
  try {
    run_in(build_scene(changed, "."), dir, true);
    ADD_FAILURE() << "a changed domain was continued";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "domain.max[2]") << e.what();
  }
  // numerics.steps may be raised, output.checkpoint may change; but not below the checkpoint.
  json longer = lbm_solute_scene();
  longer["output"]["checkpoint"] = {{"every_steps", 20}};
  EXPECT_NO_THROW(run_in(with_steps(longer, 40), dir, true));
  try {
    run_in(with_steps(lbm_solute_scene(), 20), dir, true);
    ADD_FAILURE() << "a restart before the checkpoint's step was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.steps") << e.what();
  }
}

TEST(Checkpoint, BadCheckpointFilesAreRefusedNamingTheFile) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_ckpt_bad");
  const Scene scene = with_steps(lbm_solute_scene(), 30);
  run_in(scene, dir);
  const fs::path state = dir / "checkpoints" / "step_00000030" / "state.bin";
  const std::string good = bytes_of(state);
  auto refusal = [&](const std::string& bytes) {
    std::ofstream(state, std::ios::binary | std::ios::trunc) << bytes;
    try {
      run_in(scene, dir, true);
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), state.string())) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << "a bad checkpoint was accepted";
    return std::string();
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  EXPECT_TRUE(contains(refusal(flipped), "corrupt"));
  EXPECT_TRUE(contains(refusal(good.substr(0, good.size() - 100)), "truncated"));
  EXPECT_TRUE(contains(refusal(good.substr(0, 10)), "truncated"));
  std::string foreign = good;
  foreign[0] = 'X';
  EXPECT_TRUE(contains(refusal(foreign), "wrong magic"));
  std::string count = good;
  count[19] = static_cast<char>(0x7f);  // the high byte of the u32 section count
  EXPECT_TRUE(contains(refusal(count), "corrupt"));
  std::string version = good;
  version[8] = 7;  // the u32 format version follows the 8-byte magic
  EXPECT_TRUE(contains(refusal(version), "format version 7"));
  std::ofstream(state, std::ios::binary | std::ios::trunc) << good;
  EXPECT_NO_THROW(run_in(scene, dir, true));
  fs::remove_all(dir / "checkpoints");
  try {
    run_in(scene, dir, true);
    ADD_FAILURE() << "a restart without a checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "none found")) << e.what();
  }
}

TEST(Checkpoint, FileFormatRoundTripsWithItsChecksum) {
  // FNV-1a 64 reference values (the published test vectors).
  EXPECT_EQ(io::fnv1a64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(io::fnv1a64("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(io::fnv1a64("foobar", 6), 0x85944171f73967e8ULL);
  const std::vector<io::CheckpointSection> sections = {{"one", {1, 2, 3}, {}}, {"two", {}, {}}};
  const std::vector<std::uint8_t> bytes = io::encode_checkpoint(sections);
  const auto back = io::decode_checkpoint(bytes, "x/state.bin");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].name, "one");
  EXPECT_EQ(back[0].bytes, sections[0].bytes);
  EXPECT_TRUE(back[1].bytes.empty());
  // A section read past its end is a StateError, not a crash.
  StateReader in(back[0].bytes.data(), back[0].bytes.size(), "section one");
  EXPECT_THROW(in.get<std::uint64_t>(), StateError);
}

TEST(Checkpoint, CheckpointKeysAreValidated) {
  using rwmi::scene::testing::error_of;
  json j = lbm_solute_scene();
  j["output"]["checkpoint"] = {{"every_steps", 0}};
  EXPECT_EQ(error_of(j).key(), "output.checkpoint.every_steps");
  j["output"]["checkpoint"] = {{"every_steps", 5}, {"every_time", 0.1}};
  EXPECT_EQ(error_of(j).key(), "output.checkpoint");
  j["output"]["checkpoint"] = json::object();
  EXPECT_EQ(error_of(j).key(), "output.checkpoint");
  j["output"]["checkpoint"] = {{"every_time", 0.001}};  // below numerics.dt = 0.02 s
  EXPECT_EQ(error_of(j).key(), "output.checkpoint.every_time");
  j["output"]["checkpoint"] = {{"every_steps", 5}, {"keep", 0}};
  EXPECT_EQ(error_of(j).key(), "output.checkpoint.keep");
  j["output"]["checkpoint"] = {{"every_steps", 5}, {"each", 1}};
  EXPECT_EQ(error_of(j).key(), "output.checkpoint.each");
  j["output"]["checkpoint"] = {{"every_time", 0.1}, {"keep", 3}};
  const Scene s = build_scene(j, ".");
  EXPECT_TRUE(s.output.checkpoint.enabled);
  EXPECT_EQ(s.output.checkpoint.keep, 3);
  EXPECT_DOUBLE_EQ(s.output.checkpoint.every_time, 0.1);
}
