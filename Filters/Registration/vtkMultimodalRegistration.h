// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultimodalRegistration
 * @brief   rigid or affine registration of a moving volume onto a fixed one by Mattes MI
 *
 * Input port 0 is the fixed image, port 1 the moving image. Both are placed in physical
 * space by their origin, spacing and direction (the plugin's reader keeps ITK's LPS
 * space). ITK 5.2's v4 framework (ImageRegistrationMethodv4, Mattes mutual information,
 * regular-step gradient descent with physical-shift parameter scales) runs over a
 * pyramid whose levels and samples follow the fixed image's size and spacing (Levels 0,
 * SamplingPercentage 0: the defaults) or are given, starting from a transform that
 * aligns the images' geometric centres or centres of mass, or a given one
 * (InitialTransform). Before the pyramid, the orientation search (OrientationSearch, on
 * by default) tries the 24 axis-aligned turns of the moving image at the coarsest level
 * and keeps one only when its metric is clearly better: it recovers a mislabelled
 * patient position (feet-first against head-first). The ITK side is RegistrationSolver.
 *
 * Output: the moving image resampled onto the fixed grid (linear interpolation; outside
 * the moving image, its minimum), so the fusion filters need no resampling. Field data:
 * Transform (16 doubles, row-major 4x4, mapping fixed physical points to moving physical
 * points), MetricValue (the final Mattes metric, negative MI), InitialMetricValue,
 * TransformType, Initialization, Pyramid, IterationsPerLevel, StopCondition,
 * OrientationSearch (what it did), OrientationSearchSeconds, OrientationSearchTurn
 * (degrees) and RegistrationWarning (why the result is doubtful, empty when it is not;
 * also a vtkWarningMacro).
 *
 * The samples come from a fixed seed and, with Deterministic on (default), the metric
 * runs as one work unit: the result does not depend on NumberOfThreads and is the same
 * to the last digit on every run.
 *
 * Distributed (a global vtkMultiProcessController with several processes, as under
 * pvbatch or an MPI pvserver): every rank asks its inputs for their whole extent
 * (piece 0 of 1), rank 0 alone registers, and broadcasts the transform, the metric and
 * the status; every rank then resamples only the extent asked of its output (a piece
 * arrives as a sub-extent, CAN_PRODUCE_SUB_EXTENT). A new registration (changed
 * parameters or inputs) therefore needs every rank to execute the filter together; a
 * new extent alone reuses the last transform without communication. Any requested
 * sub-extent equals the same voxels of the whole output, bit for bit.
 */
#ifndef vtkMultimodalRegistration_h
#define vtkMultimodalRegistration_h

#include "InfoFusionRegistrationModule.h"
#include "vtkImageAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkDataArray;
class vtkImageData;

