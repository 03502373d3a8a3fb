// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionVolumeMapper.h"

#include "vtkFusionVolumeGPUPath.h"

#include "FusionRayCaster.h"
#include "FusionVolume.h"
#include "ModelClassification.h"

#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
namespace render = infofusion::render;

constexpr int kTableSize = 4096;

/// The name stored in a field-data string array (InformationFusion's "ArrayA"/"ArrayB").
std::string FieldString(vtkImageData* image, const char* key)
{
  auto* strings = vtkStringArray::SafeDownCast(image->GetFieldData()->GetAbstractArray(key));
  return strings && strings->GetNumberOfValues() > 0 ? strings->GetValue(0) : std::string();
}

/// One model's table from component `index` of the property. Red/green and grey replace
/// the colours by a ramp over the colour function's range; opacity always comes from
/// the opacity function.
std::vector<float> SampleTransferFunction(vtkVolumeProperty* property, int index, int colorMode,
  double& lo, double& hi)
{
  const bool grey = property->GetColorChannels(index) == 1;
  vtkColorTransferFunction* colors = grey ? nullptr : property->GetRGBTransferFunction(index);
  vtkPiecewiseFunction* greys = grey ? property->GetGrayTransferFunction(index) : nullptr;
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(index);
  double colorRange[2];
  if (colors)
  {
    colors->GetRange(colorRange);
  }
  else
  {
    greys->GetRange(colorRange);
  }
  double opacityRange[2];
  opacity->GetRange(opacityRange);
  lo = std::min(colorRange[0], opacityRange[0]);
  hi = std::max(colorRange[1], opacityRange[1]);
  if (!(hi > lo))
  {
    hi = lo + 1.0;
  }
  std::vector<float> rgb(3 * kTableSize), alpha(kTableSize), rgba(4 * kTableSize);
  if (colors)
  {
    colors->GetTable(lo, hi, kTableSize, rgb.data());
  }
  else
  {
    std::vector<float> g(kTableSize);
    greys->GetTable(lo, hi, kTableSize, g.data());
    for (int i = 0; i < kTableSize; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = g[i];
    }
  }
  opacity->GetTable(lo, hi, kTableSize, alpha.data());
  const double colorSpan = colorRange[1] > colorRange[0] ? colorRange[1] - colorRange[0] : 1.0;
  for (int i = 0; i < kTableSize; ++i)
  {
    float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    if (colorMode != vtkFusionVolumeMapper::TRANSFER_FUNCTIONS)
    {
      const double value = lo + (hi - lo) * i / (kTableSize - 1);
      const float ramp =
        static_cast<float>(std::min(1.0, std::max(0.0, (value - colorRange[0]) / colorSpan)));
      if (colorMode == vtkFusionVolumeMapper::GREY)
      {
        r = g = b = ramp;
      }
      else
      {
        r = index == 0 ? ramp : 0.0f; // A in red, B in green, as in the thesis's figures
        g = index == 0 ? 0.0f : ramp;
        b = 0.0f;
      }
    }
    rgba[4 * i] = std::min(1.0f, std::max(0.0f, r));
    rgba[4 * i + 1] = std::min(1.0f, std::max(0.0f, g));
    rgba[4 * i + 2] = std::min(1.0f, std::max(0.0f, b));
    rgba[4 * i + 3] = std::min(1.0f, std::max(0.0f, alpha[i]));
  }
  return rgba;
}

void ToArray(vtkMatrix4x4* m, std::array<double, 16>& out)
{
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out[4 * r + c] = m->GetElement(r, c);
    }
  }
}

/// True when `extent` lies inside a valid `whole` extent.
bool InsideWhole(const int* extent, const int* whole)
{
  return whole[0] <= extent[0] && extent[1] <= whole[1] && whole[2] <= extent[2] &&
    extent[3] <= whole[3] && whole[4] <= extent[4] && extent[5] <= whole[5];
}

