#pragma once
// The metaball surface mesher (target rwmi_shape_mesh; the only one in rwmi: scenes' body
// output and snapshots, Metaball-Imaging, shape features, vis tests, the image-regression
// scenes and the benchmarks all mesh through it).
//
// Watertight triangle mesh of a metaball surface f = 1 (paper Eq. 3) in its body frame: f
// sampled on a vtkImageData over the padded AABB, vtkFlyingEdges3D at iso-value 1, every
// vertex then projected onto f = 1 along ∇f (Metaball::project_to_surface), outward normals
// = −∇f/|∇f| (analytic, so shading needs no normals filter). Built once per shape; posed
// copies are cheap point transforms. The mesh is closed because the sampled box contains the
// whole solid with at least two empty cells on every side.
#include <vtkSmartPointer.h>

#include <string>

#include "solver/common/pose.hpp"
#include "solver/shape/metaball.hpp"

class vtkPolyData;

namespace rwmi {

struct SurfaceMeshOptions {
  int cells_per_axis = 64;  // samples across the longest AABB side
  bool project_vertices = true;
};

vtkSmartPointer<vtkPolyData> metaball_surface_mesh(const Metaball& shape,
                                                   const SurfaceMeshOptions& options = {});

// A copy with points moved by pose (x_world = pose.to_world(x_body)) and normals rotated.
vtkSmartPointer<vtkPolyData> posed_mesh(vtkPolyData* body_mesh, const Pose& pose);

struct MeshTopology {
  long triangles = 0;
  long boundary_edges = 0;        // edges used by one triangle (0 for a closed mesh)
  long non_manifold_edges = 0;    // edges used by more than two triangles
  long euler_characteristic = 0;  // V − E + F (2 per closed genus-0 component)
  bool closed_manifold() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};
MeshTopology mesh_topology(vtkPolyData* mesh);

// Area and enclosed volume (divergence theorem) of a closed triangle mesh.
double mesh_area(vtkPolyData* mesh);
double mesh_volume(vtkPolyData* mesh);

}  // namespace rwmi
