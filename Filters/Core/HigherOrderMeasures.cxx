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

/// The blocks one row of voxels reads its terms from: x blocks (xb[i] starts at i - 2),
/// the ring of inner-axis blocks starting at b-2 (end), b-1 (centre) and b (start), and
/// on the outer axis the end and centre terms kept from earlier planes (NaN where no
/// block fits) and the blocks starting now.
struct RowTerms
{
  const BlockTerms* xb;           // x axis
  const BlockTerms *re, *rc, *rs; // ring (inner axis): end, centre, start
  const double *pe, *pc;          // outer axis, kept: end, centre
  const BlockTerms* ps;           // outer axis: start
};

/// Voxel x's ER in a fixed order: x end, x start, y end, y start, z end, z start. A
/// missing block adds +0.0, which changes no sum.
template <bool OuterIsZ>
float entropyRateAt(const RowTerms& t, int64_t x)
{
  const bool peFits = t.pe[x] == t.pe[x];
  const double peTerm = peFits ? t.pe[x] : 0.0;
  const double peW = peFits ? 1.0 : 0.0;
  const BlockTerms* xb = t.xb;
  double sum, k;
  if constexpr (OuterIsZ)
  {
    sum = ((((xb[x].erEnd + xb[x + 2].erStart) + t.re[x].erEnd) + t.rs[x].erStart) + peTerm) +
      t.ps[x].erStart;
    k = xb[x].w + xb[x + 2].w + t.re[x].w + t.rs[x].w + peW + t.ps[x].w;
  }
  else
  {
    sum = ((((xb[x].erEnd + xb[x + 2].erStart) + peTerm) + t.ps[x].erStart) + t.re[x].erEnd) +
      t.rs[x].erStart;
    k = xb[x].w + xb[x + 2].w + peW + t.ps[x].w + t.re[x].w + t.rs[x].w;
  }
  return finish(sum, k);
}

