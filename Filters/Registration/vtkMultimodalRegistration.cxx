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

// ITK stays in this file: ParaView's client-server wrapping parses the header.
#include <itkAffineTransform.h>
#include <itkCenteredTransformInitializer.h>
#include <itkCommand.h>
#include <itkEuler3DTransform.h>
#include <itkImage.h>
#include <itkImageRegistrationMethodv4.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkMultiThreaderBase.h>
#include <itkRegistrationParameterScalesFromPhysicalShift.h>
#include <itkRegularStepGradientDescentOptimizerv4.h>
#include <itkResampleImageFilter.h>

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
using ImageType = itk::Image<float, 3>;
using OptimizerType = itk::RegularStepGradientDescentOptimizerv4<double>;

// ITK 5.2's Mattes metric adds each thread's joint-PDF derivatives into one shared sum
// under a mutex, in the order the threads happen to take it; floating-point addition is
// not associative, so the last digits vary from run to run. One work unit makes the
// sum sequential (Deterministic on). The histogram itself is reduced in work-unit order.
constexpr itk::ThreadIdType kDeterministicWorkUnits = 1;
// Each level stops when the step has shrunk to this fraction of its first step.
constexpr double kMinimumStepFraction = 1.0 / 256.0;

/// Mattes MI whose work-unit count is fixed (the threaders are protected in ITK).
class FixedWorkUnitMattesMetric
  : public itk::MattesMutualInformationImageToImageMetricv4<ImageType, ImageType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(FixedWorkUnitMattesMetric);
  using Self = FixedWorkUnitMattesMetric;
  using Superclass = itk::MattesMutualInformationImageToImageMetricv4<ImageType, ImageType>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(FixedWorkUnitMattesMetric, MattesMutualInformationImageToImageMetricv4);

  void FixWorkUnits(itk::ThreadIdType units)
  {
    this->m_DenseGetValueAndDerivativeThreader->SetNumberOfWorkUnits(units);
    this->m_SparseGetValueAndDerivativeThreader->SetNumberOfWorkUnits(units);
  }

protected:
  FixedWorkUnitMattesMetric() = default;
  ~FixedWorkUnitMattesMetric() override = default;
};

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

ImageType::Pointer ToItkImage(vtkImageData* image,
  vtkDataArray* array,
  double& minimum,
  double& maximum,
  std::string& error)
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

/// Progress per iteration, a per-level step size, and the abort check.
class RegistrationObserver : public itk::Command
{
public:
  using Self = RegistrationObserver;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  vtkAlgorithm* Filter = nullptr;
  OptimizerType* Optimizer = nullptr;
  int Levels = 1;
  int IterationsPerLevel = 1;
  double BaseStep = 1.0; // mm, at full resolution
  int Level = -1;
  bool Aborted = false;
  std::string IterationsDone;

  void Execute(itk::Object* caller, const itk::EventObject& event) override
  {
    this->Execute(static_cast<const itk::Object*>(caller), event);
  }

  void Execute(const itk::Object*, const itk::EventObject& event) override
  {
    if (itk::MultiResolutionIterationEvent().CheckEvent(&event))
    {
      this->NoteLevelEnd();
      ++this->Level;
      // The shrink factor of this level: coarse levels take coarse steps.
      const double shrink = std::ldexp(1.0, this->Levels - 1 - this->Level);
      this->Optimizer->SetMaximumStepSizeInPhysicalUnits(this->BaseStep * shrink);
      this->Optimizer->SetMinimumStepLength(0.0);
      this->FirstIteration = true;
      if (this->Aborted || this->Filter->GetAbortExecute())
      {
        this->Aborted = true;
        this->Optimizer->SetNumberOfIterations(0);
      }
      return;
    }
    if (!itk::IterationEvent().CheckEvent(&event))
    {
      return;
    }
    if (this->FirstIteration)
    {
      // The learning rate was estimated on this level's first step (DoEstimateLearningRateOnce).
      this->Optimizer->SetMinimumStepLength(
        this->Optimizer->GetLearningRate() * kMinimumStepFraction);
      this->FirstIteration = false;
    }
    const double iteration = static_cast<double>(this->Optimizer->GetCurrentIteration() + 1);
    const double fraction =
      (std::max(this->Level, 0) + std::min(1.0, iteration / this->IterationsPerLevel)) /
      this->Levels;
    this->Filter->UpdateProgress(std::min(0.95, 0.95 * fraction));
    if (this->Filter->GetAbortExecute())
    {
      this->Aborted = true;
      this->Optimizer->StopOptimization();
    }
  }

