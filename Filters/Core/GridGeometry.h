// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file GridGeometry.h
/// Physical placement of a volume: point = origin + direction * (index .* spacing).
#include "GridShape.h"

namespace infofusion
{

struct GridGeometry
{
  GridShape shape;
  double origin[3] = { 0.0, 0.0, 0.0 };
  double spacing[3] = { 1.0, 1.0, 1.0 };
  /// Row-major 3x3 direction cosines.
  double direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };

  /// Same dimensions, spacing, origin and direction, to within `tolerance` (relative
  /// to spacing for positions).
  bool sameGrid(const GridGeometry& other, double tolerance = 1e-6) const;
};

} // namespace infofusion
