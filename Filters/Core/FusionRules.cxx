// SPDX-License-Identifier: BSD-3-Clause
#include "FusionRules.h"

#include "ParallelFor.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace infofusion
{
namespace
{

constexpr int64_t kChunk = 1 << 15;

const char* const kNames[kStrategyCount] = { "MCE",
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

std::string knownNames()
{
  std::string s;
  for (int i = 0; i < kStrategyCount; ++i)
  {
    s += (i ? ", " : "");
    s += kNames[i];
  }
  return s;
}

/// Source per voxel: `choose(v)` (0 = A, 1 = B) where both models are valid; elsewhere
/// the valid model, or A where neither is (SPEC 1).
template <typename Choose>
void decideWhereBothValid(
  const uint16_t* binsA, const uint16_t* binsB, int64_t count, uint8_t* source, Choose&& choose)
{
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const bool validA = binsA[v] != kInvalidBin;
        const bool validB = binsB[v] != kInvalidBin;
        source[v] = (validA && validB) ? choose(v) : (validA || !validB ? 0 : 1);
      }
    },
    kChunk);
}

/// Symmetric rules: does A win over B (both measures finite)?
enum class Comparison
{
  LessEqual,    // MCE, NMCE: A when M_A <= M_B
  GreaterEqual, // MMI, NMMI: A when M_A >= M_B
  Greater       // MER, NMER, MEE, NMEE: A when M_A > M_B
};

template <Comparison C>
void decideSymmetric(const float* mA,
  const float* mB,
  const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t count,
  uint8_t* source)
{
  decideWhereBothValid(binsA, binsB, count, source,
    [&](int64_t v) -> uint8_t
    {
      const float a = mA[v];
      const float b = mB[v];
      if (std::isnan(a) || std::isnan(b))
      {
        return std::isnan(a) && !std::isnan(b) ? 1 : 0;
      }
      const bool chooseA = C == Comparison::LessEqual ? a <= b
        : C == Comparison::GreaterEqual              ? a >= b
                                                     : a > b;
      return chooseA ? 0 : 1;
    });
}

/// Asymmetric rules: R when M_R > T (More) or M_R < T (Less), else O.
template <bool More>
void decideAsymmetric(const float* mR,
  double threshold,
  uint8_t reference,
  const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t count,
  uint8_t* source)
{
  const uint8_t other = reference ? 0 : 1;
  decideWhereBothValid(binsA, binsB, count, source,
    [&](int64_t v) -> uint8_t
    {
      const float r = mR[v];
      if (std::isnan(r))
      {
        return other;
      }
      const bool chooseR = More ? (r > threshold) : (r < threshold);
      return chooseR ? reference : other;
    });
}

/// (v - lo) / (hi - lo) in double, safe when hi - lo overflows; 0 for a constant model.
struct UnitScale
{
  double lo = 0.0;
  double factor = 1.0;
  double inverse = 0.0;

  explicit UnitScale(const QuantizedModel& m)
  {
    if (m.hi > m.lo)
    {
      const bool halved = !std::isfinite(m.hi - m.lo);
      factor = halved ? 0.5 : 1.0;
      lo = m.lo * factor;
      inverse = 1.0 / (m.hi * factor - m.lo * factor);
    }
  }

  double operator()(double v) const
  {
    const double t = (v * factor - lo) * inverse;
    // NaN (0 * inf, when hi - lo is a denormal whose inverse overflows) is v = lo: 0. It
    // must not reach the uint8 cast of FusedRedGreen (undefined; found by FuzzCore).
    return t > 0.0 ? (t > 1.0 ? 1.0 : t) : 0.0;
  }
};

} // namespace

FusionStrategy parseStrategy(const std::string& name)
{
  for (int i = 0; i < kStrategyCount; ++i)
  {
    if (name == kNames[i])
    {
      return static_cast<FusionStrategy>(i);
    }
  }
  throw std::invalid_argument(
    "InfoFusion: unknown fusion strategy '" + name + "'; expected one of " + knownNames() + ".");
}

const char* strategyName(FusionStrategy strategy)
{
  const int i = static_cast<int>(strategy);
  if (i < 0 || i >= kStrategyCount)
  {
    throw std::invalid_argument("InfoFusion: invalid fusion strategy value.");
  }
  return kNames[i];
}

