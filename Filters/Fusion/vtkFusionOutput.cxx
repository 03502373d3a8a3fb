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
#include "vtkPointData.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <cstring>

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

void RequestSinglePieces(vtkInformationVector** inputVector)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* in = inputVector[port]->GetInformationObject(0))
    {
      in->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      in->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
}

bool SameGridInformation(vtkInformationVector** inputVector)
{
  vtkInformation* a = inputVector[0]->GetInformationObject(0);
  vtkInformation* b = inputVector[1]->GetInformationObject(0);
  if (!a || !b)
  {
    return false;
  }
  auto same = [&](auto* key, int n, const double* defaults)
  {
    const bool ha = a->Has(key), hb = b->Has(key);
    double va[9], vb[9];
    for (int i = 0; i < n; ++i)
    {
      va[i] = ha ? a->Get(key)[i] : defaults[i];
      vb[i] = hb ? b->Get(key)[i] : defaults[i];
    }
    return std::equal(va, va + n, vb);
  };
  const auto whole = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
  if (!a->Has(whole) || !b->Has(whole) || !std::equal(a->Get(whole), a->Get(whole) + 6, b->Get(whole)))
  {
    return false;
  }
  const double ones[3] = { 1, 1, 1 }, zeros[3] = { 0, 0, 0 };
  const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  return same(vtkDataObject::SPACING(), 3, ones) && same(vtkDataObject::ORIGIN(), 3, zeros) &&
    same(vtkDataObject::DIRECTION(), 9, identity);
}

vtkSmartPointer<vtkDataArray> CropArray(vtkDataArray* array, const int from[6], const int to[6])
{
  vtkSmartPointer<vtkDataArray> out;
  out.TakeReference(array->NewInstance());
  out->SetName(array->GetName());
  const int components = array->GetNumberOfComponents();
  out->SetNumberOfComponents(components);
  const bool empty = to[0] > to[1] || to[2] > to[3] || to[4] > to[5];
  if (empty)
  {
    out->SetNumberOfTuples(0);
    return out;
  }
  const int64_t nx = from[1] - from[0] + 1, ny = from[3] - from[2] + 1;
  const int64_t width = to[1] - to[0] + 1;
  out->SetNumberOfTuples(width * (to[3] - to[2] + 1) * (to[5] - to[4] + 1));
  const size_t tuple = static_cast<size_t>(array->GetDataTypeSize()) * components;
  const char* src = static_cast<const char*>(array->GetVoidPointer(0));
  char* dst = static_cast<char*>(out->GetVoidPointer(0));
  for (int z = to[4]; z <= to[5]; ++z)
  {
    for (int y = to[2]; y <= to[3]; ++y)
    {
      const int64_t first = (to[0] - from[0]) + nx * ((y - from[2]) + ny * (z - from[4]));
      std::memcpy(dst, src + first * tuple, width * tuple);
      dst += width * tuple;
    }
  }
  return out;
}

vtkSmartPointer<vtkImageData> CropImage(vtkImageData* image, vtkDataArray* array, const int to[6])
{
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetSpacing(image->GetSpacing());
  out->SetOrigin(image->GetOrigin());
  out->SetDirectionMatrix(image->GetDirectionMatrix());
  out->SetExtent(const_cast<int*>(to));
  if (array)
  {
    vtkSmartPointer<vtkDataArray> cropped = CropArray(array, image->GetExtent(), to);
    out->GetPointData()->SetScalars(cropped);
  }
  return out;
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
