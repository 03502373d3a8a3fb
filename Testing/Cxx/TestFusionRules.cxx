// SPDX-License-Identifier: BSD-3-Clause
// SPEC sections 6 and 11: the 20 decided strategies (AUTO is decided apart), their ties,
// NaN measures and invalid voxels, and the Fused / FusedRedGreen outputs.
#include "FusionRules.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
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

/// Every strategy that decideSource decides: all but AUTO (decideAutoSource).
std::vector<FusionStrategy> decidedStrategies()
{
  std::vector<FusionStrategy> out;
  for (int s = 0; s < kStrategyCount; ++s)
  {
    if (strategyFromIndex(s) != FusionStrategy::AUTO)
    {
      out.push_back(strategyFromIndex(s));
    }
  }
  return out;
}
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

TEST(FusionRules, SpecificInformationsTieToA)
{
  // SPEC 11: A when I_A >= I_B, for I2 and I3, raw or normalized (ties to A, as MMI).
  const Sources expected = { B, A, A, B, A, A, B, A, A };
  Case c;
  for (const char* name : { "MI2", "NMI2", "MI3", "NMI3" })
  {
    EXPECT_EQ(c.decide(name), expected) << name;
    // The reference and threshold are not read.
    EXPECT_EQ(c.decide(name, Model::B, -7.0), expected) << name;
  }
}

TEST(FusionRules, SpecificInformationsWithNegativeValues)
{
  // I2 can be negative: the rule compares signed values (and -0 ties with +0, to A).
  Case c;
  c.mA = { -1.0f, -0.5f, -0.0f, -2.0f, 0.25f, -3.0f, 1, 1, 1 };
  c.mB = { -0.5f, -1.0f, 0.0f, -2.0f, -0.25f, kNaNf, 1, 1, 1 };
  const Sources expected = { B, A, A, A, A, A, B, A, A };
  for (const char* name : { "MI2", "NMI2", "MI3", "NMI3" })
  {
    EXPECT_EQ(c.decide(name), expected) << name;
  }
}

TEST(FusionRules, AutoIsNotDecidedHere)
{
  Case c;
  FusionParameters p;
  p.strategy = FusionStrategy::AUTO;
  std::vector<uint8_t> source(9);
  try
  {
    decideSource(p, c.mA.data(), c.mB.data(), c.a, c.b, source.data());
    ADD_FAILURE() << "decideSource decided AUTO";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_STREQ(e.what(), "AUTO is decided by decideAutoSource");
  }
  EXPECT_EQ(measureOf(FusionStrategy::AUTO), Measure::MutualInformation);
  EXPECT_FALSE(isNormalized(FusionStrategy::AUTO));
  EXPECT_FALSE(isAsymmetric(FusionStrategy::AUTO));
  EXPECT_EQ(parseStrategy("AUTO"), FusionStrategy::AUTO);
  EXPECT_EQ(strategyFromIndex(20), FusionStrategy::AUTO);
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
  // In strategyFromIndex order: each name and the measure it decides on.
  const struct
  {
    const char* name;
    Measure measure;
  } strategies[kStrategyCount] = {
    // clang-format off
    { "MCE", Measure::ConditionalEntropy },    { "NMCE", Measure::ConditionalEntropy },
    { "MMI", Measure::MutualInformation },     { "NMMI", Measure::MutualInformation },
    { "MER", Measure::EntropyRate },           { "NMER", Measure::EntropyRate },
    { "MEE", Measure::ErasureEntropy },        { "NMEE", Measure::ErasureEntropy },
    { "CEMTT", Measure::ConditionalEntropy },  { "CELTT", Measure::ConditionalEntropy },
    { "MIMTT", Measure::MutualInformation },   { "MILTT", Measure::MutualInformation },
    { "ERMTT", Measure::EntropyRate },         { "ERLTT", Measure::EntropyRate },
    { "EEMTT", Measure::ErasureEntropy },      { "EELTT", Measure::ErasureEntropy },
    { "MI2", Measure::SpecificInformation2 },  { "NMI2", Measure::SpecificInformation2 },
    { "MI3", Measure::SpecificInformation3 },  { "NMI3", Measure::SpecificInformation3 },
    { "AUTO", Measure::MutualInformation },
    // clang-format on
  };
  static_assert(kStrategyCount == 21, "16 of SPEC 6, MI2 NMI2 MI3 NMI3 and AUTO (SPEC 11)");
  for (int i = 0; i < kStrategyCount; ++i)
  {
    const char* name = strategies[i].name;
    const FusionStrategy s = parseStrategy(name);
    EXPECT_EQ(s, strategyFromIndex(i));
    EXPECT_STREQ(strategyName(s), name);
    EXPECT_EQ(measureOf(s), strategies[i].measure) << name;
    const bool normalized = (i < 8 && i % 2 == 1) || i == 17 || i == 19;
    EXPECT_EQ(isNormalized(s), normalized) << name;
    EXPECT_EQ(isAsymmetric(s), i >= 8 && i < 16) << name;
  }
  EXPECT_EQ(decidedStrategies().size(), 20u);
  EXPECT_THROW(strategyFromIndex(-1), std::invalid_argument);
  EXPECT_THROW(strategyFromIndex(21), std::invalid_argument);
}

