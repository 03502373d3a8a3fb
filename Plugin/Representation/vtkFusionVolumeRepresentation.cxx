// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionVolumeRepresentation.h"

#include "vtkAbstractArray.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFusionVolumeMapper.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVariant.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

namespace
{
/// A string of the field data (InformationFusion stores "ArrayA"/"ArrayB" as a
/// vtkStringArray); "" when absent.
std::string FieldString(vtkDataObject* data, const char* name)
{
  vtkFieldData* fd = data ? data->GetFieldData() : nullptr;
  vtkAbstractArray* array = fd ? fd->GetAbstractArray(name) : nullptr;
  if (!array || array->GetNumberOfValues() < 1)
  {
    return std::string();
  }
  return array->GetVariantValue(0).ToString();
}

bool IsSet(const char* name)
{
  return name != nullptr && name[0] != '\0';
}

/// The range a model's default transfer functions span: over all ranks when `global` is
/// set (lo <= hi), else the array's own; [lo, lo + 1] when empty or not finite.
void DefaultRange(const double global[2], vtkDataArray* array, double range[2])
{
  range[0] = 0.0;
  range[1] = 1.0;
  if (global[0] <= global[1])
  {
    range[0] = global[0]; // distributed: the model's range over all ranks
    range[1] = global[1];
  }
  else if (array)
  {
    array->GetRange(range, 0);
  }
  if (!(std::isfinite(range[0]) && std::isfinite(range[1])) || range[1] <= range[0])
  {
    range[1] = range[0] + 1.0;
  }
}

/// The documented defaults over `range`: a grey ramp from black to white and an opacity
/// rising linearly from 0 to 1. Rebuilt only when the range changes (`built`), so the
/// mapper's classification tables stay valid between renders.
void FillDefaultRamps(
  const double range[2], double built[2], vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity)
{
  if (range[0] == built[0] && range[1] == built[1])
  {
    return;
  }
  built[0] = range[0];
  built[1] = range[1];
  color->RemoveAllPoints();
  color->AddRGBPoint(range[0], 0.0, 0.0, 0.0);
  color->AddRGBPoint(range[1], 1.0, 1.0, 1.0);
  opacity->RemoveAllPoints();
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 1.0);
}
}

vtkStandardNewMacro(vtkFusionVolumeRepresentation);

//----------------------------------------------------------------------------
vtkFusionVolumeRepresentation::vtkFusionVolumeRepresentation()
{
  vtkNew<vtkFusionVolumeMapper> mapper;
  // ParaView's box crops to the sub-volume inside it (vtkSmartVolumeMapper's default too).
  mapper->SetCroppingRegionFlags(VTK_CROP_SUBVOLUME);
  this->FusionMapper = mapper;
  this->VolumeMapper = mapper;
}

