// SPDX-License-Identifier: BSD-3-Clause
#include "HigherOrderMeasures.h"

#include "BlockHistogramTables.h"
#include "ParallelFor.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace
{
using detail::Box;
using detail::TripleTerms;

/// No valid key has bits above the 36th.
constexpr uint64_t kNoKey = ~uint64_t(0);

/// What one block (a, b, c) at voxels (s, s+e, s+2e) gives the voxels it touches:
/// erEnd to s+2e (read as (a, b, c)), erStart to s (read as (c, b, a)), ee to s+e.
/// w = 1 for a block that fits, 0 (with zero terms) otherwise, so that summing a missing
/// block adds exactly +0.0 and changes nothing.
struct BlockTerms
{
  double erEnd;
  double erStart;
  double ee;
  double w;
};

constexpr BlockTerms kNoBlock{ 0.0, 0.0, 0.0, 0.0 };

/// Looks the blocks of a row up, one find per run of equal keys, with the slots
/// prefetched kDistance blocks ahead.
class TermLookup
{
public:
  explicit TermLookup(const BlockHistogram::Tables& tables)
    : tables_(tables)
  {
  }

  /// Blocks p0[i], p1[i], p2[i] for i < n into out[i].
  void row(const uint16_t* p0, const uint16_t* p1, const uint16_t* p2, int64_t n, BlockTerms* out)
  {
    keys_.resize(static_cast<size_t>(n));
    uint64_t* keys = keys_.data();
    for (int64_t i = 0; i < n; ++i)
    {
      const uint32_t a = p0[i], b = p1[i], c = p2[i];
      keys[i] = detail::anyInvalid(a, b, c) ? kNoKey : detail::canonicalKey(a, b, c);
    }
    for (int64_t i = 0; i < std::min(n, kDistance); ++i)
    {
      prefetch(keys, i);
    }
    for (int64_t i = 0; i < n; ++i)
    {
      if (i + kDistance < n)
      {
        prefetch(keys, i + kDistance);
      }
      const uint64_t key = keys[i];
      if (key == kNoKey)
      {
        out[i] = kNoBlock;
        continue;
      }
      if (key != last_)
      {
        entry_ = tables_.find(key);
        if (!entry_)
        {
          throw std::invalid_argument(
            "computeHigherOrderMaps: the model has a block that the histogram never counted "
            "(was it built from another model?)");
        }
        last_ = key;
      }
      const uint32_t a = p0[i], c = p2[i];
      out[i].erEnd = a <= c ? entry_->erLo : entry_->erHi;
      out[i].erStart = c <= a ? entry_->erLo : entry_->erHi;
      out[i].ee = entry_->ee;
      out[i].w = 1.0;
    }
  }

private:
  void prefetch(const uint64_t* keys, int64_t i) const
  {
    const uint64_t key = keys[i];
    if (key != kNoKey && (i == 0 || key != keys[i - 1]))
    {
      tables_.prefetch(detail::mixHash(key));
    }
  }

  static constexpr int64_t kDistance = 16;
  const BlockHistogram::Tables& tables_;
  std::vector<uint64_t> keys_;
  uint64_t last_ = kNoKey;
  const TripleTerms* entry_ = nullptr;
};

float finish(double sum, double blocks)
{
  return blocks > 0.0 ? static_cast<float>((0.0 - sum) / blocks)
                      : std::numeric_limits<float>::quiet_NaN();
}

/// The maps over one box. Every block is looked up once: the x blocks of the current row,
/// a ring of 3 rows of y blocks (starting at y-2, y-1, y) and a ring of 3 planes of z
/// blocks (starting at z-2, z-1, z) cover everything a voxel needs. A box recomputes the
/// 2 rows / planes before its start.
void mapBox(const BlockHistogram::Tables& tables,
  const uint16_t* bins,
  const GridShape& shape,
  const Box& box,
  float* erMap,
  float* eeMap)
{
  const int64_t nx = shape.nx, ny = shape.ny, nz = shape.nz;
  const int64_t plane = nx * ny;
  const int64_t rows = box.y1 - box.y0;
  TermLookup lookX(tables), lookY(tables), lookZ(tables);

  // xRow[i]: the x block starting at i - 2.
  std::vector<BlockTerms> xRow(nx + 2, kNoBlock);
  std::vector<BlockTerms> yRing(3 * nx);
  detail::BigBuffer<BlockTerms> zRing(3 * nx * rows, false);
  const std::vector<BlockTerms> none(nx, kNoBlock);

  auto zStart = [&](int64_t s) -> const BlockTerms*
  { return (s >= 0 && s + 2 < nz) ? zRing.data() + (s % 3) * nx * rows : nullptr; };
  auto fillZ = [&](int64_t s)
  {
    if (s < 0 || s + 2 >= nz)
    {
      return;
    }
    BlockTerms* out = zRing.data() + (s % 3) * nx * rows;
    for (int64_t y = box.y0; y < box.y1; ++y)
    {
      const uint16_t* p = bins + shape.index(0, y, s);
      lookZ.row(p, p + plane, p + 2 * plane, nx, out + (y - box.y0) * nx);
    }
  };
  auto yStart = [&](int64_t s) -> const BlockTerms*
  { return (s >= 0 && s + 2 < ny) ? yRing.data() + (s % 3) * nx : none.data(); };
  auto fillY = [&](int64_t s, int64_t z)
  {
    if (s < 0 || s + 2 >= ny)
    {
      return;
    }
    const uint16_t* p = bins + shape.index(0, s, z);
    lookY.row(p, p + nx, p + 2 * nx, nx, yRing.data() + (s % 3) * nx);
  };

  fillZ(box.z0 - 2);
  fillZ(box.z0 - 1);
  for (int64_t z = box.z0; z < box.z1; ++z)
  {
    fillZ(z);
    const BlockTerms* zPlanes[3] = { zStart(z - 2), zStart(z - 1), zStart(z) };
    fillY(box.y0 - 2, z);
    fillY(box.y0 - 1, z);
    for (int64_t y = box.y0; y < box.y1; ++y)
    {
      fillY(y, z);
      const int64_t voxel0 = shape.index(0, y, z);
      const uint16_t* row = bins + voxel0;
      if (nx >= 3)
      {
        lookX.row(row, row + 1, row + 2, nx - 2, xRow.data() + 2);
      }
      const BlockTerms* ye = yStart(y - 2);
      const BlockTerms* yc = yStart(y - 1);
      const BlockTerms* ys = yStart(y);
      const int64_t offset = (y - box.y0) * nx;
      const BlockTerms* ze = zPlanes[0] ? zPlanes[0] + offset : none.data();
      const BlockTerms* zc = zPlanes[1] ? zPlanes[1] + offset : none.data();
      const BlockTerms* zs = zPlanes[2] ? zPlanes[2] + offset : none.data();
      const BlockTerms* xb = xRow.data();
      for (int64_t x = 0; x < nx; ++x)
      {
        // Fixed order: x end, x start, y end, y start, z end, z start; EE: x, y, z.
        if (erMap)
        {
          const double sum =
            ((((xb[x].erEnd + xb[x + 2].erStart) + ye[x].erEnd) + ys[x].erStart) + ze[x].erEnd) +
            zs[x].erStart;
          const double k = xb[x].w + xb[x + 2].w + ye[x].w + ys[x].w + ze[x].w + zs[x].w;
          erMap[voxel0 + x] = finish(sum, k);
        }
        if (eeMap)
        {
          const double sum = (xb[x + 1].ee + yc[x].ee) + zc[x].ee;
          const double k = xb[x + 1].w + yc[x].w + zc[x].w;
          eeMap[voxel0 + x] = finish(sum, k);
        }
      }
    }
  }
}

void checkMatch(const QuantizedModel& model,
  const GridShape& shape,
  const BlockHistogram& histogram)
{
  if (static_cast<int64_t>(model.bins.size()) != shape.voxelCount())
  {
    throw std::invalid_argument("computeHigherOrderMaps: the model has " +
      std::to_string(model.bins.size()) + " voxels but the grid " + std::to_string(shape.nx) + "x" +
      std::to_string(shape.ny) + "x" + std::to_string(shape.nz) + " has " +
      std::to_string(shape.voxelCount()));
  }
  if (histogram.binCount() == 0)
  {
    throw std::invalid_argument("computeHigherOrderMaps: the histogram has not been built");
  }
  const BlockHistogram::Tables& t = histogram.tables();
  if (t.shape.nx != shape.nx || t.shape.ny != shape.ny || t.shape.nz != shape.nz ||
    t.bins != model.binCount)
  {
    throw std::invalid_argument(
      "computeHigherOrderMaps: the histogram was built for another grid or bin count");
  }
}

HigherOrderGlobals globalsOf(const BlockHistogram::Tables& t)
{
  HigherOrderGlobals g;
  g.entropyRate = t.entropyRate;
  g.erasureEntropy = t.erasureEntropy;
  g.blocks = t.total / 2;
  return g;
}

} // namespace

void computeHigherOrderMaps(const QuantizedModel& model,
  const GridShape& shape,
  const BlockHistogram& histogram,
  float* entropyRateMap,
  float* erasureEntropyMap,
  HigherOrderGlobals* globals)
{
  checkMatch(model, shape, histogram);
  const BlockHistogram::Tables& tables = histogram.tables();
  if (entropyRateMap || erasureEntropyMap)
  {
    const std::vector<Box> boxes = detail::splitBoxes(shape, threadCount());
    parallelFor(
      0,
      static_cast<int64_t>(boxes.size()),
      [&](int64_t b, int64_t e, int)
      {
        for (int64_t c = b; c < e; ++c)
        {
          mapBox(tables, model.bins.data(), shape, boxes[c], entropyRateMap, erasureEntropyMap);
        }
      },
      1);
  }
  if (globals)
  {
    *globals = globalsOf(tables);
  }
}

HigherOrderGlobals computeHigherOrderGlobals(const BlockHistogram& histogram)
{
  if (histogram.binCount() == 0)
  {
    return HigherOrderGlobals{};
  }
  return globalsOf(histogram.tables());
}

} // namespace infofusion
