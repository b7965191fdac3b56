// The Cartesian decomposition of distributed runs (solver/common/block_decomposition.hpp): the
// block grid chosen from the rank count and the lattice, the blocks' extents and halos, and the
// owner of every node. (The halo exchange itself needs several ranks: tests/mpi.)
#include <gtest/gtest.h>

#include <set>

#include "solver/common/block_decomposition.hpp"
#include "solver/common/error.hpp"

namespace rwmi {
namespace {

// The halo surface (nodes per layer, both ways) decides: on the §4 lattice (periodic in x and
// y, walls on z) a cut across z costs one 120 x 120 face, a split of x or y two 120 x 180 faces
// (its periodic seam too).
TEST(BlockDecomposition, ChoosesTheSmallestHaloSurface) {
  const std::array<int, 3> paper4 = {120, 120, 180};
  const std::array<bool, 3> xy_periodic = {true, true, false};
  EXPECT_EQ(choose_blocks(1, paper4, xy_periodic), (std::array<int, 3>{1, 1, 1}));
  // 2 ranks: z has one cut of 14 400 nodes; x or y two (periodic seam) of 21 600.
  EXPECT_EQ(choose_blocks(2, paper4, xy_periodic), (std::array<int, 3>{1, 1, 2}));
  // 4: z x 4 is 3 cuts of 14 400 = 43 200; y x 2, z x 2 is 2 x 21 600 + 14 400 = 57 600.
  EXPECT_EQ(choose_blocks(4, paper4, xy_periodic), (std::array<int, 3>{1, 1, 4}));
  // 64 on a cube, all periodic: 4 x 4 x 4 (every axis cut alike).
  EXPECT_EQ(choose_blocks(64, {256, 256, 256}, {true, true, true}), (std::array<int, 3>{4, 4, 4}));
  // Ties prefer z, then y: rows along x stay whole.
  EXPECT_EQ(choose_blocks(2, {64, 64, 64}, {true, true, true}), (std::array<int, 3>{1, 1, 2}));
}

TEST(BlockDecomposition, RefusesBlocksThinnerThanTheHalo) {
  // 5 ranks on a lattice 16 nodes high only fit along x and y in blocks of >= 4.
  EXPECT_EQ(choose_blocks(5, {40, 40, 16}, {false, false, false}), (std::array<int, 3>{1, 5, 1}));
  EXPECT_THROW(choose_blocks(7, {8, 8, 8}, {false, false, false}), InputError);
  try {
    validate_blocks({2, 1, 2}, 2, {32, 32, 32});
    FAIL() << "a product of 4 blocks for 2 ranks was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("numerics.blocks"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("number of ranks, 2"), std::string::npos);
  }
  EXPECT_THROW(validate_blocks({1, 1, 8}, 8, {32, 32, 24}), InputError);  // 3 nodes per block
  EXPECT_NO_THROW(validate_blocks({1, 1, 6}, 6, {32, 32, 24}));
}

// Every node has exactly one owner, the blocks tile the lattice, and a block's halo sides and
// neighbours follow the faces: two layers towards another block or across a periodic seam,
// none at a wall.
TEST(BlockDecomposition, BlocksTileTheLatticeWithHalosAtSharedSides) {
  const std::array<int, 3> cells = {13, 17, 10}, blocks = {3, 2, 2};
  const std::array<bool, 3> periodic = {true, false, false};
  std::vector<int> owner(13 * 17 * 10, -1);
  for (int r = 0; r < 12; ++r) {
    const BlockLayout l = make_block_layout(cells, periodic, blocks, r);
    EXPECT_EQ(l.coords[0] + 3 * (l.coords[1] + 2 * l.coords[2]), r);
    for (int k = l.first[2]; k < l.first[2] + l.count[2]; ++k)
      for (int j = l.first[1]; j < l.first[1] + l.count[1]; ++j)
        for (int i = l.first[0]; i < l.first[0] + l.count[0]; ++i) {
          int& o = owner[i + 13 * (j + 17 * k)];
          EXPECT_EQ(o, -1) << "node owned twice";
          o = r;
          EXPECT_EQ(owner_rank({i, j, k}, cells, blocks), r);
        }
    // x is periodic and split: halos on both sides, neighbours wrap.
    EXPECT_EQ(l.halo_lo[0], kHaloLayers);
    EXPECT_EQ(l.halo_hi[0], kHaloLayers);
    EXPECT_EQ(l.rank_lo[0] % 3, (l.coords[0] + 2) % 3);
    // y and z have walls: no halo at the outer sides.
    EXPECT_EQ(l.halo_lo[1], l.coords[1] == 0 ? 0 : kHaloLayers);
    EXPECT_EQ(l.halo_hi[2], l.coords[2] == 1 ? 0 : kHaloLayers);
    EXPECT_EQ(l.rank_hi[2], l.coords[2] == 1 ? -1 : r + 6);
    EXPECT_EQ(l.extended()[0], l.count[0] + 2 * kHaloLayers);
    EXPECT_EQ(l.extended_first()[0], l.first[0] - kHaloLayers);
  }
  for (int o : owner) EXPECT_GE(o, 0);
  // An unsplit axis is the whole lattice: periodic or walled as it is, no halo.
  const BlockLayout one = make_block_layout(cells, periodic, {1, 1, 1}, 0);
  EXPECT_EQ(one.extended(), cells);
  EXPECT_EQ(one.rank_lo[0], -1);
}

TEST(BlockDecomposition, BlockOfAgreesWithTheSplit) {
  for (int n : {4, 7, 100, 181})
    for (int p = 1; p <= n / 4; ++p) {
      std::set<int> seen;
      for (int i = 0; i < n; ++i) {
        const int b = block_of(i, n, p);
        ASSERT_GE(b, 0);
        ASSERT_LT(b, p);
        EXPECT_LE(static_cast<long long>(b) * n / p, i);
        EXPECT_GT(static_cast<long long>(b + 1) * n / p, i);
        seen.insert(b);
      }
      EXPECT_EQ(static_cast<int>(seen.size()), p);
    }
}

}  // namespace
}  // namespace rwmi
