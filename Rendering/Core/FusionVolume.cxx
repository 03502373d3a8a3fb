// SPDX-License-Identifier: BSD-3-Clause
#include "FusionVolume.h"

#include <algorithm>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace infofusion
{
namespace render
{

void adviseHugePages(void* p, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, bytes, MADV_HUGEPAGE); // advice only: without huge pages nothing changes
#else
  (void)p;
  (void)bytes;
#endif
}

void FusionVolume::reset(const int dims[3])
{
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    throw std::invalid_argument("the fused volume needs at least 2 points along each axis, got " +
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]));
  }
  this->Dims = { { dims[0], dims[1], dims[2] } };
  this->Scale = { { 1.0, 1.0, 1.0 } };
  this->RangeA = Range{};
  this->RangeB = Range{};
  // resize, not assign: every channel is overwritten (the weight's pass clears the
  // padding), and the allocator leaves new voxels uncleared: setChannel's parallel passes
  // are the first to touch the pages.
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
inline void macroCellRange(const uint16_t* voxels,
  const std::array<int, 3>& dims,
  int mi,
  int mj,
  int mk,
  uint16_t* out)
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
/// One coarse row: each point trilinear between the fine points around it (x fraction per
/// point, y and z fractions for the row), rounded; the fourth channel cleared.
void downsampleRow(const uint16_t* rowBase,
  int64_t sy,
  int64_t sz,
  const std::vector<int>& cellsX,
  const std::vector<float>& fractionsX,
  float fy,
  float fz,
  int nx,
  uint16_t* o)
{
  for (int i = 0; i < nx; ++i)
  {
    const float fx = fractionsX[i];
    const uint16_t* c000 = rowBase + int64_t(cellsX[i]) * FusionVolume::kStride;
    for (int c = 0; c < FusionVolume::kChannels; ++c)
    {
      auto along = [&](const uint16_t* p)
      { return float(p[c]) + fx * (float(p[c + FusionVolume::kStride]) - float(p[c])); };
      const float v00 = along(c000), v10 = along(c000 + sy);
      const float v01 = along(c000 + sz), v11 = along(c000 + sz + sy);
      const float v0 = v00 + fy * (v10 - v00), v1 = v01 + fy * (v11 - v01);
      const float v = v0 + fz * (v1 - v0) + 0.5f;
      o[FusionVolume::kStride * i + c] = v >= 65535.0f ? uint16_t(65535) : static_cast<uint16_t>(v);
    }
    o[FusionVolume::kStride * i + 3] = 0;
  }
}
} // namespace

void FusionVolume::downsample(const FusionVolume& fine)
{
  if (fine.empty())
  {
    throw std::invalid_argument("FusionVolume::downsample: the fine volume is empty");
  }
  const auto& fd = fine.Dims;
  int dims[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    dims[axis] = fd[axis] < 3 ? fd[axis] : fd[axis] / 2 + 1;
  }
  this->reset(dims);
  for (int axis = 0; axis < 3; ++axis)
  {
    this->Scale[axis] = double(fd[axis] - 1) / double(dims[axis] - 1);
  }
  this->RangeA = fine.RangeA;
  this->RangeB = fine.RangeB;
  // Per coarse coordinate along each axis: the fine cell and the fraction within it.
  std::vector<int> cells[3];
  std::vector<float> fractions[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    cells[axis].resize(dims[axis]);
    fractions[axis].resize(dims[axis]);
    for (int i = 0; i < dims[axis]; ++i)
    {
      const double x = std::min(double(fd[axis] - 1), i * this->Scale[axis]);
      const int c = std::min(fd[axis] - 2, static_cast<int>(x));
      cells[axis][i] = c;
      fractions[axis][i] = static_cast<float>(x - c);
    }
  }
  const int64_t sy = int64_t(fd[0]) * kStride, sz = int64_t(fd[0]) * fd[1] * kStride;
  const uint16_t* in = fine.Voxels.data();
  uint16_t* out = this->Voxels.data();
  const int nx = dims[0], ny = dims[1];
  parallelFor(
    0,
    dims[2],
    [&](int64_t kb, int64_t ke, int)
    {
      for (int64_t k = kb; k < ke; ++k)
      {
        for (int j = 0; j < ny; ++j)
        {
          const uint16_t* rowBase = in + cells[2][k] * sz + cells[1][j] * sy;
          uint16_t* o = out + kStride * ((k * ny + j) * int64_t(nx));
          downsampleRow(
            rowBase, sy, sz, cells[0], fractions[0], fractions[1][j], fractions[2][k], nx, o);
        }
      }
    },
    1);
  this->buildMacroCells();
}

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
    0,
    mz,
    [&](int64_t kb, int64_t ke, int)
    {
      for (int64_t mk = kb; mk < ke; ++mk)
      {
        macroSlabRanges(voxels, this->Dims, mx, my, int(mk), ranges);
      }
    },
    1);
}

} // namespace render
} // namespace infofusion
