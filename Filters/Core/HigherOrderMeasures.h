// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file HigherOrderMeasures.h
/// SPEC section 4 (thesis chapter 5): per-voxel entropy rate (eq. 5.6) and erasure
/// entropy (eq. 5.16) of one model on its own, in bits.
#include "BlockHistogram.h"

namespace infofusion
{

struct HigherOrderGlobals
{
  double entropyRate = 0.0;    // H(X3 | X1, X2)
  double erasureEntropy = 0.0; // H^-(X1, X2, X3)
  uint64_t blocks = 0;         // blocks counted, one direction
};

/// ER(a) = -(1/|K|) sum_k log2(P3(x1,x2,a) / P12(x1,x2)) over the up-to-6 blocks ending at a;
/// EE(a) = -(1/|K|) sum_k log2(P3^3 / (P12 P13 P23)) over the up-to-3 blocks centred on a.
/// NaN where no block fits. Either map pointer may be null. Bit-identical for any
/// thread count.
void computeHigherOrderMaps(const QuantizedModel& model, const GridShape& shape,
  const BlockHistogram& histogram, float* entropyRateMap, float* erasureEntropyMap,
  HigherOrderGlobals* globals);

/// Global H(X3|X1,X2) and H^- from the tables alone.
HigherOrderGlobals computeHigherOrderGlobals(const BlockHistogram& histogram);

} // namespace infofusion
