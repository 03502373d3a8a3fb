// SPDX-License-Identifier: BSD-3-Clause
#include "GridGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace infofusion
{

bool GridGeometry::sameGrid(const GridGeometry& other, double tolerance) const
{
  if (shape.nx != other.shape.nx || shape.ny != other.shape.ny || shape.nz != other.shape.nz)
  {
    return false;
  }
  double smallestSpacing = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
  {
    const double s1 = spacing[a];
    const double s2 = other.spacing[a];
    if (!(std::fabs(s1 - s2) <= tolerance * std::max(std::fabs(s1), std::fabs(s2))))
    {
      return false;
    }
    smallestSpacing = std::min({ smallestSpacing, std::fabs(s1), std::fabs(s2) });
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(std::fabs(origin[a] - other.origin[a]) <= tolerance * smallestSpacing))
    {
      return false;
    }
  }
  for (int k = 0; k < 9; ++k)
  {
    if (!(std::fabs(direction[k] - other.direction[k]) <= tolerance))
    {
      return false;
    }
  }
  return true;
}

} // namespace infofusion
