#include "solver/common/temporary_name.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

namespace rwmi {

std::filesystem::path unique_temporary_path(const std::filesystem::path& final_path,
                                            const std::string& suffix) {
  static std::atomic<unsigned long> counter{0};
  const std::string name = "." + final_path.filename().string() + ".tmp-" +
                           std::to_string(static_cast<long>(getpid())) + "-" +
                           std::to_string(counter.fetch_add(1)) + suffix;
  return final_path.parent_path() / name;
}

int diagnose_write_failure(const std::filesystem::path& dir, int fallback) {
  const std::filesystem::path folder = dir.empty() ? std::filesystem::path(".") : dir;
  if (access(folder.c_str(), W_OK | X_OK) != 0) return errno;
  if (fallback != 0) return fallback;  // what the failed call itself reported
  struct statvfs info {};
  if (statvfs(folder.c_str(), &info) == 0 && info.f_bavail == 0) return ENOSPC;
  return 0;
}

}  // namespace rwmi
