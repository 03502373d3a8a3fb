// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionMeasureCache.h"

#include "BlockHistogram.h"
#include "JointHistogram.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"

#include <algorithm>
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
  switch (array->GetDataType())
  {
    vtkTemplateMacro(
      QuantizeTyped(static_cast<const VTK_TT*>(array->GetVoidPointer(0)), overlap, count, bins, out));
    default:
      error = std::string("Input ") + which + "'s array type " + array->GetDataTypeAsString() +
        " is not numeric.";
      return false;
  }
  return true;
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

bool vtkFusionMeasureCache::Key::operator==(const Key& o) const
{
  return imageA == o.imageA && imageB == o.imageB && arrayA == o.arrayA && arrayB == o.arrayB &&
    timeA == o.timeA && timeB == o.timeB && bins == o.bins;
}

bool vtkFusionMeasureCache::Prepare(
  vtkFusionInputs& inputs, int bins, const Progress& progress, std::string& error)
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

  const bool sameInputs = this->CachedBOnGridA && key.imageA == this->Current.imageA &&
    key.imageB == this->Current.imageB && key.arrayA == this->Current.arrayA &&
    key.arrayB == this->Current.arrayB && key.timeA == this->Current.timeA &&
    key.timeB == this->Current.timeB;
  if (sameInputs && key.bins == this->Current.bins)
  {
    this->LastHit = true;
  }
  else
  {
    this->LastHit = false;
    this->HasChannel = false;
    this->HasHigherOrder = false;
    if (!sameInputs)
    {
      if (!inputs.ResampleB(error))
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
    if (progress)
    {
      progress(0.1);
    }
    const uint8_t* overlap = this->CachedOverlap.empty() ? nullptr : this->CachedOverlap.data();
    try
    {
      infofusion::checkBinCount(bins);
      if (!QuantizeArray(inputs.ArrayA, overlap, bins, this->ModelA, "A", error) ||
        !QuantizeArray(this->CachedBOnGridA, overlap, bins, this->ModelB, "B", error))
      {
        this->Current = Key();
        return false;
      }
    }
    catch (const std::exception& e)
    {
      this->Current = Key();
      error = e.what();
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

bool vtkFusionMeasureCache::EnsureChannelMeasures(const Progress& progress, std::string& error)
{
  if (this->HasChannel)
  {
    return true;
  }
  try
  {
    infofusion::JointHistogram joint;
    infofusion::computeJointHistogram(this->ModelA, this->ModelB, joint);
    infofusion::computeChannelMeasures(joint, this->Channel);
    const vtkIdType n = static_cast<vtkIdType>(this->ModelA.bins.size());
    // One pass writes all four maps (each voxel's two bins are read once).
    infofusion::mapChannelMeasuresToVoxels(this->ModelA, this->ModelB, this->Channel,
      MapArray(this->ConditionalEntropyA, "CE_A", n)->GetPointer(0),
      MapArray(this->ConditionalEntropyB, "CE_B", n)->GetPointer(0),
      MapArray(this->MutualInformationA, "MI_A", n)->GetPointer(0),
      MapArray(this->MutualInformationB, "MI_B", n)->GetPointer(0));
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
  ++this->ChannelRuns;
  this->HasChannel = true;
  return true;
}

bool vtkFusionMeasureCache::EnsureHigherOrderMeasures(const Progress& progress, std::string& error)
{
  if (this->HasHigherOrder)
  {
    return true;
  }
  try
  {
    const vtkIdType n = static_cast<vtkIdType>(this->ModelA.bins.size());
    {
      infofusion::BlockHistogram histogram;
      histogram.build(this->ModelA, this->Shape);
      infofusion::computeHigherOrderMaps(this->ModelA, this->Shape, histogram,
        MapArray(this->EntropyRateA, "ER_A", n)->GetPointer(0),
        MapArray(this->ErasureEntropyA, "EE_A", n)->GetPointer(0), &this->HigherOrderA);
    }
    if (progress)
    {
      progress(0.6);
    }
    {
      infofusion::BlockHistogram histogram;
      histogram.build(this->ModelB, this->Shape);
      infofusion::computeHigherOrderMaps(this->ModelB, this->Shape, histogram,
        MapArray(this->EntropyRateB, "ER_B", n)->GetPointer(0),
        MapArray(this->ErasureEntropyB, "EE_B", n)->GetPointer(0), &this->HigherOrderB);
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("Cannot compute the higher-order measures: ") + e.what();
    return false;
  }
  if (progress)
  {
    progress(0.8);
  }
  ++this->HigherOrderRuns;
  this->HasHigherOrder = true;
  return true;
}
