// SPDX-License-Identifier: BSD-3-Clause
#include "TrilinearResampler.h"

#include "FiniteValues.h"
#include "ParallelFor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace infofusion
{
namespace
{

/// Tolerance, in voxels, of the inside test.
constexpr double kInsideTolerance = 1e-6;
/// A continuous index this close to an integer is taken as that integer, so grids that
/// agree up to rounding reproduce the source samples (and do not pick up a neighbour
/// with a weight of 1e-15).
constexpr double kSnap = 1e-9;

void checkGrid(const GridGeometry& g, const char* which)
{
  if (g.shape.nx <= 0 || g.shape.ny <= 0 || g.shape.nz <= 0)
  {
    throw std::invalid_argument(std::string("InfoFusion: the ") + which +
      " grid is empty (dimensions " + std::to_string(g.shape.nx) + " x " +
      std::to_string(g.shape.ny) + " x " + std::to_string(g.shape.nz) + ").");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(std::isfinite(g.spacing[a]) && g.spacing[a] != 0.0) || !std::isfinite(g.origin[a]))
    {
      throw std::invalid_argument(std::string("InfoFusion: the ") + which +
        " grid has a zero or non-finite spacing or origin.");
    }
  }
}

/// Inverse of a row-major 3x3 matrix; throws when it is singular.
void invert3(const double* m, double* inv, const char* which)
{
  const double c00 = m[4] * m[8] - m[5] * m[7];
  const double c01 = m[5] * m[6] - m[3] * m[8];
  const double c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  double scale = 0.0;
  for (int k = 0; k < 9; ++k)
  {
    scale = std::max(scale, std::fabs(m[k]));
  }
  if (!std::isfinite(det) || !(std::fabs(det) > 1e-12 * scale * scale * scale))
  {
    throw std::invalid_argument(std::string("InfoFusion: the ") + which +
      " grid's direction matrix is singular or not finite.");
  }
  inv[0] = c00 / det;
  inv[1] = (m[2] * m[7] - m[1] * m[8]) / det;
  inv[2] = (m[1] * m[5] - m[2] * m[4]) / det;
  inv[3] = c01 / det;
  inv[4] = (m[0] * m[8] - m[2] * m[6]) / det;
  inv[5] = (m[2] * m[3] - m[0] * m[5]) / det;
  inv[6] = c02 / det;
  inv[7] = (m[1] * m[6] - m[0] * m[7]) / det;
  inv[8] = (m[0] * m[4] - m[1] * m[3]) / det;
}

/// Brings a continuous index onto [0, n-1]; false when it lies outside by more than
/// the tolerance. i0 is the lower neighbour, f the weight of the upper one (0 at the
/// upper edge, where the upper neighbour is clamped away).
inline bool locate(double c, int64_t n, int64_t& i0, double& f)
{
  const double top = static_cast<double>(n - 1);
  if (!(c >= -kInsideTolerance && c <= top + kInsideTolerance))
  {
    return false;
  }
  const double r = std::nearbyint(c);
  if (std::fabs(c - r) <= kSnap)
  {
    c = r;
  }
  c = c < 0.0 ? 0.0 : (c > top ? top : c);
  const double fl = std::floor(c);
  i0 = static_cast<int64_t>(fl);
  f = c - fl;
  if (i0 >= n - 1)
  {
    i0 = n - 1;
    f = 0.0;
  }
  return true;
}

/// Continuous source index c = c0 + A * (x, y, z) of the target voxel (x, y, z), with
///   A(r, c) = (Ds^-1 Dt)(r, c) * st(c) / ss(r),  c0(r) = (Ds^-1 (ot - os))(r) / ss(r).
struct IndexMap
{
  double A[3][3];
  double c0[3];
};

/// `inv` is Ds^-1, the inverse of the source grid's direction.
IndexMap targetToSourceIndex(const GridGeometry& sourceGrid,
  const GridGeometry& targetGrid,
  const double inv[9])
{
  IndexMap map;
  for (int r = 0; r < 3; ++r)
  {
    double offset = 0.0;
    for (int m = 0; m < 3; ++m)
    {
      offset += inv[3 * r + m] * (targetGrid.origin[m] - sourceGrid.origin[m]);
    }
    map.c0[r] = offset / sourceGrid.spacing[r];
    for (int c = 0; c < 3; ++c)
    {
      double dot = 0.0;
      for (int m = 0; m < 3; ++m)
      {
        dot += inv[3 * r + m] * targetGrid.direction[3 * m + c];
      }
      map.A[r][c] = dot * targetGrid.spacing[c] / sourceGrid.spacing[r];
    }
  }
  return map;
}

/// The trilinear sample at source index (i0 + fx, j0 + fy, k0 + fz). Only neighbours with
/// a non-zero weight take part (an upper neighbour with f = 0 is skipped, so a NaN there
/// does not spread onto exact samples); NaN when one of them is not finite.
template <typename T>
float trilinearSample(const T* source,
  const GridShape& ss,
  int64_t sliceStride,
  int64_t i0,
  int64_t j0,
  int64_t k0,
  double fx,
  double fy,
  double fz)
{
  const double wx[2] = { 1.0 - fx, fx };
  const double wy[2] = { 1.0 - fy, fy };
  const double wz[2] = { 1.0 - fz, fz };
  double sum = 0.0;
  bool finite = true;
  for (int dz = 0; dz < (fz > 0.0 ? 2 : 1); ++dz)
  {
    for (int dy = 0; dy < (fy > 0.0 ? 2 : 1); ++dy)
    {
      const T* line = source + (k0 + dz) * sliceStride + (j0 + dy) * ss.nx + i0;
      const double wzy = wz[dz] * wy[dy];
      for (int dx = 0; dx < (fx > 0.0 ? 2 : 1); ++dx)
      {
        const double w = wzy * wx[dx];
        const T s = line[dx];
        finite = finite && isFiniteValue(s);
        sum += w * static_cast<double>(s);
      }
    }
  }
  return finite ? static_cast<float>(sum) : std::numeric_limits<float>::quiet_NaN();
}

/// Target row `row` (y + ny z): each voxel's sample, or NaN and no overlap where it falls
/// outside the source. Returns the voxels inside.
template <typename T>
int64_t resampleRow(const T* source,
  const GridShape& ss,
  const GridShape& ts,
  const IndexMap& map,
  int64_t row,
  float* values,
  uint8_t* overlap)
{
  const double(&A)[3][3] = map.A;
  const int64_t sliceStride = ss.nx * ss.ny;
  const int64_t y = row % ts.ny;
  const int64_t z = row / ts.ny;
  double base[3];
  for (int r = 0; r < 3; ++r)
  {
    base[r] = map.c0[r] + A[r][2] * static_cast<double>(z) + A[r][1] * static_cast<double>(y);
  }
  const int64_t offset = ts.nx * row;
  int64_t count = 0;
  for (int64_t x = 0; x < ts.nx; ++x)
  {
    const double xd = static_cast<double>(x);
    int64_t i0, j0, k0;
    double fx, fy, fz;
    if (!locate(base[0] + A[0][0] * xd, ss.nx, i0, fx) ||
      !locate(base[1] + A[1][0] * xd, ss.ny, j0, fy) ||
      !locate(base[2] + A[2][0] * xd, ss.nz, k0, fz))
    {
      values[offset + x] = std::numeric_limits<float>::quiet_NaN();
      overlap[offset + x] = 0;
      continue;
    }
    ++count;
    overlap[offset + x] = 1;
    values[offset + x] = trilinearSample(source, ss, sliceStride, i0, j0, k0, fx, fy, fz);
  }
  return count;
}

} // namespace