/// Index space (0 .. dims-1 from `first`) to world: the image's index-to-physical matrix,
/// then the prop's.
void IndexToWorld(vtkImageData* input, vtkVolume* vol, const int first[3], vtkMatrix4x4* out)
{
  vtkNew<vtkMatrix4x4> shift;
  shift->SetElement(0, 3, first[0]);
  shift->SetElement(1, 3, first[1]);
  shift->SetElement(2, 3, first[2]);
  vtkNew<vtkMatrix4x4> indexToData;
  vtkMatrix4x4::Multiply4x4(input->GetIndexToPhysicalMatrix(), shift, indexToData);
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), indexToData, out);
}

/// The 3x3 part of index-to-world into the view; returns the smallest world length of an
/// index step (the default sample distance is half of it).
double SetIndexToWorld(vtkMatrix4x4* indexToWorld, render::RayCastView& view)
{
  double minSpacing = VTK_DOUBLE_MAX;
  for (int r = 0; r < 3; ++r)
  {
    double column = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      view.indexToWorld[3 * r + c] = indexToWorld->GetElement(r, c);
      column += indexToWorld->GetElement(c, r) * indexToWorld->GetElement(c, r);
    }
    minSpacing = std::min(minSpacing, std::sqrt(column));
  }
  return minSpacing;
}

/// The box the rays may meet, in index space (the volume), and the box whose screen
/// rectangle is cast. A piece casts the rays of the whole image's screen rectangle (those
/// that miss the piece stop at once): vtkRayCastImageDisplayHelper stretches an image of n
/// pixels over n - 1 texels, so a piece's picture must have the whole image's size and
/// place to be resampled as the whole image's is.
void SubVolumeBoxes(const render::RayCastView& view, const int dims[3], bool piece,
  double box[6], double screenBox[6])
{
  for (int axis = 0; axis < 3; ++axis)
  {
    box[2 * axis] = double(view.offset[axis]);
    box[2 * axis + 1] = double(view.offset[axis] + dims[axis] - 1);
    screenBox[2 * axis] = 0.0;
    screenBox[2 * axis + 1] = piece ? double(view.wholeDims[axis] - 1) : box[2 * axis + 1];
    if (!piece)
    {
      screenBox[2 * axis] = box[2 * axis];
    }
  }
}

/// vtkVolumeMapper's cropping planes (world) into index space; the sub-volume flag
/// (0x2000) also narrows both boxes. False when everything is cropped away.
bool CropBoxes(const double planes[6], int flags, vtkImageData* input, const int first[3],
  render::RayCastSettings& settings, double box[6], double screenBox[6])
{
  settings.cropping = true;
  settings.croppingFlags = flags;
  const double* origin = input->GetOrigin();
  const double* spacing = input->GetSpacing();
  for (int axis = 0; axis < 3; ++axis)
  {
    double a = (planes[2 * axis] - origin[axis]) / spacing[axis] - first[axis];
    double b = (planes[2 * axis + 1] - origin[axis]) / spacing[axis] - first[axis];
    settings.croppingPlanes[2 * axis] = std::min(a, b);
    settings.croppingPlanes[2 * axis + 1] = std::max(a, b);
    if (settings.croppingFlags == 0x2000)
    {
      box[2 * axis] = std::max(box[2 * axis], settings.croppingPlanes[2 * axis]);
      box[2 * axis + 1] = std::min(box[2 * axis + 1], settings.croppingPlanes[2 * axis + 1]);
      screenBox[2 * axis] = std::max(screenBox[2 * axis], settings.croppingPlanes[2 * axis]);
      screenBox[2 * axis + 1] =
        std::min(screenBox[2 * axis + 1], settings.croppingPlanes[2 * axis + 1]);
    }
  }
  return !(box[0] > box[1] || box[2] > box[3] || box[4] > box[5]);
}

