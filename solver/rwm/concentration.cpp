#include "solver/rwm/concentration.hpp"

#include <algorithm>
#include <cmath>

#include "solver/common/checked_cast.hpp"
#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi {
namespace {

// Node of the cell containing q on one axis (nodes are cell centres): wrapped on periodic
// axes, clamped to [0, n-1] otherwise.
int whole_grid_node(double q, double lo, double dx, int n, bool periodic) {
  const double g = std::floor((q - lo) / dx);
  if (periodic && !(g >= 0.0 && g < n)) {
    // The wrapped value is clamped before the conversion (rounding at huge g, or a NaN,
    // would make static_cast<int> undefined).
    return clamped_cell(g - n * std::floor(g / n), n);
  }
  return clamped_cell(g, n);
}

// The same on a rank's block (NodeGrid::first, whole): the whole grid's node, shifted.
int nearest_node(double q, const NodeGrid& grid, int axis) {
  const int whole = grid.whole[axis];
  if (whole == 0)
    return whole_grid_node(q, grid.lo[axis], grid.dx, grid.n[axis], grid.periodic[axis]);
  const int i = whole_grid_node(q, grid.lo[axis], grid.dx, whole, grid.periodic[axis]);
  return std::clamp(i - grid.first[axis], 0, grid.n[axis] - 1);
}

}  // namespace

void count_per_node(const SoluteParticles& particles, const NodeGrid& grid,
                    std::vector<std::uint32_t>& out) {
  out.assign(grid.node_count(), 0);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const int i = nearest_node(particles.x[p], grid, 0);
    const int j = nearest_node(particles.y[p], grid, 1);
    const int k = nearest_node(particles.z[p], grid, 2);
    ++out[grid.linear_index(i, j, k)];
  }
}

void bin_concentration(const SoluteParticles& particles, double mass_per_particle,
                       const NodeGrid& grid, Binning binning, std::vector<double>& out) {
  const double per_particle = mass_per_particle / (grid.dx * grid.dx * grid.dx);  // Eq. 16
  if (binning == Binning::kNearestNode) {
    std::vector<std::uint32_t> counts;
    count_per_node(particles, grid, counts);
    out.resize(counts.size());
    for (std::size_t n = 0; n < counts.size(); ++n) out[n] = per_particle * counts[n];
    return;
  }
  // Cloud in cell: the trilinear weights of the velocity interpolation (axis_stencil), so the
  // weights of one particle always sum to 1 -- wrapped across periodic seams, folded onto the
  // outermost node on other axes (f = 0 there puts the whole weight on that node).
  out.assign(grid.node_count(), 0.0);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const AxisStencil sx = axis_stencil(particles.x[p], grid, 0);
    const AxisStencil sy = axis_stencil(particles.y[p], grid, 1);
    const AxisStencil sz = axis_stencil(particles.z[p], grid, 2);
    const int is[2] = {sx.i0, sx.i1}, js[2] = {sy.i0, sy.i1}, ks[2] = {sz.i0, sz.i1};
    const double wx[2] = {1.0 - sx.f, sx.f}, wy[2] = {1.0 - sy.f, sy.f}, wz[2] = {1.0 - sz.f, sz.f};
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a)
          out[grid.linear_index(is[a], js[b], ks[c])] += per_particle * wx[a] * wy[b] * wz[c];
  }
}

}  // namespace rwmi
