// SPDX-License-Identifier: BSD-3-Clause
#include "FusionRayCaster.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ParallelFor.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace infofusion
{
namespace render
{
namespace
{

constexpr float kInvCode = 1.0f / 65535.0f;

/// A fraction in [0, 1) from a pixel position (a 32-bit integer hash, lowbias32).
inline double pixelFraction(int px, int py)
{
  uint32_t h = static_cast<uint32_t>(px) * 0x9E3779B1u ^ static_cast<uint32_t>(py) * 0x85EBCA77u;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h * (1.0 / 4294967296.0);
}

/// 1 - (1 - alpha)^exponent, tabulated over alpha in [0, 1] (pow per sample is the
/// single most expensive operation otherwise).
class OpacityCorrection
{
public:
  explicit OpacityCorrection(double exponent)
    : Identity(std::abs(exponent - 1.0) < 1e-12)
  {
    for (int i = 0; i <= kSize; ++i)
    {
      const double alpha = double(i) / kSize;
      this->Table[i] = static_cast<float>(1.0 - std::pow(1.0 - alpha, exponent));
    }
    this->Table[kSize + 1] = this->Table[kSize];
  }
  float operator()(float alpha) const
  {
    if (this->Identity)
    {
      return alpha;
    }
    const float p = alpha * kSize;
    const int i = static_cast<int>(p);
    const float f = p - float(i);
    return this->Table[i] + f * (this->Table[i + 1] - this->Table[i]);
  }

private:
  static constexpr int kSize = 4096;
  bool Identity;
  float Table[kSize + 2];
};

struct Classified
{
  float r, g, b, a;
};

inline Classified classify(const ModelClassification& c, float code)
{
  const float last = float(c.size() - 1);
  float p = code * c.scale() + c.offset();
  p = p < 0.0f ? 0.0f : (p > last ? last : p);
  int i = static_cast<int>(p);
  i = i >= c.size() - 1 ? c.size() - 2 : i;
  const float f = p - float(i);
  const float* e = c.table() + 4 * i;
  return { e[0] + f * (e[4] - e[0]), e[1] + f * (e[5] - e[1]), e[2] + f * (e[6] - e[2]),
    e[3] + f * (e[7] - e[3]) };
}

/// Ray-box slab test over [lo, hi]; narrows [t0, t1]. False when they miss.
bool clipToBox(const double p[3], const double d[3], const double lo[3], const double hi[3],
  double& t0, double& t1)
{
  for (int axis = 0; axis < 3; ++axis)
  {
    if (std::abs(d[axis]) < 1e-300)
    {
      if (p[axis] < lo[axis] || p[axis] > hi[axis])
      {
        return false;
      }
      continue;
    }
    double a = (lo[axis] - p[axis]) / d[axis];
    double b = (hi[axis] - p[axis]) / d[axis];
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

void transformPoint(const std::array<double, 16>& m, double x, double y, double z, double out[3])
{
  double h[4];
  for (int r = 0; r < 4; ++r)
  {
    h[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
  }
  for (int r = 0; r < 3; ++r)
  {
    out[r] = h[r] / h[3];
  }
}

/// Inverse transpose of a 3x3 (normals go through it); identity if singular.
std::array<double, 9> inverseTranspose(const std::array<double, 9>& m)
{
  const double c00 = m[4] * m[8] - m[5] * m[7];
  const double c01 = m[5] * m[6] - m[3] * m[8];
  const double c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  if (std::abs(det) < 1e-300)
  {
    return { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  }
  // inverse = adjugate / det; its transpose is the cofactor matrix / det.
  return { { c00 / det, c01 / det, c02 / det, (m[2] * m[7] - m[1] * m[8]) / det,
    (m[0] * m[8] - m[2] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
    (m[1] * m[5] - m[2] * m[4]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
    (m[0] * m[4] - m[1] * m[3]) / det } };
}

struct Context
{
  const FusionVolume* volume;
  const ModelClassification* classA;
  const ModelClassification* classB;
  const RayCastView* view;
  const RayCastSettings* settings;
  const OpacityCorrection* correctA;
  const OpacityCorrection* correctB;
  std::vector<uint8_t> transparentMacroCell;
  std::array<double, 9> normalMatrix;
  bool generalCropping;
};

inline bool insideCropping(const RayCastSettings& s, const float p[3])
{
  int region = 0;
  int weight = 1;
  for (int axis = 0; axis < 3; ++axis)
  {
    const int r = p[axis] < s.croppingPlanes[2 * axis] ? 0
                                                         : (p[axis] > s.croppingPlanes[2 * axis + 1] ? 2 : 1);
    region += r * weight;
    weight *= 3;
  }
  return (s.croppingFlags >> region) & 1;
}

/// Trilinear a, b and w at fractions (fx, fy, fz) of the cell whose first corner is c000:
/// lerps along x, then y, then z, on all channels at once. The scalar path does the same
/// operations in the same order, so both give the same floats.
inline void interpolate(const uint16_t* c000, int64_t sy, int64_t sz, float fx, float fy,
  float fz, float& qa, float& qb, float& qw)
{
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128 vx = _mm_set1_ps(fx);
  // One 16-byte load holds both x corners: a0 b0 w0 pad a1 b1 w1 pad.
  auto alongX = [&](const uint16_t* p) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128 lo = _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, zero));
    const __m128 hi = _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, zero));
    return _mm_add_ps(lo, _mm_mul_ps(vx, _mm_sub_ps(hi, lo)));
  };
  const __m128 v00 = alongX(c000), v10 = alongX(c000 + sy);
  const __m128 v01 = alongX(c000 + sz), v11 = alongX(c000 + sz + sy);
  const __m128 vy = _mm_set1_ps(fy), vz = _mm_set1_ps(fz);
  const __m128 v0 = _mm_add_ps(v00, _mm_mul_ps(vy, _mm_sub_ps(v10, v00)));
  const __m128 v1 = _mm_add_ps(v01, _mm_mul_ps(vy, _mm_sub_ps(v11, v01)));
  const __m128 v = _mm_add_ps(v0, _mm_mul_ps(vz, _mm_sub_ps(v1, v0)));
  alignas(16) float out[4];
  _mm_store_ps(out, v);
  qa = out[0];
  qb = out[1];
  qw = out[2];
#else
  float q[3];
  for (int c = 0; c < 3; ++c)
  {
    auto alongX = [&](const uint16_t* p) {
      const float lo = float(p[c]), hi = float(p[c + FusionVolume::kStride]);
      return lo + fx * (hi - lo);
    };
    const float v00 = alongX(c000), v10 = alongX(c000 + sy);
    const float v01 = alongX(c000 + sz), v11 = alongX(c000 + sz + sy);
    const float v0 = v00 + fy * (v10 - v00), v1 = v01 + fy * (v11 - v01);
    q[c] = v0 + fz * (v1 - v0);
  }
  qa = q[0];
  qb = q[1];
  qw = q[2];
#endif
}

struct RayResult
{
  float r = 0, g = 0, b = 0, a = 0;
  int64_t samples = 0;
  int64_t leaps = 0;
  bool hit = false;
};

/// One ray in index space, p0 + t d for t in [0, 1] (near to far plane), and the samples
/// it takes: tRef + k dt for k in [firstSample, lastSample].
struct Ray
{
  double p0[3], d[3];
  double wd[3]; ///< d in world space
  double worldLength;
  double lo[3], hi[3]; ///< this volume's (cropped) box
  bool sharedMax[3];   ///< a max face shared with the next piece: that piece owns its samples
  double tEnter = 0.0, tExit = 1.0, tRef = 0.0, dt = 0.0;
  int64_t firstSample = 0, lastSample = -1;
};

/// The ray of pixel (px, py). False when it has no finite length in world space.
bool rayThroughPixel(const Context& ctx, int px, int py, Ray& ray)
{
  const RayCastView& view = *ctx.view;
  const double nx = 2.0 * (px + 0.5) / view.viewport[0] - 1.0;
  const double ny = 2.0 * (py + 0.5) / view.viewport[1] - 1.0;
  double p1[3];
  transformPoint(view.ndcToIndex, nx, ny, -1.0, ray.p0);
  transformPoint(view.ndcToIndex, nx, ny, 1.0, p1);
  const double* p0 = ray.p0;
  double* d = ray.d;
  for (int i = 0; i < 3; ++i)
  {
    d[i] = p1[i] - p0[i];
  }
  const auto& m = view.indexToWorld;
  ray.wd[0] = m[0] * d[0] + m[1] * d[1] + m[2] * d[2];
  ray.wd[1] = m[3] * d[0] + m[4] * d[1] + m[5] * d[2];
  ray.wd[2] = m[6] * d[0] + m[7] * d[1] + m[8] * d[2];
  const double* wd = ray.wd;
  ray.worldLength = std::sqrt(wd[0] * wd[0] + wd[1] * wd[1] + wd[2] * wd[2]);
  return ray.worldLength > 0.0 && std::isfinite(ray.worldLength);
}

/// Clips the ray to this volume's box (tEnter, tExit) and sets where its samples start
/// (tRef): where it enters the whole (cropped) box, so that a piece takes the whole
/// volume's samples. False when it misses.
bool clipRay(const Context& ctx, Ray& ray)
{
  const RayCastView& view = *ctx.view;
  const RayCastSettings& s = *ctx.settings;
  const auto& dims = ctx.volume->dimensions();
  const auto& offset = view.offset;
  const bool piece = view.wholeDims[0] > 0;
  double* lo = ray.lo;
  double* hi = ray.hi;
  double wholeLo[3], wholeHi[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    lo[axis] = double(offset[axis]);
    hi[axis] = double(offset[axis] + dims[axis] - 1);
    wholeLo[axis] = piece ? 0.0 : lo[axis];
    wholeHi[axis] = piece ? double(view.wholeDims[axis] - 1) : hi[axis];
    ray.sharedMax[axis] = piece && hi[axis] < wholeHi[axis];
  }
  if (s.cropping && !ctx.generalCropping)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      lo[axis] = std::max(lo[axis], s.croppingPlanes[2 * axis]);
      ray.sharedMax[axis] = ray.sharedMax[axis] && s.croppingPlanes[2 * axis + 1] >= hi[axis];
      hi[axis] = std::min(hi[axis], s.croppingPlanes[2 * axis + 1]);
      wholeLo[axis] = std::max(wholeLo[axis], s.croppingPlanes[2 * axis]);
      wholeHi[axis] = std::min(wholeHi[axis], s.croppingPlanes[2 * axis + 1]);
    }
  }
  ray.tEnter = 0.0;
  ray.tExit = 1.0;
  if (!clipToBox(ray.p0, ray.d, lo, hi, ray.tEnter, ray.tExit))
  {
    return false;
  }
  ray.tRef = ray.tEnter;
  if (piece)
  {
    double tWholeExit = 1.0;
    ray.tRef = 0.0;
    return clipToBox(ray.p0, ray.d, wholeLo, wholeHi, ray.tRef, tWholeExit);
  }
  return true;
}

/// The first and last samples of a clipped ray, jittered; in a piece, without those on
/// a max face shared with the next piece. False when the ray runs in such a face.
bool sampleRange(const Context& ctx, int px, int py, Ray& ray)
{
  const RayCastSettings& s = *ctx.settings;
  ray.dt = s.sampleDistance / ray.worldLength;
  const double dt = ray.dt;
  if (s.jitter)
  {
    ray.tRef += pixelFraction(px, py) * dt;
  }
  const double tRef = ray.tRef;
  ray.firstSample = 0;
  ray.lastSample = static_cast<int64_t>(std::floor((ray.tExit - tRef) / dt));
  if (ctx.view->wholeDims[0] <= 0)
  {
    return true; // not a piece
  }
  ray.firstSample = static_cast<int64_t>(std::ceil((ray.tEnter - tRef) / dt));
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!ray.sharedMax[axis])
    {
      continue;
    }
    const double d = ray.d[axis], p0 = ray.p0[axis], hi = ray.hi[axis];
    if (d == 0.0)
    {
      if (p0 >= hi)
      {
        return false; // the ray runs in the shared face: the neighbour's
      }
      continue;
    }
    // The same expression as the neighbour's entry or exit through its min face, so the
    // two pieces split the ray's samples exactly.
    const double x = ((hi - p0) / d - tRef) / dt;
    if (d > 0.0)
    {
      ray.lastSample = std::min(ray.lastSample, static_cast<int64_t>(std::ceil(x)) - 1);
    }
    else
    {
      ray.firstSample = std::max(ray.firstSample, static_cast<int64_t>(std::floor(x)) + 1);
    }
  }
  return true;
}

