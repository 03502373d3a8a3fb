// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file BlockHistogramTables.h
/// Internal to BlockHistogram.cxx and HigherOrderMeasures.cxx: the sparse tables behind
/// BlockHistogram and the split of a volume into per-thread boxes. Not part of the API.
///
/// Layout. A block is stored once, under its canonical key (min(u,w), v, max(u,w)) packed
/// as 12 + 12 + 12 bits. The triple table is an open-addressing hash table (linear probing)
/// of 8-byte slots, key in the low 36 bits and count in the high 28 (a count that would not
/// fit moves to a small overflow map), cut into `partitions` independent sub-tables by the
/// key's hash so that threads can build and merge them without locks. Once counted, each partition
/// is copied slot for slot into a table of 32-byte slots that also hold the block's log terms,
/// computed once per distinct triple: the map pass then needs one lookup (one cache line) per block
/// and no logarithm.
///
/// Memory: 8 bytes per slot while counting, 32 per slot once the terms exist (both for a
/// moment), at a load factor between 0.35 and 0.7: about 45 to 90 bytes per distinct
/// triple, never N^3. Buffers of 1 MiB and more come from a retained pool (acquireMemory):
/// a later histogram reuses the pages of an earlier one instead of faulting in fresh ones.
///
/// Rows. Both passes work a row of blocks at a time (RowRuns): the canonical keys of the
/// row (SSE2, eight blocks a step), then the runs of equal keys without branches; the
/// count pass adds each run once, the map pass finds each run once.
///
/// Evaluation order (the results are defined by it, bit for bit). With counts as doubles,
/// for the canonical triple (l, v, h) and P3 = P3(l, v, h):
///   erLo = log2(P3 / P12(l, v))       the ER term of the block read as (l, v, h)
///   erHi = log2(P3 / P12(h, v))       the ER term of the block read as (h, v, l)
///   ee   = log2((P3 * P3 * P3) / ((P12(l, v) * P12(h, v)) * P13(l, h)))
/// (P12(h, v) = P23(v, h); the product is symmetric in l and h, so ee is the same for both
/// readings.)
#include "BlockHistogram.h"
#include "GridShape.h"
#include "ParallelFor.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <unordered_map>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/// Forced inlining for the prefetch helpers: GCC treats a function that only prefetches
/// as pure and drops calls to it when it is not inlined.
#if defined(__GNUC__) || defined(__clang__)
#define INFOFUSION_PREFETCH_INLINE inline __attribute__((always_inline))
#else
#define INFOFUSION_PREFETCH_INLINE inline
#endif

namespace infofusion
{
namespace detail
{

constexpr int kBinBits = 12;
constexpr uint64_t kBinMask = (uint64_t(1) << kBinBits) - 1;

inline uint64_t packTriple(uint64_t lo, uint64_t v, uint64_t hi)
{
  return (lo << (2 * kBinBits)) | (v << kBinBits) | hi;
}

/// The canonical key of the block read as (a, b, c) or (c, b, a).
inline uint64_t canonicalKey(uint32_t a, uint32_t b, uint32_t c)
{
  return a <= c ? packTriple(a, b, c) : packTriple(c, b, a);
}

inline void unpackTriple(uint64_t key, uint32_t& lo, uint32_t& v, uint32_t& hi)
{
  lo = static_cast<uint32_t>(key >> (2 * kBinBits));
  v = static_cast<uint32_t>((key >> kBinBits) & kBinMask);
  hi = static_cast<uint32_t>(key & kBinMask);
}

inline uint64_t packPair(uint64_t u, uint64_t v)
{
  return (u << kBinBits) | v;
}

/// The key of a block with an invalid voxel: no valid key has bits above the 36th.
constexpr uint64_t kNoKey = ~uint64_t(0);

/// Row buffers of the count and map passes: the blocks' canonical keys, then the runs of
/// equal keys. Reused from row to row (no allocation once the first row has sized them).
struct RowRuns
{
  std::vector<uint64_t> keys;    // per block; kNoKey where a voxel is invalid
  std::vector<uint64_t> runKey;  // per run
  std::vector<uint32_t> runStart; // per run, plus runStart[runs] = n
  std::vector<uint32_t> runOf;   // per block: its run (only filled by split(..., true))
  int64_t runs = 0;

