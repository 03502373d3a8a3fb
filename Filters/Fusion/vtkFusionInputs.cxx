// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionInputs.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <sstream>
#include <stdexcept>

infofusion::GridGeometry vtkFusionInputs::GeometryOf(vtkImageData* image)
{
  infofusion::GridGeometry g;
  int extent[6];
  image->GetExtent(extent);
  g.shape.nx = extent[1] - extent[0] + 1;
  g.shape.ny = extent[3] - extent[2] + 1;
  g.shape.nz = extent[5] - extent[4] + 1;
  const double* spacing = image->GetSpacing();
  const double* origin = image->GetOrigin();
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    g.spacing[r] = spacing[r];
    for (int c = 0; c < 3; ++c)
    {
      g.direction[3 * r + c] = direction->GetElement(r, c);
    }
  }
  // ParaView extents need not start at 0: fold the start into the origin.
  for (int r = 0; r < 3; ++r)
  {
    g.origin[r] = origin[r];
    for (int c = 0; c < 3; ++c)
    {
      g.origin[r] += g.direction[3 * r + c] * extent[2 * c] * spacing[c];
    }
  }
  return g;
}

bool vtkFusionInputs::CheckScalarArray(
  vtkDataArray* array, vtkImageData* image, const char* which, std::string& error)
{
  std::ostringstream message;
  message << "Input" << (which && *which ? " " : "") << which;
  if (!image)
  {
    message << " is missing or is not a vtkImageData.";
  }
  else if (image->GetNumberOfPoints() == 0)
  {
    message << " is an empty image (no voxels).";
  }
  else if (!array)
  {
    message << " has no point scalar array to fuse; select one with "
            << "the Array" << which << " property (or set active scalars).";
  }
  else if (array->GetNumberOfComponents() != 1)
  {
    message << "'s array '" << (array->GetName() ? array->GetName() : "")
            << "' has " << array->GetNumberOfComponents()
            << " components; the measures need a scalar (1-component) volume. Extract one "
               "component first (e.g. with Calculator).";
  }
  else if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    message << "'s array is not a point array of the image.";
  }
  else
  {
    return true;
  }
  error = message.str();
  return false;
}

vtkDataArray* vtkFusionInputs::PickArray(vtkImageData* image, const char* name)
{
  if (!image)
  {
    return nullptr;
  }
  vtkPointData* pd = image->GetPointData();
  if (name && *name)
  {
    return pd->GetArray(name);
  }
  if (vtkDataArray* scalars = pd->GetScalars())
  {
    return scalars;
  }
  return pd->GetNumberOfArrays() > 0 ? pd->GetArray(0) : nullptr;
}

bool vtkFusionInputs::Gather(vtkInformationVector** inputVector, const char* arrayNameA,
  const char* arrayNameB, std::string& error)
{
  this->ImageA = vtkImageData::GetData(inputVector[0], 0);
  this->ImageB = vtkImageData::GetData(inputVector[1], 0);
  if (!this->ImageA || !this->ImageB)
  {
    error = std::string("Input ") + (this->ImageA ? "B" : "A") +
      " is missing: the fusion needs two image inputs, InputA and InputB.";
    return false;
  }
  this->ArrayA = PickArray(this->ImageA, arrayNameA);
  vtkDataArray* arrayB = PickArray(this->ImageB, arrayNameB);
  if (arrayNameA && *arrayNameA && !this->ArrayA)
  {
    error = std::string("Input A has no point array named '") + arrayNameA + "'.";
    return false;
  }
  if (arrayNameB && *arrayNameB && !arrayB)
  {
    error = std::string("Input B has no point array named '") + arrayNameB + "'.";
    return false;
  }
  if (!CheckScalarArray(this->ArrayA, this->ImageA, "A", error) ||
    !CheckScalarArray(arrayB, this->ImageB, "B", error))
  {
    return false;
  }
  this->Place(arrayB);
  return true;
}

