#include "solver/common/memory.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

namespace rwmi {
namespace {

// (bytes, source) of the tightest limit.
std::pair<double, std::string> tightest_limit() {
  double best = std::numeric_limits<double>::infinity();
  std::string source = "no limit found";
  auto offer = [&](double bytes, const char* what) {
    if (bytes > 0 && bytes < best) {
      best = bytes;
      source = what;
    }
  };
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") offer(kib * 1024.0, "MemAvailable");
  for (const auto& [resource, name] :
       {std::pair{RLIMIT_AS, "ulimit -v"}, {RLIMIT_DATA, "ulimit -d"}}) {
    rlimit limit{};
    if (getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
      offer(static_cast<double>(limit.rlim_cur), name);
  }
  double max = 0, current = 0;
  std::ifstream max_file("/sys/fs/cgroup/memory.max"),
      current_file("/sys/fs/cgroup/memory.current");
  if (max_file >> max && current_file >> current && max > current)
    offer(max - current, "cgroup memory.max");
  return {best, source};
}

}  // namespace

double available_memory_bytes() {
  return tightest_limit().first;
}

std::string describe_available_memory() {
  const auto [bytes, source] = tightest_limit();
  if (!(bytes < std::numeric_limits<double>::infinity())) return "unknown (no limit found)";
  char text[64];
  std::snprintf(text, sizeof text, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return std::string(text) + " (" + source + ")";
}

double peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux reports KiB
}

}  // namespace rwmi
