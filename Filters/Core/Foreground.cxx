// SPDX-License-Identifier: BSD-3-Clause
#include "Foreground.h"

#include "ParallelFor.h"
#include "Quantization.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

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

namespace
{
/// The median of the values and 1.4826 times their median absolute deviation (the
/// vector is reordered and then holds the deviations).
void medianAndSpread(std::vector<double>& values, double& median, double& spread)
{
  median = medianOf(values);
  for (double& v : values)
  {
    v = std::fabs(v - median);
  }
  spread = 1.4826 * medianOf(values);
}
} // namespace

BackgroundLevel backgroundLevelFromFaces(std::vector<double>& faceValues, double lo, double hi)
{
  BackgroundLevel level;
  level.faceCount = static_cast<int64_t>(faceValues.size());
  level.minimum = lo;
  if (faceValues.empty() || !(lo <= hi))
  {
    return level;
  }
  const double middle = lo + (hi - lo) / 2.0;
  // Padding: a quarter or more of the faces at the model's exact minimum (a CT's -2048
  // outside its circular field of view, a resampled image's fill). The background then is
  // what the faces hold above the padding (a CT's air), when that is a narrow noise band.
  std::vector<double> aboveMinimum;
  for (double v : faceValues)
  {
    if (v > lo)
    {
      aboveMinimum.push_back(v);
    }
  }
  const size_t atMinimum = faceValues.size() - aboveMinimum.size();
  if (atMinimum > 0 && atMinimum * kPaddingFaceShare >= faceValues.size() &&
    aboveMinimum.size() * kPaddedNoiseFaceShare >= faceValues.size())
  {
    double median = 0.0, spread = 0.0;
    medianAndSpread(aboveMinimum, median, spread);
    // The range that matters starts at the faces above the padding, not at the padding.
    const double candidate = median + kBackgroundDeviations * spread;
    if (candidate < median + (hi - median) / 2.0 &&
      kBackgroundDeviations * spread <= (hi - median) * kPaddedNoiseRangeShare)
    {
      level.padding = true;
      level.paddingValue = lo;
      level.faceMedian = median;
      level.faceSpread = spread;
      level.level = candidate;
      level.found = true;
      return level;
    }
  }
  medianAndSpread(faceValues, level.faceMedian, level.faceSpread);
  level.level = level.faceMedian + kBackgroundDeviations * level.faceSpread;
  // Faces brighter than the middle of the range are tissue, not background.
  level.found = level.level < middle;
  return level;
}

namespace
{
/// The valid values of a row that lies wholly on the boundary.
template <typename T>
void appendValidRow(const T* row,
  const uint8_t* rowOverlap,
  int64_t length,
  std::vector<double>& out)
{
  for (int64_t x = 0; x < length; ++x)
  {
    const double value = static_cast<double>(row[x]);
    if ((!rowOverlap || rowOverlap[x]) && std::isfinite(value))
    {
      out.push_back(value);
    }
  }
}
} // namespace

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
        const uint8_t* rowOverlap = overlap ? overlap + at(box[0], y, z) : nullptr;
        appendValidRow(values + at(box[0], y, z), rowOverlap, bx, out);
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

namespace
{
/// The level in the values' own type, so that the comparison vectorizes on the native
/// width: for v of type T, (double(v) > level) == (v > native). Integers of up to 32 bits
/// convert to double exactly, so v > level is v > floor(level); a float v is above the
/// level exactly when it is above the largest float not above it. Other types (64-bit
/// integers) compare as doubles, as the rest of the rule does.
template <typename T>
struct NativeLevel
{
  static constexpr bool kNative =
    (std::is_integral<T>::value && sizeof(T) <= 4) || std::is_same<T, float>::value;
  enum Kind
  {
    kNoneAbove,
    kAllAbove,
    kCompare
  } kind = kCompare;
  T value{};

