// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionForeground.h"

#include "Quantization.h"
#include "vtkFusionDistribution.h"

#include "vtkDataArray.h"

#include <cstring>
#include <limits>

namespace
{
/// One model's level from the faces this rank owns, gathered over every rank.
template <typename T>
infofusion::BackgroundLevel LevelOf(const T* values, const uint8_t* overlap,
  const infofusion::GridShape& whole, const int64_t local[6], const int64_t owned[6],
  vtkFusionDistribution* dist)
{
  const int64_t count = (local[1] - local[0]) * (local[3] - local[2]) * (local[5] - local[4]);
  double range[2] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  infofusion::validRange(values, overlap, count, range[0], range[1]);
  std::vector<double> faces;
  infofusion::appendFaceValues(values, overlap, whole, local, owned, faces);
  if (dist)
  {
    dist->minimum(&range[0], 1);
    dist->maximum(&range[1], 1);
    std::vector<uint64_t> bits(faces.size());
    std::memcpy(bits.data(), faces.data(), faces.size() * sizeof(double));
    bits = dist->gather(bits);
    faces.resize(bits.size());
    std::memcpy(faces.data(), bits.data(), bits.size() * sizeof(double));
  }
  return infofusion::backgroundLevelFromFaces(faces, range[0], range[1]);
}

template <typename T>
infofusion::BackgroundLevel MarkTyped(const T* values, const uint8_t* overlap,
  const infofusion::GridShape& whole, const int64_t local[6], const int64_t owned[6],
  vtkFusionDistribution* dist, uint8_t* low, uint8_t* anyLow)
{
  const int64_t count = (local[1] - local[0]) * (local[3] - local[2]) * (local[5] - local[4]);
  const infofusion::BackgroundLevel level = LevelOf(values, overlap, whole, local, owned, dist);
  infofusion::clearAboveBackgroundLevel(values, overlap, count, level, low);
  infofusion::markAtBackgroundLevel(values, overlap, count, level, anyLow);
  return level;
}

bool Mark(vtkDataArray* array, const uint8_t* overlap, const infofusion::GridShape& whole,
  const int64_t local[6], const int64_t owned[6], vtkFusionDistribution* dist, uint8_t* low,
  uint8_t* anyLow, infofusion::BackgroundLevel& level)
{
  if (!array) // a rank with an empty extent: it still takes part in the collectives
  {
    level = MarkTyped(
      static_cast<const double*>(nullptr), overlap, whole, local, owned, dist, low, anyLow);
    return true;
  }
  switch (array->GetDataType())
  {
    vtkTemplateMacro(level = MarkTyped(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
                       overlap, whole, local, owned, dist, low, anyLow));
    default:
      return false;
  }
  return true;
}

/// Appends bits to a message, 64 to a word, the first in the lowest bit.
class BitWriter
{
public:
  explicit BitWriter(std::vector<uint64_t>& out)
    : Out(out)
  {
  }
  void Push(bool value)
  {
    this->Word |= static_cast<uint64_t>(value ? 1 : 0) << this->Bit;
    if (++this->Bit == 64)
    {
      this->Out.push_back(this->Word);
      this->Word = 0;
      this->Bit = 0;
    }
  }
  /// The last, partial word.
  void Flush()
  {
    if (this->Bit)
    {
      this->Out.push_back(this->Word);
    }
  }

private:
  std::vector<uint64_t>& Out;
  uint64_t Word = 0;
  int Bit = 0;
};

/// This rank's message: its owned box (6 words), then its voxels of `low` in that box
/// (x fastest), 64 to a word.
std::vector<uint64_t> PackOwnedMask(const std::vector<uint8_t>& low,
  const int64_t local[6],
  const int64_t owned[6])
{
  std::vector<uint64_t> message(owned, owned + 6);
  const int64_t lw = local[1] - local[0], lh = local[3] - local[2];
  BitWriter bits(message);
  for (int64_t z = owned[4]; z < owned[5]; ++z)
  {
    for (int64_t y = owned[2]; y < owned[3]; ++y)
    {
      for (int64_t x = owned[0]; x < owned[1]; ++x)
      {
        bits.Push(low[((z - local[4]) * lh + (y - local[2])) * lw + (x - local[0])] != 0);
      }
    }
  }
  bits.Flush();
  return message;
}

/// Writes the voxels of one rank's box, whose bits start at all[at], into the whole
/// grid's mask; returns the words they took.
size_t UnpackBox(const std::vector<uint64_t>& all,
  size_t at,
  const int64_t box[6],
  const infofusion::GridShape& whole,
  std::vector<uint8_t>& wholeLow)
{
  int64_t index = 0;
  for (int64_t z = box[4]; z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      for (int64_t x = box[0]; x < box[1]; ++x, ++index)
      {
        wholeLow[static_cast<size_t>(whole.index(x, y, z))] =
          static_cast<uint8_t>((all[at + index / 64] >> (index % 64)) & 1u);
      }
    }
  }
  return static_cast<size_t>((index + 63) / 64);
}

