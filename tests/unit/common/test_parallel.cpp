#include <gtest/gtest.h>

#include <vector>

#include "solver/common/parallel.hpp"

namespace rwmi {
namespace {

TEST(Parallel, ForEachChunkCoversEveryIndexOnce) {
  for (int threads : {1, 2, 3}) {
    set_thread_count(threads);
    for (index_t n : {0, 1, 63, 64, 65, 1000, 4097}) {
      std::vector<int> hits(n, 0);
      for_each_chunk(n, [&](index_t b, index_t e) {
        for (index_t i = b; i < e; ++i) hits[i]++;
      });
      for (index_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "n=" << n << " i=" << i;
    }
  }
}

TEST(Parallel, ParallelSumMatchesSerial) {
  set_thread_count(2);
  const index_t n = 100000;
  const long sum = parallel_sum<long>(n, [](index_t i) { return static_cast<long>(i); });
  EXPECT_EQ(sum, n * (n - 1) / 2);
}

// Regression: set_thread_count(0) was documented as "OpenMP default" but did nothing, so a
// benchmark or run that asked for 1 thread left the whole process on 1 thread.
TEST(Parallel, ZeroRestoresTheStartupDefault) {
  set_thread_count(0);
  const int startup = thread_count();
  set_thread_count(startup == 1 ? 3 : 1);
  ASSERT_NE(thread_count(), startup);
  set_thread_count(0);
  EXPECT_EQ(thread_count(), startup);
}

TEST(Parallel, ScopedThreadCountRestoresThePreviousCount) {
  set_thread_count(3);
  {
    ScopedThreadCount scoped(1);
    EXPECT_EQ(thread_count(), 1);
  }
  EXPECT_EQ(thread_count(), 3);
  set_thread_count(0);
}

}  // namespace
}  // namespace rwmi
