// SPDX-License-Identifier: BSD-3-Clause
#include "Foreground.h"

#include "ParallelFor.h"
#include "Quantization.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace infofusion
{
namespace
{
template <typename T>
bool isValidValue(const T* values, const uint8_t* overlap, int64_t v)
{
  return (!overlap || overlap[v]) && std::isfinite(static_cast<double>(values[v]));
}

/// The median of a (reordered) vector: the mean of the two middle values when even.
double medianOf(std::vector<double>& values)
{
  const size_t n = values.size();
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), middle, values.end());
  const double upper = *middle;
  if (n % 2 == 1)
  {
    return upper;
  }
  const double lower = *std::max_element(values.begin(), middle);
  return lower + (upper - lower) / 2.0;
}

bool hasBoundary(int64_t n)
{
  return n > 1;
}

/// True when every voxel of row (y, z) lies on the boundary.
bool rowOnBoundary(const GridShape& shape, int64_t y, int64_t z)
{
  return (hasBoundary(shape.ny) && (y == 0 || y == shape.ny - 1)) ||
    (hasBoundary(shape.nz) && (z == 0 || z == shape.nz - 1));
}
} // namespace

BackgroundLevel backgroundLevelFromFaces(std::vector<double>& faceValues, double lo, double hi)
{
  BackgroundLevel level;
  level.faceCount = static_cast<int64_t>(faceValues.size());
  if (faceValues.empty() || !(lo <= hi))
  {
    return level;
  }
  level.faceMedian = medianOf(faceValues);
  for (double& v : faceValues)
  {
    v = std::fabs(v - level.faceMedian);
  }
  level.faceSpread = 1.4826 * medianOf(faceValues);
  level.level = level.faceMedian + kBackgroundDeviations * level.faceSpread;
  // Faces brighter than the middle of the range are tissue, not background.
  level.found = level.level < lo + (hi - lo) / 2.0;
  return level;
}

template <typename T>
void appendFaceValues(const T* values, const uint8_t* overlap, const GridShape& whole,
  const int64_t local[6], const int64_t box[6], std::vector<double>& out)
{
  if (box[1] <= box[0] || box[3] <= box[2] || box[5] <= box[4])
  {
    return;
  }
  const int64_t width = local[1] - local[0];
  const int64_t height = local[3] - local[2];
  auto push = [&](int64_t x, int64_t y, int64_t z) {
    const int64_t v = ((z - local[4]) * height + (y - local[2])) * width + (x - local[0]);
    if (isValidValue(values, overlap, v))
    {
      out.push_back(static_cast<double>(values[v]));
    }
  };
  for (int64_t z = box[4]; z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      if (rowOnBoundary(whole, y, z))
      {
        for (int64_t x = box[0]; x < box[1]; ++x)
        {
          push(x, y, z);
        }
        continue;
      }
      // Inside a row only its two ends lie on the boundary.
      if (hasBoundary(whole.nx) && box[0] == 0)
      {
        push(0, y, z);
      }
      if (hasBoundary(whole.nx) && box[1] == whole.nx)
      {
        push(whole.nx - 1, y, z);
      }
    }
  }
}

template <typename T>
void clearAboveBackgroundLevel(
  const T* values, const uint8_t* overlap, int64_t count, const BackgroundLevel& level, uint8_t* low)
{
  if (!level.found)
  {
    std::fill(low, low + count, uint8_t(0));
    return;
  }
  const double t = level.level;
  parallelFor(0, count, [&](int64_t begin, int64_t end, int) {
    for (int64_t v = begin; v < end; ++v)
    {
      const double value = static_cast<double>(values[v]);
      // NaN compares false: an invalid voxel stays at the background level.
      if ((!overlap || overlap[v]) && value > t && std::isfinite(value))
      {
        low[v] = 0;
      }
    }
  });
}

