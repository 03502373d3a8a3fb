// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFusionVolumeMapper
 * @brief Multi-input "voxel shader" (SPEC section 8): ray casts two co-registered
 * volumes A and B and the fusion weight w on one grid, classifies each model with its
 * own transfer function, mixes (1-w)(c_a, a_a) + w(c_b, a_b) and composites front to back.
 *
 * The input is one vtkImageData holding three point arrays (InformationFusion's output
 * has all three): model A, model B and the weight (default "Source", 0 = A, 1 = B,
 * interpolated trilinearly so soft weights work too). When ArrayNameA/ArrayNameB are
 * unset, the names come from the input's field data strings "ArrayA" and "ArrayB".
 *
 * Transfer functions come from the vtkVolumeProperty: component 0 (GetRGBTransferFunction(0),
 * GetScalarOpacity(0), GetScalarOpacityUnitDistance(0)) classifies A, component 1 classifies B.
 * Shading (GetShade(0), ambient/diffuse/specular of component 0) uses a headlight and the
 * gradient of the mixed, range-normalized intensity. Cropping uses vtkVolumeMapper's
 * Cropping, CroppingRegionPlanes (data coordinates) and all 27 CroppingRegionFlags.
 *
 * The work is a CPU ray caster over std::thread, in the VTK-free Rendering/Core (so not
 * vtkSMPTools, whose default backend in Debian's build is Sequential although STDThread is
 * compiled in): rows are handed out one at a time and every pixel is computed by one thread
 * alone, so images are identical for any thread count.
 * The mathematics is in the VTK-free Rendering/Core (infofusion::render::FusionRayCaster).
 */
#ifndef vtkFusionVolumeMapper_h
#define vtkFusionVolumeMapper_h

#include "InfoFusionRenderingModule.h" // for export macro
#include "vtkVolumeMapper.h"

#include <memory> // for std::unique_ptr

class vtkImageData;
class vtkRayCastImageDisplayHelper;