  void NoteLevelEnd()
  {
    if (this->Level >= 0)
    {
      this->IterationsDone += (this->IterationsDone.empty() ? "" : " ") +
        std::to_string(this->Optimizer->GetCurrentIteration());
    }
  }

protected:
  RegistrationObserver() = default;

private:
  bool FirstIteration = true;
};

/// One execution's settings, each set from the filter's property in RequestData (the
/// defaults are the filter's own, in vtkMultimodalRegistration.h).
struct Settings
{
  int initialization;
  int levels;
  int iterations;
  int bins;
  double samplingFraction; ///< SamplingPercentage / 100
  int samplingStrategy;
  int seed;
  bool deterministic;
  vtkAlgorithm* filter; ///< for progress and abort
};

struct Result
{
  double matrix[16];
  double metricValue = 0.0;
  bool aborted = false;
  std::string iterationsPerLevel;
  std::string stopCondition;
};

/// Whether a fixed voxel of row (index[1], index[2]), every other one along x, maps inside
/// the moving image's extent.
template <typename TransformT>
bool RowOverlaps(const ImageType* fixed,
  const ImageType* moving,
  const TransformT* transform,
  ImageType::IndexType index)
{
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const auto movingRegion = moving->GetLargestPossibleRegion();
  for (index[0] = 0; index[0] < static_cast<itk::IndexValueType>(size[0]); index[0] += 2)
  {
    ImageType::PointType point;
    fixed->TransformIndexToPhysicalPoint(index, point);
    itk::ContinuousIndex<double, 3> continuous;
    moving->TransformPhysicalPointToContinuousIndex(transform->TransformPoint(point), continuous);
    if (movingRegion.IsInside(continuous))
    {
      return true;
    }
  }
  return false;
}

/// Fixed voxels (on a coarse lattice) that map inside the moving image's extent.
template <typename TransformT>
bool Overlaps(const ImageType* fixed, const ImageType* moving, const TransformT* transform)
{
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  ImageType::IndexType index;
  index[0] = 0;
  for (index[2] = 0; index[2] < static_cast<itk::IndexValueType>(size[2]); index[2] += 2)
  {
    for (index[1] = 0; index[1] < static_cast<itk::IndexValueType>(size[1]); index[1] += 2)
    {
      if (RowOverlaps(fixed, moving, transform, index))
      {
        return true;
      }
    }
  }
  return false;
}

/// The starting transform: centred by moments or geometry, or the identity about the
/// fixed image's centre (Initialization None). Throws when the images then do not overlap.
template <typename TransformT>
typename TransformT::Pointer InitialTransform(
  const ImageType* fixed, const ImageType* moving, const Settings& settings)
{
  auto transform = TransformT::New();
  transform->SetIdentity();
  if (settings.initialization != vtkMultimodalRegistration::None)
  {
    using InitializerType = itk::CenteredTransformInitializer<TransformT, ImageType, ImageType>;
    auto initializer = InitializerType::New();
    initializer->SetTransform(transform);
    initializer->SetFixedImage(fixed);
    initializer->SetMovingImage(moving);
    if (settings.initialization == vtkMultimodalRegistration::Moments)
    {
      initializer->MomentsOn();
    }
    else
    {
      initializer->GeometryOn();
    }
    initializer->InitializeTransform();
  }
  else
  {
    // Rotate about the fixed image's centre, as the initializers do.
    const auto size = fixed->GetLargestPossibleRegion().GetSize();
    itk::ContinuousIndex<double, 3> middle;
    for (unsigned i = 0; i < 3; ++i)
    {
      middle[i] = 0.5 * (static_cast<double>(size[i]) - 1.0);
    }
    typename TransformT::InputPointType centre;
    fixed->TransformContinuousIndexToPhysicalPoint(middle, centre);
    transform->SetCenter(centre);
  }
  if (!Overlaps(fixed, moving, transform.GetPointer()))
  {
    itkGenericExceptionMacro(
      "the images do not overlap after initialization: no voxel of the fixed image maps "
      "inside the moving image (check their origins, directions and spacings, or use "
      "Initialization 'Geometry' or 'Moments')");
  }
  return transform;
}

