// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ParallelFor.h
/// std::thread based loops, and the one process-wide thread count of the VTK-free cores.
/// Not vtkSMPTools: the cores include no VTK header, and in Debian's ParaView 5.11 only
/// vtkSMPTools' default backend is Sequential (STDThread is compiled in, chosen at run
/// time with VTK_SMP_BACKEND_IN_USE), so its loops would run on one thread unless every
/// user set that variable. std::thread gives the results and the control the cores need
/// whatever the backend: the split is ours (contiguous chunks, at most one per thread,
/// chunk c always [begin + length c / chunks, begin + length (c + 1) / chunks), with a
/// minimum chunk size), so per-chunk scratch can be sized with parallelChunkCount and
/// merged in chunk order. Callers must make results independent of the split: every
/// routine in the core is bit-identical for any thread count.
#include <algorithm>
#include <cstdint>
#include <exception>
#include <thread>
#include <vector>

namespace infofusion
{

/// Threads used by the core. Defaults to INFOFUSION_NUM_THREADS if set, else the
/// hardware concurrency.
int threadCount();
/// 0 restores the default.
void setThreadCount(int count);

/// Calls body(begin, end, chunkIndex) on contiguous chunks of [begin, end), one chunk
/// per thread, and rethrows the first exception a chunk raised.
template <typename Body>
void parallelFor(int64_t begin, int64_t end, Body&& body, int64_t minChunk = 4096)
{
  const int64_t length = end - begin;
  if (length <= 0)
  {
    return;
  }
  const int64_t maxChunks = std::max<int64_t>(1, length / std::max<int64_t>(1, minChunk));
  const int chunks = static_cast<int>(std::min<int64_t>(threadCount(), maxChunks));
  if (chunks <= 1)
  {
    body(begin, end, 0);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(chunks);
  workers.reserve(chunks - 1);
  auto run = [&](int c) {
    const int64_t b = begin + length * c / chunks;
    const int64_t e = begin + length * (c + 1) / chunks;
    try
    {
      body(b, e, c);
    }
    catch (...)
    {
      errors[c] = std::current_exception();
    }
  };
  for (int c = 1; c < chunks; ++c)
  {
    workers.emplace_back(run, c);
  }
  run(0);
  for (auto& w : workers)
  {
    w.join();
  }
  for (auto& e : errors)
  {
    if (e)
    {
      std::rethrow_exception(e);
    }
  }
}

/// The number of chunks parallelFor would use for this range (for per-chunk scratch).
inline int parallelChunkCount(int64_t length, int64_t minChunk = 4096)
{
  if (length <= 0)
  {
    return 1;
  }
  const int64_t maxChunks = std::max<int64_t>(1, length / std::max<int64_t>(1, minChunk));
  return static_cast<int>(std::min<int64_t>(threadCount(), maxChunks));
}

} // namespace infofusion