/// Every rank's owned part of `low`, on the whole grid (each rank sends its box and its
/// voxels, 64 to a word).
std::vector<uint8_t> GatherWholeMask(const std::vector<uint8_t>& low,
  const infofusion::GridShape& whole,
  const int64_t local[6],
  const int64_t owned[6],
  vtkFusionDistribution* dist)
{
  const std::vector<uint64_t> all = dist->gather(PackOwnedMask(low, local, owned));
  std::vector<uint8_t> wholeLow(static_cast<size_t>(whole.voxelCount()), 0);
  size_t at = 0;
  while (at + 6 <= all.size())
  {
    int64_t box[6];
    for (int k = 0; k < 6; ++k)
    {
      box[k] = static_cast<int64_t>(all[at + k]);
    }
    at += 6;
    at += UnpackBox(all, at, box, whole, wholeLow);
  }
  return wholeLow;
}

/// This rank's box [local) of the whole grid's mask.
void CopyLocalBox(const std::vector<uint8_t>& wholeMask,
  const infofusion::GridShape& whole,
  const int64_t local[6],
  std::vector<uint8_t>& mask)
{
  int64_t v = 0;
  for (int64_t z = local[4]; z < local[5]; ++z)
  {
    for (int64_t y = local[2]; y < local[3]; ++y)
    {
      for (int64_t x = local[0]; x < local[1]; ++x, ++v)
      {
        mask[static_cast<size_t>(v)] = wholeMask[static_cast<size_t>(whole.index(x, y, z))];
      }
    }
  }
}
} // namespace

bool vtkFusionForeground::Compute(vtkDataArray* a, vtkDataArray* b, const uint8_t* overlap,
  const infofusion::GridShape& whole, const int64_t local[6], const int64_t owned[6],
  vtkFusionDistribution* dist, std::string& error)
{
  const infofusion::GridShape shape{ local[1] - local[0], local[3] - local[2],
    local[5] - local[4] };
  const int64_t n = shape.voxelCount();
  // Serially the mask is built in place: the low voxels, then the fill.
  std::vector<uint8_t> distributedLow;
  std::vector<uint8_t>& low = dist ? distributedLow : this->Mask;
  low.assign(static_cast<size_t>(n), 1);
  std::vector<uint8_t> anyLow(static_cast<size_t>(n), 0);
  if (!Mark(a, overlap, whole, local, owned, dist, low.data(), anyLow.data(), this->Levels.levelA) ||
    !Mark(b, overlap, whole, local, owned, dist, low.data(), anyLow.data(), this->Levels.levelB))
  {
    error = "The inputs' array types are not numeric.";
    return false;
  }
  if (!dist)
  {
    this->Levels.filledCount =
      infofusion::fillBackgroundFromBoundary(low.data(), shape, this->Mask.data());
    this->Count = infofusion::removeThinRim(anyLow.data(), shape, this->Mask.data());
  }
  else
  {
    // The fill and the rim span ranks: both run on the gathered whole grid.
    // One whole-grid mask at a time besides the result (the scale run's grids are large).
    this->Mask.assign(static_cast<size_t>(n), 1);
    std::vector<uint8_t> wholeMask = GatherWholeMask(low, whole, local, owned, dist);
    this->Levels.filledCount =
      infofusion::fillBackgroundFromBoundary(wholeMask.data(), whole, wholeMask.data());
    std::vector<uint8_t>().swap(distributedLow);
    const std::vector<uint8_t> wholeAnyLow = GatherWholeMask(anyLow, whole, local, owned, dist);
    std::vector<uint8_t>().swap(anyLow);
    this->Count = infofusion::removeThinRim(wholeAnyLow.data(), whole, wholeMask.data());
    CopyLocalBox(wholeMask, whole, local, this->Mask);
  }
  this->Levels.foregroundCount = this->Count;
  return true;
}
