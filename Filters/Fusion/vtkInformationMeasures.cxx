// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationMeasures.h"

#include "vtkFusionDistribution.h"
#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <string>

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
  // The specific informations I2 and I3 (SPEC 11, 12): their maps are a pass of their own.
  vtkFusionMeasureCache& cache = *this->Cache;
  const int specificRunsBefore = cache.SpecificInformationRuns;
  {
    std::string error;
    bool ok =
      cache.EnsureSpecificInformationMaps([this](double p) { this->UpdateProgress(p); }, error);
    ok = this->Distribution()->Agree(ok) && ok;
    if (!ok)
    {
      vtkErrorMacro(<< (error.empty() ? std::string("Another MPI rank failed (see its error).")
                                      : error));
      return 0;
    }
  }
  this->WriteModels(output, inputs, true, this->HigherOrder);
  if (cache.SpecificInformationRuns != specificRunsBefore)
  {
    // WriteModels counts the other stages; the I2/I3 maps were computed here.
    vtkFusionOutput::SetFieldValue(output->GetFieldData(), "MeasureCacheHit", 0);
  }
  vtkPointData* pd = output->GetPointData();
  pd->SetActiveScalars(inputs.ArrayA->GetName());
  pd->AddArray(cache.ConditionalEntropyA);
  pd->AddArray(cache.ConditionalEntropyB);
  pd->AddArray(cache.MutualInformationA);
  pd->AddArray(cache.MutualInformationB);
  pd->AddArray(cache.SpecificInformation2A);
  pd->AddArray(cache.SpecificInformation2B);
  pd->AddArray(cache.SpecificInformation3A);
  pd->AddArray(cache.SpecificInformation3B);
  if (this->HigherOrder)
  {
    pd->AddArray(cache.EntropyRateA);
    pd->AddArray(cache.EntropyRateB);
    pd->AddArray(cache.ErasureEntropyA);
    pd->AddArray(cache.ErasureEntropyB);
  }
  // The maps' ranges for ParaView's data information, measured once per map computation.
  vtkFusionOutput::CacheMissingRanges(pd);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkInformationMeasures::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HigherOrder: " << this->HigherOrder << "\n";
}
