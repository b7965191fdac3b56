#include "solver/scene/body_output.hpp"

#include <vtkCellArray.h>
#include <vtkPolyData.h>

#include "solver/scene/scene_output.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

std::vector<ShapeMesh> shape_meshes(const Scene& scene, int cells) {
  std::vector<ShapeMesh> meshes;
  for (const BodyShapeConfig& s : scene.bodies.shapes) {
    const auto poly = metaball_surface_mesh(s.shape, SurfaceMeshOptions{cells, true});
    ShapeMesh m;
    for (vtkIdType p = 0; p < poly->GetNumberOfPoints(); ++p) {
      double x[3];
      poly->GetPoint(p, x);
      m.vertices.emplace_back(x[0], x[1], x[2]);
    }
    vtkCellArray* polys = poly->GetPolys();
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    while (polys->GetNextCell(n, ids))
      if (n == 3)
        m.triangles.push_back(
            {static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2])});
    meshes.push_back(std::move(m));
  }
  return meshes;
}

namespace {

void push(std::vector<float>& out, const Vec3& v) {
  out.push_back(static_cast<float>(v.x()));
  out.push_back(static_cast<float>(v.y()));
  out.push_back(static_cast<float>(v.z()));
}

io::PointArray floats(const char* name, const char* unit, int components) {
  io::PointArray a;
  a.name = name;
  a.unit = unit;
  a.components = components;
  return a;
}

}  // namespace

io::PolyDataArrays body_centres(const dem::DemSystem& dem) {
  const dem::RigidBodies& b = dem.bodies();
  io::PolyDataArrays out;
  io::PointArray id = floats("particle_id", "1", 1), shape = floats("shape_id", "1", 1);
  io::PointArray velocity = floats("velocity", "m/s", 3);
  io::PointArray omega = floats("angular_velocity", "rad/s", 3);
  // The hydrodynamic force and torque the fluid-particle coupling holds on the body (world
  // frame, torque about the centre of mass) and the contact force of the last force evaluation.
  io::PointArray hydro_force = floats("hydro_force", "N", 3);
  io::PointArray hydro_torque = floats("hydro_torque", "N m", 3);
  io::PointArray contact_force = floats("contact_force", "N", 3);
  for (std::size_t i = 0; i < b.size(); ++i) {
    push(out.points, b.position[i]);
    id.integers.push_back(static_cast<std::int32_t>(i));
    shape.integers.push_back(b.shape[i]);
    push(velocity.values, b.velocity[i]);
    push(omega.values, b.angular_velocity_world(i));
    push(hydro_force.values, b.external_force[i]);
    push(hydro_torque.values, b.external_torque[i]);
    push(contact_force.values, b.contact_force[i]);
  }
  out.arrays = {velocity, id, shape, omega, hydro_force, hydro_torque, contact_force};
  return out;
}

io::PolyDataArrays body_surfaces(const dem::DemSystem& dem, const std::vector<ShapeMesh>& meshes) {
  const dem::RigidBodies& b = dem.bodies();
  io::PolyDataArrays out;
  io::PointArray id = floats("particle_id", "1", 1), shape = floats("shape_id", "1", 1);
  io::PointArray velocity = floats("velocity", "m/s", 3);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const ShapeMesh& mesh = meshes[b.shape[i]];
    const Pose pose = dem.shape_frame_pose(i);
    const auto base = static_cast<std::int64_t>(out.point_count());
    for (const Vec3& v : mesh.vertices) {
      const Vec3 x = pose.to_world(v);
      push(out.points, x);
      push(velocity.values, b.point_velocity(i, x));
      id.integers.push_back(static_cast<std::int32_t>(i));
      shape.integers.push_back(b.shape[i]);
    }
    for (const auto& t : mesh.triangles)
      for (int k : t) out.triangles.push_back(base + k);
  }
  out.arrays = {velocity, id, shape};
  return out;
}

BodyOutput::BodyOutput(const fs::path& dir, int width, const std::vector<ShapeMesh>* meshes)
    : dir_(dir),
      width_(width),
      meshes_(meshes),
      centres_pvd_(dir / "particles.pvd"),
      surfaces_pvd_(dir / "particle_surfaces.pvd") {}

void BodyOutput::save_state(StateWriter& out) const {
  centres_pvd_.save_state(out);
  surfaces_pvd_.save_state(out);
  out.put<std::int64_t>(files_written_);
}

void BodyOutput::restore_state(StateReader& in) {
  centres_pvd_.restore_state(in);
  surfaces_pvd_.restore_state(in);
  files_written_ = in.get<std::int64_t>();
}

void BodyOutput::write(long long step, double time_s, const dem::DemSystem& dem) {
  const std::string centres = SceneOutput::series_file("particles", step, width_, "vtp");
  io::write_polydata_vtp(dir_ / centres, body_centres(dem), time_s);
  centres_pvd_.add(time_s, centres);
  files_written_ += 2;
  if (!meshes_) return;
  const std::string surfaces = SceneOutput::series_file("particle_surfaces", step, width_, "vtp");
  io::write_polydata_vtp(dir_ / surfaces, body_surfaces(dem, *meshes_), time_s);
  surfaces_pvd_.add(time_s, surfaces);
  files_written_ += 2;
}

}  // namespace rwmi::scene