FusionStrategy strategyFromIndex(int index)
{
  if (index < 0 || index >= kStrategyCount)
  {
    throw std::invalid_argument(
      "InfoFusion: the strategy index must be from 0 to 15, got " + std::to_string(index) + ".");
  }
  return static_cast<FusionStrategy>(index);
}

Measure measureOf(FusionStrategy strategy)
{
  switch (strategy)
  {
    case FusionStrategy::MCE:
    case FusionStrategy::NMCE:
    case FusionStrategy::CEMTT:
    case FusionStrategy::CELTT:
      return Measure::ConditionalEntropy;
    case FusionStrategy::MMI:
    case FusionStrategy::NMMI:
    case FusionStrategy::MIMTT:
    case FusionStrategy::MILTT:
      return Measure::MutualInformation;
    case FusionStrategy::MER:
    case FusionStrategy::NMER:
    case FusionStrategy::ERMTT:
    case FusionStrategy::ERLTT:
      return Measure::EntropyRate;
    case FusionStrategy::MEE:
    case FusionStrategy::NMEE:
    case FusionStrategy::EEMTT:
    case FusionStrategy::EELTT:
      return Measure::ErasureEntropy;
  }
  throw std::invalid_argument("InfoFusion: invalid fusion strategy value.");
}

bool isNormalized(FusionStrategy strategy)
{
  switch (strategy)
  {
    case FusionStrategy::NMCE:
    case FusionStrategy::NMMI:
    case FusionStrategy::NMER:
    case FusionStrategy::NMEE:
      return true;
    default:
      return false;
  }
}

bool isAsymmetric(FusionStrategy strategy)
{
  return static_cast<int>(strategy) >= static_cast<int>(FusionStrategy::CEMTT) &&
    static_cast<int>(strategy) < kStrategyCount;
}

void decideSource(const FusionParameters& parameters,
  const float* measureA,
  const float* measureB,
  const QuantizedModel& a,
  const QuantizedModel& b,
  uint8_t* source)
{
  if (a.bins.size() != b.bins.size())
  {
    throw std::invalid_argument("InfoFusion: the fusion needs two models with the same number "
                                "of voxels (" +
      std::to_string(a.bins.size()) + " and " + std::to_string(b.bins.size()) + ").");
  }
  const int64_t count = static_cast<int64_t>(a.bins.size());
  if (count == 0)
  {
    return;
  }
  if (!source)
  {
    throw std::invalid_argument("InfoFusion: decideSource needs a Source array.");
  }
  const FusionStrategy s = parameters.strategy;
  (void)strategyName(s); // validates the value
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsB = b.bins.data();
  if (!isAsymmetric(s))
  {
    if (!measureA || !measureB)
    {
      throw std::invalid_argument(
        std::string("InfoFusion: strategy ") + strategyName(s) + " needs the maps of both models.");
    }
    switch (s)
    {
      case FusionStrategy::MCE:
      case FusionStrategy::NMCE:
        decideSymmetric<Comparison::LessEqual>(measureA, measureB, binsA, binsB, count, source);
        break;
      case FusionStrategy::MMI:
      case FusionStrategy::NMMI:
        decideSymmetric<Comparison::GreaterEqual>(measureA, measureB, binsA, binsB, count, source);
        break;
      default:
        decideSymmetric<Comparison::Greater>(measureA, measureB, binsA, binsB, count, source);
        break;
    }
    return;
  }
  if (parameters.reference != Model::A && parameters.reference != Model::B)
  {
    throw std::invalid_argument("InfoFusion: the reference model must be A or B.");
  }
  const bool referenceIsA = parameters.reference == Model::A;
  const float* mR = referenceIsA ? measureA : measureB;
  if (!mR)
  {
    throw std::invalid_argument(std::string("InfoFusion: strategy ") + strategyName(s) +
      " needs the map of the reference model.");
  }
  if (std::isnan(parameters.threshold))
  {
    throw std::invalid_argument("InfoFusion: the threshold is NaN.");
  }
  const uint8_t reference = referenceIsA ? 0 : 1;
  const bool more = s == FusionStrategy::CEMTT || s == FusionStrategy::MIMTT ||
    s == FusionStrategy::ERMTT || s == FusionStrategy::EEMTT;
  if (more)
  {
    decideAsymmetric<true>(mR, parameters.threshold, reference, binsA, binsB, count, source);
  }
  else
  {
    decideAsymmetric<false>(mR, parameters.threshold, reference, binsA, binsB, count, source);
  }
}

