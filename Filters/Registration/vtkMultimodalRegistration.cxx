// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultimodalRegistration.h"

#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiProcessController.h"
#include "vtkMultiProcessStream.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "RegistrationSolver.h"

// ITK stays in the .cxx files: ParaView's client-server wrapping parses the header.
#include <itkImage.h>
#include <itkMultiThreaderBase.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>
#include <limits>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkMultimodalRegistration);

namespace
{
using RegistrationSolver::ImageType;

/// Sets ITK's default thread count for a scope (filters read it when they are made).
class ItkThreadScope
{
public:
  explicit ItkThreadScope(int threads)
    : Previous(itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads())
  {
    if (threads <= 0)
    {
      if (const char* env = std::getenv("INFOFUSION_NUM_THREADS"))
      {
        threads = std::atoi(env);
      }
    }
    if (threads > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(
        static_cast<itk::ThreadIdType>(threads));
    }
  }
  ~ItkThreadScope() { itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(this->Previous); }
  ItkThreadScope(const ItkThreadScope&) = delete;
  ItkThreadScope& operator=(const ItkThreadScope&) = delete;

private:
  itk::ThreadIdType Previous;
};

/// The array name input-array index `idx` selects; nullptr for an attribute (the active
/// point scalars).
const char* SelectedName(vtkAlgorithm* self, int idx)
{
  vtkInformation* info = self->GetInputArrayInformation(idx);
  return info->Has(vtkDataObject::FIELD_NAME()) ? info->Get(vtkDataObject::FIELD_NAME()) : nullptr;
}

/// Index `idx` selects the point array `name` of input `idx`, or for nullptr or "" its
/// active point scalars; unchanged, the filter is not modified (the attribute form of
/// SetInputArrayToProcess always is). As vtkFusionInputs::SelectPointArray, which this
/// module cannot include.
void SelectPointArray(vtkAlgorithm* self, int idx, const char* name)
{
  const int points = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkInformation* info = self->GetInputArrayInformation(idx);
  if (name && *name)
  {
    self->SetInputArrayToProcess(idx, idx, 0, points, name);
    // Not handed on to ParaView 5.11's post filters (see vtkFusionInputs::SelectPointArray).
    info->Remove(vtkAlgorithm::INPUT_CONNECTION());
  }
  else if (SelectedName(self, idx) || !info->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE()) ||
    info->Get(vtkDataObject::FIELD_ATTRIBUTE_TYPE()) != vtkDataSetAttributes::SCALARS ||
    info->Get(vtkDataObject::FIELD_ASSOCIATION()) != points ||
    info->Get(vtkAlgorithm::INPUT_PORT()) != idx ||
    info->Get(vtkAlgorithm::INPUT_CONNECTION()) != 0)
  {
    self->SetInputArrayToProcess(idx, idx, 0, points, vtkDataSetAttributes::SCALARS);
  }
}

/// Why `image` cannot be registered, or empty when it can.
std::string CheckImage(vtkImageData* image,
  vtkDataArray* array,
  const char* which,
  const char* name)
{
  std::ostringstream message;
  message << "The " << which << " image";
  if (!image)
  {
    message << " is missing or is not a vtkImageData.";
    return message.str();
  }
  int dims[3];
  image->GetDimensions(dims);
  if (image->GetNumberOfPoints() == 0)
  {
    message << " is empty (no voxels).";
    return message.str();
  }
  if (!array)
  {
    if (name && *name)
    {
      message << " has no point array named '" << name << "'.";
    }
    else
    {
      message << " has no point scalar array.";
    }
    return message.str();
  }
  if (array->GetNumberOfComponents() != 1)
  {
    message << "'s array '" << (array->GetName() ? array->GetName() : "") << "' has "
            << array->GetNumberOfComponents()
            << " components; registration needs a scalar (1-component) volume.";
    return message.str();
  }
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    message << "'s array is not a point array of the image.";
    return message.str();
  }
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    message << " is " << dims[0] << " x " << dims[1] << " x " << dims[2]
            << ": registration needs a 3-D volume (at least 2 voxels along each axis), not a "
            << "2-D slice.";
    return message.str();
  }
  return std::string();
}

