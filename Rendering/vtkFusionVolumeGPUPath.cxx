// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionVolumeGPUPath.h"

#include "FusionRayCaster.h"
#include "FusionVolume.h"

#include "vtkColorTransferFunction.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProperty.h"
#include "vtkUniforms.h"
#include "vtkUnsignedShortArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace
{
namespace render = infofusion::render;

/// The per-sample work of SPEC section 8, in place of VTK's `//VTK::Shading::Impl`. The
/// texture holds codes / 65535; with the component ranges set to the whole code span,
/// VTK's scale and bias leave scalar = code / 65535, so scalar.z is w itself, and
/// computeOpacity / computeColor look up the tables (given in code units) of component
/// 0 (A) and 1 (B). VTK's own table correction is the identity (unit distance = sample
/// distance): the correction is made here, after the mix, as on the CPU path.
const char* const kStartSample = R"GLSL(//VTK::Shading::Init
  {
    // Start where the CPU path's rays start: at the entry into the box (the cropped
    // sub-volume), jittered by the CPU path's fraction of a step. VTK's own start is one
    // full step past the volume's entry (its jittering is off: g_rayJitter = g_dirStep).
    vec3 entry = g_dataPos - g_rayJitter;
    vec3 lo = (fusion_boxLo + vec3(0.5)) / fusion_dims;
    vec3 hi = (fusion_boxHi + vec3(0.5)) / fusion_dims;
    vec3 dir = g_dirStep;
    float tIn = 0.0;
    for (int axis = 0; axis < 3; ++axis)
    {
      if (dir[axis] != 0.0)
      {
        float a = (lo[axis] - entry[axis]) / dir[axis];
        float b = (hi[axis] - entry[axis]) / dir[axis];
        tIn = max(tIn, min(a, b));
      }
    }
    float late = 0.0;
    if (fusion_jitter != 0)
    {
      // The CPU path's jitter: the same hash of the pixel (lowbias32), the same fraction.
      ivec2 pixel = ivec2(floor(gl_FragCoord.xy - in_windowLowerLeftCorner));
      uint h = uint(pixel.x) * 0x9E3779B1u ^ uint(pixel.y) * 0x85EBCA77u;
      h ^= h >> 16;
      h *= 0x7FEB352Du;
      h ^= h >> 15;
      h *= 0x846CA68Bu;
      h ^= h >> 16;
      late = float(h) * (1.0 / 4294967296.0);
    }
    vec3 start = entry + (tIn + late) * dir;
    float len2 = dot(dir, dir);
    g_currentT += len2 > 0.0 ? dot(start - g_dataPos, dir) / len2 : 0.0;
    g_dataPos = start;
  }
)GLSL";

