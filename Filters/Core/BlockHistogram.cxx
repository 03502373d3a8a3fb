// SPDX-License-Identifier: BSD-3-Clause
#include "BlockHistogram.h"

#include "BlockHistogramTables.h"
#include "ParallelFor.h"
#include "Reduction.h"

#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace
{
using detail::Box;
using detail::TripleTable;

__extension__ typedef __int128 Int128;

/// Fixed point with 64 fractional bits: integer sums are exact, so the globals do not
/// depend on the order in which the table entries are visited (layout, thread count).
Int128 toFixed(double x)
{
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 52) & 0x7FF);
  if (exponent == 0)
  {
    return 0; // zero or subnormal: below the resolution
  }
  // x = mantissa * 2^(exponent - 1075); the fixed-point value is x * 2^64, truncated.
  const uint64_t mantissa = (bits & ((uint64_t(1) << 52) - 1)) | (uint64_t(1) << 52);
  const int shift = exponent - 1075 + 64;
  Int128 v = 0;
  if (shift >= 0)
  {
    v = static_cast<Int128>(mantissa) << std::min(shift, 74);
  }
  else if (shift > -64)
  {
    v = static_cast<Int128>(mantissa >> -shift);
  }
  return (bits >> 63) ? -v : v;
}

double fromFixed(Int128 x)
{
  return std::ldexp(static_cast<double>(x), -64);
}

std::string shapeText(const GridShape& s)
{
  return std::to_string(s.nx) + "x" + std::to_string(s.ny) + "x" + std::to_string(s.nz);
}

/// Adds (key, count) pairs to a partitioned table, each kDepth pairs after its slot was
/// prefetched, so that the cache misses of a big table overlap.
class PrefetchedAdder
{
public:
  PrefetchedAdder(TripleTable* parts, uint32_t partitions)
    : parts_(parts)
    , partitions_(partitions)
  {
  }
  ~PrefetchedAdder() { drain(); }
  PrefetchedAdder(const PrefetchedAdder&) = delete;
  PrefetchedAdder& operator=(const PrefetchedAdder&) = delete;

  void push(uint64_t key, uint64_t count)
  {
    const uint64_t h = detail::mixHash(key);
    const uint32_t part = partitions_ == 1 ? 0 : detail::partitionOf(h, partitions_);
    detail::prefetchWrite(parts_[part].slotAddress(h));
    Pending& slot = ring_[pushed_ & (kDepth - 1)];
    if (pushed_ >= kDepth)
    {
      parts_[slot.part].add(slot.key, slot.hash, slot.count);
    }
    slot = Pending{ key, h, count, part };
    ++pushed_;
  }

  void drain()
  {
    for (uint64_t i = pushed_ > kDepth ? pushed_ - kDepth : 0; i < pushed_; ++i)
    {
      const Pending& p = ring_[i & (kDepth - 1)];
      parts_[p.part].add(p.key, p.hash, p.count);
    }
    pushed_ = 0;
  }

private:
  static constexpr uint64_t kDepth = 16; // a power of 2
  struct Pending
  {
    uint64_t key, hash, count;
    uint32_t part;
  };

  TripleTable* parts_;
  uint32_t partitions_;
  Pending ring_[kDepth];
  uint64_t pushed_ = 0;
};

/// Counts blocks into a partitioned table, one addition per run of equal keys in a row.
class RunCounter
{
public:
  explicit RunCounter(std::vector<TripleTable>& parts)
    : adder_(parts.data(), static_cast<uint32_t>(parts.size()))
  {
  }

  /// The blocks (p0[i], p1[i], p2[i]) for i < n.
  void row(const uint16_t* p0, const uint16_t* p1, const uint16_t* p2, int64_t n)
  {
    runs_.split(p0, p1, p2, n, false);
    const uint64_t* key = runs_.runKey.data();
    const uint32_t* start = runs_.runStart.data();
    for (int64_t r = 0; r < runs_.runs; ++r)
    {
      if (key[r] != detail::kNoKey)
      {
        adder_.push(key[r], start[r + 1] - start[r]);
      }
    }
  }

  void drain() { adder_.drain(); }

private:
  PrefetchedAdder adder_;
  detail::RowRuns runs_;
};

