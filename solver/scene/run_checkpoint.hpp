#pragma once
// Checkpoint and restart of a run (output.checkpoint, `rwmi run --restart DIR`; docs/scene.md).
// The time loop (run.cpp) asks RunCheckpoints after every step whether a checkpoint is due and
// gives it the state's sections; a restart reads the newest complete checkpoint, checks that the
// scene is the checkpointed one (only numerics.steps / numerics.end_time may change, and the
// output.checkpoint and output.dir keys), and hands the sections back.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/common/communicator.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/scene/output_schedule.hpp"
#include "solver/scene/scene.hpp"
#include "solver/scene/stage_table.hpp"

namespace rwmi::scene {

// Throws InputError naming the first key (a JSON path such as "solute.diffusion" or
// "domain.max[2]") where `now` differs from `stored`, apart from the keys a restart may change.
void check_restart_scene(const nlohmann::json& stored, const nlohmann::json& now);

// The newest complete checkpoint in `dir`, checked against `scene` (InputError, exit 2: none,
// truncated, corrupt, foreign, another scene, or a step beyond numerics.steps).
io::Checkpoint load_restart(const Scene& scene, const std::filesystem::path& dir);
// The same for a rank of a distributed run: from its own folder (rank_folder), the newest step
// that every rank completed.
io::Checkpoint load_restart(const Scene& scene, const std::filesystem::path& dir,
                            Communicator& comm);
// Where a rank of a distributed run keeps its checkpoints: DIR/ranks/r<rank>/checkpoints/.
std::filesystem::path rank_folder(const std::filesystem::path& dir, int rank);

// Reads a section with `read`, turning a StateError (truncated, another scene) into an
// InputError naming the checkpoint file and the section.
void read_section(const io::Checkpoint& checkpoint, const std::string& name,
                  const std::function<void(StateReader&)>& read);

// Removes the temporary files (".<name>.tmp-<pid>-<n>", solver/common/temporary_name.hpp)
// that killed runs left in `dir` and dir/snapshots, except this process's own.
void remove_stale_temporaries(const std::filesystem::path& dir);

class RunCheckpoints {
 public:
  // Nothing is written unless the scene has output.checkpoint. Adds the "checkpoint" row to
  // `stages` when it has.
  // With `comm` (a distributed run) each rank writes its own state to rank_folder(dir, rank)
  // and waits for every rank's before removing older checkpoints.
  RunCheckpoints(const Scene& scene, const std::filesystem::path& dir, StageTable& stages,
                 Communicator* comm = nullptr);
  bool due(long long step) const;
  // Writes the checkpoint of `step`: the sections `save` produces and the scene as run (timed
  // together into the "checkpoint" row).
  void write(long long step, const std::function<std::vector<io::CheckpointSection>()>& save);
  double last_seconds() const { return last_seconds_; }

 private:
  const Scene& scene_;
  std::optional<OutputSchedule> schedule_;
  std::optional<io::CheckpointStore> store_;
  StageTable& stages_;
  Communicator* comm_ = nullptr;
  int stage_ = -1;
  double last_seconds_ = 0.0;
};

}  // namespace rwmi::scene