  /// Keys of the blocks (p0[i], p1[i], p2[i]) for i < n, and their runs. Branch-free:
  /// about half the blocks of real data start a run, too many for a predicted branch.
  void split(const uint16_t* p0, const uint16_t* p1, const uint16_t* p2, int64_t n, bool perBlock)
  {
    const size_t size = static_cast<size_t>(n) + 1;
    if (keys.size() < size)
    {
      keys.resize(size);
      runKey.resize(size);
      runStart.resize(size);
      runOf.resize(size);
    }
    uint64_t* k = keys.data();
    int64_t i = 0;
#if defined(__SSE2__)
    // Eight blocks a step. Valid bins are below 4096, so signed 16-bit min and max are
    // right on every lane that is kept; the others become kNoKey.
    const __m128i highNibble = _mm_set1_epi16(static_cast<short>(0xF000));
    const __m128i zero = _mm_setzero_si128();
    for (; i + 8 <= n; i += 8)
    {
      const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p0 + i));
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p1 + i));
      const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p2 + i));
      const __m128i invalid = _mm_xor_si128(
        _mm_cmpeq_epi16(_mm_and_si128(_mm_or_si128(_mm_or_si128(a, b), c), highNibble), zero),
        _mm_set1_epi16(-1));
      const __m128i lo = _mm_min_epi16(a, c);
      const __m128i hi = _mm_max_epi16(a, c);
      for (int half = 0; half < 2; ++half)
      {
        const __m128i lo32 = half ? _mm_unpackhi_epi16(lo, zero) : _mm_unpacklo_epi16(lo, zero);
        const __m128i b32 = half ? _mm_unpackhi_epi16(b, zero) : _mm_unpacklo_epi16(b, zero);
        const __m128i hi32 = half ? _mm_unpackhi_epi16(hi, zero) : _mm_unpacklo_epi16(hi, zero);
        const __m128i bad32 =
          half ? _mm_unpackhi_epi16(invalid, invalid) : _mm_unpacklo_epi16(invalid, invalid);
        // key = lo << 24 | b << 12 | hi: the low word takes lo's low 8 bits, the high
        // word lo >> 8.
        const __m128i low = _mm_or_si128(_mm_or_si128(_mm_slli_epi32(lo32, 2 * kBinBits),
                                           _mm_slli_epi32(b32, kBinBits)),
          hi32);
        const __m128i high = _mm_srli_epi32(lo32, 32 - 2 * kBinBits);
        const __m128i k01 =
          _mm_or_si128(_mm_unpacklo_epi32(low, high), _mm_unpacklo_epi32(bad32, bad32));
        const __m128i k23 =
          _mm_or_si128(_mm_unpackhi_epi32(low, high), _mm_unpackhi_epi32(bad32, bad32));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(k + i + 4 * half), k01);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(k + i + 4 * half + 2), k23);
      }
    }
