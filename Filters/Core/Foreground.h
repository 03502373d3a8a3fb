// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Foreground.h
/// SPEC section 11: the background of a pair of volumes, left out of every statistic.
///
/// The background is the set of voxels that are at the background level in both models
/// and connected to the grid's boundary through such voxels (6-connectivity). A model's
/// background level is read off the grid's boundary voxels (the faces), where a head
/// scan holds air or zeros:
///
///     level = median(faces) + 6 * 1.4826 * MAD(faces)
///
/// over the faces' valid voxels (1.4826 * MAD is the standard deviation of Gaussian
/// noise, robust to the head where it touches a face). Six deviations cover CT air noise
/// and the Rician noise of MR air (a zero background gives level 0).
///
/// Padding: when a quarter or more of the face voxels hold the model's exact minimum (a
/// CT's -2048 or -3024 outside its circular field of view, the type's minimum, a
/// resampled image's fill) and a tenth or more lie above it, the level is read off the
/// faces above the minimum instead (a CT's air inside its field of view), provided those
/// form a narrow noise band: with m their median and s their spread, 6 s within a
/// quarter of [m, hi] and the level m + 6 s below the middle of [m, hi] (a face cutting
/// through tissue has a broad spread and keeps the first rule). The padding is below the
/// level, so it is background too.
///
/// The level is refused when it is not below the middle of the model's valid range,
/// (lo + hi) / 2: then the faces are not background (a volume cropped to the tissue) and
/// the model has no background. Enclosed air, such as the paranasal sinuses, is at the background
/// level but not connected to the boundary, so it stays foreground.
///
/// A voxel that is not valid in a model (NaN, inf, or outside the overlap) counts as at
/// that model's background level, so that the fill passes through it. An axis of one
/// voxel has no boundary (a 2-D image's boundary is its edges). Everything here uses
/// exact arithmetic on the values (medians, comparisons, min and max), so a distributed
/// run that gathers the same faces and the same low-voxel mask gets the same result.
#include "GridShape.h"

#include <cstdint>
#include <string>
#include <vector>

namespace infofusion
{

/// The deviations of the background noise above the faces' median that still count
/// as background (see the file comment).
constexpr double kBackgroundDeviations = 6.0;

/// Padding: the share of the faces at the exact minimum (at least 1 / kPaddingFaceShare),
/// the share above it (at least 1 / kPaddedNoiseFaceShare), and the widest noise band
/// (six deviations, as a share of the valid range) read off the faces above it.
constexpr size_t kPaddingFaceShare = 4;
constexpr size_t kPaddedNoiseFaceShare = 10;
constexpr double kPaddedNoiseRangeShare = 0.25;

struct BackgroundLevel
{
  /// False when the model has no background: no valid face voxel, or a level that is not
  /// below the middle of the valid range.
  bool found = false;
  /// Voxels at or below this value are at the background level.
  double level = 0.0;
  double faceMedian = 0.0;
  /// 1.4826 * the median absolute deviation of the faces.
  double faceSpread = 0.0;
  int64_t faceCount = 0;
  /// True when the faces hold padding at the model's minimum (paddingValue); faceMedian
  /// and faceSpread are then those of the faces above it.
  bool padding = false;
  double paddingValue = 0.0;
  /// The model's valid minimum (the lo the level was found with).
  double minimum = 0.0;
};

/// The level from the faces' valid values (any order; the vector is reordered) and the
/// model's valid range.
BackgroundLevel backgroundLevelFromFaces(std::vector<double>& faceValues, double lo, double hi);

/// Appends the valid values of the grid's boundary voxels that lie inside `box`. The
/// volume (x fastest) covers `local`; both boxes are x0 x1 y0 y1 z0 z1, half-open, in the
/// indices of the whole grid `whole`, and `box` lies in `local`. `overlap` (on `local`)
/// may be null.
template <typename T>
void appendFaceValues(const T* values, const uint8_t* overlap, const GridShape& whole,
  const int64_t local[6], const int64_t box[6], std::vector<double>& out);

/// low[v] becomes 0 where the model is valid and above the level (a 0 stays 0). Call it
/// once per model on a mask filled with 1. A model with no background (level.found
/// false) clears the whole mask.
template <typename T>
void clearAboveBackgroundLevel(
  const T* values, const uint8_t* overlap, int64_t count, const BackgroundLevel& level, uint8_t* low);

/// Flood fill from the boundary through voxels with low != 0 (6-connectivity). Writes
/// foreground[v] = 0 for the background, 1 elsewhere; returns the foreground count.
/// `low` and `foreground` may be the same buffer (the fill then works in place).
int64_t fillBackgroundFromBoundary(const uint8_t* low, const GridShape& shape, uint8_t* foreground);

/// The rim's depth, in 6-connected steps from the background.
constexpr int kRimDepth = 2;

/// anyLow[v] becomes 1 where the model is valid, at or below its level and above its
/// valid minimum (a 1 stays 1): the exact minimum is no reading of the background but a
/// mask (a CT's padding, a resampled MR's fill beyond its field of view, a skull-stripped
/// image's zeros). Nothing changes for a model with no background. Call it
/// once per model on a mask filled with 0.
template <typename T>
void markAtBackgroundLevel(
  const T* values, const uint8_t* overlap, int64_t count, const BackgroundLevel& level, uint8_t* anyLow);

/// SPEC 11's rim: after the fill, the foreground voxels that one model reads as
/// background (anyLow) are peeled off where they touch the background, kRimDepth
/// steps deep: the CT's air that a coarser or slightly shifted MR still shows bright at
/// the skin, the walls of a container and a table that only the CT sees (the MR is at its
/// level there), and the noise specks in the air. Tissue both models show stays, and so
/// does whatever is enclosed. With no background (a model without one) nothing is
/// peeled. Returns the new foreground count.
int64_t removeThinRim(const uint8_t* anyLow, const GridShape& shape, uint8_t* foreground);

struct ForegroundResult
{
  /// 1 for foreground, 0 for background, one per voxel.
  std::vector<uint8_t> foreground;
  int64_t foregroundCount = 0;
  /// The foreground after the fill, before the rim (-1: not recorded).
  int64_t filledCount = -1;
  BackgroundLevel levelA;
  BackgroundLevel levelB;
  /// A line for field data and logs: each model's level, or why it has none.
  std::string describe() const;
};

/// One model's part of the serial rule on the whole grid: its level from the grid's faces
/// and its valid range, then clearAboveBackgroundLevel. `low` must start filled with 1;
/// after both models, fillBackgroundFromBoundary gives the foreground.
template <typename T>
BackgroundLevel markBackgroundLevel(
  const T* values, const uint8_t* overlap, const GridShape& shape, uint8_t* low);

} // namespace infofusion