const char* const kMixSample = R"GLSL(
    vec3 fusion_index = g_dataPos * fusion_dims - vec3(0.5);
    if (fusion_cropping != 0)
    {
      // vtkVolumeMapper's 27 regions, as the CPU path tests them.
      int region = 0;
      int weight = 1;
      for (int axis = 0; axis < 3; ++axis)
      {
        float x = fusion_index[axis];
        int r = x < fusion_cropLo[axis] ? 0 : (x > fusion_cropHi[axis] ? 2 : 1);
        region += r * weight;
        weight *= 3;
      }
      g_skip = ((fusion_cropFlags >> region) & 1) == 0;
    }
    if (!g_skip)
    {
      vec4 scalar = texture3D(in_volume[0], g_dataPos);
      scalar = scalar * in_volume_scale[0] + in_volume_bias[0];
      float w = clamp(scalar.z, 0.0, 1.0);
      float alphaA = w < 1.0 ? computeOpacity(scalar, 0) : 0.0;
      float alphaB = w > 0.0 ? computeOpacity(scalar, 1) : 0.0;
      float alpha = (1.0 - w) * alphaA + w * alphaB;
      if (alpha > 0.0)
      {
        vec3 ca = w < 1.0 ? computeColor(scalar, alphaA, 0).rgb : vec3(0.0);
        vec3 cb = w > 0.0 ? computeColor(scalar, alphaB, 1).rgb : vec3(0.0);
        vec3 c = (1.0 - w) * ca + w * cb;
        float rest = clamp(1.0 - alpha, 0.0, 1.0);
        float alphaC =
          1.0 - ((1.0 - w) * pow(rest, fusion_exponentA) + w * pow(rest, fusion_exponentB));
        if (fusion_shade != 0)
        {
          // The analytic gradient of the trilinear mixed intensity in the sample's cell.
          vec3 q = clamp(fusion_index, vec3(0.0), fusion_dims - vec3(1.0));
          vec3 cellF = min(floor(q), fusion_dims - vec3(2.0));
          ivec3 cell = ivec3(cellF);
          vec3 f = q - cellF;
          float sv[8];
          for (int k = 0; k < 8; ++k)
          {
            ivec3 corner = cell + ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            vec4 t = texelFetch(in_volume[0], corner, 0);
            sv[k] = (1.0 - t.z) * t.x + t.z * t.y;
          }
          vec3 g;
          g.x = (1.0 - f.y) * (1.0 - f.z) * (sv[1] - sv[0]) + f.y * (1.0 - f.z) * (sv[3] - sv[2]) +
            (1.0 - f.y) * f.z * (sv[5] - sv[4]) + f.y * f.z * (sv[7] - sv[6]);
          g.y = (1.0 - f.x) * (1.0 - f.z) * (sv[2] - sv[0]) + f.x * (1.0 - f.z) * (sv[3] - sv[1]) +
            (1.0 - f.x) * f.z * (sv[6] - sv[4]) + f.x * f.z * (sv[7] - sv[5]);
          g.z = (1.0 - f.x) * (1.0 - f.y) * (sv[4] - sv[0]) + f.x * (1.0 - f.y) * (sv[5] - sv[1]) +
            (1.0 - f.x) * f.y * (sv[6] - sv[2]) + f.x * f.y * (sv[7] - sv[3]);
          vec3 n = vec3(dot(fusion_normal0, g), dot(fusion_normal1, g), dot(fusion_normal2, g));
          vec3 di = g_dirStep;
          vec3 d =
            vec3(dot(fusion_toWorld0, di), dot(fusion_toWorld1, di), dot(fusion_toWorld2, di));
          float norm = length(n);
          float diffuse = 0.0;
          float specular = 0.0;
          if (norm > 1e-7 && length(d) > 0.0)
          {
            // Two-sided headlight, as on the CPU path.
            float ndotl = abs(dot(n, -normalize(d)) / norm);
            diffuse = fusion_diffuse * ndotl;
            specular = fusion_specular * pow(ndotl, fusion_specularPower);
          }
          c = min(vec3(1.0), c * (fusion_ambient + diffuse) + vec3(specular));
        }
        g_srcColor = vec4(c * alphaC, alphaC);
        g_fragColor = (1.0 - g_fragColor.a) * g_srcColor + g_fragColor;
      }
    }
)GLSL";

/// Both range caches of every component set to the whole 16-bit span: VTK would otherwise
/// scan the 4 x N codes for them (seconds at clinical size), and the whole span makes the
/// texture's scale and bias the plain code / 65535 that the shader relies on.
void SetWholeCodeRanges(vtkDataArray* array)
{
  const double span[2] = { 0.0, render::FusionVolume::kMaxCode };
  vtkInformation* info = array->GetInformation();
  for (vtkInformationInformationVectorKey* key :
    { vtkAbstractArray::PER_COMPONENT(), vtkAbstractArray::PER_FINITE_COMPONENT() })
  {
    vtkNew<vtkInformationVector> per;
    per->SetNumberOfInformationObjects(array->GetNumberOfComponents());
    for (int c = 0; c < array->GetNumberOfComponents(); ++c)
    {
      per->GetInformationObject(c)->Set(vtkDataArray::COMPONENT_RANGE(), span, 2);
    }
    info->Set(key, per);
  }
}