/// The pyramid: level l shrinks by 2^(levels - 1 - l), smooths by half that (in voxels),
/// and samples settings.samplingFraction of the voxels, regularly or at random.
template <typename RegistrationType>
void SetLevels(RegistrationType* registration, const Settings& settings)
{
  const auto levels = static_cast<unsigned>(settings.levels);
  typename RegistrationType::ShrinkFactorsArrayType shrink(levels);
  typename RegistrationType::SmoothingSigmasArrayType sigmas(levels);
  typename RegistrationType::MetricSamplingPercentageArrayType sampling(levels);
  for (unsigned level = 0; level < levels; ++level)
  {
    const unsigned factor = 1u << (levels - 1 - level);
    shrink[level] = factor;
    sigmas[level] = factor > 1 ? 0.5 * factor : 0.0;
    sampling[level] = settings.samplingFraction;
  }
  registration->SetNumberOfLevels(levels);
  registration->SetShrinkFactorsPerLevel(shrink);
  registration->SetSmoothingSigmasPerLevel(sigmas);
  registration->SetSmoothingSigmasAreSpecifiedInPhysicalUnits(false);
  registration->SetMetricSamplingStrategy(
    settings.samplingStrategy == vtkMultimodalRegistration::Regular
      ? RegistrationType::MetricSamplingStrategyEnum::REGULAR
      : RegistrationType::MetricSamplingStrategyEnum::RANDOM);
  registration->SetMetricSamplingPercentagePerLevel(sampling);
  registration->MetricSamplingReinitializeSeed(settings.seed);
}

/// The solved transform as a row-major 4x4 matrix.
template <typename TransformT>
void CopyMatrix(const TransformT* solved, double out[16])
{
  const auto matrix = solved->GetMatrix();
  const auto offset = solved->GetOffset();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      out[4 * r + c] = matrix(r, c);
    }
    out[4 * r + 3] = offset[r];
  }
  out[12] = out[13] = out[14] = 0.0;
  out[15] = 1.0;
}

template <typename TransformT>
void RunRegistration(const ImageType* fixed,
  const ImageType* moving,
  float /*outside*/,
  const Settings& settings,
  Result& result)
{
  typename TransformT::Pointer transform = InitialTransform<TransformT>(fixed, moving, settings);

  auto metric = FixedWorkUnitMattesMetric::New();
  metric->SetNumberOfHistogramBins(static_cast<itk::SizeValueType>(settings.bins));
  metric->SetUseMovingImageGradientFilter(false);
  metric->SetUseFixedImageGradientFilter(false);
  if (settings.deterministic)
  {
    metric->FixWorkUnits(kDeterministicWorkUnits);
  }

  auto scales = itk::RegistrationParameterScalesFromPhysicalShift<FixedWorkUnitMattesMetric>::New();
  scales->SetMetric(metric);

  auto optimizer = OptimizerType::New();
  optimizer->SetNumberOfIterations(static_cast<itk::SizeValueType>(settings.iterations));
  optimizer->SetRelaxationFactor(0.5);
  optimizer->SetGradientMagnitudeTolerance(1e-8);
  optimizer->SetScalesEstimator(scales);
  optimizer->SetDoEstimateScales(true);
  optimizer->SetDoEstimateLearningRateOnce(true);
  optimizer->SetDoEstimateLearningRateAtEachIteration(false);
  optimizer->SetReturnBestParametersAndValue(true);

  using RegistrationType = itk::ImageRegistrationMethodv4<ImageType, ImageType, TransformT>;
  auto registration = RegistrationType::New();
  registration->SetFixedImage(fixed);
  registration->SetMovingImage(moving);
  registration->SetMetric(metric);
  registration->SetOptimizer(optimizer);
  registration->SetInitialTransform(transform);
  registration->InPlaceOn();
  SetLevels(registration.GetPointer(), settings);

  const auto spacing = fixed->GetSpacing();
  auto observer = RegistrationObserver::New();
  observer->Filter = settings.filter;
  observer->Optimizer = optimizer;
  observer->Levels = settings.levels;
  observer->IterationsPerLevel = settings.iterations;
  observer->BaseStep = std::min({ spacing[0], spacing[1], spacing[2] });
  optimizer->AddObserver(itk::IterationEvent(), observer);
  registration->AddObserver(itk::MultiResolutionIterationEvent(), observer);

  registration->Update();
  observer->NoteLevelEnd();
  result.aborted = observer->Aborted;
  result.iterationsPerLevel = observer->IterationsDone;
  result.stopCondition = optimizer->GetStopConditionDescription();
  result.metricValue = optimizer->GetValue();

  CopyMatrix(registration->GetTransformOutput()->Get(), result.matrix);
}

