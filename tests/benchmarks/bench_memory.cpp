// Memory bandwidth next to the solver benchmarks: a STREAM-triad-like kernel
// a[i] = b[i] + s c[i] over arrays far larger than the caches, 1 and 2 threads.
// Counted traffic: 3 doubles per element (STREAM's convention; write-allocate not counted).
// And the LBM's roofline (bench_roofline.hpp): "memory/roofline19" reads 19 values per cell
// from 19 arrays and writes 19 back in place (float and double, 1 and 2 threads, on the
// paper's 120 x 120 x 180 lattice and on 128^3): M cells/s and GB/s at 2 x 19 values per cell.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/lbm/lattice_storage.hpp"
#include "tests/benchmarks/bench_roofline.hpp"

namespace rwmi::bench {
namespace {

constexpr int kArrays = 19;

// One pass over cells [begin, end): every cell loads its 19 values, mixes them (so that the
// 19 streams are one loop, as in the LBM kernel, not 19 separate ones) and stores 19 back.
template <class T>
void touch_cells(T* const (&p)[kArrays], index_t begin, index_t end) {
#pragma GCC ivdep
  for (index_t x = begin; x < end; ++x) {
    T h[kArrays], sum = 0;
#pragma GCC unroll 19
    for (int q = 0; q < kArrays; ++q) {
      h[q] = p[q][x];
      sum += h[q];
    }
    sum *= T(1e-3);
#pragma GCC unroll 19
    for (int q = 0; q < kArrays; ++q) p[q][x] = h[q] - sum;
  }
}

// The 19 arrays in the LBM's storage: one allocation of 19 padded blocks, first touched by
// the same row partition the passes use.
template <class T>
struct Roofline19 {
  index_t cells, stride;
  lbm::LineVector<T> a;
  explicit Roofline19(index_t n) : cells(n), stride(lbm::padded_stride<T>(n)) {
    a.resize(static_cast<std::size_t>(kArrays * stride));
    for_each_chunk(cells, [&](index_t b, index_t e) {
      for (int q = 0; q < kArrays; ++q)
        for (index_t x = b; x < e; ++x) a[q * stride + x] = T(0.01) * T(q + 1);
    });
  }
  void pass() {
    T* p[kArrays];
    for (int q = 0; q < kArrays; ++q) p[q] = a.data() + q * stride;
    for_each_chunk(cells, [&](index_t b, index_t e) { touch_cells(p, b, e); });
  }
};

template <class T>
double measure_roofline(int threads, index_t cells, double seconds) {
  set_thread_count(threads);
  Roofline19<T> r(cells);
  r.pass();
  Stopwatch clock;
  long passes = 0;
  do {
    r.pass();
    ++passes;
  } while (clock.seconds() < seconds);
  const double rate = static_cast<double>(cells) * passes / clock.seconds();
  set_thread_count(0);
  return rate;
}

}  // namespace

std::function<void()> make_roofline_pass(int value_bytes, index_t cells) {
  if (value_bytes == 4) {
    auto r = std::make_shared<Roofline19<float>>(cells);
    return [r] { r->pass(); };
  }
  auto r = std::make_shared<Roofline19<double>>(cells);
  return [r] { r->pass(); };
}

double roofline_cells_per_second(int value_bytes, int threads, index_t cells) {
  static std::mutex lock;
  static std::map<std::tuple<int, int, index_t>, double> cache;
  const std::lock_guard<std::mutex> hold(lock);
  const auto key = std::make_tuple(value_bytes, threads, cells);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const double rate = value_bytes == 4 ? measure_roofline<float>(threads, cells, 0.5)
                                         : measure_roofline<double>(threads, cells, 0.5);
    it = cache.emplace(key, rate).first;
  }
  return it->second;
}

}  // namespace rwmi::bench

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

void roofline19(benchmark::State& state, int value_bytes, int threads, rwmi::index_t cells) {
  double rate = 0;
  for (auto _ : state) rate = rwmi::bench::roofline_cells_per_second(value_bytes, threads, cells);
  state.counters["cells [M cells/s]"] = rate * 1e-6;
  state.counters["bandwidth_19_arrays [GB/s]"] = rate * 2.0 * 19 * value_bytes * 1e-9;
}

const bool registered = [] {
  for (const auto& [size, cells] :
       {std::pair<const char*, rwmi::index_t>{"128cubed", 128 * 128 * 128},
        {"paper4", 120 * 120 * 180}})
    for (int bytes : {4, 8})
      for (int threads : {1, 2}) {
        const std::string name = std::string("memory/roofline19_") +
                                 (bytes == 4 ? "float" : "double") + "_" + size +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(
            name.c_str(), [=](benchmark::State& s) { roofline19(s, bytes, threads, cells); })
            ->Iterations(1)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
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