class INFOFUSIONRENDERING_EXPORT vtkFusionVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkFusionVolumeMapper* New();
  vtkTypeMacro(vtkFusionVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Point-array names of model A and model B. Unset (nullptr or ""): read from the
  /// input's field data "ArrayA" / "ArrayB".
  vtkSetStringMacro(ArrayNameA);
  vtkGetStringMacro(ArrayNameA);
  vtkSetStringMacro(ArrayNameB);
  vtkGetStringMacro(ArrayNameB);
  ///@}

  ///@{
  /// Point array holding w (0 shows A, 1 shows B). Default "Source".
  vtkSetStringMacro(WeightArrayName);
  vtkGetStringMacro(WeightArrayName);
  ///@}

  /// How each model's colour c is found. Opacity always comes from the opacity functions.
  enum ColorModes
  {
    TRANSFER_FUNCTIONS = 0, ///< c_a = colour TF of A, c_b = colour TF of B
    RED_GREEN = 1,          ///< c_a = (a', 0, 0), c_b = (0, b', 0); a', b' in [0,1] over each colour TF's range
    GREY = 2                ///< c_a = (a', a', a'), c_b = (b', b', b')
  };
  vtkSetClampMacro(ColorMode, int, TRANSFER_FUNCTIONS, GREY);
  vtkGetMacro(ColorMode, int);

  /// Where the rays are cast. CPU (default): InfoFusion's ray caster, exact and identical
  /// for any thread count; the images of the baselines. GPU: VTK's OpenGL GPU ray caster
  /// with a shader that does the same mix (vtkFusionVolumeGPUPath), within the baselines'
  /// tolerance of the CPU picture. Interactive frames take the longer steps and the adaptive
  /// image sample distance (from the GPU mapper's time), but not the coarse level. A piece of
  /// a distributed image stays on the CPU, and so does a context that cannot run the GPU
  /// ray caster (with a warning, once).
  enum RenderPaths
  {
    CPU_PATH = 0,
    GPU_PATH = 1
  };
  vtkSetClampMacro(RenderPath, int, CPU_PATH, GPU_PATH);
  vtkGetMacro(RenderPath, int);
  /// Whether the last Render() went through the GPU path.
  vtkGetMacro(LastUsedGPU, bool);

  ///@{
  /// Distance between ray samples in world units. 0 (default): half the smallest spacing.
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /// One ray per ImageSampleDistance x ImageSampleDistance pixels (1 = every pixel);
  /// the image is stretched to the viewport.
  vtkSetClampMacro(ImageSampleDistance, int, 1, 16);
  vtkGetMacro(ImageSampleDistance, int);
  ///@}

  ///@{
  /// Interactive renders (the render window's DesiredUpdateRate above
  /// InteractiveUpdateRateThreshold, as during a mouse drag in ParaView or VTK's
  /// interactor, or ForceInteractive on) use these instead: a coarser image and longer steps
  /// (InteractiveImageSampleDistance is the finest; InteractiveFrameRate may coarsen it).
  vtkSetClampMacro(InteractiveImageSampleDistance, int, 1, 16);
  vtkGetMacro(InteractiveImageSampleDistance, int);
  vtkSetClampMacro(InteractiveSampleDistanceFactor, double, 1.0, 16.0);
  vtkGetMacro(InteractiveSampleDistanceFactor, double);
  vtkSetMacro(InteractiveUpdateRateThreshold, double);
  vtkGetMacro(InteractiveUpdateRateThreshold, double);
  vtkSetMacro(ForceInteractive, bool);
  vtkGetMacro(ForceInteractive, bool);
  vtkBooleanMacro(ForceInteractive, bool);
  ///@}

  ///@{
  /// Frames a second that interactive renders aim at (default 10). After each interactive
  /// frame the next one's image sample distance is adapted from the last one's ray-cast
  /// time, as vtkFixedPointVolumeRayCastMapper's AutoAdjustSampleDistances does: rays scale
  /// with 1 / distance^2, so distance * sqrt(seconds * rate / 0.8), kept within
  /// [InteractiveImageSampleDistance, MaximumInteractiveImageSampleDistance]. 0: the fixed
  /// InteractiveImageSampleDistance. Still frames are never adapted.
  vtkSetClampMacro(InteractiveFrameRate, double, 0.0, 1000.0);
  vtkGetMacro(InteractiveFrameRate, double);
  vtkSetClampMacro(MaximumInteractiveImageSampleDistance, double, 1.0, 16.0);
  vtkGetMacro(MaximumInteractiveImageSampleDistance, double);
  ///@}

  ///@{
  /// Interactive renders of a whole (not distributed) volume cast their rays through a
  /// coarser level of it (default on): about half the points along each axis, 1/8 of the
  /// memory, built once, on the first interactive frame after the volume changed. Still
  /// frames always use the full volume.
  vtkSetMacro(InteractiveCoarseLevel, bool);
  vtkGetMacro(InteractiveCoarseLevel, bool);
  vtkBooleanMacro(InteractiveCoarseLevel, bool);
  ///@}

  /// Whether the last Render() was interactive, the image sample distance it used, and
  /// whether its rays went through the coarser level.
  vtkGetMacro(LastInteractive, bool);
  vtkGetMacro(LastImageSampleDistance, double);
  vtkGetMacro(LastUsedCoarseLevel, bool);

  ///@{
  /// Start each ray a pixel-hashed fraction of a step late (default on): turns the rings
  /// a regular sample lattice draws on sharp surfaces into fine, fixed noise. Off gives
  /// vtkFixedPointVolumeRayCastMapper's sample positions.
  vtkSetMacro(Jittering, bool);
  vtkGetMacro(Jittering, bool);
  vtkBooleanMacro(Jittering, bool);
  ///@}

  ///@{
  /// Threads of the CPU ray caster. 0 (default): InfoFusion's default (INFOFUSION_NUM_THREADS
  /// or the hardware concurrency).
  vtkSetClampMacro(NumberOfThreads, int, 0, 256);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Distributed rendering: the extent of the whole image of which the input is a piece
  /// (ParaView's representation sets the pipeline's whole extent). The rays then sample
  /// the whole image's lattice, cropping planes apply to the whole image, and a face
  /// shared with a neighbouring piece (pieces share their boundary layer of points)
  /// leaves the samples on it to the piece above. Unset (empty, the default) or not
  /// containing the input's extent: the input is the whole image.
  vtkSetVector6Macro(WholeExtent, int);
  vtkGetVector6Macro(WholeExtent, int);
  ///@}

  ///@{
  /// The value ranges over which A and B are coded (16 bits) for the ray caster; a piece
  /// of a distributed image needs the whole image's, so that every piece codes a value
  /// alike. Unset (lo > hi, the default): the input's own finite range.
  vtkSetVector2Macro(DataRangeA, double);
  vtkGetVector2Macro(DataRangeA, double);
  vtkSetVector2Macro(DataRangeB, double);
  vtkGetVector2Macro(DataRangeB, double);
  ///@}

  /// Seconds the last Render() spent casting rays (not drawing the texture).
  vtkGetMacro(LastRayCastSeconds, double);
  /// Rays cast by the last Render() (pixels of the screen rectangle the volume covers).
  vtkGetMacro(LastRayCount, vtkIdType);
  /// Of those, the rays that met this input's (cropped) box: a piece's share in
  /// distributed rendering.
  vtkGetMacro(LastHitRayCount, vtkIdType);

  /// Renders the volume into the current framebuffer.
  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkFusionVolumeMapper();
  ~vtkFusionVolumeMapper() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  char* ArrayNameA = nullptr;
  char* ArrayNameB = nullptr;
  char* WeightArrayName = nullptr;
  int ColorMode = TRANSFER_FUNCTIONS;
  int RenderPath = CPU_PATH;
  bool LastUsedGPU = false;
  double SampleDistance = 0.0;
  int ImageSampleDistance = 1;
  int InteractiveImageSampleDistance = 2;
  double InteractiveSampleDistanceFactor = 2.0;
  double InteractiveUpdateRateThreshold = 1.0;
  bool ForceInteractive = false;
  double InteractiveFrameRate = 10.0;
  double MaximumInteractiveImageSampleDistance = 8.0;
  bool InteractiveCoarseLevel = true;
  bool LastInteractive = false;
  double LastImageSampleDistance = 1.0;
  bool LastUsedCoarseLevel = false;
  int NumberOfThreads = 0;
  bool Jittering = true;
  int WholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double DataRangeA[2] = { 1.0, 0.0 };
  double DataRangeB[2] = { 1.0, 0.0 };
  double LastRayCastSeconds = 0.0;
  vtkIdType LastRayCount = 0;
  vtkIdType LastHitRayCount = 0;

private:
  vtkFusionVolumeMapper(const vtkFusionVolumeMapper&) = delete;
  void operator=(const vtkFusionVolumeMapper&) = delete;

  struct Internals; // float copies of A, B, w and the empty-space grid, kept while the input is unchanged
  std::unique_ptr<Internals> Impl;

  ///@{
  /// Render's stages, as vtkFixedPointVolumeRayCastMapper's: the input and its arrays
  /// checked; the volume copy rebuilt when the input changed (per volume); transfer
  /// functions, matrices, settings and the screen rectangle (per image); the rays cast
  /// (the sub-volume); the image drawn. A stage that returns false ends the frame with
  /// nothing drawn (with an error where something is wrong).
  struct Frame;
  bool CheckInput(vtkVolume* vol, Frame& frame);
  bool FindArrays(Frame& frame);
  bool PerVolumeInitialization(const Frame& frame);
  bool PerImageInitialization(vtkRenderer* ren, vtkVolume* vol, Frame& frame);
  void RenderSubVolume(const Frame& frame);
  void DisplayRenderedImage(vtkRenderer* ren, vtkVolume* vol, const Frame& frame);
  /// The GPU path's frame in place of the last two; false (nothing drawn) when this context
  /// cannot run VTK's GPU ray caster.
  bool RenderOnGPU(vtkRenderer* ren, vtkVolume* vol, const Frame& frame);
  /// The interactive image sample distance adapted to InteractiveFrameRate.
  double AdaptedImageSampleDistance();
  /// Builds the coarser level if needed and moves the frame's view into its index space.
  void UseCoarseLevel(Frame& frame);
  ///@}
};

#endif
