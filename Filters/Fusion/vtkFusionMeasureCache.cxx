// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionMeasureCache.h"

#include "ParallelFor.h"

#include "BlockHistogram.h"
#include "JointHistogram.h"
#include "vtkFusionDistribution.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"

#include <algorithm>
#include <stdexcept>
#include <exception>
#include <limits>

namespace
{
vtkMTimeType TimeOf(vtkImageData* image, vtkDataArray* array)
{
  return std::max(image->GetMTime(), array->GetMTime());
}

template <typename T>
void QuantizeTyped(const T* values, const uint8_t* overlap, int64_t count, int bins,
  infofusion::QuantizedModel& out)
{
  infofusion::quantize(values, overlap, count, bins, out);
}

bool QuantizeArray(vtkDataArray* array, const uint8_t* overlap, int bins,
  infofusion::QuantizedModel& out, const char* which, std::string& error)
{
  const int64_t count = array->GetNumberOfTuples();
  try
  {
    switch (array->GetDataType())
    {
      vtkTemplateMacro(QuantizeTyped(
        static_cast<const VTK_TT*>(array->GetVoidPointer(0)), overlap, count, bins, out));
      default:
        error = std::string("Input ") + which + "'s array type " + array->GetDataTypeAsString() +
          " is not numeric.";
        return false;
    }
  }
  catch (const std::invalid_argument& e)
  {
    // The core does not know which model it quantized: name it.
    error = std::string("Input ") + which + " ('" + (array->GetName() ? array->GetName() : "") +
      "'): " + e.what();
    return false;
  }
  return true;
}

template <typename T>
void QuantizeTypedWithRange(const T* values, const uint8_t* overlap, int64_t count, int bins,
  double lo, double hi, infofusion::QuantizedModel& out)
{
  infofusion::quantizeWithRange(values, overlap, count, bins, lo, hi, out);
}

template <typename T>
void RangeTyped(const T* values, const uint8_t* overlap, int64_t count, double& lo, double& hi)
{
  if (!infofusion::validRange(values, overlap, count, lo, hi))
  {
    lo = std::numeric_limits<double>::infinity();
    hi = -std::numeric_limits<double>::infinity();
  }
}

/// The range of an array's valid voxels; (+inf, -inf) when it has none.
bool ArrayRange(vtkDataArray* array, const uint8_t* overlap, double& lo, double& hi)
{
  const int64_t count = array->GetNumberOfTuples();
  switch (array->GetDataType())
  {
    vtkTemplateMacro(RangeTyped(static_cast<const VTK_TT*>(array->GetVoidPointer(0)), overlap,
      count, lo, hi));
    default:
      return false;
  }
  return true;
}

bool QuantizeArrayWithRange(vtkDataArray* array, const uint8_t* overlap, int bins, double lo,
  double hi, infofusion::QuantizedModel& out, const char* which, std::string& error)
{
  const int64_t count = array->GetNumberOfTuples();
  switch (array->GetDataType())
  {
    vtkTemplateMacro(QuantizeTypedWithRange(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
      overlap, count, bins, lo, hi, out));
    default:
      error = std::string("Input ") + which + "'s array type " + array->GetDataTypeAsString() +
        " is not numeric.";
      return false;
  }
  return true;
}

template <typename T>
void ClearPaddingTyped(const T* values, double padding, int64_t count, uint8_t* valid)
{
  infofusion::parallelFor(0, count, [&](int64_t b, int64_t e, int) {
    for (int64_t v = b; v < e; ++v)
    {
      valid[v] = static_cast<uint8_t>(valid[v] && static_cast<double>(values[v]) != padding);
    }
  }, 1 << 16);
}

/// The valid mask of one model: `base` (or every voxel when empty) less the voxels at the
/// model's padding value (SPEC 11: padding is no reading, so the voxel counts as valid in
/// the other model only). Empty when the model has no padding: `base` serves as it is.
std::vector<uint8_t> ValidWithoutPadding(vtkDataArray* array, const std::vector<uint8_t>& base,
  const infofusion::BackgroundLevel& level)
{
  std::vector<uint8_t> valid;
  if (!array || !level.found || !level.padding)
  {
    return valid;
  }
  const int64_t count = array->GetNumberOfTuples();
  valid = base.empty() ? std::vector<uint8_t>(static_cast<size_t>(count), 1) : base;
  switch (array->GetDataType())
  {
    vtkTemplateMacro(ClearPaddingTyped(
      static_cast<const VTK_TT*>(array->GetVoidPointer(0)), level.paddingValue, count, valid.data()));
  }
  return valid;
}

/// A float map the size of the grid, reused when it already has that size (first
/// touch of fresh memory costs more than the computation).
vtkFloatArray* MapArray(vtkSmartPointer<vtkFloatArray>& map, const char* name, vtkIdType n)
{
  if (!map || map->GetNumberOfTuples() != n)
  {
    map = vtkSmartPointer<vtkFloatArray>::New();
    map->SetNumberOfTuples(n);
  }
  map->SetName(name);
  map->Modified();
  return map;
}
} // namespace

