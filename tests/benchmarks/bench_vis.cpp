// Cost of one in-situ snapshot (render + PNG write) of a scene like the default one:
// isosurfaces of a 64^3 concentration field, 20000 solute points, one metaball particle,
// outline, scalar bar and time label at 800 x 600.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/shape/surface_mesh.hpp"
#include "vis/snapshot.hpp"

namespace {

using namespace rwmi;

void snapshot_frame(benchmark::State& state, int n, bool write_png, int threads) {
  set_thread_count(threads);
  const double box = 0.1;
  const vis::GridGeometry grid{{n, n, n}, Vec3::Zero(), box / n};
  RenderSettings settings;
  settings.solute_points = 20000;
  const std::string out = (std::filesystem::temp_directory_path() / "rwmi_bench_vis").string();
  vis::SnapshotRenderer renderer(settings, grid, out);
  renderer.add_body(renderer.add_shape(metaball_surface_mesh(
      Metaball({{-0.01, 0, 0}, {0.01, 0, 0.005}}, {1e-4, 8e-5}), {40, true})));

  std::vector<double> c(grid.node_count());
  std::vector<double> x(200000), y(x.size()), z(x.size());
  for (std::size_t p = 0; p < x.size(); ++p) {
    const auto r = counter_normals3(7u, p, 0u);
    x[p] = 0.05 + 0.01 * r[0], y[p] = 0.05 + 0.01 * r[1], z[p] = 0.05 + 0.01 * r[2];
  }
  long step = 0;
  for (auto _ : state) {
    state.PauseTiming();  // the field changes every frame, as in a run
    const double width2 = 2e-4 * (1.0 + 0.01 * double(step));
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 p = grid.lo + grid.dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
          c[i + std::size_t(n) * (j + std::size_t(n) * k)] =
              std::exp(-(p - Vec3(0.05, 0.05, 0.05)).squaredNorm() / width2);
        }
    state.ResumeTiming();
    vis::Frame frame;
    frame.step = step++;
    frame.time = 1e-3 * double(step);
    frame.concentration = c;
    frame.solute = {x.data(), y.data(), z.data(), x.size()};
    frame.body_poses = {{Vec3(0.05, 0.03, 0.05), Eigen::Quaterniond::Identity()}};
    if (write_png)
      renderer.write(frame);
    else
      benchmark::DoNotOptimize(renderer.render(frame));
  }
  state.counters["ms_per_frame [ms]"] = benchmark::Counter(
      1e-3 * double(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  std::filesystem::remove_all(out);
  set_thread_count(0);
}

void register_vis_benchmarks() {
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(
        ("render/snapshot_64cube_800x600_png/threads:" + std::to_string(threads)).c_str(),
        [=](benchmark::State& s) { snapshot_frame(s, 64, true, threads); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(10);
    benchmark::RegisterBenchmark(
        ("render/snapshot_128cube_800x600/threads:" + std::to_string(threads)).c_str(),
        [=](benchmark::State& s) { snapshot_frame(s, 128, false, threads); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(10);
  }
}

const bool registered = (register_vis_benchmarks(), true);

}  // namespace
