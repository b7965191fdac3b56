// Distributed runs against the run on one rank, in one process per rank (run under mpirun by
// ctest: tests/mpi/CMakeLists.txt). Every rank also runs the whole scene by itself, then compares
// its block with it: the fluid's populations and velocity at every interior node, and the
// position of every solute particle it holds, by id -- bit for bit, as double; with bodies also
// the solid map of its interior, and every body's pose, velocities and hydrodynamic force (the
// bodies are replicated on every rank). The mismatches are summed over the ranks, so every rank
// passes or fails together.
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
const std::string kCoupledScene = std::string(RWMI_SOURCE_DIR) + "/tests/mpi/coupled.json";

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
  double solid = 0;        // interior nodes whose body id differs
  double body_values = 0;  // body pose, velocity and force components that differ
};

bool same_vec(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

// Every body's state, bit for bit: position, orientation, velocities, the hydrodynamic force
// and torque the DEM was given.
double body_mismatches(const Simulation& serial, const Simulation& distributed) {
  if (!serial.dem()) return 0;
  const dem::RigidBodies& a = serial.dem()->bodies();
  const dem::RigidBodies& b = distributed.dem()->bodies();
  if (a.size() != b.size()) return 1e9;
  double differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 4; ++c)
      differ += !same_bits(a.orientation[i].coeffs()[c], b.orientation[i].coeffs()[c]);
    differ += !same_vec(a.position[i], b.position[i]) + !same_vec(a.velocity[i], b.velocity[i]) +
              !same_vec(a.angular_velocity[i], b.angular_velocity[i]) +
              !same_vec(a.external_force[i], b.external_force[i]) +
              !same_vec(a.external_torque[i], b.external_torque[i]);
  }
  return differ;
}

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
          if (serial.solid_map() && (*serial.solid_map())[g] != (*distributed.solid_map())[n])
            ++m.solid;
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
  m.body_values = body_mismatches(serial, distributed);
  return m;
}

// Runs `steps` steps of the scene both ways, comparing after every `every` steps; returns the
// mismatches summed over the ranks (and checks that the solute is all there, once).
// The test scene with `overrides`, and without the numerics keys in `drop`.
Scene test_scene(const std::vector<std::string>& overrides, const std::vector<std::string>& drop,
                 const std::string& file = kScene) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = parse_json_text(text.str(), file);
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
  FluidBodyTotals serial_fluid_bodies, fluid_bodies;  // with bodies in the fluid
  coupling::SoluteBodyStats serial_solute_bodies, solute_bodies;
};

RunResult expect_equal_runs(const std::vector<std::string>& overrides, long long steps, int every,
                            const std::array<int, 3>& expect_blocks = {0, 0, 0},
                            const std::vector<std::string>& drop = {},
                            const std::string& file = kScene) {
  Communicator& world = world_communicator();
  const Scene scene = test_scene(overrides, drop, file);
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
    double v[11] = {m.populations,         m.velocities,     m.solutes,    m.missing,
                    m.solutes_here,        m.nodes_compared, m.elsewhere,  m.concentration,
                    m.concentration_nodes, m.solid,          m.body_values};
    world.sum(v, 11);
    EXPECT_EQ(v[9], 0) << "solid map differs, step " << s + 1;
    EXPECT_EQ(v[10], 0) << "bodies differ, step " << s + 1;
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
  RunResult r{serial.ledger(), distributed.distribution_stats(), {}, {}, {}, {}};
  if (serial.fluid_bodies()) {
    r.serial_fluid_bodies = serial.fluid_body_totals();
    r.fluid_bodies = distributed.fluid_body_totals();  // a collective
  }
  if (serial.solute_body_stats()) {
    r.serial_solute_bodies = *serial.solute_body_stats();
    r.solute_bodies = summed_solute_body_stats(*distributed.solute_body_stats(), world);
  }
  return r;
}

// Whether body b's bounding sphere (outer radius of its shape) crosses a face between two
// blocks of the layout, or the periodic seam of an axis.
bool crosses_a_block_face(const Simulation& sim, const BlockLayout& l, std::size_t b) {
  const Vec3 centre = sim.dem()->bodies().position[b];
  const double r = sim.scene()
                       .bodies.shapes[static_cast<std::size_t>(sim.dem()->bodies().shape[b])]
                       .equivalent_radius;
  const double dx = sim.scene().domain.dx;
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k <= l.blocks[a]; ++k) {
      const bool seam = sim.scene().domain.faces[2 * a] == FaceBoundary::kPeriodic;
      if ((k == 0 || k == l.blocks[a]) && !seam) continue;  // a wall, not a face between blocks
      const double face = sim.scene().domain.min[a] + dx * block_start(k, l.cells[a], l.blocks[a]);
      if (std::abs(centre[a] - face) < r) return true;
    }
  return false;
}