/// Every block whose first voxel (lowest index) lies in the box, along x, y and z, looked
/// for only where its three rows' spans overlap (elsewhere every block has kNoKey).
void countBox(const uint16_t* bins,
  const GridShape& shape,
  const detail::RowSpans& spans,
  const CountRegion& box,
  std::vector<TripleTable>& parts)
{
  const int64_t nx = shape.nx, ny = shape.ny, nz = shape.nz;
  const int64_t plane = nx * ny;
  const int64_t endX = std::min(box.x1, nx - 2); // blocks along x that fit start before it
  RunCounter alongX(parts), alongY(parts), alongZ(parts);
  // The blocks starting in [begin, end) of the box's row, where they may be valid.
  auto count = [&](
                 RunCounter& counter, const uint16_t* row, int64_t step, int64_t begin, int64_t end)
  {
    begin = std::max(begin, box.x0);
    if (end > begin)
    {
      counter.row(row + begin, row + begin + step, row + begin + 2 * step, end - begin);
    }
  };
  for (int64_t z = box.z0; z < box.z1; ++z)
  {
    for (int64_t y = box.y0; y < box.y1; ++y)
    {
      const detail::Span s = spans.at(y, z);
      if (s.empty())
      {
        continue; // every block starting in this row has an invalid voxel
      }
      const uint16_t* row = bins + shape.index(0, y, z);
      count(alongX, row, 1, s.begin, std::min(endX, s.end - 2));
      if (y + 2 < ny)
      {
        const detail::Span i =
          detail::intersect(s, detail::intersect(spans.at(y + 1, z), spans.at(y + 2, z)));
        count(alongY, row, nx, i.begin, std::min(box.x1, i.end));
      }
      if (z + 2 < nz)
      {
        const detail::Span i =
          detail::intersect(s, detail::intersect(spans.at(y, z + 1), spans.at(y, z + 2)));
        count(alongZ, row, plane, i.begin, std::min(box.x1, i.end));
      }
    }
  }
}

/// Splits a region along the longer of its y and z sides into boxes of about equal work
/// (the rows' spans inside the region), as detail::splitBoxes splits the grid (the counts
/// do not depend on the split).
std::vector<CountRegion> splitRegion(const CountRegion& r,
  int threads,
  const detail::RowSpans& spans)
{
  const int64_t ny = r.y1 - r.y0, nz = r.z1 - r.z0;
  const int64_t voxels = (r.x1 - r.x0) * ny * nz;
  int64_t chunks = std::min<int64_t>(std::max(threads, 1), std::max<int64_t>(1, voxels / 32768));
  const bool alongZ = nz >= ny;
  const int64_t extent = alongZ ? nz : ny;
  chunks = std::max<int64_t>(1, std::min<int64_t>(chunks, extent / 2));
  const detail::Span inRegion{ r.x0, r.x1 };
  const std::vector<int64_t> cuts = chunks > 1
    ? detail::balancedCuts(extent,
        chunks,
        [&](int64_t a)
        {
          int64_t w = 0;
          for (int64_t b = 0; b < (alongZ ? ny : nz); ++b)
          {
            const detail::Span s =
              alongZ ? spans.at(r.y0 + b, r.z0 + a) : spans.at(r.y0 + a, r.z0 + b);
            w += detail::rowWork(detail::intersect(s, inRegion));
          }
          return w;
        })
    : std::vector<int64_t>{ 0, extent };
  std::vector<CountRegion> boxes;
  for (int64_t c = 0; c < chunks; ++c)
  {
    const int64_t b = cuts[c];
    const int64_t e = cuts[c + 1];
    CountRegion box = r;
    if (alongZ)
    {
      box.z0 = r.z0 + b;
      box.z1 = r.z0 + e;
    }
    else
    {
      box.y0 = r.y0 + b;
      box.y1 = r.y0 + e;
    }
    boxes.push_back(box);
  }
  return boxes;
}

