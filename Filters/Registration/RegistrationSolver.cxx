// SPDX-License-Identifier: BSD-3-Clause
#include "RegistrationSolver.h"

#include "vtkAlgorithm.h"
#include "vtkMultimodalRegistration.h"

#include <itkAffineTransform.h>
#include <itkBinShrinkImageFilter.h>
#include <itkCenteredTransformInitializer.h>
#include <itkCommand.h>
#include <itkEuler3DTransform.h>
#include <itkImageRegionConstIteratorWithIndex.h>
#include <itkImageRegistrationMethodv4.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkRegistrationParameterScalesFromPhysicalShift.h>
#include <itkRegularStepGradientDescentOptimizerv4.h>
#include <itkResampleImageFilter.h>
#include <vnl/algo/vnl_svd_fixed.h>
#include <vnl/vnl_det.h>
#include <vnl/vnl_inverse.h>
#include <vnl/vnl_matrix_fixed.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

namespace RegistrationSolver
{
namespace
{
using OptimizerType = itk::RegularStepGradientDescentOptimizerv4<double>;
using EulerType = itk::Euler3DTransform<double>;
using AffineType = itk::AffineTransform<double, 3>;
using Matrix3 = vnl_matrix_fixed<double, 3, 3>;
using Matrix4 = vnl_matrix_fixed<double, 4, 4>;
using PointType = ImageType::PointType;

// ITK 5.2's Mattes metric adds each thread's joint-PDF derivatives into one shared sum
// under a mutex, in the order the threads happen to take it; floating-point addition is
// not associative, so the last digits vary from run to run. One work unit makes the
// sum sequential (Deterministic on). The histogram itself is reduced in work-unit order.
constexpr itk::ThreadIdType kDeterministicWorkUnits = 1;
// Each level stops when the step has shrunk to this fraction of its first step.
constexpr double kMinimumStepFraction = 1.0 / 256.0;
// The automatic pyramid (Levels 0): its finest level is the fixed image's smallest
// spacing times the largest whole factor that stays within kFinestSpacing (the native
// spacing when that is coarser); each coarser level doubles it, up to the first level at
// or above kCoarsestSpacing (kMinimumLevels at least), with kMinimumCoarseVoxels or more
// along every axis.
constexpr double kFinestSpacing = 1.6;   // mm
constexpr double kCoarsestSpacing = 4.0; // mm
constexpr unsigned kMinimumLevels = 3;
constexpr itk::SizeValueType kMinimumCoarseVoxels = 16;
constexpr unsigned kMaximumLevels = 6;
// Automatic sampling (SamplingPercentage 0): this many metric samples per level, or
// every voxel of a smaller level.
constexpr double kAutomaticSamples = 50000.0;
// The orientation search, at the coarsest level: every candidate's first optimisation,
// the number of best turns then optimised further with the start, that optimisation, the
// samples, the margin by which a turned candidate's metric must beat the start's (a
// fraction of the start's), and the search's share of the progress.
constexpr int kSearchFirstIterations = 15;
constexpr std::size_t kSearchRefined = 3;
constexpr int kSearchIterations = 40;
constexpr double kSearchSamples = 20000.0;
constexpr double kSearchMargin = 0.05;
constexpr double kSearchShare = 0.3;
// A result is doubtful when its metric improves on the initialization's by less than this
// fraction of the latter (at the finest level).
constexpr double kHardlyBetter = 0.01;
// The progress left for resampling.
constexpr double kRegistrationProgress = 0.95;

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

// ---------------------------------------------------------------------------------------
// Affine maps as 4x4 matrices (row-major arrays outside, vnl inside).

Matrix4 ToMatrix4(const double m[16])
{
  Matrix4 out;
  out.copy_in(m);
  return out;
}

void FromMatrix4(const Matrix4& m, double out[16])
{
  m.copy_out(out);
}

Matrix3 LinearPart(const Matrix4& m)
{
  return m.extract(3, 3, 0, 0);
}

PointType Apply(const Matrix4& m, const PointType& p)
{
  PointType out;
  for (unsigned r = 0; r < 3; ++r)
  {
    out[r] = m(r, 0) * p[0] + m(r, 1) * p[1] + m(r, 2) * p[2] + m(r, 3);
  }
  return out;
}

/// The map x -> linear x + (image - linear centre): `centre` goes to `image`.
Matrix4 MapThrough(const Matrix3& linear, const PointType& centre, const PointType& image)
{
  Matrix4 m;
  m.set_identity();
  m.update(linear.as_matrix(), 0, 0);
  for (unsigned r = 0; r < 3; ++r)
  {
    m(r, 3) = image[r] - (linear(r, 0) * centre[0] + linear(r, 1) * centre[1] + linear(r, 2) * centre[2]);
  }
  return m;
}

template <typename TransformT>
Matrix4 MatrixOf(const TransformT* transform)
{
  const auto matrix = transform->GetMatrix();
  const auto offset = transform->GetOffset();
  Matrix4 m;
  m.set_identity();
  for (unsigned r = 0; r < 3; ++r)
  {
    for (unsigned c = 0; c < 3; ++c)
    {
      m(r, c) = matrix(r, c);
    }
    m(r, 3) = offset[r];
  }
  return m;
}

AffineType::Pointer AffineOf(const Matrix4& m)
{
  auto transform = AffineType::New();
  AffineType::MatrixType linear;
  AffineType::OutputVectorType offset;
  for (unsigned r = 0; r < 3; ++r)
  {
    for (unsigned c = 0; c < 3; ++c)
    {
      linear(r, c) = m(r, c);
    }
    offset[r] = m(r, 3);
  }
  transform->SetMatrix(linear);
  transform->SetOffset(offset);
  return transform;
}

/// The orthogonal matrix nearest to `a` (its polar factor).
Matrix3 NearestOrthogonal(const Matrix3& a)
{
  vnl_svd_fixed<double, 3, 3> svd(a);
  return svd.U() * svd.V().transpose();
}

/// The turn of a rotation matrix, in degrees, and its axis in words.
std::string TurnText(const Matrix3& q, double& degrees)
{
  const double c = std::max(-1.0, std::min(1.0, 0.5 * (q(0, 0) + q(1, 1) + q(2, 2) - 1.0)));
  degrees = std::acos(c) * 180.0 / 3.14159265358979323846;
  double axis[3] = { q(2, 1) - q(1, 2), q(0, 2) - q(2, 0), q(1, 0) - q(0, 1) };
  if (std::abs(axis[0]) + std::abs(axis[1]) + std::abs(axis[2]) < 1e-9)
  {
    // 180 degrees (or none): the axis is a column of (q + I) / 2 with the largest norm.
    int best = 0;
    for (int k = 1; k < 3; ++k)
    {
      best = q(k, k) > q(best, best) ? k : best;
    }
    for (int r = 0; r < 3; ++r)
    {
      axis[r] = 0.5 * (q(r, best) + (r == best ? 1.0 : 0.0));
    }
  }
  const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  std::ostringstream text;
  text << std::setprecision(3) << std::round(degrees) << " deg";
  if (degrees > 0.5 && norm > 0.0)
  {
    text << " about (" << axis[0] / norm << ", " << axis[1] / norm << ", " << axis[2] / norm
         << ")";
  }
  return text.str();
}

// ---------------------------------------------------------------------------------------
// The pyramid.

struct Level
{
  ImageType::SizeType shrink;
  double sigma;    ///< in mm when the pyramid's sigmas are physical, else in voxels
  double sampling; ///< the fraction of the level's voxels sampled
  double step;     ///< the level's first step, mm: its voxel size
};

struct Pyramid
{
  std::vector<Level> levels;
  bool physicalSigmas = false;
};

double VoxelsAt(const ImageType* image, const ImageType::SizeType& shrink)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  double voxels = 1.0;
  for (unsigned d = 0; d < 3; ++d)
  {
    voxels *= static_cast<double>(std::max<itk::SizeValueType>(1, size[d] / shrink[d]));
  }
  return voxels;
}

double SmallestSpacing(const ImageType* image)
{
  const auto spacing = image->GetSpacing();
  return std::min({ spacing[0], spacing[1], spacing[2] });
}

/// The fraction sampled at a level: SamplingPercentage's, or kAutomaticSamples voxels.
double SamplingAt(const ImageType* fixed, const ImageType::SizeType& shrink, double fraction)
{
  return fraction > 0.0 ? fraction : std::min(1.0, kAutomaticSamples / VoxelsAt(fixed, shrink));
}

/// Levels L: shrink 2^(L-1) ... 1 along every axis, sigma half the shrink in voxels (0 at
/// full resolution).
Pyramid ExplicitPyramid(const ImageType* fixed, const Settings& settings)
{
  Pyramid pyramid;
  const auto count = static_cast<unsigned>(settings.levels);
  for (unsigned level = 0; level < count; ++level)
  {
    const unsigned factor = 1u << (count - 1 - level);
    Level l;
    l.shrink.Fill(factor);
    l.sigma = factor > 1 ? 0.5 * factor : 0.0;
    l.sampling = SamplingAt(fixed, l.shrink, settings.samplingFraction);
    l.step = factor * SmallestSpacing(fixed);
    pyramid.levels.push_back(l);
  }
  return pyramid;
}

/// Levels 0: voxel sizes from the fixed image's spacing (kFinestSpacing, kCoarsestSpacing),
/// shrink factors per axis, Gaussian sigmas of half the level's voxel size in mm.
Pyramid AutomaticPyramid(const ImageType* fixed, const Settings& settings)
{
  const auto spacing = fixed->GetSpacing();
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const double smallest = SmallestSpacing(fixed);
  const double finest = smallest * std::max(1.0, std::floor(kFinestSpacing / smallest + 1e-9));
  auto shrinkFor = [&](double target)
  {
    ImageType::SizeType shrink;
    for (unsigned d = 0; d < 3; ++d)
    {
      shrink[d] = static_cast<itk::SizeValueType>(std::max(1L, std::lround(target / spacing[d])));
    }
    return shrink;
  };
  auto tooSmall = [&](const ImageType::SizeType& shrink)
  {
    for (unsigned d = 0; d < 3; ++d)
    {
      if (size[d] / shrink[d] < kMinimumCoarseVoxels)
      {
        return true;
      }
    }
    return false;
  };
  unsigned count = 1;
  while (count < kMaximumLevels &&
    (count < kMinimumLevels || std::ldexp(finest, static_cast<int>(count) - 1) < kCoarsestSpacing))
  {
    ++count;
  }
  while (count > 1 && tooSmall(shrinkFor(std::ldexp(finest, static_cast<int>(count) - 1))))
  {
    --count;
  }
  Pyramid pyramid;
  pyramid.physicalSigmas = true;
  for (unsigned level = 0; level < count; ++level)
  {
    const double target = std::ldexp(finest, static_cast<int>(count - 1 - level));
    Level l;
    l.shrink = shrinkFor(target);
    const bool shrunk = l.shrink[0] > 1 || l.shrink[1] > 1 || l.shrink[2] > 1;
    l.sigma = shrunk ? 0.5 * target : 0.0;
    l.sampling = SamplingAt(fixed, l.shrink, settings.samplingFraction);
    l.step = target;
    pyramid.levels.push_back(l);
  }
  return pyramid;
}

std::string Describe(const Pyramid& pyramid, const ImageType* fixed)
{
  std::ostringstream text;
  text << std::setprecision(3);
  for (const Level& l : pyramid.levels)
  {
    text << (&l == &pyramid.levels.front() ? "" : "; ") << "shrink " << l.shrink[0] << " "
         << l.shrink[1] << " " << l.shrink[2] << ", sigma " << l.sigma
         << (pyramid.physicalSigmas ? " mm" : " voxels") << ", "
         << std::llround(l.sampling * VoxelsAt(fixed, l.shrink)) << " samples";
  }
  return text.str();
}

template <typename RegistrationType>
void SetLevels(RegistrationType* registration, const Pyramid& pyramid, const Settings& settings)
{
  const auto count = static_cast<unsigned>(pyramid.levels.size());
  typename RegistrationType::SmoothingSigmasArrayType sigmas(count);
  typename RegistrationType::MetricSamplingPercentageArrayType sampling(count);
  registration->SetNumberOfLevels(count);
  for (unsigned level = 0; level < count; ++level)
  {
    typename RegistrationType::ShrinkFactorsPerDimensionContainerType shrink;
    for (unsigned d = 0; d < 3; ++d)
    {
      shrink[d] = static_cast<unsigned>(pyramid.levels[level].shrink[d]);
    }
    registration->SetShrinkFactorsPerDimension(level, shrink);
    sigmas[level] = pyramid.levels[level].sigma;
    sampling[level] = pyramid.levels[level].sampling;
  }
  registration->SetSmoothingSigmasPerLevel(sigmas);
  registration->SetSmoothingSigmasAreSpecifiedInPhysicalUnits(pyramid.physicalSigmas);
  registration->SetMetricSamplingStrategy(
    settings.samplingStrategy == vtkMultimodalRegistration::Regular
      ? RegistrationType::MetricSamplingStrategyEnum::REGULAR
      : RegistrationType::MetricSamplingStrategyEnum::RANDOM);
  registration->SetMetricSamplingPercentagePerLevel(sampling);
  registration->MetricSamplingReinitializeSeed(settings.seed);
}

// ---------------------------------------------------------------------------------------
// Progress and abort.

/// A share of the filter's progress: [start, start + span].
struct Progress
{
  double start;
  double span;
  std::string label; ///< the progress text (ParaView shows it beside the bar)
};

/// Progress per iteration, the per-level step sizes, the abort check, and each level's
/// iteration count.
class RegistrationObserver : public itk::Command
{
public:
  using Self = RegistrationObserver;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  vtkAlgorithm* Filter = nullptr;
  OptimizerType* Optimizer = nullptr;
  std::vector<double> Steps; ///< each level's largest first step, mm
  int IterationsPerLevel = 1;
  Progress Share{ 0.0, 1.0 };
  int Level = -1;
  int LevelsAtLimit = 0;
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
      // Coarse levels take coarse steps.
      this->Optimizer->SetMaximumStepSizeInPhysicalUnits(this->Steps[this->Level]);
      std::string text = this->Share.label;
      if (this->Steps.size() > 1)
      {
        text += ", level " + std::to_string(this->Level + 1) + " of " +
          std::to_string(this->Steps.size());
      }
      this->Filter->SetProgressText(text.c_str());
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
    const double levels = static_cast<double>(this->Steps.size());
    const double fraction =
      (std::max(this->Level, 0) + std::min(1.0, iteration / this->IterationsPerLevel)) / levels;
    this->Filter->UpdateProgress(this->Share.start + this->Share.span * std::min(1.0, fraction));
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
      const auto done = this->Optimizer->GetCurrentIteration();
      this->IterationsDone += (this->IterationsDone.empty() ? "" : " ") + std::to_string(done);
      this->LevelsAtLimit += done >= static_cast<itk::SizeValueType>(this->IterationsPerLevel);
    }
  }

