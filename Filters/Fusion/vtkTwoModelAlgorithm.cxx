// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTwoModelAlgorithm.h"

#include "vtkFusionDistribution.h"
#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <string>

struct vtkTwoModelAlgorithm::WorkingInputs
{
  /// The extent the models cover (this rank's output piece grown by the ghost radius).
  int Extent[6] = { 0, -1, 0, -1, 0, -1 };
  struct Crop
  {
    vtkSmartPointer<vtkImageData> Image;
    vtkImageData* From = nullptr;
    vtkDataArray* FromArray = nullptr;
    vtkMTimeType FromTime = 0;
    int Extent[6] = { 0, -1, 0, -1, 0, -1 };

    /// Re-crops only when the source, its array or the extent changed.
    vtkImageData* Update(vtkImageData* from, vtkDataArray* array, const int extent[6])
    {
      const vtkMTimeType time = std::max(from->GetMTime(), array ? array->GetMTime() : 0);
      if (!this->Image || from != this->From || array != this->FromArray ||
        time != this->FromTime || !std::equal(extent, extent + 6, this->Extent))
      {
        // An input already on the working extent is used as it is (no copy).
        const int* has = from->GetExtent();
        const bool exact = std::equal(extent, extent + 6, has) && array &&
          from->GetPointData()->GetScalars() == array;
        this->Image = exact ? vtkSmartPointer<vtkImageData>(from)
                            : vtkFusionOutput::CropImage(from, array, extent);
        this->From = from;
        this->FromArray = array;
        this->FromTime = time;
        std::copy(extent, extent + 6, this->Extent);
      }
      return this->Image;
    }
  };
  Crop A, B;
};

vtkTwoModelAlgorithm::vtkTwoModelAlgorithm()
  : Cache(new vtkFusionMeasureCache)
  , Distributed(new vtkFusionDistribution)
  , Working(new WorkingInputs)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
  // Each input's active point scalars until a name is set.
  this->SetArrayNameA(nullptr);
  this->SetArrayNameB(nullptr);
}

vtkTwoModelAlgorithm::~vtkTwoModelAlgorithm() = default;

void vtkTwoModelAlgorithm::SetArrayNameA(const char* name)
{
  vtkFusionInputs::SelectPointArray(this, 0, 0, name);
}

const char* vtkTwoModelAlgorithm::GetArrayNameA()
{
  return vtkFusionInputs::SelectedArrayName(this, 0);
}

void vtkTwoModelAlgorithm::SetArrayNameB(const char* name)
{
  vtkFusionInputs::SelectPointArray(this, 1, 1, name);
}

const char* vtkTwoModelAlgorithm::GetArrayNameB()
{
  return vtkFusionInputs::SelectedArrayName(this, 1);
}

int vtkTwoModelAlgorithm::GetQuantizationRuns() const
{
  return this->Cache->QuantizationRuns;
}

int vtkTwoModelAlgorithm::GetChannelMeasureRuns() const
{
  return this->Cache->ChannelRuns;
}

int vtkTwoModelAlgorithm::GetHigherOrderRuns() const
{
  return this->Cache->HigherOrderRuns;
}

int vtkTwoModelAlgorithm::FillInputPortInformation(int port, vtkInformation* info)
{
  vtkFusionOutput::FillTwoImageInputs(port, info);
  return 1;
}

int vtkTwoModelAlgorithm::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!vtkFusionOutput::CopyInformationFromA(inputVector, outputVector))
  {
    return 0;
  }
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkTwoModelAlgorithm::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkFusionOutput::RequestSinglePieces(inputVector);
  vtkFusionDistribution& dist = *this->Distributed;
  dist.Configure(outputVector->GetInformationObject(0));
  if (!dist.IsDistributed())
  {
    return vtkFusionOutput::RequestWholeInputs(inputVector);
  }
  int working[6];
  dist.WorkingExtent(this->GhostRadius(), working);
  const bool sameGrid = vtkFusionOutput::SameGridInformation(inputVector);
  const auto update = vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT();
  const auto whole = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
  inputVector[0]->GetInformationObject(0)->Set(update, working, 6);
  if (vtkInformation* inB = inputVector[1]->GetInformationObject(0))
  {
    // B on another grid is resampled onto A's piece: read it whole.
    if (sameGrid)
    {
      inB->Set(update, working, 6);
    }
    else if (inB->Has(whole))
    {
      inB->Set(update, inB->Get(whole), 6);
    }
  }
  return 1;
}

