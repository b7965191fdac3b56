#pragma once
// Broad phase: a cell list over bounding spheres, O(N) per build.
//
// Cells are at least as wide as the largest interaction diameter, so every candidate of body i
// is in the 27 cells around it. On a non-periodic axis bodies outside the domain are clamped
// into the edge cells (still correct, since clamping never separates neighbours by more than
// one cell); on a periodic axis the cells wrap and displacements use the minimum image.
// Pairs come out sorted by (i, j) with i < j whatever the thread count: each block of
// kBodyBlock (loops.hpp) bodies writes its own list (j sorted) and the blocks are concatenated
// in order.
#include <array>
#include <cstdint>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/vec.hpp"

namespace rwmi::dem {

struct Domain {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
  std::array<bool, 3> periodic = {false, false, false};

  Vec3 length() const { return hi - lo; }
  // Wraps x into [lo, hi) on periodic axes.
  Vec3 wrap(const Vec3& x) const;
  // The shift s (a multiple of the periods) that makes |x_j + s - x_i| smallest.
  Vec3 minimum_image_shift(const Vec3& xi, const Vec3& xj) const;
};

struct CandidatePair {
  std::int32_t i = 0, j = 0;  // i < j
  Vec3 shift = Vec3::Zero();  // add to body j's position (periodic image)
};

class BroadPhase {
 public:
  // Candidate pairs with |x_i - (x_j + shift)| < r_i + r_j + margin.
  void find_pairs(const Domain& domain, const std::vector<Vec3>& centres,
                  const std::vector<double>& radii, double margin,
                  std::vector<CandidatePair>& pairs);
  // Reference: all pairs by brute force O(N^2), same order and test.
  static void find_pairs_brute_force(const Domain& domain, const std::vector<Vec3>& centres,
                                     const std::vector<double>& radii, double margin,
                                     std::vector<CandidatePair>& pairs);
  std::array<int, 3> cells() const { return cells_; }

 private:
  // Cells of at least `width` on every axis, at most ~2 per body.
  void choose_cells(const Domain& d, double width, index_t bodies);
  // Cell coordinates of every body and the bodies sorted by cell.
  void sort_into_cells(const Domain& d, const std::vector<Vec3>& centres);
  // The distinct cells around (and including) cell `home` (wrapped on periodic axes).
  void neighbour_cells(const Domain& d, const std::array<int, 3>& home,
                       std::vector<int>& out) const;
  // Pairs (i, j > i) of the bodies i of block b into blocks_[b].
  void scan_block(index_t b, const Domain& d, const std::vector<Vec3>& centres,
                  const std::vector<double>& radii, double margin);

  std::array<int, 3> cells_ = {1, 1, 1};
  Vec3 cell_width_ = Vec3::Ones();
  std::vector<std::array<int, 3>> coords_;
  std::vector<std::int32_t> cell_of_, cell_start_, sorted_;
  std::vector<std::vector<CandidatePair>> blocks_;
};

}  // namespace rwmi::dem