bool vtkFusionMeasureCache::Prepare(vtkFusionInputs& inputs, int bins, bool automaticForeground,
  const Progress& progress, std::string& error)
{
  vtkDataArray* arrayB = inputs.ArrayBOnGridA;
  Key key;
  key.imageA = inputs.ImageA;
  key.imageB = inputs.ImageB;
  key.arrayA = inputs.ArrayA;
  key.arrayB = arrayB;
  key.timeA = TimeOf(inputs.ImageA, inputs.ArrayA);
  key.timeB = TimeOf(inputs.ImageB, arrayB);
  key.bins = bins;
  key.automaticForeground = automaticForeground;

  const bool sameInputs = this->CachedBOnGridA && key.imageA == this->Current.imageA &&
    key.imageB == this->Current.imageB && key.arrayA == this->Current.arrayA &&
    key.arrayB == this->Current.arrayB && key.timeA == this->Current.timeA &&
    key.timeB == this->Current.timeB;
  bool miss = !(sameInputs && key.bins == this->Current.bins &&
    key.automaticForeground == this->Current.automaticForeground);
  bool foregroundChanged = !sameInputs || key.automaticForeground != this->Current.automaticForeground;
  bool changed = !sameInputs;
  vtkFusionDistribution* dist = this->Distribution;
  if (dist)
  {
    // Every rank must take the same path: one rank's miss makes all recompute.
    uint64_t flags[3] = { miss ? 1u : 0u, changed ? 1u : 0u, foregroundChanged ? 1u : 0u };
    dist->sum(flags, 3);
    miss = flags[0] > 0;
    changed = flags[1] > 0;
    foregroundChanged = flags[2] > 0;
  }
  if (miss)
  {
    this->HasChannel = false;
    this->HasEntropyRate = false;
    this->HasErasureEntropy = false;
    if (changed)
    {
      bool resampled = inputs.ResampleB(error, dist != nullptr);
      if (dist && !dist->Agree(resampled))
      {
        error = resampled ? "Another MPI rank could not resample B (see its error)." : error;
        resampled = false;
      }
      if (resampled && dist && this->GlobalOverlapCountOf(inputs) == 0)
      {
        error = "Inputs A and B do not overlap: no voxel of A lies inside B's physical extent "
                "(check their origin, spacing and direction, or register them first).";
        resampled = false;
      }
      if (!resampled)
      {
        this->Current = Key();
        this->CachedBOnGridA = nullptr;
        return false;
      }
      this->CachedBOnGridA = inputs.ArrayBOnGridA;
      this->CachedOverlap = inputs.Overlap;
      this->CachedResampled = inputs.Resampled;
      this->CachedOverlapCount = inputs.OverlapCount;
    }
    if (foregroundChanged && !this->FindForeground(inputs, automaticForeground, error))
    {
      this->Current = Key();
      return false;
    }
    if (progress)
    {
      progress(0.1);
    }
    if (!this->QuantizeModels(inputs, bins, error))
    {
      this->Current = Key();
      return false;
    }
    this->Shape = inputs.GridA.shape;
    ++this->QuantizationRuns;
    this->Current = key;
  }
  inputs.ArrayBOnGridA = this->CachedBOnGridA;
  inputs.Overlap = this->CachedOverlap;
  inputs.Resampled = this->CachedResampled;
  inputs.OverlapCount = this->CachedOverlapCount;
  return true;
}

