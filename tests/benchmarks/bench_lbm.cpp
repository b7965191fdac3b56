// D3Q19 LBM throughput: MLUPS (million node updates per second) on a 128^3 periodic box
// and a 128^3 lid-driven cavity, float and double, fast (AA in-place) and reference
// (two-lattice) streaming, 1 and 2 threads; and (fast only) the periodic box with a solid
// sphere of diameter N/2 at its centre (6.5 % solid nodes, counted as updates too: the
// solid-node fix-up around the AA kernels plus the sphere's bounce-back links). Also the bytes
// moved per update by the scheme's traffic model and the bandwidth that implies at the measured
// rate; compare with memory/stream_triad from the same run for the fraction of the bandwidth limit.
// Every row also reports its roofline share: MLUPS over the cells/s of the 19-array in-place
// probe (bench_roofline.hpp) at the same size, precision and thread count, measured in the
// same process -- the LBM's real access pattern, not STREAM's.
//
// lbm_handoff: the LBM -> random-walk velocity hand-off (issue 10) next to the plain step, per
// step: "plain" (step only), "handoff" (step with the kernel writing the velocity + building
// the trilinear sampler, coupling::lbm_velocity_sampler) and "separate_pass" (the hand-off as
// it was: step, then velocity_si()'s pass over the populations + a double SI sampler); at
// 128^3 periodic (TRT, float and double) and at the paper's §4 lattice 120 x 120 x 180 with
// no-slip walls on all six faces, tau = 0.5006, regularized, double; ms per step, MLUPS and
// the ratio to the plain step of the same size.
// Size override for quick local runs: RWMI_BENCH_LBM_N (default 128).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/fluid_solute.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "tests/benchmarks/bench_roofline.hpp"

namespace {

using rwmi::lbm::BoundaryKind;
using rwmi::lbm::LbmConfig;
using rwmi::lbm::LbmSolver;

int grid_size() {
  const char* v = std::getenv("RWMI_BENCH_LBM_N");
  return v ? std::atoi(v) : 128;
}

LbmConfig config(bool cavity, rwmi::lbm::Precision precision, rwmi::lbm::Streaming streaming) {
  LbmConfig c;
  const int n = grid_size();
  c.cells = {n, n, n};
  c.units = rwmi::Units{1.0, 1.0, 1.0};
  c.viscosity = 0.02;
  c.collision = rwmi::lbm::Collision::kTrt;
  c.precision = precision;
  c.streaming = streaming;
  c.initial_velocity = cavity ? rwmi::Vec3::Zero() : rwmi::Vec3(0.02, 0.01, 0.0);
  if (cavity) {
    for (auto& f : c.faces) f.kind = BoundaryKind::kNoSlip;
    c.faces[5].kind = BoundaryKind::kMovingWall;
    c.faces[5].velocity = rwmi::Vec3(0.05, 0.0, 0.0);
  }
  return c;
}

// Solid flags of a sphere of diameter n/2 centred in the n^3 box.
std::vector<std::uint8_t> sphere(int n) {
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(n) * n * n, 0);
  const double c = 0.5 * n, r = 0.25 * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = i + 0.5 - c, y = j + 0.5 - c, z = k + 0.5 - c;
        solid[i + static_cast<std::size_t>(n) * (j + static_cast<std::size_t>(n) * k)] =
            x * x + y * y + z * z < r * r;
      }
  return solid;
}

int value_bytes(const LbmConfig& c) {
  return c.precision == rwmi::lbm::Precision::kFloat ? 4 : 8;
}

// Roofline probe of the same size, precision and thread count (measured before the solver
// allocates, so that the two never hold memory at once).
double roofline(const LbmConfig& c, int threads) {
  const rwmi::index_t cells = static_cast<rwmi::index_t>(c.cells[0]) * c.cells[1] * c.cells[2];
  return rwmi::bench::roofline_cells_per_second(value_bytes(c), threads, cells);
}

void lbm_step(benchmark::State& state, LbmConfig c, bool with_sphere, int threads) {
  const double probe = roofline(c, threads);
  rwmi::set_thread_count(threads);
  auto solver = LbmSolver::create(c);
  if (with_sphere) solver->set_solid(sphere(c.cells[0]));
  solver->run(2);  // first touch by the worker threads, both AA phases
  rwmi::Stopwatch clock;
  for (auto _ : state) solver->run(2);  // one AA even + odd pair per iteration
  const double seconds = clock.seconds();
  const double updates = 2.0 * static_cast<double>(solver->node_count()) * state.iterations();
  const double mlups = updates / seconds * 1e-6;
  state.counters["MLUPS [MLUPS]"] = mlups;
  state.counters["bytes_per_update [B]"] = solver->bytes_per_update();
  state.counters["bandwidth_used [GB/s]"] = mlups * solver->bytes_per_update() * 1e-3;
  state.counters["roofline_share [1]"] = mlups * 1e6 / probe;
  rwmi::set_thread_count(0);
}

// The paper's §4 lattice: 120 x 120 x 180 nodes, no-slip walls on all faces, tau = 0.5006,
// regularized collision, double.
LbmConfig paper4_config() {
  LbmConfig c;
  c.cells = {120, 120, 180};
  c.units = rwmi::Units{1.0, 1.0, 1.0};
  c.viscosity = (0.5006 - 0.5) / 3.0;
  c.collision = rwmi::lbm::Collision::kRegularized;
  c.precision = rwmi::lbm::Precision::kDouble;
  for (auto& f : c.faces) f.kind = BoundaryKind::kNoSlip;
  return c;
}

enum class Handoff { kPlain, kKernel, kSeparatePass };