/// The scalar array copied into an itk::Image in the image's physical space. Non-finite
/// voxels become the minimum. `minimum`/`maximum` receive the finite range.
template <typename T>
void CopyValues(const T* values, vtkIdType n, float* out, double& minimum, double& maximum)
{
  minimum = std::numeric_limits<double>::infinity();
  maximum = -std::numeric_limits<double>::infinity();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(values[i]);
    if (std::isfinite(v))
    {
      minimum = std::min(minimum, v);
      maximum = std::max(maximum, v);
    }
  }
  const float fill = std::isfinite(minimum) ? static_cast<float>(minimum) : 0.0f;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(values[i]);
    out[i] = std::isfinite(v) ? static_cast<float>(v) : fill;
  }
}

/// An itk::Image with `image`'s grid in physical space, its buffer not allocated; nullptr
/// (and `error`) for a grid that cannot be placed.
ImageType::Pointer ItkGeometry(vtkImageData* image, std::string& error)
{
  int extent[6];
  image->GetExtent(extent);
  const double* spacing = image->GetSpacing();
  const double* origin = image->GetOrigin();
  vtkMatrix3x3* direction = image->GetDirectionMatrix();

  ImageType::SizeType size;
  ImageType::SpacingType itkSpacing;
  ImageType::PointType itkOrigin;
  ImageType::DirectionType itkDirection;
  for (int r = 0; r < 3; ++r)
  {
    size[r] = static_cast<itk::SizeValueType>(extent[2 * r + 1] - extent[2 * r] + 1);
    itkSpacing[r] = spacing[r];
    for (int c = 0; c < 3; ++c)
    {
      itkDirection(r, c) = direction->GetElement(r, c);
    }
  }
  // ParaView extents need not start at 0: fold the start into the origin (as GeometryOf).
  for (int r = 0; r < 3; ++r)
  {
    itkOrigin[r] = origin[r];
    for (int c = 0; c < 3; ++c)
    {
      itkOrigin[r] += itkDirection(r, c) * extent[2 * c] * spacing[c];
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    if (!(spacing[r] > 0.0) || !std::isfinite(spacing[r]) || !std::isfinite(itkOrigin[r]))
    {
      error = "has a non-positive or non-finite spacing or a non-finite origin.";
      return nullptr;
    }
  }
  if (std::abs(direction->Determinant()) < 1e-6)
  {
    error = "has a singular direction matrix.";
    return nullptr;
  }

  auto itkImage = ImageType::New();
  ImageType::RegionType region;
  region.SetSize(size);
  itkImage->SetRegions(region);
  itkImage->SetSpacing(itkSpacing);
  itkImage->SetOrigin(itkOrigin);
  itkImage->SetDirection(itkDirection);
  return itkImage;
}

ImageType::Pointer ToItkImage(vtkImageData* image,
  vtkDataArray* array,
  double& minimum,
  double& maximum,
  std::string& error)
{
  ImageType::Pointer itkImage = ItkGeometry(image, error);
  if (!itkImage)
  {
    return nullptr;
  }
  itkImage->Allocate();
  const vtkIdType n = array->GetNumberOfTuples();
  switch (array->GetDataType())
  {
    vtkTemplateMacro(CopyValues(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
      n,
      itkImage->GetBufferPointer(),
      minimum,
      maximum));
    default:
      error = std::string("has an array of type ") + array->GetDataTypeAsString() +
        ", not a numeric type.";
      return nullptr;
  }
  if (!std::isfinite(minimum))
  {
    error = "has no finite voxel value.";
    return nullptr;
  }
  return itkImage;
}

/// The names and images of one registration's inputs.
struct Inputs
{
  vtkImageData* fixedImage;
  vtkImageData* movingImage;
  vtkDataArray* fixedArray;
  vtkDataArray* movingArray;
  const char* fixedName;
  const char* movingName;
};

/// The moving image resampled through `matrix` over `extent` of the fixed grid (whose
/// whole extent is `whole`) into `values`. Every rank checks its own inputs again: off
/// rank 0 they were not looked at. Returns the error, empty when it succeeded.
std::string ResampleExtent(const Inputs& in, int threadCount, const double matrix[16],
  const int whole[6], const int extent[6], vtkFloatArray* values)
{
  ItkThreadScope threads(threadCount);
  for (const std::string& problem :
    { CheckImage(in.fixedImage, in.fixedArray, "fixed", in.fixedName),
      CheckImage(in.movingImage, in.movingArray, "moving", in.movingName) })
  {
    if (!problem.empty())
    {
      return problem;
    }
  }
  std::string error;
  double movingMin = 0.0, movingMax = 0.0;
  // Only the fixed image's grid is used (its values are not copied).
  ImageType::Pointer fixed = ItkGeometry(in.fixedImage, error);
  if (!fixed)
  {
    return "The fixed image " + error;
  }
  ImageType::Pointer moving =
    ToItkImage(in.movingImage, in.movingArray, movingMin, movingMax, error);
  if (!moving)
  {
    return "The moving image " + error;
  }
  ImageType::RegionType region;
  for (int axis = 0; axis < 3; ++axis)
  {
    region.SetIndex(axis, extent[2 * axis] - whole[2 * axis]);
    region.SetSize(axis, static_cast<itk::SizeValueType>(extent[2 * axis + 1] - extent[2 * axis] + 1));
  }
  ImageType::Pointer resampled =
    RegistrationSolver::Resample(fixed, moving, static_cast<float>(movingMin), matrix, region);
  const vtkIdType n = static_cast<vtkIdType>(region.GetNumberOfPixels());
  if (resampled->GetBufferedRegion() != region)
  {
    return "Resampling produced another region than the one asked.";
  }
  values->SetNumberOfValues(n);
  std::copy(resampled->GetBufferPointer(), resampled->GetBufferPointer() + n,
    values->GetPointer(0));
  return std::string();
}

/// This rank's extent of the output: the one asked, the whole fixed grid if none was;
/// `empty` for an empty request. Returns the error, empty when the extent lies in `whole`.
std::string OutputExtent(vtkInformation* outInfo, const int whole[6], int extent[6], bool& empty)
{
  std::copy(whole, whole + 6, extent);
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent);
  }
  empty = false;
  for (int axis = 0; axis < 3; ++axis)
  {
    empty = empty || extent[2 * axis + 1] < extent[2 * axis];
  }
  for (int axis = 0; axis < 3 && !empty; ++axis)
  {
    if (extent[2 * axis] < whole[2 * axis] || extent[2 * axis + 1] > whole[2 * axis + 1])
    {
      std::ostringstream message;
      message << "The requested extent " << extent[0] << " " << extent[1] << " " << extent[2]
              << " " << extent[3] << " " << extent[4] << " " << extent[5]
              << " is outside the fixed image's extent " << whole[0] << " " << whole[1] << " "
              << whole[2] << " " << whole[3] << " " << whole[4] << " " << whole[5] << ".";
      return message.str();
    }
  }
  return std::string();
}
} // namespace

