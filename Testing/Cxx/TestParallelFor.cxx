// SPDX-License-Identifier: BSD-3-Clause
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>

using namespace infofusion;

TEST(ParallelFor, CoversTheRangeOnceForAnyThreadCount)
{
  for (int threads : { 1, 2, 3, 7 })
  {
    setThreadCount(threads);
    std::vector<int> hits(100000, 0);
    parallelFor(0, static_cast<int64_t>(hits.size()), [&](int64_t b, int64_t e, int) {
      for (int64_t i = b; i < e; ++i)
      {
        ++hits[i];
      }
    }, 1000);
    EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), 0), 100000) << threads;
    EXPECT_EQ(*std::min_element(hits.begin(), hits.end()), 1) << threads;
  }
  setThreadCount(0);
}

TEST(ParallelFor, RethrowsAnExceptionFromAChunk)
{
  setThreadCount(2);
  EXPECT_THROW(parallelFor(0, 100000, [](int64_t b, int64_t, int) {
    if (b > 0)
    {
      throw std::runtime_error("chunk failed");
    }
  }, 1000), std::runtime_error);
  setThreadCount(0);
}