  explicit NativeLevel(double level)
  {
    if constexpr (std::is_integral<T>::value)
    {
      const double f = std::floor(level);
      if (!(f < static_cast<double>(std::numeric_limits<T>::max())))
      {
        this->kind = kNoneAbove; // also NaN: nothing compares above it
      }
      else if (f < static_cast<double>(std::numeric_limits<T>::lowest()))
      {
        this->kind = kAllAbove;
      }
      else
      {
        this->value = static_cast<T>(f);
      }
    }
    else
    {
      const double top = static_cast<double>(std::numeric_limits<T>::max());
      T v = level > top ? std::numeric_limits<T>::max()
        : level < -top  ? -std::numeric_limits<T>::infinity()
                        : static_cast<T>(level); // rounded to nearest
      if (static_cast<double>(v) > level)
      {
        v = std::nextafter(v, -std::numeric_limits<T>::infinity());
      }
      this->value = v;
    }
  }
};

/// low[v] &= !(valid and above t), the values compared as U.
template <typename T, typename U>
void clearAbove(const T* values, const uint8_t* overlap, int64_t begin, int64_t end, U t, uint8_t* low)
{
  constexpr bool finiteCheck = std::numeric_limits<U>::has_infinity;
  const U inf = finiteCheck ? std::numeric_limits<U>::infinity() : std::numeric_limits<U>::max();
  if (overlap)
  {
    for (int64_t v = begin; v < end; ++v)
    {
      const U value = static_cast<U>(values[v]);
      const bool above = (value > t) & (!finiteCheck | (value < inf));
      low[v] &= static_cast<uint8_t>(!((overlap[v] != 0) & above));
    }
  }
  else
  {
    for (int64_t v = begin; v < end; ++v)
    {
      const U value = static_cast<U>(values[v]);
      const bool above = (value > t) & (!finiteCheck | (value < inf));
      low[v] &= static_cast<uint8_t>(!above);
    }
  }
}

/// A level below the values' type: every valid voxel is above it, so only the voxels
/// outside the overlap stay low.
void keepOnlyOutsideOverlap(const uint8_t* overlap, int64_t count, uint8_t* low)
{
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        low[v] &= static_cast<uint8_t>(overlap ? overlap[v] == 0 : 0);
      }
    },
    1 << 16);
}
} // namespace

template <typename T>
void clearAboveBackgroundLevel(
  const T* values, const uint8_t* overlap, int64_t count, const BackgroundLevel& level, uint8_t* low)
{
  if (!level.found)
  {
    std::fill(low, low + count, uint8_t(0));
    return;
  }
  // Branch-free (it vectorizes): NaN compares false and +inf is excluded, so an invalid
  // voxel stays at the background level.
  if constexpr (NativeLevel<T>::kNative)
  {
    const NativeLevel<T> native(level.level);
    if (native.kind == NativeLevel<T>::kNoneAbove)
    {
      return;
    }
    if (native.kind == NativeLevel<T>::kAllAbove)
    {
      keepOnlyOutsideOverlap(overlap, count, low);
      return;
    }
    parallelFor(0, count, [&](int64_t begin, int64_t end, int) {
      clearAbove(values, overlap, begin, end, native.value, low);
    }, 1 << 16);
  }
  else
  {
    parallelFor(0, count, [&](int64_t begin, int64_t end, int) {
      clearAbove(values, overlap, begin, end, level.level, low);
    }, 1 << 16);
  }
}

namespace
{
/// A run of voxels at the background level, [x0, x1) of row y + ny z.
struct Run
{
  int64_t row;
  int32_t x0, x1;
};

/// The runs of nonzero bytes of one row, in order. Eight bytes at a time are skipped
/// inside long runs and long gaps (most of a row is one or the other).
void appendRuns(const uint8_t* row, int64_t rowIndex, int64_t nx, std::vector<Run>& out)
{
  constexpr uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
  auto hasZeroByte = [&](uint64_t w) { return ((w - ones) & ~w & highs) != 0; };
  int64_t x = 0;
  while (x < nx)
  {
    // The gap: skip words of zeros, then bytes.
    while (x + 8 <= nx)
    {
      uint64_t word;
      std::memcpy(&word, row + x, sizeof word);
      if (word != 0)
      {
        break;
      }
      x += 8;
    }
    while (x < nx && row[x] == 0)
    {
      ++x;
    }
    if (x == nx)
    {
      return;
    }
    const int64_t x0 = x;
    // The run: skip words without a zero byte, then bytes.
    while (x + 8 <= nx)
    {
      uint64_t word;
      std::memcpy(&word, row + x, sizeof word);
      if (hasZeroByte(word))
      {
        break;
      }
      x += 8;
    }
    while (x < nx && row[x] != 0)
    {
      ++x;
    }
    out.push_back({ rowIndex, static_cast<int32_t>(x0), static_cast<int32_t>(x) });
  }
}

/// Every row's runs (rows y + ny z in order), found in parallel: runs[first[r], first[r + 1]).
struct RowRuns
{
  std::vector<Run> runs;
  std::vector<int64_t> first;

