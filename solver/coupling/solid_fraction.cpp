#include "solver/coupling/solid_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "solver/common/parallel.hpp"

namespace rwmi::coupling {

namespace {

// One body that may cover one cell. `shift` is added to the cell's sample points to reach the
// body's periodic image (zero on non-periodic axes).
struct CellBody {
  std::size_t cell = 0;
  int body = 0;
  Vec3 shift = Vec3::Zero();
};

// Squared distance from point c to the axis-aligned box [lo, lo + dx]^3.
double distance2_to_cell(const Vec3& c, const Vec3& lo, double dx) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - c[a], 0.0, c[a] - (lo[a] + dx)});
    d2 += d * d;
  }
  return d2;
}

// Unwrapped cell index range [lo, hi] along `axis` that the interval [c - r, c + r] covers;
// clamped to the lattice on a non-periodic axis (empty when lo > hi).
void cell_range(const NodeGrid& grid, int axis, double c, double r, long& lo, long& hi) {
  // Clamped in floating point first: the conversion is undefined beyond a long (or for NaN).
  const auto cell = [&](double x) {
    const double g = std::floor((x - grid.lo[axis]) / grid.dx);
    return g > -4e18 ? (g < 4e18 ? static_cast<long>(g) : 4000000000000000000L)
                     : -4000000000000000000L;
  };
  lo = cell(c - r);
  hi = cell(c + r);
  if (!grid.periodic[axis]) {
    lo = std::max(lo, 0L);
    hi = std::min(hi, static_cast<long>(grid.n[axis]) - 1);
  }
}

long wrap(long i, int n) {
  const long m = i % n;
  return m < 0 ? m + n : m;
}

// Appends every cell whose box meets the bounding sphere of body b.
void collect_cells(const Metaball& shape, const Pose& pose, int body, const NodeGrid& grid,
                   std::vector<CellBody>& out) {
  const Vec3 c = pose.to_world(shape.bounding_centre());
  const double r = shape.bounding_radius();
  long lo[3], hi[3];
  for (int a = 0; a < 3; ++a) cell_range(grid, a, c[a], r, lo[a], hi[a]);
  for (long k = lo[2]; k <= hi[2]; ++k)
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long i = lo[0]; i <= hi[0]; ++i) {
        const long u[3] = {i, j, k};
        const Vec3 cell_lo = grid.lo + grid.dx * Vec3(i, j, k);
        if (distance2_to_cell(c, cell_lo, grid.dx) > r * r) continue;
        long w[3];
        for (int a = 0; a < 3; ++a) w[a] = wrap(u[a], grid.n[a]);
        CellBody e;
        e.cell = grid.linear_index(static_cast<int>(w[0]), static_cast<int>(w[1]),
                                   static_cast<int>(w[2]));
        e.body = body;
        e.shift = grid.dx * Vec3(i - w[0], j - w[1], k - w[2]);
        out.push_back(e);
      }
}

// ε of one cell from the candidate bodies entries[begin, end) (all of that cell): the fraction of
// the s³ sub-cell midpoints inside any of them.
double cell_fraction(const std::vector<Metaball>& shapes, const BodyPoses& poses,
                     const NodeGrid& grid, const CellBody* entries, std::size_t count, int s) {
  const std::size_t n = entries[0].cell;
  const int i = static_cast<int>(n % grid.n[0]);
  const int j = static_cast<int>((n / grid.n[0]) % grid.n[1]);
  const int k = static_cast<int>(n / (static_cast<std::size_t>(grid.n[0]) * grid.n[1]));
  const Vec3 cell_lo = grid.lo + grid.dx * Vec3(i, j, k);
  const double h = grid.dx / s;
  int inside = 0;
  for (int c = 0; c < s; ++c)
    for (int b = 0; b < s; ++b)
      for (int a = 0; a < s; ++a) {
        const Vec3 p = cell_lo + h * Vec3(a + 0.5, b + 0.5, c + 0.5);
        for (std::size_t e = 0; e < count; ++e) {
          const int body = entries[e].body;
          const Metaball& shape = shapes[static_cast<std::size_t>(poses.shape[body])];
          if (value_world(shape, poses.pose[body], p + entries[e].shift) > 1.0) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) / (static_cast<double>(s) * s * s);
}

}  // namespace

void solid_fraction(const std::vector<Metaball>& shapes, const BodyPoses& poses,
                    const NodeGrid& grid, std::vector<double>& eps, int samples_per_axis) {
  if (samples_per_axis < 1)
    throw std::invalid_argument("solid_fraction: samples_per_axis must be >= 1, got " +
                                std::to_string(samples_per_axis));
  eps.assign(grid.node_count(), 0.0);
  std::vector<CellBody> entries;
  for (std::size_t b = 0; b < poses.size(); ++b)
    collect_cells(shapes[static_cast<std::size_t>(poses.shape[b])], poses.pose[b],
                  static_cast<int>(b), grid, entries);
  std::stable_sort(entries.begin(), entries.end(),
                   [](const CellBody& x, const CellBody& y) { return x.cell < y.cell; });
  std::vector<std::size_t> group_start;  // first entry of each distinct cell
  for (std::size_t e = 0; e < entries.size(); ++e)
    if (e == 0 || entries[e].cell != entries[e - 1].cell) group_start.push_back(e);
  group_start.push_back(entries.size());
  const auto groups = static_cast<index_t>(group_start.size()) - 1;
  for_each_index(groups, [&](index_t g) {
    const std::size_t begin = group_start[g], end = group_start[g + 1];
    eps[entries[begin].cell] =
        cell_fraction(shapes, poses, grid, &entries[begin], end - begin, samples_per_axis);
  });
}

void apply_fluid_volume(std::vector<double>& concentration, const std::vector<double>& eps) {
  if (concentration.size() != eps.size())
    throw std::invalid_argument("apply_fluid_volume: " + std::to_string(eps.size()) +
                                " solid fractions for " + std::to_string(concentration.size()) +
                                " nodes");
  const auto n = static_cast<index_t>(concentration.size());
  for_each_cell(n, [&](index_t i) {
    const double fluid = 1.0 - eps[i];
    concentration[i] = fluid <= 1e-12 ? 0.0 : concentration[i] / fluid;
  });
}

}  // namespace rwmi::coupling
