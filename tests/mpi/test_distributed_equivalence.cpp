// Distributed runs against the run on one rank, in one process per rank (run under mpirun by
// ctest: tests/mpi/CMakeLists.txt). Every rank also runs the whole scene by itself, then compares
// its block with it: the fluid's populations and velocity at every interior node, and the
// position of every solute particle it holds, by id -- bit for bit, as double. The mismatches are
// summed over the ranks, so every rank passes or fails together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "solver/common/communicator.hpp"
#include "solver/scene/distribution.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::scene {
namespace {

const std::string kScene = std::string(RWMI_SOURCE_DIR) + "/tests/mpi/lbm_solute.json";

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

struct Mismatches {
  double populations = 0, velocities = 0, solutes = 0, missing = 0, solutes_here = 0;
  double nodes_compared = 0;
  double elsewhere = 0;  // solute held by a rank whose block does not hold its cell
  // Concentration: nodes that differ (nearest-node binning: bit for bit; cloud in cell: by
  // more than 1e-12 of the largest value -- the halo's deposits are added on the owner in
  // another order than one rank adds them), and the nodes compared.
  double concentration = 0, concentration_nodes = 0;
};

// Compares this rank's block of `distributed` with the whole `serial` simulation.
Mismatches compare(Simulation& serial, Simulation& distributed, const Distribution& d) {
  Mismatches m;
  const BlockLayout& l = d.layout;
  const std::array<int, 3> e = l.extended();
  if (serial.fluid()) {
    const auto& us = serial.fluid()->velocity_si();
    const auto& ud = distributed.fluid()->velocity_si();
    for (int k = 0; k < l.count[2]; ++k)
      for (int j = 0; j < l.count[1]; ++j)
        for (int i = 0; i < l.count[0]; ++i) {
          const index_t g =
              serial.fluid()->node_index(l.first[0] + i, l.first[1] + j, l.first[2] + k);
          const index_t n =
              (i + l.halo_lo[0]) +
              static_cast<index_t>(e[0]) *
                  ((j + l.halo_lo[1]) + static_cast<index_t>(e[1]) * (k + l.halo_lo[2]));
          for (int q = 0; q < 19; ++q)
            if (!same_bits(serial.fluid()->population(q, g), distributed.fluid()->population(q, n)))
              ++m.populations;
          for (int a = 0; a < 3; ++a)
            if (!same_bits(us[a][g], ud[a][n])) ++m.velocities;
          ++m.nodes_compared;
        }
  }
  const std::vector<double>& cs = serial.concentration();
  const std::vector<double>& cd = distributed.concentration();
  const bool cic = serial.scene().solute.binning == Binning::kCloudInCell;
  double largest = 0;
  for (double c : cs) largest = std::max(largest, std::abs(c));
  const NodeGrid& gs = serial.grid();
  for (int k = 0; k < l.count[2]; ++k)
    for (int j = 0; j < l.count[1]; ++j)
      for (int i = 0; i < l.count[0]; ++i) {
        const double a = cs[gs.linear_index(l.first[0] + i, l.first[1] + j, l.first[2] + k)];
        const double b =
            cd[(i + l.halo_lo[0]) +
               static_cast<std::size_t>(e[0]) *
                   ((j + l.halo_lo[1]) + static_cast<std::size_t>(e[1]) * (k + l.halo_lo[2]))];
        if (cic ? std::abs(a - b) > 1e-12 * largest : !same_bits(a, b)) ++m.concentration;
        ++m.concentration_nodes;
      }
  std::unordered_map<std::uint64_t, std::size_t> where;
  const SoluteParticles& ps = serial.solutes();
  for (std::size_t i = 0; i < ps.size(); ++i) where[ps.id[i]] = i;
  const SoluteParticles& pd = distributed.solutes();
  for (std::size_t i = 0; i < pd.size(); ++i) {
    const auto it = where.find(pd.id[i]);
    if (it == where.end()) {
      ++m.missing;
      continue;
    }
    if (owner_of(pd.position(i), d) != l.rank) ++m.elsewhere;
    const std::size_t s = it->second;
    if (!same_bits(ps.x[s], pd.x[i]) || !same_bits(ps.y[s], pd.y[i]) ||
        !same_bits(ps.z[s], pd.z[i]))
      ++m.solutes;
  }
  m.solutes_here = static_cast<double>(pd.size());
  return m;
}

// Runs `steps` steps of the scene both ways, comparing after every `every` steps; returns the
// mismatches summed over the ranks (and checks that the solute is all there, once).
// The test scene with `overrides`, and without the numerics keys in `drop`.
Scene test_scene(const std::vector<std::string>& overrides, const std::vector<std::string>& drop) {
  std::ifstream in(kScene);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = parse_json_text(text.str(), kScene);
  for (const std::string& key : drop) j["numerics"].erase(key);
  for (const std::string& o : overrides) apply_override(j, o);
  return build_scene(j, std::string(RWMI_SOURCE_DIR) + "/tests/mpi");
}

// A start that varies along every axis (the scene's own flow is invariant along y): the
// equilibrium at a velocity of 0.01 lattice units per axis, periodic in the node indices, set
// on every node of the lattice -- of a block, at its nodes' global indices (halos included, as
// the first exchange would fill them).
void perturb(lbm::LbmSolver& fluid, const std::array<int, 3>& cells,
             const std::array<int, 3>& first) {
  const std::array<int, 3> n = fluid.config().cells;
  const double two_pi = 2.0 * std::acos(-1.0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const double x = (first[0] + i + cells[0]) % cells[0],
                     y = (first[1] + j + cells[1]) % cells[1],
                     z = (first[2] + k + cells[2]) % cells[2];
        const Vec3 u(0.01 * std::sin(two_pi * y / cells[1]), 0.01 * std::sin(two_pi * z / cells[2]),
                     0.01 * std::sin(two_pi * x / cells[0] + two_pi * y / cells[1]));
        fluid.set_equilibrium(fluid.node_index(i, j, k), 1.0, u);
      }
}

struct RunResult {
  SoluteLedger serial;
  DistributionStats distributed;
};

RunResult expect_equal_runs(const std::vector<std::string>& overrides, long long steps, int every,
                            const std::array<int, 3>& expect_blocks = {0, 0, 0},
                            const std::vector<std::string>& drop = {}) {
  Communicator& world = world_communicator();
  const Scene scene = test_scene(overrides, drop);
  const Distribution d = make_distribution(scene, world);
  if (expect_blocks[0] > 0) {
    EXPECT_EQ(d.layout.blocks, expect_blocks);
  }
  Simulation serial(scene);
  Simulation distributed(scene, &d);
  if (serial.fluid()) {
    perturb(*serial.fluid(), d.layout.cells, {0, 0, 0});
    perturb(*distributed.fluid(), d.layout.cells, d.layout.extended_first());
  }
  for (long long s = 0; s < steps; ++s) {
    serial.advance();
    distributed.advance();
    if ((s + 1) % every != 0) continue;
    Mismatches m = compare(serial, distributed, d);
    double v[9] = {m.populations, m.velocities,    m.solutes,
                   m.missing,     m.solutes_here,  m.nodes_compared,
                   m.elsewhere,   m.concentration, m.concentration_nodes};
    world.sum(v, 9);
    EXPECT_EQ(v[7], 0) << "concentration differs, step " << s + 1;
    EXPECT_EQ(v[8], static_cast<double>(serial.grid().node_count())) << "step " << s + 1;
    EXPECT_EQ(v[6], 0) << "solute outside its rank's block, step " << s + 1;
    EXPECT_EQ(v[0], 0) << "populations differ, step " << s + 1;
    EXPECT_EQ(v[1], 0) << "velocities differ, step " << s + 1;
    EXPECT_EQ(v[2], 0) << "solute positions differ, step " << s + 1;
    EXPECT_EQ(v[3], 0) << "solute ids not in the serial run, step " << s + 1;
    EXPECT_EQ(v[4], static_cast<double>(serial.solutes().size())) << "step " << s + 1;
    if (serial.fluid()) {
      EXPECT_EQ(v[5], static_cast<double>(serial.fluid()->node_count()));
    }
    const SoluteLedger total = summed_ledger(distributed.ledger(), world);
    EXPECT_TRUE(total.balanced());
    EXPECT_EQ(total.present, serial.ledger().present);
    EXPECT_EQ(total.left_total(), serial.ledger().left_total());
    EXPECT_TRUE(distributed.ledger().matches(distributed.solutes().size()));
  }
  return {serial.ledger(), distributed.distribution_stats()};
}

TEST(Distributed, RunsOnSeveralRanks) {
  // The CTest entries start 2 and 4 ranks: a world of one would compare nothing distributed.
  EXPECT_GE(world_communicator().size(), 2);
}

// The scene as shipped: the decomposition chosen (x on 2 ranks, x and z on 4: rows along x
// are split, across walls), AA streaming, double; the solute crosses the block faces.
TEST(Distributed, LbmAndSoluteEqualOneRank) {
  const int n = world_communicator().size();
  expect_equal_runs({}, 200, 25,
                    n == 2 ? std::array<int, 3>{2, 1, 1} : std::array<int, 3>{2, 1, 2});
}

// The periodic axis y split: the halos across its seam.
TEST(Distributed, SplitAlongPeriodicYEqualsOneRank) {
  const int n = world_communicator().size();
  expect_equal_runs({"numerics.blocks=[1, " + std::to_string(n) + ", 1]"}, 120, 20, {1, n, 1});
}

// z split: the lid and the floor on different ranks.
TEST(Distributed, SplitAlongZEqualsOneRank) {
  const int n = world_communicator().size();
  expect_equal_runs({"numerics.blocks=[1, 1, " + std::to_string(n) + "]"}, 120, 20, {1, 1, n});
}

// The two-lattice reference streaming and single precision.
TEST(Distributed, ReferenceStreamingInFloatEqualsOneRank) {
  expect_equal_runs({"numerics.streaming=\"reference\"", "numerics.precision=\"float\""}, 90, 15);
}

// Cloud-in-cell binning: the deposits beyond a block are summed onto their owners.
TEST(Distributed, CloudInCellConcentrationEqualsOneRank) {
  expect_equal_runs({"solute.binning=\"cic\""}, 60, 20);
}

// The walk every second step with the interval's mean velocity (numerics.solute_every).
TEST(Distributed, SoluteEveryTwoStepsEqualsOneRank) {
  expect_equal_runs({"numerics.solute_every=2"}, 100, 20);
}

// A prescribed flow (no lattice): the solute alone is distributed; open faces let it leave,
// and the ledger's exits summed over the ranks are the serial run's.
TEST(Distributed, PrescribedFlowWithOpenFacesEqualsOneRank) {
  const RunResult r =
      expect_equal_runs({"fluid={\"model\": \"constant\", \"velocity\": [0.002, -0.001, 0.001]}",
                         "domain.boundaries=\"open\"", "output.fields=[\"concentration\"]"},
                        150, 30, {0, 0, 0}, {"collision", "precision"});
  EXPECT_GT(r.serial.left[2], 1000u);  // through y-: the flow carries the solute out there
  EXPECT_GT(r.distributed.migrated, 0.0);
  EXPECT_EQ(r.distributed.all_to_all, 0);  // 0.04 mm per step: to the neighbours only
}

// Steps longer than a block (10 mm per step, blocks 16 mm wide on 2 ranks, 8 mm on 4): on 4
// ranks some particles land two blocks on, and the hand-over falls back to all-to-all.
TEST(Distributed, StepsBeyondTheNextBlockEqualOneRank) {
  const int n = world_communicator().size();
  const RunResult r =
      expect_equal_runs({"fluid={\"model\": \"constant\", \"velocity\": [0.5, 0.0, 0.0]}",
                         "domain.boundaries=\"periodic\"", "output.fields=[\"concentration\"]",
                         "numerics.blocks=[" + std::to_string(n) + ", 1, 1]"},
                        20, 5, {n, 1, 1}, {"collision", "precision"});
  EXPECT_GT(r.distributed.migrated, 0.0);
  if (n >= 4) {
    EXPECT_GT(r.distributed.all_to_all, 0);
  }
}

}  // namespace
}  // namespace rwmi::scene
