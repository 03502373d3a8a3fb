// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ViewpointVisibility.h
/// SPEC section 13's channel (Ruiz et al., IEEE TVCG 2011): viewpoints x classes. From
/// each viewpoint v, orthographic rays cross a coarse volume of class labels; a sample of
/// class c contributes T(s) alpha_c(s) to its pixel (T the transparency in front of it),
/// and vis(c|v) sums those contributions over the viewpoint's rays. With p(v) uniform,
///
///     p(c) = sum_v vis(c|v) / sum_v sum_c vis(c|v).
///
/// The opacities, one per class, are then chosen to minimise KL(p || q) for a target q
/// over the classes (fitClassOpacities). Label 0 is empty (the background, or voxels no
/// class holds): fully transparent.
///
/// Each ray is one piece of work from start to end and each image row's sums are added in
/// a fixed order, so the result is the same, bit for bit, for any thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "GridShape.h"

namespace infofusion
{
namespace render
{

/// Labels 0 (empty) or 1 .. classes, one per voxel, x fastest; spacing in world units.
struct ClassVolume
{
  GridShape shape;
  std::array<double, 3> spacing{ { 1.0, 1.0, 1.0 } };
  std::vector<uint8_t> label;
  int classes = 0;
};

/// The 12 vertices of the regular icosahedron, unit vectors (viewing directions).
std::vector<std::array<double, 3>> icosahedronViewpoints();

struct VisibilitySettings
{
  /// Rays per side of each viewpoint's square image, which covers the volume's bounding
  /// sphere.
  int raysPerSide = 64;
  /// Samples a voxel's smallest spacing apart; the opacities are per that distance.
  double sampleDistance = 1.0;
  /// A ray stops once this opaque.
  double terminationOpacity = 0.99;
};

struct ChannelVisibility
{
  /// vis(c|v) at [v * classes + (label - 1)].
  std::vector<double> visibility;
  /// p(c), summing to 1 (all 0 when nothing is visible).
  std::vector<double> p;
  int viewpoints = 0;
  int classes = 0;
};

/// The channel for one opacity per class (opacity[label - 1], in [0, 1], for a sample
/// distance of the smallest spacing times sampleDistance). Throws std::invalid_argument on
/// a volume whose labels do not match its shape or exceed `classes`, or on opacities of
/// another count or outside [0, 1].
ChannelVisibility classVisibility(const ClassVolume& volume, const std::vector<double>& opacity,
  const std::vector<std::array<double, 3>>& viewpoints, const VisibilitySettings& settings = {});

/// KL(p || q) in bits; classes with p = 0 add nothing, a class with p > 0 and q = 0 makes it
/// infinite.
double klDivergenceBits(const std::vector<double>& p, const std::vector<double>& q);

struct OpacityFit
{
  std::vector<double> opacity; ///< per class, the fit of lowest KL met
  std::vector<double> p;       ///< p(c) with those opacities
  std::vector<double> q;       ///< the target
  double kl = 0.0;             ///< KL(p || q), bits
  int iterations = 0;
};

/// Bounds of a fitted opacity (a class is never invisible nor a wall).
constexpr double kMinimumClassOpacity = 1e-3;
constexpr double kMaximumClassOpacity = 0.95;
/// The fit's steps and the KL at which it stops.
constexpr int kOpacityFitIterations = 40;
constexpr double kOpacityFitTolerance = 1e-4;

/// Opacities minimising KL(p || q), q given per class (normalized here; every class with
/// a voxel should have q > 0). Start: every class at `start`. Each step moves each
/// opacity in log-odds by half the log of q(c) / p(c) (a class seen too little gets more
/// opaque, one seen too much less), within the bounds; the fit of lowest KL is kept.
/// Deterministic.
OpacityFit fitClassOpacities(const ClassVolume& volume, const std::vector<double>& q,
  const std::vector<std::array<double, 3>>& viewpoints, const VisibilitySettings& settings = {},
  double start = 0.05);

} // namespace render
} // namespace infofusion