#endif
    for (; i < n; ++i)
    {
      const uint32_t a = p0[i], b = p1[i], c = p2[i];
      const uint32_t lo = a < c ? a : c;
      const uint32_t hi = a < c ? c : a;
      const uint64_t key = (uint64_t(lo) << (2 * kBinBits)) | (uint64_t(b) << kBinBits) | hi;
      // Valid bins are below 4096 and kInvalidBin is 0xFFFF (build() checks that no bin
      // lies in [N, 0xFFFF)), so one test covers the three voxels.
      k[i] = (a | b | c) > kBinMask ? kNoKey : key;
    }
    // Compaction without branches: every step writes the slot of the next run, and only a
    // new key moves on. `previous` starts as a value no key takes.
    uint64_t* rk = runKey.data();
    uint32_t* rs = runStart.data();
    uint32_t* ro = runOf.data();
    uint64_t previous = kNoKey - 1;
    int64_t m = 0;
    if (perBlock)
    {
      for (int64_t i = 0; i < n; ++i)
      {
        const uint64_t key = k[i];
        rk[m] = key;
        rs[m] = static_cast<uint32_t>(i);
        m += key != previous;
        ro[i] = static_cast<uint32_t>(m - 1);
        previous = key;
      }
    }
    else
    {
      for (int64_t i = 0; i < n; ++i)
      {
        const uint64_t key = k[i];
        rk[m] = key;
        rs[m] = static_cast<uint32_t>(i);
        m += key != previous;
        previous = key;
      }
    }
    rs[m] = static_cast<uint32_t>(n);
    runs = m;
  }
};

/// MurmurHash3's 64-bit finalizer: the high bits pick the slot, the low 32 the partition.
inline uint64_t mixHash(uint64_t k)
{
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

inline uint32_t partitionOf(uint64_t hash, uint32_t partitions)
{
  return static_cast<uint32_t>(
    (static_cast<uint64_t>(static_cast<uint32_t>(hash)) * partitions) >> 32);
}

/// Asks for the cache line of `p`, to read (Write 0) or to write (1), into every cache
/// level; nothing where the compiler has no __builtin_prefetch.
template <int Write>
INFOFUSION_PREFETCH_INLINE void prefetchLine(const void* p)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p, Write, 3);
#else
  (void)p;
#endif
}

INFOFUSION_PREFETCH_INLINE void prefetchRead(const void* p)
{
  prefetchLine<0>(p);
}

INFOFUSION_PREFETCH_INLINE void prefetchWrite(const void* p)
{
  prefetchLine<1>(p);
}

/// A big buffer's memory: `data` (2 MiB aligned) holds `capacity` bytes; `base` and
/// `length` are what to give back to the system.
struct MemoryBlock
{
  void* base = nullptr;
  size_t length = 0;
  void* data = nullptr;
  size_t capacity = 0;
};

/// Buffers of at least this many bytes come from, and go back to, the retained pool.
constexpr size_t kPooledBytes = size_t(1) << 20;

/// Memory for `bytes` (>= kPooledBytes), zeroed when asked: a buffer that an earlier table
/// released (BlockHistogram.cxx keeps them, see releaseRetainedMemory) when one of between
/// `bytes` and twice that is there, else fresh pages (asked to be transparent huge pages).
/// Reused memory is cleared with memset, far cheaper than the first touch of fresh pages
/// (about 2 ms per MB on these VMs). Thread-safe. Throws std::bad_alloc.
MemoryBlock acquireMemory(size_t bytes, bool zeroed);
/// Gives a block back to the pool (which frees the oldest beyond its byte limit).
void releaseMemory(const MemoryBlock& block);

/// Storage for the big tables, of trivial types. Small buffers come from calloc or
/// aligned_alloc (64-byte aligned, so that no slot straddles two lines); big ones from
/// acquireMemory, since first-touch page faults and TLB misses on random access otherwise
/// cost as much as the counting itself.
template <typename T>
class BigBuffer
{
public:
  BigBuffer() = default;
  BigBuffer(size_t n, bool zeroed)
    : size_(n)
  {
    size_t bytes = std::max<size_t>(n * sizeof(T), 1);
    if (bytes >= kPooledBytes)
    {
      block_ = acquireMemory(bytes, zeroed);
      data_ = static_cast<T*>(block_.data);
      return;
    }
    if (zeroed)
    {
      data_ = static_cast<T*>(std::calloc(bytes, 1));
    }
    else
    {
      bytes = (bytes + 63) / 64 * 64;
      data_ = static_cast<T*>(std::aligned_alloc(64, bytes));
    }
    if (!data_)
    {
      throw std::bad_alloc();
    }
  }
  ~BigBuffer() { release(); }
  BigBuffer(const BigBuffer&) = delete;
  BigBuffer& operator=(const BigBuffer&) = delete;
  BigBuffer(BigBuffer&& o) noexcept
    : data_(std::exchange(o.data_, nullptr))
    , size_(std::exchange(o.size_, 0))
    , block_(std::exchange(o.block_, MemoryBlock{}))
  {
  }
  BigBuffer& operator=(BigBuffer&& o) noexcept
  {
    if (this != &o)
    {
      release();
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
      block_ = std::exchange(o.block_, MemoryBlock{});
    }
    return *this;
  }

