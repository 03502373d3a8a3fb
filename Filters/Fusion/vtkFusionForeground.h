// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionForeground
 * @brief   SPEC 11's foreground of the two models on A's grid, serial or over MPI ranks
 *
 * Runs the core's rule (Filters/Core/Foreground.h) on the models' arrays. On several MPI
 * ranks every rank contributes the face values and the low-voxel mask of the voxels it
 * owns; all ranks gather them, fill the whole grid's background from its boundary (the
 * connected component spans ranks) and keep their own extent, so the result is the
 * serial one bit for bit. Not wrapped.
 */
#ifndef vtkFusionForeground_h
#define vtkFusionForeground_h

#include "Foreground.h"
#include "GridShape.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataArray;
class vtkFusionDistribution;

class vtkFusionForeground
{
public:
  /// `a` and `b` cover the models' extent `local` (x0 x1 y0 y1 z0 z1, half-open, in the
  /// whole grid's indices); `owned` is the part this rank counts (the whole grid
  /// serially). `overlap` (on `local`) may be null. Collective when `dist` is not null.
  /// False with a message for a non-numeric array.
  bool Compute(vtkDataArray* a, vtkDataArray* b, const uint8_t* overlap,
    const infofusion::GridShape& whole, const int64_t local[6], const int64_t owned[6],
    vtkFusionDistribution* dist, std::string& error);

  /// 1 for foreground, 0 for background, on `local`.
  std::vector<uint8_t> Mask;
  /// Foreground voxels of the whole grid.
  int64_t Count = 0;
  infofusion::ForegroundResult Levels;
};

#endif