void vtkFusionInputs::Place(vtkDataArray* arrayB)
{
  this->GridA = GeometryOf(this->ImageA);
  this->GridB = GeometryOf(this->ImageB);
  this->ArrayBOnGridA = arrayB;
  this->Resampled = false;
  this->Overlap.clear();
  this->OverlapCount = this->GridA.shape.voxelCount();
}

bool vtkFusionInputs::Use(vtkImageData* imageA, vtkDataArray* arrayA, vtkImageData* imageB,
  vtkDataArray* arrayB, bool allowEmpty, std::string& error)
{
  this->ImageA = imageA;
  this->ImageB = imageB;
  auto placeholder = [](const char* name)
  {
    vtkSmartPointer<vtkFloatArray> empty = vtkSmartPointer<vtkFloatArray>::New();
    empty->SetName(name);
    return vtkSmartPointer<vtkDataArray>(empty);
  };
  if (allowEmpty && imageA && imageA->GetNumberOfPoints() == 0)
  {
    if (!arrayA)
    {
      this->PlaceholderA = placeholder("A");
      arrayA = this->PlaceholderA;
    }
    if (!arrayB)
    {
      this->PlaceholderB = placeholder("B");
      arrayB = this->PlaceholderB;
    }
  }
  else if (!CheckScalarArray(arrayA, imageA, "A", error) ||
    !CheckScalarArray(arrayB, imageB, "B", error))
  {
    return false;
  }
  this->ArrayA = arrayA;
  this->Place(arrayB);
  return true;
}

bool vtkFusionInputs::ResampleB(std::string& error, bool allowNoOverlap)
{
  vtkDataArray* arrayB = this->ArrayBOnGridA;
  if (this->GridA.sameGrid(this->GridB) || this->GridA.shape.voxelCount() == 0)
  {
    this->Resampled = false;
    this->Overlap.clear();
    this->OverlapCount = this->GridA.shape.voxelCount();
    return true;
  }
  infofusion::ResampleResult result;
  try
  {
    switch (arrayB->GetDataType())
    {
      vtkTemplateMacro(infofusion::resampleTrilinear(
        static_cast<const VTK_TT*>(arrayB->GetVoidPointer(0)), this->GridB, this->GridA, result));
      default:
        error = std::string("Input B's array type ") + arrayB->GetDataTypeAsString() +
          " is not a numeric type the fusion can read.";
        return false;
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("Cannot resample B onto A's grid: ") + e.what();
    return false;
  }
  if (result.overlapCount == 0 && !allowNoOverlap)
  {
    error = "Inputs A and B do not overlap: no voxel of A lies inside B's physical extent "
            "(check their origin, spacing and direction, or register them first).";
    return false;
  }
  vtkNew<vtkFloatArray> resampled;
  resampled->SetName(arrayB->GetName());
  // One copy into VTK; the mask stays with the inputs for the quantization.
  const vtkIdType n = static_cast<vtkIdType>(result.values.size());
  resampled->SetNumberOfValues(n);
  std::copy(result.values.begin(), result.values.end(), resampled->GetPointer(0));
  this->ArrayBOnGridA = resampled;
  this->Overlap = std::move(result.overlap);
  this->OverlapCount = result.overlapCount;
  this->Resampled = true;
  return true;
}

std::string vtkFusionInputs::OutputNameB() const
{
  const char* a = this->ArrayA ? this->ArrayA->GetName() : nullptr;
  const char* b = this->ArrayBOnGridA ? this->ArrayBOnGridA->GetName() : nullptr;
  std::string nameB = (b && *b) ? b : "B";
  if (a && nameB == a)
  {
    nameB += "_B";
  }
  return nameB;
}

vtkSmartPointer<vtkDataArray> vtkFusionInputs::OutputArrayB() const
{
  const std::string name = this->OutputNameB();
  const char* current = this->ArrayBOnGridA->GetName();
  if (current && name == current)
  {
    return this->ArrayBOnGridA;
  }
  vtkSmartPointer<vtkDataArray> renamed;
  renamed.TakeReference(this->ArrayBOnGridA->NewInstance());
  renamed->ShallowCopy(this->ArrayBOnGridA);
  renamed->SetName(name.c_str());
  return renamed;
}
