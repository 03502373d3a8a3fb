// SPDX-License-Identifier: BSD-3-Clause
#include "vtkIntensityQuantization.h"

#include "Quantization.h"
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

#include <exception>
#include <string>

vtkStandardNewMacro(vtkIntensityQuantization);

vtkIntensityQuantization::vtkIntensityQuantization() = default;

vtkIntensityQuantization::~vtkIntensityQuantization()
{
  this->SetArrayName(nullptr);
}

int vtkIntensityQuantization::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkDataArray* array = vtkFusionInputs::PickArray(input, this->ArrayName);
  std::string error;
  if (input && this->ArrayName && *this->ArrayName && !array)
  {
    vtkErrorMacro(<< "The input has no point array named '" << this->ArrayName << "'.");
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

  const std::string name = std::string(array->GetName() ? array->GetName() : "Scalars") + "_Bins";
  vtkNew<vtkShortArray> bins;
  bins->SetName(name.c_str());
  bins->SetNumberOfValues(n);
  short* out = bins->GetPointer(0);
  for (int64_t i = 0; i < n; ++i)
  {
    const uint16_t b = model.bins[i];
    out[i] = b == infofusion::kInvalidBin ? static_cast<short>(-1) : static_cast<short>(b);
  }
  output->ShallowCopy(input);
  output->GetPointData()->AddArray(bins);
  output->GetPointData()->SetActiveScalars(name.c_str());
  vtkFieldData* fd = output->GetFieldData();
  vtkFusionOutput::SetFieldValue(fd, "Bins", this->Bins);
  vtkFusionOutput::SetFieldValue(fd, "BinsLow", model.lo);
  vtkFusionOutput::SetFieldValue(fd, "BinsHigh", model.hi);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkIntensityQuantization::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bins: " << this->Bins << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
