// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 6: the 16 strategies, their ties, NaN measures and invalid voxels, and
// the Fused / FusedRedGreen outputs.
#include "FusionRules.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace infofusion;

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr uint8_t A = 0;
constexpr uint8_t B = 1;

QuantizedModel quantized(const std::vector<float>& v, int bins = 4)
{
  QuantizedModel m;
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), bins, m);
  return m;
}

/// Nine voxels:
///   0: M_A < M_B      1: M_A > M_B      2: M_A = M_B = 1.5
///   3: M_A NaN        4: M_B NaN        5: both NaN
///   6: A invalid      7: B invalid      8: both invalid
struct Case
{
  std::vector<float> valuesA = { 1, 2, 3, 4, 5, 6, kNaNf, 8, kNaNf };
  std::vector<float> valuesB = { 10, 20, 30, 40, 50, 60, 70, kNaNf, kNaNf };
  std::vector<float> mA = { 1, 2, 1.5f, kNaNf, 1, kNaNf, 0.5f, 3, 3 };
  std::vector<float> mB = { 2, 1, 1.5f, 1, kNaNf, kNaNf, 0.7f, 0.1f, 3 };
  QuantizedModel a = quantized(valuesA);
  QuantizedModel b = quantized(valuesB);

  std::vector<uint8_t> decide(const std::string& name,
    Model reference = Model::A,
    double threshold = 1.5)
  {
    FusionParameters p;
    p.strategy = parseStrategy(name);
    p.reference = reference;
    p.threshold = threshold;
    std::vector<uint8_t> source(9, 77);
    decideSource(p, mA.data(), mB.data(), a, b, source.data());
    return source;
  }
};

using Sources = std::vector<uint8_t>;
} // namespace

TEST(FusionRules, MinimumConditionalEntropyTiesToA)
{
  // A when CE_A <= CE_B.
  const Sources expected = { A, B, A, B, A, A, B, A, A };
  Case c;
  EXPECT_EQ(c.decide("MCE"), expected);
  EXPECT_EQ(c.decide("NMCE"), expected);
}

TEST(FusionRules, MaximumMutualInformationTiesToA)
{
  // A when MI_A >= MI_B (max, not the <= printed in eq. 4.11 / 4.12).
  const Sources expected = { B, A, A, B, A, A, B, A, A };
  Case c;
  EXPECT_EQ(c.decide("MMI"), expected);
  EXPECT_EQ(c.decide("NMMI"), expected);
}

TEST(FusionRules, EntropyRateAndErasureEntropyTiesToB)
{
  // A when ER_A > ER_B (strict), likewise EE.
  const Sources expected = { B, A, B, B, A, A, B, A, A };
  Case c;
  for (const char* name : { "MER", "NMER", "MEE", "NMEE" })
  {
    EXPECT_EQ(c.decide(name), expected) << name;
  }
}

TEST(FusionRules, MoreThanThresholdWithReferenceA)
{
  // R = A when M_A > 1.5, else B; M_A NaN -> the other model (B).
  const Sources expected = { B, A, B, B, B, B, B, A, A };
  Case c;
  for (const char* name : { "CEMTT", "MIMTT", "ERMTT", "EEMTT" })
  {
    EXPECT_EQ(c.decide(name, Model::A, 1.5), expected) << name;
  }
}

TEST(FusionRules, LessThanThresholdWithReferenceA)
{
  // R = A when M_A < 1.5, else B (the tie at 1.5 goes to B).
  const Sources expected = { A, B, B, B, A, B, B, A, A };
  Case c;
  for (const char* name : { "CELTT", "MILTT", "ERLTT", "EELTT" })
  {
    EXPECT_EQ(c.decide(name, Model::A, 1.5), expected) << name;
  }
}

