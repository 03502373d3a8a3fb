// SPDX-License-Identifier: BSD-3-Clause
#include "Quantization.h"

#include "FiniteValues.h"
#include "ParallelFor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#define INFOFUSION_QUANTIZE_SSE2 1
#endif

namespace infofusion
{
namespace
{

constexpr int64_t kRangeChunk = 1 << 16;
constexpr int64_t kBinChunk = 1 << 15;

/// The unsigned type of an integer T, for differences that wrap instead of overflowing
/// (char counts as signed char).
template <typename T>
using UnsignedOf = typename std::make_unsigned<
  typename std::conditional<std::is_same<T, char>::value, signed char, T>::type>::type;

/// The min and max of one chunk; `any` when some value counted.
template <typename T>
struct ChunkRange
{
  T lo = std::numeric_limits<T>::max();
  T hi = std::numeric_limits<T>::lowest();
  bool any = false;
};

/// Integers without a mask: plain min/max, which the compiler vectorizes.
template <typename T>
ChunkRange<T> integerRange(const T* values, int64_t begin, int64_t end)
{
  ChunkRange<T> r;
  for (int64_t i = begin; i < end; ++i)
  {
    const T v = values[i];
    r.lo = v < r.lo ? v : r.lo;
    r.hi = v > r.hi ? v : r.hi;
  }
  r.any = end > begin;
  return r;
}

/// Floating point without a mask: finiteLaneRange, branch-free in independent lanes.
template <typename T>
ChunkRange<T> finiteRange(const T* values, int64_t begin, int64_t end)
{
  const FiniteLaneRange<T> lanes = finiteLaneRange<false>(values, begin, end);
  ChunkRange<T> r;
  r.any = lanes.minimum <= lanes.maximum; // some finite value was seen
  r.lo = lanes.minimum;
  r.hi = lanes.maximum;
  return r;
}

/// Integers with a mask: a voxel outside the overlap takes the neutral value of each
/// reduction, selected with a bit mask (GCC does not vectorize the ?: form).
template <typename T>
ChunkRange<T> maskedIntegerRange(const T* values,
  const uint8_t* overlap,
  int64_t begin,
  int64_t end)
{
  const T top = std::numeric_limits<T>::max();
  const T bottom = std::numeric_limits<T>::lowest();
  ChunkRange<T> r;
  uint8_t seen = 0;
  for (int64_t i = begin; i < end; ++i)
  {
    const T v = values[i];
    const T inside = static_cast<T>(-static_cast<T>(overlap[i] != 0)); // all ones or 0
    const T forMin = static_cast<T>((v & inside) | (top & ~inside));
    const T forMax = static_cast<T>((v & inside) | (bottom & ~inside));
    r.lo = forMin < r.lo ? forMin : r.lo;
    r.hi = forMax > r.hi ? forMax : r.hi;
    seen |= overlap[i];
  }
  r.any = seen != 0;
  return r;
}

/// Floating point with a mask: the finite values inside the overlap.
template <typename T>
ChunkRange<T> maskedFiniteRange(const T* values, const uint8_t* overlap, int64_t begin, int64_t end)
{
  ChunkRange<T> r;
  for (int64_t i = begin; i < end; ++i)
  {
    const T v = values[i];
    if (!overlap[i] || !isFiniteValue(v))
    {
      continue;
    }
    r.lo = v < r.lo ? v : r.lo;
    r.hi = v > r.hi ? v : r.hi;
    r.any = true;
  }
  return r;
}

template <typename T>
ChunkRange<T> chunkRange(const T* values, const uint8_t* overlap, int64_t begin, int64_t end)
{
  if constexpr (std::is_floating_point<T>::value)
  {
    return overlap ? maskedFiniteRange(values, overlap, begin, end)
                   : finiteRange(values, begin, end);
  }
  else
  {
    return overlap ? maskedIntegerRange(values, overlap, begin, end)
                   : integerRange(values, begin, end);
  }
}

/// Min and max in the value's own type, over the finite, overlapping values.
template <typename T>
bool nativeRange(const T* values, const uint8_t* overlap, int64_t count, T& lo, T& hi)
{
  const int chunks = parallelChunkCount(count, kRangeChunk);
  std::vector<ChunkRange<T>> ranges(chunks);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c) { ranges[c] = chunkRange(values, overlap, begin, end); },
    kRangeChunk);
  bool any = false;
  for (const ChunkRange<T>& r : ranges)
  {
    if (!r.any)
    {
      continue;
    }
    if (!any)
    {
      lo = r.lo;
      hi = r.hi;
      any = true;
    }
    else
    {
      lo = std::min(lo, r.lo);
      hi = std::max(hi, r.hi);
    }
  }
  return any;
}

