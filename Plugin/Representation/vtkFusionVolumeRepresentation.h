// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionVolumeRepresentation
 * @brief   ParaView's image volume representation drawn by vtkFusionVolumeMapper
 *
 * The "Fusion Volume" representation type of image data (xml/FusionVolumeRepresentation.xml).
 * It is vtkImageVolumeRepresentation with its mapper replaced by vtkFusionVolumeMapper
 * (SPEC section 8), so data delivery, the outline LOD, shading (Shade, Ambient, Diffuse,
 * Specular, SpecularPower), cropping (UseCropping, CroppingOrigin, CroppingScale: the
 * sub-volume inside the box, a box in physical space also for images with a direction matrix) and
 * the transfer functions of model A (LookupTable, ScalarOpacityFunction, ScalarOpacityUnitDistance:
 * component 0 of the volume property) work as in the "Volume" type. Model B is classified with
 * component 1, set here through SetLookupTableB / SetScalarOpacityFunctionB; where either is unset,
 * a grey ramp and a linear opacity ramp over B's data range stand in.
 *
 * With no colour array chosen, "Volume" draws nothing; "Fusion Volume" draws model A (its
 * array from ArrayNameA or the field data "ArrayA") with the same kind of defaults over A's
 * range: a grey ramp and a linear opacity ramp. On the client, picking the type already
 * colours by A's array with ParaView's per-array transfer functions
 * (vtkSMFusionVolumeRepresentationProxy), so these defaults are for a representation whose
 * colour array was cleared (ColorBy(rep, None)) or never set.
 *
 * Distributed rendering (mpiexec pvbatch, or a pvserver on several ranks): each rank draws its
 * piece of the image and ParaView's ordered compositing (IceT) blends the ranks' pictures in
 * visibility order, as for "Volume". The pieces must share their boundary layer of points
 * (vtkExtentTranslator's split; ghost cells marked in vtkGhostType are cropped away by the
 * superclass); the mapper gets the pipeline's whole extent, so the rays sample the whole
 * image's lattice and cropping applies to the whole image, and A's and B's ranges over all
 * ranks, so every piece codes and classifies values alike (and B's default transfer
 * functions span B's whole range). No ghost levels are requested.
 *
 * Still and interactive renders reach the mapper through the render window's desired
 * update rate (vtkPVRenderView sets 0.002 for still and 5 for interactive renders), which
 * the mapper compares with its InteractiveUpdateRateThreshold.
 */
#ifndef vtkFusionVolumeRepresentation_h
#define vtkFusionVolumeRepresentation_h

#include "InfoFusionRepresentationModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"
#include "vtkNew.h"          // for vtkNew
#include "vtkSmartPointer.h" // for vtkSmartPointer

#include <string> // for std::string

class vtkColorTransferFunction;
class vtkFusionVolumeMapper;
class vtkImageData;
class vtkPiecewiseFunction;

class INFOFUSIONREPRESENTATION_EXPORT vtkFusionVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkFusionVolumeRepresentation* New();
  vtkTypeMacro(vtkFusionVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Point arrays of model A and B; empty (default): the input's field data "ArrayA" and
  /// "ArrayB", which InformationFusion writes.
  void SetArrayNameA(const char* name);
  void SetArrayNameB(const char* name);
  ///@}

  /// Point array of the fusion weight w (0 shows A, 1 shows B). Default "Source".
  void SetWeightArrayName(const char* name);

  /// vtkFusionVolumeMapper::ColorModes: 0 transfer functions, 1 red-green, 2 grey.
  void SetColorMode(int mode);

  /// vtkFusionVolumeMapper::RenderPaths: 0 the CPU ray caster (default), 1 VTK's OpenGL GPU
  /// ray caster with the same mix in a shader.
  void SetRenderPath(int path);

  ///@{
  /// Model A's transfer functions (the LookupTable and ScalarOpacityFunction properties):
  /// kept here as well as in the volume property, so that they come back when a colour
  /// array is chosen again after A's defaults stood in (see the class comment).
  void SetColor(vtkColorTransferFunction* lut);
  void SetScalarOpacity(vtkPiecewiseFunction* pwf);
  ///@}

  ///@{
  /// Colour and opacity transfer functions of model B (component 1 of the volume
  /// property). nullptr: a grey ramp, or a linear opacity ramp, over B's data range.
  void SetLookupTableB(vtkColorTransferFunction* lut);
  void SetScalarOpacityFunctionB(vtkPiecewiseFunction* pwf);
  ///@}

  ///@{
  /// Forwarded to the mapper (see vtkFusionVolumeMapper).
  void SetSampleDistance(double distance);
  void SetImageSampleDistance(int pixels);
  void SetInteractiveImageSampleDistance(int pixels);
  void SetInteractiveSampleDistanceFactor(double factor);
  void SetInteractiveUpdateRateThreshold(double rate);
  void SetForceInteractive(bool force);
  void SetInteractiveFrameRate(double rate);
  void SetInteractiveCoarseLevel(bool coarse);
  void SetJittering(bool jitter);
  void SetNumberOfThreads(int threads);
  ///@}

  ///@{
  /// What the mapper reported for its last render, for tests and the GUI's information.
  vtkIdType GetLastRayCount();
  vtkIdType GetLastHitRayCount();
  double GetLastRayCastSeconds();
  double GetLastImageSampleDistance();
  int GetLastUsedCoarseLevel();
  int GetLastUsedGPU();
  ///@}

protected:
  vtkFusionVolumeRepresentation();
  ~vtkFusionVolumeRepresentation() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void UpdateMapperParameters() override;

private:
  vtkFusionVolumeRepresentation(const vtkFusionVolumeRepresentation&) = delete;
  void operator=(const vtkFusionVolumeRepresentation&) = delete;

  /// B's point array in the delivered data (ArrayNameB, else field data "ArrayB").
  std::string ResolveArrayNameB() const;
  /// Installs component 1's transfer functions, building the defaults over B's range.
  void UpdateTransferFunctionsB();
  /// With no colour array: draws A with its defaults (grey and linear ramps over A's
  /// range); with one: component 0's transfer functions are ParaView's again.
  void UpdateTransferFunctionsA(bool colored);
  /// Turns the superclass's physical cropping box into the mapper's pre-direction planes.
  void UpdateCroppingPlanes();
  /// Distributed rendering: the finite ranges of A and B over all ranks (a collective call,
  /// made by every rank's RequestData); unset (lo > hi) on one process.
  void ComputeGlobalRanges(vtkImageData* image);

  double GlobalRangeA[2] = { 1.0, 0.0 };
  double GlobalRangeB[2] = { 1.0, 0.0 };

  vtkFusionVolumeMapper* FusionMapper; // owned by the superclass's VolumeMapper
  bool InputIsImage = true;
  std::string LastColorWarning;

  vtkSmartPointer<vtkColorTransferFunction> LookupTableA;
  vtkSmartPointer<vtkPiecewiseFunction> ScalarOpacityFunctionA;
  vtkNew<vtkColorTransferFunction> DefaultLookupTableA;
  vtkNew<vtkPiecewiseFunction> DefaultOpacityA;
  double DefaultRangeA[2] = { 0.0, -1.0 };
  bool UsingDefaultsA = false;

  vtkSmartPointer<vtkColorTransferFunction> LookupTableB;
  vtkSmartPointer<vtkPiecewiseFunction> ScalarOpacityFunctionB;
  vtkNew<vtkColorTransferFunction> DefaultLookupTableB;
  vtkNew<vtkPiecewiseFunction> DefaultOpacityB;
  double DefaultRangeB[2] = { 0.0, -1.0 };
};

#endif
