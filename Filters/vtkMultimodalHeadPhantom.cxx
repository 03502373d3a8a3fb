// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultimodalHeadPhantom.h"

#include "HeadPhantom.h"
#include "vtkFusionOutput.h"

#include "vtkDataObject.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <exception>

vtkStandardNewMacro(vtkMultimodalHeadPhantom);

namespace
{
constexpr int kCTPort = 0;
constexpr int kMRPort = 1;
}

vtkMultimodalHeadPhantom::vtkMultimodalHeadPhantom()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(2);
}

vtkMultimodalHeadPhantom::~vtkMultimodalHeadPhantom() = default;

bool vtkMultimodalHeadPhantom::CheckParameters()
{
  infofusion::HeadPhantomParameters parameters;
  parameters.nx = this->Dimensions[0];
  parameters.ny = this->Dimensions[1];
  parameters.nz = this->Dimensions[2];
  try
  {
    infofusion::checkHeadPhantomParameters(parameters);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Dimensions " << this->Dimensions[0] << " x " << this->Dimensions[1] << " x "
                  << this->Dimensions[2] << " refused: " << e.what() << ".");
    return false;
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!(std::isfinite(this->Spacing[axis]) && this->Spacing[axis] > 0.0))
    {
      vtkErrorMacro(<< "Spacing must be positive, not " << this->Spacing[0] << " "
                    << this->Spacing[1] << " " << this->Spacing[2] << ".");
      return false;
    }
  }
  return true;
}

int vtkMultimodalHeadPhantom::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  if (!this->CheckParameters())
  {
    // An empty extent, so no stale one outlives the refusal.
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    for (int port : { kCTPort, kMRPort })
    {
      outputVector->GetInformationObject(port)->Set(
        vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    }
    return 0;
  }
  const int extent[6] = {
    0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1
  };
  double origin[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    origin[axis] = -0.5 * (this->Dimensions[axis] - 1) * this->Spacing[axis];
  }
  for (int port : { kCTPort, kMRPort })
  {
    vtkInformation* info = outputVector->GetInformationObject(port);
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    info->Set(vtkDataObject::SPACING(), this->Spacing, 3);
    info->Set(vtkDataObject::ORIGIN(), origin, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
  }
  return 1;
}

int vtkMultimodalHeadPhantom::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkImageData* ctImage = vtkImageData::GetData(outputVector, kCTPort);
  vtkImageData* mrImage = vtkImageData::GetData(outputVector, kMRPort);
  if (!ctImage || !mrImage || !this->CheckParameters())
  {
    return 0;
  }
  infofusion::HeadPhantomParameters parameters;
  parameters.nx = this->Dimensions[0];
  parameters.ny = this->Dimensions[1];
  parameters.nz = this->Dimensions[2];
  parameters.seed = static_cast<uint64_t>(this->Seed);
  parameters.ctNoise = this->CTNoise;
  parameters.mrNoise = this->MRNoise;
  parameters.partialVolume = this->PartialVolume != 0;
  const vtkIdType n = static_cast<vtkIdType>(parameters.nx * parameters.ny * parameters.nz);

  vtkNew<vtkFloatArray> ct;
  ct->SetName("CT");
  ct->SetNumberOfValues(n);
  vtkNew<vtkFloatArray> mr;
  mr->SetName("MR_T1");
  mr->SetNumberOfValues(n);
  vtkNew<vtkUnsignedCharArray> label;
  label->SetName("Label");
  label->SetNumberOfValues(n);
  vtkNew<vtkFloatArray> fraction;
  fraction->SetName("LabelFraction");
  fraction->SetNumberOfValues(n);

  infofusion::HeadPhantomBuffers buffers;
  buffers.ct = ct->GetPointer(0);
  buffers.mr = mr->GetPointer(0);
  buffers.label = label->GetPointer(0);
  buffers.labelFraction = fraction->GetPointer(0);
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  try
  {
    infofusion::makeHeadPhantom(
      parameters, buffers, [this](double done) { this->UpdateProgress(done); });
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }

  double origin[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    origin[axis] = -0.5 * (this->Dimensions[axis] - 1) * this->Spacing[axis];
  }
  struct
  {
    vtkImageData* image;
    vtkFloatArray* scalars;
  } outputs[2] = { { ctImage, ct }, { mrImage, mr } };
  for (const auto& output : outputs)
  {
    output.image->Initialize();
    output.image->SetExtent(
      0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1);
    output.image->SetSpacing(this->Spacing);
    output.image->SetOrigin(origin);
    vtkPointData* pd = output.image->GetPointData();
    pd->SetScalars(output.scalars);
    pd->AddArray(label);
    pd->AddArray(fraction);
  }
  return 1;
}

void vtkMultimodalHeadPhantom::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Spacing: " << this->Spacing[0] << " " << this->Spacing[1] << " "
     << this->Spacing[2] << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "CTNoise: " << this->CTNoise << "\n";
  os << indent << "MRNoise: " << this->MRNoise << "\n";
  os << indent << "PartialVolume: " << this->PartialVolume << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
