#pragma once
// In-situ snapshots: renders the solver's own arrays (no copy of node fields, no files read
// back) and writes <output_dir>/snapshots/frame_<step>.png plus an index frames.csv
// (step,time,file) that `rwmi movie` and `rwmi panel` use.
//
// Typical use from the time loop (see docs/vis.md):
//   vis::SnapshotRenderer snapshots(settings, {cells, lo, dx}, out_dir);
//   int shape = snapshots.add_shape(metaball_surface_mesh(shape));   // once (solver/shape)
//   snapshots.add_body(shape);                                                  // per body
//   ...
//   if (snapshots.due(step)) {
//     vis::Frame frame{step, time};
//     frame.concentration = vis::FieldView(concentration);   // std::vector<double|float>
//     frame.solute = {x.data(), y.data(), z.data(), x.size()};
//     frame.body_poses = {{position, orientation}, ...};
//     snapshots.write(frame);
//   }
#include <vtkSmartPointer.h>

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/vec.hpp"
#include "solver/scene/render_settings.hpp"

class vtkImageData;
class vtkPolyData;

namespace rwmi::vis {

// The lattice: `cells` nodes per axis, domain minimum `lo`, spacing `dx` (metres). Node
// (i,j,k) is at lo + (i+0.5, j+0.5, k+0.5) dx; linear index i + N_x (j + N_y k).
struct GridGeometry {
  std::array<int, 3> cells{0, 0, 0};
  Vec3 lo = Vec3::Zero();
  double dx = 1.0;
  Vec3 hi() const { return lo + dx * Vec3(cells[0], cells[1], cells[2]); }
  std::size_t node_count() const { return std::size_t(cells[0]) * cells[1] * cells[2]; }
};

// A read-only view of one node field (float or double, node_count() values). The renderer
// wraps the memory in a VTK array without copying; it must stay valid during write/render.
struct FieldView {
  const double* d = nullptr;
  const float* f = nullptr;
  FieldView() = default;
  FieldView(const double* p) : d(p) {}                      // NOLINT: implicit on purpose
  FieldView(const float* p) : f(p) {}                       // NOLINT
  FieldView(const std::vector<double>& v) : d(v.data()) {}  // NOLINT
  FieldView(const std::vector<float>& v) : f(v.data()) {}   // NOLINT
  bool empty() const { return !d && !f; }
  double operator[](std::size_t n) const { return d ? d[n] : double(f[n]); }
};

// Solute particle positions, structure of arrays (metres).
struct PointsView {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  std::size_t count = 0;
};

// What one snapshot draws; every part is optional.
struct Frame {
  long step = 0;
  double time = 0.0;  // seconds
  FieldView concentration;
  std::array<FieldView, 3> velocity;  // components, for the velocity-magnitude slice
  PointsView solute;
  std::vector<Pose> body_poses;  // one per add_body() call, in that order (world = pose(body))
};

class SnapshotRenderer {
 public:
  SnapshotRenderer(RenderSettings settings, GridGeometry grid, std::string output_dir);
  ~SnapshotRenderer();
  SnapshotRenderer(const SnapshotRenderer&) = delete;
  SnapshotRenderer& operator=(const SnapshotRenderer&) = delete;

  // A particle shape's surface mesh in its body frame (built once); returns the shape id.
  int add_shape(vtkSmartPointer<vtkPolyData> body_surface);
  int add_shape(const std::vector<Vec3>& vertices,
                const std::vector<std::array<int, 3>>& triangles);
  // A body drawn with shape `shape`; its pose is Frame::body_poses[body id].
  int add_body(int shape);

  const RenderSettings& settings() const { return settings_; }
  bool due(long step) const { return settings_.enabled && step % settings_.every == 0; }

  // Renders the frame and returns the RGB image.
  vtkSmartPointer<vtkImageData> render(const Frame& frame);
  // Renders and writes <output_dir>/snapshots/frame_<step>.png (zero-padded to 8 digits),
  // then rewrites snapshots/frames.csv. Returns the PNG path.
  std::string write(const Frame& frame);

  std::string snapshot_dir() const;
  // The memory VTK's concentration array points at (the solver's own array: no copy).
  const void* wrapped_concentration() const;
  double render_seconds() const { return render_seconds_; }  // total time in render()
  long frames_rendered() const { return frames_; }
  // The frames listed in frames.csv, (step, time); a restart from a checkpoint gives back the
  // list of the checkpointed run (frames.csv is rewritten with exactly it).
  const std::vector<std::pair<long, double>>& written() const { return written_; }
  void restore_written(std::vector<std::pair<long, double>> written);

 private:
  void write_index() const;  // snapshots/frames.csv
  struct Pipeline;
  RenderSettings settings_;
  GridGeometry grid_;
  std::string output_dir_;
  std::unique_ptr<Pipeline> pipeline_;
  std::vector<std::pair<long, double>> written_;  // (step, time) of frames written
  double render_seconds_ = 0.0;
  long frames_ = 0;
};

// The snapshot file name of a step: "frame_00000100.png".
std::string snapshot_file_name(long step);

}  // namespace rwmi::vis