  T* data()
  {
    return data_;
  }
  const T* data() const
  {
    return data_;
  }
  T& operator[](size_t i)
  {
    return data_[i];
  }
  const T& operator[](size_t i) const
  {
    return data_[i];
  }
  size_t size() const
  {
    return size_;
  }
  uint64_t bytes() const
  {
    return size_ * sizeof(T);
  }

private:
  void release()
  {
    if (block_.base)
    {
      releaseMemory(block_);
    }
    else
    {
      std::free(data_);
    }
    block_ = MemoryBlock{};
    data_ = nullptr;
    size_ = 0;
  }

  T* data_ = nullptr;
  size_t size_ = 0;
  MemoryBlock block_;
};

/// Open addressing with linear probing over 8-byte slots: key in the low KeyBits bits,
/// count in the others (0 marks an empty slot: every stored key has a count of at least 1).
/// A count that does not fit saturates its field and lives in `overflow_` instead.
template <int KeyBits>
class PackedCountTable
{
public:
  static constexpr uint64_t kKeyMask = (uint64_t(1) << KeyBits) - 1;
  static constexpr uint64_t kSaturated = (uint64_t(1) << (64 - KeyBits)) - 1;

  explicit PackedCountTable(int log2Capacity = 4) { reset(log2Capacity); }

  /// The log2 capacity at which `entries` keys stay under the load limit.
  static int log2CapacityFor(uint64_t entries)
  {
    int log2 = 4;
    while (log2 < 62 && ((uint64_t(1) << log2) / 10) * 7 < entries)
    {
      ++log2;
    }
    return log2;
  }

  /// Adds `count` (>= 1) to the key's count, inserting it first.
  void add(uint64_t key, uint64_t hash, uint64_t count)
  {
    uint64_t i = hash >> shift_;
    for (;;)
    {
      const uint64_t w = slots_[i];
      if (w == 0)
      {
        insertAt(i, key, count);
        return;
      }
      if ((w & kKeyMask) == key)
      {
        addAt(i, w, count);
        return;
      }
      i = (i + 1) & mask_;
    }
  }

  /// Index of the key's slot, or -1.
  int64_t findIndex(uint64_t key, uint64_t hash) const
  {
    uint64_t i = hash >> shift_;
    for (;;)
    {
      const uint64_t w = slots_[i];
      if (w == 0)
      {
        return -1;
      }
      if ((w & kKeyMask) == key)
      {
        return static_cast<int64_t>(i);
      }
      i = (i + 1) & mask_;
    }
  }

  uint64_t count(uint64_t key, uint64_t hash) const
  {
    const int64_t i = findIndex(key, hash);
    return i < 0 ? 0 : countAt(static_cast<size_t>(i));
  }

  bool occupied(size_t i) const { return slots_[i] != 0; }
  uint64_t keyAt(size_t i) const { return slots_[i] & kKeyMask; }
  uint64_t countAt(size_t i) const
  {
    const uint64_t w = slots_[i];
    const uint64_t c = w >> KeyBits;
    return c != kSaturated ? c : overflow_.at(w & kKeyMask);
  }

