// SPDX-License-Identifier: BSD-3-Clause
#include "HeadPhantom.h"

#include "ParallelFor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace
{

constexpr double kPi = 3.14159265358979323846;

// Pure-tissue intensities. Each value is the middle of the range cited beside it.
//
// CT, Hounsfield units. Air -1000 and water 0 define the scale. Ranges as in the usual
// radiology tables (e.g. Radiopaedia, "Hounsfield unit"): fat -150 to -50, CSF 0 to 15,
// white matter 20 to 30, grey matter 35 to 45, skin and muscle 40 to 60, skull cortical
// bone 700 to 1500 (cancellous bone lower, dense cortex up to +3000).
// The lesion is an ischaemic infarct about a day old, hypodense to the grey matter it
// lies in by a few HU (34/40 = 0.85): between the hyperacute 0.94-0.96 ratio to the
// healthy side (Mokin et al., Stroke 2017;48:1574) and the ~19 HU of infarcts at one to
// two days (BMC Med Imaging 2024, "Feasibility of CT attenuation values in
// distinguishing acute ischemic stroke, old cerebral infarction and leukoaraiosis").
//
// MR, T1-weighted signal relative to fat. Shorter T1, brighter: at 3 T white matter
// ~830 ms and grey matter ~1330 ms (Wansapura et al., JMRI 1999;9:531), fat a few hundred
// ms, CSF over 4000 ms; hence the usual fat 1.0 > WM ~0.8 > GM ~0.6 > CSF ~0.2.
// The scalp is bright from its subcutaneous fat (Gach et al. 2008 give it a fat-like
// T1). Cortical bone (T2* well under 1 ms) and air give no signal: 0 to 0.05.
// The infarct is imaged without contrast agent: oedema lengthens its T1, so it is
// hypointense to grey matter and brighter than CSF.
//
// Each tissue but the background is scored in one of the quality table's six (SPEC 9).
using Q = QualityTissue;
constexpr auto kNotScored = static_cast<QualityTissue>(kQualityTissueCount);
struct TissueEntry
{
  const char* name;
  double ct;
  double mr;
  QualityTissue scoredAs; ///< kNotScored: not in the quality table
};
constexpr std::array<TissueEntry, kHeadTissueCount> kTissues = { {
  { "Background", -1000.0, 0.0, kNotScored },  // air
  { "Scalp", 50.0, 0.9, Q::SoftTissue },       // skin, muscle 40..60 HU; fat-bright in T1
  { "Fat", -100.0, 1.0, Q::SoftTissue },       // -150..-50 HU; the T1 reference
  { "Bone", 1100.0, 0.025, Q::Bone },          // 700..1500 HU; 0..0.05
  { "Sinus", -1000.0, 0.0, Q::Sinuses },       // air
  { "Ventricles", 7.5, 0.2, Q::Ventricles },   // CSF 0..15 HU
  { "GreyMatter", 40.0, 0.6, Q::Parenchyma },  // 35..45 HU
  { "WhiteMatter", 25.0, 0.8, Q::Parenchyma }, // 20..30 HU
  { "Lesion", 34.0, 0.4, Q::Lesion },          // GM minus a few HU; T1-hypointense
} };
// In QualityTissue's order.
constexpr std::array<const char*, kQualityTissueCount> kQualityTissueNames = { "parenchyma",
  "ventricles",
  "soft tissue",
  "lesion",
  "bone",
  "sinuses" };

// An ellipsoid in normalized coordinates, rotated by `angle` degrees about z, painted
// with `tissue` where it holds a point (and, if clip >= 0, where ellipsoid `clip` does).
struct Ellipsoid
{
  double cx, cy, cz;
  double ax, ay, az;
  double angle;
  HeadTissue tissue;
  int clip;
};

// Painter's order: a later ellipsoid overwrites the earlier ones where it holds a point.
//
// Rows 0-12 are the 3D Shepp-Logan phantom for MRI of Gach, Tanase & Boada,
// "2D & 3D Shepp-Logan phantom standards for MRI", ICSEng 2008, with their tissue for
// each: the Kak & Slaney 3D ellipsoids (Principles of Computerized Tomographic Imaging,
// 1988, p. 102; Gach's values where the two differ) plus an outer scalp. Their CSF layer (0.6624 x
// 0.874 x 0.88), 0.01 thick (under a voxel on any usual grid), is left out, so the skull reaches
// the grey matter. Their "tumours" are our lesion.
//
// Rows 13-18 are ours: the published phantom has no paranasal sinuses and no fat, so an
// anterior skull base holds the two orbits (fat; both clipped to the skull's outer surface),
// two frontal sinuses and a sphenoid sinus (air).
constexpr int kSkullRow = 1;
constexpr std::array<Ellipsoid, 19> kEllipsoids = { {
  { 0, 0, 0, 0.72, 0.95, 0.93, 0, HeadTissue::Scalp, -1 },
  { 0, 0, 0, 0.69, 0.92, 0.90, 0, HeadTissue::Bone, -1 },
  { 0, -0.0184, 0, 0.6524, 0.864, 0.87, 0, HeadTissue::GreyMatter, -1 },
  { -0.22, 0, -0.25, 0.41, 0.16, 0.21, -72, HeadTissue::Ventricles, -1 },
  { 0.22, 0, -0.25, 0.31, 0.11, 0.22, 72, HeadTissue::Ventricles, -1 },
  { 0, 0.35, -0.25, 0.21, 0.25, 0.35, 0, HeadTissue::WhiteMatter, -1 },
  { 0, 0.1, -0.25, 0.046, 0.046, 0.046, 0, HeadTissue::Lesion, -1 },
  { -0.08, -0.605, -0.25, 0.046, 0.023, 0.02, 0, HeadTissue::Lesion, -1 },
  { 0.06, -0.605, -0.25, 0.046, 0.023, 0.02, -90, HeadTissue::Lesion, -1 },
  { 0, -0.1, -0.25, 0.046, 0.046, 0.046, 0, HeadTissue::Lesion, -1 },
  { 0, -0.605, -0.25, 0.023, 0.023, 0.023, 0, HeadTissue::Lesion, -1 },
  { 0.06, -0.105, 0.0625, 0.056, 0.04, 0.1, -90, HeadTissue::Lesion, -1 },
  { 0, 0.1, 0.625, 0.056, 0.056, 0.1, 0, HeadTissue::Ventricles, -1 },
  { 0, 0.55, -0.58, 0.40, 0.30, 0.20, 0, HeadTissue::Bone, kSkullRow },
  { -0.22, 0.5, -0.66, 0.10, 0.11, 0.10, 0, HeadTissue::Fat, kSkullRow },
  { 0.22, 0.5, -0.66, 0.10, 0.11, 0.10, 0, HeadTissue::Fat, kSkullRow },
  { -0.07, 0.62, -0.5, 0.07, 0.05, 0.07, 0, HeadTissue::Sinus, -1 },
  { 0.07, 0.62, -0.5, 0.07, 0.05, 0.07, 0, HeadTissue::Sinus, -1 },
  { 0, 0.42, -0.68, 0.10, 0.08, 0.06, 0, HeadTissue::Sinus, -1 },
} };

// The ellipsoids ready for testing: the rotation folded in, and a bounding box.
struct PreparedEllipsoid
{
  double cx, cy, cz;
  double cosA, sinA;
  double invAx2, invAy2, invAz2;
  double minAxis;
  double lo[3], hi[3];
  HeadTissue tissue;
  int clip;
};

std::vector<PreparedEllipsoid> prepareEllipsoids()
{
  std::vector<PreparedEllipsoid> out;
  for (const Ellipsoid& e : kEllipsoids)
  {
    PreparedEllipsoid p;
    p.cx = e.cx;
    p.cy = e.cy;
    p.cz = e.cz;
    const double radians = e.angle * kPi / 180.0;
    p.cosA = std::cos(radians);
    p.sinA = std::sin(radians);
    p.invAx2 = 1.0 / (e.ax * e.ax);
    p.invAy2 = 1.0 / (e.ay * e.ay);
    p.invAz2 = 1.0 / (e.az * e.az);
    p.minAxis = std::min({ e.ax, e.ay, e.az });
    // Half-widths of the rotated ellipse's bounding box in x and y.
    const double hx = std::sqrt(std::pow(e.ax * p.cosA, 2) + std::pow(e.ay * p.sinA, 2));
    const double hy = std::sqrt(std::pow(e.ax * p.sinA, 2) + std::pow(e.ay * p.cosA, 2));
    p.lo[0] = e.cx - hx;
    p.hi[0] = e.cx + hx;
    p.lo[1] = e.cy - hy;
    p.hi[1] = e.cy + hy;
    p.lo[2] = e.cz - e.az;
    p.hi[2] = e.cz + e.az;
    p.tissue = e.tissue;
    p.clip = e.clip;
    out.push_back(p);
  }
  return out;
}

const std::vector<PreparedEllipsoid>& ellipsoids()
{
  static const std::vector<PreparedEllipsoid> prepared = prepareEllipsoids();
  return prepared;
}

// Squared scaled radius: <= 1 inside. The semi-axis ax lies along angle, ay across it.
inline double scaledRadius2(const PreparedEllipsoid& e, double x, double y, double z)
{
  const double dx = x - e.cx;
  const double dy = y - e.cy;
  const double dz = z - e.cz;
  const double u = dx * e.cosA + dy * e.sinA;
  const double v = -dx * e.sinA + dy * e.cosA;
  return u * u * e.invAx2 + v * v * e.invAy2 + dz * dz * e.invAz2;
}

inline bool holds(const PreparedEllipsoid& e, double x, double y, double z)
{
  if (x < e.lo[0] || x > e.hi[0] || y < e.lo[1] || y > e.hi[1] || z < e.lo[2] || z > e.hi[2])
  {
    return false;
  }
  return scaledRadius2(e, x, y, z) <= 1.0;
}

HeadTissue tissueAt(const std::vector<PreparedEllipsoid>& list, double x, double y, double z)
{
  for (auto it = list.rbegin(); it != list.rend(); ++it)
  {
    if (holds(*it, x, y, z) && (it->clip < 0 || holds(list[it->clip], x, y, z)))
    {
      return it->tissue;
    }
  }
  return HeadTissue::Background;
}

// True when no ellipsoid surface crosses the box centre +- half (normalized units):
// the scaled radius is Lipschitz with constant 1 / minAxis, so a centre further than
// |half| / minAxis from the surface (in scaled radius) leaves the whole box on one side.
bool boxIsUniform(const std::vector<PreparedEllipsoid>& list,
  double x,
  double y,
  double z,
  const double half[3])
{
  const double reach = std::sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]);
  for (const PreparedEllipsoid& e : list)
  {
    if (x + half[0] < e.lo[0] || x - half[0] > e.hi[0] || y + half[1] < e.lo[1] ||
      y - half[1] > e.hi[1] || z + half[2] < e.lo[2] || z - half[2] > e.hi[2])
    {
      continue;
    }
    const double r = std::sqrt(scaledRadius2(e, x, y, z));
    if (std::abs(r - 1.0) <= reach / e.minAxis)
    {
      return false;
    }
  }
  return true;
}