TEST(FusionRules, ThresholdRulesWithReferenceB)
{
  Case c;
  // R = B when M_B > 1.5: voxel 0 (2) -> B; 1 (1), 2 (tie), 3 (1) -> A; 4, 5 (NaN) -> A.
  const Sources more = { B, A, A, A, A, A, B, A, A };
  // R = B when M_B < 1.5: voxel 1 (1), 3 (1) -> B; 0, 2 -> A; NaN -> A.
  const Sources less = { A, B, A, B, A, A, B, A, A };
  for (const char* name : { "CEMTT", "MIMTT", "ERMTT", "EEMTT" })
  {
    EXPECT_EQ(c.decide(name, Model::B, 1.5), more) << name;
  }
  for (const char* name : { "CELTT", "MILTT", "ERLTT", "EELTT" })
  {
    EXPECT_EQ(c.decide(name, Model::B, 1.5), less) << name;
  }
}

TEST(FusionRules, ThresholdValueMatters)
{
  Case c;
  // T = 0.5: every finite M_A (1, 2, 1.5, 1) is above it.
  EXPECT_EQ(c.decide("CEMTT", Model::A, 0.5), (Sources{ A, A, A, B, A, B, B, A, A }));
  // T = 1: only values strictly above 1 -> voxels 1, 2.
  EXPECT_EQ(c.decide("CEMTT", Model::A, 1.0), (Sources{ B, A, A, B, B, B, B, A, A }));
  // T = 2.5: nothing below fails; all finite M_A are below -> A.
  EXPECT_EQ(c.decide("CELTT", Model::A, 2.5), (Sources{ A, A, A, B, A, B, B, A, A }));
  // Negative thresholds are allowed (MI can be compared against anything).
  EXPECT_EQ(c.decide("MILTT", Model::A, -1.0), (Sources{ B, B, B, B, B, B, B, A, A }));
}

TEST(FusionRules, NamesAndProperties)
{
  const char* names[kStrategyCount] = { "MCE",
    "NMCE",
    "MMI",
    "NMMI",
    "MER",
    "NMER",
    "MEE",
    "NMEE",
    "CEMTT",
    "CELTT",
    "MIMTT",
    "MILTT",
    "ERMTT",
    "ERLTT",
    "EEMTT",
    "EELTT" };
  const Measure measures[kStrategyCount] = { Measure::ConditionalEntropy,
    Measure::ConditionalEntropy,
    Measure::MutualInformation,
    Measure::MutualInformation,
    Measure::EntropyRate,
    Measure::EntropyRate,
    Measure::ErasureEntropy,
    Measure::ErasureEntropy,
    Measure::ConditionalEntropy,
    Measure::ConditionalEntropy,
    Measure::MutualInformation,
    Measure::MutualInformation,
    Measure::EntropyRate,
    Measure::EntropyRate,
    Measure::ErasureEntropy,
    Measure::ErasureEntropy };
  for (int i = 0; i < kStrategyCount; ++i)
  {
    const FusionStrategy s = parseStrategy(names[i]);
    EXPECT_EQ(s, strategyFromIndex(i));
    EXPECT_STREQ(strategyName(s), names[i]);
    EXPECT_EQ(measureOf(s), measures[i]) << names[i];
    EXPECT_EQ(isNormalized(s), i < 8 && i % 2 == 1) << names[i];
    EXPECT_EQ(isAsymmetric(s), i >= 8) << names[i];
  }
  EXPECT_THROW(strategyFromIndex(-1), std::invalid_argument);
  EXPECT_THROW(strategyFromIndex(16), std::invalid_argument);
}

TEST(FusionRules, ParseStrategyRejectsUnknownNames)
{
  for (const char* bad : { "", "mce", "Mce", "MCE ", "NMCEX", "MI", "CEMT", "MAXCE" })
  {
    try
    {
      parseStrategy(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    }
    catch (const std::invalid_argument& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("EELTT"), std::string::npos) << what; // lists the valid names
    }
  }
}