/// A table's entries as transfer functions of the code (x = code of the entry's value).
void TableToFunctions(const vtkFusionVolumeGPUPath::Table& table,
  vtkColorTransferFunction* colors, vtkPiecewiseFunction* opacity)
{
  const std::vector<float>& rgba = *table.rgba;
  const int n = static_cast<int>(rgba.size() / 4);
  const double span = table.codeHi > table.codeLo ? table.codeHi - table.codeLo : 1.0;
  const double toCode = render::FusionVolume::kMaxCode / span;
  std::vector<double> rgbNodes(4 * size_t(n)), alphaNodes(2 * size_t(n));
  for (int i = 0; i < n; ++i)
  {
    const double value = table.lo + (table.hi - table.lo) * i / (n - 1);
    const double code = (value - table.codeLo) * toCode;
    rgbNodes[4 * i] = alphaNodes[2 * i] = code;
    for (int c = 0; c < 3; ++c)
    {
      rgbNodes[4 * i + 1 + c] = rgba[4 * i + c];
    }
    alphaNodes[2 * i + 1] = rgba[4 * i + 3];
  }
  colors->RemoveAllPoints();
  colors->SetColorSpaceToRGB();
  colors->FillFromDataPointer(n, rgbNodes.data());
  opacity->RemoveAllPoints();
  opacity->FillFromDataPointer(n, alphaNodes.data());
}

/// Row r of a row-major 3x3 as a float vec3.
void SetRow(vtkUniforms* uniforms, const char* name, const double* m, int r)
{
  const float row[3] = { float(m[3 * r]), float(m[3 * r + 1]), float(m[3 * r + 2]) };
  uniforms->SetUniform3f(name, row);
}
} // namespace

vtkStandardNewMacro(vtkFusionVolumeGPUPath);

vtkFusionVolumeGPUPath::vtkFusionVolumeGPUPath()
  : Mapper(vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New())
  , Volume(vtkSmartPointer<vtkVolume>::New())
  , Property(vtkSmartPointer<vtkVolumeProperty>::New())
{
  this->Mapper->AutoAdjustSampleDistancesOff();
  this->Mapper->LockSampleDistanceToInputSpacingOff();
  this->Mapper->SetBlendModeToComposite();
  this->Property->IndependentComponentsOn();
  this->Property->SetInterpolationTypeToLinear();
  this->Property->ShadeOff();
  for (int c = 0; c < render::FusionVolume::kStride; ++c)
  {
    // Components 2 (w) and 3 (padding) are never classified: transparent black.
    vtkNew<vtkColorTransferFunction> colors;
    colors->AddRGBPoint(0.0, 0.0, 0.0, 0.0);
    colors->AddRGBPoint(render::FusionVolume::kMaxCode, 0.0, 0.0, 0.0);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(render::FusionVolume::kMaxCode, 0.0);
    this->Property->SetColor(c, colors);
    this->Property->SetScalarOpacity(c, opacity);
  }
  this->Volume->SetMapper(this->Mapper);
  this->Volume->SetProperty(this->Property);
  this->Volume->GetShaderProperty()->AddFragmentShaderReplacement(
    "//VTK::Shading::Init", true, kStartSample, false);
  this->Volume->GetShaderProperty()->AddFragmentShaderReplacement(
    "//VTK::Shading::Impl", true, kMixSample, false);
}

vtkFusionVolumeGPUPath::~vtkFusionVolumeGPUPath() = default;

void vtkFusionVolumeGPUPath::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Mapper->ReleaseGraphicsResources(window);
}

