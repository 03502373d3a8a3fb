// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file HeadPhantom.h
/// A multimodal head phantom with known tissues (SPEC section 9): a CT-like volume in
/// Hounsfield units, an MR-T1-like volume and a label volume, on the 3D Shepp-Logan
/// ellipsoids. The geometry, the tissue table and their sources are in HeadPhantom.cxx.
///
/// The phantom spans the grid: normalized coordinates run from -1 to 1 along every axis
/// (x fastest; x left-right, +y anterior, +z superior), as in Kak & Slaney and MATLAB's
/// phantom3d. Every voxel depends only on its index and the parameters, so the output
/// is bit-identical for any thread count.
#include "GridShape.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace infofusion
{

/// The phantom's labels. Values are stable: they are written into the Label array.
enum class HeadTissue : uint8_t
{
  Background = 0, ///< air around the head
  Scalp = 1,      ///< skin, galea and subcutaneous tissue
  Fat = 2,        ///< orbital fat
  Bone = 3,       ///< skull and skull base
  Sinus = 4,      ///< air in the paranasal sinuses
  Ventricles = 5, ///< cerebrospinal fluid
  GreyMatter = 6,
  WhiteMatter = 7,
  Lesion = 8 ///< subacute ischaemic lesion
};
constexpr int kHeadTissueCount = 9;

/// "Background", "Scalp", ... (the enumerator names).
const char* headTissueName(HeadTissue tissue);

/// The six tissues of the objective quality table (SPEC section 9).
enum class QualityTissue : uint8_t
{
  Parenchyma = 0, ///< grey and white matter
  Ventricles = 1,
  SoftTissue = 2, ///< scalp and fat
  Lesion = 3,
  Bone = 4,
  Sinuses = 5
};
constexpr int kQualityTissueCount = 6;

/// "parenchyma", "ventricles", "soft tissue", "lesion", "bone", "sinuses".
const char* qualityTissueName(QualityTissue tissue);

/// The quality-table tissue a label belongs to; false for the background, which has none.
bool qualityTissueOf(HeadTissue tissue, QualityTissue& out);

enum class Modality : uint8_t
{
  None = 0,
  CT = 1,
  MR = 2
};

/// SPEC section 9: MR for parenchyma, ventricles, soft tissue and lesion; CT for bone
/// and sinuses.
Modality expectedModality(QualityTissue tissue);
/// The same through qualityTissueOf; Modality::None for the background.
Modality expectedModality(HeadTissue tissue);

/// A tissue's noise-free, pure-voxel intensities.
struct TissueIntensity
{
  double ct; ///< Hounsfield units
  double mr; ///< T1-weighted signal, fat = 1
};
TissueIntensity headTissueIntensity(HeadTissue tissue);

/// CT values are clamped to the 12-bit scanner range.
constexpr double kMinHounsfield = -1024.0;
constexpr double kMaxHounsfield = 3071.0;

/// Limits on the grid (3 to kMaxHeadPhantomAxis voxels per axis, at most
/// kMaxHeadPhantomVoxels in all: 3.5 GB of output).
constexpr int64_t kMaxHeadPhantomAxis = 2048;
constexpr int64_t kMaxHeadPhantomVoxels = int64_t(1) << 28;

struct HeadPhantomParameters
{
  int64_t nx = 128;
  int64_t ny = 128;
  int64_t nz = 96;
  uint64_t seed = 1;
  /// Standard deviation of the additive Gaussian CT noise, in HU (0 to 500).
  double ctNoise = 6.0;
  /// Standard deviation of each channel of the complex MR signal, fat = 1 (0 to 1). The
  /// magnitude image is Rician, as a scanner's.
  double mrNoise = 0.02;
  /// Averages the tissues over supersamples^3 points in each voxel; off samples the
  /// voxel centre only.
  bool partialVolume = true;
  /// Points per axis and voxel when partialVolume is on (1 to 8).
  int supersamples = 3;
};

/// Throws std::invalid_argument naming the first bad parameter.
void checkHeadPhantomParameters(const HeadPhantomParameters& parameters);

/// Where makeHeadPhantom writes; each array is the voxel count long (x fastest), and any
/// may be null.
struct HeadPhantomBuffers
{
  /// The tissue holding most of the voxel's supersamples (ties go to the tissue at the
  /// centre, then to the lower label).
  uint8_t* label = nullptr;
  float* ct = nullptr;
  float* mr = nullptr;
  /// The fraction of the voxel's supersamples in its labelled tissue: 1 for a voxel free
  /// of partial volume.
  float* labelFraction = nullptr;
};

/// `progress`, if given, is called on the calling thread with fractions from 0 to 1.
/// Throws as checkHeadPhantomParameters.
void makeHeadPhantom(const HeadPhantomParameters& parameters,
  const HeadPhantomBuffers& out,
  const std::function<void(double)>& progress = {});

/// An inclusive box of voxel indices of the whole nx x ny x nz grid, as a VTK extent
/// (i0, i1, j0, j1, k0, k1). A box with hi < lo on any axis is empty.
struct HeadPhantomBox
{
  int64_t extent[6] = { 0, -1, 0, -1, 0, -1 };
  bool empty() const
  {
    return extent[1] < extent[0] || extent[3] < extent[2] || extent[5] < extent[4];
  }
  int64_t voxelCount() const
  {
    return empty() ? 0
                   : (extent[1] - extent[0] + 1) * (extent[3] - extent[2] + 1) *
        (extent[5] - extent[4] + 1);
  }
};

/// The box of the whole grid.
HeadPhantomBox wholeHeadPhantomBox(const HeadPhantomParameters& parameters);

/// Only the voxels of `box`: each buffer is box.voxelCount() long (x fastest within the
/// box). Every voxel is bit-identical to the same voxel of the whole phantom (its
/// geometry and noise depend only on its global index and the parameters). An empty box
/// writes nothing. Throws as checkHeadPhantomParameters, and std::invalid_argument for a
/// non-empty box that does not lie inside the grid.
void makeHeadPhantom(const HeadPhantomParameters& parameters,
  const HeadPhantomBox& box,
  const HeadPhantomBuffers& out,
  const std::function<void(double)>& progress = {});

struct HeadPhantom
{
  GridShape shape;
  std::vector<uint8_t> label;
  std::vector<float> ct;
  std::vector<float> mr;
  std::vector<float> labelFraction;
};
HeadPhantom makeHeadPhantom(const HeadPhantomParameters& parameters);

/// The tissue at a point in normalized coordinates, without partial volume.
HeadTissue headTissueAt(double x, double y, double z);

/// A standard normal deviate that depends only on (seed, counter): the phantom's noise,
/// exposed so tests can check it.
double hashedNormal(uint64_t seed, uint64_t counter);

} // namespace infofusion
