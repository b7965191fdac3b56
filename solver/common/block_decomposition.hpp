#pragma once
// The Cartesian decomposition of the lattice over the ranks (DESIGN.md, "Beyond one machine").
// The N_x x N_y x N_z nodes are split into P_x x P_y x P_z blocks, rank r = b_x + P_x (b_y +
// P_y b_z); block b_a of an axis holds the nodes [floor(b_a N_a / P_a), floor((b_a + 1) N_a /
// P_a)). Each block side that faces another block (or itself across a periodic seam) carries
// kHaloLayers layers of the neighbour's nodes: the lattice Boltzmann step of an AA pair of steps
// reads up to two nodes beyond the block (lbm_solver.hpp, set_halo_exchange), and the random
// walk's trilinear stencil one.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rwmi {

inline constexpr int kHaloLayers = 2;
// With moving bodies in the fluid the halos are three layers deep and refreshed before every
// step (distribution.hpp): the moving-boundary refill after a step reads the neighbours of an
// uncovered node, so the inner halo layer must be exact after every step, and the interpolated
// bounce-back of its links reads the post-collision state one layer further out.
inline constexpr int kCoupledHaloLayers = 3;

struct BlockLayout {
  std::array<int, 3> cells = {1, 1, 1};   // the whole lattice
  std::array<int, 3> blocks = {1, 1, 1};  // P_a
  std::array<int, 3> coords = {0, 0, 0};  // this block's b_a
  std::array<int, 3> first = {0, 0, 0};   // its first interior node (global index)
  std::array<int, 3> count = {1, 1, 1};   // its interior nodes per axis
  std::array<int, 3> halo_lo = {0, 0, 0}, halo_hi = {0, 0, 0};  // halo layers per side
  // The ranks across each side (-1: a domain face, no neighbour); may be this rank itself.
  std::array<int, 3> rank_lo = {-1, -1, -1}, rank_hi = {-1, -1, -1};
  int rank = 0;
  int layers = kHaloLayers;  // halo layers on a shared side

  // The block with its halos: nodes per axis, and the global index of its node 0 (negative or
  // beyond the lattice across a periodic seam).
  std::array<int, 3> extended() const {
    return {count[0] + halo_lo[0] + halo_hi[0], count[1] + halo_lo[1] + halo_hi[1],
            count[2] + halo_lo[2] + halo_hi[2]};
  }
  std::array<int, 3> extended_first() const {
    return {first[0] - halo_lo[0], first[1] - halo_lo[1], first[2] - halo_lo[2]};
  }
  bool split(int axis) const { return blocks[axis] > 1; }
  // The two passes of an exchange along `axis`: side 0 sends down and receives from above,
  // side 1 sends up and receives from below (-1: no neighbour there).
  int send_to(int axis, int side) const { return side == 0 ? rank_lo[axis] : rank_hi[axis]; }
  int receive_from(int axis, int side) const { return side == 0 ? rank_hi[axis] : rank_lo[axis]; }
  int rank_count() const { return blocks[0] * blocks[1] * blocks[2]; }
};

// Blocks per axis for `ranks` ranks: among the factorisations P_x P_y P_z = ranks with every
// block at least kMinBlockNodes nodes wide on a split axis, the one with the smallest halo
// surface (the nodes exchanged per step); ties prefer splitting z, then y, then x (rows along x
// stay whole, as in the serial kernel). Throws InputError (key `key`) when none exists.
// A block must be at least twice its halo wide (min_block_nodes(layers)).
inline constexpr int kMinBlockNodes = 2 * kHaloLayers;
constexpr int min_block_nodes(int layers) {
  return 2 * layers;
}
std::array<int, 3> choose_blocks(int ranks, const std::array<int, 3>& cells,
                                 const std::array<bool, 3>& periodic,
                                 const std::string& key = "numerics.ranks",
                                 int layers = kHaloLayers);
// Every P_x P_y P_z = ranks with at least min_block_nodes(layers) nodes per block on each split
// axis, z given the largest share first (the order choose_blocks breaks ties in).
std::vector<std::array<int, 3>> block_candidates(int ranks, const std::array<int, 3>& cells,
                                                 int layers = kHaloLayers);
// The nodes of one halo layer, summed over the cuts (a periodic seam of a split axis counts)
// and both directions.
double halo_surface(const std::array<int, 3>& blocks, const std::array<int, 3>& cells,
                    const std::array<bool, 3>& periodic);
// The first node of block b of an axis: floor(b cells / blocks).
int block_start(int b, int cells, int blocks);
// Checks a given P (scene key numerics.blocks) against `ranks` and the lattice.
void validate_blocks(const std::array<int, 3>& blocks, int ranks, const std::array<int, 3>& cells,
                     const std::string& key = "numerics.blocks", int layers = kHaloLayers);

BlockLayout make_block_layout(const std::array<int, 3>& cells, const std::array<bool, 3>& periodic,
                              const std::array<int, 3>& blocks, int rank, int layers = kHaloLayers);

// The block of axis `axis` holding global node i (0 <= i < cells[axis]).
int block_of(int i, int cells, int blocks);
// The rank owning global node (i, j, k).
int owner_rank(const std::array<int, 3>& node, const std::array<int, 3>& cells,
               const std::array<int, 3>& blocks);

}  // namespace rwmi
