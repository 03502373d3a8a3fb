// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionOutput.h"

#include "ParallelFor.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

namespace vtkFusionOutput
{

void FillTwoImageInputs(int port, vtkInformation* info)
{
  (void)port;
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
}

int CopyInformationFromA(vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inA = inputVector[0]->GetInformationObject(0);
  vtkInformation* out = outputVector->GetInformationObject(0);
  if (!inA || !out)
  {
    return 0;
  }
  const auto sdd = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
  if (inA->Has(sdd))
  {
    out->Set(sdd, inA->Get(sdd), 6);
  }
  if (inA->Has(vtkDataObject::SPACING()))
  {
    out->Set(vtkDataObject::SPACING(), inA->Get(vtkDataObject::SPACING()), 3);
  }
  if (inA->Has(vtkDataObject::ORIGIN()))
  {
    out->Set(vtkDataObject::ORIGIN(), inA->Get(vtkDataObject::ORIGIN()), 3);
  }
  if (inA->Has(vtkDataObject::DIRECTION()))
  {
    out->Set(vtkDataObject::DIRECTION(), inA->Get(vtkDataObject::DIRECTION()), 9);
  }
  return 1;
}

int RequestWholeInputs(vtkInformationVector** inputVector)
{
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* in = inputVector[port]->GetInformationObject(0);
    if (!in)
    {
      continue;
    }
    const auto sdd = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
    if (in->Has(sdd))
    {
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), in->Get(sdd), 6);
    }
  }
  return 1;
}

void SetFieldValue(vtkFieldData* fieldData, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfValues(1);
  array->SetValue(0, value);
  fieldData->RemoveArray(name);
  fieldData->AddArray(array);
}

void SetFieldString(vtkFieldData* fieldData, const char* name, const char* value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fieldData->RemoveArray(name);
  fieldData->AddArray(array);
}

ThreadScope::ThreadScope(int threads)
  : Changed(threads > 0)
{
  if (this->Changed)
  {
    infofusion::setThreadCount(threads);
  }
}

ThreadScope::~ThreadScope()
{
  if (this->Changed)
  {
    infofusion::setThreadCount(0);
  }
}

}