/// The SPEC formula bin(v) = min(N-1, floor((v - lo) / (hi - lo) * N)), evaluated in
/// double exactly as written. When hi - lo overflows to inf, both differences are
/// taken on halved values, which is exact for such magnitudes and keeps the quotient.
struct BinFormula
{
  double lo = 0.0;
  double hi = 0.0;
  int bins = 2;
  bool halved = false;

  BinFormula(double l, double h, int n)
    : lo(l)
    , hi(h)
    , bins(n)
    , halved(!std::isfinite(h - l))
  {
  }

  int operator()(double v) const
  {
    const double t =
      halved ? (v * 0.5 - lo * 0.5) / (hi * 0.5 - lo * 0.5) * bins : (v - lo) / (hi - lo) * bins;
    if (!(t > 0.0))
    {
      return 0;
    }
    const double f = std::floor(t);
    return f >= bins - 1 ? bins - 1 : static_cast<int>(f);
  }
};

/// Order-preserving map of doubles (not NaN) onto unsigned integers.
inline uint64_t orderedKey(double d)
{
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return (u >> 63) ? ~u : (u | (uint64_t(1) << 63));
}

inline double fromOrderedKey(uint64_t k)
{
  const uint64_t u = (k >> 63) ? (k & ~(uint64_t(1) << 63)) : ~k;
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

/// A bracket of ordered keys around thresholds[k]: f(bad) < k <= f(good).
struct KeyBracket
{
  uint64_t bad;
  uint64_t good;
};

/// From `guess` with f(guess) >= k, gallops down towards keyLo in doubling steps until
/// f drops below k (or keyLo is reached).
KeyBracket gallopDown(const BinFormula& formula, int k, uint64_t guess, uint64_t keyLo)
{
  KeyBracket b{ guess, guess };
  uint64_t step = 1;
  for (;;)
  {
    const uint64_t candidate = (b.good - keyLo > step) ? b.good - step : keyLo;
    if (candidate == keyLo || formula(fromOrderedKey(candidate)) < k)
    {
      b.bad = candidate;
      break;
    }
    b.good = candidate;
    step *= 2;
  }
  if (b.bad == keyLo && formula(fromOrderedKey(b.bad)) >= k)
  {
    b.good = b.bad; // cannot happen for k >= 1 (f(lo) = 0), kept for safety
  }
  return b;
}

/// From `guess` with f(guess) < k, gallops up towards keyHi in doubling steps until f
/// reaches k (or keyHi is reached).
KeyBracket gallopUp(const BinFormula& formula, int k, uint64_t guess, uint64_t keyHi)
{
  KeyBracket b{ guess, guess };
  uint64_t step = 1;
  for (;;)
  {
    const uint64_t candidate = (keyHi - b.bad > step) ? b.bad + step : keyHi;
    if (candidate == keyHi || formula(fromOrderedKey(candidate)) >= k)
    {
      b.good = candidate;
      break;
    }
    b.bad = candidate;
    step *= 2;
  }
  return b;
}

/// Halves the bracket down to adjacent keys; returns the smallest key with f >= k.
uint64_t bisectBracket(const BinFormula& formula, int k, KeyBracket b)
{
  while (b.good - b.bad > 1)
  {
    const uint64_t mid = b.bad + (b.good - b.bad) / 2;
    if (formula(fromOrderedKey(mid)) >= k)
    {
      b.good = mid;
    }
    else
    {
      b.bad = mid;
    }
  }
  return b.good;
}

/// thresholds[k] = the smallest double x in [lo, hi] with formula(x) >= k, for
/// k = 1..N-1; thresholds[0] = -inf and thresholds[N] = +inf. The formula is monotone
/// in x, so formula(x) = max{k : thresholds[k] <= x}: a cheap estimate corrected
/// against these reproduces the formula bit for bit.
std::vector<double> binThresholds(const BinFormula& formula)
{
  const int n = formula.bins;
  std::vector<double> thr(static_cast<size_t>(n) + 1);
  thr[0] = -std::numeric_limits<double>::infinity();
  thr[n] = std::numeric_limits<double>::infinity();
  const uint64_t keyLo = orderedKey(formula.lo);
  const uint64_t keyHi = orderedKey(formula.hi);
  uint64_t previous = keyLo;
  for (int k = 1; k < n; ++k)
  {
    // Estimate, then gallop to a bracket [bad, good] with f(bad) < k <= f(good).
    const double estimate = formula.halved
      ? 2.0 * (formula.lo * 0.5 + (formula.hi * 0.5 - formula.lo * 0.5) * (double(k) / n))
      : formula.lo + (formula.hi - formula.lo) * (double(k) / n);
    uint64_t guess = orderedKey(std::min(std::max(estimate, formula.lo), formula.hi));
    guess = std::max(guess, previous);
    KeyBracket bracket = formula(fromOrderedKey(guess)) >= k ? gallopDown(formula, k, guess, keyLo)
                                                             : gallopUp(formula, k, guess, keyHi);
    if (formula(fromOrderedKey(bracket.good)) < k)
    {
      bracket.good = keyHi; // f(hi) = N-1 >= k always
    }
    const uint64_t good = bracket.good == keyLo ? keyLo : bisectBracket(formula, k, bracket);
    thr[k] = fromOrderedKey(good);
    previous = good;
  }
  return thr;
}

/// Per-chunk valid counts, summed in chunk order (integers: any split gives the same).
struct ValidCounts
{
  std::vector<int64_t> partial;
  explicit ValidCounts(int64_t count)
    : partial(parallelChunkCount(count, kBinChunk), 0)
  {
  }
  int64_t total() const
  {
    int64_t t = 0;
    for (int64_t n : partial)
    {
      t += n;
    }
    return t;
  }
};

/// Runs binVoxel(i), which bins voxel i and returns whether it is valid, over [0, count)
/// in parallel chunks; returns the valid voxels.
template <typename BinVoxel>
int64_t countingBinPass(int64_t count, BinVoxel&& binVoxel)
{
  ValidCounts valid(count);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c)
    {
      int64_t n = 0;
      for (int64_t i = begin; i < end; ++i)
      {
        n += binVoxel(i);
      }
      valid.partial[c] = n;
    },
    kBinChunk);
  return valid.total();
}