int64_t fillBackgroundFromBoundary(const uint8_t* low, const GridShape& shape, uint8_t* foreground)
{
  const int64_t n = shape.voxelCount();
  std::fill(foreground, foreground + n, uint8_t(1));
  std::vector<int64_t> stack;
  auto seed = [&](int64_t v) {
    if (low[v] && foreground[v])
    {
      foreground[v] = 0;
      stack.push_back(v);
    }
  };
  for (int64_t z = 0; z < shape.nz; ++z)
  {
    for (int64_t y = 0; y < shape.ny; ++y)
    {
      const int64_t row = shape.index(0, y, z);
      if (rowOnBoundary(shape, y, z))
      {
        for (int64_t x = 0; x < shape.nx; ++x)
        {
          seed(row + x);
        }
      }
      else if (hasBoundary(shape.nx))
      {
        seed(row);
        seed(row + shape.nx - 1);
      }
    }
  }
  const int64_t sx = 1, sy = shape.nx, sz = shape.nx * shape.ny;
  while (!stack.empty())
  {
    const int64_t v = stack.back();
    stack.pop_back();
    const int64_t x = v % shape.nx;
    const int64_t y = (v / sy) % shape.ny;
    const int64_t z = v / sz;
    if (x > 0) seed(v - sx);
    if (x + 1 < shape.nx) seed(v + sx);
    if (y > 0) seed(v - sy);
    if (y + 1 < shape.ny) seed(v + sy);
    if (z > 0) seed(v - sz);
    if (z + 1 < shape.nz) seed(v + sz);
  }
  return static_cast<int64_t>(std::count(foreground, foreground + n, uint8_t(1)));
}

template <typename T>
BackgroundLevel markBackgroundLevel(
  const T* values, const uint8_t* overlap, const GridShape& shape, uint8_t* low)
{
  const int64_t count = shape.voxelCount();
  double lo = 0.0, hi = -1.0;
  std::vector<double> faces;
  const int64_t box[6] = { 0, shape.nx, 0, shape.ny, 0, shape.nz };
  if (validRange(values, overlap, count, lo, hi))
  {
    appendFaceValues(values, overlap, shape, box, box, faces);
  }
  const BackgroundLevel level = backgroundLevelFromFaces(faces, lo, hi);
  clearAboveBackgroundLevel(values, overlap, count, level, low);
  return level;
}

std::string ForegroundResult::describe() const
{
  std::ostringstream s;
  const BackgroundLevel* levels[2] = { &this->levelA, &this->levelB };
  for (int m = 0; m < 2; ++m)
  {
    const BackgroundLevel& l = *levels[m];
    s << (m ? "; " : "") << (m ? "B" : "A") << ": ";
    if (l.found)
    {
      s << "background at or below " << l.level << " (faces: median " << l.faceMedian
        << ", spread " << l.faceSpread << ")";
    }
    else if (l.faceCount == 0)
    {
      s << "no background (no valid voxel on the grid's faces)";
    }
    else
    {
      s << "no background (the faces, median " << l.faceMedian
        << ", are not darker than the middle of the range)";
    }
  }
  return s.str();
}

#define INFOFUSION_INSTANTIATE_FOREGROUND(T)                                                       \
  template void appendFaceValues<T>(const T*, const uint8_t*, const GridShape&, const int64_t[6], \
    const int64_t[6], std::vector<double>&);                                                      \
  template void clearAboveBackgroundLevel<T>(                                                    \
    const T*, const uint8_t*, int64_t, const BackgroundLevel&, uint8_t*);                        \
  template BackgroundLevel markBackgroundLevel<T>(                                               \
    const T*, const uint8_t*, const GridShape&, uint8_t*);
INFOFUSION_INSTANTIATE_FOREGROUND(char)
INFOFUSION_INSTANTIATE_FOREGROUND(signed char)
INFOFUSION_INSTANTIATE_FOREGROUND(unsigned char)
INFOFUSION_INSTANTIATE_FOREGROUND(short)
INFOFUSION_INSTANTIATE_FOREGROUND(unsigned short)
INFOFUSION_INSTANTIATE_FOREGROUND(int)
INFOFUSION_INSTANTIATE_FOREGROUND(unsigned int)
INFOFUSION_INSTANTIATE_FOREGROUND(long)
INFOFUSION_INSTANTIATE_FOREGROUND(unsigned long)
INFOFUSION_INSTANTIATE_FOREGROUND(long long)
INFOFUSION_INSTANTIATE_FOREGROUND(unsigned long long)
INFOFUSION_INSTANTIATE_FOREGROUND(float)
INFOFUSION_INSTANTIATE_FOREGROUND(double)
#undef INFOFUSION_INSTANTIATE_FOREGROUND

} // namespace infofusion