void checkInputs(const QuantizedModel& model, const GridShape& shape)
{
  if (shape.nx < 0 || shape.ny < 0 || shape.nz < 0)
  {
    throw std::invalid_argument("BlockHistogram::build: negative dimensions " + shapeText(shape));
  }
  if (static_cast<int64_t>(model.bins.size()) != shape.voxelCount())
  {
    throw std::invalid_argument("BlockHistogram::build: the model has " +
      std::to_string(model.bins.size()) + " voxels but the grid " + shapeText(shape) + " has " +
      std::to_string(shape.voxelCount()));
  }
  if (model.binCount < kMinBins || model.binCount > kMaxBins)
  {
    throw std::invalid_argument("BlockHistogram::build: the bin count " +
      std::to_string(model.binCount) + " is outside [" + std::to_string(kMinBins) + ", " +
      std::to_string(kMaxBins) + "]");
  }
  const uint16_t* bins = model.bins.data();
  const uint32_t n = static_cast<uint32_t>(model.binCount);
  std::atomic<bool> bad{ false };
  parallelFor(
    0,
    static_cast<int64_t>(model.bins.size()),
    [&](int64_t b, int64_t e, int)
    {
      // bin + 1 wraps kInvalidBin to 0 and maps every other bin >= N above N; a max
      // reduction over uint16 vectorizes.
      uint16_t top = 0;
      for (int64_t i = b; i < e; ++i)
      {
        const uint16_t next = static_cast<uint16_t>(bins[i] + 1);
        top = next > top ? next : top;
      }
      if (top > n)
      {
        bad = true;
      }
    },
    1 << 20);
  if (bad)
  {
    throw std::invalid_argument("BlockHistogram::build: the model has a bin outside [0, " +
      std::to_string(n) + ") that is not kInvalidBin");
  }
}

/// Calls body(slot, lo, v, hi, count) for every stored triple of a partition.
template <typename Body>
void forEachTriple(const TripleTable& part, Body&& body)
{
  const size_t capacity = part.capacity();
  for (size_t i = 0; i < capacity; ++i)
  {
    if (part.occupied(i))
    {
      uint32_t lo, v, hi;
      detail::unpackTriple(part.keyAt(i), lo, v, hi);
      body(i, lo, v, hi, part.countAt(i));
    }
  }
}

/// The retained pool behind detail::acquireMemory: released big buffers, oldest first.
struct RetainedPool
{
  std::mutex mutex;
  std::vector<detail::MemoryBlock> blocks;
  uint64_t bytes = 0;
};

RetainedPool& retainedPool()
{
  static RetainedPool* pool = new RetainedPool(); // never destroyed: buffers may outlive main
  return *pool;
}

constexpr size_t kHugePage = size_t(2) << 20;

void freeBlock(const detail::MemoryBlock& b)
{
#if defined(__linux__)
  munmap(b.base, b.length);
#else
  std::free(b.base);
#endif
}

} // namespace

namespace detail
{

MemoryBlock acquireMemory(size_t bytes, bool zeroed)
{
  {
    RetainedPool& pool = retainedPool();
    std::lock_guard<std::mutex> lock(pool.mutex);
    size_t best = pool.blocks.size();
    for (size_t i = 0; i < pool.blocks.size(); ++i)
    {
      const size_t c = pool.blocks[i].capacity;
      if (c >= bytes && c <= 2 * bytes + kHugePage &&
        (best == pool.blocks.size() || c < pool.blocks[best].capacity))
      {
        best = i;
      }
    }
    if (best < pool.blocks.size())
    {
      const MemoryBlock b = pool.blocks[best];
      pool.blocks.erase(pool.blocks.begin() + static_cast<std::ptrdiff_t>(best));
      pool.bytes -= b.length;
      if (zeroed)
      {
        std::memset(b.data, 0, bytes);
      }
      return b;
    }
  }
  MemoryBlock b;
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
#if defined(__linux__)
  // Fresh anonymous pages are zero; over-allocate one huge page to align.
  b.length = rounded + kHugePage;
  void* base = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (base == MAP_FAILED)
  {
    throw std::bad_alloc();
  }
  b.base = base;
  b.data = reinterpret_cast<void*>(
    (reinterpret_cast<uintptr_t>(base) + kHugePage - 1) & ~uintptr_t(kHugePage - 1));
  b.capacity = rounded;
#if defined(MADV_HUGEPAGE)
  madvise(b.data, rounded, MADV_HUGEPAGE);
#endif
#else
  b.length = rounded;
  b.base = std::aligned_alloc(kHugePage, rounded);
  if (!b.base)
  {
    throw std::bad_alloc();
  }
  b.data = b.base;
  b.capacity = rounded;
  if (zeroed)
  {
    std::memset(b.data, 0, bytes);
  }
#endif
  return b;
}

void releaseMemory(const MemoryBlock& block)
{
  RetainedPool& pool = retainedPool();
  std::vector<MemoryBlock> evicted;
  {
    std::lock_guard<std::mutex> lock(pool.mutex);
    pool.blocks.push_back(block);
    pool.bytes += block.length;
    while (pool.bytes > kRetainedMemoryLimit && !pool.blocks.empty())
    {
      evicted.push_back(pool.blocks.front());
      pool.bytes -= pool.blocks.front().length;
      pool.blocks.erase(pool.blocks.begin());
    }
  }
  for (const MemoryBlock& b : evicted)
  {
    freeBlock(b);
  }
}

} // namespace detail