template <typename T>
int64_t binPassLookup(const T* values,
  const uint8_t* overlap,
  int64_t count,
  T lo,
  const std::vector<uint16_t>& lut,
  uint16_t* out)
{
  using U = UnsignedOf<T>;
  const uint16_t* table = lut.data();
  if (!overlap)
  {
    parallelFor(
      0,
      count,
      [&](int64_t begin, int64_t end, int)
      {
        for (int64_t i = begin; i < end; ++i)
        {
          out[i] = table[static_cast<U>(static_cast<U>(values[i]) - static_cast<U>(lo))];
        }
      },
      kBinChunk);
    return count; // integers are always finite
  }
  return countingBinPass(count,
    [&](int64_t i)
    {
      // lo is the minimum over the overlap only: a voxel outside it may lie outside
      // [lo, hi], beyond the table, so it reads entry 0 instead (found by FuzzCore).
      const U d = static_cast<U>(static_cast<U>(values[i]) - static_cast<U>(lo));
      const bool inside = overlap[i] != 0;
      const uint16_t b = table[inside ? d : U(0)];
      out[i] = inside ? b : kInvalidBin;
      return inside;
    });
}

/// The formula's bin of v from an estimate b off by at most one: one step each way
/// against the thresholds (thr[0] = -inf and thr[N] = inf keep it within [0, N-1]).
inline int correctedBin(double v, int b, const double* thr)
{
  b -= v < thr[b];
  b += v >= thr[b + 1];
  return b;
}

