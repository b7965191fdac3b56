#pragma once
// Runs a whole scene: the plan, the time loop (solver/scene/simulation.hpp), the VTK series on
// the scheduled steps, the observers on the steps they ask for, progress with ETA, and the final
// summary (printed, and written as summary.json next to scene.json, the scene as run).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "solver/common/communicator.hpp"
#include "solver/scene/observer.hpp"
#include "solver/scene/run_summary.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

struct RunOptions {
  std::optional<std::filesystem::path> out_dir;  // overrides output.dir
  std::optional<int> threads;                    // overrides numerics.threads
  std::FILE* log = stderr;                       // plan, progress and summary; null = silent
  double progress_interval_s = 10.0;             // plain progress lines when not a terminal
  // Continue from the newest complete checkpoint in this folder (output.checkpoint;
  // run_checkpoint.hpp) instead of starting at step 0. The outputs go on in the run's output
  // folder, which should be the checkpointed run's.
  std::optional<std::filesystem::path> restart_dir;
  // The ranks of a distributed run (world_communicator() under mpirun); null or one rank: the
  // whole scene here. Only rank 0 logs and writes the summary and the .pvd / .pvti / .pvtp
  // lists; every rank writes its pieces (distribution.hpp).
  Communicator* comm = nullptr;
};

// The output folder of a run: options.out_dir, else the scene's output.dir.
std::filesystem::path run_output_dir(const Scene& scene, const RunOptions& options);

// The thread count is set for the run and restored when it returns. Observers are called in
// the order given, after the solver's own output of a step.
RunSummary run_scene(const Scene& scene, const RunOptions& options = {},
                     const std::vector<Observer*>& observers = {});

}  // namespace rwmi::scene