  const uint64_t* slotAddress(uint64_t hash) const { return slots_.data() + (hash >> shift_); }
  uint64_t wordAt(size_t i) const { return slots_[i]; }
  int log2Capacity() const { return 64 - shift_; }
  std::unordered_map<uint64_t, uint64_t> takeOverflow() { return std::move(overflow_); }
  uint64_t size() const { return size_; }
  uint64_t capacity() const { return slots_.size(); }
  uint64_t memoryBytes() const { return slots_.bytes() + overflow_.size() * 4 * sizeof(uint64_t); }

  void clear()
  {
    slots_ = BigBuffer<uint64_t>();
    overflow_.clear();
    size_ = 0;
    growAt_ = 0;
  }

private:
  /// A new key in the empty slot i; a count that does not fit the field saturates it and
  /// lives in overflow_.
  void insertAt(uint64_t i, uint64_t key, uint64_t count)
  {
    if (count < kSaturated)
    {
      slots_[i] = (count << KeyBits) | key;
    }
    else
    {
      slots_[i] = (kSaturated << KeyBits) | key;
      overflow_[key] = count;
    }
    if (++size_ > growAt_)
    {
      grow();
    }
  }

  /// Adds `count` to the key held in slot i (word w); a sum that does not fit the field
  /// saturates it and moves to overflow_.
  void addAt(uint64_t i, uint64_t w, uint64_t count)
  {
    const uint64_t c = w >> KeyBits;
    if (c != kSaturated && count < kSaturated - c)
    {
      slots_[i] = w + (count << KeyBits);
      return;
    }
    const uint64_t key = w & kKeyMask;
    if (c != kSaturated)
    {
      slots_[i] = (kSaturated << KeyBits) | key;
      overflow_[key] = c;
    }
    overflow_[key] += count;
  }

  void reset(int log2Capacity)
  {
    log2Capacity = std::max(log2Capacity, 4);
    slots_ = BigBuffer<uint64_t>(size_t(1) << log2Capacity, true);
    shift_ = 64 - log2Capacity;
    mask_ = (uint64_t(1) << log2Capacity) - 1;
    size_ = 0;
    growAt_ = (slots_.size() / 10) * 7; // load factor 0.7
  }

  void grow() { rehash(64 - shift_ + 1); }

  void rehash(int log2Capacity)
  {
    BigBuffer<uint64_t> old = std::move(slots_);
    const uint64_t size = size_;
    reset(log2Capacity);
    for (size_t j = 0; j < old.size(); ++j)
    {
      const uint64_t w = old[j];
      if (w != 0)
      {
        uint64_t i = mixHash(w & kKeyMask) >> shift_;
        while (slots_[i] != 0)
        {
          i = (i + 1) & mask_;
        }
        slots_[i] = w;
      }
    }
    size_ = size;
  }

  BigBuffer<uint64_t> slots_;
  int shift_ = 64;
  uint64_t mask_ = 0;
  uint64_t size_ = 0;
  uint64_t growAt_ = 0;
  std::unordered_map<uint64_t, uint64_t> overflow_;
};

/// Triples: 36-bit keys, 28-bit counts. Pairs: 24-bit keys, 40-bit counts.
using TripleTable = PackedCountTable<3 * kBinBits>;
using PairTable = PackedCountTable<2 * kBinBits>;

/// One slot of the final triple table: the count table's word (key and count, 0 when
/// empty) and the precomputed log terms of its canonical triple (l, v, h).
struct TermSlot
{
  uint64_t word;
  double erLo;
  double erHi;
  double ee;
};

/// The final triple table: the count table's layout (same capacity, same positions) with
/// the terms in the slot, so that a map lookup touches a single cache line.
class TripleTermsTable
{
public:
  static constexpr uint64_t kKeyMask = TripleTable::kKeyMask;
  static constexpr uint64_t kSaturated = TripleTable::kSaturated;

  TripleTermsTable() = default;

