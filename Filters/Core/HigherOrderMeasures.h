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
/// NaN where no block fits (so at every invalid voxel). Either map pointer may be null;
/// the maps have shape.voxelCount() floats, x fastest. `histogram` must have been built
/// from this model and shape.
///
/// Evaluation, bit-identical for any thread count: each block's term is computed once per
/// distinct triple in double (BlockHistogramTables.h gives the expressions); a voxel sums its
/// terms in double in the order x, y, z (for ER, per axis, the block coming from below
/// before the one from above) and stores float((0 - sum) / |K|), so a fully predictable voxel
/// is +0. The globals are the table sums in exact fixed point.
///
/// Throws std::invalid_argument when the model's size does not match the shape, when the
/// histogram is not built or was built for another grid or bin count, or when the model
/// has a block the histogram never counted.
void computeHigherOrderMaps(const QuantizedModel& model,
  const GridShape& shape,
  const BlockHistogram& histogram,
  float* entropyRateMap,
  float* erasureEntropyMap,
  HigherOrderGlobals* globals);

/// Global H(X3|X1,X2) = -sum P3 log2(P3 / P12) and H^-(X1,X2,X3) =
/// -sum P3 log2(P3^3 / (P12 P13 P23)) (P normalized by the total) from the tables alone;
/// zeros for a histogram that is not built or has no block.
HigherOrderGlobals computeHigherOrderGlobals(const BlockHistogram& histogram);

} // namespace infofusion
