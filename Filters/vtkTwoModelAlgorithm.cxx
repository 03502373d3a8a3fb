// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTwoModelAlgorithm.h"

#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkPointData.h"

#include <string>

vtkTwoModelAlgorithm::vtkTwoModelAlgorithm()
  : Cache(new vtkFusionMeasureCache)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

vtkTwoModelAlgorithm::~vtkTwoModelAlgorithm()
{
  this->SetArrayNameA(nullptr);
  this->SetArrayNameB(nullptr);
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
  return vtkFusionOutput::CopyInformationFromA(inputVector, outputVector);
}

int vtkTwoModelAlgorithm::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return vtkFusionOutput::RequestWholeInputs(inputVector);
}

bool vtkTwoModelAlgorithm::UpdateMeasures(
  vtkInformationVector** inputVector, bool channel, bool higherOrder, vtkFusionInputs& inputs)
{
  std::string error;
  if (!inputs.Gather(inputVector, this->ArrayNameA, this->ArrayNameB, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  vtkFusionMeasureCache& cache = *this->Cache;
  auto progress = [this](double p) { this->UpdateProgress(p); };
  this->RunsBeforeUpdate = cache.QuantizationRuns + cache.ChannelRuns + cache.HigherOrderRuns;
  if (!cache.Prepare(inputs, this->Bins, progress, error) ||
    (channel && !cache.EnsureChannelMeasures(progress, error)) ||
    (higherOrder && !cache.EnsureHigherOrderMeasures(progress, error)))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  if (cache.ModelA.isConstant() || cache.ModelB.isConstant())
  {
    vtkWarningMacro(<< "Input " << (cache.ModelA.isConstant() ? "A" : "B")
                    << " is constant over its valid voxels: every voxel is in bin 0 and its "
                       "measures carry no information.");
  }
  return true;
}

void vtkTwoModelAlgorithm::WriteModels(
  vtkImageData* output, const vtkFusionInputs& inputs, bool channel, bool higherOrder)
{
  const vtkFusionMeasureCache& cache = *this->Cache;
  output->CopyStructure(inputs.ImageA);
  vtkPointData* pd = output->GetPointData();
  pd->Initialize();
  pd->AddArray(inputs.ArrayA);
  pd->AddArray(inputs.OutputArrayB());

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
  vtkFusionOutput::SetFieldValue(fd, "OverlapFraction",
    static_cast<double>(inputs.OverlapCount) /
      static_cast<double>(inputs.GridA.shape.voxelCount()));
  const int runs = cache.QuantizationRuns + cache.ChannelRuns + cache.HigherOrderRuns;
  vtkFusionOutput::SetFieldValue(fd, "MeasureCacheHit", runs == this->RunsBeforeUpdate ? 1 : 0);
}

void vtkTwoModelAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bins: " << this->Bins << "\n";
  os << indent << "ArrayNameA: " << (this->ArrayNameA ? this->ArrayNameA : "(active scalars)")
     << "\n";
  os << indent << "ArrayNameB: " << (this->ArrayNameB ? this->ArrayNameB : "(active scalars)")
     << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