#if defined(__GNUC__)
#define INFOFUSION_SAMPLE_INLINE inline __attribute__((always_inline))
#define INFOFUSION_SAMPLE_NOINLINE __attribute__((noinline))
#else
#define INFOFUSION_SAMPLE_INLINE inline
#define INFOFUSION_SAMPLE_NOINLINE
#endif

/// The index of the first sample past the transparent macro cell `mc` along the ray, less
/// one: that sample's position is tested like any other, so rounding near the boundary
/// can never skip a sample that lies (in float) in a neighbouring, visible cell.
INFOFUSION_SAMPLE_INLINE int64_t leapOver(const Ray& ray, const std::array<int, 3>& offset,
  const int mc[3], int64_t k)
{
  double tOut = ray.tExit;
  for (int axis = 0; axis < 3; ++axis)
  {
    if (ray.d[axis] > 0.0)
    {
      tOut = std::min(tOut,
        (double(offset[axis] + (mc[axis] + 1) * FusionVolume::kMacroCell) - ray.p0[axis]) /
          ray.d[axis]);
    }
    else if (ray.d[axis] < 0.0)
    {
      tOut = std::min(tOut,
        (double(offset[axis] + mc[axis] * FusionVolume::kMacroCell) - ray.p0[axis]) / ray.d[axis]);
    }
  }
  const int64_t next = static_cast<int64_t>(std::ceil((tOut - ray.tRef) / ray.dt));
  return std::max(k + 1, next - 1);
}