uint64_t splitmix64(uint64_t z)
{
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Counter streams: three normal deviates per voxel.
constexpr uint64_t kCTStream = 0;
constexpr uint64_t kMRRealStream = 1;
constexpr uint64_t kMRImaginaryStream = 2;

void checkRange(const char* name, double value, double lo, double hi)
{
  if (!(value >= lo && value <= hi))
  {
    throw std::invalid_argument(std::string(name) + " must be between " + std::to_string(lo) +
      " and " + std::to_string(hi) + ", not " + std::to_string(value));
  }
}

} // namespace

const char* headTissueName(HeadTissue tissue)
{
  const auto index = static_cast<size_t>(tissue);
  return index < kTissues.size() ? kTissues[index].name : "Unknown";
}

const char* qualityTissueName(QualityTissue tissue)
{
  const auto index = static_cast<size_t>(tissue);
  return index < kQualityTissueNames.size() ? kQualityTissueNames[index] : "unknown";
}

bool qualityTissueOf(HeadTissue tissue, QualityTissue& out)
{
  const auto index = static_cast<size_t>(tissue);
  if (index >= kTissues.size() || kTissues[index].scoredAs == kNotScored)
  {
    return false;
  }
  out = kTissues[index].scoredAs;
  return true;
}

Modality expectedModality(QualityTissue tissue)
{
  return tissue == QualityTissue::Bone || tissue == QualityTissue::Sinuses ? Modality::CT
                                                                           : Modality::MR;
}