template <typename T>
void resampleTrilinear(const T* source,
  const GridGeometry& sourceGrid,
  const GridGeometry& targetGrid,
  ResampleResult& out)
{
  checkGrid(sourceGrid, "source");
  checkGrid(targetGrid, "target");
  if (!source)
  {
    throw std::invalid_argument("InfoFusion: resampleTrilinear needs a source array.");
  }
  double inv[9];
  invert3(sourceGrid.direction, inv, "source");
  {
    double unused[9];
    invert3(targetGrid.direction, unused, "target");
  }
  const IndexMap map = targetToSourceIndex(sourceGrid, targetGrid, inv);

  const GridShape& ss = sourceGrid.shape;
  const GridShape& ts = targetGrid.shape;
  const int64_t targetCount = ts.voxelCount();
  out.values.resize(static_cast<size_t>(targetCount));
  out.overlap.resize(static_cast<size_t>(targetCount));
  float* values = out.values.data();
  uint8_t* overlap = out.overlap.data();
  const int64_t rows = ts.ny * ts.nz;
  const int64_t rowChunk = std::max<int64_t>(1, 4096 / ts.nx);
  const int chunks = parallelChunkCount(rows, rowChunk);
  std::vector<int64_t> inside(chunks, 0);

  parallelFor(
    0,
    rows,
    [&](int64_t rowBegin, int64_t rowEnd, int chunk)
    {
      int64_t count = 0;
      for (int64_t row = rowBegin; row < rowEnd; ++row)
      {
        count += resampleRow(source, ss, ts, map, row, values, overlap);
      }
      inside[chunk] = count;
    },
    rowChunk);
  int64_t total = 0;
  for (int64_t n : inside)
  {
    total += n;
  }
  out.overlapCount = total;
}

#define INFOFUSION_INSTANTIATE_RESAMPLE(T)                                                         \
  template void resampleTrilinear<T>(                                                              \
    const T*, const GridGeometry&, const GridGeometry&, ResampleResult&);
INFOFUSION_INSTANTIATE_RESAMPLE(char)
INFOFUSION_INSTANTIATE_RESAMPLE(signed char)
INFOFUSION_INSTANTIATE_RESAMPLE(unsigned char)
INFOFUSION_INSTANTIATE_RESAMPLE(short)
INFOFUSION_INSTANTIATE_RESAMPLE(unsigned short)
INFOFUSION_INSTANTIATE_RESAMPLE(int)
INFOFUSION_INSTANTIATE_RESAMPLE(unsigned int)
INFOFUSION_INSTANTIATE_RESAMPLE(long)
INFOFUSION_INSTANTIATE_RESAMPLE(unsigned long)
INFOFUSION_INSTANTIATE_RESAMPLE(long long)
INFOFUSION_INSTANTIATE_RESAMPLE(unsigned long long)
INFOFUSION_INSTANTIATE_RESAMPLE(float)
INFOFUSION_INSTANTIATE_RESAMPLE(double)
#undef INFOFUSION_INSTANTIATE_RESAMPLE

} // namespace infofusion
