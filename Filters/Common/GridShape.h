// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file GridShape.h
/// The dimensions of a structured volume, x fastest. VTK-free.
#include <cstdint>

namespace infofusion
{

struct GridShape
{
  int64_t nx = 0;
  int64_t ny = 0;
  int64_t nz = 0;

  int64_t voxelCount() const { return nx * ny * nz; }
  int64_t index(int64_t x, int64_t y, int64_t z) const { return x + nx * (y + ny * z); }
};

} // namespace infofusion