  RowRuns(const uint8_t* low, const GridShape& shape)
  {
    const int64_t nx = shape.nx, rows = shape.ny * shape.nz;
    const int64_t minRows = std::max<int64_t>(1, (int64_t(1) << 16) / std::max<int64_t>(1, nx));
    const int chunks = parallelChunkCount(rows, minRows);
    std::vector<std::vector<Run>> parts(static_cast<size_t>(chunks));
    std::vector<int64_t> counts(static_cast<size_t>(rows));
    parallelFor(0, rows, [&](int64_t r0, int64_t r1, int chunk) {
      std::vector<Run>& part = parts[static_cast<size_t>(chunk)];
      for (int64_t r = r0; r < r1; ++r)
      {
        const size_t before = part.size();
        appendRuns(low + r * nx, r, nx, part);
        counts[static_cast<size_t>(r)] = static_cast<int64_t>(part.size() - before);
      }
    }, minRows);
    this->first.resize(static_cast<size_t>(rows) + 1);
    this->first[0] = 0;
    for (int64_t r = 0; r < rows; ++r)
    {
      this->first[static_cast<size_t>(r) + 1] = this->first[static_cast<size_t>(r)] + counts[static_cast<size_t>(r)];
    }
    this->runs.reserve(static_cast<size_t>(this->first.back()));
    for (const std::vector<Run>& part : parts)
    {
      this->runs.insert(this->runs.end(), part.begin(), part.end());
    }
  }
};

/// The search over the runs for the background: the runs on the grid's boundary, then
/// every run reached from them, two runs being neighbours when they overlap in x in rows
/// next to each other in y or z.
class BackgroundSearch
{
public:
  explicit BackgroundSearch(const RowRuns& rows)
    : runs_(rows.runs)
    , first_(rows.first)
    , reached_(rows.runs.size(), 0)
  {
  }

  /// The runs with a voxel on the boundary: every run of a row on a y or z face, and the
  /// runs at either end of the other rows.
  void reachBoundary(const GridShape& shape)
  {
    for (int64_t z = 0; z < shape.nz; ++z)
    {
      for (int64_t y = 0; y < shape.ny; ++y)
      {
        this->reachBoundaryRuns(y + shape.ny * z, rowOnBoundary(shape, y, z), shape.nx);
      }
    }
  }

  /// Every run connected to those reached so far.
  void spread(const GridShape& shape)
  {
    const int64_t ny = shape.ny, nz = shape.nz;
    while (!this->stack_.empty())
    {
      const Run run = this->runs_[static_cast<size_t>(this->stack_.back())];
      this->stack_.pop_back();
      const int64_t row = run.row, y = row % ny, z = row / ny;
      if (y > 0)
      {
        this->reachOverlapping(row - 1, run.x0, run.x1);
      }
      if (y + 1 < ny)
      {
        this->reachOverlapping(row + 1, run.x0, run.x1);
      }
      if (z > 0)
      {
        this->reachOverlapping(row - ny, run.x0, run.x1);
      }
      if (z + 1 < nz)
      {
        this->reachOverlapping(row + ny, run.x0, run.x1);
      }
    }
  }

  const std::vector<uint8_t>& reached() const { return this->reached_; }

private:
  void reach(int64_t run)
  {
    if (!this->reached_[static_cast<size_t>(run)])
    {
      this->reached_[static_cast<size_t>(run)] = 1;
      this->stack_.push_back(run);
    }
  }

  void reachBoundaryRuns(int64_t row, bool wholeRow, int64_t nx)
  {
    const int64_t end = this->first_[static_cast<size_t>(row) + 1];
    for (int64_t r = this->first_[static_cast<size_t>(row)]; r < end; ++r)
    {
      const Run& run = this->runs_[static_cast<size_t>(r)];
      if (wholeRow || (hasBoundary(nx) && (run.x0 == 0 || run.x1 == nx)))
      {
        this->reach(r);
      }
    }
  }

