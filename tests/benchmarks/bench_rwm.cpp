// Random-walk step throughput (paper Eq. 2): (a) zero flow, (b) constant flow, (c) trilinear
// sampling of a 128^3 lattice velocity field (double and float storage), for 1e6 and 1e7
// particles, 1 and 2 threads. Counters: rate [Mparticle-steps/s]; traffic [GB/s] = rate times
// the streamed bytes per particle-step (read x, y, z, id = 32 B, write x, y, z = 24 B; the
// field reads of (c) mostly hit the cache after sorting and are not counted); the runner adds
// bandwidth_fraction against memory/stream_triad at the same thread count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace {

using namespace rwmi;

constexpr int kCells = 128;
constexpr double kDx = 1e-3;                    // m, as the paper's §3.1
constexpr double kStreamedBytes = 32.0 + 24.0;  // per particle-step

SoluteDomain bench_domain() {
  return make_box_domain(Vec3::Zero(), Vec3::Constant(kCells * kDx), FaceBoundary::kPeriodic);
}

// One particle set per size, created once (uniform in the periodic box, so it stays uniform).
SoluteParticles& particles(std::uint64_t n) {
  static std::map<std::uint64_t, std::unique_ptr<SoluteParticles>> sets;
  auto& p = sets[n];
  if (!p) {
    p = std::make_unique<SoluteParticles>();
    const SoluteDomain d = bench_domain();
    add_uniform_box(*p, d.lo, d.hi, n, 0, 2024);
  }
  return *p;
}

// A smooth periodic 128^3 field, |u| ~ 0.1 m/s (u dt ~ 2e-5 m << dx).
struct Field {
  NodeGrid grid;
  std::vector<double> ux, uy, uz;
  std::vector<float> fx, fy, fz;
  Field() : grid(node_grid_for(bench_domain(), kDx)) {
    const std::size_t n = grid.node_count();
    ux.resize(n), uy.resize(n), uz.resize(n), fx.resize(n), fy.resize(n), fz.resize(n);
    const double k = 2.0 * M_PI / kCells;
    for (int kk = 0; kk < kCells; ++kk)
      for (int j = 0; j < kCells; ++j)
        for (int i = 0; i < kCells; ++i) {
          const std::size_t m = grid.linear_index(i, j, kk);
          ux[m] = 0.1 * std::sin(k * j) * std::cos(k * kk);
          uy[m] = 0.1 * std::sin(k * kk) * std::cos(k * i);
          uz[m] = 0.1 * std::sin(k * i) * std::cos(k * j);
          fx[m] = static_cast<float>(ux[m]);
          fy[m] = static_cast<float>(uy[m]);
          fz[m] = static_cast<float>(uz[m]);
        }
  }
};

const Field& field() {
  static const Field f;
  return f;
}

VelocitySampler make_sampler(const std::string& kind) {
  if (kind == "zero_flow") return ZeroFlow{};
  if (kind == "constant_flow") return ConstantFlow{Vec3(1.0, 0.0, 0.0)};
  const Field& f = field();
  if (kind == "trilinear128")
    return LatticeVelocityField{f.grid, f.ux.data(), f.uy.data(), f.uz.data()};
  return LatticeVelocityFieldF{f.grid, f.fx.data(), f.fy.data(), f.fz.data()};
}

void walk(benchmark::State& state, const std::string& kind, std::uint64_t n, int threads) {
  set_thread_count(threads);
  SoluteParticles& p = particles(n);
  const VelocitySampler sampler = make_sampler(kind);
  const SoluteDomain domain = bench_domain();
  const RandomWalkParams params{1e-3, 2e-4, 7, 16};  // paper §3.1: D = 1e-3 m^2/s, dt = 2e-4 s
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  if (is_lattice_sampler(sampler)) sort_by_cell(p, field().grid);  // steady state: sorted
  static std::uint64_t step = 1;  // the sort at step % 16 == 0 falls inside the timed loop
  Stopwatch clock;
  for (auto _ : state) {
    random_walk_step(p, sampler, domain, params, step++, ledger);
    benchmark::ClobberMemory();
  }
  const double seconds = clock.seconds();
  if (!ledger.balanced()) state.SkipWithError("solute ledger not balanced");
  const double rate = static_cast<double>(n) * state.iterations() / seconds;
  state.counters["rate [Mparticle-steps/s]"] = rate * 1e-6;
  state.counters["traffic [GB/s]"] = rate * kStreamedBytes * 1e-9;
  state.counters["streamed [B/particle-step]"] = kStreamedBytes;
  set_thread_count(0);
}

const bool registered = [] {
  for (const std::string kind : {"zero_flow", "constant_flow", "trilinear128", "trilinear128_f32"})
    for (const std::uint64_t n : {std::uint64_t{1000000}, std::uint64_t{10000000}})
      for (int threads : {1, 2}) {
        const std::string name = "rwm/" + kind + (n == 1000000 ? "_1e6" : "_1e7") +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(name.c_str(),
                                     [=](benchmark::State& s) { walk(s, kind, n, threads); })
            ->Iterations(n == 1000000 ? 32 : 16)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
  return true;
}();

}  // namespace
