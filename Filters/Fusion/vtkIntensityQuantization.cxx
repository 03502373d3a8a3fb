// SPDX-License-Identifier: BSD-3-Clause
#include "vtkIntensityQuantization.h"

#include "ParallelFor.h"
#include "Quantization.h"
#include "vtkFusionDistribution.h"
#include "vtkFusionInputs.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkShortArray.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkIntensityQuantization);

namespace
{
void WriteBins(
  vtkImageData* output, vtkDataArray* array, const infofusion::QuantizedModel& model, int binCount)
{
  const int64_t n = array->GetNumberOfTuples();
  const std::string name = std::string(array->GetName() ? array->GetName() : "Scalars") + "_Bins";
  vtkNew<vtkShortArray> bins;
  bins->SetName(name.c_str());
  bins->SetNumberOfValues(n);
  short* out = bins->GetPointer(0);
  // The bins' range comes with the pass that writes them (ParaView's data information
  // then reads it from the array's information).
  const int chunks = infofusion::parallelChunkCount(n, 1 << 16);
  std::vector<short> lows(chunks, VTK_SHORT_MAX), highs(chunks, VTK_SHORT_MIN);
  infofusion::parallelFor(0, n, [&](int64_t begin, int64_t end, int chunk) {
    short lo = VTK_SHORT_MAX, hi = VTK_SHORT_MIN;
    for (int64_t i = begin; i < end; ++i)
    {
      const uint16_t b = model.bins[i];
      const short value = b == infofusion::kInvalidBin ? static_cast<short>(-1) : static_cast<short>(b);
      out[i] = value;
      lo = value < lo ? value : lo;
      hi = value > hi ? value : hi;
    }
    lows[chunk] = lo;
    highs[chunk] = hi;
  }, 1 << 16);
  if (n > 0 && vtkFusionOutput::RangeCachingEnabled())
  {
    const double range[2] = { static_cast<double>(*std::min_element(lows.begin(), lows.end())),
      static_cast<double>(*std::max_element(highs.begin(), highs.end())) };
    vtkFusionOutput::SetCachedRanges(bins, range, range); // shorts: the finite range is the range
  }
  output->GetPointData()->AddArray(bins);
  // The input's arrays, passed through, keep or get theirs.
  vtkFusionOutput::CacheMissingRanges(output->GetPointData());
  output->GetPointData()->SetActiveScalars(name.c_str());
  vtkFieldData* fd = output->GetFieldData();
  vtkFusionOutput::SetFieldValue(fd, "Bins", binCount);
  vtkFusionOutput::SetFieldValue(fd, "BinsLow", model.lo);
  vtkFusionOutput::SetFieldValue(fd, "BinsHigh", model.hi);
}

/// One MPI rank's piece, binned over the range of every rank's voxels. `error`: this
/// rank's refusal of its array selection, if any (reported after the ranks agree).
bool QuantizeDistributed(vtkIntensityQuantization* self,
  vtkImageData* input,
  vtkImageData* output,
  vtkDataArray* array,
  vtkFusionDistribution& dist,
  std::string error)
{
  const int bins = self->GetBins();
  const char* arrayName = self->GetArrayName();
  const bool empty = !input || input->GetNumberOfPoints() == 0;
  bool ok = error.empty() && (empty || vtkFusionInputs::CheckScalarArray(array, input, "", error));
  if (ok && !empty && arrayName && *arrayName && !array)
  {
    error = std::string("The input has no point array named '") + arrayName + "'.";
    ok = false;
  }
  double range[2] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  if (ok && !empty)
  {
    switch (array->GetDataType())
    {
      vtkTemplateMacro(infofusion::validRange(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
        nullptr, array->GetNumberOfTuples(), range[0], range[1]));
      default:
        error = std::string("Array type ") + array->GetDataTypeAsString() + " is not numeric.";
        ok = false;
    }
  }
  if (ok)
  {
    try
    {
      infofusion::checkBinCount(bins);
    }
    catch (const std::exception& e)
    {
      error = e.what();
      ok = false;
    }
  }
  if (!dist.Agree(ok))
  {
    vtkErrorWithObjectMacro(self, << (ok ? std::string("Another MPI rank refused its input "
                                                       "(see its error).")
                                          : error));
    return false;
  }
  dist.minimum(&range[0], 1);
  dist.maximum(&range[1], 1);
  if (!(range[0] <= range[1]))
  {
    vtkErrorWithObjectMacro(
      self, << "The input has no finite voxel on any MPI rank; nothing to quantize.");
    return false;
  }
  if (input)
  {
    output->ShallowCopy(input);
  }
  if (empty)
  {
    return true;
  }
  infofusion::QuantizedModel model;
  switch (array->GetDataType())
  {
    vtkTemplateMacro(infofusion::quantizeWithRange(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
      nullptr, array->GetNumberOfTuples(), bins, range[0], range[1], model));
  }
  WriteBins(output, array, model, bins);
  return true;
}
} // namespace


vtkIntensityQuantization::vtkIntensityQuantization()
{
  // The active point scalars until a name is set.
  this->SetArrayName(nullptr);
}

void vtkIntensityQuantization::SetArrayName(const char* name)
{
  vtkFusionInputs::SelectPointArray(this, 0, 0, name);
}

const char* vtkIntensityQuantization::GetArrayName()
{
  return vtkFusionInputs::SelectedArrayName(this, 0);
}

int vtkIntensityQuantization::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  std::string error;
  const bool selected = input && vtkFusionInputs::CheckArraySelection(this, 0, inputVector, error);
  vtkDataArray* array = selected ? vtkFusionInputs::OrFirstPointArray(
                                     this->GetInputArrayToProcess(0, inputVector), this, 0, input)
                                 : nullptr;
  const char* arrayName = vtkFusionInputs::SelectedArrayName(this, 0);
  // On several MPI ranks each rank bins its piece over the global range.
  vtkFusionDistribution distribution;
  distribution.Configure(outputVector->GetInformationObject(0));
  if (distribution.IsDistributed())
  {
    return QuantizeDistributed(this, input, output, array, distribution, error) ? 1 : 0;
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  if (input && arrayName && *arrayName && !array)
  {
    vtkErrorMacro(<< "The input has no point array named '" << arrayName << "'.");
    return 0;
  }
  if (!vtkFusionInputs::CheckScalarArray(array, input, "", error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  infofusion::QuantizedModel model;
  const int64_t n = array->GetNumberOfTuples();
  try
  {
    infofusion::checkBinCount(this->Bins);
    switch (array->GetDataType())
    {
      vtkTemplateMacro(infofusion::quantize(
        static_cast<const VTK_TT*>(array->GetVoidPointer(0)), nullptr, n, this->Bins, model));
      default:
        vtkErrorMacro(<< "Array type " << array->GetDataTypeAsString() << " is not numeric.");
        return 0;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(0.8);
  if (model.isConstant())
  {
    vtkWarningMacro(<< "The input is constant over its finite voxels: every voxel is in bin 0.");
  }

  output->ShallowCopy(input);
  WriteBins(output, array, model, this->Bins);
  this->UpdateProgress(1.0);
  return 1;
}


void vtkIntensityQuantization::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bins: " << this->Bins << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