/// The moving image resampled onto `fixed`'s grid through the affine map of `matrix`
/// (row-major 4x4, fixed to moving), only over `region` of the fixed grid. The transform
/// is rebuilt from its matrix and offset, which is what MatrixOffsetTransformBase's
/// TransformPoint uses for Euler3D and affine transforms alike, and ITK's linear
/// resampler interpolates along whole scan lines of the largest region, so a voxel does
/// not depend on the region it is resampled in.
ImageType::Pointer Resample(const ImageType* fixed,
  const ImageType* moving,
  float outside,
  const double matrix[16],
  const ImageType::RegionType& region)
{
  using AffineType = itk::AffineTransform<double, 3>;
  auto transform = AffineType::New();
  AffineType::MatrixType m;
  AffineType::OutputVectorType offset;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      m(r, c) = matrix[4 * r + c];
    }
    offset[r] = matrix[4 * r + 3];
  }
  transform->SetMatrix(m);
  transform->SetOffset(offset);

  using ResampleType = itk::ResampleImageFilter<ImageType, ImageType>;
  auto resample = ResampleType::New();
  resample->SetInput(moving);
  resample->SetTransform(transform);
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  resample->SetOutputParametersFromImage(fixed);
  resample->SetDefaultPixelValue(outside);
  resample->GetOutput()->SetRequestedRegion(region);
  resample->Update();
  return resample->GetOutput();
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
  double fixedMin = 0.0, fixedMax = 0.0, movingMin = 0.0, movingMax = 0.0;
  // Only the fixed image's grid is used: a one-voxel copy of its geometry would do, but
  // ToItkImage also checks it.
  ImageType::Pointer fixed = ToItkImage(in.fixedImage, in.fixedArray, fixedMin, fixedMax, error);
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
    Resample(fixed, moving, static_cast<float>(movingMin), matrix, region);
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
  double matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  double metricValue = 0.0;
  bool aborted = false;
  std::string iterationsPerLevel;
  std::string stopCondition;
  // What it was solved from (on every rank, with its own inputs): reused while all of
  // these are unchanged.
  vtkMTimeType filterTime = 0, fixedTime = 0, movingTime = 0;
  vtkDataArray* fixedArray = nullptr;
  vtkDataArray* movingArray = nullptr;
};

