#include "solver/common/parallel.hpp"

namespace rwmi {

namespace {
// Read once at start-up, before any set_thread_count call can change it.
const int kDefaultThreads = omp_get_max_threads();
}  // namespace

void set_thread_count(int threads) {
  omp_set_num_threads(threads > 0 ? threads : kDefaultThreads);
}

int thread_count() {
  return omp_get_max_threads();
}

ScopedThreadCount::ScopedThreadCount(int threads) : previous_(omp_get_max_threads()) {
  set_thread_count(threads);
}

ScopedThreadCount::~ScopedThreadCount() {
  omp_set_num_threads(previous_);
}

}  // namespace rwmi
