// SPDX-License-Identifier: BSD-3-Clause
#include "JointHistogram.h"

#include "ParallelFor.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace
{

constexpr int64_t kHistogramChunk = 1 << 16;
/// Per-chunk tables are used while all of them together stay below this many cells;
/// beyond, each thread counts a band of rows straight into the output.
constexpr size_t kMaxScratchCells = size_t(1) << 21;

/// Counts voxels [begin, end) into `ways` interleaved tables of `stride` cells each
/// (stride = cells + 1; the last cell swallows voxels not valid in both models).
/// Interleaving breaks the store-to-load chain on runs of equal pairs (background).
template <typename Counter, int Ways>
void countInterleaved(const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t begin,
  int64_t end,
  int binsBCount,
  size_t cells,
  Counter* tables,
  size_t stride)
{
  int64_t i = begin;
  for (; i + Ways <= end; i += Ways)
  {
    for (int w = 0; w < Ways; ++w)
    {
      const uint16_t a = binsA[i + w];
      const uint16_t b = binsB[i + w];
      const bool valid = (a != kInvalidBin) & (b != kInvalidBin);
      const size_t key = valid ? static_cast<size_t>(a) * binsBCount + b : cells;
      ++tables[w * stride + key];
    }
  }
  for (; i < end; ++i)
  {
    const uint16_t a = binsA[i];
    const uint16_t b = binsB[i];
    const bool valid = (a != kInvalidBin) & (b != kInvalidBin);
    const size_t key = valid ? static_cast<size_t>(a) * binsBCount + b : cells;
    ++tables[key];
  }
}

template <typename Counter>
void histogramWithScratch(const QuantizedModel& a, const QuantizedModel& b, JointHistogram& out)
{
  const int64_t count = static_cast<int64_t>(a.bins.size());
  const size_t cells = out.counts.size();
  const size_t stride = cells + 1;
  // Two interleaved tables while they fit comfortably in a core's L2.
  const int ways = cells <= (size_t(1) << 16) ? 2 : 1;
  const int chunks = parallelChunkCount(count, kHistogramChunk);
  std::vector<Counter> scratch(static_cast<size_t>(chunks) * ways * stride, 0);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c)
    {
      Counter* tables = scratch.data() + static_cast<size_t>(c) * ways * stride;
      if (ways == 2)
      {
        countInterleaved<Counter, 2>(
          a.bins.data(), b.bins.data(), begin, end, b.binCount, cells, tables, stride);
      }
      else
      {
        countInterleaved<Counter, 1>(
          a.bins.data(), b.bins.data(), begin, end, b.binCount, cells, tables, stride);
      }
    },
    kHistogramChunk);
  const int layers = chunks * ways;
  parallelFor(
    0,
    static_cast<int64_t>(cells),
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t k = begin; k < end; ++k)
      {
        uint64_t sum = 0;
        for (int l = 0; l < layers; ++l)
        {
          sum += scratch[static_cast<size_t>(l) * stride + k];
        }
        out.counts[k] = sum;
      }
    },
    1 << 14);
}

/// Large tables: thread t owns rows [r0, r1) of the output and scans every voxel.
void histogramByRows(const QuantizedModel& a, const QuantizedModel& b, JointHistogram& out)
{
  const int64_t count = static_cast<int64_t>(a.bins.size());
  const int binsB = b.binCount;
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsBData = b.bins.data();
  uint64_t* counts = out.counts.data();
  parallelFor(
    0,
    a.binCount,
    [&](int64_t r0, int64_t r1, int)
    {
      for (int64_t i = 0; i < count; ++i)
      {
        const uint16_t ai = binsA[i];
        const uint16_t bi = binsBData[i];
        if (ai >= r0 && ai < r1 && bi != kInvalidBin)
        {
          ++counts[static_cast<size_t>(ai) * binsB + bi];
        }
      }
    },
    1);
}

} // namespace

void computeJointHistogram(const QuantizedModel& a, const QuantizedModel& b, JointHistogram& out)
{
  if (a.bins.size() != b.bins.size())
  {
    throw std::invalid_argument("InfoFusion: the joint histogram needs two models with the same "
                                "number of voxels (" +
      std::to_string(a.bins.size()) + " and " + std::to_string(b.bins.size()) + ").");
  }
  checkBinCount(a.binCount);
  checkBinCount(b.binCount);
  const size_t cells = static_cast<size_t>(a.binCount) * static_cast<size_t>(b.binCount);
  out.binsA = a.binCount;
  out.binsB = b.binCount;
  out.counts.assign(cells, 0); // keeps the storage when the size is unchanged
  out.total = 0;
  const int64_t count = static_cast<int64_t>(a.bins.size());
  if (count == 0)
  {
    return;
  }
  const int chunks = parallelChunkCount(count, kHistogramChunk);
  if (static_cast<size_t>(chunks) * (cells + 1) > kMaxScratchCells)
  {
    histogramByRows(a, b, out);
  }
  else if (count / chunks < (int64_t(1) << 32) - 1)
  {
    histogramWithScratch<uint32_t>(a, b, out);
  }
  else
  {
    histogramWithScratch<uint64_t>(a, b, out);
  }
  uint64_t total = 0;
  for (uint64_t n : out.counts)
  {
    total += n;
  }
  out.total = total;
}

} // namespace infofusion
