#pragma once
// The lattice node grid of DESIGN.md's grid convention: N_a cells per axis, node (i,j,k) at the
// cell centre lo + (i+0.5, j+0.5, k+0.5) dx, linear index n = i + N_x (j + N_y k).
#include <array>
#include <cstddef>

#include "solver/common/vec.hpp"

namespace rwmi {

struct NodeGrid {
  Vec3 lo = Vec3::Zero();
  double dx = 1.0;
  std::array<int, 3> n = {1, 1, 1};
  std::array<bool, 3> periodic = {false, false, false};
  // A rank's block of the whole grid (distributed runs): the global index of its node 0. `lo`
  // stays the whole grid's minimum, so that a position's node coordinate (p - lo)/dx and the
  // trilinear weights are computed as on one rank, bit for bit, and only the node indices are
  // shifted by -first into the block (velocity_samplers.hpp, concentration.cpp).
  std::array<int, 3> first = {0, 0, 0};
  // The whole grid's nodes on an axis where this grid is a block of it, else 0 (then n is the
  // whole axis, and first is 0).
  std::array<int, 3> whole = {0, 0, 0};

  std::size_t node_count() const {
    return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
           static_cast<std::size_t>(n[2]);
  }
  std::size_t linear_index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(n[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * k);
  }
  Vec3 node_position(int i, int j, int k) const {
    return lo + dx * Vec3(i + first[0] + 0.5, j + first[1] + 0.5, k + first[2] + 0.5);
  }
};

}  // namespace rwmi
