// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ChannelMeasures.h
/// SPEC section 3 (thesis chapter 4): the registration channel's per-intensity
/// conditional entropy and mutual information, and the global entropies; SPEC section 11:
/// the specific informations I2 and I3 (Bramon et al., IEEE TVCG 2012). Bits.
#include "JointHistogram.h"

#include <vector>

namespace infofusion
{

struct ChannelMeasures
{
  /// p(i) and p(j), the marginals of the joint histogram.
  std::vector<double> probabilityA;
  std::vector<double> probabilityB;
  /// CE_A(i) = H(B | a=i) and MI_A(i) = I(a=i; B), per bin of A; NaN where p(i) = 0.
  std::vector<double> conditionalEntropyPerBinA;
  std::vector<double> mutualInformationPerBinA;
  /// CE_B(j) = H(A | b=j) and MI_B(j) = I(b=j; A), per bin of B; NaN where p(j) = 0.
  std::vector<double> conditionalEntropyPerBinB;
  std::vector<double> mutualInformationPerBinB;
  /// The specific informations (SPEC 11), filled by computeSpecificInformations; NaN
  /// where the bin is empty. For A's bin x against B (and the same with A and B exchanged):
  ///   I2_A(x) = H(B) - H(B | a=x), which can be negative;
  ///   I3_A(x) = sum_y p(y|x) I2_B(y), with I2_B(y) = H(A) - H(A | b=y).
  /// (I1 is mutualInformationPerBinA.) Each averages to I(A;B): sum_x p(x) Ik_A(x).
  std::vector<double> specificInformation2PerBinA;
  std::vector<double> specificInformation3PerBinA;
  std::vector<double> specificInformation2PerBinB;
  std::vector<double> specificInformation3PerBinB;

  double entropyA = 0.0;               // H(A)
  double entropyB = 0.0;               // H(B)
  double jointEntropy = 0.0;           // H(A,B)
  double conditionalEntropyBgivenA = 0.0; // H(B|A)
  double conditionalEntropyAgivenB = 0.0; // H(A|B)
  double mutualInformation = 0.0;      // I(A;B)
};

/// Throws std::invalid_argument when the histogram is empty (no voxel valid in both).
void computeChannelMeasures(const JointHistogram& joint, ChannelMeasures& out);

/// Fills the specific-information tables of `out` from the same joint histogram that
/// computeChannelMeasures made `out` from (it reads the entropies and the CE tables): one
/// pass over the histogram, apart from computeChannelMeasures so that those who need only
/// CE and MI do not pay for it (computeChannelMeasures leaves these tables as they were:
/// call this again after each computeChannelMeasures). Throws std::invalid_argument when
/// `out`'s tables do not have `joint`'s bin counts (or the histogram is empty or malformed).
void computeSpecificInformations(const JointHistogram& joint, ChannelMeasures& out);

/// Maps a per-bin table to every voxel: out[v] = perBin[bin(v)], NaN where the voxel
/// is not valid in `model` or in `other` (the channel uses both models).
void mapPerBinToVoxels(const QuantizedModel& model, const QuantizedModel& other,
  const std::vector<double>& perBin, float* out);

/// The four maps in one pass over the bins (the same values as four calls of
/// mapPerBinToVoxels, about half the time): CE_A, CE_B, MI_A, MI_B, NaN where the voxel
/// is not valid in both models. Any output may be null.
void mapChannelMeasuresToVoxels(const QuantizedModel& a, const QuantizedModel& b,
  const ChannelMeasures& measures, float* ceA, float* ceB, float* miA, float* miB);

/// The same for the specific-information maps (computeSpecificInformations first):
/// I2_A, I2_B, I3_A, I3_B, NaN where the voxel is not valid in both models. Any output
/// may be null. A separate pass, so the CE/MI maps cost nothing more.
void mapSpecificInformationsToVoxels(const QuantizedModel& a, const QuantizedModel& b,
  const ChannelMeasures& measures, float* i2A, float* i2B, float* i3A, float* i3B);

} // namespace infofusion
