// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file FusionRayCaster.h
/// SPEC section 8, the thesis's "voxel shader", as a CPU ray caster. At each sample s:
///   a = A(s), b = B(s), w = Source(s), all trilinear;
///   (c_a, alpha_a) = TF_A(a), (c_b, alpha_b) = TF_B(b);
///   (c, alpha) = (1 - w)(c_a, alpha_a) + w (c_b, alpha_b);
///   alpha is corrected for the sample distance, 1 - (1 - alpha)^(d / u), with u the
///   unit distance of A's opacity function where w = 0 and of B's where w = 1;
///   front-to-back compositing stops once the ray is TerminationOpacity opaque.
/// Leaping over macro cells in which no sample can have opacity changes no pixel: it
/// only skips samples that would add nothing. Each pixel is one thread's work from
/// start to end, so the image is identical for any thread count.
#include <array>
#include <cstdint>

#include "FusionVolume.h"
#include "ModelClassification.h"

namespace infofusion
{
namespace render
{

/// Where the rays go. Index space is the volume's continuous voxel coordinates
/// (0 .. dims-1 per axis); the VTK layer composes camera, prop and image matrices.
struct RayCastView
{
  /// Row-major 4x4: homogeneous index-space point of an NDC point (x, y, z, 1). Each ray
  /// runs from NDC z = -1 (near plane) to z = +1 (far plane).
  std::array<double, 16> ndcToIndex{};
  /// Row-major 3x3: world displacement of an index-space displacement (for the sample
  /// distance and for shading normals).
  std::array<double, 9> indexToWorld{};
  /// Rays across the whole viewport (fewer than pixels when image sampling is coarse).
  std::array<int, 2> viewport{ { 0, 0 } };
  /// The rays to cast: x0, y0, width, height within the viewport (rows bottom-up).
  std::array<int, 4> rect{ { 0, 0, 0, 0 } };

  /// A piece of a larger volume (distributed rendering): index space is then the whole
  /// volume's, whose points run 0 .. wholeDims-1 per axis, and the piece's first point sits
  /// at `offset`. Neighbouring pieces share their boundary layer of points; the samples on
  /// a shared face belong to the piece above it. Every ray's samples lie on the whole
  /// volume's lattice (they start where the ray enters the whole, cropped box), so the
  /// pieces together take exactly the samples of the whole volume. wholeDims 0 (default):
  /// the volume is whole.
  std::array<int, 3> offset{ { 0, 0, 0 } };
  std::array<int, 3> wholeDims{ { 0, 0, 0 } };
};

struct RayCastSettings
{
  double sampleDistance = 1.0; ///< world units between samples along a ray
  double unitDistanceA = 1.0;  ///< opacity unit distance of A's transfer function
  double unitDistanceB = 1.0;  ///< and of B's
  float terminationOpacity = 0.99f;

  /// Headlight Blinn-Phong on the gradient of the mixed intensity (1 - w) a' + w b',
  /// a' and b' each model's value scaled to [0, 1] over its own range.
  bool shade = false;
  float ambient = 0.1f;
  float diffuse = 0.7f;
  float specular = 0.2f;
  float specularPower = 10.0f;

  /// vtkVolumeMapper's cropping: planes xmin, xmax, ymin, ymax, zmin, zmax in index space
  /// (the whole volume's, for a piece)
  /// and a 27-bit mask of the regions kept (bit x + 3y + 9z, 0 below the min plane, 1
  /// between, 2 above the max plane; 0x2000 keeps only the sub-volume).
  bool cropping = false;
  std::array<double, 6> croppingPlanes{ { 0, 0, 0, 0, 0, 0 } };
  int croppingFlags = 0x2000;

  /// Start each ray a fraction of a step late, the fraction a hash of the pixel: the
  /// regular sample lattice otherwise draws rings on every sharp surface (wood grain).
  /// Deterministic, so images stay identical for any thread count.
  bool jitter = false;

  /// Leap over transparent macro cells. Off only to show (in tests and benchmarks) that
  /// leaping changes no pixel and what it saves.
  bool leapEmptySpace = true;

  int threads = 0; ///< 0: infofusion::threadCount()
};

struct RayCastStatistics
{
  int64_t rays = 0;           ///< rays that met the volume
  int64_t samples = 0;        ///< samples classified
  int64_t leapedMacroCells = 0; ///< macro cells skipped as transparent
};

/// Casts the rays of view.rect and writes them as premultiplied RGBA bytes, rect[2] x
/// rect[3] pixels, rows bottom-up. Throws std::invalid_argument on inconsistent input.
void castRays(const FusionVolume& volume, const ModelClassification& classA,
  const ModelClassification& classB, const RayCastView& view, const RayCastSettings& settings,
  uint8_t* rgba, RayCastStatistics* statistics = nullptr);

} // namespace render
} // namespace infofusion
