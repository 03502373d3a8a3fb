// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionInputs.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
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

void vtkFusionInputs::SelectPointArray(vtkAlgorithm* algorithm, int idx, int port, const char* name)
{
  if (name && *name)
  {
    // vtkAlgorithm leaves an unchanged selection unmodified.
    algorithm->SetInputArrayToProcess(idx, port, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, name);
    // ParaView 5.11's executive (vtkPVCompositeDataPipeline::CopyDefaultInformation) hands
    // each selection by name that has an INPUT_CONNECTION to the vtkPVPostFilter upstream,
    // numbered across the ports: B's post filter then holds an empty first entry and
    // aborts (a std::string from its null name), and a post filter so fed re-executes at
    // every update, which gives the input a new MTime and defeats the measure cache.
    // Without the key ParaView passes nothing on; VTK reads the absent connection as 0.
    algorithm->GetInputArrayInformation(idx)->Remove(vtkAlgorithm::INPUT_CONNECTION());
    return;
  }
  // The attribute form always calls Modified(): skip it when nothing changes, as the
  // string properties always did (a re-execution would follow).
  vtkInformation* info = algorithm->GetInputArrayInformation(idx);
  if (!info->Has(vtkDataObject::FIELD_NAME()) && info->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE()) &&
    info->Get(vtkDataObject::FIELD_ATTRIBUTE_TYPE()) == vtkDataSetAttributes::SCALARS &&
    info->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    info->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_POINTS &&
    info->Has(vtkAlgorithm::INPUT_PORT()) && info->Get(vtkAlgorithm::INPUT_PORT()) == port &&
    info->Has(vtkAlgorithm::INPUT_CONNECTION()) && info->Get(vtkAlgorithm::INPUT_CONNECTION()) == 0)
  {
    return;
  }
  algorithm->SetInputArrayToProcess(
    idx, port, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

const char* vtkFusionInputs::SelectedArrayName(vtkAlgorithm* algorithm, int idx)
{
  vtkInformation* info = algorithm->GetInputArrayInformation(idx);
  return info->Has(vtkDataObject::FIELD_NAME()) ? info->Get(vtkDataObject::FIELD_NAME()) : nullptr;
}

bool vtkFusionInputs::CheckArraySelection(vtkAlgorithm* algorithm,
  int idx,
  vtkInformationVector** inputVector,
  std::string& error)
{
  vtkInformation* info = algorithm->GetInputArrayInformation(idx);
  std::ostringstream message;
  message << "Input array " << idx;
  if (!info->Has(vtkAlgorithm::INPUT_PORT()))
  {
    message << " was never selected (SetInputArrayToProcess).";
  }
  else
  {
    const int port = info->Get(vtkAlgorithm::INPUT_PORT());
    const int connection = info->Get(vtkAlgorithm::INPUT_CONNECTION());
    if (port < 0 || port >= algorithm->GetNumberOfInputPorts())
    {
      message << " is selected on input port " << port << ", but the filter has "
              << algorithm->GetNumberOfInputPorts() << " input port(s).";
    }
    else if (connection < 0 || connection >= inputVector[port]->GetNumberOfInformationObjects())
    {
      message << " is selected on connection " << connection << " of input port " << port
              << ", which has " << inputVector[port]->GetNumberOfInformationObjects()
              << " connection(s).";
    }
    else
    {
      return true;
    }
  }
  error = message.str();
  return false;
}

vtkDataArray* vtkFusionInputs::OrFirstPointArray(vtkDataArray* selected,
  vtkAlgorithm* algorithm,
  int idx,
  vtkImageData* image)
{
  if (selected || !image || SelectedArrayName(algorithm, idx))
  {
    return selected;
  }
  vtkPointData* pd = image->GetPointData();
  return pd->GetNumberOfArrays() > 0 ? pd->GetArray(0) : nullptr;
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