TEST(FusionRules, DecideSourceArgumentChecks)
{
  Case c;
  FusionParameters p;
  std::vector<uint8_t> source(9);
  p.strategy = FusionStrategy::MCE;
  EXPECT_THROW(
    decideSource(p, c.mA.data(), nullptr, c.a, c.b, source.data()), std::invalid_argument);
  // An asymmetric rule needs only the reference's map.
  p.strategy = FusionStrategy::CEMTT;
  p.reference = Model::B;
  p.threshold = 1.5;
  EXPECT_NO_THROW(decideSource(p, nullptr, c.mB.data(), c.a, c.b, source.data()));
  EXPECT_EQ(source, (Sources{ B, A, A, A, A, A, B, A, A }));
  EXPECT_THROW(
    decideSource(p, c.mA.data(), nullptr, c.a, c.b, source.data()), std::invalid_argument);
  const QuantizedModel shorter = quantized({ 1, 2, 3 });
  EXPECT_THROW(
    decideSource(p, c.mA.data(), c.mB.data(), c.a, shorter, source.data()), std::invalid_argument);
}

TEST(FusionRules, ComposeFusedHandCase)
{
  // A = 0 10 20 40 NaN 30 (range [0, 40]), B = 5 5 5 5 5 NaN (constant).
  const std::vector<float> va = { 0, 10, 20, 40, kNaNf, 30 };
  const std::vector<double> vb = { 5, 5, 5, 5, 5, NAN };
  const QuantizedModel a = quantized(va);
  QuantizedModel b;
  quantize(vb.data(), nullptr, 6, 4, b);
  // Source: A, A, A, B, B, B. Voxel 5 takes B, which is invalid there: Fused NaN, black.
  const std::vector<uint8_t> source = { A, A, A, B, B, B };
  std::vector<float> fused(6, -1.0f);
  std::vector<uint8_t> rgb(18, 99);
  composeFused(va.data(), vb.data(), a, b, source.data(), 6, fused.data(), rgb.data());
  EXPECT_FLOAT_EQ(fused[0], 0.0f);
  EXPECT_FLOAT_EQ(fused[1], 0.25f);
  EXPECT_FLOAT_EQ(fused[2], 0.5f);
  EXPECT_FLOAT_EQ(fused[3], 0.0f); // B is constant: 0
  EXPECT_FLOAT_EQ(fused[4], 0.0f); // B valid where A is not
  EXPECT_TRUE(std::isnan(fused[5]));
  // Red = round(255 A^) where Source = A; green = round(255 B^) where Source = B.
  const uint8_t expectedRgb[18] = { 0, 0, 0, 64, 0, 0, 128, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  for (int k = 0; k < 18; ++k)
  {
    EXPECT_EQ(rgb[k], expectedRgb[k]) << k;
  }
  // Now B varies: B = 0 1 2 3 4 NaN -> B^ = v/4, green 0 64 128 191 255.
  const std::vector<double> vb2 = { 0, 1, 2, 3, 4, NAN };
  quantize(vb2.data(), nullptr, 6, 4, b);
  const std::vector<uint8_t> allB = { B, B, B, B, B, B };
  composeFused(va.data(), vb2.data(), a, b, allB.data(), 6, fused.data(), rgb.data());
  const uint8_t green[6] = { 0, 64, 128, 191, 255, 0 };
  for (int v = 0; v < 6; ++v)
  {
    EXPECT_EQ(rgb[3 * v + 0], 0) << v;
    EXPECT_EQ(rgb[3 * v + 1], green[v]) << v;
    EXPECT_EQ(rgb[3 * v + 2], 0) << v;
    if (v < 5)
    {
      EXPECT_FLOAT_EQ(fused[v], v / 4.0f);
    }
  }
  // A at its maximum in red: 255.
  const std::vector<uint8_t> allA = { A, A, A, A, A, A };
  composeFused(va.data(), vb2.data(), a, b, allA.data(), 6, nullptr, rgb.data());
  EXPECT_EQ(rgb[3 * 3 + 0], 255);
  EXPECT_EQ(rgb[3 * 5 + 0], 191); // 30/40 * 255 = 191.25
  EXPECT_EQ(rgb[3 * 4 + 0], 0);   // A invalid: black
  // Either output may be null; a wrong count throws.
  EXPECT_NO_THROW(composeFused(va.data(), vb2.data(), a, b, allA.data(), 6, nullptr, nullptr));
  EXPECT_THROW(composeFused(va.data(), vb2.data(), a, b, allA.data(), 5, fused.data(), nullptr),
    std::invalid_argument);
}

TEST(FusionRules, ComposeFusedHugeMagnitudes)
{
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> va = { -big, big, 0.0 };
  const std::vector<unsigned char> vb = { 0, 255, 51 };
  QuantizedModel a, b;
  quantize(va.data(), nullptr, 3, 4, a);
  quantize(vb.data(), nullptr, 3, 4, b);
  std::vector<float> fused(3);
  const std::vector<uint8_t> allA = { A, A, A };
  composeFused(va.data(), vb.data(), a, b, allA.data(), 3, fused.data(), nullptr);
  EXPECT_FLOAT_EQ(fused[0], 0.0f);
  EXPECT_FLOAT_EQ(fused[1], 1.0f);
  EXPECT_FLOAT_EQ(fused[2], 0.5f);
  const std::vector<uint8_t> allB = { B, B, B };
  composeFused(va.data(), vb.data(), a, b, allB.data(), 3, fused.data(), nullptr);
  EXPECT_FLOAT_EQ(fused[2], 0.2f);
}

TEST(FusionRules, ComposeFusedDenormalRange)
{
  // A's range is the smallest denormal: 1 / (hi - lo) overflows to inf and v = lo gave
  // Fused = NaN (0 * inf) and an undefined NaN -> uint8 cast (found by FuzzCore). The
  // definition: lo -> 0, hi -> 1, and red levels 0 and 255.
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<double> va = { 0.0, tiny, 0.0 };
  const std::vector<unsigned char> vb = { 0, 255, 51 };
  QuantizedModel a, b;
  quantize(va.data(), nullptr, 3, 4, a);
  quantize(vb.data(), nullptr, 3, 4, b);
  std::vector<float> fused(3);
  std::vector<uint8_t> rgb(9);
  const std::vector<uint8_t> allA = { A, A, A };
  composeFused(va.data(), vb.data(), a, b, allA.data(), 3, fused.data(), rgb.data());
  EXPECT_EQ(fused[0], 0.0f);
  EXPECT_EQ(fused[1], 1.0f);
  EXPECT_EQ(fused[2], 0.0f);
  EXPECT_EQ(rgb, (std::vector<uint8_t>{ 0, 0, 0, 255, 0, 0, 0, 0, 0 }));
}

TEST(FusionRules, ThreadCountDoesNotChangeTheResult)
{
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 200000;
  std::vector<float> va(n), vb(n), ma(n), mb(n);
  for (int v = 0; v < n; ++v)
  {
    va[v] = u(rng) < 0.01f ? kNaNf : u(rng);
    vb[v] = u(rng) < 0.01f ? kNaNf : u(rng);
    ma[v] = u(rng) < 0.01f ? kNaNf : std::round(u(rng) * 8) / 8;
    mb[v] = std::round(u(rng) * 8) / 8;
  }
  const QuantizedModel a = quantized(va, 64);
  const QuantizedModel b = quantized(vb, 64);
  for (int s = 0; s < kStrategyCount; ++s)
  {
    FusionParameters p;
    p.strategy = strategyFromIndex(s);
    p.reference = s % 3 ? Model::A : Model::B;
    p.threshold = 0.5;
    std::vector<uint8_t> one(n), many(n);
    std::vector<float> f1(n), f2(n);
    std::vector<uint8_t> c1(3 * n), c2(3 * n);
    setThreadCount(1);
    decideSource(p, ma.data(), mb.data(), a, b, one.data());
    composeFused(va.data(), vb.data(), a, b, one.data(), n, f1.data(), c1.data());
    setThreadCount(2);
    decideSource(p, ma.data(), mb.data(), a, b, many.data());
    composeFused(va.data(), vb.data(), a, b, many.data(), n, f2.data(), c2.data());
    EXPECT_EQ(one, many) << strategyName(p.strategy);
    EXPECT_EQ(std::memcmp(f1.data(), f2.data(), n * sizeof(float)), 0);
    EXPECT_EQ(c1, c2);
  }
  setThreadCount(0);
}
