// SPDX-License-Identifier: BSD-3-Clause
#include "FusionRules.h"

#include "ParallelFor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace infofusion
{
namespace
{

constexpr int64_t kChunk = 1 << 15;

// clang-format off
const char* const kNames[kStrategyCount] = {
  "MCE", "NMCE", "MMI", "NMMI", "MER", "NMER", "MEE", "NMEE",            // SPEC 6, symmetric
  "CEMTT", "CELTT", "MIMTT", "MILTT", "ERMTT", "ERLTT", "EEMTT", "EELTT", // asymmetric
  "MI2", "NMI2", "MI3", "NMI3", "AUTO" };                                  // SPEC 11
// clang-format on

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

/// Source per voxel, branch-free so that the loop vectorizes: `chooseB(v)` (true = B)
/// where both models are valid; elsewhere the valid model, or A where neither is (SPEC 1).
/// (validA && validB) ? chooseB : (!validA && validB) is validB && (!validA || chooseB).
template <typename ChooseB>
void decideWhereBothValid(const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t count,
  uint8_t* source,
  const ChooseB& chooseB)
{
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      // Locals, so that the byte stores cannot alias the pointers (the loop vectorizes).
      const uint16_t* __restrict ba = binsA;
      const uint16_t* __restrict bb = binsB;
      uint8_t* __restrict out = source;
      const ChooseB choose = chooseB;
      for (int64_t v = begin; v < end; ++v)
      {
        const bool validA = ba[v] != kInvalidBin;
        const bool validB = bb[v] != kInvalidBin;
        out[v] = static_cast<uint8_t>(validB & (!validA | choose(v)));
      }
    },
    kChunk);
}

/// Symmetric rules: does A win over B (both measures finite)?
enum class Comparison
{
  LessEqual,    // MCE, NMCE: A when M_A <= M_B
  GreaterEqual, // MMI, NMMI, MI2, NMI2, MI3, NMI3: A when M_A >= M_B
  Greater       // MER, NMER, MEE, NMEE: A when M_A > M_B
};

/// B where the comparison for A fails and M_B is not NaN. The rule (SPEC 6, see
/// decideSource): both finite, the comparison; M_A NaN and M_B not, B; M_B NaN, A. Every
/// comparison is false when M_A or M_B is NaN, so !(A wins) & (M_B == M_B) gives all three.
template <Comparison C>
void decideSymmetric(const float* mA,
  const float* mB,
  const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t count,
  uint8_t* source)
{
  decideWhereBothValid(binsA,
    binsB,
    count,
    source,
    [mA, mB](int64_t v) -> bool
    {
      const float a = mA[v];
      const float b = mB[v];
      const bool aWins = C == Comparison::LessEqual ? a <= b
        : C == Comparison::GreaterEqual             ? a >= b
                                                    : a > b;
      return !aWins & (b == b);
    });
}

/// The largest float <= t (t not NaN): for a float r, r > t exactly when r > floatAtOrBelow(t).
float floatAtOrBelow(double t)
{
  const float inf = std::numeric_limits<float>::infinity();
  const float top = std::numeric_limits<float>::max();
  if (t >= static_cast<double>(top))
  {
    return t > static_cast<double>(top) && std::isinf(t) ? inf : top;
  }
  if (t < -static_cast<double>(top))
  {
    return -inf;
  }
  float f = static_cast<float>(t); // in range: rounded to nearest
  if (static_cast<double>(f) > t)
  {
    f = std::nextafter(f, -inf);
  }
  return f;
}