/// Casts only the rays of the screen rectangle the box covers (all of the viewport when a
/// corner lies behind the eye): sets view.rect. False when it is off screen.
bool ScreenRectangle(vtkMatrix4x4* indexToNdc, const double screenBox[6], render::RayCastView& view)
{
  view.rect = { { 0, 0, view.viewport[0], view.viewport[1] } };
  double xmin = VTK_DOUBLE_MAX, xmax = -VTK_DOUBLE_MAX, ymin = VTK_DOUBLE_MAX, ymax = -VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { screenBox[corner & 1], screenBox[2 + ((corner >> 1) & 1)],
      screenBox[4 + ((corner >> 2) & 1)], 1.0 };
    double q[4];
    indexToNdc->MultiplyPoint(p, q);
    if (q[3] <= 0.0)
    {
      return true; // behind the eye
    }
    xmin = std::min(xmin, q[0] / q[3]);
    xmax = std::max(xmax, q[0] / q[3]);
    ymin = std::min(ymin, q[1] / q[3]);
    ymax = std::max(ymax, q[1] / q[3]);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor((xmin + 1) * 0.5 * view.viewport[0])) - 1);
  const int x1 = std::min(view.viewport[0], static_cast<int>(std::ceil((xmax + 1) * 0.5 * view.viewport[0])) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor((ymin + 1) * 0.5 * view.viewport[1])) - 1);
  const int y1 = std::min(view.viewport[1], static_cast<int>(std::ceil((ymax + 1) * 0.5 * view.viewport[1])) + 1);
  if (x1 <= x0 || y1 <= y0)
  {
    return false; // off screen
  }
  view.rect = { { x0, y0, x1 - x0, y1 - y0 } };
  return true;
}

/// The depth (0 at the near plane, 1 at the far plane) at which the display helper is to
/// draw the image, for RenderTexture. Its default (a negative value) is the depth of the
/// volume's centre; but with the eye inside the volume the centre may lie behind the eye
/// (or past the far plane), where that depth is outside the clipping range and the whole
/// image would be clipped away: nothing drawn though the rays met the volume. There the
/// image goes to the nearest depth of the volume's box within the clipping range (the near
/// plane when part of the box is behind the eye). Elsewhere the default stands, so such
/// views draw as before.
float ImageDepth(vtkRenderer* ren, vtkVolume* vol)
{
  vtkMatrix4x4* worldToView =
    ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), 0, 1);
  // Depth of a world point, the helper's way; false when it is not in front of the eye.
  auto depthOf = [worldToView](const double p[3], double& z) {
    const double in[4] = { p[0], p[1], p[2], 1.0 };
    double q[4];
    worldToView->MultiplyPoint(in, q);
    z = q[2] / q[3];
    return q[3] > 0.0 && std::isfinite(z);
  };
  double z = 0.0;
  if (depthOf(vol->GetCenter(), z) && z >= -1.0 && z <= 1.0)
  {
    return -1.0f; // the helper's own choice draws the image (it takes this depth as NDC z)
  }
  const double* b = vol->GetBounds();
  double nearest = VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[3] = { b[corner & 1], b[2 + ((corner >> 1) & 1)], b[4 + ((corner >> 2) & 1)] };
    nearest = depthOf(p, z) ? std::min(nearest, z) : 0.0; // behind the eye: the near plane
    if (nearest <= 0.0)
    {
      break;
    }
  }
  return static_cast<float>(std::min(0.999, std::max(0.001, nearest)));
}
} // namespace

struct vtkFusionVolumeMapper::Internals
{
  render::FusionVolume Volume;
  // The coarser level for interactive frames, built from Volume when first needed.
  render::FusionVolume Coarse;
  bool CoarseValid = false;
  // The adaptive interactive image sample distance and the last interactive ray-cast time.
  double InteractiveStep = 0.0;
  double LastInteractiveSeconds = 0.0;
  // What the volume copy was made from; any change rebuilds it.
  vtkImageData* Source = nullptr;
  vtkDataArray* Arrays[3] = { nullptr, nullptr, nullptr };
  vtkMTimeType Times[4] = { 0, 0, 0, 0 };
  double Ranges[4] = { 1.0, 0.0, 1.0, 0.0 };
  render::ModelClassification ClassA, ClassB;
  std::vector<uint8_t> Image;
  vtkSmartPointer<vtkRayCastImageDisplayHelper> Display;
  // The GPU path, made when first used; Generation counts rebuilds of Volume for it.
  vtkSmartPointer<vtkFusionVolumeGPUPath> Gpu;
  unsigned long Generation = 0;
  bool WarnedNoGpu = false;
};

vtkStandardNewMacro(vtkFusionVolumeMapper);