protected:
  RegistrationObserver() = default;

private:
  bool FirstIteration = true;
};

// ---------------------------------------------------------------------------------------
// Starting transforms, and the moving image re-framed so that each starts near identity.

/// A starting map (fixed to moving) and the fixed point its transform turns about.
struct Start
{
  Matrix4 map;
  PointType centre;
};

/// The frame G of a start S: G(p) = Q^T (p - S(c)) + c, with Q the orthogonal factor of S's
/// linear part and c its centre. Registration runs on the moving image placed through G,
/// from G S, which is the identity for a rigid start (an affine start keeps Q^T A); the
/// solved T maps back as G^-1 T. Any turn of the start is thus carried by the moving
/// image's direction, never by the Euler angles (no gimbal lock at 90 degrees).
Matrix4 Frame(const Start& start)
{
  const Matrix3 q = NearestOrthogonal(LinearPart(start.map));
  return MapThrough(q.transpose(), Apply(start.map, start.centre), start.centre);
}

/// `image` placed through `frame` (its voxels shared, not copied).
ImageType::ConstPointer Reframed(const ImageType* image, const Matrix4& frame)
{
  Matrix4 identity;
  identity.set_identity();
  if (frame == identity)
  {
    return image;
  }
  auto out = ImageType::New();
  out->SetRegions(image->GetLargestPossibleRegion());
  out->SetSpacing(image->GetSpacing());
  out->SetPixelContainer(const_cast<ImageType::PixelContainer*>(image->GetPixelContainer()));
  const Matrix3 direction = LinearPart(frame) * image->GetDirection().GetVnlMatrix();
  out->SetDirection(ImageType::DirectionType(direction.as_matrix()));
  out->SetOrigin(Apply(frame, image->GetOrigin()));
  return out;
}

