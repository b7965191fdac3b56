#pragma once
// Stability stress tests (issue 15, "Stability stress"): what the DEM and the random walk near
// bodies do when their time steps grow towards and past their limits. Each entry point runs a
// sweep and writes its CSV, PNG figure and markdown table into an output folder; no CLI code.
#include <filesystem>
#include <string>
#include <vector>

namespace rwmi::stress {

// kQuick: the tier of `rwmi study stress --quick` and the CI tests (seconds to a minute);
// kFull: finer sweeps, more stiffnesses, orientations and particles.
enum class Sweep { kQuick, kFull };

struct StressReport {
  std::string markdown;                      // the tables, as written to <part>.md
  std::vector<std::string> findings;         // one line each: limits found, checks that failed
  std::vector<std::filesystem::path> files;  // written into the output folder
  bool passed = true;                        // every physics check of the part held (see findings)
};

}  // namespace rwmi::stress
