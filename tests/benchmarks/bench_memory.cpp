// Memory bandwidth next to the solver benchmarks: a STREAM-triad-like kernel
// a[i] = b[i] + s c[i] over arrays far larger than the caches, 1 and 2 threads.
// Counted traffic: 3 doubles per element (STREAM's convention; write-allocate not counted).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"

namespace {

constexpr rwmi::index_t kElements = rwmi::index_t{1} << 24;  // 128 MiB per array

struct TriadArrays {
  std::vector<double> a, b, c;
  TriadArrays() : a(kElements), b(kElements), c(kElements) {
    rwmi::for_each_chunk(kElements, [this](rwmi::index_t begin, rwmi::index_t end) {
      for (rwmi::index_t i = begin; i < end; ++i) {
        a[i] = 0.0;
        b[i] = 1.0;
        c[i] = 2.0;
      }
    });
  }
};

TriadArrays& arrays() {
  static TriadArrays t;
  return t;
}

void triad(double* a, const double* b, const double* c, double s, rwmi::index_t begin,
           rwmi::index_t end) {
  for (rwmi::index_t i = begin; i < end; ++i) a[i] = b[i] + s * c[i];
}

void stream_triad(benchmark::State& state, int threads) {
  rwmi::set_thread_count(threads);
  TriadArrays& t = arrays();
  double* a = t.a.data();
  const double* b = t.b.data();
  const double* c = t.c.data();
  rwmi::Stopwatch clock;
  for (auto _ : state) {
    rwmi::for_each_chunk(kElements, [=](rwmi::index_t begin, rwmi::index_t end) {
      triad(a, b, c, 3.0, begin, end);
    });
    benchmark::DoNotOptimize(a);
    benchmark::ClobberMemory();
  }
  const double bytes = 3.0 * sizeof(double) * static_cast<double>(kElements);
  // Wall-clock rate over the timed loop (not CPU time: the work runs on several threads).
  state.counters["bandwidth [GB/s]"] = bytes * 1e-9 * state.iterations() / clock.seconds();
  rwmi::set_thread_count(0);
}

const bool registered = [] {
  for (int threads : {1, 2}) {
    const std::string name = "memory/stream_triad/threads:" + std::to_string(threads);
    benchmark::RegisterBenchmark(name.c_str(),
                                 [threads](benchmark::State& s) { stream_triad(s, threads); })
        ->Iterations(20)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
