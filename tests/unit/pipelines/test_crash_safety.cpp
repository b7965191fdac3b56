// Crash safety of `rwmi run` (issue 16), run as separate processes:
//   - killed with SIGKILL at 20 seeded random moments of a small run with all couplings,
//     checkpoints, bodies.csv and snapshots: after every kill each output file under its final
//     name parses (VTK XML readers, nlohmann for json, PNG signature and end chunk, CSV rows of
//     the header's width, whole blocks of bodies.csv), each .pvd lists only files that exist
//     and parse, every checkpoint under its final name decodes (checksums), and `--restart`
//     continues the run to files byte-identical to an uninterrupted run's (exit 2 with "none
//     found" when the kill came before the first checkpoint);
//   - a full disk (RLIMIT_FSIZE with SIGXFSZ ignored: writes fail with EFBIG) stops the run
//     with exit 1 naming the file, the files written before intact;
//   - an unwritable folder (a file where the checkpoints folder should be) stops it with exit 2
//     naming the folder, the files written before intact;
//   - a checkpoint with one flipped bit is refused by --restart with exit 2 naming the file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/io/checkpoint.hpp"
#include "tests/support/settling_pair_scene.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kBodies = 2;

// Two bodies settling onto each other through an LBM fluid with solute (all couplings), 60
// steps, outputs and checkpoints every 10 steps, bodies.csv every 5, snapshots every 30.
std::string kill_scene() {
  nlohmann::json s =
      rwmi_testing::settling_pair_scene(std::string(RWMI_SOURCE_DIR) + "/data/particles");
  s["output"]["bodies"] = {{"every_steps", 5}};
  s["output"]["render"] = {{"every", 30}, {"size", {64, 64}}, {"movie", false}};
  s["output"]["checkpoint"] = {{"every_steps", 10}};
  return s.dump(1);
}

struct Child {
  pid_t pid = -1;
  fs::path log;
};

