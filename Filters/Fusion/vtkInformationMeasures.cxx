// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationMeasures.h"

#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

vtkStandardNewMacro(vtkInformationMeasures);

int vtkInformationMeasures::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  vtkFusionInputs inputs;
  if (!this->UpdateMeasures(inputVector, outputVector, true, this->HigherOrder, inputs))
  {
    return 0;
  }
  this->WriteModels(output, inputs, true, this->HigherOrder);
  const vtkFusionMeasureCache& cache = *this->Cache;
  vtkPointData* pd = output->GetPointData();
  pd->SetActiveScalars(inputs.ArrayA->GetName());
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
  this->UpdateProgress(1.0);
  return 1;
}

void vtkInformationMeasures::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HigherOrder: " << this->HigherOrder << "\n";
}