/// Opacity-corrected alpha and colour of a sample of weight w. Most samples lie where
/// every corner has one source (w = 0 or 1): no mixing then.
INFOFUSION_SAMPLE_INLINE void mixSample(const Context& ctx, float w, float alpha,
  const Classified& ca, const Classified& cb, float& alphaC, float& cr, float& cg, float& cbl)
{
  if (w == 0.0f)
  {
    alphaC = (*ctx.correctA)(alpha);
    cr = ca.r, cg = ca.g, cbl = ca.b;
  }
  else if (w == 1.0f)
  {
    alphaC = (*ctx.correctB)(alpha);
    cr = cb.r, cg = cb.g, cbl = cb.b;
  }
  else
  {
    alphaC = (1 - w) * (*ctx.correctA)(alpha) + w * (*ctx.correctB)(alpha);
    cr = (1 - w) * ca.r + w * cb.r;
    cg = (1 - w) * ca.g + w * cb.g;
    cbl = (1 - w) * ca.b + w * cb.b;
  }
}

/// Headlight Blinn-Phong on the analytic gradient of the trilinear mixed intensity inside
/// the cell whose first corner is c000, at fractions (fx, fy, fz).
INFOFUSION_SAMPLE_INLINE void shadeSample(const Context& ctx, const uint16_t* c000, int64_t sy,
  int64_t sz, float fx, float fy, float fz, const float light[3], float& cr, float& cg, float& cbl)
{
  constexpr int kStride = FusionVolume::kStride;
  const RayCastSettings& s = *ctx.settings;
  const uint16_t* corner[8] = { c000, c000 + kStride, c000 + sy, c000 + sy + kStride, c000 + sz,
    c000 + sz + kStride, c000 + sz + sy, c000 + sz + sy + kStride };
  float sv[8];
  for (int c = 0; c < 8; ++c)
  {
    const float wc = corner[c][2] * kInvCode;
    sv[c] = ((1 - wc) * corner[c][0] + wc * corner[c][1]) * kInvCode;
  }
  const float gx = (1 - fy) * (1 - fz) * (sv[1] - sv[0]) + fy * (1 - fz) * (sv[3] - sv[2]) +
    (1 - fy) * fz * (sv[5] - sv[4]) + fy * fz * (sv[7] - sv[6]);
  const float gy = (1 - fx) * (1 - fz) * (sv[2] - sv[0]) + fx * (1 - fz) * (sv[3] - sv[1]) +
    (1 - fx) * fz * (sv[6] - sv[4]) + fx * fz * (sv[7] - sv[5]);
  const float gz = (1 - fx) * (1 - fy) * (sv[4] - sv[0]) + fx * (1 - fy) * (sv[5] - sv[1]) +
    (1 - fx) * fy * (sv[6] - sv[2]) + fx * fy * (sv[7] - sv[3]);
  const auto& n = ctx.normalMatrix;
  const float wx = float(n[0] * gx + n[1] * gy + n[2] * gz);
  const float wy = float(n[3] * gx + n[4] * gy + n[5] * gz);
  const float wz = float(n[6] * gx + n[7] * gy + n[8] * gz);
  const float norm = std::sqrt(wx * wx + wy * wy + wz * wz);
  float diffuse = 0.0f, specular = 0.0f;
  if (norm > 1e-7f)
  {
    // Two-sided: a surface lit from behind is lit as from the front.
    const float ndotl = std::abs((wx * light[0] + wy * light[1] + wz * light[2]) / norm);
    diffuse = s.diffuse * ndotl;
    specular = s.specular * std::pow(ndotl, s.specularPower);
  }
  const float lit = s.ambient + diffuse;
  cr = std::min(1.0f, cr * lit + specular);
  cg = std::min(1.0f, cg * lit + specular);
  cbl = std::min(1.0f, cbl * lit + specular);
}