/// Asymmetric rules: R when M_R > T (More) or M_R < T (Less), else O; O where M_R is NaN
/// (both comparisons are false for NaN). The double threshold becomes the float nearest
/// it on the right side, so the comparison is exact in float (it vectorizes 4 wide).
template <bool More>
void decideAsymmetric(const float* mR,
  double threshold,
  uint8_t reference,
  const uint16_t* binsA,
  const uint16_t* binsB,
  int64_t count,
  uint8_t* source)
{
  // r > t <=> r > (largest float <= t); r < t <=> r < (smallest float >= t).
  const float t = More ? floatAtOrBelow(threshold) : -floatAtOrBelow(-threshold);
  const bool referenceIsA = reference == 0;
  decideWhereBothValid(binsA,
    binsB,
    count,
    source,
    [mR, t, referenceIsA](int64_t v) -> bool
    {
      const float r = mR[v];
      const bool chooseR = More ? (r > t) : (r < t);
      return chooseR ^ referenceIsA;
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
    throw std::invalid_argument("InfoFusion: the strategy index must be from 0 to " +
      std::to_string(kStrategyCount - 1) + ", got " + std::to_string(index) + ".");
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
    case FusionStrategy::AUTO: // decided apart (decideAutoSource)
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
    case FusionStrategy::MI2:
    case FusionStrategy::NMI2:
      return Measure::SpecificInformation2;
    case FusionStrategy::MI3:
    case FusionStrategy::NMI3:
      return Measure::SpecificInformation3;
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
    case FusionStrategy::NMI2:
    case FusionStrategy::NMI3:
      return true;
    default:
      return false;
  }
}

bool isAsymmetric(FusionStrategy strategy)
{
  return static_cast<int>(strategy) >= static_cast<int>(FusionStrategy::CEMTT) &&
    static_cast<int>(strategy) <= static_cast<int>(FusionStrategy::EELTT);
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
  if (parameters.strategy == FusionStrategy::AUTO)
  {
    throw std::invalid_argument("AUTO is decided by decideAutoSource");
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
      case FusionStrategy::MI2:
      case FusionStrategy::NMI2:
      case FusionStrategy::MI3:
      case FusionStrategy::NMI3:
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

namespace
{

/// Where a model's values are integers of at most 32 bits, Fused and the red/green level
/// depend only on the value: one table entry per value of [lo - 1, hi + 1] (values outside
/// [lo, hi], possible only for a model computed from other values, clamp to the end entries,
/// which are exactly what UnitScale's clamp gives there: 0 below lo, 1 above hi). Each
/// entry is made by the same expressions as the per-voxel path, so the outputs are the same
/// bits. Entries of A are followed by those of B, then one for "not valid" (NaN, black).
/// The red/green word is the voxel's three bytes (little-endian) and a zero fourth byte.
constexpr int64_t kMaxTableValues = int64_t(1) << 18;

template <typename T>
constexpr bool kTabulable = std::is_integral<T>::value && sizeof(T) <= 4;

struct ValueTable
{
  std::vector<float> fused;
  std::vector<uint32_t> redGreen;
  int64_t loA = 0, loB = 0;
  int64_t lastA = 0, lastB = 0; // hi - lo + 2: the index of the entry for hi + 1
  int64_t offsetB = 0;          // B's first entry
  int64_t invalid = 0;          // the "not valid" entry
};

/// The level of a unit value (in [0, 1]): round-half-up(255 unit).
inline uint8_t levelOf(double unit)
{
  return static_cast<uint8_t>(std::floor(255.0 * unit + 0.5));
}

/// True when both models have integer ranges small enough for a table of at most
/// kMaxTableValues entries and no more than the voxels (else building it costs more), with
/// |lo| and |hi| at most `magnitude` (2^30 where the indices are computed in int32).
bool tableFits(const QuantizedModel& a, const QuantizedModel& b, int64_t count, double magnitude)
{
  auto span = [magnitude](const QuantizedModel& m) -> int64_t
  {
    const double limit = static_cast<double>(kMaxTableValues);
    if (!(m.hi >= m.lo) || std::floor(m.lo) != m.lo || std::floor(m.hi) != m.hi ||
      std::fabs(m.lo) > magnitude || std::fabs(m.hi) > magnitude || m.hi - m.lo > limit)
    {
      return -1;
    }
    return static_cast<int64_t>(m.hi - m.lo) + 3;
  };
  const int64_t sa = span(a);
  const int64_t sb = span(b);
  return sa > 0 && sb > 0 && sa + sb <= kMaxTableValues && sa + sb <= count;
}

void fillTable(const QuantizedModel& m,
  bool isB,
  int64_t first,
  ValueTable& t,
  int64_t& lo,
  int64_t& last)
{
  const UnitScale scale(m);
  lo = static_cast<int64_t>(m.lo);
  last = static_cast<int64_t>(m.hi) - lo + 2;
  for (int64_t k = 0; k <= last; ++k)
  {
    const double unit = scale(static_cast<double>(lo - 1 + k));
    const uint32_t level = levelOf(unit);
    t.fused[first + k] = static_cast<float>(unit);
    t.redGreen[first + k] = isB ? level << 8 : level;
  }
}

ValueTable makeTable(const QuantizedModel& a, const QuantizedModel& b)
{
  ValueTable t;
  const int64_t entries =
    static_cast<int64_t>(a.hi - a.lo) + 3 + static_cast<int64_t>(b.hi - b.lo) + 3 + 1;
  t.fused.resize(entries);
  t.redGreen.resize(entries);
  fillTable(a, false, 0, t, t.loA, t.lastA);
  t.offsetB = t.lastA + 1;
  fillTable(b, true, t.offsetB, t, t.loB, t.lastB);
  t.invalid = t.offsetB + t.lastB + 1;
  t.fused[t.invalid] = std::numeric_limits<float>::quiet_NaN();
  t.redGreen[t.invalid] = 0;
  return t;
}

/// Writes the voxel's three red/green bytes. Inside a chunk a 4-byte store is used and
/// its fourth (zero) byte lands on the next voxel's red, which that voxel then writes; the
/// chunk's last voxel gets exactly three bytes, so no thread writes into another's range.
inline void storeRedGreen(uint8_t* rgb, uint32_t word, bool last)
{
  if (!last)
  {
    std::memcpy(rgb, &word, 4);
  }
  else
  {
    const uint8_t bytes[3] = {
      static_cast<uint8_t>(word), static_cast<uint8_t>(word >> 8), static_cast<uint8_t>(word >> 16)
    };
    std::memcpy(rgb, bytes, 3);
  }
}

/// What one chunk of composeTabulated saw: the table entries it used, and the Source
/// values (0/1) as an AND and an OR.
struct TableUse
{
  std::vector<uint8_t> entries;
  uint8_t sourceAnd = 1, sourceOr = 0;
};

/// Marks a block's table entries and folds its Source values in (L1-hot: the block was
/// just read).
inline void markUse(const int32_t* index, const uint8_t* source, int64_t n, TableUse& use)
{
  uint8_t* __restrict entries = use.entries.data();
  uint8_t all = use.sourceAnd, any = use.sourceOr;
  for (int64_t k = 0; k < n; ++k)
  {
    entries[index[k]] = 1;
  }
  for (int64_t k = 0; k < n; ++k)
  {
    all &= source[k];
    any |= source[k];
  }
  use.sourceAnd = all;
  use.sourceOr = any;
}

/// The outputs' ranges from the entries the chunks used: each entry is one (Fused,
/// FusedRedGreen) pair of values. Not found when no voxel has a Fused value.
ComposedRanges rangesFromUse(const ValueTable& t, const std::vector<TableUse>& uses)
{
  ComposedRanges r;
  uint8_t all = 1, any = 0;
  for (const TableUse& use : uses)
  {
    all &= use.sourceAnd;
    any |= use.sourceOr;
  }
  r.source[0] = all;
  r.source[1] = any;
  const double inf = std::numeric_limits<double>::infinity();
  double fused[2] = { inf, -inf }, norm[2] = { inf, -inf };
  double rgb[3][2] = { { inf, -inf }, { inf, -inf }, { inf, -inf } };
  for (size_t e = 0; e < t.fused.size(); ++e)
  {
    bool used = false;
    for (const TableUse& use : uses)
    {
      used = used || use.entries[e] != 0;
    }
    if (!used)
    {
      continue;
    }
    if (!std::isnan(t.fused[e]))
    {
      fused[0] = std::min(fused[0], static_cast<double>(t.fused[e]));
      fused[1] = std::max(fused[1], static_cast<double>(t.fused[e]));
    }
    double squares = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      const double level = static_cast<double>((t.redGreen[e] >> (8 * c)) & 0xffu);
      rgb[c][0] = std::min(rgb[c][0], level);
      rgb[c][1] = std::max(rgb[c][1], level);
      squares += level * level;
    }
    norm[0] = std::min(norm[0], std::sqrt(squares));
    norm[1] = std::max(norm[1], std::sqrt(squares));
  }
  r.found = fused[0] <= fused[1];
  std::copy(fused, fused + 2, r.fused);
  std::copy(norm, norm + 2, r.redGreenNorm);
  for (int c = 0; c < 3; ++c)
  {
    std::copy(rgb[c], rgb[c] + 2, r.redGreen[c]);
  }
  return r;
}

/// Both outputs from the table, a block of voxels at a time: first the table index of
/// each voxel (a branch-free loop that vectorizes for 8- and 16-bit values, in int32),
/// then one load of each output per voxel.

template <bool kMasked, typename TA, typename TB>
void composeTabulated(const TA* valuesA,
  const TB* valuesB,
  const uint16_t* binsA,
  const uint16_t* binsB,
  const uint8_t* source,
  const uint8_t* foreground,
  int64_t count,
  const ValueTable& t,
  float* fused,
  uint8_t* redGreen,
  std::vector<TableUse>* uses)
{
  // int32 index arithmetic is exact when both types have at most 16 bits and |lo| <= 2^30.
  using Wide =
    typename std::conditional<sizeof(TA) <= 2 && sizeof(TB) <= 2, int32_t, int64_t>::type;
  constexpr int64_t kBlock = 512;
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int chunk)
    {
      TableUse* use = uses ? &(*uses)[chunk] : nullptr;
      // Locals: the stores cannot alias them, so nothing is reloaded per voxel.
      const TA* __restrict xa = valuesA;
      const TB* __restrict xb = valuesB;
      const uint16_t* __restrict ba = binsA;
      const uint16_t* __restrict bb = binsB;
      const uint8_t* __restrict s = source;
      const uint8_t* __restrict inForeground = foreground;
      const float* __restrict tableFused = t.fused.data();
      const uint32_t* __restrict tableRedGreen = t.redGreen.data();
      float* __restrict outFused = fused;
      uint8_t* __restrict outRedGreen = redGreen;
      const Wide biasA = static_cast<Wide>(1 - t.loA), biasB = static_cast<Wide>(1 - t.loB);
      const Wide lastA = static_cast<Wide>(t.lastA), lastB = static_cast<Wide>(t.lastB);
      const Wide offsetB = static_cast<Wide>(t.offsetB), invalid = static_cast<Wide>(t.invalid);
      alignas(16) int32_t index[kBlock];
      for (int64_t first = begin; first < end; first += kBlock)
      {
        const int64_t n = std::min(kBlock, end - first);
        for (int64_t k = 0; k < n; ++k)
        {
          const int64_t v = first + k;
          const bool fromB = s[v] != 0;
          // Both loaded: no control flow. A background voxel shows A (integers are
          // always finite), normalized and clamped like the foreground.
          const bool validA =
            kMasked ? (ba[v] != kInvalidBin) | (inForeground[v] == 0) : ba[v] != kInvalidBin;
          const bool validB = bb[v] != kInvalidBin;
          const bool valid = (fromB & validB) | (!fromB & validA);
          Wide ia = static_cast<Wide>(xa[v]) + biasA;
          ia = ia < 0 ? 0 : ia;
          ia = ia > lastA ? lastA : ia;
          Wide ib = static_cast<Wide>(xb[v]) + biasB;
          ib = ib < 0 ? 0 : ib;
          ib = (ib > lastB ? lastB : ib) + offsetB;
          const Wide j = valid ? (fromB ? ib : ia) : invalid;
          index[k] = static_cast<int32_t>(j);
        }
        if (use)
        {
          markUse(index, s + first, n, *use);
        }
        const bool lastBlock = first + n == end;
        const int64_t stores = lastBlock ? n - 1 : n;
        for (int64_t k = 0; k < stores; ++k)
        {
          const int32_t j = index[k];
          outFused[first + k] = tableFused[j];
          std::memcpy(outRedGreen + 3 * (first + k), &tableRedGreen[j], 4);
        }
        if (lastBlock)
        {
          const int32_t j = index[n - 1];
          outFused[end - 1] = tableFused[j];
          storeRedGreen(outRedGreen + 3 * (end - 1), tableRedGreen[j], true);
        }
      }
    },
    kChunk);
}

/// Any value types, either output: the chosen model's scale applied to its value, both
/// selected without a branch.
template <typename TA, typename TB>
void composeComputed(const TA* valuesA,
  const TB* valuesB,
  const uint16_t* binsA,
  const uint16_t* binsB,
  const uint8_t* source,
  const uint8_t* foreground,
  int64_t count,
  const UnitScale& scaleA,
  const UnitScale& scaleB,
  float* fused,
  uint8_t* redGreen)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      const TA* __restrict xa = valuesA;
      const TB* __restrict xb = valuesB;
      const uint16_t* __restrict ba = binsA;
      const uint16_t* __restrict bb = binsB;
      const uint8_t* __restrict s = source;
      const uint8_t* __restrict inForeground = foreground;
      float* __restrict outFused = fused;
      uint8_t* __restrict outRedGreen = redGreen;
      const UnitScale sa = scaleA, sb = scaleB;
      for (int64_t v = begin; v < end; ++v)
      {
        const bool fromB = s[v] != 0;
        const bool validA = ba[v] != kInvalidBin ||
          (inForeground && !inForeground[v] && std::isfinite(static_cast<double>(xa[v])));
        const bool valid = fromB ? bb[v] != kInvalidBin : validA;
        const double x = fromB ? static_cast<double>(xb[v]) : static_cast<double>(xa[v]);
        const UnitScale& scale = fromB ? sb : sa;
        const double unit = valid ? scale(x) : 0.0;
        if (outFused)
        {
          outFused[v] = valid ? static_cast<float>(unit) : nan;
        }
        if (outRedGreen)
        {
          const uint32_t level = valid ? levelOf(unit) : 0;
          storeRedGreen(outRedGreen + 3 * v, fromB ? level << 8 : level, v + 1 == end);
        }
      }
    },
    kChunk);
}

} // namespace

