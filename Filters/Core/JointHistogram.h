// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file JointHistogram.h
/// SPEC section 3: n(i,j) over the voxels valid in both models.
#include "Quantization.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace infofusion
{

struct JointHistogram
{
  int binsA = 0;
  int binsB = 0;
  /// Row-major: counts[i * binsB + j] is n(binA = i, binB = j).
  std::vector<uint64_t> counts;
  uint64_t total = 0;

  uint64_t at(int i, int j) const { return counts[static_cast<size_t>(i) * binsB + j]; }
};

/// Throws std::invalid_argument when the models differ in voxel count.
void computeJointHistogram(const QuantizedModel& a, const QuantizedModel& b, JointHistogram& out);

} // namespace infofusion
