// DEM step throughput (paper §2.2): 1 000 and 10 000 sphero-metaball bodies of 4 control
// points in a dense periodic simple-cubic packing (about 6 touching neighbours each, random
// orientations), 1 and 2 threads. One benchmark iteration = one DEM step (broad phase, narrow
// phase with warm starts, contact law, integration). Counters: steps_per_s [steps/s],
// contacts_per_s [contacts/s] (touching pairs resolved per second), and the mean contacts per
// body [1] as a check of the packing. Target (issue 5): >= 20 steps/s at 10 000 bodies on 2
// cores.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/dem/dem_system.hpp"

namespace {

using namespace rwmi;
using namespace rwmi::dem;

// A tetrahedral 4-point core (points 0.25 from the centre, inner radius 0.25 each) dilated by
// R_s = 0.15: an irregular body of radius ~0.55 (units of metres here, scale-free).
ContactShape four_point_shape() {
  ContactShape s;
  const double a = 0.25 / std::sqrt(3.0);
  s.points = {Vec3(a, a, a), Vec3(a, -a, -a), Vec3(-a, a, -a), Vec3(-a, -a, a)};
  s.weights.assign(4, 0.25 * 0.25);
  s.dilation = 0.15;
  const double r = 0.55;
  s.volume = 4.0 / 3.0 * M_PI * r * r * r;
  s.inertia_per_density = Vec3::Constant(0.4 * s.volume * r * r);
  finish_contact_shape(s);
  return s;
}

std::unique_ptr<DemSystem> packing(int n) {
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double spacing = 1.08;
  DemConfig c;
  c.domain.lo = Vec3::Zero();
  c.domain.hi = Vec3::Constant(side * spacing);
  c.domain.periodic = {true, true, true};
  c.materials[0].density = 1000.0;
  c.materials[0].normal_stiffness = 1e5;
  c.materials[0].restitution = 0.5;
  c.materials[0].friction = 0.5;
  auto dem = std::make_unique<DemSystem>(c, std::vector<ContactShape>{four_point_shape()});
  std::mt19937 rng(42);
  std::normal_distribution<double> g;
  for (int k = 0; k < n; ++k) {
    const Vec3 x((k % side + 0.5) * spacing, (k / side % side + 0.5) * spacing,
                 (k / (side * side) + 0.5) * spacing);
    dem->add_body(0, 0, x, Quat(g(rng), g(rng), g(rng), g(rng)).normalized());
  }
  dem->config().dt = 0.2 * dem->critical_time_step();
  dem->advance(3);  // warm starts and histories in place
  return dem;
}

void dem_steps(benchmark::State& state, int n, int threads) {
  set_thread_count(threads);
  static std::map<int, std::unique_ptr<DemSystem>> systems;
  auto& dem = systems[n];
  if (!dem) dem = packing(n);
  double contacts = 0.0;
  Stopwatch clock;
  for (auto _ : state) {
    dem->step();
    contacts += static_cast<double>(dem->stats().contacts);
  }
  const double seconds = clock.seconds();
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_s [steps/s]"] = steps / seconds;
  state.counters["contacts_per_s [contacts/s]"] = contacts / seconds;
  state.counters["contacts_per_body [1]"] = 2.0 * contacts / (steps * n);
  set_thread_count(0);
}

const bool registered = [] {
  for (const int n : {1000, 10000})
    for (int threads : {1, 2}) {
      const std::string name = std::string("dem/dense_4point_") + (n == 1000 ? "1e3" : "1e4") +
                               "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [=](benchmark::State& s) { dem_steps(s, n, threads); })
          ->Iterations(n == 1000 ? 50 : 10)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  return true;
}();

}  // namespace
