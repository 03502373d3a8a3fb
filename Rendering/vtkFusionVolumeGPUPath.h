// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFusionVolumeGPUPath
 * @brief vtkFusionVolumeMapper's optional OpenGL path: the same SPEC section 8 mix done by
 * VTK's vtkOpenGLGPUVolumeRayCastMapper with a fragment-shader replacement.
 *
 * The GPU mapper's input wraps the CPU path's 16-bit codes (A, B, w and padding, 8 bytes a
 * voxel) without a copy, as one 4-component unsigned short array with independent
 * components; the shader replaces VTK's per-sample shading (`//VTK::Shading::Impl`) with
 * the mix:
 *   alpha = (1 - w) alpha_a + w alpha_b, c = (1 - w) c_a + w c_b (straight colours),
 *   alpha corrected as 1 - (1 - alpha)^(d / u) with A's and B's unit distances mixed by w,
 *   headlight shading on the analytic gradient of the trilinear (1 - w) a' + w b'.
 * The classification tables are the CPU path's own (colour modes included), handed to VTK
 * as transfer functions in code units, with VTK's own opacity correction made the identity
 * (the unit distance set to the sample distance) so that the correction comes after the mix
 * as on the CPU. Cropping is done in the shader as on the CPU path (index space, all 27
 * regions), and rays start where the CPU path's do, at the cropped sub-volume's entry, so
 * that both take the same samples; early ray termination and the image sample distance
 * are VTK's.
 *
 * Not for pieces of a distributed image (the mapper keeps those on the CPU path).
 */
#ifndef vtkFusionVolumeGPUPath_h
#define vtkFusionVolumeGPUPath_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // for members

#include <array>  // for std::array
#include <cstdint> // for uint8_t
#include <vector> // for std::vector

class vtkGPUVolumeRayCastMapper;
class vtkImageData;
class vtkMatrix4x4;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;
class vtkWindow;

namespace infofusion
{
namespace render
{
class FusionVolume;
struct RayCastSettings;
}
}

class vtkFusionVolumeGPUPath : public vtkObject
{
public:
  static vtkFusionVolumeGPUPath* New();
  vtkTypeMacro(vtkFusionVolumeGPUPath, vtkObject);

  /// One model's classification table as the CPU path samples it: `entries` rgba quads
  /// (straight colour) at lo + i (hi - lo) / (entries - 1), and the value range its 16-bit
  /// codes span.
  struct Table
  {
    const std::vector<float>* rgba = nullptr;
    double lo = 0.0, hi = 1.0;
    double codeLo = 0.0, codeHi = 1.0;
  };

  /// What one frame needs besides the codes.
  struct FrameSettings
  {
    const infofusion::render::RayCastSettings* settings = nullptr;
    std::array<double, 9> indexToWorld{}; ///< row-major, as RayCastView::indexToWorld
    double imageSampleDistance = 1.0;
    /// Index space: the box where the CPU path's rays start (the volume, or the cropped
    /// sub-volume); the cropping planes and flags are the settings'.
    std::array<double, 6> box{ { 0, 0, 0, 0, 0, 0 } };
    /// The CPU path's screen rectangle (x0, y0, width, height, in pixels of the viewport)
    /// that a picture rendered to an image is cut to.
    std::array<int, 4> rect{ { 0, 0, 0, 0 } };
  };

  /// Renders the codes of `volume`, laid on `input`'s grid (origin, spacing, direction), with
  /// `prop`'s matrix. `generation` changes whenever the codes were rebuilt (the texture is
  /// then uploaded again). Returns false, having drawn nothing, when this context cannot run
  /// VTK's GPU ray caster.
  /// With `image`, the picture goes there instead of to the screen (VTK's render-to-image),
  /// cut to frame.rect as premultiplied RGBA bytes, rows bottom-up, the CPU path's image:
  /// the mapper then draws it as it draws the CPU path's, and the two pictures take the
  /// same place (vtkRayCastImageDisplayHelper stretches an image of n pixels over n - 1
  /// texel spans, half a pixel at the edges, which a picture drawn directly would not have).
  bool Render(vtkRenderer* ren, vtkVolume* prop, vtkImageData* input,
    const infofusion::render::FusionVolume& volume, unsigned long generation, const Table& a,
    const Table& b, const FrameSettings& frame, std::vector<uint8_t>* image);

  /// Seconds the last Render() spent in the GPU mapper (including the texture upload).
  double GetLastRenderSeconds() const { return this->LastRenderSeconds; }

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkFusionVolumeGPUPath();
  ~vtkFusionVolumeGPUPath() override;

private:
  vtkFusionVolumeGPUPath(const vtkFusionVolumeGPUPath&) = delete;
  void operator=(const vtkFusionVolumeGPUPath&) = delete;

  void UpdateCodes(vtkImageData* input, const infofusion::render::FusionVolume& volume,
    unsigned long generation);
  void UpdateTables(const Table& a, const Table& b, double sampleDistance);
  void UpdateUniforms(const FrameSettings& frame);
  void CopyRectangle(const FrameSettings& frame, std::vector<uint8_t>& image);

  vtkSmartPointer<vtkGPUVolumeRayCastMapper> Mapper;
  vtkSmartPointer<vtkVolume> Volume;
  vtkSmartPointer<vtkVolumeProperty> Property;
  vtkSmartPointer<vtkImageData> Codes;
  unsigned long Generation = 0;
  bool HaveCodes = false;
  std::vector<float> LastTables[2];
  double LastTableRanges[2][4] = { { 0, 0, 0, 0 }, { 0, 0, 0, 0 } };
  double LastSampleDistance = 0.0;
  double LastRenderSeconds = 0.0;
};

#endif
