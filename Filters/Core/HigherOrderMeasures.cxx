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

using detail::kNoKey;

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

/// The terms a missing block gives (kNoBlock): every term +0.0.
const TermSlot kAbsentSlot{ 0, 0.0, 0.0, 0.0 };

/// Looks the blocks of a row up, one find per run of equal keys. When the tables are too
/// big for the cache, each run's slot is prefetched kDistance runs ahead.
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
    runs_.split(p0, p1, p2, n, true);
    const int64_t m = runs_.runs;
    if (slots_.size() < static_cast<size_t>(m))
    {
      slots_.resize(static_cast<size_t>(m));
      hashes_.resize(static_cast<size_t>(m));
    }
    if (prefetch_)
    {
      findRuns<true>(m);
    }
    else
    {
      findRuns<false>(m);
    }
    // Read as (a, b, c) the block ends at c: its ER term is erLo when a <= c (canonical
    // order), else erHi; from the other end it is the other one (the two are equal,
    // bit for bit, when a == c).
    const uint32_t* runOf = runs_.runOf.data();
    const TermSlot* const* slots = slots_.data();
    for (int64_t i = 0; i < n; ++i)
    {
      const TermSlot* e = slots[runOf[i]];
      const bool swap = p0[i] > p2[i];
      out[i].erEnd = swap ? e->erHi : e->erLo;
      out[i].erStart = swap ? e->erLo : e->erHi;
      out[i].ee = e->ee;
      out[i].w = e == &kAbsentSlot ? 0.0 : 1.0;
    }
  }

private:
  template <bool Prefetch>
  void findRuns(int64_t m)
  {
    const uint64_t* keys = runs_.runKey.data();
    uint64_t* hashes = hashes_.data();
    const TermSlot** slots = slots_.data();
    auto issue = [&](int64_t r)
    {
      const uint64_t key = keys[r];
      if (key != kNoKey)
      {
        hashes[r] = detail::mixHash(key);
        tables_.prefetch(hashes[r]);
      }
    };
    if (Prefetch)
    {
      for (int64_t r = 0; r < std::min(m, kDistance); ++r)
      {
        issue(r);
      }
    }
    for (int64_t r = 0; r < m; ++r)
    {
      if (Prefetch && r + kDistance < m)
      {
        issue(r + kDistance);
      }
      const uint64_t key = keys[r];
      if (key == kNoKey)
      {
        slots[r] = &kAbsentSlot;
        continue;
      }
      const TermSlot* entry = Prefetch ? tables_.find(key, hashes[r]) : tables_.find(key);
      if (!entry)
      {
        throw std::invalid_argument(
          "computeHigherOrderMaps: the model has a block that the histogram never counted "
          "(was it built from another model?)");
      }
      slots[r] = entry;
    }
  }

  static constexpr int64_t kDistance = 16;
  const BlockHistogram::Tables& tables_;
  bool prefetch_ = false;
  detail::RowRuns runs_;
  std::vector<uint64_t> hashes_;
  std::vector<const TermSlot*> slots_;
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