void releaseRetainedMemory()
{
  RetainedPool& pool = retainedPool();
  std::vector<detail::MemoryBlock> blocks;
  {
    std::lock_guard<std::mutex> lock(pool.mutex);
    blocks.swap(pool.blocks);
    pool.bytes = 0;
  }
  for (const detail::MemoryBlock& b : blocks)
  {
    freeBlock(b);
  }
}

uint64_t retainedMemoryBytes()
{
  RetainedPool& pool = retainedPool();
  std::lock_guard<std::mutex> lock(pool.mutex);
  return pool.bytes;
}

namespace
{
using Tables = BlockHistogram::Tables;

void checkRegion(const CountRegion& region, const GridShape& shape)
{
  if (region.x0 < 0 || region.y0 < 0 || region.z0 < 0 || region.x1 > shape.nx ||
    region.y1 > shape.ny || region.z1 > shape.nz || region.x0 > region.x1 ||
    region.y0 > region.y1 || region.z0 > region.z1)
  {
    throw std::invalid_argument("InfoFusion: the block-counting region [" +
      std::to_string(region.x0) + "," + std::to_string(region.x1) + ")x[" +
      std::to_string(region.y0) + "," + std::to_string(region.y1) + ")x[" +
      std::to_string(region.z0) + "," + std::to_string(region.z1) + ") does not lie in the " +
      shapeText(shape) + " grid.");
  }
}

/// Stage 1: each thread counts the blocks starting in its box into its own partitioned
/// table (one partition a box).
std::vector<std::vector<TripleTable>> countBoxes(const uint16_t* bins,
  const GridShape& shape,
  const detail::RowSpans& spans,
  const std::vector<CountRegion>& boxes)
{
  const uint32_t partitions = static_cast<uint32_t>(boxes.size());
  std::vector<std::vector<TripleTable>> local(boxes.size());
  parallelFor(
    0,
    static_cast<int64_t>(boxes.size()),
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t c = b; c < e; ++c)
      {
        local[c].reserve(partitions);
        for (uint32_t p = 0; p < partitions; ++p)
        {
          local[c].emplace_back(8);
        }
        countBox(bins, shape, spans, boxes[c], local[c]);
      }
    },
    1);
  return local;
}

/// Adds every stored (key, count) of `from` to `into`.
void addTable(const TripleTable& from, TripleTable& into)
{
  PrefetchedAdder adder(&into, 1);
  forEachTriple(from,
    [&](size_t i, uint32_t, uint32_t, uint32_t, uint64_t count)
    { adder.push(from.keyAt(i), count); });
}

/// Partition p of every thread's table merged into the biggest of them.
TripleTable mergePartition(std::vector<std::vector<TripleTable>>& local, size_t p)
{
  size_t biggest = 0;
  for (size_t c = 1; c < local.size(); ++c)
  {
    if (local[c][p].size() > local[biggest][p].size())
    {
      biggest = c;
    }
  }
  // (No reserve: the boxes share most of their keys, so the sum of the sizes would
  // oversize the table.)
  TripleTable merged = std::move(local[biggest][p]);
  for (size_t c = 0; c < local.size(); ++c)
  {
    if (c != biggest)
    {
      addTable(local[c][p], merged);
      local[c][p].clear();
    }
  }
  return merged;
}

/// Stage 2: partition p of the result merges partition p of every thread's table.
std::vector<TripleTable> mergeBoxes(std::vector<std::vector<TripleTable>>& local, uint32_t partitions)
{
  std::vector<TripleTable> counts(partitions);
  parallelFor(
    0,
    partitions,
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t p = b; p < e; ++p)
      {
        counts[p] = mergePartition(local, static_cast<size_t>(p));
      }
    },
    1);
  local.clear();
  return counts;
}

