// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file AutomaticTransferFunctions.h
/// SPEC section 13's transfer functions from a fusion's classes: one opacity plateau and
/// one hue per class, in the model that shows the class.
///
/// 1. The classes are AUTO's (labels 1 .. K, 0 for none), each shown from one model.
/// 2. A class's interval in its model: the kIntervalLow to kIntervalHigh quantiles of that
///    model's values over the class's voxels on the coarse copy.
/// 3. The opacities: the channel of ViewpointVisibility.h on a coarse copy of the labels
///    (every axis sampled with one stride, so that no side exceeds coarseSide), fitted to
///    the default target q, uniform over the classes that hold a voxel: every tissue
///    equally visible from around the volume, whatever its size (a small lesion as much as
///    the body), and nothing of the target read from labels of a phantom.
/// 4. The colours: class c takes hue c of a fixed qualitative palette (the same class, the
///    same hue, run after run), from a dark shade at the interval's low end to a light one
///    at its high end (the lightness rises with the intensity).
///
/// Deterministic and the same for any thread count (the channel is; everything else is
/// serial).
#include <array>
#include <cstdint>
#include <vector>

#include "GridShape.h"
#include "ViewpointVisibility.h"

namespace infofusion
{
namespace render
{

constexpr double kIntervalLow = 0.02;
constexpr double kIntervalHigh = 0.98;
/// The coarse copy's largest side, in voxels.
constexpr int kCoarseSide = 64;

struct ClassTransferFunction
{
  int label = 0;     ///< 1 .. K
  int model = 0;     ///< 0 = A, 1 = B
  double lo = 0.0;   ///< the interval in that model's values
  double hi = 0.0;
  double opacity = 0.0; ///< per sample distance of the smallest spacing
  std::array<double, 3> dark{};  ///< RGB at lo
  std::array<double, 3> light{}; ///< RGB at hi
  double p = 0.0; ///< its share of the visibility
  double q = 0.0; ///< its share in the target
  int64_t voxels = 0; ///< on the coarse copy
};

struct AutomaticTransferFunctions
{
  std::vector<ClassTransferFunction> classes; ///< the classes with a voxel, by label
  double kl = 0.0;                            ///< KL(p || q), bits
  int iterations = 0;
  GridShape coarse;
};

/// The qualitative palette's colour for class `label` (1-based; it repeats after 10).
std::array<double, 3> classHue(int label);

/// From the fusion's labels (0 .. shows.size()) and the models' values, all on one grid
/// (x fastest) of `spacing`; `shows[label - 1]` is the model each class shows. Throws
/// std::invalid_argument for an empty grid, a label above shows.size(), or no labelled
/// voxel on the coarse copy.
AutomaticTransferFunctions computeAutomaticTransferFunctions(const GridShape& shape,
  const std::array<double, 3>& spacing, const uint8_t* label, const float* a, const float* b,
  const std::vector<uint8_t>& shows, int coarseSide = kCoarseSide);

} // namespace render
} // namespace infofusion