  /// Copies the words of `counts` (and takes its overflow); the terms are left unset.
  explicit TripleTermsTable(TripleTable& counts)
    : slots_(counts.capacity(), false)
    , shift_(64 - counts.log2Capacity())
    , mask_(counts.capacity() - 1)
    , size_(counts.size())
    , overflow_(counts.takeOverflow())
  {
    for (size_t i = 0; i < slots_.size(); ++i)
    {
      slots_[i] = TermSlot{ counts.wordAt(i), 0.0, 0.0, 0.0 };
    }
  }

  const TermSlot* slotAddress(uint64_t hash) const { return slots_.data() + (hash >> shift_); }

  const TermSlot* find(uint64_t key, uint64_t hash) const
  {
    uint64_t i = hash >> shift_;
    for (;;)
    {
      const TermSlot& s = slots_[i];
      if (s.word == 0)
      {
        return nullptr;
      }
      if ((s.word & kKeyMask) == key)
      {
        return &s;
      }
      i = (i + 1) & mask_;
    }
  }

  uint64_t countOf(const TermSlot& s) const
  {
    const uint64_t c = s.word >> (3 * kBinBits);
    return c != kSaturated ? c : overflow_.at(s.word & kKeyMask);
  }

  uint64_t count(uint64_t key, uint64_t hash) const
  {
    const TermSlot* s = find(key, hash);
    return s ? countOf(*s) : 0;
  }

  uint64_t size() const { return size_; }
  uint64_t capacity() const { return slots_.size(); }
  TermSlot* slots() { return slots_.data(); }
  const TermSlot* slots() const { return slots_.data(); }
  uint64_t memoryBytes() const { return slots_.bytes() + overflow_.size() * 4 * sizeof(uint64_t); }

private:
  BigBuffer<TermSlot> slots_;
  int shift_ = 64;
  uint64_t mask_ = 0;
  uint64_t size_ = 0;
  std::unordered_map<uint64_t, uint64_t> overflow_;
};

/// A box of rows [y0, y1) x [z0, z1), full length in x: one thread's share.
struct Box
{
  int64_t y0, y1, z0, z1;
};

/// A half-open range [begin, end) of x in a row of voxels; empty when end <= begin.
struct Span
{
  int64_t begin = 0;
  int64_t end = 0;
  bool empty() const { return end <= begin; }
};

inline Span intersect(const Span& a, const Span& b)
{
  const Span s{ std::max(a.begin, b.begin), std::min(a.end, b.end) };
  return s.empty() ? Span{} : s;
}

/// The smallest span holding both (an empty span adds nothing).
inline Span hull(const Span& a, const Span& b)
{
  if (a.empty())
  {
    return b;
  }
  if (b.empty())
  {
    return a;
  }
  return Span{ std::min(a.begin, b.begin), std::max(a.end, b.end) };
}

/// For every row of x voxels, the span from its first to its last voxel with a valid bin
/// (<= kBinMask, the test RowRuns::split makes). A block with a voxel outside its rows'
/// spans has kNoKey, so the count and map passes look only inside them: on a clinical
/// volume most rows lie wholly in the background. The passes see the same runs of valid
/// keys as over whole rows, so every table and map is the same, bit for bit.
class RowSpans
{
public:
  RowSpans(const uint16_t* bins, const GridShape& shape)
    : nx_(shape.nx)
    , ny_(shape.ny)
    , nz_(shape.nz)
    , spans_(static_cast<size_t>(shape.ny * shape.nz))
  {
    parallelFor(
      0,
      ny_ * nz_,
      [&](int64_t b, int64_t e, int)
      {
        for (int64_t r = b; r < e; ++r)
        {
          spans_[static_cast<size_t>(r)] = spanOf(bins + r * nx_);
        }
      },
      256);
  }