/// The transform the registration starts from: G S about the start's centre.
template <typename TransformT>
typename TransformT::Pointer Residual(const Start& start, const Matrix4& frame)
{
  auto transform = TransformT::New();
  transform->SetIdentity();
  transform->SetCenter(start.centre);
  if constexpr (std::is_same<TransformT, AffineType>::value)
  {
    const Matrix3 linear = LinearPart(frame * start.map);
    transform->SetMatrix(typename AffineType::MatrixType(linear.as_matrix()));
  }
  return transform;
}

/// Whether a fixed voxel of row (index[1], index[2]), every other one along x, maps inside
/// the moving image's extent.
bool RowOverlaps(const ImageType* fixed,
  const ImageType* moving,
  const AffineType* transform,
  ImageType::IndexType index)
{
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const auto movingRegion = moving->GetLargestPossibleRegion();
  for (index[0] = 0; index[0] < static_cast<itk::IndexValueType>(size[0]); index[0] += 2)
  {
    PointType point;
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
bool Overlaps(const ImageType* fixed, const ImageType* moving, const Matrix4& map)
{
  const auto transform = AffineOf(map);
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

PointType ImageCentre(const ImageType* image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  itk::ContinuousIndex<double, 3> middle;
  for (unsigned i = 0; i < 3; ++i)
  {
    middle[i] = 0.5 * (static_cast<double>(size[i]) - 1.0);
  }
  PointType centre;
  image->TransformContinuousIndexToPhysicalPoint(middle, centre);
  return centre;
}

/// The InitialTransform property as a map, checked: finite, affine, invertible, and for
/// Rigid a rotation (within 1e-3) with a translation.
Matrix4 CheckedInitialTransform(const Settings& settings)
{
  const Matrix4 m = ToMatrix4(settings.initialTransform);
  for (unsigned i = 0; i < 16; ++i)
  {
    if (!std::isfinite(settings.initialTransform[i]))
    {
      itkGenericExceptionMacro("InitialTransform has a value that is not finite");
    }
  }
  if (std::abs(m(3, 0)) + std::abs(m(3, 1)) + std::abs(m(3, 2)) + std::abs(m(3, 3) - 1.0) > 1e-9)
  {
    itkGenericExceptionMacro("InitialTransform's last row is not 0 0 0 1: it must be an "
                             "affine map (row-major 4x4, fixed to moving)");
  }
  const Matrix3 linear = LinearPart(m);
  if (std::abs(vnl_det(linear)) < 1e-9)
  {
    itkGenericExceptionMacro("InitialTransform is singular");
  }
  if (settings.transformType == vtkMultimodalRegistration::Rigid)
  {
    const Matrix3 q = NearestOrthogonal(linear);
    const double off = (linear - q).absolute_value_max();
    if (vnl_det(q) < 0.0 || off > 1e-3)
    {
      itkGenericExceptionMacro("InitialTransform is not a rotation and a translation (its 3x3 "
                               "part is "
        << (vnl_det(q) < 0.0 ? "a reflection" : "scaled or sheared") << "): give a rigid "
        << "matrix, or use TransformType Affine");
    }
  }
  return m;
}

/// The start Initialization gives. Throws when the images then do not overlap.
Start InitialStart(const ImageType* fixed, const ImageType* moving, const Settings& settings)
{
  Start start;
  start.map.set_identity();
  start.centre = ImageCentre(fixed);
  if (settings.initialization == vtkMultimodalRegistration::Transform)
  {
    start.map = CheckedInitialTransform(settings);
  }
  else if (settings.initialization != vtkMultimodalRegistration::None)
  {
    auto transform = EulerType::New();
    using InitializerType = itk::CenteredTransformInitializer<EulerType, ImageType, ImageType>;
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
    start.centre = transform->GetCenter();
    start.map = MatrixOf(transform.GetPointer());
  }
  if (!Overlaps(fixed, moving, start.map))
  {
    itkGenericExceptionMacro(
      "the images do not overlap after initialization: no voxel of the fixed image maps "
      "inside the moving image (check their origins, directions and spacings, or use "
      "Initialization 'Geometry' or 'Moments')");
  }
  return start;
}

// ---------------------------------------------------------------------------------------
// One registration over a pyramid.

struct RunOutcome
{
  Matrix4 map;                ///< the solved map, fixed to moving
  double metric = 0.0;        ///< at the last level
  double compareMetric = 0.0; ///< the `compare` map's, at the last level
  bool aborted = false;
  int levelsAtLimit = 0;
  std::string iterationsPerLevel;
  std::string stopCondition;
};

template <typename TransformT>
RunOutcome Register(const ImageType* fixed,
  const ImageType* moving,
  const Start& start,
  const Pyramid& pyramid,
  const Settings& settings,
  int iterations,
  Progress share,
  const Matrix4* compare)
{
  const Matrix4 frame = Frame(start);
  const ImageType::ConstPointer framed = Reframed(moving, frame);
  typename TransformT::Pointer transform = Residual<TransformT>(start, frame);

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
  optimizer->SetNumberOfIterations(static_cast<itk::SizeValueType>(iterations));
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
  registration->SetMovingImage(framed);
  registration->SetMetric(metric);
  registration->SetOptimizer(optimizer);
  registration->SetInitialTransform(transform);
  registration->InPlaceOn();
  SetLevels(registration.GetPointer(), pyramid, settings);

  auto observer = RegistrationObserver::New();
  observer->Filter = settings.filter;
  observer->Optimizer = optimizer;
  for (const Level& level : pyramid.levels)
  {
    observer->Steps.push_back(level.step);
  }
  observer->IterationsPerLevel = iterations;
  observer->Share = share;
  optimizer->AddObserver(itk::IterationEvent(), observer);
  registration->AddObserver(itk::MultiResolutionIterationEvent(), observer);

  registration->Update();
  observer->NoteLevelEnd();
  RunOutcome out;
  out.map = vnl_inverse(frame) * MatrixOf(registration->GetTransformOutput()->Get());
  out.metric = optimizer->GetValue();
  out.aborted = observer->Aborted;
  out.levelsAtLimit = observer->LevelsAtLimit;
  out.iterationsPerLevel = observer->IterationsDone;
  out.stopCondition = optimizer->GetStopConditionDescription();
  if (compare)
  {
    // The same metric (last level's images and samples) at the compared map.
    metric->SetMovingTransform(AffineOf(frame * *compare));
    out.compareMetric = metric->GetValue();
  }
  return out;
}

template <typename... Args>
RunOutcome RegisterAs(int transformType, Args&&... args)
{
  return transformType == vtkMultimodalRegistration::Affine
    ? Register<AffineType>(std::forward<Args>(args)...)
    : Register<EulerType>(std::forward<Args>(args)...);
}

// ---------------------------------------------------------------------------------------
// The orientation search.

/// The 24 proper rotations that map the axes onto the axes (signed permutation matrices
/// of determinant +1), the identity first.
std::vector<Matrix3> AxisRotations()
{
  const int permutations[6][3] = { { 0, 1, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 0, 2, 1 }, { 1, 0, 2 },
    { 2, 1, 0 } };
  std::vector<Matrix3> rotations;
  for (const auto& p : permutations)
  {
    for (int signs = 0; signs < 8; ++signs)
    {
      Matrix3 m(0.0);
      for (int r = 0; r < 3; ++r)
      {
        m(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      }
      if (vnl_det(m) > 0.0)
      {
        rotations.push_back(m);
      }
    }
  }
  return rotations;
}

/// The voxels' values above Otsu's threshold over those above the image's minimum (the
/// minimum itself is often padding: CT's -2048 outside the field of view); their centre.
PointType RobustCentre(const ImageType* image)
{
  const float* values = image->GetBufferPointer();
  const std::size_t n = image->GetPixelContainer()->Size();
  const auto range = std::minmax_element(values, values + n);
  const double low = *range.first, width = (*range.second - low) / 256.0;
  std::vector<double> counts(256, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (values[i] > low)
    {
      counts[std::min<std::size_t>(255, static_cast<std::size_t>((values[i] - low) / width))] += 1;
    }
  }
  double total = 0.0, sum = 0.0;
  for (int b = 0; b < 256; ++b)
  {
    total += counts[b];
    sum += b * counts[b];
  }
  double below = 0.0, belowSum = 0.0, bestSpread = -1.0;
  int threshold = 0;
  for (int b = 0; b < 255; ++b)
  {
    below += counts[b];
    belowSum += b * counts[b];
    const double above = total - below;
    if (below > 0.0 && above > 0.0)
    {
      const double gap = belowSum / below - (sum - belowSum) / above;
      if (below * above * gap * gap > bestSpread)
      {
        bestSpread = below * above * gap * gap;
        threshold = b;
      }
    }
  }
  const double cut = low + (threshold + 1) * width;
  itk::Vector<double, 3> mean(0.0);
  double count = 0.0;
  itk::ImageRegionConstIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() >= cut)
    {
      PointType p;
      image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      mean += p.GetVectorFromOrigin();
      count += 1.0;
    }
  }
  PointType centre;
  centre.Fill(0.0);
  return count > 0.0 ? centre + mean / count : ImageCentre(image);
}

/// `image` averaged over blocks of about `size` mm.
ImageType::Pointer Coarse(const ImageType* image, double size)
{
  using ShrinkType = itk::BinShrinkImageFilter<ImageType, ImageType>;
  auto shrink = ShrinkType::New();
  shrink->SetInput(image);
  const auto spacing = image->GetSpacing();
  const auto extent = image->GetLargestPossibleRegion().GetSize();
  for (unsigned d = 0; d < 3; ++d)
  {
    const long factor = std::max(1L, std::lround(size / spacing[d]));
    shrink->SetShrinkFactor(d, static_cast<unsigned>(std::min<long>(factor, extent[d])));
  }
  shrink->Update();
  return shrink->GetOutput();
}

struct SearchOutcome
{
  bool turned = false; ///< a candidate other than the start won
  Start start;         ///< the winner, optimised at the coarsest level
  bool aborted = false;
  double seconds = 0.0;
  double degrees = 0.0;
  std::string report;
  std::string candidates; ///< each candidate's metric (and iterations)
};

/// The search's candidates at the coarsest level: where each is, its metric and its
/// iterations so far.
struct SearchCandidates
{
  ImageType::Pointer fixed, moving; ///< the images averaged to the level's voxel size
  Pyramid level;                     ///< one level, at full resolution of those images
  std::vector<Matrix3> turns;        ///< candidate k > 0 turns by turns[k - 1]
  std::vector<Start> starts;
  std::vector<double> metrics;
  std::vector<std::string> iterations;
};

/// The start and the 24 turns of the moving image about the images' robust centres, at
/// the pyramid's coarsest voxel size.
SearchCandidates MakeCandidates(
  const ImageType* fixed, const ImageType* moving, const Start& initial, const Pyramid& pyramid)
{
  SearchCandidates c;
  const double size = pyramid.levels.front().step;
  c.fixed = Coarse(fixed, size);
  c.moving = Coarse(moving, size);
  Level level;
  level.shrink.Fill(1);
  level.sigma = 0.0;
  level.step = size;
  level.sampling = std::min(1.0, kSearchSamples / VoxelsAt(c.fixed, level.shrink));
  c.level.levels.push_back(level);
  const PointType fixedCentre = RobustCentre(c.fixed);
  const PointType movingCentre = RobustCentre(c.moving);
  c.turns = AxisRotations();
  c.starts.push_back(initial);
  for (const Matrix3& q : c.turns)
  {
    c.starts.push_back(Start{ MapThrough(q, fixedCentre, movingCentre), fixedCentre });
  }
  c.metrics.assign(c.starts.size(), std::numeric_limits<double>::infinity());
  c.iterations.assign(c.starts.size(), "-");
  return c;
}

/// Optimises the candidates `which` for up to `iterations` more, each from where it is (a
/// candidate whose metric fails, from too little overlap, is out). Returns false on abort.
bool Optimise(SearchCandidates& c, const std::vector<std::size_t>& which, int iterations,
  const Settings& settings, Progress share)
{
  const double each = share.span / static_cast<double>(which.size());
  for (std::size_t n = 0; n < which.size(); ++n)
  {
    const std::size_t k = which[n];
    if (!std::isfinite(c.metrics[k]) && c.iterations[k] != "-")
    {
      continue;
    }
    try
    {
      const RunOutcome run = Register<EulerType>(c.fixed, c.moving, c.starts[k], c.level, settings,
        iterations,
        Progress{ share.start + n * each, each,
          share.label + ", candidate " + std::to_string(k + 1) + " of " +
            std::to_string(c.starts.size()) },
        nullptr);
      c.metrics[k] = run.metric;
      c.iterations[k] = (c.iterations[k] == "-" ? "" : c.iterations[k] + "+") + run.iterationsPerLevel;
      c.starts[k].map = run.map;
      if (run.aborted)
      {
        return false;
      }
    }
    catch (const itk::ExceptionObject&)
    {
      c.metrics[k] = std::numeric_limits<double>::infinity();
      c.iterations[k] = "out";
    }
  }
  return true;
}

/// What the search did, in words: the verdict, and every candidate's metric.
void Report(const SearchCandidates& c, std::size_t best, SearchOutcome& outcome)
{
  std::ostringstream report;
  report << std::setprecision(4);
  double degrees = 0.0;
  const std::string turn = TurnText(c.turns[best - 1], degrees);
  if (outcome.turned)
  {
    outcome.degrees = degrees;
    report << (degrees < 0.5 ? "moved the start to the images' robust centres, no turn"
                             : "turned the moving image " + turn)
           << " (metric " << c.metrics[best] << " against the start's " << c.metrics[0] << ")";
  }
  else
  {
    // The evidence: the best candidate of another orientation (the 0 degree turn is the
    // start's, about other centres).
    std::size_t other = 2;
    for (std::size_t k = 3; k < c.starts.size(); ++k)
    {
      other = c.metrics[k] < c.metrics[other] ? k : other;
    }
    report << "kept the start (metric " << c.metrics[0] << "; the best other orientation, "
           << TurnText(c.turns[other - 1], degrees) << ", " << c.metrics[other] << ")";
  }
  // (Its cost is OrientationSearchSeconds: this text is the same on every run.)
  report << "; " << c.starts.size() << " candidates at " << c.level.levels[0].step << " mm";
  outcome.report = report.str();
  std::ostringstream list;
  list << std::setprecision(4) << "start " << c.metrics[0] << " (" << c.iterations[0] << ")";
  for (std::size_t k = 1; k < c.starts.size(); ++k)
  {
    list << "; " << TurnText(c.turns[k - 1], degrees) << " " << c.metrics[k] << " ("
         << c.iterations[k] << ")";
  }
  outcome.candidates = list.str();
}

/// At the coarsest level's voxel size: the start and the 24 axis-aligned turns, each
/// optimised briefly (rigid, kSearchFirstIterations); the start and the kSearchRefined best
/// turns then kSearchIterations more. A turn wins only when its metric beats the start's by
/// kSearchMargin of the start's.
SearchOutcome Search(const ImageType* fixed,
  const ImageType* moving,
  const Start& initial,
  const Pyramid& pyramid,
  const Settings& settings,
  Progress share)
{
  const auto began = std::chrono::steady_clock::now();
  SearchCandidates c = MakeCandidates(fixed, moving, initial, pyramid);
  std::vector<std::size_t> all(c.starts.size());
  for (std::size_t k = 0; k < all.size(); ++k)
  {
    all[k] = k;
  }
  // Progress: shared by iterations, the first round's and the second's.
  const double first = kSearchFirstIterations * static_cast<double>(all.size());
  const double second = kSearchIterations * (1.0 + kSearchRefined);
  const Progress firstShare{ share.start, share.span * first / (first + second) };
  SearchOutcome outcome;
  outcome.aborted = !Optimise(c, all, kSearchFirstIterations, settings,
    Progress{ firstShare.start, firstShare.span, share.label + ", first round" });
  std::vector<std::size_t> ranked(all.begin() + 1, all.end());
  std::stable_sort(ranked.begin(), ranked.end(),
    [&c](std::size_t a, std::size_t b) { return c.metrics[a] < c.metrics[b]; });
  std::vector<std::size_t> refined{ 0 };
  refined.insert(refined.end(), ranked.begin(), ranked.begin() + kSearchRefined);
  outcome.aborted = outcome.aborted ||
    !Optimise(c, refined, kSearchIterations, settings,
      Progress{ firstShare.start + firstShare.span, share.span - firstShare.span,
        share.label + ", second round" });
  std::size_t best = refined[1];
  for (std::size_t k : refined)
  {
    best = k > 0 && c.metrics[k] < c.metrics[best] ? k : best;
  }
  const double startMetric = c.metrics[0];
  outcome.turned = std::isfinite(c.metrics[best]) &&
    (!std::isfinite(startMetric) ||
      c.metrics[best] < startMetric - kSearchMargin * std::abs(startMetric));
  outcome.start = outcome.turned ? c.starts[best] : initial;
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  Report(c, best, outcome);
  return outcome;
}

std::string Doubts(const RunOutcome& run, int iterations, std::size_t levels)
{
  std::ostringstream text;
  text << std::setprecision(4);
  if (run.aborted)
  {
    return std::string();
  }
  if (static_cast<std::size_t>(run.levelsAtLimit) == levels)
  {
    text << "Every level stopped at its iteration limit (" << iterations
         << "): the registration may not have converged (raise Iterations, or give a closer "
            "start).";
  }
  if (run.compareMetric - run.metric < kHardlyBetter * std::abs(run.compareMetric))
  {
    text << (text.tellp() > 0 ? " " : "") << "The final metric (" << run.metric
         << ") is hardly better than the initialization's (" << run.compareMetric
         << "): the images were aligned already, or the registration found nothing to align.";
  }
  return text.str();
}
} // namespace

void Solve(const ImageType* fullFixed, const ImageType* fullMoving, const Settings& settings,
  Result& result)
{
  ImageType::ConstPointer fixed = fullFixed, moving = fullMoving;
  Pyramid pyramid =
    settings.levels > 0 ? ExplicitPyramid(fixed, settings) : AutomaticPyramid(fixed, settings);
  std::ostringstream averaged;
  const Level& finest = pyramid.levels.back();
  if (settings.levels == 0 && (finest.shrink[0] > 1 || finest.shrink[1] > 1 || finest.shrink[2] > 1))
  {
    // The automatic finest level is coarser than the fixed image (a fine CT): both images
    // are averaged over blocks of its voxel size first, so that the time and the memory go
    // with the levels, not with the scan (every level would smooth the whole scan).
    averaged << "both images block-averaged to " << std::setprecision(3) << finest.step
             << " mm first (fixed " << finest.shrink[0] << " " << finest.shrink[1] << " "
             << finest.shrink[2] << "); ";
    fixed = Coarse(fullFixed, finest.step);
    moving = Coarse(fullMoving, finest.step);
    pyramid = AutomaticPyramid(fixed, settings);
  }
  result.pyramid = averaged.str() + Describe(pyramid, fixed);
  const Start initial = InitialStart(fixed, moving, settings);
  Start start = initial;
  settings.filter->UpdateProgress(0.0);
  Progress share{ 0.0, kRegistrationProgress, "Registration" };
  if (!settings.orientationSearch)
  {
    result.search = "off";
  }
  else if (settings.initialization == vtkMultimodalRegistration::Transform)
  {
    result.search = "skipped: Initialization is Transform";
  }
  else
  {
    const SearchOutcome search =
      Search(fixed, moving, initial, pyramid, settings,
        Progress{ 0.0, kSearchShare * share.span, "Registration: orientation search" });
    result.search = search.report;
    result.searchCandidates = search.candidates;
    result.searchSeconds = search.seconds;
    result.searchTurnDegrees = search.turned ? search.degrees : 0.0;
    if (search.aborted)
    {
      result.aborted = true;
      result.stopCondition = "aborted during the orientation search";
      FromMatrix4(initial.map, result.matrix);
      return;
    }
    start = search.start;
    share = Progress{ kSearchShare * share.span, (1.0 - kSearchShare) * share.span, share.label };
  }
  const RunOutcome run = RegisterAs(settings.transformType, fixed, moving, start, pyramid,
    settings, settings.iterations, share, &initial.map);
  FromMatrix4(run.map, result.matrix);
  result.metricValue = run.metric;
  result.startMetricValue = run.compareMetric;
  result.aborted = run.aborted;
  result.iterationsPerLevel = run.iterationsPerLevel;
  result.stopCondition = run.stopCondition;
  result.warning = Doubts(run, settings.iterations, pyramid.levels.size());
}

ImageType::Pointer Resample(const ImageType* fixed,
  const ImageType* moving,
  float outside,
  const double matrix[16],
  const ImageType::RegionType& region)
{
  using ResampleType = itk::ResampleImageFilter<ImageType, ImageType>;
  auto resample = ResampleType::New();
  resample->SetInput(moving);
  resample->SetTransform(AffineOf(ToMatrix4(matrix)));
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  resample->SetOutputParametersFromImage(fixed);
  resample->SetDefaultPixelValue(outside);
  resample->GetOutput()->SetRequestedRegion(region);
  resample->Update();
  return resample->GetOutput();
}
} // namespace RegistrationSolver