/// Voxel x's EE in a fixed order: x, y, z.
template <bool OuterIsZ>
float erasureEntropyAt(const RowTerms& t, int64_t x)
{
  const bool pcFits = t.pc[x] == t.pc[x];
  const double pcTerm = pcFits ? t.pc[x] : 0.0;
  const double pcW = pcFits ? 1.0 : 0.0;
  double sum, k;
  if constexpr (OuterIsZ)
  {
    sum = (t.xb[x + 1].ee + t.rc[x].ee) + pcTerm;
    k = t.xb[x + 1].w + t.rc[x].w + pcW;
  }
  else
  {
    sum = (t.xb[x + 1].ee + pcTerm) + t.rc[x].ee;
    k = t.xb[x + 1].w + pcW + t.rc[x].w;
  }
  return finish(sum, k);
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
///
/// Only the rows' spans of valid voxels are worked (detail::RowSpans): a voxel outside its
/// row's span is invalid, so no block fits it (NaN), and a block with a voxel outside its
/// rows' spans does not fit. Each buffer row is written over the hull of the spans of the
/// rows that read it, so every value read is the one a whole-row pass would have left.
template <bool OuterIsZ>
class BoxMapper
{
public:
  BoxMapper(const BlockHistogram::Tables& tables,
    const uint16_t* bins,
    const GridShape& shape,
    const detail::RowSpans& spans)
    : bins_(bins)
    , spans_(spans)
    , nx_(shape.nx)
    , stepA_(OuterIsZ ? shape.nx * shape.ny : shape.nx)
    , stepB_(OuterIsZ ? shape.nx : shape.nx * shape.ny)
    , nA_(OuterIsZ ? shape.nz : shape.ny)
    , nB_(OuterIsZ ? shape.ny : shape.nz)
    , blocksAlongA_(nA_ >= 3)
    , lookX_(tables)
    , lookA_(tables)
    , lookB_(tables)
    , xRow_(nx_ + 2, kNoBlock)
    , ringB_(3 * nx_)
    , aRow_(nx_, kNoBlock)
    , none_(nx_, kNoBlock)
    , noPending_(nx_, kNaN)
    , pendingPlane_(blocksAlongA_ ? nx_ * nB_ : 0)
    , pendingEE_(2 * pendingPlane_, false)
    , pendingER_(3 * pendingPlane_, false)
  {
  }

  void map(int64_t a0, int64_t a1, float* erMap, float* eeMap)
  {
    if (blocksAlongA_)
    {
      keepPlanesBefore(a0);
    }
    for (int64_t a = a0; a < a1; ++a)
    {
      for (int64_t b = 0; b < nB_; ++b)
      {
        mapRow(a, b, erMap, eeMap);
      }
    }
  }

private:
  /// What the A blocks starting in the 2 planes before the box give its first planes.
  void keepPlanesBefore(int64_t a0)
  {
    for (int64_t s = a0 - 2; s < a0; ++s)
    {
      for (int64_t b = 0; b < nB_; ++b)
      {
        keepA(s, b, lookUpA(s, b));
      }
    }
  }

  void mapRow(int64_t a, int64_t b, float* erMap, float* eeMap)
  {
    const int64_t nx = nx_;
    fillRing(b, a);
    const int64_t voxel0 = a * stepA_ + b * stepB_;
    const detail::Span span = spanOf(a, b);
    fillX(bins_ + voxel0, span);
    RowTerms t;
    t.xb = xRow_.data();
    t.re = ringStart(b - 2);
    t.rc = ringStart(b - 1);
    t.rs = ringStart(b);
    t.pe = blocksAlongA_ ? pendingER_.data() + modulo(a - 2, 3) * pendingPlane_ + b * nx
                         : noPending_.data();
    t.pc = blocksAlongA_ ? pendingEE_.data() + modulo(a - 1, 2) * pendingPlane_ + b * nx
                         : noPending_.data();
    t.ps = lookUpA(a, b);
    constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
    for (float* map : { erMap, eeMap })
    {
      if (map)
      {
        std::fill(map + voxel0, map + voxel0 + span.begin, kNaNf);
        std::fill(map + voxel0 + span.end, map + voxel0 + nx, kNaNf);
      }
    }
    for (int64_t x = span.begin; x < span.end; ++x)
    {
      if (erMap)
      {
        erMap[voxel0 + x] = entropyRateAt<OuterIsZ>(t, x);
      }
      if (eeMap)
      {
        eeMap[voxel0 + x] = erasureEntropyAt<OuterIsZ>(t, x);
      }
    }
    if (blocksAlongA_)
    {
      keepA(a, b, t.ps);
    }
  }

  /// The valid span of row b of plane a (empty outside the grid).
  detail::Span spanOf(int64_t a, int64_t b) const
  {
    return OuterIsZ ? spans_.at(b, a) : spans_.at(a, b);
  }

  /// The blocks of `row` starting at x - 2 into xRow_[x], for the x its voxels in `span`
  /// read (xRow_[span.begin, span.end + 2)); those with a voxel outside the span do not fit.
  void fillX(const uint16_t* row, const detail::Span& span)
  {
    if (span.empty())
    {
      return;
    }
    BlockTerms* xb = xRow_.data();
    const int64_t blocks = span.end - 2 - span.begin; // starting in [begin, end - 2)
    if (blocks > 0)
    {
      const int64_t x0 = span.begin;
      lookX_.row(row + x0, row + x0 + 1, row + x0 + 2, blocks, xb + x0 + 2);
      xb[x0] = xb[x0 + 1] = kNoBlock;
      xb[span.end] = xb[span.end + 1] = kNoBlock;
    }
    else
    {
      std::fill(xb + span.begin, xb + span.end + 2, kNoBlock);
    }
  }

  /// The blocks (p[x], p[x + step], p[x + 2 step]) of three rows with spans s0, s1, s2 into
  /// out[x], over the hull of the spans (the voxels that may read them): looked up where
  /// the three spans overlap, kNoBlock elsewhere.
  void blocksOver(TermLookup& look,
    const uint16_t* p,
    int64_t step,
    const detail::Span& s0,
    const detail::Span& s1,
    const detail::Span& s2,
    BlockTerms* out)
  {
    const detail::Span h = detail::hull(s0, detail::hull(s1, s2));
    const detail::Span i = detail::intersect(s0, detail::intersect(s1, s2));
    if (i.empty())
    {
      std::fill(out + h.begin, out + h.end, kNoBlock);
      return;
    }
    std::fill(out + h.begin, out + i.begin, kNoBlock);
    look.row(
      p + i.begin, p + i.begin + step, p + i.begin + 2 * step, i.end - i.begin, out + i.begin);
    std::fill(out + i.end, out + h.end, kNoBlock);
  }

  /// The A blocks starting at plane s, row b (none where they do not fit), over the spans
  /// of rows s to s + 2 (the rows they give terms to).
  const BlockTerms* lookUpA(int64_t s, int64_t b)
  {
    if (s < 0 || s + 2 >= nA_)
    {
      return none_.data();
    }
    const uint16_t* p = bins_ + s * stepA_ + b * stepB_;
    blocksOver(lookA_, p, stepA_, spanOf(s, b), spanOf(s + 1, b), spanOf(s + 2, b), aRow_.data());
    return aRow_.data();
  }

  /// Keeps what the A blocks starting at plane s give later planes, over the spans of the
  /// rows that read it (b of planes s + 1 and s + 2).
  void keepA(int64_t s, int64_t b, const BlockTerms* blocks)
  {
    double* ee = pendingEE_.data() + modulo(s, 2) * pendingPlane_ + b * nx_;
    double* er = pendingER_.data() + modulo(s, 3) * pendingPlane_ + b * nx_;
    const detail::Span h = detail::hull(spanOf(s + 1, b), spanOf(s + 2, b));
    for (int64_t x = h.begin; x < h.end; ++x)
    {
      const bool fits = blocks[x].w > 0.0;
      ee[x] = fits ? blocks[x].ee : kNaN;
      er[x] = fits ? blocks[x].erEnd : kNaN;
    }
  }

  const BlockTerms* ringStart(int64_t s) const
  {
    return (s >= 0 && s + 2 < nB_) ? ringB_.data() + (s % 3) * nx_ : none_.data();
  }

  /// The B blocks starting at row s of plane a, into the ring, over the spans of rows s to
  /// s + 2 (the rows that read them).
  void fillRing(int64_t s, int64_t a)
  {
    if (s >= 0 && s + 2 < nB_)
    {
      const uint16_t* p = bins_ + a * stepA_ + s * stepB_;
      blocksOver(lookB_,
        p,
        stepB_,
        spanOf(a, s),
        spanOf(a, s + 1),
        spanOf(a, s + 2),
        ringB_.data() + (s % 3) * nx_);
    }
  }

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const uint16_t* bins_;
  const detail::RowSpans& spans_;
  const int64_t nx_;
  const int64_t stepA_;
  const int64_t stepB_;
  const int64_t nA_;
  const int64_t nB_;
  const bool blocksAlongA_;
  TermLookup lookX_, lookA_, lookB_;
  std::vector<BlockTerms> xRow_, ringB_, aRow_;
  const std::vector<BlockTerms> none_;
  const std::vector<double> noPending_;
  const int64_t pendingPlane_;
  detail::BigBuffer<double> pendingEE_, pendingER_;
};

template <bool OuterIsZ>
void mapBox(const BlockHistogram::Tables& tables,
  const uint16_t* bins,
  const GridShape& shape,
  const detail::RowSpans& spans,
  int64_t a0,
  int64_t a1,
  float* erMap,
  float* eeMap)
{
  BoxMapper<OuterIsZ>(tables, bins, shape, spans).map(a0, a1, erMap, eeMap);
}

/// One box of the thread split, mapped along its outer axis.
void mapOneBox(const BlockHistogram::Tables& tables,
  const uint16_t* bins,
  const GridShape& shape,
  const detail::RowSpans& spans,
  const Box& box,
  bool outerIsZ,
  float* erMap,
  float* eeMap)
{
  if (outerIsZ)
  {
    mapBox<true>(tables, bins, shape, spans, box.z0, box.z1, erMap, eeMap);
  }
  else
  {
    mapBox<false>(tables, bins, shape, spans, box.y0, box.y1, erMap, eeMap);
  }
}

/// Both maps (either may be null), box by box in parallel.
void mapBoxes(const BlockHistogram::Tables& tables,
  const uint16_t* bins,
  const GridShape& shape,
  float* erMap,
  float* eeMap)
{
  // splitBoxes cuts along the longer of y and z: that is the outer axis of every box.
  const detail::RowSpans spans(bins, shape);
  const std::vector<Box> boxes = detail::splitBoxes(shape, threadCount(), &spans);
  const bool outerIsZ = shape.nz >= shape.ny;
  parallelFor(
    0,
    static_cast<int64_t>(boxes.size()),
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t c = b; c < e; ++c)
      {
        mapOneBox(tables, bins, shape, spans, boxes[c], outerIsZ, erMap, eeMap);
      }
    },
    1);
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
    mapBoxes(tables, model.bins.data(), shape, entropyRateMap, erasureEntropyMap);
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