  /// The span of row (y, z); empty outside the grid.
  Span at(int64_t y, int64_t z) const
  {
    if (y < 0 || z < 0 || y >= ny_ || z >= nz_)
    {
      return Span{};
    }
    return spans_[static_cast<size_t>(z * ny_ + y)];
  }

private:
  Span spanOf(const uint16_t* row) const
  {
    const int64_t nx = nx_;
    int64_t first = 0;
#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
    // Eight voxels a step, until one has a valid bin (high nibble 0).
    const __m128i highNibble = _mm_set1_epi16(static_cast<short>(0xF000));
    const __m128i zero = _mm_setzero_si128();
    for (; first + 8 <= nx; first += 8)
    {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + first));
      const int valid = _mm_movemask_epi8(_mm_cmpeq_epi16(_mm_and_si128(v, highNibble), zero));
      if (valid != 0)
      {
        first += __builtin_ctz(static_cast<unsigned>(valid)) / 2;
        break;
      }
    }
#endif
    while (first < nx && row[first] > kBinMask)
    {
      ++first;
    }
    int64_t end = nx;
    while (end > first && row[end - 1] > kBinMask)
    {
      --end;
    }
    return first < end ? Span{ first, end } : Span{};
  }

  int64_t nx_, ny_, nz_;
  std::vector<Span> spans_;
};

/// The work a row of voxels costs the passes: its span's voxels, plus a fixed share for
/// the row itself (its buffers and NaN fills).
inline int64_t rowWork(const Span& s)
{
  return (s.empty() ? 0 : s.end - s.begin) + 16;
}

/// Cuts [0, extent) into `chunks` (>= 1, <= extent / 2 when chunks > 1) contiguous ranges
/// of about equal work, plane a costing work(a) (>= 0), none thinner than 2 planes; cuts[c]
/// is the first plane of range c, cuts[chunks] = extent. On a clinical volume the
/// foreground is not centred, so cutting by planes left one thread 30 % more voxels.
/// The split only changes which thread works what: no result depends on it.
template <typename Work>
std::vector<int64_t> balancedCuts(int64_t extent, int64_t chunks, Work&& work)
{
  std::vector<int64_t> prefix(static_cast<size_t>(extent) + 1, 0);
  for (int64_t a = 0; a < extent; ++a)
  {
    prefix[a + 1] = prefix[a] + work(a);
  }
  std::vector<int64_t> cuts(static_cast<size_t>(chunks) + 1, extent);
  cuts[0] = 0;
  for (int64_t c = 1; c < chunks; ++c)
  {
    // The first plane at which the work before it reaches c / chunks of the whole.
    const double target =
      static_cast<double>(prefix[extent]) * static_cast<double>(c) / static_cast<double>(chunks);
    int64_t a = std::lower_bound(prefix.begin(),
                  prefix.end(),
                  target,
                  [](int64_t w, double t) { return static_cast<double>(w) < t; }) -
      prefix.begin();
    a = std::max(a, cuts[c - 1] + 2);
    a = std::min(a, extent - 2 * (chunks - c));
    cuts[c] = a;
  }
  return cuts;
}

/// Splits along the longer of y and z into at most `threads` boxes, none thinner than 2
/// rows or planes, and none for volumes too small to be worth a thread; with `spans`, into
/// boxes of about equal work (balancedCuts), else of equal thickness.
inline std::vector<Box> splitBoxes(const GridShape& shape,
  int threads,
  const RowSpans* spans = nullptr)
{
  const int64_t voxels = shape.voxelCount();
  int64_t chunks = std::min<int64_t>(std::max(threads, 1), std::max<int64_t>(1, voxels / 32768));
  const bool alongZ = shape.nz >= shape.ny;
  const int64_t extent = alongZ ? shape.nz : shape.ny;
  chunks = std::max<int64_t>(1, std::min<int64_t>(chunks, extent / 2));
  std::vector<int64_t> cuts(static_cast<size_t>(chunks) + 1);
  if (spans && chunks > 1)
  {
    const int64_t across = alongZ ? shape.ny : shape.nz;
    cuts = balancedCuts(extent,
      chunks,
      [&](int64_t a)
      {
        int64_t w = 0;
        for (int64_t b = 0; b < across; ++b)
        {
          w += rowWork(alongZ ? spans->at(b, a) : spans->at(a, b));
        }
        return w;
      });
  }
  else
  {
    for (int64_t c = 0; c <= chunks; ++c)
    {
      cuts[c] = extent * c / chunks;
    }
  }
  std::vector<Box> boxes;
  for (int64_t c = 0; c < chunks; ++c)
  {
    const int64_t b = cuts[c];
    const int64_t e = cuts[c + 1];
    boxes.push_back(alongZ ? Box{ 0, shape.ny, b, e } : Box{ b, e, 0, shape.nz });
  }
  return boxes;
}

} // namespace detail