  /// The runs of a neighbouring row that overlap [x0, x1): from the first that ends after
  /// x0 (binary search; runs are sorted and disjoint) while they start before x1.
  void reachOverlapping(int64_t row, int32_t x0, int32_t x1)
  {
    const auto begin = this->runs_.begin() + this->first_[static_cast<size_t>(row)];
    const auto end = this->runs_.begin() + this->first_[static_cast<size_t>(row) + 1];
    auto it = std::upper_bound(begin, end, x0, [](int32_t x, const Run& r) { return x < r.x1; });
    for (; it != end && it->x0 < x1; ++it)
    {
      this->reach(it - this->runs_.begin());
    }
  }

  const std::vector<Run>& runs_;
  const std::vector<int64_t>& first_;
  std::vector<uint8_t> reached_;
  std::vector<int64_t> stack_;
};

/// Writes the foreground from the reached runs, rows in parallel; returns its voxel count.
/// Chunk counts are integers: the total is the same for any split.
int64_t writeForeground(const RowRuns& rows,
  const std::vector<uint8_t>& reached,
  const GridShape& shape,
  uint8_t* out)
{
  const int64_t nx = shape.nx;
  const int64_t rowCount = shape.ny * shape.nz;
  const std::vector<Run>& runs = rows.runs;
  const std::vector<int64_t>& first = rows.first;
  const int64_t minRows = std::max<int64_t>(1, (int64_t(1) << 16) / std::max<int64_t>(1, nx));
  std::vector<int64_t> counts(static_cast<size_t>(parallelChunkCount(rowCount, minRows)), 0);
  parallelFor(
    0,
    rowCount,
    [&](int64_t r0, int64_t r1, int chunk)
    {
      int64_t background = 0;
      std::fill(out + r0 * nx, out + r1 * nx, uint8_t(1));
      for (int64_t r = first[static_cast<size_t>(r0)]; r < first[static_cast<size_t>(r1)]; ++r)
      {
        if (reached[static_cast<size_t>(r)])
        {
          const Run& run = runs[static_cast<size_t>(r)];
          std::fill(out + run.row * nx + run.x0, out + run.row * nx + run.x1, uint8_t(0));
          background += run.x1 - run.x0;
        }
      }
      counts[static_cast<size_t>(chunk)] = (r1 - r0) * nx - background;
    },
    minRows);
  int64_t count = 0;
  for (int64_t c : counts)
  {
    count += c;
  }
  return count;
}
} // namespace

