#pragma once
// The solute-water boundary height of the paper's §3.2 (Figs. 7 b, 10-12): the height of the
// dyed layer's top, "averaged over the boundary instead of recording the highest point".
//   projected: the concentration is averaged along the camera axis over the fluid nodes (the
//     side view of the video), giving P(u, z); in each image column u the boundary is the
//     highest height where P crosses `level` (half the layer's initial value), linear between
//     the two nodes that straddle it; h = the mean over the columns that have a crossing.
//   3D: the same crossing in every vertical node column (i, j) of C itself, averaged over the
//     columns that contain no solid node (outside the bodies); also its standard deviation.
// Heights are in m from the domain's lower z face; z is vertical (gravity along -z).
#include <cstdint>
#include <optional>
#include <vector>

#include "solver/rwm/node_grid.hpp"

namespace rwmi::scene {

// The highest z where a column's values (node k at z = z0 + (k + 1/2) dx, bottom first) cross
// `level` from above: the top node when it is >= level, nothing when no node reaches it.
std::optional<double> column_crossing(const double* values, int count, std::size_t stride,
                                      double level, double z0, double dx);

// P(u, z), u the horizontal axis across the image (x for camera_axis y, y for camera_axis x):
// the mean of c over the fluid nodes (solid[n] < 0, or all nodes when solid is null) of each
// line along camera_axis; 0 where a line is all solid. Layout u + n_u z.
std::vector<double> project_concentration(const NodeGrid& grid, const std::vector<double>& c,
                                          const std::vector<std::int32_t>* solid, int camera_axis);

// The layer's initial value from a projected profile at t = 0: the median of the image-row
// means that are at least half the largest row mean (the rows inside the layer).
double layer_value(const std::vector<double>& projected, int n_u, int n_z);

struct BoundaryHeights {
  double projected = 0.0;  // h [m]; NaN when no column has a crossing
  int projected_columns = 0;
  double three_d = 0.0;  // [m]; NaN when no column outside the bodies has a crossing
  double three_d_std = 0.0;
  int three_d_columns = 0;
};

BoundaryHeights measure_boundary(const NodeGrid& grid, const std::vector<double>& c,
                                 const std::vector<std::int32_t>* solid, int camera_axis,
                                 double level);

}  // namespace rwmi::scene
