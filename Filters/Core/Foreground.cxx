// SPDX-License-Identifier: BSD-3-Clause
#include "Foreground.h"

#include "ParallelFor.h"
#include "Quantization.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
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
  auto at = [&](int64_t x, int64_t y, int64_t z) {
    return ((z - local[4]) * height + (y - local[2])) * width + (x - local[0]);
  };
  auto push = [&](int64_t x, int64_t y, int64_t z) {
    const int64_t v = at(x, y, z);
    if (isValidValue(values, overlap, v))
    {
      out.push_back(static_cast<double>(values[v]));
    }
  };
  const int64_t bx = box[1] - box[0], by = box[3] - box[2], bz = box[5] - box[4];
  out.reserve(out.size() + static_cast<size_t>(2 * (bx * by + by * bz + bx * bz)));
  for (int64_t z = box[4]; z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      if (rowOnBoundary(whole, y, z))
      {
        const T* row = values + at(box[0], y, z);
        const uint8_t* rowOverlap = overlap ? overlap + at(box[0], y, z) : nullptr;
        for (int64_t x = 0; x < bx; ++x)
        {
          const double value = static_cast<double>(row[x]);
          if ((!rowOverlap || rowOverlap[x]) && std::isfinite(value))
          {
            out.push_back(value);
          }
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
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Branch-free (it vectorizes): NaN compares false and +inf is excluded, so an invalid
  // voxel stays at the background level.
  parallelFor(0, count, [&](int64_t begin, int64_t end, int) {
    if (overlap)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const double value = static_cast<double>(values[v]);
        low[v] &= static_cast<uint8_t>(!((overlap[v] != 0) & (value > t) & (value < inf)));
      }
    }
    else
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const double value = static_cast<double>(values[v]);
        low[v] &= static_cast<uint8_t>(!((value > t) & (value < inf)));
      }
    }
  }, 1 << 16);
}

namespace
{
constexpr uint8_t kOpen = 1;       // at the background level, not reached yet
constexpr uint8_t kBackground = 2; // reached from the boundary

/// A run [x0, x1] of row (y + ny * z) to seed from.
struct Span
{
  int64_t row, x0, x1;
};

/// The scanline fill of one slab of z (z0 <= z < z1): each seed grows into its whole run
/// along x (contiguous memory), and the runs of the neighbouring rows that touch it are
/// seeded once per run. Rows of the slabs below and above are not touched: their spans go
/// to `down` and `up`, for the next round.
class SlabFill
{
public:
  SlabFill(uint8_t* state, const GridShape& shape, int64_t z0, int64_t z1)
    : State(state), Shape(shape), Z0(z0), Z1(z1)
  {
  }

  /// Seeds every open run of the grid's boundary that lies in the slab.
  void SeedBoundary()
  {
    const int64_t nx = this->Shape.nx, ny = this->Shape.ny;
    for (int64_t z = this->Z0; z < this->Z1; ++z)
    {
      for (int64_t y = 0; y < ny; ++y)
      {
        const int64_t row = y + ny * z;
        if (rowOnBoundary(this->Shape, y, z))
        {
          this->SeedRuns(row, 0, nx - 1);
        }
        else if (hasBoundary(nx))
        {
          this->SeedRuns(row, 0, 0);
          this->SeedRuns(row, nx - 1, nx - 1);
        }
      }
    }
  }

  void Seed(const Span& span) { this->SeedRuns(span.row, span.x0, span.x1); }