bool vtkTwoModelAlgorithm::OutputIsCropped() const
{
  const vtkFusionDistribution& dist = *this->Distributed;
  return dist.IsDistributed() && !std::equal(dist.Output, dist.Output + 6, this->Working->Extent);
}

void vtkTwoModelAlgorithm::OutputBox(int64_t box[6]) const
{
  vtkFusionDistribution::LocalBox(this->Working->Extent, this->Distributed->Output, box);
}

void vtkTwoModelAlgorithm::OwnedBox(int64_t box[6]) const
{
  vtkFusionDistribution::LocalBox(this->Working->Extent, this->Distributed->Owned, box);
}

vtkSmartPointer<vtkDataArray> vtkTwoModelAlgorithm::ToOutput(vtkDataArray* array) const
{
  if (!this->OutputIsCropped())
  {
    return array;
  }
  return vtkFusionOutput::CropArray(array, this->Working->Extent, this->Distributed->Output);
}

vtkSmartPointer<vtkDataArray> vtkTwoModelAlgorithm::ToOwned(vtkDataArray* array) const
{
  // The measure cache keeps a distributed rank's maps on its output piece.
  return vtkFusionOutput::CropArray(array, this->Distributed->Output, this->Distributed->Owned);
}

bool vtkTwoModelAlgorithm::UpdateMeasures(vtkInformationVector** inputVector,
  vtkInformationVector* outputVector, bool channel, bool higherOrder, vtkFusionInputs& inputs)
{
  std::string error;
  vtkFusionDistribution& dist = *this->Distributed;
  dist.Configure(outputVector->GetInformationObject(0));
  vtkFusionMeasureCache& cache = *this->Cache;
  if (!dist.IsDistributed())
  {
    cache.SetDistribution(nullptr, nullptr);
    vtkImageData *a = nullptr, *b = nullptr;
    vtkDataArray *arrayA = nullptr, *arrayB = nullptr;
    if (!this->SelectedInputs(inputVector, true, a, b, arrayA, arrayB, error) ||
      !inputs.Use(a, arrayA, b, arrayB, false, error))
    {
      vtkErrorMacro(<< error);
      return false;
    }
  }
  else
  {
    bool ok = dist.CheckOwnedTiling(error) && this->GatherWorkingInputs(inputVector, inputs, error);
    if (!dist.Agree(ok))
    {
      vtkErrorMacro(<< (ok ? std::string("Another MPI rank refused its inputs (see its error).")
                           : error));
      return false;
    }
    int64_t owned[6];
    this->OwnedBox(owned);
    cache.SetDistribution(&dist, owned, this->Working->Extent, dist.Output);
  }
  auto progress = [this](double p) { this->UpdateProgress(p); };
  this->RunsBeforeUpdate = cache.StageRuns();
  // Distributed, a stage's failure on one rank must stop every rank before the next
  // stage's collective calls: each stage is followed by an agreement.
  bool ok = cache.Prepare(
    inputs, this->Bins, this->Foreground == ForegroundAutomatic, progress, error);
  ok = dist.Agree(ok) && ok;
  if (ok && channel)
  {
    ok = cache.EnsureChannelMeasures(progress, error, this->ChannelMapsWanted);
    ok = dist.Agree(ok) && ok;
  }
  if (ok && higherOrder)
  {
    // Serially both maps (the cache serves a later ER <-> EE switch); a distributed rank
    // makes only the kind asked, as at scale each map is a large share of its memory.
    const bool both = !dist.IsDistributed();
    ok = cache.EnsureHigherOrderMeasures(progress, error,
      both || (this->HigherOrderMapsWanted & 1), both || (this->HigherOrderMapsWanted & 2));
    ok = dist.Agree(ok) && ok;
  }
  if (!ok)
  {
    vtkErrorMacro(<< (error.empty() ? std::string("Another MPI rank failed (see its error).")
                                    : error));
    return false;
  }
  if (cache.ForegroundFallback)
  {
    vtkWarningMacro(<< "Foreground 'Automatic' found no foreground voxel inside the overlap "
                       "(every voxel is at the background level of both models, or the "
                       "overlap is all background): every voxel is counted instead, as with "
                       "Foreground 'All'. ForegroundRule says so.");
  }
  if (cache.ModelA.isConstant() || cache.ModelB.isConstant())
  {
    vtkWarningMacro(<< "Input " << (cache.ModelA.isConstant() ? "A" : "B")
                    << " is constant over its valid voxels"
                    << (cache.ForegroundIsAutomatic
                           ? " (the foreground voxels inside the overlap; with Foreground "
                             "'All' every overlapping voxel counts)"
                           : "")
                    << ": every voxel is in bin 0 and its measures carry no information.");
  }
  return true;
}

