// Input guards of solver/common: strict JSON (duplicate keys, nesting limit, short messages),
// bounded file reads, excerpts, checked float-to-int conversions, unique temporary names, the
// memory limit and the OutputError exit codes.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "solver/common/checked_cast.hpp"
#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"
#include "solver/common/memory.hpp"
#include "solver/common/temporary_name.hpp"

namespace fs = std::filesystem;
using rwmi::InputError;

namespace {

// The InputError `text` raises, or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    rwmi::parse_json_strict(text, "scene.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("rwmi_guards_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(StrictJson, DuplicateKeyIsRefusedWithItsPath) {
  // nlohmann keeps the last value silently: "dt": -5 would pass as 0.001.
  const std::string e = parse_error(R"({"numerics": {"dt": -5, "steps": 3, "dt": 0.001}})");
  EXPECT_NE(e.find("'numerics.dt'"), std::string::npos) << e;
  EXPECT_NE(e.find("twice"), std::string::npos) << e;
  // Inside an array the index is named; equal keys in different objects are fine.
  const std::string a = parse_error(R"({"s": [{"a": 1}, {"a": 2, "b": 1, "b": 2}]})");
  EXPECT_NE(a.find("'s[1].b'"), std::string::npos) << a;
  EXPECT_EQ(parse_error(R"({"a": {"x": 1}, "b": {"x": 1}, "x": [1, {"x": 2}]})"), "");
}