/// Stage 2b, distributed: adds every other process's (key, count) pairs. Counts are
/// integers, so the merged tables hold exactly the whole grid's counts, whatever the order.
void addOtherProcesses(std::vector<TripleTable>& counts, Reduction* reduction)
{
  std::vector<uint64_t> mine;
  for (const TripleTable& part : counts)
  {
    mine.reserve(mine.size() + 2 * part.size());
    forEachTriple(part,
      [&](size_t i, uint32_t, uint32_t, uint32_t, uint64_t count)
      {
        mine.push_back(part.keyAt(i));
        mine.push_back(count);
      });
  }
  const std::vector<uint64_t> sizes = reduction->gather(std::vector<uint64_t>{ mine.size() });
  const std::vector<uint64_t> all = reduction->gather(mine);
  mine.clear();
  mine.shrink_to_fit();
  PrefetchedAdder into(counts.data(), static_cast<uint32_t>(counts.size()));
  uint64_t offset = 0;
  for (size_t p = 0; p < sizes.size(); ++p)
  {
    if (static_cast<int>(p) != reduction->processIndex()) // its own pairs are counted
    {
      for (uint64_t i = offset; i + 1 < offset + sizes[p]; i += 2)
      {
        into.push(all[i], all[i + 1]);
      }
    }
    offset += sizes[p];
  }
}

/// Stage 3, N <= kDensePairBins: the pair marginals as N x N arrays, one pair of them per
/// thread, summed after; a single pair, filled by one thread, when that would take more
/// than 128 MiB.
void densePairMarginals(Tables& t, const std::vector<TripleTable>& counts)
{
  const int n = t.bins;
  const uint32_t partitions = static_cast<uint32_t>(counts.size());
  const size_t nn = size_t(n) * n;
  const uint32_t copies =
    uint64_t(partitions) * nn * 2 * sizeof(uint64_t) <= (uint64_t(128) << 20) ? partitions : 1;
  std::vector<detail::BigBuffer<uint64_t>> p12(copies), p13(copies);
  parallelFor(
    0,
    copies,
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t c = b; c < e; ++c)
      {
        p12[c] = detail::BigBuffer<uint64_t>(nn, true);
        p13[c] = detail::BigBuffer<uint64_t>(nn, true);
        uint64_t* a12 = p12[c].data();
        uint64_t* a13 = p13[c].data();
        auto add = [&](size_t, uint32_t lo, uint32_t v, uint32_t hi, uint64_t count)
        {
          a12[size_t(lo) * n + v] += count;
          a12[size_t(hi) * n + v] += count;
          a13[size_t(lo) * n + hi] += count;
          a13[size_t(hi) * n + lo] += count;
        };
        for (uint32_t p = static_cast<uint32_t>(c); p < partitions; p += copies)
        {
          forEachTriple(counts[p], add);
        }
      }
    },
    1);
  auto sumCopies = [&](int64_t b, int64_t e, int)
  {
    for (uint32_t c = 1; c < copies; ++c)
    {
      for (int64_t i = b; i < e; ++i)
      {
        p12[0][i] += p12[c][i];
        p13[0][i] += p13[c][i];
      }
    }
  };
  if (copies > 1)
  {
    parallelFor(0, static_cast<int64_t>(nn), sumCopies, 1 << 16);
  }
  t.p12Dense = std::move(p12[0]);
  t.p13Dense = std::move(p13[0]);
}

/// The biggest of the partial pair tables, with every other one added to it.
void mergePairTables(std::vector<detail::PairTable>& tables, detail::PairTable& into)
{
  size_t biggest = 0;
  for (size_t p = 1; p < tables.size(); ++p)
  {
    biggest = tables[p].size() > tables[biggest].size() ? p : biggest;
  }
  into = std::move(tables[biggest]);
  for (size_t p = 0; p < tables.size(); ++p)
  {
    if (p == biggest)
    {
      continue;
    }
    const detail::PairTable& from = tables[p];
    for (size_t i = 0; i < from.capacity(); ++i)
    {
      if (from.occupied(i))
      {
        const uint64_t k = from.keyAt(i);
        into.add(k, detail::mixHash(k), from.countAt(i));
      }
    }
    tables[p].clear();
  }
}

