// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationMeasures.h"

#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

vtkStandardNewMacro(vtkInformationMeasures);

vtkInformationMeasures::vtkInformationMeasures()
  : Cache(new vtkFusionMeasureCache)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
  // Default arrays: each input's active point scalars.
}

vtkInformationMeasures::~vtkInformationMeasures()
{
  this->SetArrayNameA(nullptr);
  this->SetArrayNameB(nullptr);
}

int vtkInformationMeasures::FillInputPortInformation(int port, vtkInformation* info)
{
  vtkFusionOutput::FillTwoImageInputs(port, info);
  return 1;
}

int vtkInformationMeasures::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return vtkFusionOutput::CopyInformationFromA(inputVector, outputVector);
}

int vtkInformationMeasures::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return vtkFusionOutput::RequestWholeInputs(inputVector);
}

int vtkInformationMeasures::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  std::string error;
  vtkFusionInputs inputs;
  if (!inputs.Gather(inputVector, this->ArrayNameA, this->ArrayNameB, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  auto progress = [this](double p) { this->UpdateProgress(p); };
  const int runsBefore =
    this->Cache->QuantizationRuns + this->Cache->ChannelRuns + this->Cache->HigherOrderRuns;
  if (!this->Cache->Prepare(inputs, this->Bins, progress, error) ||
    !this->Cache->EnsureChannelMeasures(progress, error) ||
    (this->HigherOrder && !this->Cache->EnsureHigherOrderMeasures(progress, error)))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  vtkFusionMeasureCache& cache = *this->Cache;
  if (cache.ModelA.isConstant() || cache.ModelB.isConstant())
  {
    vtkWarningMacro(<< "Input " << (cache.ModelA.isConstant() ? "A" : "B")
                    << " is constant over its valid voxels: every voxel is in bin 0 and its "
                       "measures carry no information.");
  }

  output->CopyStructure(inputs.ImageA);
  vtkPointData* pd = output->GetPointData();
  pd->Initialize();
  pd->AddArray(inputs.ArrayA);
  pd->SetActiveScalars(inputs.ArrayA->GetName());
  pd->AddArray(inputs.OutputArrayB());
  pd->AddArray(cache.ConditionalEntropyA);
  pd->AddArray(cache.ConditionalEntropyB);
  pd->AddArray(cache.MutualInformationA);
  pd->AddArray(cache.MutualInformationB);
  if (this->HigherOrder)
  {
    pd->AddArray(cache.EntropyRateA);
    pd->AddArray(cache.EntropyRateB);
    pd->AddArray(cache.ErasureEntropyA);
    pd->AddArray(cache.ErasureEntropyB);
  }

  vtkFieldData* fd = output->GetFieldData();
  fd->Initialize();
  const auto& c = cache.Channel;
  vtkFusionOutput::SetFieldValue(fd, "H_A", c.entropyA);
  vtkFusionOutput::SetFieldValue(fd, "H_B", c.entropyB);
  vtkFusionOutput::SetFieldValue(fd, "H_AB", c.jointEntropy);
  vtkFusionOutput::SetFieldValue(fd, "H_B_given_A", c.conditionalEntropyBgivenA);
  vtkFusionOutput::SetFieldValue(fd, "H_A_given_B", c.conditionalEntropyAgivenB);
  vtkFusionOutput::SetFieldValue(fd, "MI_AB", c.mutualInformation);
  if (this->HigherOrder)
  {
    vtkFusionOutput::SetFieldValue(fd, "EntropyRate_A", cache.HigherOrderA.entropyRate);
    vtkFusionOutput::SetFieldValue(fd, "EntropyRate_B", cache.HigherOrderB.entropyRate);
    vtkFusionOutput::SetFieldValue(fd, "ErasureEntropy_A", cache.HigherOrderA.erasureEntropy);
    vtkFusionOutput::SetFieldValue(fd, "ErasureEntropy_B", cache.HigherOrderB.erasureEntropy);
  }
  vtkFusionOutput::SetFieldValue(fd, "Bins", this->Bins);
  vtkFusionOutput::SetFieldString(fd, "ArrayA", inputs.ArrayA->GetName() ? inputs.ArrayA->GetName() : "");
  vtkFusionOutput::SetFieldString(fd, "ArrayB", inputs.OutputNameB().c_str());
  vtkFusionOutput::SetFieldValue(fd, "ResampledB", inputs.Resampled ? 1.0 : 0.0);
  vtkFusionOutput::SetFieldValue(fd, "OverlapFraction",
    static_cast<double>(inputs.OverlapCount) / static_cast<double>(inputs.GridA.shape.voxelCount()));
  vtkFusionOutput::SetFieldValue(fd, "MeasureCacheHit", (cache.QuantizationRuns + cache.ChannelRuns + cache.HigherOrderRuns == runsBefore) ? 1.0 : 0.0);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkInformationMeasures::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bins: " << this->Bins << "\n";
  os << indent << "HigherOrder: " << this->HigherOrder << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
