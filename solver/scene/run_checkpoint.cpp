#include "solver/scene/run_checkpoint.hpp"

#include <unistd.h>

#include <cstdio>
#include <set>

#include "solver/common/error.hpp"
#include "solver/common/timer.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The keys a restart may change: the run's length, where and how often it checkpoints.
bool may_change(const std::string& path) {
  return path == "numerics.steps" || path == "numerics.end_time" || path == "output.dir" ||
         path == "output.checkpoint" || path.rfind("output.checkpoint.", 0) == 0;
}

std::string excerpt(const json& value) {
  std::string text = value.dump();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

void compare(const json& stored, const json& now, const std::string& path) {
  if (may_change(path)) return;
  const auto differ = [&](const std::string& at, const json* a, const json* b) {
    throw InputError(at.empty() ? "scene" : at, b ? excerpt(*b) : std::string("(missing)"),
                     "the value of the checkpointed scene, " +
                         (a ? excerpt(*a) : std::string("(missing)")) +
                         ": a restart continues the same scene; only numerics.steps / "
                         "numerics.end_time (to run longer), output.dir and "
                         "output.checkpoint may change");
  };
  if (stored.is_object() && now.is_object()) {
    std::set<std::string> keys;
    for (auto it = stored.begin(); it != stored.end(); ++it) keys.insert(it.key());
    for (auto it = now.begin(); it != now.end(); ++it) keys.insert(it.key());
    for (const std::string& key : keys) {
      const std::string at = path.empty() ? key : path + "." + key;
      const bool in_stored = stored.contains(key), in_now = now.contains(key);
      if (in_stored && in_now)
        compare(stored.at(key), now.at(key), at);
      else if (!may_change(at))
        differ(at, in_stored ? &stored.at(key) : nullptr, in_now ? &now.at(key) : nullptr);
    }
    return;
  }
  if (stored.is_array() && now.is_array() && stored.size() == now.size()) {
    for (std::size_t i = 0; i < stored.size(); ++i)
      compare(stored[i], now[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (stored != now) differ(path, &stored, &now);
}

}  // namespace

void check_restart_scene(const json& stored, const json& now) {
  compare(stored, now, "");
}

namespace {

io::Checkpoint checked_against(const Scene& scene, io::Checkpoint checkpoint) {
  const json stored = json::parse(checkpoint.scene_json, nullptr, false);
  if (stored.is_discarded())
    throw InputError("--restart", "\"" + (checkpoint.folder / "scene.json").string() + "\"",
                     "the scene of a complete checkpoint (this file is not valid JSON)");
  check_restart_scene(stored, scene.source);
  if (checkpoint.step > scene.numerics.steps)
    throw InputError("numerics.steps", std::to_string(scene.numerics.steps),
                     ">= " + std::to_string(checkpoint.step) + ", the step of the checkpoint " +
                         checkpoint.folder.string());
  return checkpoint;
}

}  // namespace

io::Checkpoint load_restart(const Scene& scene, const fs::path& dir) {
  return checked_against(scene, io::read_newest_checkpoint(dir));
}

fs::path rank_folder(const fs::path& dir, int rank) {
  char name[16];
  std::snprintf(name, sizeof name, "r%04d", rank);
  return dir / "ranks" / name;
}

io::Checkpoint load_restart(const Scene& scene, const fs::path& dir, Communicator& comm) {
  const fs::path mine = rank_folder(dir, comm.rank());
  const std::vector<long long> steps = io::complete_checkpoint_steps(mine);
  // The newest step complete on every rank: the smallest of the ranks' newest.
  double newest = steps.empty() ? 1.0 : -static_cast<double>(steps.back());
  comm.max(&newest, 1);
  if (newest > 0)  // some rank has none
    throw InputError("--restart", "\"" + dir.string() + "\"",
                     "the output folder of a distributed run with output.checkpoint, holding a "
                     "complete checkpoint in ranks/r<rank>/checkpoints/ for each of the " +
                         std::to_string(comm.size()) + " ranks");
  return checked_against(scene, io::read_checkpoint_of_step(mine, static_cast<long long>(-newest)));
}

void read_section(const io::Checkpoint& checkpoint, const std::string& name,
                  const std::function<void(StateReader&)>& read) {
  const io::CheckpointSection& section = checkpoint.section(name);
  StateReader in(section.bytes.data(), section.bytes.size(), "section \"" + name + "\"");
  try {
    read(in);
    in.expect_end();
  } catch (const StateError& e) {
    throw InputError("--restart", "\"" + checkpoint.state_file().string() + "\"",
                     std::string("a checkpoint of this scene and rwmi version; ") + e.what());
  }
}

void remove_stale_temporaries(const fs::path& dir) {
  const std::string own = ".tmp-" + std::to_string(static_cast<long>(getpid())) + "-";
  for (const fs::path& folder : {dir, dir / "snapshots"}) {
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
      const std::string name = it->path().filename().string();
      if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos &&
          name.find(own) == std::string::npos && it->is_regular_file()) {
        std::error_code ignored;
        fs::remove(it->path(), ignored);
      }
    }
  }
}

RunCheckpoints::RunCheckpoints(const Scene& scene, const fs::path& dir, StageTable& stages,
                               Communicator* comm)
    : scene_(scene), stages_(stages), comm_(comm) {
  const CheckpointConfig& c = scene.output.checkpoint;
  if (!c.enabled) return;
  schedule_.emplace(scene.numerics.steps, scene.numerics.dt, c.every_steps, c.every_time);
  store_.emplace(comm ? rank_folder(dir, comm->rank()) : dir, c.keep);
  stage_ = stages_.add("checkpoint");
}

bool RunCheckpoints::due(long long step) const {
  return schedule_ && step > 0 && schedule_->writes_at(step);
}

void RunCheckpoints::write(long long step,
                           const std::function<std::vector<io::CheckpointSection>()>& save) {
  Stopwatch clock;
  // A distributed run: no rank removes its older checkpoint before every rank has this one.
  const std::function<void()> wait = [this] { comm_->barrier(); };
  store_->write(step, scene_.source.dump(2) + "\n", save(), comm_ ? wait : std::function<void()>{});
  last_seconds_ = clock.seconds();
  stages_.record(stage_, last_seconds_);
}

}  // namespace rwmi::scene
