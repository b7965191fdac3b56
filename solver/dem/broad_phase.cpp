#include "solver/dem/broad_phase.hpp"

#include <algorithm>
#include <cmath>

#include "solver/common/checked_cast.hpp"
#include "solver/dem/loops.hpp"

namespace rwmi::dem {

Vec3 Domain::wrap(const Vec3& x) const {
  Vec3 out = x;
  for (int a = 0; a < 3; ++a) {
    if (!periodic[a]) continue;
    const double l = hi[a] - lo[a];
    out[a] = lo[a] + (x[a] - lo[a]) - l * std::floor((x[a] - lo[a]) / l);
    if (out[a] >= hi[a]) out[a] = lo[a];
  }
  return out;
}

Vec3 Domain::minimum_image_shift(const Vec3& xi, const Vec3& xj) const {
  Vec3 s = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (!periodic[a]) continue;
    const double l = hi[a] - lo[a];
    s[a] = -l * std::round((xj[a] - xi[a]) / l);
  }
  return s;
}

namespace {

// Wrapped (periodic) or clamped in floating point before the conversion, which is undefined
// for NaN and for values beyond an int.
int cell_coordinate(double x, double lo, double width, int n, bool periodic) {
  const double g = std::floor((x - lo) / width);
  if (periodic && !(g >= 0.0 && g < n)) return clamped_cell(g - n * std::floor(g / n), n);
  return clamped_cell(g, n);
}

}  // namespace

void BroadPhase::choose_cells(const Domain& d, double width, index_t bodies) {
  // Not more cells than ~2 per body (sparse sets get wider cells).
  const Vec3 len = d.length();
  auto total_cells = [&](double w) {
    double t = 1.0;
    for (int a = 0; a < 3; ++a) t *= std::max(1.0, std::floor(len[a] / w));
    return t;
  };
  while (total_cells(width) > 2.0 * bodies + 64) width *= 1.25;
  for (int a = 0; a < 3; ++a) {
    cells_[a] = std::max(1, static_cast<int>(std::floor(len[a] / width)));
    cell_width_[a] = len[a] / cells_[a];
  }
}

void BroadPhase::sort_into_cells(const Domain& d, const std::vector<Vec3>& x) {
  const index_t n = static_cast<index_t>(x.size());
  const int nc = cells_[0] * cells_[1] * cells_[2];
  // Counting sort of the bodies by cell (serial, stable: bodies ascend within a cell).
  cell_of_.resize(n);
  cell_start_.assign(nc + 1, 0);
  coords_.resize(n);
  for (index_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a)
      coords_[i][a] = cell_coordinate(x[i][a], d.lo[a], cell_width_[a], cells_[a], d.periodic[a]);
    cell_of_[i] = coords_[i][0] + cells_[0] * (coords_[i][1] + cells_[1] * coords_[i][2]);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (int c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (index_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::int32_t>(i);
}

void BroadPhase::neighbour_cells(const Domain& d, const std::array<int, 3>& home,
                                 std::vector<int>& out) const {
  out.clear();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int off[3] = {dx, dy, dz};
        int c[3];
        bool skip = false;
        for (int a = 0; a < 3; ++a) {
          c[a] = home[a] + off[a];
          if (c[a] < 0 || c[a] >= cells_[a]) {
            if (!d.periodic[a]) skip = true;
            c[a] = (c[a] + cells_[a]) % cells_[a];
          }
        }
        if (!skip) out.push_back(c[0] + cells_[0] * (c[1] + cells_[1] * c[2]));
      }
  // A periodic axis of fewer than 3 cells visits a cell twice.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void BroadPhase::scan_block(index_t b, const Domain& d, const std::vector<Vec3>& x,
                            const std::vector<double>& r, double margin) {
  const index_t n = static_cast<index_t>(x.size());
  std::vector<CandidatePair>& out = blocks_[b];
  out.clear();
  std::vector<int> cells;
  std::vector<CandidatePair> mine;
  for (index_t i = b * kBodyBlock; i < std::min(n, (b + 1) * kBodyBlock); ++i) {
    neighbour_cells(d, coords_[i], cells);
    mine.clear();
    for (int c : cells) {
      for (std::int32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
        const std::int32_t j = sorted_[s];
        if (j <= i) continue;
        const Vec3 shift = d.minimum_image_shift(x[i], x[j]);
        const double reach = r[i] + r[j] + margin;
        if ((x[j] + shift - x[i]).squaredNorm() < reach * reach)
          mine.push_back({static_cast<std::int32_t>(i), j, shift});
      }
    }
    std::sort(mine.begin(), mine.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.j < q.j; });
    out.insert(out.end(), mine.begin(), mine.end());
  }
}

void BroadPhase::find_pairs(const Domain& d, const std::vector<Vec3>& x,
                            const std::vector<double>& r, double margin,
                            std::vector<CandidatePair>& pairs) {
  const index_t n = static_cast<index_t>(x.size());
  pairs.clear();
  if (n < 2) return;
  const double r_max = *std::max_element(r.begin(), r.end());
  choose_cells(d, 2.0 * r_max + margin, n);
  sort_into_cells(d, x);
  const index_t blocks = (n + kBodyBlock - 1) / kBodyBlock;
  blocks_.resize(blocks);
  for_each_body_block(blocks, [&](index_t b) { scan_block(b, d, x, r, margin); });
  std::size_t total = 0;
  for (const auto& blk : blocks_) total += blk.size();
  pairs.reserve(total);
  for (const auto& blk : blocks_) pairs.insert(pairs.end(), blk.begin(), blk.end());
}

void BroadPhase::find_pairs_brute_force(const Domain& d, const std::vector<Vec3>& x,
                                        const std::vector<double>& r, double margin,
                                        std::vector<CandidatePair>& pairs) {
  pairs.clear();
  const auto n = static_cast<std::int32_t>(x.size());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j) {
      const Vec3 shift = d.minimum_image_shift(x[i], x[j]);
      const double reach = r[i] + r[j] + margin;
      if ((x[j] + shift - x[i]).squaredNorm() < reach * reach) pairs.push_back({i, j, shift});
    }
}

}  // namespace rwmi::dem