Modality expectedModality(HeadTissue tissue)
{
  QualityTissue quality;
  return qualityTissueOf(tissue, quality) ? expectedModality(quality) : Modality::None;
}

TissueIntensity headTissueIntensity(HeadTissue tissue)
{
  const auto index = static_cast<size_t>(tissue);
  if (index >= kTissues.size())
  {
    throw std::invalid_argument("unknown head tissue " + std::to_string(index));
  }
  return { kTissues[index].ct, kTissues[index].mr };
}

HeadTissue headTissueAt(double x, double y, double z)
{
  return tissueAt(ellipsoids(), x, y, z);
}

double hashedNormal(uint64_t seed, uint64_t counter)
{
  // Box-Muller on two 53-bit uniforms, u1 in (0, 1] so the log is finite.
  const uint64_t key = splitmix64(seed ^ 0x6A09E667F3BCC909ull);
  const uint64_t h1 = splitmix64(key ^ splitmix64(2 * counter));
  const uint64_t h2 = splitmix64(key ^ splitmix64(2 * counter + 1));
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

void checkHeadPhantomParameters(const HeadPhantomParameters& p)
{
  const int64_t dims[3] = { p.nx, p.ny, p.nz };
  const char* names[3] = { "nx", "ny", "nz" };
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] < 3 || dims[a] > kMaxHeadPhantomAxis)
    {
      throw std::invalid_argument(std::string("head phantom dimension ") + names[a] +
        " must be between 3 and " + std::to_string(kMaxHeadPhantomAxis) + ", not " +
        std::to_string(dims[a]));
    }
  }
  if (p.nx * p.ny * p.nz > kMaxHeadPhantomVoxels)
  {
    throw std::invalid_argument("head phantom of " + std::to_string(p.nx * p.ny * p.nz) +
      " voxels is over the limit of " + std::to_string(kMaxHeadPhantomVoxels));
  }
  checkRange("CT noise (HU)", p.ctNoise, 0.0, 500.0);
  checkRange("MR noise", p.mrNoise, 0.0, 1.0);
  checkRange("supersamples", p.supersamples, 1, 8);
}

