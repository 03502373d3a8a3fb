// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ChannelIdentities.h
/// The identities between the per-bin tables of ChannelMeasures and its globals, as the
/// channel's tests check them (TestChannelMeasures on hand-made and random histograms,
/// TestChannelIdentitiesRealData on real volumes). Each weighted mean runs over the
/// non-empty bins, in bin order.
#include "ChannelMeasures.h"

#include <gtest/gtest.h>

#include <vector>

namespace infofusion
{
namespace channel_identities
{

/// sum_x p(x) table(x) over the non-empty bins.
inline double average(const std::vector<double>& p, const std::vector<double>& table)
{
  double s = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
  {
    if (p[i] > 0)
    {
      s += p[i] * table[i];
    }
  }
  return s;
}

/// SPEC section 3, both ways: sum_i p(i) CE_A(i) = H(B|A), sum_i p(i) MI_A(i) = I(A;B) =
/// H(B) - H(B|A); likewise over B's bins with H(A|B) and H(A).
inline void expectChannelIdentities(const ChannelMeasures& m, double tolerance)
{
  const double mi = m.mutualInformation;
  EXPECT_NEAR(
    average(m.probabilityA, m.conditionalEntropyPerBinA), m.conditionalEntropyBgivenA, tolerance);
  EXPECT_NEAR(average(m.probabilityA, m.mutualInformationPerBinA), mi, tolerance);
  EXPECT_NEAR(mi, m.entropyB - m.conditionalEntropyBgivenA, tolerance);
  EXPECT_NEAR(
    average(m.probabilityB, m.conditionalEntropyPerBinB), m.conditionalEntropyAgivenB, tolerance);
  EXPECT_NEAR(average(m.probabilityB, m.mutualInformationPerBinB), mi, tolerance);
  EXPECT_NEAR(mi, m.entropyA - m.conditionalEntropyAgivenB, tolerance);
}

/// SPEC 11: sum_x p(x) I_k(x) = I(A;B) for k = 2 and 3, over A's bins and over B's.
inline void expectSpecificInformationIdentities(const ChannelMeasures& m, double tolerance)
{
  const double mi = m.mutualInformation;
  EXPECT_NEAR(average(m.probabilityA, m.specificInformation2PerBinA), mi, tolerance);
  EXPECT_NEAR(average(m.probabilityA, m.specificInformation3PerBinA), mi, tolerance);
  EXPECT_NEAR(average(m.probabilityB, m.specificInformation2PerBinB), mi, tolerance);
  EXPECT_NEAR(average(m.probabilityB, m.specificInformation3PerBinB), mi, tolerance);
}

} // namespace channel_identities
} // namespace infofusion