// Starts `rwmi run <scene> <extra...> -q` with stdout and stderr in `log`; `file_limit` > 0
// sets RLIMIT_FSIZE (bytes) with SIGXFSZ ignored, so that writes past it fail with EFBIG.
Child start(const fs::path& scene, const std::vector<std::string>& extra, const fs::path& log,
            rlim_t file_limit = 0) {
  std::vector<std::string> args = {RWMI_BINARY, "run", scene.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("-q");
  Child child{fork(), log};
  if (child.pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    if (file_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{file_limit, file_limit};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return child;
}

// Waits for the child: its exit code, or -signal when a signal ended it.
int wait_for(const Child& child) {
  int status = 0;
  waitpid(child.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool parses_as_vtk(const fs::path& file) {
  const std::string text = text_of(file);  // complete: the XML closes after the appended data
  const std::string end = "</VTKFile>\n";
  if (text.size() < end.size() || text.compare(text.size() - end.size(), end.size(), end) != 0)
    return false;
  if (file.extension() == ".vti") {
    vtkNew<vtkXMLImageDataReader> reader;
    if (!reader->CanReadFile(file.c_str())) return false;
    reader->SetFileName(file.c_str());
    reader->Update();
    return reader->GetOutput()->GetNumberOfPoints() == 16 * 16 * 20 &&
           reader->GetOutput()->GetPointData()->GetNumberOfArrays() == 4;
  }
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(file.c_str())) return false;
  reader->SetFileName(file.c_str());
  reader->Update();
  return reader->GetOutput()->GetNumberOfPoints() > 0 &&
         reader->GetOutput()->GetPointData()->GetNumberOfArrays() > 0;
}

bool parses_as_png(const fs::path& file) {
  const std::string t = text_of(file);
  static const std::string signature = "\x89PNG\r\n\x1a\n";
  static const std::string end("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  return t.size() > 20 && t.compare(0, 8, signature) == 0 && t.compare(t.size() - 12, 12, end) == 0;
}

// Complete CSV rows of the header's width; a last row without its newline (a write cut by
// the kill) is not counted. Returns -1 when a complete row has another width.
long csv_rows(const fs::path& file) {
  const std::string t = text_of(file);
  std::istringstream in(t);
  std::string line, header;
  std::getline(in, header);
  const auto width = std::count(header.begin(), header.end(), ',');
  long rows = 0;
  std::size_t at = header.size() + 1;
  while (std::getline(in, line)) {
    at += line.size() + 1;
    if (at > t.size()) break;  // no newline after it: partial
    if (std::count(line.begin(), line.end(), ',') != width) return -1;
    ++rows;
  }
  return rows;
}

// Everything under its final name in `dir` parses; the .pvd lists name existing files only.
void expect_consistent(const fs::path& dir, const std::string& when) {
  SCOPED_TRACE(when);
  for (const fs::path& folder : {dir, dir / "snapshots"}) {
    if (!fs::is_directory(folder)) continue;
    for (const auto& e : fs::directory_iterator(folder)) {
      const fs::path p = e.path();
      const std::string name = p.filename().string(), ext = p.extension().string();
      if (name[0] == '.' || !e.is_regular_file()) continue;  // temporaries are not outputs
      bool ok = true;
      if (ext == ".vti" || ext == ".vtp") ok = parses_as_vtk(p);
      if (ext == ".png") ok = parses_as_png(p);
      if (ext == ".json") ok = !json::parse(text_of(p), nullptr, false).is_discarded();
      if (ext == ".csv") ok = csv_rows(p) >= 0;
      if (name == "bodies.csv") ok = ok && csv_rows(p) % kBodies == 0;  // whole blocks
      EXPECT_TRUE(ok) << name << " does not parse";
      if (ext != ".pvd") continue;
      const std::string xml = text_of(p);
      EXPECT_NE(xml.find("</VTKFile>"), std::string::npos) << name;
      const std::regex entry("file=\"([^\"]+)\"");
      for (std::sregex_iterator m(xml.begin(), xml.end(), entry), end; m != end; ++m)
        EXPECT_TRUE(fs::exists(dir / (*m)[1].str()) && parses_as_vtk(dir / (*m)[1].str()))
            << name << " lists " << (*m)[1].str();
    }
  }
  if (!fs::is_directory(dir / "checkpoints")) return;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) {
    if (e.path().filename().string()[0] == '.') continue;  // an unfinished checkpoint
    const fs::path state = e.path() / "state.bin";
    const std::string bytes = text_of(state);
    EXPECT_NO_THROW(rwmi::io::decode_checkpoint({bytes.begin(), bytes.end()}, state)) << state;
    EXPECT_TRUE(fs::is_regular_file(e.path() / "scene.json"));
  }
}

std::set<std::string> outputs_of(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::path& folder : {dir, dir / "snapshots"})
    for (const auto& e : fs::directory_iterator(folder)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name[0] != '.' && name != "summary.json")
        names.insert(fs::relative(e.path(), dir).string());
    }
  return names;
}

void expect_same_outputs(const fs::path& reference, const fs::path& dir) {
  const std::set<std::string> names = outputs_of(reference);
  EXPECT_EQ(names, outputs_of(dir));
  for (const std::string& name : names)
    EXPECT_TRUE(text_of(reference / name) == text_of(dir / name)) << name << " differs";
}

struct Fixture {
  fs::path root = rwmi_testing::unique_temp_dir("rwmi_test_crash");
  fs::path scene = root / "scene.json";
  Fixture() { std::ofstream(scene) << kill_scene(); }
};

}  // namespace

TEST(CrashSafety, KilledRunsLeaveParsableOutputsAndRestartBitIdentical) {
  Fixture f;
  const fs::path reference = f.root / "reference";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start(f.scene, {"--out", reference.string()}, f.root / "reference.log")), 0)
      << text_of(f.root / "reference.log");
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937_64 random(16);  // seeded: the same kill moments every time
  // Three kills in four come at a random moment after the first checkpoint is complete (so
  // that the machine's load does not decide how many can restart), the fourth at a random
  // moment after the output folder appears.
  std::uniform_real_distribution<double> moment(0.0, 0.6 * run_s);
  int restarted = 0, before_first_checkpoint = 0;
  // RWMI_CRASH_KILLS=N for a longer soak (the CI tier: 20).
  const char* soak = std::getenv("RWMI_CRASH_KILLS");
  const int kills = soak ? std::max(1, std::atoi(soak)) : 20;
  for (int k = 0; k < kills; ++k) {
    const fs::path dir = f.root / ("kill_" + std::to_string(k));
    const Child child = start(f.scene, {"--out", dir.string()}, f.root / "run.log");
    const auto started = std::chrono::steady_clock::now();
    const fs::path awaited = k % 4 != 0 ? dir / "checkpoints" / "step_00000010" : dir;
    while (!fs::exists(awaited) &&
           std::chrono::steady_clock::now() - started < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(random)));
    kill(child.pid, SIGKILL);
    wait_for(child);
    if (!fs::exists(dir)) continue;  // killed before it created the folder
    expect_consistent(dir, "after kill " + std::to_string(k));
    const Child again = start(f.scene, {"--restart", dir.string()}, f.root / "restart.log");
    const int code = wait_for(again);
    const std::string log = text_of(f.root / "restart.log");
    if (code == 2 && log.find("none found") != std::string::npos) {
      ++before_first_checkpoint;
      continue;
    }
    ASSERT_EQ(code, 0) << "restart after kill " << k << ": " << log;
    expect_consistent(dir, "after the restart from kill " + std::to_string(k));
    expect_same_outputs(reference, dir);
    ++restarted;
    fs::remove_all(dir);
  }
  std::printf("%d kills: %d restarted bit-identical, %d before the first checkpoint\n", kills,
              restarted, before_first_checkpoint);
  EXPECT_GE(restarted, kills / 2) << before_first_checkpoint << " kills came before a checkpoint";
}