rwmi::NodeGrid node_grid(const LbmConfig& c) {
  rwmi::NodeGrid g;
  g.dx = c.units.dx;
  g.n = c.cells;
  for (int a = 0; a < 3; ++a) g.periodic[a] = c.periodic(a);
  return g;
}

// One step and the hand-off of its velocity as the time loop does it.
void step_with(rwmi::lbm::LbmSolver& solver, const rwmi::NodeGrid& grid, Handoff h) {
  if (h == Handoff::kKernel) solver.request_velocity_field();
  solver.step();
  if (h == Handoff::kKernel) {
    rwmi::LatticeVelocityFieldF s = rwmi::coupling::lbm_velocity_sampler(solver, grid);
    benchmark::DoNotOptimize(s);
    solver.keep_velocity_field(false);  // (set by the sampler) the other kinds' steps write none
  } else if (h == Handoff::kSeparatePass) {
    const auto& u = solver.velocity_si();
    rwmi::LatticeVelocityField s{grid, u[0].data(), u[1].data(), u[2].data()};
    benchmark::DoNotOptimize(s);
  }
}

// Best and median of a set of timings.
struct Timings {
  std::vector<double> seconds;
  double best() const { return *std::min_element(seconds.begin(), seconds.end()); }
  double median() {
    std::sort(seconds.begin(), seconds.end());
    return seconds[seconds.size() / 2];
  }
};

// Every iteration times, back to back, one roofline-probe pass and two steps (an AA even and
// odd pair) of each kind, so that all of them see the same load of a shared machine; the rows
// report the best of the iterations (and the median ratio, for the spread).
void lbm_handoff(benchmark::State& state, LbmConfig c, int threads) {
  rwmi::set_thread_count(threads);
  const std::function<void()> probe_pass = rwmi::bench::make_roofline_pass(
      value_bytes(c), static_cast<rwmi::index_t>(c.cells[0]) * c.cells[1] * c.cells[2]);
  auto solver = LbmSolver::create(c);
  const rwmi::NodeGrid grid = node_grid(c);
  const Handoff kinds[3] = {Handoff::kPlain, Handoff::kKernel, Handoff::kSeparatePass};
  Timings probe, pair[3];
  for (Handoff h : kinds) step_with(*solver, grid, h);  // first touch
  probe_pass();
  for (auto _ : state) {
    rwmi::Stopwatch clock;
    probe_pass();
    probe.seconds.push_back(clock.seconds());
    for (int k = 0; k < 3; ++k) {
      rwmi::Stopwatch pair_clock;
      for (int s = 0; s < 2; ++s) step_with(*solver, grid, kinds[k]);
      pair[k].seconds.push_back(0.5 * pair_clock.seconds());
    }
  }
  const double nodes = static_cast<double>(solver->node_count());
  const double probe_rate = nodes / probe.best();
  const char* label[3] = {"plain", "handoff", "separate_pass"};
  for (int k = 0; k < 3; ++k) {
    const std::string l = label[k];
    state.counters[l + "_step [ms]"] = pair[k].best() * 1e3;
    state.counters[l + "_MLUPS [MLUPS]"] = nodes / pair[k].best() * 1e-6;
    state.counters[l + "_roofline_share [1]"] = nodes / pair[k].best() / probe_rate;
    if (k > 0) {
      state.counters[l + "_vs_plain [1]"] = pair[k].best() / pair[0].best();
      state.counters[l + "_vs_plain_median [1]"] = pair[k].median() / pair[0].median();
    }
  }
  state.counters["roofline19 [M cells/s]"] = probe_rate * 1e-6;
  state.counters["roofline19_bandwidth [GB/s]"] = probe_rate * 2.0 * 19 * value_bytes(c) * 1e-9;
  rwmi::set_thread_count(0);
}

void register_handoff() {
  using rwmi::lbm::Precision;
  using rwmi::lbm::Streaming;
  struct Case {
    std::string name;
    LbmConfig config;
  };
  std::vector<Case> cases;
  for (Precision p : {Precision::kFloat, Precision::kDouble})
    cases.push_back({std::string("periodic128_") + (p == Precision::kFloat ? "float" : "double"),
                     config(false, p, Streaming::kFast)});
  cases.push_back({"paper4_walls_regularized_double", paper4_config()});
  for (const Case& k : cases)
    for (int threads : {1, 2}) {
      const std::string name = "lbm_handoff/" + k.name + "/threads:" + std::to_string(threads);
      const LbmConfig c = k.config;
      benchmark::RegisterBenchmark(
          name.c_str(), [c, threads](benchmark::State& st) { lbm_handoff(st, c, threads); })
          ->Iterations(12)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
}

const bool registered = [] {
  using rwmi::lbm::Precision;
  using rwmi::lbm::Streaming;
  for (const char* scene : {"periodic", "cavity", "sphere"})
    for (Precision p : {Precision::kFloat, Precision::kDouble})
      for (Streaming s : {Streaming::kFast, Streaming::kReference})
        for (int threads : {1, 2}) {
          const bool cavity = std::string(scene) == "cavity",
                     with_sphere = std::string(scene) == "sphere";
          if (with_sphere && s == Streaming::kReference) continue;
          const std::string variant = std::string(scene) + "_" +
                                      (p == Precision::kFloat ? "float" : "double") + "_" +
                                      (s == Streaming::kFast ? "fast" : "reference");
          const std::string name = "lbm/" + variant + "/threads:" + std::to_string(threads);
          const LbmConfig c = config(cavity, p, s);
          benchmark::RegisterBenchmark(name.c_str(),
                                       [c, with_sphere, threads](benchmark::State& st) {
                                         lbm_step(st, c, with_sphere, threads);
                                       })
              ->MinTime(1.0)
              ->UseRealTime()
              ->Unit(benchmark::kMillisecond);
        }
  register_handoff();
  return true;
}();

}  // namespace