vtkFusionVolumeMapper::vtkFusionVolumeMapper()
  : Impl(new Internals)
{
  this->SetWeightArrayName("Source");
}

vtkFusionVolumeMapper::~vtkFusionVolumeMapper()
{
  this->SetArrayNameA(nullptr);
  this->SetArrayNameB(nullptr);
  this->SetWeightArrayName(nullptr);
}

int vtkFusionVolumeMapper::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

void vtkFusionVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Impl->Display)
  {
    this->Impl->Display->ReleaseGraphicsResources(window);
  }
  if (this->Impl->Gpu)
  {
    this->Impl->Gpu->ReleaseGraphicsResources(window);
  }
}

/// What one frame's stages hand on to the next.
struct vtkFusionVolumeMapper::Frame
{
  vtkImageData* Input = nullptr;
  vtkVolumeProperty* Property = nullptr;
  int Dims[3] = { 0, 0, 0 };
  std::string Names[3];
  vtkDataArray* Arrays[3] = { nullptr, nullptr, nullptr };
  render::RayCastView View;
  render::RayCastSettings Settings;
  bool Interactive = false;
  bool Coarse = false; // the rays go through Internals::Coarse
  double Step = 1.0;   // image sample distance
  bool Gpu = false;    // the GPU path renders this frame
  // Where rays start, in index space: the volume or the cropped sub-volume.
  double Box[6] = { 0, 0, 0, 0, 0, 0 };
  // The classification tables and their value ranges (for the GPU path).
  std::vector<float> Tables[2];
  double TableRanges[2][2] = { { 0, 1 }, { 0, 1 } };
};

void vtkFusionVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->LastRayCount = 0;
  this->LastHitRayCount = 0;
  this->LastRayCastSeconds = 0.0;
  Frame frame;
  if (!this->CheckInput(vol, frame))
  {
    return;
  }
  try
  {
    this->LastUsedGPU = false;
    if (!this->PerVolumeInitialization(frame) || !this->PerImageInitialization(ren, vol, frame))
    {
      return;
    }
    if (frame.Gpu && this->RenderOnGPU(ren, vol, frame))
    {
      this->LastUsedGPU = true;
      this->LastInteractive = frame.Interactive;
      this->LastImageSampleDistance = frame.Step;
      this->LastUsedCoarseLevel = false;
      return;
    }
    if (frame.Gpu && !this->Impl->WarnedNoGpu)
    {
      vtkWarningMacro("Fusion volume: this OpenGL context cannot run VTK's GPU ray caster; "
                      "the CPU path renders instead.");
      this->Impl->WarnedNoGpu = true;
    }
    this->RenderSubVolume(frame);
    this->LastInteractive = frame.Interactive;
    this->LastImageSampleDistance = frame.Step;
    this->LastUsedCoarseLevel = frame.Coarse;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Fusion volume: " << e.what());
    return;
  }
  this->DisplayRenderedImage(ren, vol, frame);
}

bool vtkFusionVolumeMapper::CheckInput(vtkVolume* vol, Frame& frame)
{
  if (vtkAlgorithm* producer = this->GetInputAlgorithm())
  {
    producer->Update();
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  if (!input)
  {
    vtkErrorMacro("Fusion volume: no input image.");
    return false;
  }
  if (input->GetNumberOfPoints() == 0)
  {
    return false; // an empty piece (a rank without data in distributed rendering): nothing to draw
  }
  int* dims = frame.Dims;
  input->GetDimensions(dims);
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    const int* w = this->WholeExtent;
    if (InsideWhole(input->GetExtent(), w) && w[0] < w[1] && w[2] < w[3] && w[4] < w[5])
    {
      return false; // a piece of no cells (one layer of points) of a volume that has some
    }
    vtkErrorMacro("Fusion volume: the image must have at least 2 points along each axis, it has "
      << dims[0] << " x " << dims[1] << " x " << dims[2] << ".");
    return false;
  }
  frame.Input = input;
  if (!this->FindArrays(frame))
  {
    return false;
  }
  frame.Property = vol->GetProperty();
  if (!frame.Property)
  {
    vtkErrorMacro("Fusion volume: the volume has no property.");
    return false;
  }
  return true;
}

