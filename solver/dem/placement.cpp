#include "solver/dem/placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "solver/common/checked_cast.hpp"
#include "solver/common/rng.hpp"

namespace rwmi::dem {
namespace {

// Counter-RNG counters of a body's draws (the stream id is the body index): placement
// attempts count from 0, orientation and velocity draws have their own counters above them.
constexpr std::uint64_t kOrientationCounter = std::uint64_t{1} << 32;
constexpr std::uint64_t kVelocityCounter = std::uint64_t{2} << 32;
constexpr double kTwoPi = 6.283185307179586;

// Uniform cells of at least the largest diameter: a new sphere can only overlap spheres whose
// centres lie in its own or the 26 neighbouring cells.
class SphereGrid {
 public:
  // `cell` >= the largest diameter; it is enlarged until the grid has at most `max_cells`
  // cells (larger cells stay correct, only slower), so tiny spheres in a large region cannot
  // ask for more cells than memory holds, and every per-axis count fits an int.
  SphereGrid(const Vec3& lo, const Vec3& hi, double cell, double max_cells) : lo_(lo) {
    const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
    const double volume_cells = extent.x() / cell * (extent.y() / cell) * (extent.z() / cell);
    if (!(volume_cells <= max_cells)) cell *= std::cbrt(volume_cells / max_cells);
    for (;;) {
      double total = 1.0;
      for (int a = 0; a < 3; ++a) total *= std::max(1.0, std::ceil(extent[a] / cell));
      if (total <= 2.0 * max_cells) break;
      cell *= 1.25;  // rounding up of thin axes: grow until the product fits
    }
    cell_ = cell;
    for (int a = 0; a < 3; ++a)
      n_[a] = static_cast<int>(std::max(1.0, std::ceil(extent[a] / cell)));
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  void add(const Sphere& s) {
    spheres_.push_back(s);
    cells_[index(cell_of(s.centre))].push_back(static_cast<int>(spheres_.size() - 1));
  }
  bool free(const Sphere& s) const {
    const std::array<int, 3> c = cell_of(s.centre);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::array<int, 3> q = {c[0] + dx, c[1] + dy, c[2] + dz};
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n_[0] || q[1] >= n_[1] || q[2] >= n_[2])
            continue;
          for (int k : cells_[index(q)]) {
            const double r = spheres_[k].radius + s.radius;
            if ((spheres_[k].centre - s.centre).squaredNorm() < r * r) return false;
          }
        }
    return true;
  }

 private:
  std::array<int, 3> cell_of(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = clamped_cell((x[a] - lo_[a]) / cell_, n_[a]);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return static_cast<std::size_t>(c[0]) + n_[0] * (static_cast<std::size_t>(c[1]) + n_[1] * c[2]);
  }
  Vec3 lo_;
  double cell_ = 0.0;
  std::array<int, 3> n_{};
  std::vector<std::vector<int>> cells_;
  std::vector<Sphere> spheres_;
};

}  // namespace

std::vector<Vec3> random_sequential_fill(const Vec3& lo, const Vec3& hi,
                                         const std::vector<double>& radii, std::uint64_t seed,
                                         const std::vector<Sphere>& occupied, int attempts) {
  double largest = 0.0;
  for (double r : radii) largest = std::max(largest, r);
  for (const Sphere& s : occupied) largest = std::max(largest, s.radius);
  // Occupied spheres may lie outside the region: the grid covers both (clamped cells).
  // About four cells per sphere, at least 4096 and at most 2^24 in all.
  const double spheres = static_cast<double>(radii.size() + occupied.size());
  SphereGrid grid(lo, hi, std::max(2.0 * largest, 1e-300),
                  std::clamp(4.0 * spheres, 4096.0, 16777216.0));
  for (const Sphere& s : occupied) grid.add(s);
  // Largest first (the big holes are taken before small spheres fragment the space), the
  // result in the given order.
  std::vector<std::size_t> order(radii.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });
  std::vector<Vec3> placed_at(radii.size());
  std::size_t placed_count = 0;
  for (std::size_t k : order) {
    const double r = radii[k];
    bool placed = false;
    for (int attempt = 0; attempt < attempts && !placed; ++attempt) {
      const auto w = philox_words(seed, k, static_cast<std::uint64_t>(attempt));
      Vec3 x;
      for (int a = 0; a < 3; ++a)
        x[a] = lo[a] + r + unit_closed_open(w[a]) * std::max(0.0, hi[a] - lo[a] - 2 * r);
      const Sphere s{x, r};
      if (grid.free(s)) {
        grid.add(s);
        placed_at[k] = x;
        placed = true;
      }
    }
    if (!placed) break;
    ++placed_count;
  }
  if (placed_count < radii.size()) placed_at.resize(placed_count);  // fewer: a failure
  return placed_at;
}

Eigen::Quaterniond random_orientation(std::uint64_t seed, std::uint64_t body) {
  const auto w = philox_words(seed, body, kOrientationCounter);
  const double u1 = unit_closed_open(w[0]);
  const double a2 = kTwoPi * unit_closed_open(w[1]), a3 = kTwoPi * unit_closed_open(w[2]);
  const double r1 = std::sqrt(1.0 - u1), r2 = std::sqrt(u1);
  return Eigen::Quaterniond(r2 * std::cos(a3), r1 * std::sin(a2), r1 * std::cos(a2),
                            r2 * std::sin(a3))
      .normalized();
}

Vec3 random_velocity(std::uint64_t seed, std::uint64_t body, double speed) {
  const auto z = counter_normals3(seed, body, kVelocityCounter);
  return speed * Vec3(z[0], z[1], z[2]);
}

}  // namespace rwmi::dem