#if defined(INFOFUSION_QUANTIZE_SSE2)
/// The lanes of a 4-voxel step whose t lay within 1e-9 of an integer (the set bits of
/// nearBits) take the formula's bin instead of the estimate's.
template <typename T>
inline void correctNearLanes(const T* in, int nearBits, const double* thr, uint16_t* dst)
{
  for (int l = 0; l < 4; ++l)
  {
    if (nearBits & (1 << l))
    {
      dst[l] = static_cast<uint16_t>(correctedBin(static_cast<double>(in[l]), dst[l], thr));
    }
  }
}

/// SSE2 version of the estimate-and-correct bin pass for float and double input, four
/// voxels per step; the same arithmetic as the scalar loop below (any t within 1e-9 of
/// an integer is corrected against the thresholds, so the bins are the formula's).
/// Returns the first voxel it did not handle (the tail goes to the scalar loop) and adds
/// the valid voxels it saw to `valid`.
template <typename T>
int64_t binBlockSse2(const T* in,
  const uint8_t* mask,
  int64_t begin,
  int64_t end,
  double factor,
  double lo,
  double scale,
  double top,
  const double* thr,
  uint16_t* dst,
  int64_t& valid)
{
  const __m128d vFactor = _mm_set1_pd(factor);
  const __m128d vLo = _mm_set1_pd(lo);
  const __m128d vScale = _mm_set1_pd(scale);
  const __m128d vTop = _mm_set1_pd(top);
  const __m128d vZero = _mm_setzero_pd();
  const __m128d vHalf = _mm_set1_pd(0.5);
  const __m128d vNear = _mm_set1_pd(0.5 - 1e-9);
  const __m128d vAbsD = _mm_castsi128_pd(_mm_set1_epi64x(0x7FFFFFFFFFFFFFFFLL));
  const __m128i vZeroI = _mm_setzero_si128();
  static constexpr int kBitCount[16] = { 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4 };
  int64_t n = 0;
  int64_t i = begin;
  for (; i + 4 <= end; i += 4)
  {
    __m128d d0, d1;
    __m128i finite; // 4 x 32-bit lane masks
    if constexpr (std::is_same<T, float>::value)
    {
      const __m128 x = _mm_loadu_ps(in + i);
      const __m128 absX = _mm_and_ps(x, _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF)));
      finite = _mm_castps_si128(_mm_cmple_ps(absX, _mm_set1_ps(std::numeric_limits<float>::max())));
      d0 = _mm_cvtps_pd(x);
      d1 = _mm_cvtps_pd(_mm_movehl_ps(x, x));
    }
    else
    {
      d0 = _mm_loadu_pd(in + i);
      d1 = _mm_loadu_pd(in + i + 2);
      const __m128d big = _mm_set1_pd(std::numeric_limits<double>::max());
      const __m128d f0 = _mm_cmple_pd(_mm_and_pd(d0, vAbsD), big);
      const __m128d f1 = _mm_cmple_pd(_mm_and_pd(d1, vAbsD), big);
      finite = _mm_castps_si128(
        _mm_shuffle_ps(_mm_castpd_ps(f0), _mm_castpd_ps(f1), _MM_SHUFFLE(2, 0, 2, 0)));
    }
    if (mask)
    {
      int m;
      std::memcpy(&m, mask + i, sizeof m);
      const __m128i bytes = _mm_cvtsi32_si128(m);
      const __m128i lanes = _mm_unpacklo_epi16(_mm_unpacklo_epi8(bytes, vZeroI), vZeroI);
      finite = _mm_andnot_si128(_mm_cmpeq_epi32(lanes, vZeroI), finite);
    }
    // t = clamp((v * factor - lo) * scale, 0, top); NaN and inf lanes clamp harmlessly
    // (maxpd returns its second operand for NaN) and are overwritten below.
    __m128d t0 = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(d0, vFactor), vLo), vScale);
    __m128d t1 = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(d1, vFactor), vLo), vScale);
    t0 = _mm_min_pd(_mm_max_pd(t0, vZero), vTop);
    t1 = _mm_min_pd(_mm_max_pd(t1, vZero), vTop);
    const __m128i k0 = _mm_cvttpd_epi32(t0);
    const __m128i k1 = _mm_cvttpd_epi32(t1);
    const __m128d frac0 = _mm_sub_pd(t0, _mm_cvtepi32_pd(k0));
    const __m128d frac1 = _mm_sub_pd(t1, _mm_cvtepi32_pd(k1));
    const __m128d near0 = _mm_and_pd(
      _mm_cmpgt_pd(_mm_and_pd(_mm_sub_pd(frac0, vHalf), vAbsD), vNear), _mm_cmpgt_pd(t0, vZero));
    const __m128d near1 = _mm_and_pd(
      _mm_cmpgt_pd(_mm_and_pd(_mm_sub_pd(frac1, vHalf), vAbsD), vNear), _mm_cmpgt_pd(t1, vZero));
    const __m128i k = _mm_unpacklo_epi64(k0, k1);
    // Bins <= 4095 pack without saturation; invalid lanes become 0xFFFF.
    const __m128i packed = _mm_packs_epi32(k, k);
    const __m128i invalid16 = _mm_packs_epi32(_mm_xor_si128(finite, _mm_set1_epi32(-1)), vZeroI);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + i), _mm_or_si128(packed, invalid16));
    const int validBits = _mm_movemask_ps(_mm_castsi128_ps(finite));
    n += kBitCount[validBits];
    const int nearBits = (_mm_movemask_pd(near0) | (_mm_movemask_pd(near1) << 2)) & validBits;
    if (nearBits)
    {
      correctNearLanes(in + i, nearBits, thr, dst + i);
    }
  }
  valid += n;
  return i;
}
#endif