struct BlockHistogram::Tables
{
  int bins = 0;
  GridShape shape;
  int64_t validCount = 0;
  /// Sum of P3 over all (ordered) triples: twice the blocks.
  uint64_t total = 0;
  uint64_t distinct = 0;

  /// Partition p of the triple table. A slot's count is the number of (one-direction)
  /// blocks read as (l, v, h) or (h, v, l): P3(l, v, h) = count, or 2 count when l == h.
  uint32_t partitions = 1;
  std::vector<detail::TripleTermsTable> parts;

  /// Pairs: dense N x N (index u * N + v) when N <= kDensePairBins, else sparse (packPair).
  /// Dense P13 holds both orders; sparse P13 holds (min, max). P23(v, w) = P12(w, v).
  static constexpr int kDensePairBins = 1024;
  bool densePairs = true;
  detail::BigBuffer<uint64_t> p12Dense, p13Dense;
  detail::PairTable p12Sparse, p13Sparse;

  double entropyRate = 0.0;
  double erasureEntropy = 0.0;

  uint32_t partitionOf(uint64_t hash) const { return detail::partitionOf(hash, partitions); }

  /// Prefetches the home slot of this hash (where a lookup most likely ends).
  INFOFUSION_PREFETCH_INLINE void prefetch(uint64_t hash) const
  {
    detail::prefetchRead(parts[partitionOf(hash)].slotAddress(hash));
  }

  const detail::TermSlot* find(uint64_t key) const { return find(key, detail::mixHash(key)); }

  const detail::TermSlot* find(uint64_t key, uint64_t h) const
  {
    return parts[partitionOf(h)].find(key, h);
  }

  /// The number of (one-direction) blocks with this canonical key.
  uint64_t canonicalCount(uint64_t key) const
  {
    const uint64_t h = detail::mixHash(key);
    return parts[partitionOf(h)].count(key, h);
  }

  /// Prefetches the three pair counts the terms of this triple need.
  INFOFUSION_PREFETCH_INLINE void prefetchPairs(uint64_t key) const
  {
    uint32_t lo, v, hi;
    detail::unpackTriple(key, lo, v, hi);
    if (densePairs)
    {
      detail::prefetchRead(p12Dense.data() + size_t(lo) * bins + v);
      detail::prefetchRead(p12Dense.data() + size_t(hi) * bins + v);
      detail::prefetchRead(p13Dense.data() + size_t(lo) * bins + hi);
    }
    else
    {
      detail::prefetchRead(p12Sparse.slotAddress(detail::mixHash(detail::packPair(lo, v))));
      detail::prefetchRead(p12Sparse.slotAddress(detail::mixHash(detail::packPair(hi, v))));
      detail::prefetchRead(p13Sparse.slotAddress(detail::mixHash(detail::packPair(lo, hi))));
    }
  }

  uint64_t p12(uint32_t u, uint32_t v) const
  {
    if (densePairs)
    {
      return p12Dense[size_t(u) * bins + v];
    }
    const uint64_t key = detail::packPair(u, v);
    return p12Sparse.count(key, detail::mixHash(key));
  }

  uint64_t p13(uint32_t u, uint32_t w) const
  {
    if (densePairs)
    {
      return p13Dense[size_t(u) * bins + w];
    }
    const uint64_t key = detail::packPair(std::min(u, w), std::max(u, w));
    return p13Sparse.count(key, detail::mixHash(key));
  }
};

} // namespace infofusion