// The couplings' counts over the ranks are one rank's, and so is the fluid mass (an exact sum);
// the covered and refilled masses are double sums over the ranks, equal to rounding.
void expect_same_coupling_totals(const RunResult& r) {
  const FluidBodyTotals& a = r.serial_fluid_bodies;
  const FluidBodyTotals& b = r.fluid_bodies;
  EXPECT_EQ(a.links, b.links);
  EXPECT_EQ(a.solid_nodes, b.solid_nodes);
  EXPECT_EQ(a.covered, b.covered);
  EXPECT_EQ(a.uncovered, b.uncovered);
  EXPECT_EQ(a.refill_bounce, b.refill_bounce);
  EXPECT_EQ(a.refill_equilibrium, b.refill_equilibrium);
  EXPECT_GT(b.covered, 0u);  // the bodies moved through the lattice
  EXPECT_EQ(a.fluid_mass_start, b.fluid_mass_start);
  EXPECT_EQ(a.fluid_mass_end, b.fluid_mass_end);
  EXPECT_NEAR(a.mass_exchanged, b.mass_exchanged, 1e-12 * a.fluid_mass_start);
  const coupling::SoluteBodyStats& s = r.serial_solute_bodies;
  const coupling::SoluteBodyStats& t = r.solute_bodies;
  EXPECT_EQ(s.inside_inside, t.inside_inside);
  EXPECT_EQ(s.outside_inside, t.outside_inside);
  EXPECT_EQ(s.removed_at_start, t.removed_at_start);
  EXPECT_EQ(s.bisection_iterations, t.bisection_iterations);
  EXPECT_GT(t.outside_inside, 0u);  // the solute met the bodies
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

// Bodies in the fluid, with solute (tests/mpi/coupled.json): the sphere starts on the block
// faces (x on 2 ranks, x and z on 4), shape A across the periodic seam of y. Three halo layers
// exchanged before every step; the force on a body is summed exactly over the ranks' links.
TEST(Distributed, CoupledBodiesAcrossBlockFacesEqualOneRank) {
  const int n = world_communicator().size();
  const Scene scene = test_scene({}, {}, kCoupledScene);
  const Distribution d = make_distribution(scene, world_communicator());
  EXPECT_EQ(d.layout.layers, kCoupledHaloLayers);
  EXPECT_TRUE(d.exchange_every_step());
  const Simulation probe(scene);
  EXPECT_TRUE(crosses_a_block_face(probe, d.layout, 0)) << "the test's premise";
  const RunResult r = expect_equal_runs(
      {}, 120, 20, n == 2 ? std::array<int, 3>{2, 1, 1} : std::array<int, 3>{2, 1, 2}, {},
      kCoupledScene);
  expect_same_coupling_totals(r);
  EXPECT_GT(r.distributed.migrated, 0.0);
}

// The periodic axis y split (16 nodes: in two, the coupled halo needs 6 per block; z too on 4
// ranks): shape A's image across the seam on the other rank.
TEST(Distributed, CoupledSplitAlongPeriodicYEqualsOneRank) {
  const int n = world_communicator().size();
  const std::array<int, 3> blocks = {1, 2, n / 2};
  const RunResult r = expect_equal_runs({"numerics.blocks=[1, 2, " + std::to_string(n / 2) + "]"},
                                        100, 25, blocks, {}, kCoupledScene);
  expect_same_coupling_totals(r);
}

// Single precision with the Smagorinsky term, split along x (rows of another length: the
// kernels must round alike in their vector and remainder loops), and the paper's velocity-
// interpolated bounce-back (it reads the moments of the second fluid node, in the halo).
TEST(Distributed, CoupledFloatSmagorinskyAndIbbEqualOneRank) {
  const int n = world_communicator().size();
  const RunResult r = expect_equal_runs(
      {"numerics.precision=\"float\"", "numerics.smagorinsky=0.1", "numerics.bounce_back=\"ibb\"",
       "numerics.blocks=[" + std::to_string(n) + ", 1, 1]"},
      100, 25, {n, 1, 1}, {}, kCoupledScene);
  expect_same_coupling_totals(r);
}

}  // namespace
}  // namespace rwmi::scene