/// The part of a model inside a box (x0 x1 y0 y1 z0 z1, half-open) of its grid.
infofusion::QuantizedModel vtkFusionMeasureCache::CropModel(
  const infofusion::QuantizedModel& model, const infofusion::GridShape& shape, const int64_t box[6])
{
  infofusion::QuantizedModel out;
  out.binCount = model.binCount;
  out.lo = model.lo;
  out.hi = model.hi;
  const int64_t width = box[1] - box[0];
  const int64_t count = width * (box[3] - box[2]) * (box[5] - box[4]);
  // A fresh vector, not resize() (see quantizeInRange in Quantization.cxx: in pvpython the
  // out-of-line resize binds to an unoptimized copy in a ParaView library).
  out.bins = std::vector<uint16_t>(static_cast<size_t>(std::max<int64_t>(count, 0)));
  uint16_t* dst = out.bins.data();
  for (int64_t z = box[4]; count > 0 && z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      const uint16_t* src = model.bins.data() + shape.index(box[0], y, z);
      std::copy(src, src + width, dst);
      dst += width;
    }
  }
  out.validCount = static_cast<int64_t>(
    out.bins.size() - std::count(out.bins.begin(), out.bins.end(), infofusion::kInvalidBin));
  return out;
}

void vtkFusionMeasureCache::SetDistribution(vtkFusionDistribution* distribution,
  const int64_t ownedBox[6], const int working[6], const int output[6])
{
  this->Distribution = distribution;
  std::fill(this->OwnedBox, this->OwnedBox + 6, 0);
  this->CropMaps = false;
  if (distribution && ownedBox)
  {
    std::copy(ownedBox, ownedBox + 6, this->OwnedBox);
  }
  if (distribution && working && output)
  {
    std::copy(working, working + 6, this->WorkingExtent);
    std::copy(output, output + 6, this->OutputExtent);
    this->CropMaps = !std::equal(working, working + 6, output);
  }
}

void vtkFusionMeasureCache::CropToOutput(vtkSmartPointer<vtkFloatArray>& map) const
{
  if (this->CropMaps && map)
  {
    map = vtkFloatArray::SafeDownCast(
      vtkFusionOutput::CropArray(map, this->WorkingExtent, this->OutputExtent));
  }
}

int64_t vtkFusionMeasureCache::GlobalOverlapCountOf(const vtkFusionInputs& inputs)
{
  const infofusion::GridShape shape = inputs.GridA.shape;
  const int64_t* box = this->OwnedBox;
  uint64_t count = 0;
  if (!this->Distribution)
  {
    return inputs.OverlapCount;
  }
  const bool empty = box[1] <= box[0] || box[3] <= box[2] || box[5] <= box[4];
  if (!empty && inputs.Overlap.empty())
  {
    count = static_cast<uint64_t>((box[1] - box[0]) * (box[3] - box[2]) * (box[5] - box[4]));
  }
  else if (!empty)
  {
    for (int64_t z = box[4]; z < box[5]; ++z)
    {
      for (int64_t y = box[2]; y < box[3]; ++y)
      {
        const uint8_t* row = inputs.Overlap.data() + shape.index(box[0], y, z);
        count += static_cast<uint64_t>(std::count(row, row + (box[1] - box[0]), uint8_t(1)));
      }
    }
  }
  this->Distribution->sum(&count, 1);
  return static_cast<int64_t>(count);
}