/// The maps over the planes [a0, a1) of the outer axis A (z when OuterIsZ, else y); the
/// inner axis B (the other of y and z) and x are full. The outer axis is the longer of y
/// and z, so the buffers below stay a few planes of the shorter cross-section.
///
/// Every block is looked up once. The x blocks of the current row and the A blocks starting
/// in the current plane give their terms at once; a ring of 3 rows of B blocks (starting at
/// b-2, b-1, b) covers the B axis; what an A block gives later planes waits in per-plane
/// buffers: its EE term for the next plane (2 planes kept) and its ER end term for the one
/// after (3 planes kept), NaN where no block fits. A box recomputes the 2 planes before
/// its start.
template <bool OuterIsZ>
void mapBox(const BlockHistogram::Tables& tables,
  const uint16_t* bins,
  const GridShape& shape,
  int64_t a0,
  int64_t a1,
  float* erMap,
  float* eeMap)
{
  const int64_t nx = shape.nx;
  const int64_t stepA = OuterIsZ ? nx * shape.ny : nx;
  const int64_t stepB = OuterIsZ ? nx : nx * shape.ny;
  const int64_t nA = OuterIsZ ? shape.nz : shape.ny;
  const int64_t nB = OuterIsZ ? shape.ny : shape.nz;
  const bool blocksAlongA = nA >= 3;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TermLookup lookX(tables), lookA(tables), lookB(tables);

  // xRow[i]: the x block starting at i - 2.
  std::vector<BlockTerms> xRow(nx + 2, kNoBlock);
  std::vector<BlockTerms> ringB(3 * nx), aRow(nx, kNoBlock);
  const std::vector<BlockTerms> none(nx, kNoBlock);
  const std::vector<double> noPending(nx, nan);
  const int64_t pendingPlane = blocksAlongA ? nx * nB : 0;
  detail::BigBuffer<double> pendingEE(2 * pendingPlane, false), pendingER(3 * pendingPlane, false);

  // The A blocks starting at plane s, row b (none where they do not fit).
  auto lookUpA = [&](int64_t s, int64_t b) -> const BlockTerms*
  {
    if (s < 0 || s + 2 >= nA)
    {
      return none.data();
    }
    const uint16_t* p = bins + s * stepA + b * stepB;
    lookA.row(p, p + stepA, p + 2 * stepA, nx, aRow.data());
    return aRow.data();
  };
  auto keepA = [&](int64_t s, int64_t b, const BlockTerms* blocks)
  {
    double* ee = pendingEE.data() + modulo(s, 2) * pendingPlane + b * nx;
    double* er = pendingER.data() + modulo(s, 3) * pendingPlane + b * nx;
    for (int64_t x = 0; x < nx; ++x)
    {
      const bool fits = blocks[x].w > 0.0;
      ee[x] = fits ? blocks[x].ee : nan;
      er[x] = fits ? blocks[x].erEnd : nan;
    }
  };
  auto ringStart = [&](int64_t s) -> const BlockTerms*
  { return (s >= 0 && s + 2 < nB) ? ringB.data() + (s % 3) * nx : none.data(); };
  auto fillRing = [&](int64_t s, int64_t a)
  {
    if (s >= 0 && s + 2 < nB)
    {
      const uint16_t* p = bins + a * stepA + s * stepB;
      lookB.row(p, p + stepB, p + 2 * stepB, nx, ringB.data() + (s % 3) * nx);
    }
  };

  if (blocksAlongA)
  {
    for (int64_t s = a0 - 2; s < a0; ++s)
    {
      for (int64_t b = 0; b < nB; ++b)
      {
        keepA(s, b, lookUpA(s, b));
      }
    }
  }
  for (int64_t a = a0; a < a1; ++a)
  {
    for (int64_t b = 0; b < nB; ++b)
    {
      fillRing(b, a);
      const int64_t voxel0 = a * stepA + b * stepB;
      const uint16_t* row = bins + voxel0;
      if (nx >= 3)
      {
        lookX.row(row, row + 1, row + 2, nx - 2, xRow.data() + 2);
      }
      const BlockTerms* xb = xRow.data();
      // Ring axis: blocks starting at b-2 (end), b-1 (centre), b (start).
      const BlockTerms* re = ringStart(b - 2);
      const BlockTerms* rc = ringStart(b - 1);
      const BlockTerms* rs = ringStart(b);
      // Pending axis: end and centre terms from earlier planes, start terms now.
      const double* pe = blocksAlongA ? pendingER.data() + modulo(a - 2, 3) * pendingPlane + b * nx
                                      : noPending.data();
      const double* pc = blocksAlongA ? pendingEE.data() + modulo(a - 1, 2) * pendingPlane + b * nx
                                      : noPending.data();
      const BlockTerms* ps = lookUpA(a, b);
      for (int64_t x = 0; x < nx; ++x)
      {
        const bool peFits = pe[x] == pe[x];
        const bool pcFits = pc[x] == pc[x];
        const double peTerm = peFits ? pe[x] : 0.0;
        const double pcTerm = pcFits ? pc[x] : 0.0;
        const double peW = peFits ? 1.0 : 0.0;
        const double pcW = pcFits ? 1.0 : 0.0;
        // Fixed order: x end, x start, y end, y start, z end, z start; EE: x, y, z.
        // A missing block adds +0.0, which changes no sum.
        if (erMap)
        {
          double sum, k;
          if (OuterIsZ)
          {
            sum = ((((xb[x].erEnd + xb[x + 2].erStart) + re[x].erEnd) + rs[x].erStart) + peTerm) +
              ps[x].erStart;
            k = xb[x].w + xb[x + 2].w + re[x].w + rs[x].w + peW + ps[x].w;
          }
          else
          {
            sum = ((((xb[x].erEnd + xb[x + 2].erStart) + peTerm) + ps[x].erStart) + re[x].erEnd) +
              rs[x].erStart;
            k = xb[x].w + xb[x + 2].w + peW + ps[x].w + re[x].w + rs[x].w;
          }
          erMap[voxel0 + x] = finish(sum, k);
        }
        if (eeMap)
        {
          double sum, k;
          if (OuterIsZ)
          {
            sum = (xb[x + 1].ee + rc[x].ee) + pcTerm;
            k = xb[x + 1].w + rc[x].w + pcW;
          }
          else
          {
            sum = (xb[x + 1].ee + pcTerm) + rc[x].ee;
            k = xb[x + 1].w + pcW + rc[x].w;
          }
          eeMap[voxel0 + x] = finish(sum, k);
        }
      }
      if (blocksAlongA)
      {
        keepA(a, b, ps);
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
    // splitBoxes cuts along the longer of y and z: that is the outer axis of every box.
    const std::vector<Box> boxes = detail::splitBoxes(shape, threadCount());
    const bool outerIsZ = shape.nz >= shape.ny;
    parallelFor(
      0,
      static_cast<int64_t>(boxes.size()),
      [&](int64_t b, int64_t e, int)
      {
        for (int64_t c = b; c < e; ++c)
        {
          const Box& box = boxes[c];
          if (outerIsZ)
          {
            mapBox<true>(
              tables, model.bins.data(), shape, box.z0, box.z1, entropyRateMap, erasureEntropyMap);
          }
          else
          {
            mapBox<false>(
              tables, model.bins.data(), shape, box.y0, box.y1, entropyRateMap, erasureEntropyMap);
          }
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