HeadPhantomBox wholeHeadPhantomBox(const HeadPhantomParameters& p)
{
  HeadPhantomBox box;
  box.extent[0] = 0;
  box.extent[1] = p.nx - 1;
  box.extent[2] = 0;
  box.extent[3] = p.ny - 1;
  box.extent[4] = 0;
  box.extent[5] = p.nz - 1;
  return box;
}

void makeHeadPhantom(const HeadPhantomParameters& p,
  const HeadPhantomBuffers& out,
  const std::function<void(double)>& progress)
{
  makeHeadPhantom(p, wholeHeadPhantomBox(p), out, progress);
}

namespace
{
/// What one voxel holds before noise: the tissue of most of its supersamples, the fraction
/// of them it covers, and the clean intensities averaged over them.
struct VoxelContent
{
  HeadTissue tissue;
  double fraction;
  double ct;
  double mr;
};

/// The phantom's sampling of the normalized cube: the voxel step along each axis and the
/// supersample offsets (in voxels, symmetric about the centre).
class PhantomSampler
{
public:
  explicit PhantomSampler(const HeadPhantomParameters& p)
    : list_(ellipsoids())
    , samples_(p.partialVolume ? p.supersamples : 1)
    , step_{ 2.0 / double(p.nx - 1), 2.0 / double(p.ny - 1), 2.0 / double(p.nz - 1) }
    , offsets_(static_cast<size_t>(samples_))
  {
    for (int s = 0; s < samples_; ++s)
    {
      offsets_[s] = (s + 0.5) / samples_ - 0.5;
    }
    for (int a = 0; a < 3; ++a)
    {
      half_[a] = offsets_.back() * step_[a];
    }
  }