namespace
{
/// Rank 0's solution to every rank, in one stream (doubles travel bit for bit).
void BroadcastSolution(vtkMultiProcessController* controller,
  bool& ok,
  double matrix[16],
  double& metricValue,
  bool& aborted,
  std::string* strings[3])
{
  vtkMultiProcessStream stream;
  if (controller->GetLocalProcessId() == 0)
  {
    stream << ok << aborted << metricValue;
    for (int i = 0; i < 16; ++i)
    {
      stream << matrix[i];
    }
    for (int i = 0; i < 3; ++i)
    {
      stream << *strings[i];
    }
  }
  controller->Broadcast(stream, 0);
  if (controller->GetLocalProcessId() != 0)
  {
    stream >> ok >> aborted >> metricValue;
    for (int i = 0; i < 16; ++i)
    {
      stream >> matrix[i];
    }
    for (int i = 0; i < 3; ++i)
    {
      stream >> *strings[i];
    }
  }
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
  const bool reuse = solution.ok && !solution.aborted && fixedImage && movingImage &&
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
    std::string* strings[3] = { &solution.error, &solution.iterationsPerLevel,
      &solution.stopCondition };
    BroadcastSolution(
      controller, solution.ok, solution.matrix, solution.metricValue, solution.aborted, strings);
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
  if (solution.aborted && solver)
  {
    vtkWarningMacro(<< "Registration aborted; the output holds the transform reached so far.");
  }
  std::copy(solution.matrix, solution.matrix + 16, this->TransformMatrix);
  this->FinalMetricValue = solution.metricValue;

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
      error = ResampleExtent(in, this->NumberOfThreads, solution.matrix, whole, extent, values);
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

  vtkFieldData* fieldData = output->GetFieldData();
  vtkNew<vtkDoubleArray> transform;
  transform->SetName("Transform");
  transform->SetNumberOfComponents(16);
  transform->SetNumberOfTuples(1);
  transform->SetTypedTuple(0, solution.matrix);
  fieldData->AddArray(transform);
  vtkFusionOutput::SetFieldValue(fieldData, "MetricValue", solution.metricValue);
  vtkFusionOutput::SetFieldString(
    fieldData, "TransformType", this->TransformType == Affine ? "Affine" : "Rigid");
  const char* initializations[3] = { "Geometry", "Moments", "None" };
  vtkFusionOutput::SetFieldString(
    fieldData, "Initialization", initializations[this->Initialization]);
  vtkFusionOutput::SetFieldString(
    fieldData, "IterationsPerLevel", solution.iterationsPerLevel.c_str());
  vtkFusionOutput::SetFieldString(fieldData, "StopCondition", solution.stopCondition.c_str());
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMultimodalRegistration::Solve(vtkImageData* fixedImage,
  vtkImageData* movingImage,
  vtkDataArray* fixedArray,
  vtkDataArray* movingArray)
{
  Solution& solution = *this->LastSolution;
  solution = Solution();
  auto fail = [&solution](const std::string& message) { solution.error = message; };
  if (!(this->SamplingPercentage > 0.0 && this->SamplingPercentage <= 100.0))
  {
    std::ostringstream message;
    message << "SamplingPercentage = " << this->SamplingPercentage
            << " is outside (0, 100] percent.";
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

  Result result;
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

    Settings settings{};
    settings.initialization = this->Initialization;
    settings.levels = this->Levels;
    settings.iterations = this->Iterations;
    settings.bins = this->MetricBins;
    settings.samplingFraction = this->SamplingPercentage / 100.0;
    settings.samplingStrategy = this->SamplingStrategy;
    settings.seed = this->RandomSeed;
    settings.deterministic = this->Deterministic != 0;
    settings.filter = this;
    this->UpdateProgress(0.0);
    if (this->TransformType == Affine)
    {
      RunRegistration<itk::AffineTransform<double, 3>>(
        fixed, moving, static_cast<float>(movingMin), settings, result);
    }
    else
    {
      RunRegistration<itk::Euler3DTransform<double>>(
        fixed, moving, static_cast<float>(movingMin), settings, result);
    }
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
  std::copy(result.matrix, result.matrix + 16, solution.matrix);
  solution.metricValue = result.metricValue;
  solution.aborted = result.aborted;
  solution.iterationsPerLevel = result.iterationsPerLevel;
  solution.stopCondition = result.stopCondition;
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
  const char* fixedName = this->GetFixedArrayName();
  const char* movingName = this->GetMovingArrayName();
  os << indent << "FixedArrayName: " << (fixedName ? fixedName : "(none)") << "\n";
  os << indent << "MovingArrayName: " << (movingName ? movingName : "(none)") << "\n";
}
