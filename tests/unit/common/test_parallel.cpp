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

}  // namespace
}  // namespace rwmi