bool vtkTwoModelAlgorithm::SelectedInputs(vtkInformationVector** inputVector,
  bool withArrays,
  vtkImageData*& a,
  vtkImageData*& b,
  vtkDataArray*& arrayA,
  vtkDataArray*& arrayB,
  std::string& error)
{
  a = vtkImageData::GetData(inputVector[0], 0);
  b = vtkImageData::GetData(inputVector[1], 0);
  arrayA = arrayB = nullptr;
  if (!a || !b)
  {
    error = std::string("Input ") + (a ? "B" : "A") +
      " is missing: the fusion needs two image inputs, InputA and InputB.";
    return false;
  }
  if (!withArrays)
  {
    return true;
  }
  vtkImageData* images[2] = { a, b };
  vtkDataArray** arrays[2] = { &arrayA, &arrayB };
  for (int idx = 0; idx < 2; ++idx)
  {
    if (!vtkFusionInputs::CheckArraySelection(this, idx, inputVector, error))
    {
      return false;
    }
    *arrays[idx] = vtkFusionInputs::OrFirstPointArray(
      this->GetInputArrayToProcess(idx, inputVector), this, idx, images[idx]);
    const char* name = vtkFusionInputs::SelectedArrayName(this, idx);
    if (name && *name && !*arrays[idx])
    {
      error = std::string("Input ") + (idx == 0 ? "A" : "B") + " has no point array named '" +
        name + "'.";
      return false;
    }
  }
  return true;
}

bool vtkTwoModelAlgorithm::GatherWorkingInputs(
  vtkInformationVector** inputVector, vtkFusionInputs& inputs, std::string& error)
{
  const vtkFusionDistribution& dist = *this->Distributed;
  WorkingInputs& working = *this->Working;
  dist.WorkingExtent(this->GhostRadius(), working.Extent);
  const bool empty = vtkFusionDistribution::IsEmpty(working.Extent);
  vtkImageData *a = nullptr, *b = nullptr;
  vtkDataArray *arrayA = nullptr, *arrayB = nullptr;
  if (!this->SelectedInputs(inputVector, !empty, a, b, arrayA, arrayB, error))
  {
    return false;
  }
  if (!empty &&
    (!vtkFusionInputs::CheckScalarArray(arrayA, a, "A", error) ||
      !vtkFusionInputs::CheckScalarArray(arrayB, b, "B", error)))
  {
    return false;
  }
  // A (and B on the same grid) cropped to the working extent, which the input must hold.
  auto holds = [](vtkImageData* image, const int extent[6])
  {
    const int* e = image->GetExtent();
    return e[0] <= extent[0] && e[1] >= extent[1] && e[2] <= extent[2] && e[3] >= extent[3] &&
      e[4] <= extent[4] && e[5] >= extent[5];
  };
  if (!empty && !holds(a, working.Extent))
  {
    error = "Input A does not hold this MPI rank's working extent (its source ignored the "
            "requested sub-extent).";
    return false;
  }
  const bool sameGrid = !empty && holds(b, working.Extent) &&
    vtkFusionOutput::SameGridInformation(inputVector);
  vtkImageData* workingA = working.A.Update(a, arrayA, working.Extent);
  vtkImageData* workingB = sameGrid || empty ? working.B.Update(b, arrayB, working.Extent) : b;
  return inputs.Use(workingA, empty ? nullptr : workingA->GetPointData()->GetScalars(), workingB,
    sameGrid || empty ? (empty ? nullptr : workingB->GetPointData()->GetScalars()) : arrayB, true,
    error);
}