bool vtkFusionMeasureCache::FindForeground(
  vtkFusionInputs& inputs, bool automatic, std::string& error)
{
  this->ForegroundIsAutomatic = automatic;
  this->ForegroundFallback = false;
  this->CachedValid = this->CachedOverlap;
  this->Foreground.Mask.clear();
  if (!automatic)
  {
    this->ForegroundCount = this->GlobalOverlapCountOf(inputs);
    return true;
  }
  const infofusion::GridShape shape = inputs.GridA.shape;
  int64_t local[6] = { 0, shape.nx, 0, shape.ny, 0, shape.nz };
  int64_t owned[6] = { 0, shape.nx, 0, shape.ny, 0, shape.nz };
  infofusion::GridShape whole = shape;
  if (this->Distribution)
  {
    // Boxes in the whole grid's indices: the models cover the working extent.
    const int* w = this->Distribution->Whole;
    whole = infofusion::GridShape{ w[1] - w[0] + 1, w[3] - w[2] + 1, w[5] - w[4] + 1 };
    for (int axis = 0; axis < 3; ++axis)
    {
      const int64_t offset = this->WorkingExtent[2 * axis] - w[2 * axis];
      local[2 * axis] = offset;
      local[2 * axis + 1] = offset + (this->WorkingExtent[2 * axis + 1] - this->WorkingExtent[2 * axis] + 1);
      owned[2 * axis] = offset + this->OwnedBox[2 * axis];
      owned[2 * axis + 1] = offset + this->OwnedBox[2 * axis + 1];
    }
    if (vtkFusionDistribution::IsEmpty(this->WorkingExtent))
    {
      std::fill(local, local + 6, 0);
      std::fill(owned, owned + 6, 0);
    }
  }
  const uint8_t* overlap = this->CachedOverlap.empty() ? nullptr : this->CachedOverlap.data();
  if (!this->Foreground.Compute(inputs.ArrayA, this->CachedBOnGridA, overlap, whole, local,
        owned, this->Distribution, error))
  {
    return false;
  }
  this->ForegroundCount = this->Foreground.Count;
  std::vector<uint8_t>& valid = this->CachedValid;
  valid = this->Foreground.Mask;
  for (size_t v = 0; v < valid.size() && !this->CachedOverlap.empty(); ++v)
  {
    valid[v] = static_cast<uint8_t>(valid[v] & this->CachedOverlap[v]);
  }
  // Foreground voxels inside B's overlap, over every rank (serially with no overlap mask,
  // the fill's own count).
  uint64_t count = 0;
  const int64_t grid[6] = { 0, shape.nx, 0, shape.ny, 0, shape.nz };
  const int64_t* box = this->Distribution ? this->OwnedBox : grid;
  const bool counted = !this->Distribution && this->CachedOverlap.empty();
  count = counted ? static_cast<uint64_t>(this->Foreground.Count) : 0;
  for (int64_t z = counted ? box[5] : box[4]; z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      const uint8_t* row = valid.data() + shape.index(box[0], y, z);
      count += static_cast<uint64_t>(std::count(row, row + (box[1] - box[0]), uint8_t(1)));
    }
  }
  if (this->Distribution)
  {
    this->Distribution->sum(&count, 1);
  }
  if (count == 0)
  {
    // Nothing left to measure: every voxel counts instead, and the filter says so.
    this->ForegroundFallback = true;
    this->CachedValid = this->CachedOverlap;
    this->Foreground.Mask.clear();
    this->ForegroundIsAutomatic = false;
    this->ForegroundCount = this->GlobalOverlapCountOf(inputs);
  }
  return true;
}

