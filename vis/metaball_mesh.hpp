#pragma once
// A small, self-contained metaball evaluator and surface mesher for drawing particles:
// f(x) = sum_i k_i / |x - x_i|^2 (paper Eq. 3), surface f = 1. The solver's own metaball
// (solver/dem) and Metaball-Imaging meshes (solver/imaging) can be drawn instead through
// SnapshotRenderer::add_shape; this one keeps vis and its tests independent of them.
#include <vtkSmartPointer.h>

#include <vector>

#include "solver/common/vec.hpp"

class vtkPolyData;

namespace rwmi::vis {

// f(x) of Eq. 3 for control points `centres` with weights `weights` (body frame).
double metaball_value(const std::vector<Vec3>& centres, const std::vector<double>& weights,
                      const Vec3& x);

// Triangulated surface f = 1 with outward normals, in the body frame, from f sampled on a
// grid of `resolution` nodes along the longest side of the bounding box. Every point with
// f >= 1 lies within sqrt(sum k_i) of some control point, which bounds the sampled box.
vtkSmartPointer<vtkPolyData> metaball_surface(const std::vector<Vec3>& centres,
                                              const std::vector<double>& weights,
                                              int resolution = 48);

}  // namespace rwmi::vis