int64_t fillBackgroundFromBoundary(const uint8_t* low, const GridShape& shape, uint8_t* foreground)
{
  // The background is the connected component of the boundary through low voxels, so it
  // is found on runs rather than voxels: each row's runs of low voxels (in parallel), then
  // a search over the runs (BackgroundSearch). The component does not depend on the order
  // of the search, and the voxels are written from the runs (in parallel), so the result
  // is the same for any thread count. All of `low` is read before `foreground` is written
  // (in place is allowed).
  if (shape.voxelCount() == 0)
  {
    return 0;
  }
  const RowRuns rows(low, shape);
  BackgroundSearch search(rows);
  search.reachBoundary(shape);
  search.spread(shape);
  return writeForeground(rows, search.reached(), shape, foreground);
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


template <typename T>
void markAtBackgroundLevel(
  const T* values, const uint8_t* overlap, int64_t count, const BackgroundLevel& level, uint8_t* anyLow)
{
  if (!level.found)
  {
    return;
  }
  const double t = level.level;
  // The model's exact minimum is no reading of the background: a CT's padding, a
  // resampled MR's fill beyond its field of view, a skull-stripped image's mask.
  const double above = level.minimum;
  parallelFor(0, count, [&](int64_t begin, int64_t end, int) {
    for (int64_t v = begin; v < end; ++v)
    {
      const double value = static_cast<double>(values[v]);
      // NaN compares false: an invalid voxel is not at a level.
      anyLow[v] |= static_cast<uint8_t>((!overlap || overlap[v]) && value <= t && value > above);
    }
  }, 1 << 16);
}

namespace
{
/// One step of the rim, in place: the foreground voxels with anyLow set next to the
/// background (6-connectivity; the grid's outside is not background) are marked 2, then
/// cleared. A voxel marked in this step still counts as foreground for its neighbours, so
/// the step reads the mask as it was before it, whatever the order. The even planes run in
/// parallel, then the odd ones: no thread writes a plane another one reads.
void peelOneStep(const uint8_t* anyLow, const GridShape& shape, uint8_t* mask)
{
  const int64_t nx = shape.nx, ny = shape.ny, nz = shape.nz, plane = nx * ny;
  auto peelPlane = [&](int64_t z) {
    for (int64_t y = 0; y < ny; ++y)
    {
      const int64_t row = z * plane + y * nx;
      for (int64_t x = 0; x < nx; ++x)
      {
        const int64_t v = row + x;
        if (mask[v] && anyLow[v])
        {
          const bool touches = (x > 0 && !mask[v - 1]) || (x + 1 < nx && !mask[v + 1]) ||
            (y > 0 && !mask[v - nx]) || (y + 1 < ny && !mask[v + nx]) ||
            (z > 0 && !mask[v - plane]) || (z + 1 < nz && !mask[v + plane]);
          mask[v] = touches ? 2 : 1;
        }
      }
    }
  };
  for (int64_t parity = 0; parity < 2; ++parity)
  {
    parallelFor(0, (nz - parity + 1) / 2, [&](int64_t k0, int64_t k1, int) {
      for (int64_t k = k0; k < k1; ++k)
      {
        peelPlane(2 * k + parity);
      }
    }, 1);
  }
  const int64_t n = shape.voxelCount();
  parallelFor(0, n, [&](int64_t b, int64_t e, int) {
    for (int64_t v = b; v < e; ++v)
    {
      mask[v] = static_cast<uint8_t>(mask[v] == 1);
    }
  }, 1 << 16);
}
} // namespace

int64_t removeThinRim(const uint8_t* anyLow, const GridShape& shape, uint8_t* foreground)
{
  const int64_t n = shape.voxelCount();
  for (int step = 0; step < kRimDepth; ++step)
  {
    peelOneStep(anyLow, shape, foreground);
  }
  const int64_t minChunk = 1 << 16;
  std::vector<int64_t> counts(static_cast<size_t>(parallelChunkCount(n, minChunk)), 0);
  parallelFor(0, n, [&](int64_t b, int64_t e, int chunk) {
    int64_t count = 0;
    for (int64_t v = b; v < e; ++v)
    {
      count += foreground[v];
    }
    counts[static_cast<size_t>(chunk)] = count;
  }, minChunk);
  int64_t count = 0;
  for (int64_t c : counts)
  {
    count += c;
  }
  return count;
}

std::string ForegroundResult::describe() const
{
  std::ostringstream s;
  const BackgroundLevel* levels[2] = { &this->levelA, &this->levelB };
  for (int m = 0; m < 2; ++m)
  {
    const BackgroundLevel& l = *levels[m];
    s << (m ? "; " : "") << (m ? "B" : "A") << ": ";
    if (l.found && l.padding)
    {
      s << "background at or below " << l.level << " (padding " << l.paddingValue
        << " on the faces; the faces above it: median " << l.faceMedian << ", spread "
        << l.faceSpread << ")";
    }
    else if (l.found)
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
  if (this->filledCount >= 0)
  {
    s << "; the rim (" << kRimDepth << " steps) took " << this->filledCount - this->foregroundCount
      << " of the fill's " << this->filledCount << " foreground voxels";
  }
  return s.str();
}

#define INFOFUSION_INSTANTIATE_FOREGROUND(T)                                                       \
  template void appendFaceValues<T>(const T*, const uint8_t*, const GridShape&, const int64_t[6], \
    const int64_t[6], std::vector<double>&);                                                      \
  template void clearAboveBackgroundLevel<T>(                                                    \
    const T*, const uint8_t*, int64_t, const BackgroundLevel&, uint8_t*);                        \
  template BackgroundLevel markBackgroundLevel<T>(                                               \
    const T*, const uint8_t*, const GridShape&, uint8_t*);                                       \
  template void markAtBackgroundLevel<T>(                                                        \
    const T*, const uint8_t*, int64_t, const BackgroundLevel&, uint8_t*);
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