  void Run(std::vector<Span>& down, std::vector<Span>& up)
  {
    const int64_t nx = this->Shape.nx, ny = this->Shape.ny;
    while (!this->Stack.empty())
    {
      const Span s = this->Stack.back();
      this->Stack.pop_back();
      uint8_t* r = this->State + s.row * nx;
      if (r[s.x0] != kOpen)
      {
        continue;
      }
      int64_t x0 = s.x0, x1 = s.x0;
      while (x0 > 0 && r[x0 - 1] == kOpen)
      {
        --x0;
      }
      while (x1 + 1 < nx && r[x1 + 1] == kOpen)
      {
        ++x1;
      }
      std::fill(r + x0, r + x1 + 1, kBackground);
      const int64_t y = s.row % ny, z = s.row / ny;
      if (y > 0)
      {
        this->SeedRuns(s.row - 1, x0, x1);
      }
      if (y + 1 < ny)
      {
        this->SeedRuns(s.row + 1, x0, x1);
      }
      if (z > this->Z0)
      {
        this->SeedRuns(s.row - ny, x0, x1);
      }
      else if (z > 0)
      {
        down.push_back({ s.row - ny, x0, x1 });
      }
      if (z + 1 < this->Z1)
      {
        this->SeedRuns(s.row + ny, x0, x1);
      }
      else if (z + 1 < this->Shape.nz)
      {
        up.push_back({ s.row + ny, x0, x1 });
      }
    }
  }

private:
  /// One seed per open run of [x0, x1] in a row. Eight bytes at a time are skipped when
  /// none is open (most neighbour rows are already background, or tissue).
  void SeedRuns(int64_t row, int64_t x0, int64_t x1)
  {
    const uint8_t* r = this->State + row * this->Shape.nx;
    constexpr uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
    for (int64_t x = x0; x <= x1;)
    {
      if (x + 8 <= x1 + 1)
      {
        uint64_t word;
        std::memcpy(&word, r + x, sizeof word);
        const uint64_t diff = word ^ ones; // a zero byte where a byte is kOpen
        if (((diff - ones) & ~diff & highs) == 0)
        {
          x += 8;
          continue;
        }
      }
      if (r[x] == kOpen)
      {
        this->Stack.push_back({ row, x, x });
        while (x < x1 && r[x + 1] == kOpen)
        {
          ++x;
        }
      }
      ++x;
    }
  }

  uint8_t* State;
  GridShape Shape;
  int64_t Z0, Z1;
  std::vector<Span> Stack;
};
} // namespace

int64_t fillBackgroundFromBoundary(const uint8_t* low, const GridShape& shape, uint8_t* foreground)
{
  // The output buffer holds the state meanwhile: kOpen, 0 (not at the level), kBackground.
  // Each thread fills a slab of z; spans that cross into a neighbouring slab are handed
  // over after each round, until none is left. The background is the connected component
  // of the boundary whatever the order, so the result does not depend on the split.
  const int64_t n = shape.voxelCount();
  uint8_t* state = foreground;
  parallelFor(0, n, [&](int64_t begin, int64_t end, int) {
    for (int64_t v = begin; v < end; ++v)
    {
      state[v] = low[v] ? kOpen : 0; // in place when low == foreground
    }
  }, 1 << 16);
  const int slabs = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threadCount(),
    n >= (int64_t(1) << 18) ? shape.nz : 1)));
  std::vector<SlabFill> fills;
  for (int k = 0; k < slabs; ++k)
  {
    fills.emplace_back(state, shape, shape.nz * k / slabs, shape.nz * (k + 1) / slabs);
  }
  std::vector<std::vector<Span>> down(slabs), up(slabs), inbox(slabs);
  bool first = true;
  bool pending = true;
  while (pending)
  {
    parallelFor(0, slabs, [&](int64_t k0, int64_t k1, int) {
      for (int64_t k = k0; k < k1; ++k)
      {
        if (first)
        {
          fills[k].SeedBoundary();
        }
        for (const Span& span : inbox[k])
        {
          fills[k].Seed(span);
        }
        inbox[k].clear();
        fills[k].Run(down[k], up[k]);
      }
    }, 1);
    first = false;
    pending = false;
    for (int k = 0; k < slabs; ++k)
    {
      if (k > 0)
      {
        inbox[k - 1].insert(inbox[k - 1].end(), down[k].begin(), down[k].end());
      }
      if (k + 1 < slabs)
      {
        inbox[k + 1].insert(inbox[k + 1].end(), up[k].begin(), up[k].end());
      }
      down[k].clear();
      up[k].clear();
    }
    for (int k = 0; k < slabs; ++k)
    {
      pending = pending || !inbox[k].empty();
    }
  }
  // Chunk counts are integers: the total is the same for any split.
  std::vector<int64_t> counts(static_cast<size_t>(parallelChunkCount(n)), 0);
  parallelFor(0, n, [&](int64_t begin, int64_t end, int chunk) {
    int64_t c = 0;
    for (int64_t v = begin; v < end; ++v)
    {
      const uint8_t f = state[v] != kBackground ? 1 : 0;
      state[v] = f;
      c += f;
    }
    counts[static_cast<size_t>(chunk)] = c;
  });
  int64_t count = 0;
  for (int64_t c : counts)
  {
    count += c;
  }
  return count;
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