template <typename T>
int64_t binPassThresholds(const T* values,
  const uint8_t* overlap,
  int64_t count,
  const BinFormula& formula,
  uint16_t* out)
{
  const std::vector<double> thrVector = binThresholds(formula);
  const double* thr = thrVector.data();
  const double lo = formula.halved ? formula.lo * 0.5 : formula.lo;
  const double factor = formula.halved ? 0.5 : 1.0;
  const double scale = formula.halved ? formula.bins / (formula.hi * 0.5 - formula.lo * 0.5)
                                      : formula.bins / (formula.hi - formula.lo);
  ValidCounts valid(count);
  const double top = formula.bins - 1;
  parallelFor(
    0,
    count,
    [&, thr, lo, factor, scale, top](int64_t begin, int64_t end, int c)
    {
      const T* in = values;
      const uint8_t* mask = overlap;
      uint16_t* dst = out;
      int64_t n = 0;
      int64_t first = begin;
#if defined(INFOFUSION_QUANTIZE_SSE2)
      if constexpr (std::is_same<T, float>::value || std::is_same<T, double>::value)
      {
        first = binBlockSse2(in, mask, begin, end, factor, lo, scale, top, thr, dst, n);
      }
#endif
      for (int64_t i = first; i < end; ++i)
      {
        const T raw = in[i];
        if ((mask && !mask[i]) || !isFiniteValue(raw))
        {
          dst[i] = kInvalidBin;
          continue;
        }
        ++n;
        const double v = static_cast<double>(raw);
        double t = (v * factor - lo) * scale;
        // NaN (0 * inf, when hi - lo is so small that scale overflows) goes to 0 as in the
        // SSE2 path (maxpd): casting NaN to int is undefined (found by FuzzCore).
        t = t > 0.0 ? (t > top ? top : t) : 0.0;
        // The estimate t differs from the formula's value by a few ulps (< 1e-11 for
        // t <= 4096), so its floor is the formula's bin unless t lies within 1e-9 of an
        // integer; there one step each way against the thresholds settles it exactly
        // (thr[0] = -inf, thr[N] = inf). t = 0 means v = lo: bin 0 either way.
        int b = static_cast<int>(t);
        const double frac = t - static_cast<double>(b);
        if (frac > 1.0 - 1e-9 || (frac < 1e-9 && t > 0.0))
        {
          b = correctedBin(v, b, thr);
        }
        dst[i] = static_cast<uint16_t>(b);
      }
      valid.partial[c] = n;
    },
    kBinChunk);
  return valid.total();
}