TEST(CrashSafety, CorruptCheckpointIsRefusedWithExit2NamingTheFile) {
  Fixture f;
  const fs::path dir = f.root / "corrupt";
  ASSERT_EQ(wait_for(start(f.scene, {"--out", dir.string(), "--set", "numerics.steps=20"},
                           f.root / "run.log")),
            0);
  const fs::path state = dir / "checkpoints" / "step_00000020" / "state.bin";
  std::string bytes = text_of(state);
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 1);  // one bit
  std::ofstream(state, std::ios::binary | std::ios::trunc) << bytes;
  const int code = wait_for(start(f.scene, {"--restart", dir.string()}, f.root / "restart.log"));
  const std::string log = text_of(f.root / "restart.log");
  EXPECT_EQ(code, 2) << log;
  EXPECT_NE(log.find(state.string()), std::string::npos) << log;
  EXPECT_NE(log.find("corrupt"), std::string::npos) << log;
}

TEST(CrashSafety, FullDiskStopsWithExit1AndKeepsEarlierFiles) {
  Fixture f;
  const fs::path dir = f.root / "full";
  // The checkpoint (about 1 MB) exceeds 200 KB; the VTK files (< 100 KB each) do not.
  const int code = wait_for(start(f.scene, {"--out", dir.string()}, f.root / "full.log", 200000));
  const std::string log = text_of(f.root / "full.log");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("cannot write"), std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  EXPECT_NE(log.find((dir / "checkpoints").string()), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir / "fields_000010.vti"));
  expect_consistent(dir, "after a full disk");
  for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
    ADD_FAILURE() << "left in checkpoints/: " << e.path();
}

TEST(CrashSafety, UnwritableFolderStopsWithExit2AndKeepsEarlierFiles) {
  Fixture f;
  const fs::path dir = f.root / "unwritable";
  fs::create_directories(dir);
  std::ofstream(dir / "checkpoints") << "a file where the checkpoints folder should be\n";
  const int code = wait_for(start(f.scene, {"--out", dir.string()}, f.root / "unwritable.log"));
  const std::string log = text_of(f.root / "unwritable.log");
  EXPECT_EQ(code, 2) << log;
  EXPECT_NE(log.find((dir / "checkpoints").string()), std::string::npos) << log;
  EXPECT_NE(log.find("Not a directory"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir / "fields_000010.vti"));
  expect_consistent(dir, "after an unwritable folder");
}
