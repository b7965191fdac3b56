// Solute-body interaction cost (issue 12, paper §4 case): 2e6 solute particles, 50 bodies of
// shape A (R = 5 dx) in a 120 x 120 x 180 periodic box (dx = 1). Rows: the walk alone (no
// bodies) and the walk + the interaction (cases I-IV) with moving bodies (each body translates
// by 0.05 dx and turns by 0.01 rad per step, back and forth), in two flows:
//   coupling/walk_*_2e6_A50        a constant flow (the cheapest walk: the interaction's share
//                                  is largest);
//   coupling/walk_*_2e6_A50_field  a 120 x 120 x 180 lattice velocity field in float, as the
//                                  LBM hands it to the walk in a coupled run, trilinear
//                                  sampling, particles re-sorted by cell every 16 steps (the
//                                  solver's default) -- the configuration.
// Counters: rate [Mparticle-steps/s] (of the walk + interaction in the walk_and_bodies rows),
// and ratio_to_walk_alone: its time over that of a walk-alone step of a second particle set
// timed in the same loop (interleaved). The target is a ratio <= 1.5 on the field.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "solver/rwm/velocity_samplers.hpp"
#include "solver/shape/shape_file.hpp"

namespace {

using namespace rwmi;

constexpr std::uint64_t kSolutes = 2000000;
constexpr int kBodies = 50;
const Vec3 kField(120.0, 120.0, 180.0);

SoluteDomain coupling_domain() {
  return make_box_domain(Vec3::Zero(), kField, FaceBoundary::kPeriodic);
}

// 50 bodies of shape A at random non-overlapping places (bounding spheres apart), two poses.
struct BodySet {
  std::vector<Metaball> shapes;
  coupling::BodyPoses a, b;
  BodySet() {
    shapes.push_back(
        read_shape_file(std::string(RWMI_SOURCE_DIR) + "/data/particles/A.json").shape);
    const double r = shapes[0].bounding_radius();
    std::vector<Vec3> centres;
    for (std::uint64_t k = 0; centres.size() < kBodies; ++k) {
      const auto w = philox_words(99, k, 0);
      const Vec3 u(unit_closed_open(w[0]), unit_closed_open(w[1]), unit_closed_open(w[2]));
      const Vec3 c = Vec3::Constant(r + 1) + u.cwiseProduct(kField - Vec3::Constant(2 * r + 2));
      bool free = true;
      for (const Vec3& o : centres) free = free && (o - c).norm() > 2 * r + 0.5;
      if (free) centres.push_back(c);
    }
    for (std::size_t i = 0; i < centres.size(); ++i) {
      Pose p;
      p.position = centres[i];
      p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Vec3(1, 1, 0).normalized()));
      a.pose.push_back(p);
      p.position += Vec3(0.05, 0.0, 0.0);
      p.orientation =
          (p.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Vec3::UnitZ()))).normalized();
      b.pose.push_back(p);
      a.shape.push_back(0);
      b.shape.push_back(0);
    }
  }
};

// FNV-1a over the bits of the final positions, modulo a 6-digit prime (the table prints 6
// digits): equal numbers mean bit-identical results of two builds (up to a 1e-6 chance).
double position_checksum(const SoluteParticles& p) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::vector<double>* v : {&p.x, &p.y, &p.z})
    for (const double d : *v) {
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
  return static_cast<double>(h % 999983);
}

// A smooth periodic field on the box's nodes, |u| ~ 0.02 (lattice units, u dt << dx), float.
struct Field {
  NodeGrid grid;
  std::vector<float> ux, uy, uz;
  Field() : grid(node_grid_for(coupling_domain(), 1.0)) {
    const std::size_t n = grid.node_count();
    ux.resize(n), uy.resize(n), uz.resize(n);
    const double kx = 2.0 * M_PI / kField.x(), kz = 2.0 * M_PI / kField.z();
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          const std::size_t m = grid.linear_index(i, j, k);
          ux[m] = static_cast<float>(0.01 * std::sin(kx * j) * std::cos(kz * k));
          uy[m] = static_cast<float>(0.01 * std::sin(kz * k) * std::cos(kx * i));
          uz[m] = static_cast<float>(0.02 + 0.01 * std::sin(kx * i) * std::cos(kx * j));
        }
  }
};