template <typename T>
int64_t binPassConstant(const T* values, const uint8_t* overlap, int64_t count, uint16_t* out)
{
  return countingBinPass(count,
    [&](int64_t i)
    {
      const bool ok = (!overlap || overlap[i]) && isFiniteValue(values[i]);
      out[i] = ok ? 0 : kInvalidBin;
      return ok;
    });
}

} // namespace

void checkBinCount(int bins)
{
  if (bins < kMinBins || bins > kMaxBins)
  {
    throw std::invalid_argument("InfoFusion: the number of bins must be from " +
      std::to_string(kMinBins) + " to " + std::to_string(kMaxBins) + ", got " +
      std::to_string(bins) + ".");
  }
}

template <typename T>
bool validRange(const T* values, const uint8_t* overlap, int64_t count, double& lo, double& hi)
{
  if (count <= 0 || !values)
  {
    return false;
  }
  T nlo{}, nhi{};
  if (!nativeRange(values, overlap, count, nlo, nhi))
  {
    return false;
  }
  lo = static_cast<double>(nlo);
  hi = static_cast<double>(nhi);
  return true;
}

namespace
{
/// Integers spanning few distinct values are binned through a table: the span nhi - nlo
/// is under 2^16, or under 2^22 and a quarter of the voxel count.
template <typename T>
bool fitsLookupTable(T nlo, T nhi, int64_t count, uint64_t& span)
{
  using U = UnsignedOf<T>;
  span = static_cast<U>(static_cast<U>(nhi) - static_cast<U>(nlo));
  return span < (uint64_t(1) << 16) || (span < (uint64_t(1) << 22) && span < uint64_t(count) / 4);
}

/// The formula evaluated once per value nlo + d, d = 0..span.
template <typename T>
std::vector<uint16_t> binLookupTable(const BinFormula& formula, T nlo, uint64_t span)
{
  using U = UnsignedOf<T>;
  std::vector<uint16_t> lut(static_cast<size_t>(span) + 1);
  for (uint64_t d = 0; d <= span; ++d)
  {
    const T v = static_cast<T>(static_cast<U>(static_cast<U>(nlo) + static_cast<U>(d)));
    lut[d] = static_cast<uint16_t>(formula(static_cast<double>(v)));
  }
  return lut;
}

/// Bins every voxel over [nlo, nhi] (nlo < nhi) with the cheapest exact pass: a table of
/// every value for integers of few distinct values, estimate and correct otherwise.
/// Returns the valid voxels.
template <typename T>
int64_t binPass(const T* values,
  const uint8_t* overlap,
  int64_t count,
  const BinFormula& formula,
  T nlo,
  [[maybe_unused]] T nhi,
  uint16_t* out)
{
  if constexpr (std::is_integral<T>::value)
  {
    uint64_t span = 0;
    if (fitsLookupTable(nlo, nhi, count, span))
    {
      return binPassLookup(values, overlap, count, nlo, binLookupTable(formula, nlo, span), out);
    }
  }
  return binPassThresholds(values, overlap, count, formula, out);
}

/// Bins every voxel over [nlo, nhi], which must hold every valid value.
template <typename T>
void quantizeInRange(
  const T* values, const uint8_t* overlap, int64_t count, int bins, T nlo, T nhi, QuantizedModel& out)
{
  out.binCount = bins;
  out.lo = static_cast<double>(nlo);
  out.hi = static_cast<double>(nhi);
  if (out.bins.size() != static_cast<size_t>(count))
  {
    // Keeps the storage when the size is unchanged. Else a fresh vector, not resize():
    // resize() calls std::vector<uint16_t>::_M_default_append out of line, and ParaView's
    // libvtkRemotingApplication exports an unoptimized copy of it, which the call binds to
    // in pvpython (0.13 s of one thread a model at 78.6 M voxels); the constructor's zero
    // fill is inlined here. The old storage goes first, so the peak holds one of them.
    out.bins = std::vector<uint16_t>();
    out.bins = std::vector<uint16_t>(static_cast<size_t>(count));
  }
  uint16_t* dst = out.bins.data();
  if (count == 0)
  {
    out.validCount = 0;
    return;
  }
  out.validCount = out.lo == out.hi
    ? binPassConstant(values, overlap, count, dst)
    : binPass(values, overlap, count, BinFormula(out.lo, out.hi, bins), nlo, nhi, dst);
}

void checkValues(const void* values, int64_t count)
{
  if (count < 0 || (count > 0 && !values))
  {
    throw std::invalid_argument("InfoFusion: quantize needs a non-negative voxel count and "
                                "a value array.");
  }
}
} // namespace

