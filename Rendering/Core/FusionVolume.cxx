// SPDX-License-Identifier: BSD-3-Clause
#include "FusionVolume.h"

#include <algorithm>

namespace infofusion
{
namespace render
{

void FusionVolume::reset(const int dims[3])
{
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    throw std::invalid_argument("the fused volume needs at least 2 points along each axis, got " +
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
      std::to_string(dims[2]));
  }
  this->Dims = { { dims[0], dims[1], dims[2] } };
  this->RangeA = Range{};
  this->RangeB = Range{};
  // resize, not assign: every channel is overwritten, and re-touching memory is free.
  this->Voxels.resize(size_t(dims[0]) * dims[1] * dims[2] * kStride);
  this->MacroRanges.clear();
}

namespace
{
constexpr int kStride = FusionVolume::kStride;
constexpr int kChannels = FusionVolume::kChannels;
constexpr int kMacroCell = FusionVolume::kMacroCell;

/// Widens lo and hi (per channel) over the voxels x0..x1 of one row.
inline void rowRange(const uint16_t* row, int x0, int x1, uint16_t* lo, uint16_t* hi)
{
  for (int x = x0; x <= x1; ++x)
  {
    for (int c = 0; c < kChannels; ++c)
    {
      const uint16_t v = row[kStride * x + c];
      lo[c] = v < lo[c] ? v : lo[c];
      hi[c] = v > hi[c] ? v : hi[c];
    }
  }
}

/// Min and max code of each channel over the voxels a trilinear sample in macro cell
/// (mi, mj, mk) may touch, into out (lo, hi per channel).
inline void macroCellRange(const uint16_t* voxels, const std::array<int, 3>& dims, int mi, int mj,
  int mk, uint16_t* out)
{
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  uint16_t lo[kChannels] = { 65535, 65535, 65535 };
  uint16_t hi[kChannels] = { 0, 0, 0 };
  const int z1 = std::min<int>(nz - 1, mk * kMacroCell + kMacroCell);
  const int y1 = std::min(ny - 1, mj * kMacroCell + kMacroCell);
  const int x1 = std::min(nx - 1, mi * kMacroCell + kMacroCell);
  for (int z = mk * kMacroCell; z <= z1; ++z)
  {
    for (int y = mj * kMacroCell; y <= y1; ++y)
    {
      const uint16_t* row = voxels + kStride * (int64_t(z) * ny * nx + int64_t(y) * nx);
      rowRange(row, mi * kMacroCell, x1, lo, hi);
    }
  }
  for (int c = 0; c < kChannels; ++c)
  {
    out[2 * c] = lo[c];
    out[2 * c + 1] = hi[c];
  }
}

/// The ranges of the macro cells of slab mk (mx x my cells), into their entries of
/// `ranges`.
void macroSlabRanges(const uint16_t* voxels,
  const std::array<int, 3>& dims,
  int mx,
  int my,
  int mk,
  uint16_t* ranges)
{
  for (int mj = 0; mj < my; ++mj)
  {
    for (int mi = 0; mi < mx; ++mi)
    {
      macroCellRange(
        voxels, dims, mi, mj, mk, ranges + 2 * kChannels * ((int64_t(mk) * my + mj) * mx + mi));
    }
  }
}
} // namespace

void FusionVolume::buildMacroCells()
{
  // Cells run 0 .. dims-2 per axis; macro cell m holds cells [8m, 8m + 8).
  for (int d = 0; d < 3; ++d)
  {
    this->MacroDims[d] = (this->Dims[d] - 2) / kMacroCell + 1;
  }
  const int mx = this->MacroDims[0], my = this->MacroDims[1], mz = this->MacroDims[2];
  this->MacroRanges.assign(size_t(mx) * my * mz * 2 * kChannels, 0);
  const uint16_t* voxels = this->Voxels.data();
  uint16_t* ranges = this->MacroRanges.data();
  // One macro slab (fixed k) per work item: slabs write disjoint entries.
  parallelFor(
    0, mz,
    [&](int64_t kb, int64_t ke, int) {
      for (int64_t mk = kb; mk < ke; ++mk)
      {
        macroSlabRanges(voxels, this->Dims, mx, my, int(mk), ranges);
      }
    },
    1);
}

} // namespace render
} // namespace infofusion