VelocitySampler make_flow(bool lattice_field) {
  if (!lattice_field) return ConstantFlow{Vec3(0.0, 0.0, 0.02)};
  static const Field f;
  return LatticeVelocityFieldF{f.grid, f.ux.data(), f.uy.data(), f.uz.data()};
}

const BodySet& bodies() {
  static const BodySet set;
  return set;
}

void coupled_walk(benchmark::State& state, bool with_bodies, bool lattice_field, int threads) {
  set_thread_count(threads);
  SoluteParticles p;
  const SoluteDomain domain = coupling_domain();
  add_uniform_box(p, domain.lo, domain.hi, kSolutes, 0, 2024);
  // sigma = sqrt(2 D dt) = 0.14 dx; on the field re-sorted every 16 steps as in a run.
  const RandomWalkParams walk{0.01, 1.0, 7, lattice_field ? 16 : 0};
  const VelocitySampler flow = make_flow(lattice_field);
  if (lattice_field) sort_by_cell(p, node_grid_for(domain, 1.0));  // steady state: sorted
  coupling::SoluteBodyParams params;
  params.diffusion = walk.diffusion;
  params.dt = walk.dt;
  params.seed = walk.seed;
  const coupling::SoluteBodyInteraction interaction(bodies().shapes, domain, params);
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  if (with_bodies) {
    interaction.remove_inside(p, bodies().a, ledger);
    p.track_previous(true);
  }
  // With bodies, each iteration also times a step of the walk alone on a second particle set
  // (interleaved, so that the ratio holds while the machine's load drifts).
  SoluteParticles alone;
  SoluteLedger alone_ledger;
  if (with_bodies) {
    add_uniform_box(alone, domain.lo, domain.hi, kSolutes, 0, 2024);
    if (lattice_field) sort_by_cell(alone, node_grid_for(domain, 1.0));
    alone_ledger.record_injected(alone.size());
  }
  std::uint64_t step = 1;
  coupling::SoluteBodyStats stats;
  double seconds = 0.0, alone_seconds = 0.0;
  for (auto _ : state) {
    Stopwatch clock;
    if (with_bodies) {
      random_walk_step(alone, flow, domain, walk, step, alone_ledger);
      alone_seconds += clock.seconds();
      clock.restart();
    }
    random_walk_step(p, flow, domain, walk, step, ledger);
    if (with_bodies) {
      const bool forward = step % 2 == 1;
      stats.add(interaction.apply(p, forward ? bodies().a : bodies().b,
                                  forward ? bodies().b : bodies().a, step, ledger));
    }
    seconds += clock.seconds();
    ++step;
    benchmark::ClobberMemory();
  }
  if (with_bodies) state.counters["ratio_to_walk_alone [1]"] = seconds / alone_seconds;
  if (!ledger.balanced()) state.SkipWithError("solute ledger not balanced");
  const double rate = static_cast<double>(p.size()) * state.iterations() / seconds;
  state.counters["rate [Mparticle-steps/s]"] = rate * 1e-6;
  state.counters["positions checksum"] = position_checksum(p);
  if (with_bodies) {
    const double per_step = 1.0 / state.iterations();
    state.counters["type IV per step"] = stats.outside_inside * per_step;
    state.counters["type II per step"] = stats.inside_inside * per_step;
    state.counters["bisections mean"] = stats.mean_bisections();
  }
  set_thread_count(0);
}

const bool registered = [] {
  for (const bool lattice_field : {false, true})
    for (const bool with_bodies : {false, true})
      for (int threads : {1, 2}) {
        const std::string name =
            std::string("coupling/") + (with_bodies ? "walk_and_bodies" : "walk_alone") +
            "_2e6_A50" + (lattice_field ? "_field" : "") + "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(
            name.c_str(),
            [=](benchmark::State& s) { coupled_walk(s, with_bodies, lattice_field, threads); })
            ->Iterations(16)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
  return true;
}();

}  // namespace