/// What a solved registration needs to be reused or sent to the other ranks.
struct vtkMultimodalRegistration::Solution
{
  bool ok = false;
  std::string error; // the message when not ok
  RegistrationSolver::Result result;
  // What it was solved from (on every rank, with its own inputs): reused while all of
  // these are unchanged.
  vtkMTimeType filterTime = 0, fixedTime = 0, movingTime = 0;
  vtkDataArray* fixedArray = nullptr;
  vtkDataArray* movingArray = nullptr;
};

namespace
{
/// Rank 0's solution to every rank, in one stream (doubles travel bit for bit).
void BroadcastSolution(vtkMultiProcessController* controller, bool& ok, std::string& error,
  RegistrationSolver::Result& result)
{
  double* numbers[] = { &result.metricValue, &result.startMetricValue, &result.searchSeconds,
    &result.searchTurnDegrees };
  std::string* strings[] = { &error, &result.iterationsPerLevel, &result.stopCondition,
    &result.pyramid, &result.search, &result.searchCandidates, &result.warning };
  vtkMultiProcessStream stream;
  const bool root = controller->GetLocalProcessId() == 0;
  if (root)
  {
    stream << ok << result.aborted;
    for (double value : result.matrix)
    {
      stream << value;
    }
    for (double* value : numbers)
    {
      stream << *value;
    }
    for (std::string* text : strings)
    {
      stream << *text;
    }
  }
  controller->Broadcast(stream, 0);
  if (!root)
  {
    stream >> ok >> result.aborted;
    for (double& value : result.matrix)
    {
      stream >> value;
    }
    for (double* value : numbers)
    {
      stream >> *value;
    }
    for (std::string* text : strings)
    {
      stream >> *text;
    }
  }
}
} // namespace

