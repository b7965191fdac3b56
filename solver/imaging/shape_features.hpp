#pragma once
// Shape features of a metaball particle (paper §4, Eqs. 41–44, Table 1):
//   sphericity   φ  = A_ve / A              (A_ve: area of the volume-equivalent sphere)
//   circularity  C_c = π D_s / P_p          (P_p: perimeter of the maximum projected area)
//   D_ns = D_n / D_s,  D_n = (6V/π)^{1/3},  D_s = √(4 A_m / π)
//   Corey shape factor CSF = L_s / √(L_i L_l)  (extents along the principal axes of inertia)
//   A_m: maximum projected area over all viewing directions.
// Surface area A and the extents come from the projected flying-edges mesh; V from
// compute_mass_properties; projections from the silhouette field
//   s(u, v) = 1 − (max_t f(q(u,v) + t d))^{-1/2}
// (exactly linear in the distance for a sphere) contoured by oriented marching squares, whose
// segments give the area (Green) and the perimeter.
#include "solver/common/vec.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi {

struct ShapeFeatureOptions {
  int mesh_cells = 80;          // surface mesh resolution (area, axis extents)
  int coarse_directions = 100;  // hemisphere directions of the first A_m search
  int coarse_grid = 32;         // silhouette grid cells per side, coarse search
  int fine_grid = 96;           // silhouette grid cells per side, refinement and final value
  int starts = 2;               // best coarse directions refined by pattern search
};

struct Silhouette {
  double area = 0.0;
  double perimeter = 0.0;
};

struct ShapeFeatures {
  double volume = 0.0;
  double surface_area = 0.0;
  double nominal_diameter = 0.0;             // D_n
  double max_projected_area = 0.0;           // A_m
  double projected_perimeter = 0.0;          // P_p of the maximum projection
  double surface_equivalent_diameter = 0.0;  // D_s
  double sphericity = 0.0;
  double circularity = 0.0;
  double dns = 0.0;
  double csf = 0.0;
  Vec3 axis_lengths = Vec3::Zero();  // L_s <= L_i <= L_l
  Vec3 max_projection_direction = Vec3::UnitZ();
};

// Silhouette of the shape seen along `direction` on a grid x grid raster over its bounding
// sphere.
Silhouette projected_silhouette(const Metaball& shape, const Vec3& direction, int grid);

// The viewing direction of the maximum projected area A_m (upper hemisphere, unit length).
Vec3 max_projection_direction(const Metaball& shape, const ShapeFeatureOptions& options = {});

ShapeFeatures compute_shape_features(const Metaball& shape,
                                     const ShapeFeatureOptions& options = {});

}  // namespace rwmi