//----------------------------------------------------------------------------
vtkFusionVolumeRepresentation::~vtkFusionVolumeRepresentation() = default;

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetArrayNameA(const char* name)
{
  const vtkMTimeType before = this->FusionMapper->GetMTime();
  this->FusionMapper->SetArrayNameA(IsSet(name) ? name : nullptr);
  if (this->FusionMapper->GetMTime() != before)
  {
    this->MarkModified(); // A's range over all ranks is computed in RequestData
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetArrayNameB(const char* name)
{
  const vtkMTimeType before = this->FusionMapper->GetMTime();
  this->FusionMapper->SetArrayNameB(IsSet(name) ? name : nullptr);
  if (this->FusionMapper->GetMTime() != before)
  {
    this->MarkModified();
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetWeightArrayName(const char* name)
{
  this->FusionMapper->SetWeightArrayName(IsSet(name) ? name : "Source");
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetColorMode(int mode)
{
  if (mode < vtkFusionVolumeMapper::TRANSFER_FUNCTIONS || mode > vtkFusionVolumeMapper::GREY)
  {
    vtkErrorMacro(
      "FusionColorMode must be 0 (transfer functions), 1 (red-green) or 2 (grey), not " << mode);
    return;
  }
  this->FusionMapper->SetColorMode(mode);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetRenderPath(int path)
{
  if (path != vtkFusionVolumeMapper::CPU_PATH && path != vtkFusionVolumeMapper::GPU_PATH)
  {
    vtkErrorMacro("FusionRenderPath must be 0 (CPU) or 1 (GPU), not " << path);
    return;
  }
  this->FusionMapper->SetRenderPath(path);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetColor(vtkColorTransferFunction* lut)
{
  this->LookupTableA = lut;
  if (!this->UsingDefaultsA)
  {
    this->Superclass::SetColor(lut);
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetScalarOpacity(vtkPiecewiseFunction* pwf)
{
  this->ScalarOpacityFunctionA = pwf;
  if (!this->UsingDefaultsA)
  {
    this->Superclass::SetScalarOpacity(pwf);
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetLookupTableB(vtkColorTransferFunction* lut)
{
  this->LookupTableB = lut;
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetScalarOpacityFunctionB(vtkPiecewiseFunction* pwf)
{
  this->ScalarOpacityFunctionB = pwf;
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetSampleDistance(double distance)
{
  this->FusionMapper->SetSampleDistance(distance);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetImageSampleDistance(int pixels)
{
  this->FusionMapper->SetImageSampleDistance(pixels);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetInteractiveImageSampleDistance(int pixels)
{
  this->FusionMapper->SetInteractiveImageSampleDistance(pixels);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetInteractiveSampleDistanceFactor(double factor)
{
  this->FusionMapper->SetInteractiveSampleDistanceFactor(factor);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetInteractiveUpdateRateThreshold(double rate)
{
  this->FusionMapper->SetInteractiveUpdateRateThreshold(rate);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetForceInteractive(bool force)
{
  this->FusionMapper->SetForceInteractive(force);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetInteractiveFrameRate(double rate)
{
  this->FusionMapper->SetInteractiveFrameRate(rate);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetInteractiveCoarseLevel(bool coarse)
{
  this->FusionMapper->SetInteractiveCoarseLevel(coarse);
}

//----------------------------------------------------------------------------
double vtkFusionVolumeRepresentation::GetLastImageSampleDistance()
{
  return this->FusionMapper->GetLastImageSampleDistance();
}

//----------------------------------------------------------------------------
int vtkFusionVolumeRepresentation::GetLastUsedCoarseLevel()
{
  return this->FusionMapper->GetLastUsedCoarseLevel() ? 1 : 0;
}

//----------------------------------------------------------------------------
int vtkFusionVolumeRepresentation::GetLastUsedGPU()
{
  return this->FusionMapper->GetLastUsedGPU() ? 1 : 0;
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetJittering(bool jitter)
{
  this->FusionMapper->SetJittering(jitter);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->FusionMapper->SetNumberOfThreads(threads);
}

//----------------------------------------------------------------------------
vtkIdType vtkFusionVolumeRepresentation::GetLastRayCount()
{
  return this->FusionMapper->GetLastRayCount();
}

//----------------------------------------------------------------------------
vtkIdType vtkFusionVolumeRepresentation::GetLastHitRayCount()
{
  return this->FusionMapper->GetLastHitRayCount();
}

//----------------------------------------------------------------------------
double vtkFusionVolumeRepresentation::GetLastRayCastSeconds()
{
  return this->FusionMapper->GetLastRayCastSeconds();
}

//----------------------------------------------------------------------------
int vtkFusionVolumeRepresentation::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  this->InputIsImage = true;
  vtkImageData* image = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  // Collective: every rank comes here, also those without data or with a wrong input.
  this->ComputeGlobalRanges(image);
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (input && !vtkImageData::SafeDownCast(input))
    {
      // The superclass would hand a rectilinear grid or a composite dataset to a mapper
      // that reads one image: refuse it here, once, instead of at every render.
      vtkErrorMacro("Fusion Volume renders one vtkImageData holding models A and B and the "
                    "weight (InformationFusion's output), not a "
        << input->GetClassName() << "; nothing is drawn.");
      this->InputIsImage = false;
      this->Cache = vtkSmartPointer<vtkPartitionedDataSet>::New();
      this->VolumeMapper->RemoveAllInputs();
      this->Actor->SetEnableLOD(1);
      vtkMath::UninitializeBounds(this->DataBounds);
      this->DataSize = 0;
      return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
    }
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//----------------------------------------------------------------------------
namespace
{
/// The finite range of a one-component array with values; false when it has none.
bool FiniteScalarRange(vtkDataArray* array, double range[2])
{
  if (!array || array->GetNumberOfComponents() != 1 || array->GetNumberOfTuples() == 0)
  {
    return false;
  }
  array->GetFiniteRange(range, 0);
  return range[0] <= range[1];
}
} // namespace

void vtkFusionVolumeRepresentation::ComputeGlobalRanges(vtkImageData* image)
{
  this->GlobalRangeA[0] = this->GlobalRangeB[0] = 1.0;
  this->GlobalRangeA[1] = this->GlobalRangeB[1] = 0.0;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (!controller || controller->GetNumberOfProcesses() < 2)
  {
    return; // one process: the mapper's own ranges are the whole image's
  }
  // min A, min B, -max A, -max B; +inf where a rank has no such array (or no points).
  double local[4] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (image && image->GetNumberOfPoints() > 0)
  {
    const char* mapperNames[2] = { this->FusionMapper->GetArrayNameA(),
      this->FusionMapper->GetArrayNameB() };
    const char* keys[2] = { "ArrayA", "ArrayB" };
    for (int c = 0; c < 2; ++c)
    {
      const std::string name = IsSet(mapperNames[c]) ? std::string(mapperNames[c])
                                                     : FieldString(image, keys[c]);
      vtkDataArray* array = name.empty() ? nullptr : image->GetPointData()->GetArray(name.c_str());
      double range[2];
      if (FiniteScalarRange(array, range))
      {
        local[c] = range[0];
        local[2 + c] = -range[1];
      }
    }
  }
  double global[4];
  controller->AllReduce(local, global, 4, vtkCommunicator::MIN_OP);
  if (global[0] <= -global[2])
  {
    this->GlobalRangeA[0] = global[0];
    this->GlobalRangeA[1] = -global[2];
  }
  if (global[1] <= -global[3])
  {
    this->GlobalRangeB[0] = global[1];
    this->GlobalRangeB[1] = -global[3];
  }
}

//----------------------------------------------------------------------------
std::string vtkFusionVolumeRepresentation::ResolveArrayNameB() const
{
  if (IsSet(this->FusionMapper->GetArrayNameB()))
  {
    return this->FusionMapper->GetArrayNameB();
  }
  return FieldString(this->FusionMapper->GetInputDataObject(0, 0), "ArrayB");
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::UpdateTransferFunctionsB()
{
  if (!this->LookupTableB || !this->ScalarOpacityFunctionB)
  {
    auto image = vtkImageData::SafeDownCast(this->FusionMapper->GetInputDataObject(0, 0));
    const std::string nameB = this->ResolveArrayNameB();
    vtkDataArray* arrayB =
      image && !nameB.empty() ? image->GetPointData()->GetArray(nameB.c_str()) : nullptr;
    double range[2];
    DefaultRange(this->GlobalRangeB, arrayB, range);
    FillDefaultRamps(range, this->DefaultRangeB, this->DefaultLookupTableB, this->DefaultOpacityB);
  }

  vtkColorTransferFunction* color =
    this->LookupTableB ? this->LookupTableB.Get() : this->DefaultLookupTableB.Get();
  vtkPiecewiseFunction* opacity =
    this->ScalarOpacityFunctionB ? this->ScalarOpacityFunctionB.Get() : this->DefaultOpacityB.Get();
  if (this->Property->GetRGBTransferFunction(1) != color)
  {
    this->Property->SetColor(1, color);
  }
  if (this->Property->GetScalarOpacity(1) != opacity)
  {
    this->Property->SetScalarOpacity(1, opacity);
  }
  // One unit distance for both models: ParaView's property sets component 0's.
  const double unit = this->Property->GetScalarOpacityUnitDistance(0);
  if (this->Property->GetScalarOpacityUnitDistance(1) != unit)
  {
    this->Property->SetScalarOpacityUnitDistance(1, unit);
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::UpdateTransferFunctionsA(bool colored)
{
  if (colored)
  {
    if (this->UsingDefaultsA)
    {
      // ParaView's transfer functions again (those set while the defaults stood in, too).
      this->UsingDefaultsA = false;
      this->Superclass::SetColor(this->LookupTableA);
      this->Superclass::SetScalarOpacity(this->ScalarOpacityFunctionA);
    }
    return;
  }
  auto image = vtkImageData::SafeDownCast(this->FusionMapper->GetInputDataObject(0, 0));
  const std::string nameA = IsSet(this->FusionMapper->GetArrayNameA())
    ? std::string(this->FusionMapper->GetArrayNameA())
    : FieldString(image, "ArrayA");
  vtkDataArray* arrayA =
    image && !nameA.empty() ? image->GetPointData()->GetArray(nameA.c_str()) : nullptr;
  if (!arrayA)
  {
    return; // nothing to draw A from: the mapper reports the missing array
  }
  double range[2];
  DefaultRange(this->GlobalRangeA, arrayA, range);
  FillDefaultRamps(range, this->DefaultRangeA, this->DefaultLookupTableA, this->DefaultOpacityA);
  if (!this->UsingDefaultsA)
  {
    this->UsingDefaultsA = true;
    this->Superclass::SetColor(this->DefaultLookupTableA);
    this->Superclass::SetScalarOpacity(this->DefaultOpacityA);
  }
  // The superclass hides the volume while no colour array is chosen, and vtkPVLODVolume
  // draws only a mapper whose selected scalars exist: A's array is the one.
  this->VolumeMapper->SelectScalarArray(nameA.c_str());
  this->VolumeMapper->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  this->Actor->SetVisibility(this->GetVisibility());
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::UpdateCroppingPlanes()
{
  auto image = vtkImageData::SafeDownCast(this->FusionMapper->GetInputDataObject(0, 0));
  if (!this->FusionMapper->GetCropping() || !image || image->GetDirectionMatrix()->IsIdentity())
  {
    return;
  }
  // The superclass's box is in physical space (from the physical bounds); the mapper's
  // planes are origin + index * spacing, before the direction matrix. Take the box of the
  // physical box's corners there: exact for axis permutations and flips (scanner images),
  // the enclosing box for oblique ones.
  double planes[6];
  this->FusionMapper->GetCroppingRegionPlanes(planes);
  const double* origin = image->GetOrigin();
  const double* spacing = image->GetSpacing();
  double box[6] = { VTK_DOUBLE_MAX,
    -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX,
    -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX,
    -VTK_DOUBLE_MAX };
  for (int corner = 0; corner < 8; ++corner)
  {
    const double xyz[3] = {
      planes[corner & 1], planes[2 + ((corner >> 1) & 1)], planes[4 + ((corner >> 2) & 1)]
    };
    double ijk[3];
    image->TransformPhysicalPointToContinuousIndex(xyz, ijk);
    for (int axis = 0; axis < 3; ++axis)
    {
      const double d = origin[axis] + ijk[axis] * spacing[axis];
      box[2 * axis] = std::min(box[2 * axis], d);
      box[2 * axis + 1] = std::max(box[2 * axis + 1], d);
    }
  }
  this->FusionMapper->SetCroppingRegionPlanes(box);
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::UpdateMapperParameters()
{
  // Scalar array selection, cropping planes from CroppingOrigin/CroppingScale, the actor's
  // mapper and visibility (off while no colour array is chosen, as for "Volume";
  // UpdateTransferFunctionsA turns it on again with A's defaults).
  this->Superclass::UpdateMapperParameters();
  if (!this->InputIsImage)
  {
    this->Actor->SetVisibility(false);
    return;
  }
  // Distributed rendering: the whole image's extent and ranges; cropping planes from the
  // whole image's bounds (the superclass takes this piece's).
  auto image = vtkImageData::SafeDownCast(this->FusionMapper->GetInputDataObject(0, 0));
  this->FusionMapper->SetWholeExtent(this->WholeExtent);
  this->FusionMapper->SetDataRangeA(this->GlobalRangeA);
  this->FusionMapper->SetDataRangeB(this->GlobalRangeB);
  const int* extent = image ? image->GetExtent() : nullptr;
  if (extent && this->FusionMapper->GetCropping() && this->WholeExtent[0] <= this->WholeExtent[1] &&
    !std::equal(this->WholeExtent, this->WholeExtent + 6, extent))
  {
    vtkNew<vtkImageData> whole;
    whole->SetOrigin(image->GetOrigin());
    whole->SetSpacing(image->GetSpacing());
    whole->SetDirectionMatrix(image->GetDirectionMatrix());
    whole->SetExtent(this->WholeExtent);
    double bounds[6], planes[6];
    whole->GetBounds(bounds);
    for (int i = 0; i < 6; ++i)
    {
      planes[i] = this->CroppingOrigin[i / 2] + bounds[i] * this->CroppingScale[i / 2];
    }
    this->FusionMapper->SetCroppingRegionPlanes(planes);
  }
  // A is classified with the colouring array's transfer functions; with none, with A's
  // defaults. Say so once when the colouring array is not A's, since the picture is then
  // rarely what was meant.
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* colorName = info && info->Has(vtkDataObject::FIELD_NAME())
    ? info->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  this->UpdateTransferFunctionsA(IsSet(colorName));
  this->UpdateTransferFunctionsB();
  this->UpdateCroppingPlanes();

  std::string nameA = IsSet(this->FusionMapper->GetArrayNameA())
    ? std::string(this->FusionMapper->GetArrayNameA())
    : FieldString(this->FusionMapper->GetInputDataObject(0, 0), "ArrayA");
  if (IsSet(colorName) && !nameA.empty() && nameA != colorName)
  {
    std::string key = std::string(colorName) + "|" + nameA;
    if (key != this->LastColorWarning)
    {
      this->LastColorWarning = key;
      vtkWarningMacro("Fusion Volume: colouring by '"
        << colorName << "' while model A is '" << nameA << "'; A is classified with the transfer "
        << "functions of '" << colorName << "'. Colour by '" << nameA << "' to use A's own.");
    }
  }
}

//----------------------------------------------------------------------------
void vtkFusionVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LookupTableA: " << this->LookupTableA.Get() << endl;
  os << indent << "ScalarOpacityFunctionA: " << this->ScalarOpacityFunctionA.Get() << endl;
  os << indent << "UsingDefaultsA: " << this->UsingDefaultsA << endl;
  os << indent << "LookupTableB: " << this->LookupTableB.Get() << endl;
  os << indent << "ScalarOpacityFunctionB: " << this->ScalarOpacityFunctionB.Get() << endl;
  os << indent << "DefaultRangeB: " << this->DefaultRangeB[0] << ", " << this->DefaultRangeB[1]
     << endl;
  os << indent << "FusionMapper:" << endl;
  this->FusionMapper->PrintSelf(os, indent.GetNextIndent());
}