namespace
{
/// The solution's field data on the output (docs/registration.md lists them).
void AddFieldData(vtkFieldData* fieldData, const RegistrationSolver::Result& result,
  int transformType, int initialization)
{
  vtkNew<vtkDoubleArray> transform;
  transform->SetName("Transform");
  transform->SetNumberOfComponents(16);
  transform->SetNumberOfTuples(1);
  transform->SetTypedTuple(0, result.matrix);
  fieldData->AddArray(transform);
  vtkFusionOutput::SetFieldValue(fieldData, "MetricValue", result.metricValue);
  vtkFusionOutput::SetFieldValue(fieldData, "InitialMetricValue", result.startMetricValue);
  vtkFusionOutput::SetFieldString(
    fieldData, "TransformType", transformType == vtkMultimodalRegistration::Affine ? "Affine" : "Rigid");
  const char* initializations[4] = { "Geometry", "Moments", "None", "Transform" };
  vtkFusionOutput::SetFieldString(fieldData, "Initialization", initializations[initialization]);
  vtkFusionOutput::SetFieldString(fieldData, "Pyramid", result.pyramid.c_str());
  vtkFusionOutput::SetFieldString(fieldData, "IterationsPerLevel", result.iterationsPerLevel.c_str());
  vtkFusionOutput::SetFieldString(fieldData, "StopCondition", result.stopCondition.c_str());
  vtkFusionOutput::SetFieldString(fieldData, "OrientationSearch", result.search.c_str());
  vtkFusionOutput::SetFieldString(
    fieldData, "OrientationSearchCandidates", result.searchCandidates.c_str());
  vtkFusionOutput::SetFieldValue(fieldData, "OrientationSearchSeconds", result.searchSeconds);
  vtkFusionOutput::SetFieldValue(fieldData, "OrientationSearchTurn", result.searchTurnDegrees);
  vtkFusionOutput::SetFieldString(fieldData, "RegistrationWarning", result.warning.c_str());
}
} // namespace

vtkMultimodalRegistration::vtkMultimodalRegistration()
  : LastSolution(new Solution)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
  // Each input's active point scalars until a name is set.
  this->SetFixedArrayName(nullptr);
  this->SetMovingArrayName(nullptr);
}

vtkMultimodalRegistration::~vtkMultimodalRegistration() = default;

void vtkMultimodalRegistration::SetFixedArrayName(const char* name)
{
  SelectPointArray(this, 0, name);
}

const char* vtkMultimodalRegistration::GetFixedArrayName()
{
  return SelectedName(this, 0);
}

void vtkMultimodalRegistration::SetMovingArrayName(const char* name)
{
  SelectPointArray(this, 1, name);
}

const char* vtkMultimodalRegistration::GetMovingArrayName()
{
  return SelectedName(this, 1);
}

int vtkMultimodalRegistration::FillInputPortInformation(int port, vtkInformation* info)
{
  vtkFusionOutput::FillTwoImageInputs(port, info);
  return 1;
}

int vtkMultimodalRegistration::RequestInformation(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // The output lies on the fixed image's grid.
  if (!vtkFusionOutput::CopyInformationFromA(inputVector, outputVector))
  {
    return 0;
  }
  // Any sub-extent of it is resampled directly (a piece of a distributed run, a crop).
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkMultimodalRegistration::RequestUpdateExtent(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector*)
{
  // Registration needs both whole images on every rank: the whole extent as one piece,
  // or a source that makes sub-extents would cut the whole extent into this rank's piece.
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* in = inputVector[port]->GetInformationObject(0))
    {
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return vtkFusionOutput::RequestWholeInputs(inputVector);
}

void vtkMultimodalRegistration::UpdateSolution(vtkImageData* fixedImage,
  vtkImageData* movingImage,
  vtkDataArray* fixedArray,
  vtkDataArray* movingArray)
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool distributed = controller && controller->GetNumberOfProcesses() > 1;
  const bool solver = !distributed || controller->GetLocalProcessId() == 0;
  // Every rank keeps the last solution with what it was solved from. While the
  // parameters and the inputs are unchanged (a new update extent only), it is reused
  // without any communication. Otherwise rank 0 (or the only process) registers and
  // every rank reaches the broadcast, whatever happened on rank 0. The inputs are asked
  // whole on every rank, so they change on every rank together, and the ranks agree on
  // whether to reuse: a rank whose new extent needs no execution (an empty piece) does
  // not leave rank 0 waiting for it in a broadcast.
  Solution& solution = *this->LastSolution;
  const bool reuse = solution.ok && !solution.result.aborted && fixedImage && movingImage &&
    fixedArray && movingArray && solution.filterTime == this->GetMTime() &&
    solution.fixedTime == fixedImage->GetMTime() &&
    solution.movingTime == movingImage->GetMTime() && solution.fixedArray == fixedArray &&
    solution.movingArray == movingArray;
  if (reuse)
  {
    return;
  }
  solution = Solution();
  if (solver)
  {
    this->Solve(fixedImage, movingImage, fixedArray, movingArray);
  }
  if (distributed)
  {
    BroadcastSolution(controller, solution.ok, solution.error, solution.result);
  }
  if (solution.ok && fixedImage && movingImage)
  {
    solution.filterTime = this->GetMTime();
    solution.fixedTime = fixedImage->GetMTime();
    solution.movingTime = movingImage->GetMTime();
    solution.fixedArray = fixedArray;
    solution.movingArray = movingArray;
  }
}

