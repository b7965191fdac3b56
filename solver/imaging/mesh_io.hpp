#pragma once
// Reading closed surface meshes for Metaball-Imaging (STL, PLY, OBJ via VTK readers, VTP) and
// writing meshes (.vtp XML, .ply, .stl). Readers triangulate and merge duplicate points.
#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace rwmi {

// Throws InputError for a missing file, an unknown extension, a malformed file (checked by
// rwmi's own readers, solver/imaging/mesh_readers.hpp, before any VTK filter runs) or an empty
// mesh.
vtkSmartPointer<vtkPolyData> read_surface_mesh(const std::string& path);
// The same from the file's bytes; `format` is stl, ply, obj or vtp; `key` names it in errors.
vtkSmartPointer<vtkPolyData> surface_mesh_from_bytes(const std::string& bytes,
                                                     const std::string& format,
                                                     const std::string& key);
// By extension: .vtp, .ply (binary), .stl (binary). Written to a temporary name and renamed.
void write_surface_mesh(const std::string& path, vtkPolyData* mesh);

struct MeshRepair {
  bool holes_filled = false;  // vtkFillHolesFilter added triangles
  long boundary_edges_before = 0;
  long boundary_edges_after = 0;
};
// Cleans (merges points, drops degenerate cells), triangulates, closes holes up to
// `max_hole_size` (in the mesh's length unit; <= 0: any size) and optionally decimates to about
// `target_triangles` (vtkQuadricDecimation; <= 0: no decimation).
vtkSmartPointer<vtkPolyData> repair_surface_mesh(vtkPolyData* mesh, MeshRepair* report = nullptr,
                                                 double max_hole_size = 0.0,
                                                 long target_triangles = 0);

}  // namespace rwmi
