#pragma once
// The steps of `rwmi run` that other commands (`rwmi study oscillator`) repeat per run: the
// checks before anything is written, and the run with vis/'s observers (snapshots, movie).
#include <filesystem>

#include "solver/scene/run.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi {

// Refuses a scene whose memory estimate exceeds the machine's, then creates the run's output
// folder and probes that files can be written there: InputError (exit 2) before the run starts
// rather than after its first steps. Returns the folder.
std::filesystem::path prepare_run(const scene::Scene& scene, const scene::RunOptions& options);

// Runs the scene into `dir` (prepare_run's) with the snapshot and movie observers of vis/.
scene::RunSummary run_with_vis_observers(const scene::Scene& scene,
                                         const scene::RunOptions& options,
                                         const std::filesystem::path& dir);

}  // namespace rwmi