bool vtkFusionVolumeMapper::FindArrays(Frame& frame)
{
  vtkImageData* input = frame.Input;
  std::string* names = frame.Names;
  names[0] = this->ArrayNameA && *this->ArrayNameA ? this->ArrayNameA : FieldString(input, "ArrayA");
  names[1] = this->ArrayNameB && *this->ArrayNameB ? this->ArrayNameB : FieldString(input, "ArrayB");
  names[2] = this->WeightArrayName ? this->WeightArrayName : "";
  const char* roles[3] = { "model A", "model B", "weight" };
  vtkDataArray** arrays = frame.Arrays;
  for (int c = 0; c < 3; ++c)
  {
    arrays[c] = names[c].empty() ? nullptr : input->GetPointData()->GetArray(names[c].c_str());
    if (!arrays[c] && names[c].empty())
    {
      vtkErrorMacro("Fusion volume: no array is named for "
        << roles[c]
        << (c < 2 ? ": set ArrayName" + std::string(c == 0 ? "A" : "B") +
                 ", or render InformationFusion's output, whose field data '" +
                 std::string(c == 0 ? "ArrayA" : "ArrayB") + "' names it."
                  : std::string(": set WeightArrayName."))
        );
      return false;
    }
    if (!arrays[c])
    {
      vtkErrorMacro("Fusion volume: the input has no point array '" << names[c] << "' for "
                                                                     << roles[c] << ".");
      return false;
    }
    if (arrays[c]->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Fusion volume: array '" << names[c] << "' for " << roles[c] << " has "
                                             << arrays[c]->GetNumberOfComponents()
                                             << " components; it needs one.");
      return false;
    }
  }
  return true;
}

bool vtkFusionVolumeMapper::PerVolumeInitialization(const Frame& frame)
{
  Internals& impl = *this->Impl;
  vtkImageData* input = frame.Input;
  vtkDataArray* const* arrays = frame.Arrays;
  const vtkMTimeType times[4] = { input->GetMTime(), arrays[0]->GetMTime(),
    arrays[1]->GetMTime(), arrays[2]->GetMTime() };
  const double ranges[4] = { this->DataRangeA[0], this->DataRangeA[1], this->DataRangeB[0],
    this->DataRangeB[1] };
  if (!impl.Volume.empty() && impl.Source == input && std::equal(arrays, arrays + 3, impl.Arrays) &&
    std::equal(times, times + 4, impl.Times) && std::equal(ranges, ranges + 4, impl.Ranges))
  {
    return true; // the copy is current
  }
  impl.Volume.reset(frame.Dims);
  ++impl.Generation;
  impl.CoarseValid = false;
  impl.InteractiveStep = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    const auto channel = static_cast<render::FusionVolume::Channel>(c);
    render::FusionVolume::Range range = c < 2
      ? render::FusionVolume::Range{ ranges[2 * c], ranges[2 * c + 1] }
      : render::FusionVolume::Range{ 1.0, 0.0 };
    if (c < 2 && !(range.lo <= range.hi))
    {
      // The array's finite range, which VTK keeps in the array's information keyed on its
      // modification time (and InfoFusion's filters leave there): the same min..max of the
      // finite values that FusionVolume would otherwise find in a pass of its own.
      double r[2];
      arrays[c]->GetFiniteRange(r, 0);
      range = render::FusionVolume::Range{ r[0], r[1] };
    }
    void* values = arrays[c]->GetVoidPointer(0);
    switch (arrays[c]->GetDataType())
    {
      vtkTemplateMacro(
        impl.Volume.setChannel(channel, static_cast<const VTK_TT*>(values), range));
      default:
        vtkErrorMacro("Fusion volume: array '" << frame.Names[c] << "' has an unsupported type "
                                               << arrays[c]->GetDataTypeAsString() << ".");
        impl.Source = nullptr;
        return false;
    }
  }
  impl.Volume.finish();
  impl.Source = input;
  std::copy(arrays, arrays + 3, impl.Arrays);
  std::copy(times, times + 4, impl.Times);
  std::copy(ranges, ranges + 4, impl.Ranges);
  return true;
}

