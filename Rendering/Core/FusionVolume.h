// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file FusionVolume.h
/// The ray caster's copy of model A, model B and the weight w on one grid. The three
/// channels are interleaved as 16-bit samples padded to 8 bytes a voxel, so two x-adjacent
/// corners of a trilinear sample are one 16-byte load of all three channels (interpolated
/// as one SIMD vector) from the same cache line; a 16-bit step of
/// each model's own range is finer than any transfer function table. Beside them, the
/// min/max of each channel per macro cell of kMacroCell^3 cells lets the caster leap
/// over space that every transfer function makes transparent.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ParallelFor.h"

namespace infofusion
{
namespace render
{

/// An allocator that backs large buffers with transparent huge pages where the system
/// offers them (Linux, THP "madvise"): a ray through a 512 x 512 x 300 volume touches two
/// 4 KiB pages per sample slab otherwise, and the TLB misses cost as much as the samples.
/// Elements are default-initialised (resize leaves uint16_t uncleared, so the first writer,
/// a parallel pass, also takes the page faults); addresses are aligned as std::allocator's.
template <typename T>
struct HugePageAllocator
{
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <typename U>
  void construct(U* p) noexcept
  {
    ::new (static_cast<void*>(p)) U; // default-initialised: no clearing pass
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// Asks the kernel for huge pages over [p, p + bytes) (a no-op where there are none).
void adviseHugePages(void* p, std::size_t bytes);

template <typename T>
T* HugePageAllocator<T>::allocate(std::size_t n)
{
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  const std::size_t bytes = n * sizeof(T);
  if (bytes < 4 * kHuge)
  {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p)
    {
      throw std::bad_alloc();
    }
    return static_cast<T*>(p);
  }
  void* p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
  if (!p)
  {
    throw std::bad_alloc();
  }
  adviseHugePages(p, bytes);
  return static_cast<T*>(p);
}

class FusionVolume
{
public:
  static constexpr int kMacroCell = 8;
  static constexpr int kChannels = 3; // a, b, w
  static constexpr int kStride = 4;   // uint16 per voxel: a, b, w, padding
  static constexpr double kMaxCode = 65535.0;

  /// Physical value range each model's 16-bit codes span (code 0 = lo, 65535 = hi).
  struct Range
  {
    double lo = 0.0;
    double hi = 1.0;
  };

  enum Channel
  {
    ModelA = 0,
    ModelB = 1,
    Weight = 2
  };

  /// Starts a volume of dims[0] x dims[1] x dims[2] points (x fastest). Throws
  /// std::invalid_argument unless every axis has at least 2 points.
  void reset(const int dims[3]);
  /// Copies one channel (any arithmetic type, one value per point). A and B are coded
  /// over their finite min..max, NaN counting as the minimum; w is clamped to [0, 1].
  template <typename T>
  void setChannel(Channel channel, const T* values);
  /// The same, A or B coded over the given range instead of the values' own (a piece of a
  /// distributed volume passes the whole volume's range, so that every piece codes a value
  /// as the whole volume would); values outside it clamp. Ignored for w and when not lo <= hi.
  template <typename T>
  void setChannel(Channel channel, const T* values, const Range& range);
  /// After all three channels: builds the macro cells.
  void finish() { this->buildMacroCells(); }

  /// Makes this volume a coarser level of `fine` (VTK's multi-resolution idea, for
  /// interactive frames): about half the points along each axis of at least 3 (an axis
  /// of n points gets n / 2 + 1), spanning the same box, each point the trilinear
  /// sample of `fine` at its place, so that coarse index i sits at fine index
  /// i * scale()[axis]. The codes keep fine's ranges (the same classification tables serve
  /// both), and the macro cells are built. Throws std::invalid_argument when fine is empty.
  void downsample(const FusionVolume& fine);
  /// Fine index of coarse index 1, per axis (1 for a volume not made by downsample).
  const std::array<double, 3>& scale() const { return this->Scale; }

  const std::array<int, 3>& dimensions() const { return this->Dims; }
  const Range& rangeA() const { return this->RangeA; }
  const Range& rangeB() const { return this->RangeB; }
  /// kStride codes per voxel: a, b, w, then padding.
  const uint16_t* voxels() const { return this->Voxels.data(); }
  bool empty() const { return this->MacroRanges.empty(); }