  /// Normalized coordinate of index i along axis a.
  double coordinate(int a, int64_t i) const { return -1.0 + i * step_[a]; }

  /// The content of the voxel centred at (x, y, z): its centre's tissue, unless the
  /// voxel straddles a boundary and is supersampled.
  VoxelContent contentAt(double x, double y, double z) const
  {
    const HeadTissue centre = tissueAt(list_, x, y, z);
    if (samples_ > 1 && !boxIsUniform(list_, x, y, z, half_))
    {
      return this->mixedContent(centre, this->tissueCounts(x, y, z));
    }
    return { centre,
      1.0,
      kTissues[static_cast<size_t>(centre)].ct,
      kTissues[static_cast<size_t>(centre)].mr };
  }

private:
  /// How many of the samples^3 points of the voxel fall in each tissue.
  std::array<int, kHeadTissueCount> tissueCounts(double x, double y, double z) const
  {
    std::array<int, kHeadTissueCount> counts{};
    for (double oz : offsets_)
    {
      for (double oy : offsets_)
      {
        for (double ox : offsets_)
        {
          const HeadTissue t =
            tissueAt(list_, x + ox * step_[0], y + oy * step_[1], z + oz * step_[2]);
          ++counts[static_cast<size_t>(t)];
        }
      }
    }
    return counts;
  }

  /// The majority tissue (ties to the centre's, then to the lower label) and the mean
  /// clean intensities.
  VoxelContent mixedContent(HeadTissue centre,
    const std::array<int, kHeadTissueCount>& counts) const
  {
    HeadTissue chosen = centre;
    int best = counts[static_cast<size_t>(centre)];
    double sumCT = 0.0;
    double sumMR = 0.0;
    for (int t = 0; t < kHeadTissueCount; ++t)
    {
      sumCT += counts[t] * kTissues[t].ct;
      sumMR += counts[t] * kTissues[t].mr;
      if (counts[t] > best)
      {
        best = counts[t];
        chosen = static_cast<HeadTissue>(t);
      }
    }
    const double total = double(samples_) * samples_ * samples_;
    return { chosen, best / total, sumCT / total, sumMR / total };
  }

  const std::vector<PreparedEllipsoid>& list_;
  const int samples_;
  const double step_[3];
  std::vector<double> offsets_;
  double half_[3];
};

/// The CT value with its additive Gaussian noise, clamped to the Hounsfield range.
float noisyCT(const HeadPhantomParameters& p, double clean, uint64_t counter)
{
  double value = clean;
  if (p.ctNoise > 0.0)
  {
    value += p.ctNoise * hashedNormal(p.seed, counter + kCTStream);
  }
  return static_cast<float>(std::min(kMaxHounsfield, std::max(kMinHounsfield, value)));
}

/// The MR magnitude: the noise is Gaussian on the real and imaginary channels, so the
/// image is Rician (Gudbjartsson & Patz, Magn Reson Med 1995;34:910).
float noisyMR(const HeadPhantomParameters& p, double clean, uint64_t counter)
{
  double value = clean;
  if (p.mrNoise > 0.0)
  {
    const double re = clean + p.mrNoise * hashedNormal(p.seed, counter + kMRRealStream);
    const double im = p.mrNoise * hashedNormal(p.seed, counter + kMRImaginaryStream);
    value = std::sqrt(re * re + im * im);
  }
  return static_cast<float>(value);
}

void checkBoxInside(const HeadPhantomParameters& p, const HeadPhantomBox& box)
{
  const int64_t dims[3] = { p.nx, p.ny, p.nz };
  for (int a = 0; a < 3; ++a)
  {
    if (box.extent[2 * a] < 0 || box.extent[2 * a + 1] >= dims[a])
    {
      throw std::invalid_argument("head phantom box [" + std::to_string(box.extent[2 * a]) +
        ", " + std::to_string(box.extent[2 * a + 1]) + "] along axis " + std::to_string(a) +
        " is outside the grid [0, " + std::to_string(dims[a] - 1) + "]");
    }
  }
}

/// Writes voxel `local` of the box (x fastest) into the buffers that are set.
class PhantomVoxelWriter
{
public:
  PhantomVoxelWriter(const HeadPhantomParameters& p,
    const HeadPhantomBox& box,
    const HeadPhantomBuffers& out)
    : p_(p)
    , box_(box)
    , out_(out)
    , sampler_(p)
    , bx_(box.extent[1] - box.extent[0] + 1)
    , by_(box.extent[3] - box.extent[2] + 1)
  {
  }

