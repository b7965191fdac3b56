#include "vis/snapshot_observer.hpp"

#include "solver/scene/run_summary.hpp"
#include "vis/boundary_chart.hpp"
#include "vis/movie.hpp"

namespace rwmi::vis {

SnapshotObserver::SnapshotObserver(RenderSettings settings, std::filesystem::path output_dir)
    : settings_(std::move(settings)), dir_(std::move(output_dir)) {}

void SnapshotObserver::start(const scene::StepView& view) {
  const NodeGrid& grid = view.grid();
  renderer_ = std::make_unique<SnapshotRenderer>(settings_, GridGeometry{grid.n, grid.lo, grid.dx},
                                                 dir_.string());
  if (!settings_.bodies) return;
  std::vector<int> shape_ids;
  for (const scene::ShapeMesh& m : view.shape_meshes())
    shape_ids.push_back(renderer_->add_shape(m.vertices, m.triangles));
  for (std::size_t i = 0; i < view.body_count(); ++i)
    renderer_->add_body(shape_ids.at(static_cast<std::size_t>(view.body_shape(i))));
}

bool SnapshotObserver::due(long long step) const {
  return renderer_ && renderer_->due(static_cast<long>(step));
}

Frame SnapshotObserver::frame_of(const scene::StepView& view) const {
  Frame frame;
  frame.step = static_cast<long>(view.step());
  frame.time = view.time();
  if (view.scene().solute.enabled) frame.concentration = FieldView(view.concentration());
  const scene::FluidFields fluid = view.fluid();
  if (fluid.velocity)
    frame.velocity = {FieldView((*fluid.velocity)[0]), FieldView((*fluid.velocity)[1]),
                      FieldView((*fluid.velocity)[2])};
  const SoluteParticles& p = view.solutes();
  frame.solute = {p.x.data(), p.y.data(), p.z.data(), p.size()};
  if (settings_.bodies)
    for (std::size_t i = 0; i < view.body_count(); ++i)
      frame.body_poses.push_back(view.body_shape_pose(i));
  return frame;
}

void SnapshotObserver::observe(const scene::StepView& view) {
  renderer_->write(frame_of(view));
  ++frames_;
}

void SnapshotObserver::save_state(StateWriter& out) const {
  out.put<std::int64_t>(frames_);
  const auto& written = renderer_->written();
  out.put<std::uint64_t>(written.size());
  for (const auto& [step, time] : written) {
    out.put<std::int64_t>(step);
    out.put(time);
  }
}

void SnapshotObserver::resume(const scene::StepView& view, StateReader& in) {
  start(view);
  frames_ = in.get<std::int64_t>();
  std::vector<std::pair<long, double>> written(in.get_length(16));
  for (auto& [step, time] : written) {
    step = static_cast<long>(in.get<std::int64_t>());
    time = in.get<double>();
  }
  renderer_->restore_written(std::move(written));
  // The first image an OSMesa context renders differs in a few pixels from later renders of
  // the same frame: one image (not written) so that the next snapshot matches the one an
  // uninterrupted run writes.
  renderer_->render(frame_of(view));
}

void SnapshotObserver::finish(scene::RunSummary& summary) {
  summary.frames += frames_;
  if (frames_ > 0 && settings_.movie)
    summary.movie = encode_movie(dir_.string(), settings_.fps).path;
}

std::vector<std::unique_ptr<scene::Observer>> make_scene_observers(
    const scene::Scene& scene, const std::filesystem::path& dir) {
  std::vector<std::unique_ptr<scene::Observer>> observers;
  if (scene.output.render)
    observers.push_back(std::make_unique<SnapshotObserver>(scene.output.render_settings, dir));
  if (scene.output.boundary_height.enabled)  // h(t) as a chart when the run ends
    observers.push_back(std::make_unique<BoundaryChartObserver>(dir, "Solute-water boundary"));
  return observers;
}

}  // namespace rwmi::vis