template <typename T>
void quantize(const T* values, const uint8_t* overlap, int64_t count, int bins, QuantizedModel& out)
{
  checkBinCount(bins);
  checkValues(values, count);
  T nlo{}, nhi{};
  if (count == 0 || !nativeRange(values, overlap, count, nlo, nhi))
  {
    throw std::invalid_argument("InfoFusion: the model has no valid voxel (every value is "
                                "NaN or infinite, or outside the overlap); nothing to quantize.");
  }
  quantizeInRange(values, overlap, count, bins, nlo, nhi, out);
}

template <typename T>
void quantizeWithRange(const T* values, const uint8_t* overlap, int64_t count, int bins,
  double lo, double hi, QuantizedModel& out)
{
  checkBinCount(bins);
  checkValues(values, count);
  const bool inType = std::isfinite(lo) && std::isfinite(hi) && lo <= hi &&
    lo >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
    hi <= static_cast<double>(std::numeric_limits<T>::max());
  const T nlo = inType ? static_cast<T>(lo) : T{};
  const T nhi = inType ? static_cast<T>(hi) : T{};
  if (!inType || static_cast<double>(nlo) != lo || static_cast<double>(nhi) != hi)
  {
    throw std::invalid_argument("InfoFusion: quantizeWithRange needs lo <= hi, both values "
                                "of the array's type.");
  }
  quantizeInRange(values, overlap, count, bins, nlo, nhi, out);
}

#define INFOFUSION_INSTANTIATE_QUANTIZE(T)                                                         \
  template void quantize<T>(const T*, const uint8_t*, int64_t, int, QuantizedModel&);              \
  template bool validRange<T>(const T*, const uint8_t*, int64_t, double&, double&);          \
  template void quantizeWithRange<T>(                                                            \
    const T*, const uint8_t*, int64_t, int, double, double, QuantizedModel&);
INFOFUSION_INSTANTIATE_QUANTIZE(char)
INFOFUSION_INSTANTIATE_QUANTIZE(signed char)
INFOFUSION_INSTANTIATE_QUANTIZE(unsigned char)
INFOFUSION_INSTANTIATE_QUANTIZE(short)
INFOFUSION_INSTANTIATE_QUANTIZE(unsigned short)
INFOFUSION_INSTANTIATE_QUANTIZE(int)
INFOFUSION_INSTANTIATE_QUANTIZE(unsigned int)
INFOFUSION_INSTANTIATE_QUANTIZE(long)
INFOFUSION_INSTANTIATE_QUANTIZE(unsigned long)
INFOFUSION_INSTANTIATE_QUANTIZE(long long)
INFOFUSION_INSTANTIATE_QUANTIZE(unsigned long long)
INFOFUSION_INSTANTIATE_QUANTIZE(float)
INFOFUSION_INSTANTIATE_QUANTIZE(double)
#undef INFOFUSION_INSTANTIATE_QUANTIZE

} // namespace infofusion
