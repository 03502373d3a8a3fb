// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ChannelMeasures.h
/// SPEC section 3 (thesis chapter 4): the registration channel's per-intensity
/// conditional entropy and mutual information, and the global entropies. Bits.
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

  double entropyA = 0.0;               // H(A)
  double entropyB = 0.0;               // H(B)
  double jointEntropy = 0.0;           // H(A,B)
  double conditionalEntropyBgivenA = 0.0; // H(B|A)
  double conditionalEntropyAgivenB = 0.0; // H(A|B)
  double mutualInformation = 0.0;      // I(A;B)
};

/// Throws std::invalid_argument when the histogram is empty (no voxel valid in both).
void computeChannelMeasures(const JointHistogram& joint, ChannelMeasures& out);

/// Maps a per-bin table to every voxel: out[v] = perBin[bin(v)], NaN where the voxel
/// is not valid in `model` or in `other` (the channel uses both models).
void mapPerBinToVoxels(const QuantizedModel& model, const QuantizedModel& other,
  const std::vector<double>& perBin, float* out);

/// The four maps in one pass over the bins (the same values as four calls of
/// mapPerBinToVoxels, about half the time): CE_A, CE_B, MI_A, MI_B, NaN where the voxel
/// is not valid in both models. Any output may be null.
void mapChannelMeasuresToVoxels(const QuantizedModel& a, const QuantizedModel& b,
  const ChannelMeasures& measures, float* ceA, float* ceB, float* miA, float* miB);

} // namespace infofusion