void vtkTwoModelAlgorithm::WriteModels(
  vtkImageData* output, const vtkFusionInputs& inputs, bool channel, bool higherOrder)
{
  const vtkFusionMeasureCache& cache = *this->Cache;
  output->CopyStructure(inputs.ImageA);
  if (this->OutputIsCropped())
  {
    output->SetExtent(this->Distributed->Output);
  }
  vtkPointData* pd = output->GetPointData();
  pd->Initialize();
  pd->AddArray(this->ToOutput(inputs.ArrayA));
  vtkSmartPointer<vtkDataArray> outB = this->ToOutput(inputs.OutputArrayB());
  if (outB != inputs.ArrayBOnGridA && !this->OutputIsCropped())
  {
    // B renamed (a shallow copy, which has no information) has B's ranges, if B has them.
    vtkFusionOutput::RestoreRanges(outB, vtkFusionOutput::SaveRanges(inputs.ArrayBOnGridA));
  }
  pd->AddArray(outB);

  vtkFieldData* fd = output->GetFieldData();
  fd->Initialize();
  if (channel)
  {
    const auto& c = cache.Channel;
    vtkFusionOutput::SetFieldValue(fd, "H_A", c.entropyA);
    vtkFusionOutput::SetFieldValue(fd, "H_B", c.entropyB);
    vtkFusionOutput::SetFieldValue(fd, "H_AB", c.jointEntropy);
    vtkFusionOutput::SetFieldValue(fd, "H_B_given_A", c.conditionalEntropyBgivenA);
    vtkFusionOutput::SetFieldValue(fd, "H_A_given_B", c.conditionalEntropyAgivenB);
    vtkFusionOutput::SetFieldValue(fd, "MI_AB", c.mutualInformation);
  }
  if (higherOrder)
  {
    vtkFusionOutput::SetFieldValue(fd, "EntropyRate_A", cache.HigherOrderA.entropyRate);
    vtkFusionOutput::SetFieldValue(fd, "EntropyRate_B", cache.HigherOrderB.entropyRate);
    vtkFusionOutput::SetFieldValue(fd, "ErasureEntropy_A", cache.HigherOrderA.erasureEntropy);
    vtkFusionOutput::SetFieldValue(fd, "ErasureEntropy_B", cache.HigherOrderB.erasureEntropy);
  }
  vtkFusionOutput::SetFieldValue(fd, "Bins", this->Bins);
  vtkFusionOutput::SetFieldString(
    fd, "ArrayA", inputs.ArrayA->GetName() ? inputs.ArrayA->GetName() : "");
  vtkFusionOutput::SetFieldString(fd, "ArrayB", inputs.OutputNameB().c_str());
  vtkFusionOutput::SetFieldValue(fd, "ResampledB", inputs.Resampled ? 1.0 : 0.0);
  const vtkFusionDistribution& dist = *this->Distributed;
  const double voxels = static_cast<double>(dist.IsDistributed()
      ? vtkFusionDistribution::VoxelCount(dist.Whole)
      : inputs.GridA.shape.voxelCount());
  vtkFusionOutput::SetFieldValue(fd, "OverlapFraction",
    static_cast<double>(this->Cache->GlobalOverlapCountOf(inputs)) / voxels);
  vtkFusionOutput::SetFieldValue(
    fd, "ForegroundFraction", static_cast<double>(cache.ForegroundCount) / voxels);
  vtkFusionOutput::SetFieldString(fd, "ForegroundRule",
    cache.ForegroundIsAutomatic
      ? ("Automatic. " + cache.Foreground.Levels.describe()).c_str()
      : (cache.ForegroundFallback ? "Automatic found no foreground inside the overlap: every "
                                    "valid voxel is counted."
                                  : "All: every valid voxel is counted."));
  const int runs = cache.StageRuns();
  vtkFusionOutput::SetFieldValue(fd, "MeasureCacheHit", runs == this->RunsBeforeUpdate ? 1 : 0);
}

void vtkTwoModelAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bins: " << this->Bins << "\n";
  const char* nameA = vtkFusionInputs::SelectedArrayName(this, 0);
  const char* nameB = vtkFusionInputs::SelectedArrayName(this, 1);
  os << indent << "ArrayNameA: " << (nameA ? nameA : "(active scalars)") << "\n";
  os << indent << "ArrayNameB: " << (nameB ? nameB : "(active scalars)") << "\n";
  os << indent << "Foreground: " << (this->Foreground == ForegroundAll ? "All" : "Automatic")
     << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
