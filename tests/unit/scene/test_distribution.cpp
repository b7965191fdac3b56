// The split of a distributed run chosen from the scene (solver/scene/distribution.hpp): the
// busiest block's work, lattice nodes and initial solute, decides; the halo breaks ties.
#include <gtest/gtest.h>

#include "solver/scene/distribution.hpp"
#include "solver/scene/scene_parser.hpp"

namespace rwmi::scene {
namespace {

const std::string kSource = RWMI_SOURCE_DIR;

// The paper's section 4 box without bodies: its 2e6-particle band lies in z-layer 90. The
// smallest halo cuts z (120 x 120 nodes), which would put the whole band on one rank; the
// weighted choice splits the band's plane instead.
TEST(Distribution, TheSection4BandIsSplitInItsPlane) {
  const Scene scene = load_scene_file(kSource + "/tests/benchmarks/mpi/paper_4_fluid_solute.json");
  EXPECT_EQ(choose_blocks(2, {120, 120, 180}, {true, true, false}), (std::array<int, 3>{1, 1, 2}));
  for (int ranks : {2, 4, 8}) {
    const std::array<int, 3> p = choose_blocks_for(scene, ranks);
    EXPECT_EQ(p[2], 1) << ranks << " ranks: " << p[0] << " x " << p[1] << " x " << p[2];
    EXPECT_EQ(p[0] * p[1], ranks);
  }
  // The same solute spread through the whole box: the lattice decides, the smallest halo,
  // across z.
  const Scene even = load_scene_file(
      kSource + "/tests/benchmarks/mpi/paper_4_fluid_solute.json",
      {"solute.sources.0.min=[0, 0, 0]", "solute.sources.0.max=[0.12, 0.12, 0.18]"});
  EXPECT_EQ(choose_blocks_for(even, 2), (std::array<int, 3>{1, 1, 2}));
}

// The distributed tests' cavity: its solute fills the box evenly, so the halo decides as
// before (x on 2 ranks: one 16 x 24 cut; x and z on 4).
TEST(Distribution, AnEvenSoluteKeepsTheSmallestHalo) {
  const Scene scene = load_scene_file(kSource + "/tests/mpi/lbm_solute.json");
  EXPECT_EQ(choose_blocks_for(scene, 2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(choose_blocks_for(scene, 4), (std::array<int, 3>{2, 1, 2}));
}

}  // namespace
}  // namespace rwmi::scene