bool vtkFusionVolumeMapper::PerImageInitialization(vtkRenderer* ren, vtkVolume* vol, Frame& frame)
{
  Internals& impl = *this->Impl;
  vtkImageData* input = frame.Input;
  vtkVolumeProperty* property = frame.Property;
  // (The table is sampled before its range is read: argument order is unspecified.)
  double* ranges = frame.TableRanges[0];
  frame.Tables[0] = SampleTransferFunction(property, 0, this->ColorMode, ranges[0], ranges[1]);
  impl.ClassA.assign(frame.Tables[0], ranges[0], ranges[1], impl.Volume.rangeA());
  ranges = frame.TableRanges[1];
  frame.Tables[1] = SampleTransferFunction(property, 1, this->ColorMode, ranges[0], ranges[1]);
  impl.ClassB.assign(frame.Tables[1], ranges[0], ranges[1], impl.Volume.rangeB());

  // Index space (0 .. dims-1, or the whole image's for a piece) to world, then to NDC.
  int extent[6];
  input->GetExtent(extent);
  const int* whole = this->WholeExtent;
  const bool piece = InsideWhole(extent, whole) && !std::equal(extent, extent + 6, whole);
  frame.Gpu = this->RenderPath == GPU_PATH && !piece;
  // The first point of index space: the input's, or the whole image's.
  const int first[3] = { piece ? whole[0] : extent[0], piece ? whole[2] : extent[2],
    piece ? whole[4] : extent[4] };
  vtkNew<vtkMatrix4x4> indexToWorld;
  IndexToWorld(input, vol, first, indexToWorld);
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return false;
  }
  vtkMatrix4x4* worldToNdc =
    ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  vtkNew<vtkMatrix4x4> indexToNdc, ndcToIndex;
  vtkMatrix4x4::Multiply4x4(worldToNdc, indexToWorld, indexToNdc);
  vtkMatrix4x4::Invert(indexToNdc, ndcToIndex);

  render::RayCastView& view = frame.View;
  ToArray(ndcToIndex, view.ndcToIndex);
  if (piece)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      view.offset[axis] = extent[2 * axis] - whole[2 * axis];
      view.wholeDims[axis] = whole[2 * axis + 1] - whole[2 * axis] + 1;
    }
  }
  const double minSpacing = SetIndexToWorld(indexToWorld, view);

  vtkRenderWindow* window = ren->GetRenderWindow();
  const bool interactive = this->ForceInteractive ||
    (window && window->GetDesiredUpdateRate() > this->InteractiveUpdateRateThreshold);
  frame.Interactive = interactive;
  double step = interactive ? this->InteractiveImageSampleDistance : this->ImageSampleDistance;
  if (interactive && this->InteractiveFrameRate > 0.0)
  {
    step = this->AdaptedImageSampleDistance();
  }
  frame.Step = step;
  view.viewport = { { std::max(1, static_cast<int>(std::ceil(width / step - 1e-9))),
    std::max(1, static_cast<int>(std::ceil(height / step - 1e-9))) } };

  render::RayCastSettings& settings = frame.Settings;
  settings.sampleDistance = (this->SampleDistance > 0.0 ? this->SampleDistance : 0.5 * minSpacing) *
    (interactive ? this->InteractiveSampleDistanceFactor : 1.0);
  settings.unitDistanceA = property->GetScalarOpacityUnitDistance(0);
  settings.unitDistanceB = property->GetScalarOpacityUnitDistance(1);
  settings.shade = property->GetShade(0) != 0;
  settings.ambient = static_cast<float>(property->GetAmbient(0));
  settings.diffuse = static_cast<float>(property->GetDiffuse(0));
  settings.specular = static_cast<float>(property->GetSpecular(0));
  settings.specularPower = static_cast<float>(property->GetSpecularPower(0));
  settings.threads = this->NumberOfThreads;
  settings.jitter = this->Jittering;

  // The box the rays may meet, in index space: the volume, or the cropped sub-volume.
  double* box = frame.Box;
  double screenBox[6];
  SubVolumeBoxes(view, frame.Dims, piece, box, screenBox);
  if (this->Cropping &&
    !CropBoxes(this->CroppingRegionPlanes, this->CroppingRegionFlags, input, first, settings, box,
      screenBox))
  {
    return false; // everything cropped away
  }
  if (!ScreenRectangle(indexToNdc, screenBox, view))
  {
    return false;
  }
  if (interactive && this->InteractiveCoarseLevel && !piece && !frame.Gpu)
  {
    this->UseCoarseLevel(frame);
  }
  return true;
}