/// Stage 3, N > kDensePairBins: each thread counts the pairs of its triple partition into
/// sparse tables, then the partial tables are merged (there are far fewer pairs than
/// triples).
void sparsePairMarginals(Tables& t, const std::vector<TripleTable>& counts)
{
  const uint32_t partitions = static_cast<uint32_t>(counts.size());
  std::vector<detail::PairTable> p12(partitions), p13(partitions);
  auto countPairs = [&](int64_t p)
  {
    const TripleTable& part = counts[p];
    p12[p] = detail::PairTable(detail::PairTable::log2CapacityFor(part.size() / 8));
    p13[p] = detail::PairTable(detail::PairTable::log2CapacityFor(part.size() / 8));
    forEachTriple(part,
      [&](size_t, uint32_t lo, uint32_t v, uint32_t hi, uint64_t c)
      {
        uint64_t k = detail::packPair(lo, v);
        p12[p].add(k, detail::mixHash(k), c);
        k = detail::packPair(hi, v);
        p12[p].add(k, detail::mixHash(k), c);
        k = detail::packPair(lo, hi);
        p13[p].add(k, detail::mixHash(k), lo == hi ? 2 * c : c);
      });
  };
  parallelFor(
    0,
    partitions,
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t p = b; p < e; ++p)
      {
        countPairs(p);
      }
    },
    1);
  parallelFor(
    0,
    2,
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t which = b; which < e; ++which)
      {
        mergePairTables(which == 0 ? p12 : p13, which == 0 ? t.p12Sparse : t.p13Sparse);
      }
    },
    1);
}

/// Stage 4 for one partition: the count table copied into its final table with the
/// per-triple log terms beside the keys (see BlockHistogramTables.h for the evaluation
/// order), and its share of the globals, summed in fixed point.
detail::TripleTermsTable termsOfPartition(
  const Tables& tc, TripleTable& counts, Int128& sumRate, Int128& sumErasure)
{
  detail::TripleTermsTable part(counts);
  counts.clear();
  detail::TermSlot* slots = part.slots();
  Int128 rate = 0, erasure = 0;
  constexpr size_t kAhead = 32;
  const size_t capacity = part.capacity();
  for (size_t i = 0; i < capacity; ++i)
  {
    if (i + kAhead < capacity && slots[i + kAhead].word != 0)
    {
      tc.prefetchPairs(slots[i + kAhead].word & detail::TripleTermsTable::kKeyMask);
    }
    detail::TermSlot& slot = slots[i];
    if (slot.word == 0)
    {
      continue;
    }
    uint32_t lo, v, hi;
    detail::unpackTriple(slot.word & detail::TripleTermsTable::kKeyMask, lo, v, hi);
    const uint64_t count = part.countOf(slot);
    const double p3 = static_cast<double>(lo == hi ? 2 * count : count);
    const double p12lo = static_cast<double>(tc.p12(lo, v));
    const double p12hi = static_cast<double>(tc.p12(hi, v));
    const double p13 = static_cast<double>(tc.p13(lo, hi));
    slot.erLo = std::log2(p3 / p12lo);
    slot.erHi = std::log2(p3 / p12hi);
    slot.ee = std::log2((p3 * p3 * p3) / ((p12lo * p12hi) * p13));
    // The readings (l,v,h) and (h,v,l) hold P3 = count each (or one reading of
    // 2 count when l == h, where erLo == erHi).
    const double c = static_cast<double>(count);
    rate += toFixed(c * (slot.erLo + slot.erHi));
    erasure += toFixed(2.0 * c * slot.ee);
  }
  sumRate = rate;
  sumErasure = erasure;
  return part;
}

/// Stage 4: every partition's terms, then the entropy rate and erasure entropy.
void termsAndGlobals(Tables& t, std::vector<TripleTable>& counts)
{
  const uint32_t partitions = static_cast<uint32_t>(counts.size());
  std::vector<Int128> sumRate(partitions, 0), sumErasure(partitions, 0);
  t.parts.resize(partitions);
  const Tables& tc = t;
  parallelFor(
    0,
    partitions,
    [&](int64_t b, int64_t e, int)
    {
      for (int64_t p = b; p < e; ++p)
      {
        t.parts[p] = termsOfPartition(tc, counts[p], sumRate[p], sumErasure[p]);
      }
    },
    1);
  Int128 rate = 0, erasure = 0;
  for (uint32_t p = 0; p < partitions; ++p)
  {
    rate += sumRate[p];
    erasure += sumErasure[p];
  }
  if (t.total > 0)
  {
    t.entropyRate = 0.0 - fromFixed(rate) / static_cast<double>(t.total);
    t.erasureEntropy = 0.0 - fromFixed(erasure) / static_cast<double>(t.total);
  }
}
} // namespace

BlockHistogram::BlockHistogram() = default;
BlockHistogram::~BlockHistogram() = default;
BlockHistogram::BlockHistogram(BlockHistogram&&) noexcept = default;
BlockHistogram& BlockHistogram::operator=(BlockHistogram&&) noexcept = default;

