#pragma once
// The snapshot observer of a run: on every output.render.every-th step it wraps the solver's
// arrays (concentration, velocity, solute positions, body poses: no copies, nothing read back)
// into a Frame for SnapshotRenderer, writes frame_<step>.png, and at the end of the run encodes
// the movie. pipelines/rwmi wires it into `rwmi run`; the solver never includes vis/.
#include <filesystem>
#include <memory>
#include <vector>

#include "solver/scene/observer.hpp"
#include "solver/scene/render_settings.hpp"
#include "vis/snapshot.hpp"

namespace rwmi::vis {

class SnapshotObserver final : public scene::Observer {
 public:
  SnapshotObserver(RenderSettings settings, std::filesystem::path output_dir);

  const char* stage_name() const override { return "render"; }
  bool needs_shape_meshes() const override { return settings_.bodies; }
  void start(const scene::StepView& view) override;
  bool due(long long step) const override;
  void observe(const scene::StepView& view) override;
  void finish(scene::RunSummary& summary) override;  // the movie, when asked for
  // Checkpoints: the frame count and the frames.csv list.
  void save_state(StateWriter& out) const override;
  void resume(const scene::StepView& view, StateReader& in) override;

  long long frames_written() const { return frames_; }

 private:
  Frame frame_of(const scene::StepView& view) const;

  RenderSettings settings_;
  std::filesystem::path dir_;
  std::unique_ptr<SnapshotRenderer> renderer_;
  long long frames_ = 0;
};

// The observers a scene asks for: snapshots (and the movie) when it has an output.render
// section. `dir` is the run's output folder.
std::vector<std::unique_ptr<scene::Observer>> make_scene_observers(
    const scene::Scene& scene, const std::filesystem::path& dir);

}  // namespace rwmi::vis
