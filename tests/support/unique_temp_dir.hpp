#pragma once
// A fresh temporary folder per call (mkdtemp: unique even between test processes running at
// the same time, e.g. ctest -j or two checkouts on one machine), removed when the test program
// exits.
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace rwmi_testing {

class TemporaryFolders {
 public:
  static TemporaryFolders& instance() {
    static TemporaryFolders folders;
    return folders;
  }
  std::filesystem::path make(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    const std::lock_guard<std::mutex> lock(mutex_);
    made_.emplace_back(pattern);
    return made_.back();
  }
  ~TemporaryFolders() {
    std::error_code ignored;
    for (const auto& dir : made_) std::filesystem::remove_all(dir, ignored);
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> made_;
};

// e.g. unique_temp_dir("rwmi_test_cli_run") -> /tmp/rwmi_test_cli_run_a1B2c3
inline std::filesystem::path unique_temp_dir(const std::string& prefix) {
  return TemporaryFolders::instance().make(prefix);
}

}  // namespace rwmi_testing
