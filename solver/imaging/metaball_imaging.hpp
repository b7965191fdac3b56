#pragma once
// Metaball-Imaging (refs 26, 29; paper §2.2): control points and weights of a metaball whose
// f = 1 surface reproduces a closed surface mesh.
//  1. Preprocessing: the mesh is normalised (centroid to the origin, volume-equivalent
//     diameter to 1), its surface is sampled area-uniformly (points + normals; the counter
//     RNG of solver/common/rng.hpp keyed by (seed, sample), so the samples are the same with
//     every standard library) and its interior on a regular grid (points deeper than half a
//     cell by the signed distance to the mesh).
//  2. Principal contour by sphere clustering: interior points are clustered (k-means, k = N,
//     farthest-point seeding); each cluster gives a control point at its mean and a weight
//     from its inscribed-sphere radius r (distance to the surface), k = r² — a union of balls
//     that captures the principal contour.
//  3. Refinement: the weights by non-negative least squares of f = 1 on the surface samples,
//     then positions and weights together by Levenberg–Marquardt on the distance residual
//     (f − 1)/|∇f| (solver/shape/metaball_fit.hpp).
//  4. Clean-up: control points carrying detached blobs are dropped, then every point whose
//     removal does not raise the two-way mean surface distance; one common weight factor in
//     [1/2, 2] restores the volume.
// The result is mapped back to the mesh's frame and units.
#include <vtkSmartPointer.h>

#include <string>

#include "solver/shape/metaball.hpp"

class vtkPolyData;

namespace rwmi {

// Most surface samples a fit accepts (rwmi image --samples).
constexpr int kMaxSurfaceSamples = 1000000;

struct ImagingOptions {
  int control_points = 40;
  int surface_samples = 3000;  // 1 to kMaxSurfaceSamples
  int interior_grid = 40;      // interior samples on a grid this many cells across
  int iterations = 100;        // Levenberg–Marquardt iterations
  unsigned seed = 1;
};

struct ImagingResult {
  Metaball shape;                    // in the mesh's frame and length unit
  double equivalent_diameter = 0.0;  // of the mesh (volume-equivalent)
  double mesh_volume = 0.0;
  double shape_volume = 0.0;
  double mean_distance = 0.0;  // mean |distance| between the surfaces, both ways
  double max_distance = 0.0;   // max |distance| both ways
  double volume_error() const { return std::abs(shape_volume - mesh_volume) / mesh_volume; }
};

ImagingResult metaball_imaging(vtkPolyData* closed_mesh, const ImagingOptions& options = {});

}  // namespace rwmi