double vtkFusionVolumeMapper::AdaptedImageSampleDistance()
{
  Internals& impl = *this->Impl;
  const double lo = this->InteractiveImageSampleDistance;
  const double hi = std::max(lo, this->MaximumInteractiveImageSampleDistance);
  if (!(impl.InteractiveStep > 0.0) || !(impl.LastInteractiveSeconds > 0.0))
  {
    impl.InteractiveStep = lo; // the first interactive frame since the volume changed
    return lo;
  }
  // Rays (and so seconds) scale with about 1 / step^2; aim at 70 % of the frame's time: the
  // rest is the texture, the other props and ParaView's own work (15 ms a frame at
  // 512 x 512 here), and the rays' fixed costs make the scaling fall short of 1 / step^2.
  const double budget = 0.7 / this->InteractiveFrameRate;
  const double wanted = impl.InteractiveStep * std::sqrt(impl.LastInteractiveSeconds / budget);
  impl.InteractiveStep = std::min(hi, std::max(lo, wanted));
  return impl.InteractiveStep;
}

void vtkFusionVolumeMapper::UseCoarseLevel(Frame& frame)
{
  Internals& impl = *this->Impl;
  if (!impl.CoarseValid)
  {
    impl.Coarse.downsample(impl.Volume);
    impl.CoarseValid = true;
  }
  // Fine index = coarse index * scale, per axis: the views' matrices and the cropping
  // planes go over to the coarse index space. The sample distance (world units) stays.
  const std::array<double, 3>& scale = impl.Coarse.scale();
  render::RayCastView& view = frame.View;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      view.ndcToIndex[4 * r + c] /= scale[r];
    }
    for (int c = 0; c < 3; ++c)
    {
      view.indexToWorld[3 * r + c] *= scale[c];
    }
    frame.Settings.croppingPlanes[2 * r] /= scale[r];
    frame.Settings.croppingPlanes[2 * r + 1] /= scale[r];
  }
  frame.Coarse = true;
}

void vtkFusionVolumeMapper::RenderSubVolume(const Frame& frame)
{
  Internals& impl = *this->Impl;
  const std::array<int, 4>& rect = frame.View.rect;
  impl.Image.resize(size_t(rect[2]) * rect[3] * 4);
  const auto start = std::chrono::steady_clock::now();
  render::RayCastStatistics statistics;
  render::castRays(frame.Coarse ? impl.Coarse : impl.Volume,
    impl.ClassA,
    impl.ClassB,
    frame.View,
    frame.Settings,
    impl.Image.data(),
    &statistics);
  this->LastRayCastSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (frame.Interactive)
  {
    impl.LastInteractiveSeconds = this->LastRayCastSeconds;
  }
  this->LastRayCount = static_cast<vtkIdType>(rect[2]) * rect[3];
  this->LastHitRayCount = static_cast<vtkIdType>(statistics.rays);
}

void vtkFusionVolumeMapper::DisplayRenderedImage(vtkRenderer* ren, vtkVolume* vol, const Frame& frame)
{
  Internals& impl = *this->Impl;
  if (!impl.Display)
  {
    impl.Display.TakeReference(vtkRayCastImageDisplayHelper::New());
    if (!impl.Display)
    {
      vtkErrorMacro("Fusion volume: no ray-cast image display helper; the application must "
                    "initialise VTK::RenderingVolumeOpenGL2.");
      return;
    }
    impl.Display->PreMultipliedColorsOn();
  }
  const std::array<int, 4>& rect = frame.View.rect;
  int memorySize[2] = { rect[2], rect[3] };
  int origin[2] = { rect[0], rect[1] };
  int viewport[2] = { frame.View.viewport[0], frame.View.viewport[1] };
  impl.Display->RenderTexture(
    vol, ren, memorySize, viewport, memorySize, origin, ImageDepth(ren, vol), impl.Image.data());
}

