#include "solver/scene/boundary_height.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rwmi::scene {

std::optional<double> column_crossing(const double* values, int count, std::size_t stride,
                                      double level, double z0, double dx) {
  for (int k = count - 1; k >= 0; --k) {
    const double v = values[stride * static_cast<std::size_t>(k)];
    if (v < level) continue;
    const double zk = z0 + (k + 0.5) * dx;
    if (k == count - 1) return zk + 0.5 * dx;  // dyed to the top: the top face
    const double above = values[stride * static_cast<std::size_t>(k + 1)];
    return zk + (v - level) / (v - above) * dx;  // v >= level > above
  }
  return std::nullopt;
}

std::vector<double> project_concentration(const NodeGrid& grid, const std::vector<double>& c,
                                          const std::vector<std::int32_t>* solid, int camera_axis) {
  const int u_axis = camera_axis == 0 ? 1 : 0;
  const int n_u = grid.n[u_axis], n_w = grid.n[camera_axis], n_z = grid.n[2];
  std::vector<double> out(static_cast<std::size_t>(n_u) * n_z, 0.0);
  for (int k = 0; k < n_z; ++k) {
    for (int u = 0; u < n_u; ++u) {
      double sum = 0.0;
      int fluid = 0;
      for (int w = 0; w < n_w; ++w) {
        const std::size_t n =
            camera_axis == 0 ? grid.linear_index(w, u, k) : grid.linear_index(u, w, k);
        if (solid && (*solid)[n] >= 0) continue;
        sum += c[n];
        ++fluid;
      }
      out[static_cast<std::size_t>(u) + static_cast<std::size_t>(n_u) * k] =
          fluid > 0 ? sum / fluid : 0.0;
    }
  }
  return out;
}

double layer_value(const std::vector<double>& projected, int n_u, int n_z) {
  std::vector<double> rows(static_cast<std::size_t>(n_z), 0.0);
  double largest = 0.0;
  for (int k = 0; k < n_z; ++k) {
    for (int u = 0; u < n_u; ++u)
      rows[k] += projected[static_cast<std::size_t>(u) + static_cast<std::size_t>(n_u) * k];
    rows[k] /= n_u;
    largest = std::max(largest, rows[k]);
  }
  std::vector<double> inside;
  for (double r : rows)
    if (r >= 0.5 * largest && r > 0) inside.push_back(r);
  if (inside.empty()) return 0.0;
  // The median: the interface row (partly filled, or spread by cloud-in-cell binning) does not
  // pull it down.
  const auto mid = inside.begin() + static_cast<std::ptrdiff_t>(inside.size() / 2);
  std::nth_element(inside.begin(), mid, inside.end());
  return *mid;
}

namespace {

bool column_has_solid(const NodeGrid& grid, const std::vector<std::int32_t>* solid, int i, int j) {
  if (!solid) return false;
  for (int k = 0; k < grid.n[2]; ++k)
    if ((*solid)[grid.linear_index(i, j, k)] >= 0) return true;
  return false;
}

void measure_projected(const NodeGrid& grid, const std::vector<double>& c,
                       const std::vector<std::int32_t>* solid, int camera_axis, double level,
                       BoundaryHeights& out) {
  const auto p = project_concentration(grid, c, solid, camera_axis);
  const int n_u = grid.n[camera_axis == 0 ? 1 : 0];
  double sum = 0.0;
  for (int u = 0; u < n_u; ++u) {
    const auto h = column_crossing(p.data() + u, grid.n[2], static_cast<std::size_t>(n_u), level,
                                   grid.lo.z(), grid.dx);
    if (h) sum += *h, ++out.projected_columns;
  }
  out.projected = out.projected_columns > 0 ? sum / out.projected_columns
                                            : std::numeric_limits<double>::quiet_NaN();
}

void measure_columns(const NodeGrid& grid, const std::vector<double>& c,
                     const std::vector<std::int32_t>* solid, double level, BoundaryHeights& out) {
  const std::size_t stride = static_cast<std::size_t>(grid.n[0]) * grid.n[1];
  double sum = 0.0, sum2 = 0.0;
  for (int j = 0; j < grid.n[1]; ++j) {
    for (int i = 0; i < grid.n[0]; ++i) {
      if (column_has_solid(grid, solid, i, j)) continue;
      const auto h = column_crossing(c.data() + grid.linear_index(i, j, 0), grid.n[2], stride,
                                     level, grid.lo.z(), grid.dx);
      if (!h) continue;
      sum += *h;
      sum2 += *h * *h;
      ++out.three_d_columns;
    }
  }
  const int n = out.three_d_columns;
  out.three_d = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  out.three_d_std = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0.0;
}

}  // namespace

BoundaryHeights measure_boundary(const NodeGrid& grid, const std::vector<double>& c,
                                 const std::vector<std::int32_t>* solid, int camera_axis,
                                 double level) {
  BoundaryHeights out;
  measure_projected(grid, c, solid, camera_axis, level, out);
  measure_columns(grid, c, solid, level, out);
  return out;
}

}  // namespace rwmi::scene
