// The 31 bad inputs of issue 16 (tests/data/bad_input, a copy of ../shared/repro/bad-input),
// run as its replay.sh does: each case's command, from the project root, on a fresh copy of
// the folder, under 20 s and 4 GB; the exit code must be one of the wanted ones, the message
// under 2 000 bytes, and an input error (exit 2) must leave the output folder empty.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string id, wanted, command;
};

std::vector<Case> read_cases(const fs::path& tsv) {
  std::vector<Case> cases;
  std::ifstream in(tsv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Case c;
    std::getline(fields, c.id, '\t');
    std::getline(fields, c.wanted, '\t');
    std::getline(fields, c.command, '\t');
    cases.push_back(c);
  }
  return cases;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
}

// The three large inputs of make-large.sh.
void write_large_inputs(const fs::path& r) {
  const int d = 100000;
  std::ofstream(r / "deep_nesting_description.json")
      << "{\"description\": " << std::string(d, '[') << std::string(d, ']') << "}";
  std::ofstream(r / "unterminated_1MB_string.json")
      << "{\"description\": \"" << std::string(1000000, 'a');
  std::ofstream(r / "pos_bad.txt")
      << "x y z\n0.001 0.001 0.001 " << std::string(200000, '9') << "zz\n";
}

struct Outcome {
  int exit_code = -1;
  std::string message;
};

// The 4 GB address-space limit of replay.sh; an AddressSanitizer build cannot start under one
// (its shadow memory reserves terabytes), so there the memory checks see MemAvailable instead.
// RWMI_ASAN is defined by tests/unit/pipelines/CMakeLists.txt with -DRWMI_SANITIZE=ON.
#ifdef RWMI_ASAN
constexpr const char* kMemoryLimit = "";
#else
constexpr const char* kMemoryLimit = "ulimit -v 4000000; ";
#endif

// Runs `command` with stderr captured (stdout discarded), as replay.sh does.
Outcome run_limited(const std::string& command, const fs::path& message_file) {
  const std::string shell = "cd '" RWMI_SOURCE_DIR "' && (" + std::string(kMemoryLimit) +
                            "timeout 20 " + command + ") 2>'" + message_file.string() +
                            "' >/dev/null";
  const fs::path script = message_file.string() + ".sh";
  std::ofstream(script) << shell << "\n";
  const int status = std::system(("bash '" + script.string() + "'").c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(message_file);
  o.message.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return o;
}

bool wanted(const std::string& list, int code) {
  std::istringstream codes(list);
  std::string c;
  while (std::getline(codes, c, ','))
    if (std::stoi(c) == code) return true;
  return false;
}

std::size_t files_under(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST(BadInput, EveryReproducerMeetsTheContract) {
  const fs::path source = fs::path(RWMI_SOURCE_DIR) / "tests/data/bad_input";
  const fs::path r = rwmi_testing::unique_temp_dir("rwmi_bad_input");
  fs::copy(source, r, fs::copy_options::recursive);
  write_large_inputs(r);
  const std::vector<Case> cases = read_cases(r / "cases.tsv");
  EXPECT_EQ(cases.size(), 31u);
  const std::string deep_key = [] {
    std::string k;
    for (int i = 0; i < 65000; ++i) k += "a.";
    return k + "b";
  }();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.id + ": " + c.command);
    const fs::path o = rwmi_testing::unique_temp_dir("rwmi_bad_input_out");
    std::string command = c.command;
    replace_all(command, "R/", r.string() + "/");
    replace_all(command, "O/", o.string() + "/");
    replace_all(command, "DEEP_KEY", deep_key);
    ASSERT_EQ(command.rfind("rwmi ", 0), 0u);
    command = std::string("'" RWMI_BINARY "'") + command.substr(4);
    const Outcome out = run_limited(command, r / (c.id + ".stderr"));
    EXPECT_TRUE(wanted(c.wanted, out.exit_code))
        << "exit " << out.exit_code << " (want " << c.wanted << "): " << out.message.substr(0, 500);
    EXPECT_LT(out.message.size(), 2000u) << out.message.substr(0, 300);
    if (out.exit_code == 2) EXPECT_EQ(files_under(o), 0u) << "files written on exit 2";
    if (out.exit_code != 0) EXPECT_FALSE(out.message.empty()) << "no message";
  }
}
