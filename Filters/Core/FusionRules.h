// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file FusionRules.h
/// SPEC sections 6 and 11: the strategies that pick, at each voxel, which model shows.
#include "Quantization.h"

#include <cstdint>
#include <string>

namespace infofusion
{

// clang-format off: one line per family of SPEC 6 and 11
enum class FusionStrategy
{
  MCE, NMCE, MMI, NMMI, MER, NMER, MEE, NMEE,
  CEMTT, CELTT, MIMTT, MILTT, ERMTT, ERLTT, EEMTT, EELTT,
  // SPEC 11: the specific informations I2 and I3 (A when I_A >= I_B), then AUTO.
  MI2, NMI2, MI3, NMI3,
  AUTO
};
// clang-format on
constexpr int kStrategyCount = 21;

enum class Measure
{
  ConditionalEntropy,
  MutualInformation,
  EntropyRate,
  ErasureEntropy,
  SpecificInformation2, // I2 (SPEC 11)
  SpecificInformation3  // I3 (SPEC 11)
};
enum class Model : uint8_t
{
  A = 0,
  B = 1
};

/// "MCE" ... "EELTT", "MI2" ... "NMI3", "AUTO", exactly the SPEC names. Throws
/// std::invalid_argument otherwise.
FusionStrategy parseStrategy(const std::string& name);
const char* strategyName(FusionStrategy strategy);
FusionStrategy strategyFromIndex(int index); // 0..20 in the order above
/// The measure a strategy compares (AUTO: MutualInformation, though it is decided apart).
Measure measureOf(FusionStrategy strategy);
bool isNormalized(FusionStrategy strategy); // NM*, NMI2, NMI3 use M^ with collapse
bool isAsymmetric(FusionStrategy strategy); // *MTT / *LTT use R, O and T

struct FusionParameters
{
  FusionStrategy strategy = FusionStrategy::MCE;
  Model reference = Model::A;
  double threshold = 0.0; // bits, on the raw measure
};

/// Writes Source (0 = A, 1 = B) per voxel. measureA/measureB are the maps the strategy
/// compares: normalized and collapsed for NM*, raw otherwise. Where a measure is NaN the
/// other model is taken; where the chosen model is not valid and the other is, the
/// other; where neither is valid, A.
/// In detail: validity (from the bins) decides first; with both valid, a symmetric rule
/// takes the model whose measure is not NaN, and A when both are NaN; an asymmetric rule
/// reads only M_R (measureO may be null) and takes O when M_R is NaN. Ties as in SPEC 6:
/// MCE/NMCE, MMI/NMMI and MI2/NMI2/MI3/NMI3 give A, MER/NMER/MEE/NMEE give B,
/// *MTT/*LTT give O.
/// Throws std::invalid_argument for models of different sizes, a missing map, a NaN
/// threshold, or AUTO (which decideAutoSource decides). The voxel count is the models' size.
void decideSource(const FusionParameters& parameters,
  const float* measureA,
  const float* measureB,
  const QuantizedModel& a,
  const QuantizedModel& b,
  uint8_t* source);

/// Fused = the chosen model's intensity normalized over its own valid range to [0,1]
/// (0 for a constant model), NaN where the chosen model is not valid. FusedRedGreen is
/// A in red, B in green (3 bytes per voxel). Either output may be null.
/// Red/green levels are round-half-up(255 * Fused): (R, G, B) = (level, 0, 0) where
/// Source = A, (0, level, 0) where Source = B, black where the chosen model is not
/// valid. valuesB is B on A's grid (the resampled values when the grids differ).
/// `foreground` (SPEC 11; null: every voxel is foreground) marks the background with 0:
/// there a finite A is shown whatever its bin, normalized over A's (foreground) range and
/// clamped to [0,1], as Source = A asks; a NaN or inf A stays NaN and black.
/// Throws std::invalid_argument when count differs from the models' size.
/// The ranges of what composeFused wrote, found on the way (no pass over the outputs of
/// its own): `found` is false where the composition could not tell them (then measure).
struct ComposedRanges
{
  bool found = false;
  double fused[2] = { 0, 0 };           ///< over the voxels whose Fused is not NaN
  double redGreen[3][2] = { { 0, 0 } }; ///< each component's
  double redGreenNorm[2] = { 0, 0 };    ///< the 3-vectors' L2 norm
  double source[2] = { 0, 0 };
};

/// `ranges` (optional): what the outputs hold, when both are written from integer inputs.
// clang-format off
template <typename TA, typename TB>
void composeFused(const TA* valuesA, const TB* valuesB, const QuantizedModel& a,
  const QuantizedModel& b, const uint8_t* source, int64_t count, float* fused,
  uint8_t* redGreen, const uint8_t* foreground = nullptr, ComposedRanges* ranges = nullptr);
// clang-format on

} // namespace infofusion