bool vtkFusionVolumeMapper::RenderOnGPU(vtkRenderer* ren, vtkVolume* vol, const Frame& frame)
{
  Internals& impl = *this->Impl;
  if (!impl.Gpu)
  {
    impl.Gpu = vtkSmartPointer<vtkFusionVolumeGPUPath>::New();
  }
  vtkFusionVolumeGPUPath::Table tables[2];
  const render::FusionVolume::Range codes[2] = { impl.Volume.rangeA(), impl.Volume.rangeB() };
  for (int m = 0; m < 2; ++m)
  {
    tables[m].rgba = &frame.Tables[m];
    tables[m].lo = frame.TableRanges[m][0];
    tables[m].hi = frame.TableRanges[m][1];
    tables[m].codeLo = codes[m].lo;
    tables[m].codeHi = codes[m].hi;
  }
  vtkFusionVolumeGPUPath::FrameSettings settings;
  settings.settings = &frame.Settings;
  settings.indexToWorld = frame.View.indexToWorld;
  settings.imageSampleDistance = frame.Step;
  std::copy(frame.Box, frame.Box + 6, settings.box.begin());
  settings.rect = frame.View.rect;
  // Frames of one ray a pixel go through an image drawn as the CPU path's (the same
  // picture, within the baselines' tolerance); coarser ones straight to the screen.
  const bool toImage = frame.Step == 1.0;
  const bool drawn = impl.Gpu->Render(ren, vol, frame.Input, impl.Volume, impl.Generation,
    tables[0], tables[1], settings, toImage ? &impl.Image : nullptr);
  if (!drawn)
  {
    return false;
  }
  this->LastRayCastSeconds = impl.Gpu->GetLastRenderSeconds();
  if (frame.Interactive)
  {
    // The adaptive image sample distance works from it as from the CPU path's rays (where
    // the GPU works asynchronously this is the submission time only, and the distance stays
    // at its minimum).
    impl.LastInteractiveSeconds = this->LastRayCastSeconds;
  }
  this->LastRayCount = static_cast<vtkIdType>(frame.View.rect[2]) * frame.View.rect[3];
  this->LastHitRayCount = this->LastRayCount;
  if (toImage)
  {
    this->DisplayRenderedImage(ren, vol, frame);
  }
  return true;
}

void vtkFusionVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ArrayNameA: " << (this->ArrayNameA ? this->ArrayNameA : "(from field data)") << "\n";
  os << indent << "ArrayNameB: " << (this->ArrayNameB ? this->ArrayNameB : "(from field data)") << "\n";
  os << indent << "WeightArrayName: " << (this->WeightArrayName ? this->WeightArrayName : "(none)") << "\n";
  os << indent << "ColorMode: " << this->ColorMode << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "InteractiveImageSampleDistance: " << this->InteractiveImageSampleDistance << "\n";
  os << indent << "InteractiveSampleDistanceFactor: " << this->InteractiveSampleDistanceFactor << "\n";
  os << indent << "InteractiveFrameRate: " << this->InteractiveFrameRate << "\n";
  os << indent
     << "MaximumInteractiveImageSampleDistance: " << this->MaximumInteractiveImageSampleDistance
     << "\n";
  os << indent << "InteractiveCoarseLevel: " << this->InteractiveCoarseLevel << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Jittering: " << this->Jittering << "\n";
  os << indent << "WholeExtent: " << this->WholeExtent[0] << " " << this->WholeExtent[1] << " "
     << this->WholeExtent[2] << " " << this->WholeExtent[3] << " " << this->WholeExtent[4] << " "
     << this->WholeExtent[5] << "\n";
  os << indent << "DataRangeA: " << this->DataRangeA[0] << " " << this->DataRangeA[1] << "\n";
  os << indent << "DataRangeB: " << this->DataRangeB[0] << " " << this->DataRangeB[1] << "\n";
  os << indent << "RenderPath: " << (this->RenderPath == GPU_PATH ? "GPU" : "CPU")
     << " (the last frame: " << (this->LastUsedGPU ? "GPU" : "CPU") << ")\n";
}
