// The paper's §4 case at full size, all couplings on (issue 14's performance target: <= 0.1 s
// per LBM step on 2 threads): pipelines/scenes/paper_4_oscillator.json with 50 bodies of shape
// A -- 120 x 120 x 180 nodes, tau = 0.5006, regularized + Smagorinsky, float, no-slip walls in
// z, 2e6 solute particles in the band, the walk every 2 lattice steps, 100 DEM sub-steps per
// step -- run through the solver's own time step (scene::Simulation, no output). Row
// oscillator/full_A/threads:N, per lattice step: ms_per_step and the stage split (fluid,
// hydrodynamic force, dem, moving boundary, solute; the walk's cost is averaged over its
// two lattice steps), and the roofline share of the fluid stage (bench_roofline.hpp).
#include <benchmark/benchmark.h>

#include <string>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/benchmarks/bench_roofline.hpp"

namespace {

using namespace rwmi;

constexpr int kStepsPerIteration = 4;  // a whole number of walk steps (solute_every = 2)

scene::Scene oscillator_scene() {
  const std::string dir = std::string(RWMI_SOURCE_DIR) + "/pipelines/scenes/";
  return scene::load_scene_file(
      dir + "paper_4_oscillator.json",
      {"particles.shapes.0.file=" + std::string(RWMI_SOURCE_DIR) + "/data/particles/A.json"});
}

void oscillator_full(benchmark::State& state, int threads) {
  set_thread_count(threads);
  const scene::Scene scene = oscillator_scene();
  const double probe = bench::roofline_cells_per_second(4, threads, scene.domain.node_count());
  scene::Simulation sim(scene);
  for (int s = 0; s < 20; ++s) sim.advance();  // the flow and the links set in
  const scene::StageTable before = sim.stages();
  Stopwatch clock;
  for (auto _ : state)
    for (int s = 0; s < kStepsPerIteration; ++s) sim.advance();
  const double steps = static_cast<double>(kStepsPerIteration * state.iterations());
  const double per_step = clock.seconds() / steps;
  const scene::StageTable& after = sim.stages();
  auto stage_ms = [&](const char* name) {
    return (after.seconds(name) - before.seconds(name)) / steps * 1e3;
  };
  state.counters["ms_per_step [ms]"] = per_step * 1e3;
  state.counters["fluid_ms [ms]"] = stage_ms("fluid");
  state.counters["hydrodynamic_ms [ms]"] = stage_ms("hydrodynamic force");
  state.counters["dem_ms [ms]"] = stage_ms("dem");
  state.counters["moving_boundary_ms [ms]"] = stage_ms("moving boundary");
  state.counters["solute_ms [ms]"] = stage_ms("solute");
  state.counters["fluid_roofline_share [1]"] =
      static_cast<double>(scene.domain.node_count()) / (stage_ms("fluid") * 1e-3) / probe;
  set_thread_count(0);
}

const bool registered = [] {
  for (int threads : {1, 2})
    benchmark::RegisterBenchmark(("oscillator/full_A/threads:" + std::to_string(threads)).c_str(),
                                 [threads](benchmark::State& st) { oscillator_full(st, threads); })
        ->MinTime(4.0)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