void vtkFusionVolumeGPUPath::UpdateCodes(
  vtkImageData* input, const render::FusionVolume& volume, unsigned long generation)
{
  if (this->HaveCodes && generation == this->Generation)
  {
    return;
  }
  auto codes = vtkSmartPointer<vtkImageData>::New();
  codes->SetExtent(input->GetExtent());
  codes->SetOrigin(input->GetOrigin());
  codes->SetSpacing(input->GetSpacing());
  codes->SetDirectionMatrix(input->GetDirectionMatrix());
  const auto& dims = volume.dimensions();
  const vtkIdType values = vtkIdType(dims[0]) * dims[1] * dims[2] * render::FusionVolume::kStride;
  vtkNew<vtkUnsignedShortArray> array;
  array->SetName("FusionCodes");
  array->SetNumberOfComponents(render::FusionVolume::kStride);
  // save = 1: the array only borrows the CPU path's codes (no copy; the mapper keeps them).
  array->SetVoidArray(const_cast<uint16_t*>(volume.voxels()), values, 1);
  SetWholeCodeRanges(array);
  codes->GetPointData()->SetScalars(array);
  this->Mapper->SetInputData(codes);
  this->Codes = codes;
  this->Generation = generation;
  this->HaveCodes = true;
}

void vtkFusionVolumeGPUPath::UpdateTables(const Table& a, const Table& b, double sampleDistance)
{
  const Table* tables[2] = { &a, &b };
  for (int m = 0; m < 2; ++m)
  {
    const Table& t = *tables[m];
    const double ranges[4] = { t.lo, t.hi, t.codeLo, t.codeHi };
    if (*t.rgba != this->LastTables[m] || !std::equal(ranges, ranges + 4, this->LastTableRanges[m]))
    {
      TableToFunctions(
        t, this->Property->GetRGBTransferFunction(m), this->Property->GetScalarOpacity(m));
      this->LastTables[m] = *t.rgba;
      std::copy(ranges, ranges + 4, this->LastTableRanges[m]);
    }
  }
  if (sampleDistance != this->LastSampleDistance)
  {
    // VTK corrects its opacity tables by sampleDistance / unitDistance: 1 makes that the identity.
    for (int c = 0; c < render::FusionVolume::kStride; ++c)
    {
      this->Property->SetScalarOpacityUnitDistance(c, sampleDistance);
    }
    this->LastSampleDistance = sampleDistance;
  }
}

void vtkFusionVolumeGPUPath::UpdateUniforms(const FrameSettings& frame)
{
  const render::RayCastSettings& s = *frame.settings;
  vtkUniforms* u = this->Volume->GetShaderProperty()->GetFragmentCustomUniforms();
  u->SetUniformf("fusion_exponentA", float(s.sampleDistance / s.unitDistanceA));
  u->SetUniformf("fusion_exponentB", float(s.sampleDistance / s.unitDistanceB));
  u->SetUniformi("fusion_shade", s.shade ? 1 : 0);
  u->SetUniformf("fusion_ambient", s.ambient);
  u->SetUniformf("fusion_diffuse", s.diffuse);
  u->SetUniformf("fusion_specular", s.specular);
  u->SetUniformf("fusion_specularPower", s.specularPower);
  const int* dims = this->Codes->GetDimensions();
  const float d[3] = { float(dims[0]), float(dims[1]), float(dims[2]) };
  u->SetUniform3f("fusion_dims", d);
  // Normals go through the inverse transpose of index -> world; directions from texture
  // coordinates to world through index -> world times the dimensions.
  vtkNew<vtkMatrix3x3> m;
  m->DeepCopy(frame.indexToWorld.data());
  double toWorld[9];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      toWorld[3 * r + c] = frame.indexToWorld[3 * r + c] * dims[c];
    }
  }
  m->Invert();
  m->Transpose();
  SetRow(u, "fusion_normal0", m->GetData(), 0);
  SetRow(u, "fusion_normal1", m->GetData(), 1);
  SetRow(u, "fusion_normal2", m->GetData(), 2);
  SetRow(u, "fusion_toWorld0", toWorld, 0);
  SetRow(u, "fusion_toWorld1", toWorld, 1);
  SetRow(u, "fusion_toWorld2", toWorld, 2);
  const float boxLo[3] = { float(frame.box[0]), float(frame.box[2]), float(frame.box[4]) };
  const float boxHi[3] = { float(frame.box[1]), float(frame.box[3]), float(frame.box[5]) };
  u->SetUniform3f("fusion_boxLo", boxLo);
  u->SetUniform3f("fusion_boxHi", boxHi);
  u->SetUniformi("fusion_jitter", s.jitter ? 1 : 0);
  u->SetUniformi("fusion_cropping", s.cropping ? 1 : 0);
  u->SetUniformi("fusion_cropFlags", s.croppingFlags);
  const float cropLo[3] = { float(s.croppingPlanes[0]), float(s.croppingPlanes[2]),
    float(s.croppingPlanes[4]) };
  const float cropHi[3] = { float(s.croppingPlanes[1]), float(s.croppingPlanes[3]),
    float(s.croppingPlanes[5]) };
  u->SetUniform3f("fusion_cropLo", cropLo);
  u->SetUniform3f("fusion_cropHi", cropHi);
}

