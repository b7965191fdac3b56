// The rwmi command line, run as a separate process: exit codes (0 ok, 2 bad input), messages
// that name key, value and valid range, files written by `run`, nothing written by `check` or
// by a rejected scene, --set overrides and --version.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/rwmi_process.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using Result = rwmi_testing::ProcessResult;

// Runs `rwmi <arguments>` in folder `cwd`.
Result rwmi(const std::string& arguments, const fs::path& cwd = fs::temp_directory_path()) {
  return rwmi_testing::run_rwmi(arguments, cwd);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_test_cli_" + name);
  return dir;
}

// 2000 particles in a 1 cm cube, 10 steps, output every 5 steps: well under a second.
const char* kSmallScene = R"({
  "domain": {"min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "dx": 1e-3},
  "fluid": {"model": "constant", "velocity": [1, 0, 0]},
  "solute": {"diffusion": 1e-4, "sources": [
    {"type": "point", "position": [0.005, 0.005, 0.005], "count": 2000}]},
  "output": {"dir": "result", "every_steps": 5, "particles": {"subsample": 100}},
  "numerics": {"dt": 1e-4, "steps": 10}
})";

fs::path write_scene(const fs::path& dir, const std::string& text,
                     const std::string& name = "scene.json") {
  std::ofstream(dir / name) << text;
  return dir / name;
}

size_t file_count(const fs::path& dir) {
  size_t n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) n += entry.is_regular_file();
  return n;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(RwmiCli, Version) {
  const Result r = rwmi("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "rwmi 0.")) << r.output;
}

TEST(RwmiCli, RunWritesSeriesAndSummary) {
  const fs::path dir = fresh_dir("run");
  write_scene(dir, kSmallScene);
  const Result r = rwmi("run scene.json --threads 2", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "balanced")) << r.output;
  EXPECT_TRUE(has(r.output, "particle-steps/s")) << r.output;
  for (const char* name : {"fields.pvd", "solute.pvd", "fields_000000.vti", "fields_000005.vti",
                           "fields_000010.vti", "solute_000010.vtp", "scene.json", "summary.json"})
    EXPECT_TRUE(fs::exists(dir / "result" / name)) << name;
  for (const auto& entry : fs::directory_iterator(dir / "result"))
    EXPECT_FALSE(has(entry.path().filename().string(), ".tmp-")) << entry.path();
}

TEST(RwmiCli, OutOptionAndSetOverrides) {
  const fs::path dir = fresh_dir("set");
  write_scene(dir, kSmallScene);
  const Result r = rwmi(
      "run scene.json --out elsewhere --set numerics.steps=3 --set output.every_steps=1 "
      "--set solute.seed=7 -q",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "result"));
  EXPECT_TRUE(fs::exists(dir / "elsewhere" / "fields_000003.vti"));
  EXPECT_FALSE(fs::exists(dir / "elsewhere" / "fields_000004.vti"));
  // The scene as run records the overrides.
  std::ifstream in(dir / "elsewhere" / "scene.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(has(text, "\"seed\": 7")) << text;
}

TEST(RwmiCli, UnknownSetPathFailsWithExit2) {
  const fs::path dir = fresh_dir("set_unknown");
  write_scene(dir, kSmallScene);
  const Result r = rwmi("run scene.json --set numerics.time_step=1e-4", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "numerics.time_step")) << r.output;
  EXPECT_TRUE(has(r.output, "dt")) << r.output;  // lists the valid keys
  EXPECT_EQ(file_count(dir), 1u);                // only the scene file
}

TEST(RwmiCli, BadSceneExit2WithKeyValueRangeAndNothingWritten) {
  const fs::path dir = fresh_dir("bad");
  std::string bad = kSmallScene;
  bad.replace(bad.find("\"diffusion\": 1e-4"), 17, "\"diffusion\": -5");
  write_scene(dir, bad);
  const Result r = rwmi("run scene.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "solute.diffusion")) << r.output;
  EXPECT_TRUE(has(r.output, "-5")) << r.output;
  EXPECT_TRUE(has(r.output, ">= 0 [m^2/s]")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "result"));
  EXPECT_EQ(file_count(dir), 1u);

  write_scene(dir, "{ not json", "broken.json");
  const Result broken = rwmi("run broken.json", dir);
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_TRUE(has(broken.output, "broken.json")) << broken.output;

  const Result missing = rwmi("run no_such_scene.json", dir);
  EXPECT_EQ(missing.exit_code, 2) << missing.output;

  const Result bad_threads = rwmi("run scene.json --threads many", dir);
  EXPECT_EQ(bad_threads.exit_code, 2) << bad_threads.output;
  EXPECT_FALSE(fs::exists(dir / "result"));
}