template <typename TA, typename TB>
void composeFused(const TA* valuesA,
  const TB* valuesB,
  const QuantizedModel& a,
  const QuantizedModel& b,
  const uint8_t* source,
  int64_t count,
  float* fused,
  uint8_t* redGreen,
  const uint8_t* foreground,
  ComposedRanges* ranges)
{
  if (ranges)
  {
    *ranges = ComposedRanges();
  }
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
  if constexpr (kTabulable<TA> && kTabulable<TB>)
  {
    // The filter's case: integer inputs, both outputs.
    constexpr bool narrow = sizeof(TA) <= 2 && sizeof(TB) <= 2;
    if (fused && redGreen && tableFits(a, b, count, narrow ? 1073741824.0 : 4294967296.0))
    {
      const ValueTable table = makeTable(a, b);
      std::vector<TableUse> uses;
      if (ranges)
      {
        uses.resize(static_cast<size_t>(parallelChunkCount(count, kChunk)));
        for (TableUse& use : uses)
        {
          use.entries.assign(table.fused.size(), 0);
        }
      }
      if (foreground)
      {
        composeTabulated<true>(valuesA,
          valuesB,
          a.bins.data(),
          b.bins.data(),
          source,
          foreground,
          count,
          table,
          fused,
          redGreen,
          ranges ? &uses : nullptr);
      }
      else
      {
        composeTabulated<false>(valuesA,
          valuesB,
          a.bins.data(),
          b.bins.data(),
          source,
          nullptr,
          count,
          table,
          fused,
          redGreen,
          ranges ? &uses : nullptr);
      }
      if (ranges)
      {
        *ranges = rangesFromUse(table, uses);
      }
      return;
    }
  }
  composeComputed(valuesA,
    valuesB,
    a.bins.data(),
    b.bins.data(),
    source,
    foreground,
    count,
    UnitScale(a),
    UnitScale(b),
    fused,
    redGreen);
}

#define INFOFUSION_COMPOSE_B(TA, TB)                                                               \
  template void composeFused<TA, TB>(const TA*,                                                    \
    const TB*,                                                                                     \
    const QuantizedModel&,                                                                         \
    const QuantizedModel&,                                                                         \
    const uint8_t*,                                                                                \
    int64_t,                                                                                       \
    float*,                                                                                        \
    uint8_t*,                                                                                      \
    const uint8_t*,                                                                                \
    ComposedRanges*);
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
