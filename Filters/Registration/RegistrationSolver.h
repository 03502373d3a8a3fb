// SPDX-License-Identifier: BSD-3-Clause
// The ITK side of vtkMultimodalRegistration (private to the module, never wrapped: ITK
// stays out of the filter's header). Solve() plans the pyramid from the images' size and
// spacing (or the explicit Levels and SamplingPercentage), searches the 24 axis-aligned
// orientations at the coarsest level, runs ITK's v4 Mattes registration over the pyramid
// and judges the result; Resample() applies a solved matrix.
#ifndef RegistrationSolver_h
#define RegistrationSolver_h

#include <itkImage.h>

#include <string>

class vtkAlgorithm;

namespace RegistrationSolver
{
using ImageType = itk::Image<float, 3>;

/// One execution's settings, each from the filter's property of that name (the defaults
/// are the filter's own, in vtkMultimodalRegistration.h).
struct Settings
{
  int transformType;       ///< vtkMultimodalRegistration::Rigid or Affine
  int initialization;      ///< vtkMultimodalRegistration::Geometry ... Transform
  int levels;              ///< 0: automatic
  int iterations;          ///< per level
  int bins;                ///< Mattes histogram bins
  double samplingFraction; ///< SamplingPercentage / 100; 0: automatic
  int samplingStrategy;    ///< vtkMultimodalRegistration::Regular or Random
  int seed;
  bool deterministic;
  bool orientationSearch;
  double initialTransform[16]; ///< row-major 4x4, fixed to moving (Initialization Transform)
  vtkAlgorithm* filter;        ///< for progress and abort
};

struct Result
{
  double matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  double metricValue = 0.0;
  double startMetricValue = 0.0; ///< the metric of the initialization's transform, finest level
  bool aborted = false;
  std::string iterationsPerLevel;
  std::string stopCondition;
  std::string pyramid;            ///< the levels as run: shrink factors, sigma, samples
  std::string search;             ///< what the orientation search did
  std::string searchCandidates;   ///< each candidate's metric and iterations
  double searchSeconds = 0.0;     ///< its cost
  double searchTurnDegrees = 0.0; ///< the turn it chose (0: it kept the start)
  std::string warning;            ///< why the result is doubtful; empty when it is not
};

/// Registers `moving` onto `fixed` (both in physical space). Throws itk::ExceptionObject
/// for what cannot be registered (no overlap after initialization, a bad InitialTransform).
void Solve(const ImageType* fixed, const ImageType* moving, const Settings& settings, Result& result);

/// The moving image resampled onto `fixed`'s grid (only its geometry is read) through
/// `matrix` (row-major 4x4, fixed to moving) over `region` of that grid; linear
/// interpolation, `outside` beyond the moving image. The transform is rebuilt from the
/// matrix and offset, which is what MatrixOffsetTransformBase's TransformPoint uses for
/// Euler3D and affine transforms alike, and ITK's linear resampler interpolates along
/// whole scan lines of the largest region, so a voxel does not depend on the region it is
/// resampled in (an MPI piece equals the same voxels of the whole output).
ImageType::Pointer Resample(const ImageType* fixed,
  const ImageType* moving,
  float outside,
  const double matrix[16],
  const ImageType::RegionType& region);
}

#endif