  /// Macro-cell grid: cell (i, j, k) covers voxel cells [8i, 8i + 8) per axis, i.e. the
  /// voxels [8i, 8i + 8] a trilinear sample inside it may touch.
  const std::array<int, 3>& macroDimensions() const { return this->MacroDims; }
  /// Per macro cell: min a, max a, min b, max b, min w, max w (codes).
  const uint16_t* macroRanges() const { return this->MacroRanges.data(); }

private:
  template <typename T>
  static Range finiteRange(const T* values, int64_t count);
  template <typename T>
  static uint16_t code(T value, const Range& range, double scale);
  void buildMacroCells();

  std::array<int, 3> Dims{ { 0, 0, 0 } };
  std::array<int, 3> MacroDims{ { 0, 0, 0 } };
  std::array<double, 3> Scale{ { 1.0, 1.0, 1.0 } };
  Range RangeA, RangeB;
  std::vector<uint16_t, HugePageAllocator<uint16_t>> Voxels;
  std::vector<uint16_t> MacroRanges;
};

template <typename T>
FusionVolume::Range FusionVolume::finiteRange(const T* values, int64_t count)
{
  const int chunks = parallelChunkCount(count, 1 << 16);
  std::vector<double> lo(chunks, std::numeric_limits<double>::infinity());
  std::vector<double> hi(chunks, -std::numeric_limits<double>::infinity());
  parallelFor(
    0, count,
    [&](int64_t begin, int64_t end, int c) {
      double l = lo[c], h = hi[c];
      for (int64_t i = begin; i < end; ++i)
      {
        const double v = static_cast<double>(values[i]);
        if (std::isfinite(v))
        {
          l = v < l ? v : l;
          h = v > h ? v : h;
        }
      }
      lo[c] = l;
      hi[c] = h;
    },
    1 << 16);
  Range r{ std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (int c = 0; c < chunks; ++c)
  {
    r.lo = std::min(r.lo, lo[c]);
    r.hi = std::max(r.hi, hi[c]);
  }
  if (!(r.lo <= r.hi))
  {
    r = Range{ 0.0, 1.0 }; // no finite value at all: every voxel codes as 0
  }
  return r;
}

template <typename T>
uint16_t FusionVolume::code(T value, const Range& range, double scale)
{
  const double v = static_cast<double>(value);
  if (!(v > range.lo)) // NaN and the minimum
  {
    return 0;
  }
  const double c = (v - range.lo) * scale + 0.5;
  return c >= kMaxCode ? static_cast<uint16_t>(kMaxCode) : static_cast<uint16_t>(c);
}

template <typename T>
void FusionVolume::setChannel(Channel channel, const T* values)
{
  this->setChannel(channel, values, Range{ 1.0, 0.0 });
}

template <typename T>
void FusionVolume::setChannel(Channel channel, const T* values, const Range& given)
{
  if (!values || this->Voxels.empty())
  {
    throw std::invalid_argument("FusionVolume::setChannel: no values, or reset() not called");
  }
  const int64_t count = int64_t(this->Dims[0]) * this->Dims[1] * this->Dims[2];
  Range range{ 0.0, 1.0 };
  if (channel != Weight)
  {
    range = given.lo <= given.hi && std::isfinite(given.lo) && std::isfinite(given.hi)
      ? given
      : finiteRange(values, count);
    (channel == ModelA ? this->RangeA : this->RangeB) = range;
  }
  const double scale = range.hi > range.lo ? kMaxCode / (range.hi - range.lo) : 0.0;
  uint16_t* out = this->Voxels.data() + static_cast<int>(channel);
  // The weight's pass also clears the padding (reset leaves the voxels uncleared).
  const bool pad = channel == Weight;
  parallelFor(
    0, count,
    [&](int64_t begin, int64_t end, int) {
      for (int64_t i = begin; i < end; ++i)
      {
        out[kStride * i] = code(values[i], range, scale);
        if (pad)
        {
          out[kStride * i + 1] = 0;
        }
      }
    },
    1 << 16);
}

} // namespace render
} // namespace infofusion
