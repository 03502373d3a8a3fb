// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Quantization.h
/// SPEC section 2: each model is quantized on its own into N bins over the range of
/// its valid voxels. Every measure works on these bins.
#include <cstdint>
#include <vector>

namespace infofusion
{

/// Bin value of a voxel that is not valid (non-finite, or outside the overlap).
constexpr uint16_t kInvalidBin = 0xFFFF;
constexpr int kMinBins = 2;
constexpr int kMaxBins = 4096;

struct QuantizedModel
{
  /// One bin per voxel, kInvalidBin where the voxel is not valid.
  std::vector<uint16_t> bins;
  int binCount = 0;
  /// Min and max over the valid voxels (the range the bins cover).
  double lo = 0.0;
  double hi = 0.0;
  int64_t validCount = 0;

  bool isValid(int64_t voxel) const { return bins[voxel] != kInvalidBin; }
  bool isConstant() const { return lo == hi; }
};

/// Throws std::invalid_argument unless kMinBins <= bins <= kMaxBins.
void checkBinCount(int bins);

/// bin(v) = min(N-1, floor((v - lo) / (hi - lo) * N)); a constant model is all bin 0.
/// The formula is evaluated in double exactly as written (so it matches a numpy oracle
/// bit for bit; e.g. lo = 0, hi = 49, N = 49, v = 1 gives bin 0, as 1.0/49*49 < 1);
/// when hi - lo overflows to inf, both differences are taken on halved values. Fast
/// paths (a per-value table for integers, a corrected estimate for floats) reproduce it.
/// `overlap` may be null (every voxel overlaps); otherwise 0 marks a voxel outside.
/// Throws std::invalid_argument for a bad bin count or when no voxel is valid.
/// Reuses out.bins' storage when the size does not change.
template <typename T>
void quantize(const T* values, const uint8_t* overlap, int64_t count, int bins, QuantizedModel& out);

/// quantize() over a given range [lo, hi] instead of the values' own: a distributed run
/// passes the global range of the valid voxels, so that every process bins alike. Every
/// valid value must lie in it (a value outside gets a wrong bin, not an error); lo and hi
/// must be values of T (the range of some process's values). `count` may be 0 (a process
/// owning no voxel). Throws std::invalid_argument for a bad bin count or range.
template <typename T>
void quantizeWithRange(const T* values, const uint8_t* overlap, int64_t count, int bins,
  double lo, double hi, QuantizedModel& out);

/// Min and max over the finite, overlapping values; returns false when there is none.
template <typename T>
bool validRange(const T* values, const uint8_t* overlap, int64_t count, double& lo, double& hi);

} // namespace infofusion
