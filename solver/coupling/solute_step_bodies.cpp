// SoluteBodyInteraction::StepBodies (solute_step_bodies.hpp): the cell list of the bodies'
// covering spheres and the first pass's occupancy grid.
#include "solver/coupling/solute_step_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/common/checked_cast.hpp"

namespace rwmi::coupling {
namespace {

// Cells of a cell list along an axis of extent v cells: ceil(v), at least 1, at most 2^22
// (defined for NaN and huge extents: 1 and 2^22).
int cells_along(double v) {
  if (!(v >= 1.0)) return 1;
  return v < double(1 << 22) ? static_cast<int>(std::ceil(v)) : (1 << 22);
}

}  // namespace

void SoluteBodyInteraction::StepBodies::unwrap_to(Vec3& x, const Vec3& reference,
                                                  const SoluteDomain& domain) {
  for (int a = 0; a < 3; ++a) {
    if (!domain.periodic(a)) continue;
    const double length = domain.hi[a] - domain.lo[a];
    if (x[a] - reference[a] > 0.5 * length) x[a] -= length;
    if (reference[a] - x[a] > 0.5 * length) x[a] += length;
  }
}

std::vector<Vec3> SoluteBodyInteraction::StepBodies::periodic_shifts(const Metaball& m,
                                                                     const Pose& at_t,
                                                                     const Pose& at_next,
                                                                     const SoluteDomain& domain) {
  const Vec3 c0 = at_t.to_world(m.bounding_centre()), c1 = at_next.to_world(m.bounding_centre());
  const Vec3 centre = 0.5 * (c0 + c1);
  const double radius = m.bounding_radius() + 0.5 * (c1 - c0).norm();
  std::vector<Vec3> shifts = {Vec3::Zero()};
  for (int a = 0; a < 3; ++a) {
    if (!domain.periodic(a)) continue;
    const double length = domain.hi[a] - domain.lo[a];
    std::vector<double> along;
    if (centre[a] - radius < domain.lo[a]) along.push_back(length);    // reaches below lo
    if (centre[a] + radius >= domain.hi[a]) along.push_back(-length);  // reaches above hi
    const std::size_t existing = shifts.size();
    for (double d : along)
      for (std::size_t k = 0; k < existing; ++k) {
        Vec3 s = shifts[k];
        s[a] += d;
        shifts.push_back(s);
      }
  }
  return shifts;
}

void SoluteBodyInteraction::StepBodies::build_cells() {
  const std::size_t n = size();
  std::vector<Vec3> centre(n);
  std::vector<double> radius(n);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  double cell = 0.0;
  for (std::size_t b = 0; b < n; ++b) {
    const Vec3 c0 = before_[b].world(shape(b).bounding_centre());
    const Vec3 c1 = after_[b].world(shape(b).bounding_centre());
    centre[b] = 0.5 * (c0 + c1);
    radius[b] = shape(b).bounding_radius() + 0.5 * (c1 - c0).norm();
    lo = lo.cwiseMin(centre[b] - Vec3::Constant(radius[b]));
    hi = hi.cwiseMax(centre[b] + Vec3::Constant(radius[b]));
    cell = std::max(cell, radius[b]);
  }
  if (n == 0) return;
  // Cells one covering radius wide (each body in at most 27 cells; a particle meets few
  // false candidates), at most 2^21 cells.
  const Vec3 extent = hi - lo;
  while (extent.x() / cell * (extent.y() / cell) * (extent.z() / cell) > double(1 << 21)) cell *= 2;
  origin_ = lo;
  inv_cell_ = 1.0 / cell;
  for (int a = 0; a < 3; ++a) dims_[a] = cells_along(extent[a] / cell);
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  auto for_cells = [&](std::size_t b, auto&& visit) {
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = clamped_cell((centre[b][a] - radius[b] - lo[a]) * inv_cell_, dims_[a]);
      c1[a] = clamped_cell((centre[b][a] + radius[b] - lo[a]) * inv_cell_, dims_[a]);
    }
    for (int k = c0[2]; k <= c1[2]; ++k)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int i = c0[0]; i <= c1[0]; ++i)
          visit(i + static_cast<std::size_t>(dims_[0]) * (j + dims_[1] * k));
  };
  for (std::size_t b = 0; b < n; ++b) for_cells(b, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t b = 0; b < n; ++b)  // ascending b: each cell's list is sorted
    for_cells(b, [&](std::size_t c) { items_[fill[c]++] = static_cast<std::uint32_t>(b); });
  cover_centre_ = centre;
  cover_radius2_.resize(n);
  for (std::size_t b = 0; b < n; ++b)
    cover_radius2_[b] = radius[b] * (1.0 + kNearMargin) * (radius[b] * (1.0 + kNearMargin));
  build_near_grid(centre, radius, lo, hi, cell / kNearRefinement);
}

// Occupancy bits of cells `cell` wide over [lo, hi]: set where the cell box meets a covering sphere
// grown by kNearMargin (rounding of the frame maps). A point in an empty cell, or outside the
// grid, lies outside every covering sphere, so outside every body's bounding sphere at t and at
// t + dt (the covering sphere holds both), where f < 1 (Metaball::bounding_radius).
void SoluteBodyInteraction::StepBodies::build_near_grid(const std::vector<Vec3>& centre,
                                                        const std::vector<double>& radius,
                                                        const Vec3& lo, const Vec3& hi,
                                                        double cell) {
  const Vec3 extent = hi - lo;
  while (extent.x() / cell * (extent.y() / cell) * (extent.z() / cell) > double(1 << 22)) cell *= 2;
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    near_.origin[a] = lo[a];
    near_.dims[a] = cells_along(extent[a] / cell);
    near_.last_cell[a] = near_.dims[a] - 1;
    cells *= static_cast<std::size_t>(near_.dims[a]);
  }
  near_.inv_cell = 1.0 / cell;
  near_occupied_.assign(cells / 32 + 1, 0);
  for (std::size_t b = 0; b < centre.size(); ++b) {
    const double r = radius[b] * (1.0 + kNearMargin);
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] =
          std::clamp(static_cast<int>((centre[b][a] - r - lo[a]) / cell) - 1, 0, near_.dims[a] - 1);
      c1[a] =
          std::clamp(static_cast<int>((centre[b][a] + r - lo[a]) / cell) + 1, 0, near_.dims[a] - 1);
    }
    for (int k = c0[2]; k <= c1[2]; ++k)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int i = c0[0]; i <= c1[0]; ++i) {
          const Vec3 box_lo = lo + cell * Vec3(i, j, k);
          const Vec3 nearest = centre[b].cwiseMax(box_lo).cwiseMin(box_lo + Vec3::Constant(cell));
          const std::size_t c = i + static_cast<std::size_t>(near_.dims[0]) *
                                        (j + static_cast<std::size_t>(near_.dims[1]) * k);
          if ((nearest - centre[b]).norm() <= r)
            near_occupied_[c >> 5] |= std::uint32_t{1} << (c & 31);
        }
  }
}

}  // namespace rwmi::coupling