TEST(FusionRules, ParseStrategyRejectsUnknownNames)
{
  for (const char* bad : { "", "mce", "Mce", "MCE ", "NMCEX", "MI", "CEMT", "MAXCE", "MI1", "MI4",
         "NMI", "nmi2", "I2", "Auto", "auto", "AUTO " })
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
      EXPECT_NE(what.find("NMI3"), std::string::npos) << what;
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
  for (const FusionStrategy strategy : decidedStrategies())
  {
    const int s = static_cast<int>(strategy);
    FusionParameters p;
    p.strategy = strategy;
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

// ---------------------------------------------------------------------------------------
// The fast paths (branch-free decisions with a float threshold, the per-value tables of
// composeFused, the 4-byte red/green stores) against a plain per-voxel reference: the
// original scalar code, written out from the definitions. Bit for bit, any thread count.
namespace
{
uint8_t referenceChoice(const FusionParameters& p, float ma, float mb)
{
  const FusionStrategy s = p.strategy;
  if (!isAsymmetric(s))
  {
    if (std::isnan(ma) || std::isnan(mb))
    {
      return std::isnan(ma) && !std::isnan(mb) ? 1 : 0;
    }
    bool chooseA = false;
    switch (measureOf(s))
    {
      case Measure::ConditionalEntropy:
        chooseA = ma <= mb;
        break;
      case Measure::MutualInformation:
      case Measure::SpecificInformation2:
      case Measure::SpecificInformation3:
        chooseA = ma >= mb;
        break;
      case Measure::EntropyRate:
      case Measure::ErasureEntropy:
        chooseA = ma > mb;
        break;
    }
    return chooseA ? 0 : 1;
  }
  const uint8_t reference = p.reference == Model::A ? 0 : 1;
  const uint8_t other = 1 - reference;
  const float r = p.reference == Model::A ? ma : mb;
  if (std::isnan(r))
  {
    return other;
  }
  const bool more = s == FusionStrategy::CEMTT || s == FusionStrategy::MIMTT ||
    s == FusionStrategy::ERMTT || s == FusionStrategy::EEMTT;
  const bool chooseR = more ? (r > p.threshold) : (r < p.threshold);
  return chooseR ? reference : other;
}

std::vector<uint8_t> referenceDecide(const FusionParameters& p, const std::vector<float>& ma,
  const std::vector<float>& mb, const QuantizedModel& a, const QuantizedModel& b)
{
  std::vector<uint8_t> source(ma.size());
  for (size_t v = 0; v < ma.size(); ++v)
  {
    const bool validA = a.bins[v] != kInvalidBin;
    const bool validB = b.bins[v] != kInvalidBin;
    source[v] = (validA && validB) ? referenceChoice(p, ma[v], mb[v])
                                   : (validA || !validB ? 0 : 1);
  }
  return source;
}

double referenceUnit(const QuantizedModel& m, double v)
{
  double lo = 0.0, factor = 1.0, inverse = 0.0;
  if (m.hi > m.lo)
  {
    const bool halved = !std::isfinite(m.hi - m.lo);
    factor = halved ? 0.5 : 1.0;
    lo = m.lo * factor;
    inverse = 1.0 / (m.hi * factor - m.lo * factor);
  }
  const double t = (v * factor - lo) * inverse;
  return t > 0.0 ? (t > 1.0 ? 1.0 : t) : 0.0;
}

template <typename TA, typename TB>
void referenceCompose(const std::vector<TA>& va, const std::vector<TB>& vb,
  const QuantizedModel& a, const QuantizedModel& b, const std::vector<uint8_t>& source,
  std::vector<float>& fused, std::vector<uint8_t>& rgb)
{
  const size_t n = va.size();
  fused.assign(n, 0.0f);
  rgb.assign(3 * n, 0);
  for (size_t v = 0; v < n; ++v)
  {
    const bool fromB = source[v] != 0;
    const bool valid = fromB ? b.bins[v] != kInvalidBin : a.bins[v] != kInvalidBin;
    double unit = 0.0;
    if (valid)
    {
      unit = fromB ? referenceUnit(b, static_cast<double>(vb[v]))
                   : referenceUnit(a, static_cast<double>(va[v]));
    }
    fused[v] = valid ? static_cast<float>(unit) : std::numeric_limits<float>::quiet_NaN();
    const uint8_t level = valid ? static_cast<uint8_t>(std::floor(255.0 * unit + 0.5)) : 0;
    rgb[3 * v + 0] = fromB ? 0 : level;
    rgb[3 * v + 1] = fromB ? level : 0;
    rgb[3 * v + 2] = 0;
  }
}

bool sameBits(const std::vector<float>& x, const std::vector<float>& y)
{
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) == 0;
}

/// Maps with ties, NaN, +-inf, -0, denormals and values next to the thresholds below.
std::vector<float> trickyMap(std::mt19937& rng, int n)
{
  const float specials[] = { kNaNf, std::numeric_limits<float>::infinity(),
    -std::numeric_limits<float>::infinity(), -0.0f, 0.0f,
    std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
    std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 0.1f,
    std::nextafter(0.1f, 1.0f), std::nextafter(0.1f, 0.0f), 1.0f, 1.5f, -1.0f };
  std::uniform_int_distribution<int> pick(0, 3 * static_cast<int>(std::size(specials)));
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<float> m(n);
  for (float& x : m)
  {
    const int k = pick(rng);
    x = k < static_cast<int>(std::size(specials)) ? specials[k] : std::round(u(rng) * 4) / 4;
  }
  return m;
}

/// A model with `invalid` marking the voxels left out (as the overlap mask does).
template <typename T>
QuantizedModel quantizedWithMask(const std::vector<T>& v, const std::vector<uint8_t>& overlap,
  int bins)
{
  QuantizedModel m;
  quantize(v.data(), overlap.data(), static_cast<int64_t>(v.size()), bins, m);
  return m;
}
} // namespace

TEST(FusionRules, FastDecisionsAgreeWithTheReference)
{
  std::mt19937 rng(11);
  const int n = 100003; // odd: the vector loops' tails run
  const std::vector<float> ma = trickyMap(rng, n);
  const std::vector<float> mb = trickyMap(rng, n);
  std::vector<float> va(n), vb(n);
  std::vector<uint8_t> overlap(n);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int v = 0; v < n; ++v)
  {
    va[v] = u(rng) < 0.05f ? kNaNf : u(rng);
    vb[v] = u(rng) < 0.05f ? kNaNf : u(rng);
    overlap[v] = u(rng) < 0.95f;
  }
  const QuantizedModel a = quantizedWithMask(va, overlap, 16);
  const QuantizedModel b = quantizedWithMask(vb, overlap, 16);
  // Thresholds on the float grid, between two floats, beyond the float range, infinite.
  const double thresholds[] = { 0.0, -0.0, 0.1, static_cast<double>(0.1f),
    std::nextafter(static_cast<double>(0.1f), 1.0), std::nextafter(static_cast<double>(0.1f), 0.0),
    1.5, -1.0, 1e-300, -1e-300, 1e300, -1e300, static_cast<double>(std::numeric_limits<float>::max()),
    -static_cast<double>(std::numeric_limits<float>::max()),
    std::nextafter(static_cast<double>(std::numeric_limits<float>::max()), 1e300),
    static_cast<double>(std::numeric_limits<float>::denorm_min()) / 2,
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (const FusionStrategy strategy : decidedStrategies())
  {
    for (Model reference : { Model::A, Model::B })
    {
      for (double t : thresholds)
      {
        FusionParameters p;
        p.strategy = strategy;
        p.reference = reference;
        p.threshold = t;
        const std::vector<uint8_t> expected = referenceDecide(p, ma, mb, a, b);
        for (int threads : { 1, 2, 3 })
        {
          setThreadCount(threads);
          std::vector<uint8_t> source(n, 77);
          decideSource(p, ma.data(), mb.data(), a, b, source.data());
          ASSERT_EQ(source, expected) << strategyName(p.strategy) << " T = " << t
                                      << " threads " << threads;
        }
        if (!isAsymmetric(p.strategy))
        {
          break; // the reference and threshold do not matter
        }
      }
    }
  }
  setThreadCount(0);
}

namespace
{
template <typename TA, typename TB>
void expectComposeMatches(const std::vector<TA>& va, const std::vector<TB>& vb,
  const QuantizedModel& a, const QuantizedModel& b, const std::vector<uint8_t>& source,
  const char* what)
{
  std::vector<float> expectedFused;
  std::vector<uint8_t> expectedRgb;
  referenceCompose(va, vb, a, b, source, expectedFused, expectedRgb);
  const int64_t n = static_cast<int64_t>(va.size());
  for (int threads : { 1, 2, 3 })
  {
    setThreadCount(threads);
    std::vector<float> fused(n, -7.0f);
    std::vector<uint8_t> rgb(3 * n, 99);
    composeFused(va.data(), vb.data(), a, b, source.data(), n, fused.data(), rgb.data());
    EXPECT_TRUE(sameBits(fused, expectedFused)) << what << ", threads " << threads;
    EXPECT_EQ(rgb, expectedRgb) << what << ", threads " << threads;
    // Each output alone.
    std::vector<float> fusedOnly(n, -7.0f);
    std::vector<uint8_t> rgbOnly(3 * n, 99);
    composeFused(va.data(), vb.data(), a, b, source.data(), n, fusedOnly.data(), nullptr);
    composeFused(va.data(), vb.data(), a, b, source.data(), n, nullptr, rgbOnly.data());
    EXPECT_TRUE(sameBits(fusedOnly, expectedFused)) << what << ", Fused only, threads " << threads;
    EXPECT_EQ(rgbOnly, expectedRgb) << what << ", FusedRedGreen only, threads " << threads;
  }
  setThreadCount(0);
}

template <typename T>
std::vector<T> randomValues(std::mt19937& rng, int n, double lo, double hi)
{
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<T> v(n);
  for (T& x : v)
  {
    x = static_cast<T>(std::floor(u(rng)));
  }
  return v;
}

std::vector<uint8_t> randomSource(std::mt19937& rng, int n)
{
  // Mostly 0/1; a few 2s and 255s (any nonzero Source means B).
  std::uniform_int_distribution<int> u(0, 99);
  std::vector<uint8_t> s(n);
  for (uint8_t& x : s)
  {
    const int k = u(rng);
    x = k < 48 ? 0 : k < 96 ? 1 : k < 98 ? 2 : 255;
  }
  return s;
}

std::vector<uint8_t> randomOverlap(std::mt19937& rng, int n)
{
  std::uniform_int_distribution<int> u(0, 9);
  std::vector<uint8_t> o(n);
  for (uint8_t& x : o)
  {
    x = u(rng) != 0;
  }
  return o;
}
} // namespace

TEST(FusionRules, ComposeFusedTablesAgreeWithTheReference)
{
  std::mt19937 rng(5);
  const int n = 70001;
  const std::vector<uint8_t> source = randomSource(rng, n);
  const std::vector<uint8_t> overlap = randomOverlap(rng, n);
  {
    // int16 as the thesis-size benchmark (12-bit values), with voxels outside the overlap.
    const auto va = randomValues<int16_t>(rng, n, 0, 3698);
    const auto vb = randomValues<int16_t>(rng, n, -500, 4081);
    expectComposeMatches(va, vb, quantizedWithMask(va, overlap, 256),
      quantizedWithMask(vb, overlap, 256), source, "int16 / int16");
  }
  {
    // Full 8-bit ranges, signed and unsigned char, and a ranges of one value (constant).
    const auto va = randomValues<unsigned char>(rng, n, 0, 256);
    const auto vb = randomValues<signed char>(rng, n, -128, 128);
    const std::vector<short> constant(n, 42);
    expectComposeMatches(va, vb, quantizedWithMask(va, overlap, 64),
      quantizedWithMask(vb, overlap, 64), source, "uchar / schar");
    expectComposeMatches(constant, va, quantizedWithMask(constant, overlap, 64),
      quantizedWithMask(va, overlap, 64), source, "constant short / uchar");
  }
  {
    // 32-bit values with a small range far from 0, and with a range too big for a table.
    const auto va = randomValues<int>(rng, n, 2000000000.0, 2000001000.0);
    const auto vb = randomValues<unsigned int>(rng, n, 0.0, 4294967295.0);
    expectComposeMatches(va, vb, quantizedWithMask(va, overlap, 256),
      quantizedWithMask(vb, overlap, 256), source, "int near 2e9 / uint full range");
    const auto vc = randomValues<unsigned short>(rng, n, 0, 65536);
    expectComposeMatches(vc, va, quantizedWithMask(vc, overlap, 256),
      quantizedWithMask(va, overlap, 256), source, "ushort / int");
  }
  {
    // Models computed from other values (values outside [lo, hi], clamped to 0 and 1).
    const auto va = randomValues<int16_t>(rng, n, -1000, 5000);
    const auto vb = randomValues<int16_t>(rng, n, -1000, 5000);
    const auto narrowA = randomValues<int16_t>(rng, n, 100, 200);
    const auto narrowB = randomValues<int16_t>(rng, n, 1000, 1049);
    expectComposeMatches(va, vb, quantizedWithMask(narrowA, overlap, 16),
      quantizedWithMask(narrowB, overlap, 49), source, "int16, models of other values");
    // Models far from the values' type: int32 index arithmetic up to |lo| = 2^30, beyond
    // that the 16-bit inputs take the computed path.
    const auto farA = randomValues<int>(rng, n, 1000000000.0, 1000003000.0);
    const auto fartherB = randomValues<int>(rng, n, -2100000000.0, -2099999000.0);
    expectComposeMatches(va, vb, quantizedWithMask(farA, overlap, 16),
      quantizedWithMask(narrowB, overlap, 49), source, "int16, a model near 1e9");
    expectComposeMatches(va, vb, quantizedWithMask(farA, overlap, 16),
      quantizedWithMask(fartherB, overlap, 49), source, "int16, a model near -2.1e9");
  }
  {
    // 64-bit integers and floating point take the computed path; mixed with a table type.
    const auto va = randomValues<long long>(rng, n, -3e15, 3e15);
    auto vb = randomValues<float>(rng, n, -10, 10);
    std::vector<double> vd(n);
    std::uniform_real_distribution<double> u(-1e3, 1e3);
    for (int v = 0; v < n; ++v)
    {
      vb[v] = vb[v] + 0.37f * static_cast<float>(v % 3);
      vd[v] = v % 101 == 0 ? std::numeric_limits<double>::quiet_NaN() : u(rng);
    }
    const auto vs = randomValues<short>(rng, n, -300, 300);
    expectComposeMatches(va, vb, quantizedWithMask(va, overlap, 256),
      quantizedWithMask(vb, overlap, 256), source, "long long / float");
    expectComposeMatches(vs, vd, quantizedWithMask(vs, overlap, 256),
      quantizedWithMask(vd, overlap, 256), source, "short / double");
  }
}

TEST(FusionRules, ComposeFusedSmallInputsAgreeWithTheReference)
{
  // Fewer voxels than table entries (the computed path) and counts around the chunk size,
  // where the last voxel of each chunk takes the 3-byte store.
  std::mt19937 rng(9);
  for (int n : { 1, 2, 3, 5, 17, 1000, 32768, 32769, 65537 })
  {
    const std::vector<uint8_t> source = randomSource(rng, n);
    std::vector<uint8_t> overlap = randomOverlap(rng, n);
    overlap[0] = 1;
    const auto va = randomValues<int16_t>(rng, n, -2000, 2000);
    const auto vb = randomValues<unsigned char>(rng, n, 0, 256);
    expectComposeMatches(va, vb, quantizedWithMask(va, overlap, 8),
      quantizedWithMask(vb, overlap, 8), source, ("n = " + std::to_string(n)).c_str());
  }
}