TEST(RwmiCli, CheckPrintsThePlanAndWritesNothing) {
  const fs::path dir = fresh_dir("check");
  write_scene(dir, kSmallScene);
  const Result r = rwmi("check scene.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* part : {"valid", "units: dx = 0.001 m", "10 steps", "3 outputs", "rwm on",
                           "lbm off", "memory estimate", "2000 particles"})
    EXPECT_TRUE(has(r.output, part)) << part << "\n" << r.output;
  EXPECT_EQ(file_count(dir), 1u);

  const Result d = rwmi("check", dir);  // the embedded default scene
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_TRUE(has(d.output, "100000 particles")) << d.output;
  EXPECT_TRUE(has(d.output, "25 outputs")) << d.output;
  EXPECT_TRUE(has(d.output, "lbm on   dem on   fluid-particle on   solute-particle on"))
      << d.output;
  EXPECT_EQ(file_count(dir), 1u);
}

TEST(RwmiCli, ShippedScenesAreValid) {
  for (const char* name : {"default.json", "paper_3_1_no_flow.json", "paper_3_1_constant_flow.json",
                           "lbm_channel_solute.json", "dem_pour.json", "dem_pour_AD.json",
                           "fluid_particle_settling.json", "paper_3_2_A.json", "paper_3_2_B.json",
                           "paper_3_2_C.json", "paper_3_2_sphere.json"}) {
    const Result r = rwmi(std::string("check '") + RWMI_SCENES_DIR + "/" + name + "'");
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.output;
  }
}

namespace {
std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(RwmiCli, OutputDoesNotDependOnTheThreadCount) {
  // The walk is keyed by (seed, particle id, step) and binning is exact integer counting, so
  // the files of a 1-thread and a 2-thread run must be byte-identical.
  const fs::path dir = fresh_dir("threads");
  write_scene(dir, kSmallScene);
  ASSERT_EQ(rwmi("run scene.json -q --threads 1 --out one", dir).exit_code, 0);
  ASSERT_EQ(rwmi("run scene.json -q --threads 2 --out two", dir).exit_code, 0);
  for (const char* name : {"fields_000010.vti", "solute_000010.vtp", "fields.pvd"}) {
    const std::string a = read_file(dir / "one" / name), b = read_file(dir / "two" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between 1 and 2 threads";
  }
}

// A fully periodic lattice Boltzmann box under a body force g = 10 m/s^2 accelerates uniformly,
// u = g t: with dx = dt = 1e-3 (1 lattice velocity = 1 m/s) Mach = u / c_s passes the guard's
// limit 0.5 at u = 0.289 m/s, i.e. step 29-30. The outputs at steps 0, 10 and 20 must stay
// intact and listed by fields.pvd, and the exit code must be 3 with the step and the cell named.
const char* kLbmBlowUpScene = R"({
  "domain": {"min": [0, 0, 0], "max": [0.008, 0.008, 0.008], "dx": 1e-3},
  "fluid": {"model": "lbm", "viscosity": 1e-4, "body_force": [10, 0, 0],
            "expected_velocity": 0.05},
  "output": {"dir": "result", "every_steps": 10},
  "numerics": {"dt": 1e-3, "steps": 100}
})";

