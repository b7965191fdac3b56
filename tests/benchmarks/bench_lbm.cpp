// D3Q19 LBM throughput: MLUPS (million node updates per second) on a 128^3 periodic box
// and a 128^3 lid-driven cavity, float and double, fast (AA in-place) and reference
// (two-lattice) streaming, 1 and 2 threads; and (fast only) the periodic box with a solid
// sphere of diameter N/2 at its centre (6.5 % solid nodes, counted as updates too: the
// solid-node fix-up around the AA kernels plus the sphere's bounce-back links). Also the bytes
// moved per update by the scheme's traffic model and the bandwidth that implies at the measured
// rate; compare with memory/stream_triad from the same run for the fraction of the bandwidth limit.
// Size override for quick local runs: RWMI_BENCH_LBM_N (default 128).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/lbm/lbm_solver.hpp"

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

void lbm_step(benchmark::State& state, LbmConfig c, bool with_sphere, int threads) {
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
  rwmi::set_thread_count(0);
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
  return true;
}();

}  // namespace
