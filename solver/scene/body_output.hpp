#pragma once
// Output of the metaball particles of a scene (DESIGN.md, "Output"): per output step one .vtp
// of the particle centres (point arrays particle_id, shape_id, velocity, angular_velocity,
// hydro_force, hydro_torque, contact_force) and
// one of the posed particle surfaces (particle_id, shape_id, velocity of the surface point),
// each with its .pvd collection. Surfaces are meshed once per shape in the shape-file frame
// (solver/imaging, projected onto f = 1) and posed with DemSystem::shape_frame_pose.
#include <array>
#include <filesystem>
#include <vector>

#include "solver/dem/dem_system.hpp"
#include "solver/io/pvd_collection.hpp"
#include "solver/io/vtk_writers.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

struct ShapeMesh {
  std::vector<Vec3> vertices;  // shape-file frame [m]
  std::vector<std::array<int, 3>> triangles;
};

// One closed surface mesh per particle shape, `cells` samples across its longest side.
std::vector<ShapeMesh> shape_meshes(const Scene& scene, int cells);

io::PolyDataArrays body_centres(const dem::DemSystem& dem);
io::PolyDataArrays body_surfaces(const dem::DemSystem& dem, const std::vector<ShapeMesh>& meshes);

class BodyOutput {
 public:
  // `meshes` null: centres only.
  BodyOutput(const std::filesystem::path& dir, int width, const std::vector<ShapeMesh>* meshes);
  void write(long long step, double time_s, const dem::DemSystem& dem);
  long long files_written() const { return files_written_; }
  // Checkpoints: the .pvd lists and the file count (restore rewrites the .pvd files).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  std::filesystem::path dir_;
  int width_;
  const std::vector<ShapeMesh>* meshes_;  // null: no surfaces
  io::PvdCollection centres_pvd_, surfaces_pvd_;
  long long files_written_ = 0;
};

}  // namespace rwmi::scene