/// Front-to-back compositing of the ray's samples, leaping over transparent macro cells.
/// Kept out of line (once per ray): its loop gets the registers to itself.
INFOFUSION_SAMPLE_NOINLINE void marchRay(const Context& ctx, const Ray& ray, RayResult& result)
{
  const RayCastSettings& s = *ctx.settings;
  const FusionVolume& volume = *ctx.volume;
  const auto& dims = volume.dimensions();
  const auto& offset = ctx.view->offset;
  const double* p0 = ray.p0;
  const double* d = ray.d;
  const double tRef = ray.tRef, dt = ray.dt;
  // Headlight: light and view directions both point back along the ray.
  const float light[3] = { float(-ray.wd[0] / ray.worldLength), float(-ray.wd[1] / ray.worldLength),
    float(-ray.wd[2] / ray.worldLength) };

  const int nxv = dims[0], nyv = dims[1];
  constexpr int kStride = FusionVolume::kStride;
  const int64_t sy = int64_t(nxv) * kStride, sz = int64_t(nxv) * nyv * kStride;
  const uint16_t* voxels = volume.voxels();
  const auto& md = volume.macroDimensions();
  const uint8_t* transparent = ctx.transparentMacroCell.data();
  const int cellMax[3] = { dims[0] - 2, dims[1] - 2, dims[2] - 2 };
  float accR = 0, accG = 0, accB = 0, accA = 0;

  // Sample k sits at start + k * step (index space, float: a sample's position is the
  // same whether or not samples before it were leaped over, and in a piece the same as in
  // the whole volume; a piece's voxels are at that position less its offset, exactly).
  const float start[3] = { float(p0[0] + tRef * d[0]), float(p0[1] + tRef * d[1]),
    float(p0[2] + tRef * d[2]) };
  const float step[3] = { float(d[0] * dt), float(d[1] * dt), float(d[2] * dt) };
  const float shift[3] = { float(offset[0]), float(offset[1]), float(offset[2]) };
  const float cellLimit[3] = { float(cellMax[0] + 1), float(cellMax[1] + 1), float(cellMax[2] + 1) };
  // Counted here, stored once: the loop keeps them (and its bound) in registers.
  int64_t samples = 0, leaps = 0;
  const int64_t lastSample = ray.lastSample;
  for (int64_t k = ray.firstSample; k <= lastSample;)
  {
    const float kf = static_cast<float>(k);
    const float p[3] = { start[0] + kf * step[0], start[1] + kf * step[1], start[2] + kf * step[2] };
    int cell[3];
    float f[3];
    for (int axis = 0; axis < 3; ++axis)
    {
      const float q = std::min(std::max(p[axis] - shift[axis], 0.0f), cellLimit[axis]);
      int c = static_cast<int>(q);
      c = c > cellMax[axis] ? cellMax[axis] : c;
      cell[axis] = c;
      f[axis] = q - float(c);
    }
    const int mc[3] = { cell[0] / FusionVolume::kMacroCell, cell[1] / FusionVolume::kMacroCell,
      cell[2] / FusionVolume::kMacroCell };
    if (transparent[(int64_t(mc[2]) * md[1] + mc[1]) * md[0] + mc[0]])
    {
      k = leapOver(ray, offset, mc, k);
      ++leaps;
      continue;
    }
    ++k;
    if (ctx.generalCropping && !insideCropping(s, p))
    {
      continue;
    }
    const uint16_t* c000 = voxels + cell[2] * sz + cell[1] * sy + int64_t(cell[0]) * kStride;
    const float fx = f[0], fy = f[1], fz = f[2];
    float qa, qb, qw;
    interpolate(c000, sy, sz, fx, fy, fz, qa, qb, qw);
    const float w = std::min(1.0f, std::max(0.0f, qw * kInvCode));
    ++samples;
    const Classified ca = w < 1.0f ? classify(*ctx.classA, qa) : Classified{ 0, 0, 0, 0 };
    const Classified cb = w > 0.0f ? classify(*ctx.classB, qb) : Classified{ 0, 0, 0, 0 };
    const float alpha = (1 - w) * ca.a + w * cb.a;
    if (alpha <= 0.0f)
    {
      continue;
    }
    float alphaC, cr, cg, cbl;
    mixSample(ctx, w, alpha, ca, cb, alphaC, cr, cg, cbl);
    if (s.shade)
    {
      shadeSample(ctx, c000, sy, sz, fx, fy, fz, light, cr, cg, cbl);
    }
    const float contribution = (1 - accA) * alphaC;
    accR += contribution * cr;
    accG += contribution * cg;
    accB += contribution * cbl;
    accA += contribution;
    if (accA >= s.terminationOpacity)
    {
      break;
    }
  }
  result.r = accR;
  result.g = accG;
  result.b = accB;
  result.a = accA;
  result.samples = samples;
  result.leaps = leaps;
}