void vtkFusionVolumeGPUPath::CopyRectangle(const FrameSettings& frame, std::vector<uint8_t>& image)
{
  // VTK clears its render-to-image target to (1, 1, 1, 0), and the rays write their
  // premultiplied colour over it: pixels no ray wrote keep the white of alpha 0.
  vtkNew<vtkImageData> full;
  this->Mapper->GetColorImage(full);
  int dims[3];
  full->GetDimensions(dims);
  const auto& rect = frame.rect;
  image.assign(size_t(rect[2]) * rect[3] * 4, 0);
  if (full->GetNumberOfScalarComponents() != 4 || full->GetScalarType() != VTK_UNSIGNED_CHAR)
  {
    return;
  }
  const auto* pixels = static_cast<const uint8_t*>(full->GetScalarPointer());
  for (int y = 0; y < rect[3]; ++y)
  {
    const int row = rect[1] + y;
    for (int x = 0; x < rect[2]; ++x)
    {
      const int column = rect[0] + x;
      if (row >= dims[1] || column >= dims[0])
      {
        continue;
      }
      const uint8_t* p = pixels + (size_t(row) * dims[0] + column) * 4;
      uint8_t* q = image.data() + (size_t(y) * rect[2] + x) * 4;
      const int alpha = p[3];
      for (int c = 0; c < 3; ++c)
      {
        q[c] = static_cast<uint8_t>(std::min(alpha, int(p[c])));
      }
      q[3] = static_cast<uint8_t>(alpha);
    }
  }
}

bool vtkFusionVolumeGPUPath::Render(vtkRenderer* ren, vtkVolume* prop, vtkImageData* input,
  const render::FusionVolume& volume, unsigned long generation, const Table& a, const Table& b,
  const FrameSettings& frame, std::vector<uint8_t>* image)
{
  const auto start = std::chrono::steady_clock::now();
  this->UpdateCodes(input, volume, generation);
  const render::RayCastSettings& s = *frame.settings;
  this->UpdateTables(a, b, s.sampleDistance);
  this->UpdateUniforms(frame);
  this->Mapper->SetSampleDistance(static_cast<float>(s.sampleDistance));
  this->Mapper->SetImageSampleDistance(static_cast<float>(frame.imageSampleDistance));
  this->Mapper->SetUseJittering(0); // the shader jitters as the CPU path does
  this->Mapper->CroppingOff(); // the shader crops, in index space, as the CPU path
  this->Volume->SetUserMatrix(prop->GetMatrix());
  if (!this->Mapper->IsRenderSupported(ren->GetRenderWindow(), this->Property))
  {
    return false; // the caller falls back to the CPU path
  }
  const bool toImage = image != nullptr;
  this->Mapper->SetRenderToImage(toImage ? 1 : 0);
  this->Mapper->Render(ren, this->Volume);
  if (toImage)
  {
    this->CopyRectangle(frame, *image);
  }
  this->LastRenderSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}