bool vtkFusionMeasureCache::QuantizeModels(vtkFusionInputs& inputs, int bins, std::string& error)
{
  const uint8_t* overlap = this->CachedValid.empty() ? nullptr : this->CachedValid.data();
  // A model's padding (found by the automatic foreground on every rank alike) is not
  // valid in that model.
  std::vector<uint8_t> paddedA, paddedB;
  if (this->ForegroundIsAutomatic)
  {
    paddedA = ValidWithoutPadding(inputs.ArrayA, this->CachedValid, this->Foreground.Levels.levelA);
    paddedB =
      ValidWithoutPadding(this->CachedBOnGridA, this->CachedValid, this->Foreground.Levels.levelB);
  }
  const uint8_t* validA = paddedA.empty() ? overlap : paddedA.data();
  const uint8_t* validB = paddedB.empty() ? overlap : paddedB.data();
  try
  {
    infofusion::checkBinCount(bins);
    if (!this->Distribution)
    {
      return QuantizeArray(inputs.ArrayA, validA, bins, this->ModelA, "A", error) &&
        QuantizeArray(this->CachedBOnGridA, validB, bins, this->ModelB, "B", error);
    }
    // Distributed: every rank bins over the global range of the valid voxels.
    double lo[2], hi[2];
    const bool typed = ArrayRange(inputs.ArrayA, validA, lo[0], hi[0]) &&
      ArrayRange(this->CachedBOnGridA, validB, lo[1], hi[1]);
    if (!this->Distribution->Agree(typed))
    {
      error = "The inputs' array types are not numeric (on this or another MPI rank).";
      return false;
    }
    this->Distribution->minimum(lo, 2);
    this->Distribution->maximum(hi, 2);
    for (int m = 0; m < 2; ++m)
    {
      if (!(lo[m] <= hi[m]))
      {
        error = std::string("InfoFusion: model ") + (m == 0 ? "A" : "B") +
          " has no valid voxel on any MPI rank (every value is NaN or infinite, or outside "
          "the overlap); nothing to quantize.";
        return false;
      }
    }
    return QuantizeArrayWithRange(
             inputs.ArrayA, validA, bins, lo[0], hi[0], this->ModelA, "A", error) &&
      QuantizeArrayWithRange(
        this->CachedBOnGridA, validB, bins, lo[1], hi[1], this->ModelB, "B", error);
  }
  catch (const std::exception& e)
  {
    error = e.what();
    return false;
  }
}