RayResult castOneRay(const Context& ctx, int px, int py)
{
  RayResult result;
  Ray ray;
  if (!rayThroughPixel(ctx, px, py, ray) || !clipRay(ctx, ray))
  {
    return result;
  }
  result.hit = true;
  if (sampleRange(ctx, px, py, ray))
  {
    marchRay(ctx, ray, result);
  }
  return result;
}

inline uint8_t toByte(float v)
{
  const float c = v * 255.0f + 0.5f;
  return c <= 0.0f ? 0 : (c >= 255.0f ? 255 : static_cast<uint8_t>(c));
}

} // namespace

void castRays(const FusionVolume& volume, const ModelClassification& classA,
  const ModelClassification& classB, const RayCastView& view, const RayCastSettings& settings,
  uint8_t* rgba, RayCastStatistics* statistics)
{
  if (volume.empty())
  {
    throw std::invalid_argument("castRays: the fused volume has no voxels");
  }
  if (classA.size() < 2 || classB.size() < 2)
  {
    throw std::invalid_argument("castRays: both transfer functions must be set");
  }
  if (view.viewport[0] < 1 || view.viewport[1] < 1 || view.rect[2] < 0 || view.rect[3] < 0)
  {
    throw std::invalid_argument("castRays: empty viewport");
  }
  if (!(settings.sampleDistance > 0.0) || !(settings.unitDistanceA > 0.0) ||
    !(settings.unitDistanceB > 0.0))
  {
    throw std::invalid_argument("castRays: sample and unit distances must be positive");
  }
  const OpacityCorrection correctA(settings.sampleDistance / settings.unitDistanceA);
  const OpacityCorrection correctB(settings.sampleDistance / settings.unitDistanceB);
  Context ctx{ &volume, &classA, &classB, &view, &settings, &correctA, &correctB, {},
    inverseTranspose(view.indexToWorld), settings.cropping && settings.croppingFlags != 0x2000 };

  // A macro cell is transparent when neither model can show in it: A's opacity is 0
  // over A's codes there (or w is 1 throughout) and likewise for B.
  const auto& md = volume.macroDimensions();
  const int64_t macroCount = int64_t(md[0]) * md[1] * md[2];
  ctx.transparentMacroCell.resize(macroCount);
  const uint16_t* ranges = volume.macroRanges();
  for (int64_t i = 0; i < macroCount; ++i)
  {
    const uint16_t* r = ranges + 6 * i;
    const bool aShows = r[4] < 65535 && classA.maxOpacity(r[0], r[1]) > 0.0f;
    const bool bShows = r[5] > 0 && classB.maxOpacity(r[2], r[3]) > 0.0f;
    ctx.transparentMacroCell[i] = settings.leapEmptySpace && !(aShows || bShows);
  }

  const int width = view.rect[2], height = view.rect[3];
  const int threads = std::max(1, settings.threads > 0 ? settings.threads : threadCount());
  std::atomic<int> nextRow{ 0 };
  std::vector<RayCastStatistics> perThread(threads);
  auto work = [&](int thread) {
    RayCastStatistics& stats = perThread[thread];
    // Rows are handed out one at a time: the volume covers rows unevenly.
    for (int row = nextRow++; row < height; row = nextRow++)
    {
      uint8_t* out = rgba + int64_t(row) * width * 4;
      for (int col = 0; col < width; ++col)
      {
        const RayResult ray = castOneRay(ctx, view.rect[0] + col, view.rect[1] + row);
        out[4 * col] = toByte(ray.r);
        out[4 * col + 1] = toByte(ray.g);
        out[4 * col + 2] = toByte(ray.b);
        out[4 * col + 3] = toByte(ray.a);
        stats.rays += ray.hit;
        stats.samples += ray.samples;
        stats.leapedMacroCells += ray.leaps;
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t)
  {
    workers.emplace_back(work, t);
  }
  work(0);
  for (auto& worker : workers)
  {
    worker.join();
  }
  if (statistics)
  {
    *statistics = RayCastStatistics{};
    for (const auto& s : perThread)
    {
      statistics->rays += s.rays;
      statistics->samples += s.samples;
      statistics->leapedMacroCells += s.leapedMacroCells;
    }
  }
}

} // namespace render
} // namespace infofusion