TEST(RwmiCli, LbmBlowUpExits3WithEarlierOutputsIntact) {
  const fs::path dir = fresh_dir("lbm_blow_up");
  write_scene(dir, kLbmBlowUpScene);
  const Result r = rwmi("run scene.json", dir);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("numerical instability at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lbm cell"), std::string::npos) << r.output;
  for (const char* f : {"fields_000000.vti", "fields_000010.vti", "fields_000020.vti"}) {
    ASSERT_TRUE(fs::exists(dir / "result" / f)) << f;
    std::ifstream in(dir / "result" / f);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("</VTKFile>"), std::string::npos) << f << " is truncated";
    EXPECT_NE(text.find("Name=\"density\""), std::string::npos) << f;
    EXPECT_NE(text.find("Name=\"velocity\""), std::string::npos) << f;
  }
  std::ifstream pvd(dir / "result" / "fields.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("fields_000020.vti"), std::string::npos);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}

TEST(RwmiCli, LbmCheckPrintsLatticeNumbersAndBadKeysExit2) {
  const fs::path dir = fresh_dir("lbm_check");
  write_scene(dir, kLbmBlowUpScene);
  const Result ok = rwmi("check scene.json", dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  for (const char* text : {"tau = 0.8", "lattice viscosity = 0.1", "Mach = ", "grid Reynolds",
                           "fluid: lbm (D3Q19), collision trt"})
    EXPECT_NE(ok.output.find(text), std::string::npos) << text << "\n" << ok.output;
  const Result bad = rwmi("check scene.json --set fluid.viscosity=-1", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("fluid.viscosity"), std::string::npos) << bad.output;
  const Result face = rwmi("check scene.json --set fluid.boundaries.z_min=\"no_slip\"", dir);
  EXPECT_EQ(face.exit_code, 2);
  EXPECT_NE(face.output.find("fluid.boundaries.z_min"), std::string::npos) << face.output;
}

// The default scene with fewer particles and steps: snapshots and a movie, no display needed.
TEST(RwmiCli, DefaultLikeSceneWritesSnapshotsAndMovie) {
  const fs::path dir = fresh_dir("render");
  const Result r = rwmi(
      "run --out result --set solute.sources.0.count=20000 --set numerics.end_time=0.01 "
      "--set output.render.every=25 --set output.render.size=[160,120]",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("snapshots: 3 frame(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n  render "), std::string::npos) << r.output;  // its stage row
  for (const char* f : {"frame_00000000.png", "frame_00000025.png", "frame_00000050.png"})
    EXPECT_GT(fs::file_size(dir / "result" / "snapshots" / f), 1000u) << f;
  const bool mp4 = fs::exists(dir / "result" / "movie.mp4");
  const bool ogv = fs::exists(dir / "result" / "movie.ogv");
  EXPECT_TRUE(mp4 || ogv);
  EXPECT_GT(fs::file_size(dir / "result" / (mp4 ? "movie.mp4" : "movie.ogv")), 1000u);
  // The default scene is the paper's §3.2 case: h(t) as CSV and chart, stages and Re/Pe.
  EXPECT_GT(fs::file_size(dir / "result" / "boundary_height.png"), 1000u);
  std::ifstream csv(dir / "result" / "boundary_height.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time,height,", 0), 0u) << header;
  EXPECT_TRUE(has(r.output, "boundary height: layer C0 = ")) << r.output;
  EXPECT_TRUE(has(r.output, "Re = ")) << r.output;

  // Synthetic experiment frames (two charts standing in for video frames at t = 0 and 5 ms)
  // next to the snapshots, and an experiment h(t) over the run's.
  fs::create_directories(dir / "experiment");
  std::ofstream(dir / "experiment" / "h.csv") << "time,height\n0,0.05\n0.005,0.0501\n0.01,0.0502\n";
  for (const char* name : {"frame_0.png", "frame_1.png"}) {
    const Result c = rwmi(std::string("chart experiment/h.csv --x time --y height --width 120 "
                                      "--height 160 --out experiment/") +
                              name,
                          dir);
    ASSERT_EQ(c.exit_code, 0) << c.output;
  }
  const Result p = rwmi("panel result --images experiment --fps 200 --t0 0 --height 120", dir);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(has(p.output, "2 pairs")) << p.output;
  for (const char* f : {"panel_0000.png", "panel_0001.png", "panels.png"})
    EXPECT_GT(fs::file_size(dir / "result" / "panels" / f), 1000u) << f;
  const Result overlay = rwmi(
      "chart result/boundary_height.csv --x time --y height --overlay experiment/h.csv --out "
      "h.png",
      dir);
  ASSERT_EQ(overlay.exit_code, 0) << overlay.output;
  EXPECT_TRUE(has(overlay.output, "2 series")) << overlay.output;
  EXPECT_GT(fs::file_size(dir / "h.png"), 1000u);
}

// The dry DEM scene: `check` refuses a DEM step above the critical one (exit 2, the key, the
// allowed value, nothing written); a short run writes the particle series and draws the
// particle surfaces into the snapshots.
TEST(RwmiCli, ParticleSceneChecksTheDemStepAndWritesSurfaces) {
  const fs::path dir = fresh_dir("particles");
  const std::string scene = std::string("'") + RWMI_SCENES_DIR + "/dem_pour.json'";
  const Result bad = rwmi("check " + scene + " --set numerics.dem_dt=1e-3 --set output.dir=x", dir);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("numerics.dem_dt"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("critical step"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
  const Result ok = rwmi("check " + scene, dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("bodies: 500, shapes"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("sub-steps per step"), std::string::npos) << ok.output;

  const Result r =
      rwmi("run " + scene +
               " --out result --set particles.fill.0.count=10 --set numerics.end_time=0.02 "
               "--set output.every_time=0.01 --set output.render.every=10 "
               "--set output.render.size=[160,120] --set output.render.movie=false",
           dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bodies (dem): 10 bodies"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n  dem "), std::string::npos) << r.output;  // its stage row
  for (const char* f :
       {"bodies.csv", "particles.pvd", "particle_surfaces.pvd", "particles_000020.vtp",
        "particle_surfaces_000020.vtp", "snapshots/frame_00000020.png"})
    EXPECT_GT(fs::file_size(dir / "result" / f), 200u) << f;
}

// lbm + particles: `check` estimates the bodies' peak lattice velocity; a glass sphere settling
// at ~0.6 dx/dt is refused (exit 2) naming numerics.dt and the other keys, a nearly neutrally
// buoyant one passes and the estimate is printed.
TEST(RwmiCli, CheckRefusesBodiesFasterThanTheStableLatticeVelocity) {
  const fs::path dir = fresh_dir("body_speed");
  const std::string sphere = std::string(RWMI_SCENES_DIR) + "/../../data/particles/sphere.json";
  write_scene(dir, R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.08], "dx": 0.001,
               "boundaries": {"x": "reflecting", "y": "reflecting", "z": "reflecting"}},
    "fluid": {"model": "lbm", "viscosity": 1e-6},
    "particles": {"shapes": [{"name": "ball", "file": ")" +
                       sphere + R"(",
                              "equivalent_radius": 0.004}],
                  "materials": [{"name": "glass", "density": 2500}],
                  "bodies": [{"shape": "ball", "position": [0.02, 0.02, 0.04]}]},
    "output": {"dir": "x", "every_steps": 10},
    "numerics": {"dt": 1e-3, "steps": 10, "collision": "regularized"}
  })");
  const Result bad = rwmi("check scene.json", dir);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  for (const char* text : {"numerics.dt", "domain.dx", "numerics.collision", "terminal settling"})
    EXPECT_TRUE(has(bad.output, text)) << text << "\n" << bad.output;
  const Result ok = rwmi("check scene.json --set particles.materials.0.density=1001", dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(has(ok.output, "body speed: shape ball, material glass")) << ok.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// An output folder that exists but takes no files is refused before the run (exit 2, nothing
// written); one that cannot be created likewise.
TEST(RwmiCli, UnwritableOutputFolderIsRefusedBeforeTheRun) {
  const fs::path dir = fresh_dir("unwritable");
  write_scene(dir, kSmallScene);
  for (const char* out : {"/proc", "/proc/rwmi_no_such_folder"}) {
    const Result r = rwmi(std::string("run scene.json -q --out ") + out, dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r.output, "output.dir")) << r.output;
  }
}

// A disk that fills during the run (a 48 KiB tmpfs; skipped where mounting is not allowed):
// exit 1 with one message naming the file and the cause; every file under its final name is
// complete, every .pvd lists only files that exist, and no temporary file is left.
TEST(RwmiCli, FullDiskDuringRunKeepsEarlierFilesIntact) {
  const fs::path dir = fresh_dir("full_disk");
  const fs::path mnt = dir / "small_disk";
  fs::create_directories(mnt);
  if (std::system(
          ("mount -t tmpfs -o size=48k tmpfs '" + mnt.string() + "' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root); AtomicFile.FullDisk* covers it";
  std::string scene = kSmallScene;
  scene.replace(scene.find("\"every_steps\": 5"), 16, "\"every_steps\": 1");
  scene.replace(scene.find("\"steps\": 10"), 11, "\"steps\": 400");
  write_scene(dir, scene);
  const Result r = rwmi("run scene.json -q --out '" + mnt.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "No space left on device")) << r.output;
  EXPECT_TRUE(has(r.output, "intact")) << r.output;
  EXPECT_LT(r.output.size(), 2000u);
  std::size_t listed = 0;
  for (const auto& entry : fs::directory_iterator(mnt)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << "temporary left: " << name;
    if (entry.path().extension() != ".pvd") continue;
    std::ifstream in(entry.path());
    const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(has(xml, "</VTKFile>")) << name;
    for (std::size_t at = xml.find("file=\""); at != std::string::npos;
         at = xml.find("file=\"", at + 1)) {
      const std::string file = xml.substr(at + 6, xml.find('"', at + 6) - at - 6);
      std::ifstream data(mnt / file, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(data)),
                              std::istreambuf_iterator<char>());
      EXPECT_NE(bytes.rfind("</VTKFile>"), std::string::npos) << file << " is incomplete";
      ++listed;
    }
  }
  EXPECT_GT(listed, 0u) << "the disk filled before the first output";
  std::system(("umount '" + mnt.string() + "'").c_str());
}
