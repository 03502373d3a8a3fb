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
using detail::TermSlot;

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

/// Looks the blocks of a row up, one find per run of equal keys. When the tables are too
/// big for the cache, each new key's slot and terms are prefetched kDistance blocks ahead.
class TermLookup
{
public:
  explicit TermLookup(const BlockHistogram::Tables& tables)
    : tables_(tables)
  {
    uint64_t bytes = 0;
    for (size_t p = 0; p < tables.parts.size(); ++p)
    {
      bytes += tables.parts[p].memoryBytes();
    }
    prefetch_ = bytes > (uint64_t(2) << 20);
  }

  /// Blocks p0[i], p1[i], p2[i] for i < n into out[i].
  void row(const uint16_t* p0, const uint16_t* p1, const uint16_t* p2, int64_t n, BlockTerms* out)
  {
    keys_.resize(static_cast<size_t>(n));
    hashes_.resize(static_cast<size_t>(n));
    uint64_t* keys = keys_.data();
    uint64_t* hashes = hashes_.data();
    for (int64_t i = 0; i < n; ++i)
    {
      const uint32_t a = p0[i], b = p1[i], c = p2[i];
      keys[i] = detail::anyInvalid(a, b, c) ? kNoKey : detail::canonicalKey(a, b, c);
    }
    // The hash of every key that starts a run (the only ones that may need a find).
    uint64_t previous = kNoKey;
    for (int64_t i = 0; i < n; ++i)
    {
      const uint64_t key = keys[i];
      if (key != previous && key != kNoKey)
      {
        hashes[i] = detail::mixHash(key);
      }
      previous = key;
    }
    if (prefetch_)
    {
      for (int64_t i = 0; i < std::min(n, kDistance); ++i)
      {
        prefetchAt(i);
      }
    }
    for (int64_t i = 0; i < n; ++i)
    {
      if (prefetch_ && i + kDistance < n)
      {
        prefetchAt(i + kDistance);
      }
      const uint64_t key = keys[i];
      if (key == kNoKey)
      {
        out[i] = kNoBlock;
        continue;
      }
      if (key != last_)
      {
        // key != last_ implies key != keys[i - 1], so hashes[i] is set.
        entry_ = tables_.find(key, hashes[i]);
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
  INFOFUSION_PREFETCH_INLINE void prefetchAt(int64_t i) const
  {
    const uint64_t key = keys_[i];
    if (key != kNoKey && (i == 0 || key != keys_[i - 1]))
    {
      tables_.prefetch(hashes_[i]);
    }
  }

  static constexpr int64_t kDistance = 16;
  const BlockHistogram::Tables& tables_;
  bool prefetch_ = false;
  std::vector<uint64_t> keys_, hashes_;
  uint64_t last_ = kNoKey;
  const TermSlot* entry_ = nullptr;
};

float finish(double sum, double blocks)
{
  return blocks > 0.0 ? static_cast<float>((0.0 - sum) / blocks)
                      : std::numeric_limits<float>::quiet_NaN();
}

int64_t modulo(int64_t a, int64_t m)
{
  return ((a % m) + m) % m;
}

/// The maps over one box. Every block is looked up once. The x blocks of the current row,
/// a ring of 3 rows of y blocks (starting at y-2, y-1, y) and the z blocks starting in the
/// current plane give their terms at once; what a z block gives later planes waits in
/// per-plane buffers: its EE term for the next plane (2 planes kept) and its ER end term
/// for the one after (3 planes kept), NaN where no block fits. A box recomputes the 2 rows
/// and planes before its start.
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
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TermLookup lookX(tables), lookY(tables), lookZ(tables);

  // xRow[i]: the x block starting at i - 2.
  std::vector<BlockTerms> xRow(nx + 2, kNoBlock);
  std::vector<BlockTerms> yRing(3 * nx), zRow(nx, kNoBlock);
  const std::vector<BlockTerms> none(nx, kNoBlock);
  detail::BigBuffer<double> pendingEE(2 * nx * rows, false), pendingER(3 * nx * rows, false);

  // The z blocks starting at plane s, row y, into zRow (none where they do not fit).
  auto lookUpZ = [&](int64_t s, int64_t y) -> const BlockTerms*
  {
    if (s < 0 || s + 2 >= nz)
    {
      return none.data();
    }
    const uint16_t* p = bins + shape.index(0, y, s);
    lookZ.row(p, p + plane, p + 2 * plane, nx, zRow.data());
    return zRow.data();
  };
  auto keepZ = [&](int64_t s, int64_t y, const BlockTerms* blocks)
  {
    double* ee = pendingEE.data() + modulo(s, 2) * nx * rows + (y - box.y0) * nx;
    double* er = pendingER.data() + modulo(s, 3) * nx * rows + (y - box.y0) * nx;
    for (int64_t x = 0; x < nx; ++x)
    {
      const bool fits = blocks[x].w > 0.0;
      ee[x] = fits ? blocks[x].ee : nan;
      er[x] = fits ? blocks[x].erEnd : nan;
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

  for (int64_t s = box.z0 - 2; s < box.z0; ++s)
  {
    for (int64_t y = box.y0; y < box.y1; ++y)
    {
      keepZ(s, y, lookUpZ(s, y));
    }
  }
  for (int64_t z = box.z0; z < box.z1; ++z)
  {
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
      const BlockTerms* xb = xRow.data();
      const BlockTerms* ye = yStart(y - 2);
      const BlockTerms* yc = yStart(y - 1);
      const BlockTerms* ys = yStart(y);
      const int64_t offset = (y - box.y0) * nx;
      const double* ze = pendingER.data() + modulo(z - 2, 3) * nx * rows + offset;
      const double* zc = pendingEE.data() + modulo(z - 1, 2) * nx * rows + offset;
      const BlockTerms* zs = lookUpZ(z, y);
      for (int64_t x = 0; x < nx; ++x)
      {
        // Fixed order: x end, x start, y end, y start, z end, z start; EE: x, y, z.
        // A missing block adds +0.0, which changes no sum.
        if (erMap)
        {
          const bool zeFits = ze[x] == ze[x];
          const double sum = ((((xb[x].erEnd + xb[x + 2].erStart) + ye[x].erEnd) + ys[x].erStart) +
                               (zeFits ? ze[x] : 0.0)) +
            zs[x].erStart;
          const double k =
            xb[x].w + xb[x + 2].w + ye[x].w + ys[x].w + (zeFits ? 1.0 : 0.0) + zs[x].w;
          erMap[voxel0 + x] = finish(sum, k);
        }
        if (eeMap)
        {
          const bool zcFits = zc[x] == zc[x];
          const double sum = (xb[x + 1].ee + yc[x].ee) + (zcFits ? zc[x] : 0.0);
          const double k = xb[x + 1].w + yc[x].w + (zcFits ? 1.0 : 0.0);
          eeMap[voxel0 + x] = finish(sum, k);
        }
      }
      keepZ(z, y, zs);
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