class INFOFUSIONREGISTRATION_EXPORT vtkMultimodalRegistration : public vtkImageAlgorithm
{
public:
  static vtkMultimodalRegistration* New();
  vtkTypeMacro(vtkMultimodalRegistration, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum TransformTypes
  {
    Rigid = 0, ///< itk::Euler3DTransform: 3 rotations, 3 translations
    Affine = 1 ///< itk::AffineTransform: 12 parameters
  };

  enum Initializations
  {
    Geometry = 0, ///< align the centres of the two images' physical extents
    Moments = 1,  ///< align the centres of mass (intensity moments)
    None = 2,     ///< identity: the physical placement as it is
    Transform = 3 ///< InitialTransform (the orientation search is skipped)
  };

  enum SamplingStrategies
  {
    Regular = 0,
    Random = 1
  };

  ///@{
  /// Rigid (default) or Affine.
  vtkSetClampMacro(TransformType, int, Rigid, Affine);
  vtkGetMacro(TransformType, int);
  ///@}

  ///@{
  /// Geometry, Moments (default), None or Transform (InitialTransform).
  vtkSetClampMacro(Initialization, int, Geometry, Transform);
  vtkGetMacro(Initialization, int);
  ///@}

  ///@{
  /// Pyramid levels: 0 (default) chooses them from the fixed image's spacing and size
  /// (the finest level at the smallest spacing times the largest whole factor within
  /// 1.6 mm, each coarser one twice as coarse, up to the first at 4 mm or more (3 levels at
  /// least), both images block-averaged to the finest level first when it is coarser, per-axis
  /// shrink factors, Gaussian sigmas of half a level voxel in mm); 1 to 6 gives shrink
  /// factors 2^(Levels-1) ... 2, 1 along every axis with sigmas of half the factor in voxels.
  vtkSetClampMacro(Levels, int, 0, 6);
  vtkGetMacro(Levels, int);
  ///@}

  ///@{
  /// Maximum optimizer iterations per level (default 200).
  vtkSetClampMacro(Iterations, int, 1, 100000);
  vtkGetMacro(Iterations, int);
  ///@}

  ///@{
  /// Histogram bins of the Mattes metric, 5 to 512 (default 50).
  vtkSetClampMacro(MetricBins, int, 5, 512);
  vtkGetMacro(MetricBins, int);
  ///@}

  ///@{
  /// Percent of the fixed voxels sampled by the metric at each level, (0, 100]; 0
  /// (default) samples 50000 voxels per level (every voxel of a smaller level). Values
  /// outside [0, 100] are refused at execution.
  vtkSetMacro(SamplingPercentage, double);
  vtkGetMacro(SamplingPercentage, double);
  ///@}

  ///@{
  /// Regular (a jittered lattice) or Random (default); both drawn from RandomSeed.
  vtkSetClampMacro(SamplingStrategy, int, Regular, Random);
  vtkGetMacro(SamplingStrategy, int);
  ///@}

  ///@{
  /// Seed of the metric's sample points (default 121212): the same seed, the same result.
  vtkSetMacro(RandomSeed, int);
  vtkGetMacro(RandomSeed, int);
  ///@}

  ///@{
  /// Threads; 0 (default) uses INFOFUSION_NUM_THREADS or ITK's default. With
  /// Deterministic on, the result is identical for any value.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// On (default): the metric runs as one work unit, so the result is bit-identical on
  /// every run and for any NumberOfThreads (ITK 5.2's Mattes metric adds the threads'
  /// derivative buffers into one sum under a mutex, in whatever order the threads take
  /// it, which changes the last digits from run to run). Off: the metric is threaded too;
  /// runs then agree to about 1e-3 mm (within the last step length), not to the last digit.
  vtkSetMacro(Deterministic, vtkTypeBool);
  vtkGetMacro(Deterministic, vtkTypeBool);
  vtkBooleanMacro(Deterministic, vtkTypeBool);
  ///@}

  ///@{
  /// On (default): at the coarsest level, the start and the 24 axis-aligned turns of the
  /// moving image about the images' robust centres (the centre of the voxels above an
  /// Otsu threshold, the minimum left out) are each optimised briefly, and a turn replaces
  /// the start only when its metric is better by 5 % of the start's. Skipped when
  /// Initialization is Transform.
  vtkSetMacro(OrientationSearch, vtkTypeBool);
  vtkGetMacro(OrientationSearch, vtkTypeBool);
  vtkBooleanMacro(OrientationSearch, vtkTypeBool);
  ///@}

  ///@{
  /// The starting transform of Initialization Transform: a row-major 4x4 matrix mapping
  /// fixed physical points to moving ones (the convention of the output's Transform),
  /// default the identity. Its last row must be 0 0 0 1; for Rigid its 3x3 part must be a
  /// rotation (within 1e-3).
  vtkSetVectorMacro(InitialTransform, double, 16);
  vtkGetVectorMacro(InitialTransform, double, 16);
  ///@}

  ///@{
  /// The point array of each input, by name; nullptr or empty (default) takes the
  /// active point scalars (else the first point array). The FixedArray and MovingArray
  /// properties' face of VTK's input-array information: index 0 is the fixed image's
  /// array on port 0, index 1 the moving image's on port 1, and SetInputArrayToProcess
  /// may set them instead. Get returns the name selected, nullptr for the active scalars.
  void SetFixedArrayName(const char* name);
  const char* GetFixedArrayName();
  void SetMovingArrayName(const char* name);
  const char* GetMovingArrayName();
  ///@}

  ///@{
  /// The result of the last execution: the 4x4 row-major matrix mapping fixed physical
  /// points to moving physical points, and the final metric value.
  const double* GetTransformMatrix() const { return this->TransformMatrix; }
  vtkGetMacro(FinalMetricValue, double);
  ///@}

  void SetFixedImageConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetMovingImageConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkMultimodalRegistration();
  ~vtkMultimodalRegistration() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int TransformType = Rigid;
  int Initialization = Moments;
  int Levels = 0;
  int Iterations = 200;
  int MetricBins = 50;
  double SamplingPercentage = 0.0;
  int SamplingStrategy = Random;
  int RandomSeed = 121212;
  int NumberOfThreads = 0;
  vtkTypeBool Deterministic = true;
  vtkTypeBool OrientationSearch = true;
  double InitialTransform[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };

  double TransformMatrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  double FinalMetricValue = 0.0;

private:
  vtkMultimodalRegistration(const vtkMultimodalRegistration&) = delete;
  void operator=(const vtkMultimodalRegistration&) = delete;

  /// The last solved transform and what it was solved from: while the inputs and the
  /// parameters are unchanged, a new update extent only resamples.
  struct Solution;
  std::unique_ptr<Solution> LastSolution;
  /// Reuses LastSolution while the parameters and inputs are unchanged; otherwise rank 0
  /// (or the only process) solves it and every rank receives it.
  void UpdateSolution(vtkImageData* fixedImage,
    vtkImageData* movingImage,
    vtkDataArray* fixedArray,
    vtkDataArray* movingArray);
  /// Registers into LastSolution (its status, transform and metric); on rank 0 only.
  void Solve(vtkImageData* fixedImage,
    vtkImageData* movingImage,
    vtkDataArray* fixedArray,
    vtkDataArray* movingArray);
};

#endif