int vtkMultimodalRegistration::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkImageData* fixedImage = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* movingImage = vtkImageData::GetData(inputVector[1], 0);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool solver = !controller || controller->GetNumberOfProcesses() <= 1 ||
    controller->GetLocalProcessId() == 0;
  // The arrays the input-array information selects (VTK's idiom); with no name and no
  // active point scalars, the image's first point array. A selection on a port or
  // connection the filter lacks selects nothing (VTK would index past the inputs).
  auto selected = [&](int idx, vtkImageData* image) -> vtkDataArray*
  {
    vtkInformation* info = this->GetInputArrayInformation(idx);
    const int port = info->Get(vtkAlgorithm::INPUT_PORT());
    if (!image || port < 0 || port > 1 ||
      info->Get(vtkAlgorithm::INPUT_CONNECTION()) >=
        inputVector[port]->GetNumberOfInformationObjects())
    {
      return nullptr;
    }
    vtkDataArray* array = this->GetInputArrayToProcess(idx, inputVector);
    vtkPointData* pd = image->GetPointData();
    return array || SelectedName(this, idx) || pd->GetNumberOfArrays() == 0 ? array
                                                                            : pd->GetArray(0);
  };
  const Inputs in{ fixedImage,
    movingImage,
    selected(0, fixedImage),
    selected(1, movingImage),
    this->GetFixedArrayName(),
    this->GetMovingArrayName() };

  this->UpdateSolution(fixedImage, movingImage, in.fixedArray, in.movingArray);
  const Solution& solution = *this->LastSolution;
  if (!solution.ok)
  {
    if (solver)
    {
      vtkErrorMacro(<< solution.error);
    }
    else
    {
      vtkErrorMacro(<< "Registration failed on rank 0: " << solution.error);
    }
    return 0;
  }
  const RegistrationSolver::Result& result = solution.result;
  if (result.aborted && solver)
  {
    vtkWarningMacro(<< "Registration aborted; the output holds the transform reached so far.");
  }
  if (!result.warning.empty() && solver)
  {
    vtkWarningMacro(<< "Doubtful registration: " << result.warning);
  }
  std::copy(result.matrix, result.matrix + 16, this->TransformMatrix);
  this->FinalMetricValue = result.metricValue;

  int whole[6], extent[6];
  fixedImage->GetExtent(whole);
  bool empty = false;
  std::string error = OutputExtent(outputVector->GetInformationObject(0), whole, extent, empty);
  vtkNew<vtkFloatArray> values;
  values->SetName(
    in.movingArray && in.movingArray->GetName() ? in.movingArray->GetName() : "Registered");
  if (error.empty() && !empty)
  {
    try
    {
      error = ResampleExtent(in, this->NumberOfThreads, result.matrix, whole, extent, values);
    }
    catch (const itk::ExceptionObject& e)
    {
      error = std::string("Resampling failed: ") + e.GetDescription();
    }
    catch (const std::exception& e)
    {
      error = std::string("Resampling failed: ") + e.what();
    }
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  if (empty)
  {
    const int none[6] = { 0, -1, 0, -1, 0, -1 };
    std::copy(none, none + 6, extent);
  }

  output->SetExtent(extent);
  output->SetSpacing(fixedImage->GetSpacing());
  output->SetOrigin(fixedImage->GetOrigin());
  output->SetDirectionMatrix(fixedImage->GetDirectionMatrix());
  output->GetPointData()->SetScalars(values);
  {
    // The ranges for ParaView's data information, at the filter's thread count.
    vtkFusionOutput::ThreadScope rangeThreads(this->NumberOfThreads);
    vtkFusionOutput::CacheRanges(values);
  }

  AddFieldData(output->GetFieldData(), result, this->TransformType, this->Initialization);
  this->UpdateProgress(1.0);
  return 1;
}