template <typename TA, typename TB>
void composeFused(const TA* valuesA,
  const TB* valuesB,
  const QuantizedModel& a,
  const QuantizedModel& b,
  const uint8_t* source,
  int64_t count,
  float* fused,
  uint8_t* redGreen)
{
  if (count < 0 || static_cast<size_t>(count) != a.bins.size() ||
    static_cast<size_t>(count) != b.bins.size())
  {
    throw std::invalid_argument("InfoFusion: composeFused's count (" + std::to_string(count) +
      ") must match both models (" + std::to_string(a.bins.size()) + " and " +
      std::to_string(b.bins.size()) + " voxels).");
  }
  if (count == 0 || (!fused && !redGreen))
  {
    return;
  }
  if (!valuesA || !valuesB || !source)
  {
    throw std::invalid_argument("InfoFusion: composeFused needs both value arrays and Source.");
  }
  const UnitScale scaleA(a);
  const UnitScale scaleB(b);
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsB = b.bins.data();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const bool fromB = source[v] != 0;
        const bool valid = fromB ? binsB[v] != kInvalidBin : binsA[v] != kInvalidBin;
        double unit = 0.0;
        if (valid)
        {
          unit = fromB ? scaleB(static_cast<double>(valuesB[v]))
                       : scaleA(static_cast<double>(valuesA[v]));
        }
        if (fused)
        {
          fused[v] = valid ? static_cast<float>(unit) : nan;
        }
        if (redGreen)
        {
          const uint8_t level = valid ? static_cast<uint8_t>(std::floor(255.0 * unit + 0.5)) : 0;
          uint8_t* rgb = redGreen + 3 * v;
          rgb[0] = fromB ? 0 : level;
          rgb[1] = fromB ? level : 0;
          rgb[2] = 0;
        }
      }
    },
    kChunk);
}

#define INFOFUSION_COMPOSE_B(TA, TB)                                                               \
  template void composeFused<TA, TB>(const TA*,                                                    \
    const TB*,                                                                                     \
    const QuantizedModel&,                                                                         \
    const QuantizedModel&,                                                                         \
    const uint8_t*,                                                                                \
    int64_t,                                                                                       \
    float*,                                                                                        \
    uint8_t*);
#define INFOFUSION_COMPOSE_A(TA)                                                                   \
  INFOFUSION_COMPOSE_B(TA, char)                                                                   \
  INFOFUSION_COMPOSE_B(TA, signed char)                                                            \
  INFOFUSION_COMPOSE_B(TA, unsigned char)                                                          \
  INFOFUSION_COMPOSE_B(TA, short)                                                                  \
  INFOFUSION_COMPOSE_B(TA, unsigned short)                                                         \
  INFOFUSION_COMPOSE_B(TA, int)                                                                    \
  INFOFUSION_COMPOSE_B(TA, unsigned int)                                                           \
  INFOFUSION_COMPOSE_B(TA, long)                                                                   \
  INFOFUSION_COMPOSE_B(TA, unsigned long)                                                          \
  INFOFUSION_COMPOSE_B(TA, long long)                                                              \
  INFOFUSION_COMPOSE_B(TA, unsigned long long)                                                     \
  INFOFUSION_COMPOSE_B(TA, float)                                                                  \
  INFOFUSION_COMPOSE_B(TA, double)
INFOFUSION_COMPOSE_A(char)
INFOFUSION_COMPOSE_A(signed char)
INFOFUSION_COMPOSE_A(unsigned char)
INFOFUSION_COMPOSE_A(short)
INFOFUSION_COMPOSE_A(unsigned short)
INFOFUSION_COMPOSE_A(int)
INFOFUSION_COMPOSE_A(unsigned int)
INFOFUSION_COMPOSE_A(long)
INFOFUSION_COMPOSE_A(unsigned long)
INFOFUSION_COMPOSE_A(long long)
INFOFUSION_COMPOSE_A(unsigned long long)
INFOFUSION_COMPOSE_A(float)
INFOFUSION_COMPOSE_A(double)
#undef INFOFUSION_COMPOSE_A
#undef INFOFUSION_COMPOSE_B

} // namespace infofusion