TEST(StrictJson, NestingIsLimited) {
  const int deep = 100000;  // echoing this recursively overflowed the stack
  const std::string text = "{\"d\": " + std::string(deep, '[') + std::string(deep, ']') + "}";
  const std::string e = parse_error(text);
  EXPECT_NE(e.find("nesting deeper than"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 2000u);
  const std::string ok =
      std::string(rwmi::kMaxJsonDepth - 1, '[') + std::string(rwmi::kMaxJsonDepth - 1, ']');
  EXPECT_EQ(parse_error(ok), "");
}

TEST(StrictJson, SyntaxErrorsAndHugeNumbersGiveShortMessages) {
  const std::string e = parse_error("{\"description\": \"" + std::string(1000000, 'a'));
  EXPECT_NE(e.find("not valid JSON"), std::string::npos);
  EXPECT_LT(e.size(), 2000u) << "the parser's message quoted the whole string";
  // 1e400 is beyond a double: an input error, not an internal one.
  EXPECT_NE(parse_error(R"({"dx": 1e400})").find("1e400"), std::string::npos);
  nlohmann::json value;
  EXPECT_FALSE(rwmi::try_parse_json_strict("run1", "--set", value));
  EXPECT_THROW(rwmi::try_parse_json_strict(R"({"a": 1, "a": 2})", "--set", value), InputError);
}

TEST(InputErrorText, EveryPartIsCut) {
  const InputError e(std::string(100000, 'k'), std::string(200000, 'v'), std::string(5000, 'r'));
  EXPECT_LT(std::string(e.what()).size(), 2000u);
  EXPECT_NE(std::string(e.what()).find("(200000 characters)"), std::string::npos);
}

TEST(JsonExcerpt, BoundedForHugeAndDeepValues) {
  nlohmann::json big = nlohmann::json::array();
  for (int i = 0; i < 100000; ++i) big.push_back(i);
  EXPECT_LE(rwmi::json_excerpt(big, 80).size(), 80u);
  nlohmann::json deep = 1;
  for (int i = 0; i < 10000; ++i) deep = nlohmann::json::array({deep});
  EXPECT_LE(rwmi::json_excerpt(deep, 80).size(), 80u);
  EXPECT_EQ(rwmi::json_excerpt(nlohmann::json::parse(R"({"a":[1,2]})")), R"({"a":[1,2]})");
  // A cut inside a multi-byte character is replaced, not thrown.
  EXPECT_NO_THROW(rwmi::json_excerpt(nlohmann::json(std::string(100, 'a') + "\xc3\xa9"), 20));
}

TEST(InputFile, OnlyRegularFilesOfBoundedSize) {
  EXPECT_THROW(rwmi::read_input_file("/dev/zero", "SCENE"), InputError);  // read forever before
  const fs::path dir = fresh_dir("file");
  EXPECT_THROW(rwmi::read_input_file(dir, "SCENE"), InputError);
  EXPECT_THROW(rwmi::read_input_file(dir / "missing.json", "SCENE"), InputError);
  std::ofstream(dir / "ten.txt") << "0123456789";
  EXPECT_EQ(rwmi::read_input_file(dir / "ten.txt", "SCENE"), "0123456789");
  try {
    rwmi::read_input_file(dir / "ten.txt", "SCENE", 9);
    ADD_FAILURE() << "a file above the limit was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 9 bytes"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(CheckedCast, ClampedCellIsDefinedForEveryDouble) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rwmi::clamped_cell(3.7, 10), 3);
  EXPECT_EQ(rwmi::clamped_cell(0.0, 10), 0);
  EXPECT_EQ(rwmi::clamped_cell(9.999, 10), 9);
  EXPECT_EQ(rwmi::clamped_cell(-0.5, 10), 0);
  EXPECT_EQ(rwmi::clamped_cell(1e300, 10), 9);
  EXPECT_EQ(rwmi::clamped_cell(-1e300, 10), 0);
  EXPECT_EQ(rwmi::clamped_cell(inf, 10), 9);
  EXPECT_EQ(rwmi::clamped_cell(-inf, 10), 0);
  EXPECT_EQ(rwmi::clamped_cell(nan, 10), 0);
  EXPECT_EQ(rwmi::clamped_cell64(5e9 + 0.5, std::int64_t{1} << 34), 5000000000LL);
  EXPECT_EQ(rwmi::clamped_cell64(nan, 7), 0);
}

TEST(TemporaryNames, UniquePerCallAndProcessInTheSameFolder) {
  std::set<fs::path> names;
  for (int i = 0; i < 100; ++i) names.insert(rwmi::unique_temporary_path("/out/a.png", ".png"));
  EXPECT_EQ(names.size(), 100u);
  const fs::path t = *names.begin();
  EXPECT_EQ(t.parent_path(), fs::path("/out"));
  EXPECT_NE(t.filename().string().find(std::to_string(static_cast<long>(getpid()))),
            std::string::npos);
  EXPECT_EQ(t.extension(), ".png");
}

TEST(OutputErrors, ExitCodeByCause) {
  EXPECT_EQ(rwmi::OutputError("a", "x", EACCES).exit_code(), rwmi::kExitInput);
  EXPECT_EQ(rwmi::OutputError("a", "x", EROFS).exit_code(), rwmi::kExitInput);
  EXPECT_EQ(rwmi::OutputError("a", "x", ENOSPC).exit_code(), rwmi::kExitInternal);
  const std::string m = rwmi::OutputError("out/c.vti", "x", ENOSPC).what();
  EXPECT_NE(m.find("out/c.vti"), std::string::npos);
  EXPECT_NE(m.find("intact"), std::string::npos);
  // A folder that is gone is diagnosed as such; otherwise the failed call's own errno counts.
  EXPECT_EQ(rwmi::diagnose_write_failure("/nonexistent_rwmi_folder", ENOSPC), ENOENT);
  EXPECT_EQ(rwmi::diagnose_write_failure(fs::temp_directory_path(), EROFS), EROFS);
}

#if defined(__SANITIZE_ADDRESS__)
#define RWMI_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RWMI_ASAN 1
#endif
#endif

TEST(AvailableMemory, FollowsTheAddressSpaceLimit) {
#ifdef RWMI_ASAN
  GTEST_SKIP() << "AddressSanitizer maps terabytes of shadow memory: no address-space limit";
#endif
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
  const double before = rwmi::available_memory_bytes();
  EXPECT_GT(before, 0.0);
  rlimit tight = old;
  tight.rlim_cur = rlim_t{64} << 30;  // 64 GiB (or the hard limit, when lower)
  if (old.rlim_max != RLIM_INFINITY && old.rlim_max < tight.rlim_cur) tight.rlim_cur = old.rlim_max;
  if (setrlimit(RLIMIT_AS, &tight) != 0) GTEST_SKIP() << "cannot set RLIMIT_AS";
  const double limited = rwmi::available_memory_bytes();
  setrlimit(RLIMIT_AS, &old);
  EXPECT_LE(limited, static_cast<double>(tight.rlim_cur));
  EXPECT_NE(rwmi::describe_available_memory().find("GiB"), std::string::npos);
}