  void write(int64_t local) const
  {
    // (i, j, k) index the whole grid, `local` the buffers.
    const int64_t i = box_.extent[0] + local % bx_;
    const int64_t j = box_.extent[2] + (local / bx_) % by_;
    const int64_t k = box_.extent[4] + local / (bx_ * by_);
    const VoxelContent content = sampler_.contentAt(
      sampler_.coordinate(0, i), sampler_.coordinate(1, j), sampler_.coordinate(2, k));
    if (out_.label)
    {
      out_.label[local] = static_cast<uint8_t>(content.tissue);
    }
    if (out_.labelFraction)
    {
      out_.labelFraction[local] = static_cast<float>(content.fraction);
    }
    // The whole grid's index is the noise counter, so a voxel's noise does not depend on
    // the box it is generated in.
    const uint64_t counter = static_cast<uint64_t>(i + p_.nx * (j + p_.ny * k)) * 3;
    if (out_.ct)
    {
      out_.ct[local] = noisyCT(p_, content.ct, counter);
    }
    if (out_.mr)
    {
      out_.mr[local] = noisyMR(p_, content.mr, counter);
    }
  }

private:
  const HeadPhantomParameters& p_;
  const HeadPhantomBox& box_;
  const HeadPhantomBuffers& out_;
  const PhantomSampler sampler_;
  const int64_t bx_;
  const int64_t by_;
};
} // namespace

void makeHeadPhantom(const HeadPhantomParameters& p,
  const HeadPhantomBox& box,
  const HeadPhantomBuffers& out,
  const std::function<void(double)>& progress)
{
  checkHeadPhantomParameters(p);
  if (box.empty())
  {
    if (progress)
    {
      progress(1.0);
    }
    return;
  }
  checkBoxInside(p, box);
  const PhantomVoxelWriter writer(p, box, out);
  // Slabs of slices, so progress is reported from the calling thread between them.
  const int64_t slice = (box.extent[1] - box.extent[0] + 1) * (box.extent[3] - box.extent[2] + 1);
  const int64_t bz = box.extent[5] - box.extent[4] + 1;
  const int64_t slabSlices = std::max<int64_t>(1, bz / 16);
  for (int64_t k0 = 0; k0 < bz; k0 += slabSlices)
  {
    const int64_t k1 = std::min(bz, k0 + slabSlices);
    parallelFor(k0 * slice,
      k1 * slice,
      [&](int64_t begin, int64_t end, int)
      {
        for (int64_t v = begin; v < end; ++v)
        {
          writer.write(v);
        }
      });
    if (progress)
    {
      progress(double(k1) / double(bz));
    }
  }
}

HeadPhantom makeHeadPhantom(const HeadPhantomParameters& parameters)
{
  checkHeadPhantomParameters(parameters);
  HeadPhantom out;
  out.shape = GridShape{ parameters.nx, parameters.ny, parameters.nz };
  const auto n = static_cast<size_t>(out.shape.voxelCount());
  out.label.resize(n);
  out.ct.resize(n);
  out.mr.resize(n);
  out.labelFraction.resize(n);
  makeHeadPhantom(parameters,
    HeadPhantomBuffers{ out.label.data(), out.ct.data(), out.mr.data(), out.labelFraction.data() });
  return out;
}

} // namespace infofusion
