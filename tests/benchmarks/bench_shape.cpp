// Metaball kernels: f and ∇f of a 40-point metaball (vectorised SoA loop vs the scalar
// reference), a segment–surface crossing (Algorithm 1 bisection and safeguarded Newton), and
// the surface mesher (solver/shape/surface_mesh.hpp, once per shape in a run).
#include <benchmark/benchmark.h>
#include <vtkPolyData.h>

#include <random>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/shape/metaball.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace {

using rwmi::Metaball;
using rwmi::Vec3;

Metaball forty_points() {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.05, 0.2);
  std::vector<Vec3> c;
  std::vector<double> k;
  for (int i = 0; i < 40; ++i) c.emplace_back(u(gen), u(gen), u(gen)), k.push_back(w(gen));
  return Metaball(c, k);
}

std::vector<Vec3> query_points(const Metaball& m, int n) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i)
    q.push_back(m.bounding_centre() + m.bounding_radius() * Vec3(u(gen), u(gen), u(gen)));
  return q;
}

template <int Kind>
void eval_benchmark(benchmark::State& state) {
  rwmi::set_thread_count(1);
  const Metaball m = forty_points();
  const std::vector<Vec3> q = query_points(m, 1024);
  std::size_t evals = 0;
  for (auto _ : state) {
    double sum = 0.0;
    for (const Vec3& x : q) {
      if (Kind == 0) sum += m.value_gradient(x).gradient.x();
      if (Kind == 1) sum += m.value_reference(x) + m.gradient_reference(x).x();
      if (Kind == 2) sum += m.value(x);
    }
    benchmark::DoNotOptimize(sum);
    evals += q.size();
  }
  // kIsRate | kInvert of (count × 1e-9) gives seconds / (count × 1e-9) = ns per item.
  state.counters["ns_per_eval [ns]"] = benchmark::Counter(
      static_cast<double>(evals) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <bool Newton>
void crossing_benchmark(benchmark::State& state) {
  rwmi::set_thread_count(1);
  const Metaball m = forty_points();
  // Segments from outside the bounding sphere to the heaviest control point.
  std::mt19937 gen(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::pair<Vec3, Vec3>> segments;
  while (segments.size() < 256) {
    const Vec3 d = Vec3(n(gen), n(gen), n(gen)).normalized();
    const rwmi::SurfaceCrossing c = m.first_crossing(
        m.bounding_centre() + 1.01 * m.bounding_radius() * d, m.centre(0), 64, 1e-12);
    if (!c.found) continue;
    // A solute-sized step across the surface (|Δx| ~ 1% of the bounding radius).
    const double h = 0.01 * m.bounding_radius();
    segments.emplace_back(c.point + 0.6 * h * d, c.point - 0.4 * h * d);
  }
  std::size_t count = 0;
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& s : segments) {
      const rwmi::SurfaceCrossing c = Newton ? m.crossing_newton(s.first, s.second, 1e-3)
                                             : m.crossing_bisection(s.first, s.second, 1e-3);
      sum += c.t;
    }
    benchmark::DoNotOptimize(sum);
    count += segments.size();
  }
  state.counters["ns_per_crossing [ns]"] = benchmark::Counter(
      static_cast<double>(count) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One surface mesh of the 40-point shape: sampling f on the grid, flying edges, projection of
// every vertex onto f = 1, analytic normals.
template <int Threads>
void mesh_benchmark(benchmark::State& state) {
  rwmi::set_thread_count(Threads);
  const Metaball m = forty_points();
  const rwmi::SurfaceMeshOptions options{64, true};
  long triangles = 0;
  for (auto _ : state) {
    const auto mesh = rwmi::metaball_surface_mesh(m, options);
    triangles = mesh->GetNumberOfPolys();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["ms_per_mesh [ms]"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["triangles"] = static_cast<double>(triangles);
}

BENCHMARK(eval_benchmark<0>)->Name("shape_eval/value_gradient_40pt/threads:1");
BENCHMARK(eval_benchmark<1>)->Name("shape_eval/value_gradient_40pt_reference/threads:1");
BENCHMARK(eval_benchmark<2>)->Name("shape_eval/value_40pt/threads:1");
BENCHMARK(crossing_benchmark<false>)->Name("shape_crossing/bisection_40pt/threads:1");
BENCHMARK(crossing_benchmark<true>)->Name("shape_crossing/newton_40pt/threads:1");
BENCHMARK(mesh_benchmark<1>)->Name("shape_mesh/surface_mesh_40pt_64cells/threads:1");
BENCHMARK(mesh_benchmark<2>)->Name("shape_mesh/surface_mesh_40pt_64cells/threads:2");

}  // namespace