namespace
{
/// The filter's properties as the solver's settings.
RegistrationSolver::Settings SettingsOf(vtkMultimodalRegistration* self)
{
  RegistrationSolver::Settings settings{};
  settings.transformType = self->GetTransformType();
  settings.initialization = self->GetInitialization();
  settings.levels = self->GetLevels();
  settings.iterations = self->GetIterations();
  settings.bins = self->GetMetricBins();
  settings.samplingFraction = self->GetSamplingPercentage() / 100.0;
  settings.samplingStrategy = self->GetSamplingStrategy();
  settings.seed = self->GetRandomSeed();
  settings.deterministic = self->GetDeterministic() != 0;
  settings.orientationSearch = self->GetOrientationSearch() != 0;
  self->GetInitialTransform(settings.initialTransform);
  settings.filter = self;
  return settings;
}
} // namespace

void vtkMultimodalRegistration::Solve(vtkImageData* fixedImage,
  vtkImageData* movingImage,
  vtkDataArray* fixedArray,
  vtkDataArray* movingArray)
{
  Solution& solution = *this->LastSolution;
  solution = Solution();
  auto fail = [&solution](const std::string& message) { solution.error = message; };
  if (!(this->SamplingPercentage >= 0.0 && this->SamplingPercentage <= 100.0))
  {
    std::ostringstream message;
    message << "SamplingPercentage = " << this->SamplingPercentage
            << " is outside (0, 100] percent (0: automatic).";
    return fail(message.str());
  }
  for (const std::string& problem :
    { CheckImage(fixedImage, fixedArray, "fixed", this->GetFixedArrayName()),
      CheckImage(movingImage, movingArray, "moving", this->GetMovingArrayName()) })
  {
    if (!problem.empty())
    {
      return fail(problem);
    }
  }

  RegistrationSolver::Result result;
  try
  {
    ItkThreadScope threads(this->NumberOfThreads);
    std::string error;
    double fixedMin = 0.0, fixedMax = 0.0, movingMin = 0.0, movingMax = 0.0;
    ImageType::Pointer fixed = ToItkImage(fixedImage, fixedArray, fixedMin, fixedMax, error);
    if (!fixed)
    {
      return fail("The fixed image " + error);
    }
    ImageType::Pointer moving = ToItkImage(movingImage, movingArray, movingMin, movingMax, error);
    if (!moving)
    {
      return fail("The moving image " + error);
    }
    if (fixedMin == fixedMax || movingMin == movingMax)
    {
      std::ostringstream message;
      message << "The " << (fixedMin == fixedMax ? "fixed" : "moving")
              << " image is constant (every voxel is "
              << (fixedMin == fixedMax ? fixedMin : movingMin)
              << "): mutual information has nothing to align.";
      return fail(message.str());
    }

    RegistrationSolver::Solve(fixed, moving, SettingsOf(this), result);
  }
  catch (const itk::ExceptionObject& e)
  {
    std::string description = e.GetDescription();
    const std::string prefix = "ITK ERROR: ";
    if (description.compare(0, prefix.size(), prefix) == 0)
    {
      description.erase(0, prefix.size());
    }
    return fail("Registration failed: " + description);
  }
  catch (const std::exception& e)
  {
    return fail(std::string("Registration failed: ") + e.what());
  }
  for (int i = 0; i < 16; ++i)
  {
    if (!std::isfinite(result.matrix[i]))
    {
      return fail("Registration diverged: the transform is not finite.");
    }
  }
  solution.ok = true;
  solution.result = result;
}

void vtkMultimodalRegistration::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TransformType: " << (this->TransformType == Affine ? "Affine" : "Rigid") << "\n";
  os << indent << "Initialization: " << this->Initialization << "\n";
  os << indent << "Levels: " << this->Levels << "\n";
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "MetricBins: " << this->MetricBins << "\n";
  os << indent << "SamplingPercentage: " << this->SamplingPercentage << "\n";
  os << indent << "SamplingStrategy: " << (this->SamplingStrategy == Regular ? "Regular" : "Random")
     << "\n";
  os << indent << "RandomSeed: " << this->RandomSeed << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Deterministic: " << this->Deterministic << "\n";
  os << indent << "OrientationSearch: " << this->OrientationSearch << "\n";
  os << indent << "InitialTransform:";
  for (double value : this->InitialTransform)
  {
    os << " " << value;
  }
  os << "\n";
  const char* fixedName = this->GetFixedArrayName();
  const char* movingName = this->GetMovingArrayName();
  os << indent << "FixedArrayName: " << (fixedName ? fixedName : "(none)") << "\n";
  os << indent << "MovingArrayName: " << (movingName ? movingName : "(none)") << "\n";
}
