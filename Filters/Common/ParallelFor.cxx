// SPDX-License-Identifier: BSD-3-Clause
#include "ParallelFor.h"

#include <atomic>
#include <cstdlib>

namespace infofusion
{
namespace
{
std::atomic<int> requestedThreads{ 0 };

int defaultThreads()
{
  if (const char* env = std::getenv("INFOFUSION_NUM_THREADS"))
  {
    const int n = std::atoi(env);
    if (n > 0)
    {
      return n;
    }
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}
} // namespace

int threadCount()
{
  const int n = requestedThreads.load();
  return n > 0 ? n : defaultThreads();
}

void setThreadCount(int count)
{
  requestedThreads.store(count > 0 ? count : 0);
}

} // namespace infofusion