void BlockHistogram::build(const QuantizedModel& model, const GridShape& shape)
{
  this->build(model, shape, CountRegion::whole(shape), nullptr);
}

void BlockHistogram::build(const QuantizedModel& model, const GridShape& shape,
  const CountRegion& region, Reduction* reduction)
{
  checkInputs(model, shape);
  checkRegion(region, shape);
  tables_.reset();
  auto t = std::make_unique<Tables>();
  t->bins = model.binCount;
  t->shape = shape;
  t->validCount = model.validCount;

  // 1 and 2: the blocks counted by box, then merged partition by partition.
  std::vector<std::vector<TripleTable>> local;
  {
    const detail::RowSpans spans(model.bins.data(), shape);
    const std::vector<CountRegion> boxes = splitRegion(region, threadCount(), spans);
    t->partitions = static_cast<uint32_t>(boxes.size());
    local = countBoxes(model.bins.data(), shape, spans, boxes);
  }
  std::vector<TripleTable> counts = mergeBoxes(local, t->partitions);
  if (isDistributed(reduction))
  {
    addOtherProcesses(counts, reduction);
  }
  uint64_t total = 0, distinct = 0;
  for (const TripleTable& part : counts)
  {
    distinct += part.size();
    forEachTriple(part, [&](size_t, uint32_t, uint32_t, uint32_t, uint64_t c) { total += 2 * c; });
  }
  t->total = total;
  t->distinct = distinct;

  // 3. Pair marginals. Canonical (l, v, h) with count c stands for P3(l, v, h) and
  // P3(h, v, l) (one triple holding 2c when l == h), so it adds c to P12(l, v), P12(h, v),
  // P13(l, h) and P13(h, l).
  t->densePairs = t->bins <= Tables::kDensePairBins;
  if (t->densePairs)
  {
    densePairMarginals(*t, counts);
  }
  else
  {
    sparsePairMarginals(*t, counts);
  }

  // 4. Per-triple log terms and the globals; each count table is freed as it is copied.
  termsAndGlobals(*t, counts);
  tables_ = std::move(t);
}

int BlockHistogram::binCount() const
{
  return tables_ ? tables_->bins : 0;
}

uint64_t BlockHistogram::total() const
{
  return tables_ ? tables_->total : 0;
}

uint64_t BlockHistogram::tripleCount(int u, int v, int w) const
{
  const int n = binCount();
  if (u < 0 || v < 0 || w < 0 || u >= n || v >= n || w >= n)
  {
    return 0;
  }
  const uint64_t c = tables_->canonicalCount(detail::canonicalKey(
    static_cast<uint32_t>(u), static_cast<uint32_t>(v), static_cast<uint32_t>(w)));
  return u == w ? 2 * c : c;
}

uint64_t BlockHistogram::pairCount12(int u, int v) const
{
  const int n = binCount();
  if (u < 0 || v < 0 || u >= n || v >= n)
  {
    return 0;
  }
  return tables_->p12(static_cast<uint32_t>(u), static_cast<uint32_t>(v));
}

uint64_t BlockHistogram::pairCount23(int v, int w) const
{
  return pairCount12(w, v);
}

uint64_t BlockHistogram::pairCount13(int u, int w) const
{
  const int n = binCount();
  if (u < 0 || w < 0 || u >= n || w >= n)
  {
    return 0;
  }
  return tables_->p13(static_cast<uint32_t>(u), static_cast<uint32_t>(w));
}

uint64_t BlockHistogram::distinctTriples() const
{
  return tables_ ? tables_->distinct : 0;
}

uint64_t BlockHistogram::memoryBytes() const
{
  if (!tables_)
  {
    return 0;
  }
  const Tables& t = *tables_;
  uint64_t bytes = sizeof(Tables);
  for (const detail::TripleTermsTable& p : t.parts)
  {
    bytes += p.memoryBytes();
  }
  bytes += t.p12Dense.bytes() + t.p13Dense.bytes();
  bytes += t.p12Sparse.memoryBytes() + t.p13Sparse.memoryBytes();
  return bytes;
}

const BlockHistogram::Tables& BlockHistogram::tables() const
{
  if (!tables_)
  {
    throw std::logic_error("BlockHistogram: build() has not been called");
  }
  return *tables_;
}

} // namespace infofusion