bool vtkFusionMeasureCache::EnsureChannelMeasures(
  const Progress& progress, std::string& error, bool maps)
{
  if (this->HasChannel && (!maps || this->HasChannelMaps()))
  {
    return true;
  }
  try
  {
    if (!this->HasChannel)
    {
      // Kept: AUTO fits its classes to it.
      infofusion::JointHistogram& joint = this->Joint;
      if (!this->Distribution)
      {
        infofusion::computeJointHistogram(this->ModelA, this->ModelB, joint);
      }
      else
      {
        // Each rank counts the voxels it owns; the integer counts add up to the serial ones.
        infofusion::computeJointHistogram(CropModel(this->ModelA, this->Shape, this->OwnedBox),
          CropModel(this->ModelB, this->Shape, this->OwnedBox), joint);
        joint.counts.resize(static_cast<size_t>(joint.binsA) * joint.binsB, 0);
        this->Distribution->sum(joint.counts.data(), static_cast<int64_t>(joint.counts.size()));
        this->Distribution->sum(&joint.total, 1);
      }
      infofusion::computeChannelMeasures(joint, this->Channel);
      // The I2/I3 tables cost one pass over the histogram (no voxel); their maps are made
      // only when asked (EnsureSpecificInformationMaps), without this histogram.
      infofusion::computeSpecificInformations(joint, this->Channel);
      ++this->ChannelRuns;
      this->HasChannel = true;
    }
    if (maps)
    {
      this->MapChannelMeasures();
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("Cannot compute the channel measures: ") + e.what();
    return false;
  }
  if (progress)
  {
    progress(0.4);
  }
  return true;
}

void vtkFusionMeasureCache::MapChannelMeasures()
{
  const vtkIdType n = static_cast<vtkIdType>(this->ModelA.bins.size());
  // One pass writes all four maps (each voxel's two bins are read once).
  infofusion::mapChannelMeasuresToVoxels(this->ModelA, this->ModelB, this->Channel,
    MapArray(this->ConditionalEntropyA, "CE_A", n)->GetPointer(0),
    MapArray(this->ConditionalEntropyB, "CE_B", n)->GetPointer(0),
    MapArray(this->MutualInformationA, "MI_A", n)->GetPointer(0),
    MapArray(this->MutualInformationB, "MI_B", n)->GetPointer(0));
  this->CropToOutput(this->ConditionalEntropyA);
  this->CropToOutput(this->ConditionalEntropyB);
  this->CropToOutput(this->MutualInformationA);
  this->CropToOutput(this->MutualInformationB);
  this->ChannelMapsOf = this->ChannelRuns;
  ++this->ChannelMapRuns;
}

bool vtkFusionMeasureCache::EnsureSpecificInformationMaps(
  const Progress& progress, std::string& error, bool second, bool third)
{
  if (!this->HasChannel && !this->EnsureChannelMeasures(progress, error))
  {
    return false;
  }
  const bool need2 = second && !this->HasSpecificInformation2();
  const bool need3 = third && !this->HasSpecificInformation3();
  if (!need2 && !need3)
  {
    return true;
  }
  try
  {
    const vtkIdType n = static_cast<vtkIdType>(this->ModelA.bins.size());
    // One pass writes the maps asked (each voxel's two bins are read once).
    infofusion::mapSpecificInformationsToVoxels(this->ModelA, this->ModelB, this->Channel,
      need2 ? MapArray(this->SpecificInformation2A, "I2_A", n)->GetPointer(0) : nullptr,
      need2 ? MapArray(this->SpecificInformation2B, "I2_B", n)->GetPointer(0) : nullptr,
      need3 ? MapArray(this->SpecificInformation3A, "I3_A", n)->GetPointer(0) : nullptr,
      need3 ? MapArray(this->SpecificInformation3B, "I3_B", n)->GetPointer(0) : nullptr);
    if (need2)
    {
      this->CropToOutput(this->SpecificInformation2A);
      this->CropToOutput(this->SpecificInformation2B);
    }
    if (need3)
    {
      this->CropToOutput(this->SpecificInformation3A);
      this->CropToOutput(this->SpecificInformation3B);
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("Cannot compute the specific informations: ") + e.what();
    return false;
  }
  if (progress)
  {
    progress(0.5);
  }
  ++this->SpecificInformationRuns;
  if (need2)
  {
    this->SpecificInformation2Of = this->ChannelRuns;
  }
  if (need3)
  {
    this->SpecificInformation3Of = this->ChannelRuns;
  }
  return true;
}

bool vtkFusionMeasureCache::EnsureHigherOrderMeasures(
  const Progress& progress, std::string& error, bool entropyRate, bool erasureEntropy)
{
  // Serially both maps are made together (a later ER <-> EE switch then costs nothing);
  // a distributed rank may ask one only, to hold less memory at scale.
  const bool needER = entropyRate && !this->HasEntropyRate;
  const bool needEE = erasureEntropy && !this->HasErasureEntropy;
  if (!needER && !needEE)
  {
    return true;
  }
  try
  {
    const vtkIdType n = static_cast<vtkIdType>(this->ModelA.bins.size());
    struct Side
    {
      const infofusion::QuantizedModel& model;
      vtkSmartPointer<vtkFloatArray>& er;
      vtkSmartPointer<vtkFloatArray>& ee;
      const char* erName;
      const char* eeName;
      infofusion::HigherOrderGlobals& globals;
    };
    Side sides[2] = { { this->ModelA, this->EntropyRateA, this->ErasureEntropyA, "ER_A", "EE_A",
                        this->HigherOrderA },
      { this->ModelB, this->EntropyRateB, this->ErasureEntropyB, "ER_B", "EE_B",
        this->HigherOrderB } };
    for (int side = 0; side < 2; ++side)
    {
      Side& s = sides[side];
      infofusion::BlockHistogram histogram;
      histogram.build(s.model, this->Shape, this->Region(), this->Distribution);
      if (!needER && s.er)
      {
        s.er->SetName(s.erName);
      }
      if (!needEE && s.ee)
      {
        s.ee->SetName(s.eeName);
      }
      infofusion::computeHigherOrderMaps(s.model, this->Shape, histogram,
        needER ? MapArray(s.er, s.erName, n)->GetPointer(0) : nullptr,
        needEE ? MapArray(s.ee, s.eeName, n)->GetPointer(0) : nullptr, &s.globals);
      if (needER)
      {
        this->CropToOutput(s.er);
      }
      if (needEE)
      {
        this->CropToOutput(s.ee);
      }
      if (progress)
      {
        progress(side == 0 ? 0.6 : 0.8);
      }
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("Cannot compute the higher-order measures: ") + e.what();
    return false;
  }
  ++this->HigherOrderRuns;
  this->HasEntropyRate = this->HasEntropyRate || needER;
  this->HasErasureEntropy = this->HasErasureEntropy || needEE;
  return true;
}
