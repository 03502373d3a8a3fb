// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 2: per-model quantization into N bins over the valid range.
#include "ParallelFor.h"
#include "Quantization.h"

#include "RandomSamples.h"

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
const float kInff = std::numeric_limits<float>::infinity();

/// The SPEC formula written out directly, as an oracle.
int specBin(double v, double lo, double hi, int n)
{
  if (lo == hi)
  {
    return 0;
  }
  const double t = std::floor((v - lo) / (hi - lo) * n);
  return static_cast<int>(std::min<double>(n - 1, t));
}

std::vector<uint16_t> quantizeBins(const std::vector<float>& v, int n)
{
  QuantizedModel m;
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), n, m);
  return m.bins;
}

} // namespace

TEST(Quantization, HandCaseFourValues)
{
  // lo = 0, hi = 3. N = 4: floor(v/3*4) = 0, floor(4/3) = 1, floor(8/3) = 2, min(3, 4) = 3.
  const std::vector<float> v = { 0, 1, 2, 3 };
  QuantizedModel m;
  quantize(v.data(), nullptr, 4, 4, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 1, 2, 3 }));
  EXPECT_EQ(m.binCount, 4);
  EXPECT_EQ(m.lo, 0.0);
  EXPECT_EQ(m.hi, 3.0);
  EXPECT_EQ(m.validCount, 4);
  EXPECT_FALSE(m.isConstant());
  // N = 2: floor(2/3) = 0, floor(4/3) = 1, floor(6/3) = 2 -> 1.
  EXPECT_EQ(quantizeBins(v, 2), (std::vector<uint16_t>{ 0, 0, 1, 1 }));
  // N = 3: floor(1) = 1, floor(2) = 2, min(2, 3) = 2.
  EXPECT_EQ(quantizeBins(v, 3), (std::vector<uint16_t>{ 0, 1, 2, 2 }));
}

TEST(Quantization, NegativeIntegersAndOffsetRange)
{
  // lo = -10, hi = 10, N = 5: (v+10)/20*5 = (v+10)/4.
  const std::vector<short> v = { -10, -7, -6, -1, 0, 9, 10 };
  QuantizedModel m;
  quantize(v.data(), nullptr, 7, 5, m);
  // (0)/4=0, 3/4=0, 4/4=1, 9/4=2, 10/4=2, 19/4=4, 20/4=5 -> 4
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 0, 1, 2, 2, 4, 4 }));
  EXPECT_EQ(m.lo, -10.0);
  EXPECT_EQ(m.hi, 10.0);
}

TEST(Quantization, ExactDyadicBoundariesAndTheirNeighbours)
{
  // lo = 0, hi = 1, N = 8: v = k/8 is exactly the start of bin k; the double just below
  // belongs to bin k-1. This exercises the fast path's correction against the formula.
  std::vector<float> v = { 0.0f, 1.0f };
  for (int k = 1; k < 8; ++k)
  {
    v.push_back(k / 8.0f);
    v.push_back(std::nextafter(k / 8.0f, 0.0f));
    v.push_back(std::nextafter(k / 8.0f, 1.0f));
  }
  const std::vector<uint16_t> bins = quantizeBins(v, 8);
  EXPECT_EQ(bins[0], 0);
  EXPECT_EQ(bins[1], 7);
  for (int k = 1; k < 8; ++k)
  {
    EXPECT_EQ(bins[2 + 3 * (k - 1)], k) << k;
    EXPECT_EQ(bins[3 + 3 * (k - 1)], k - 1) << k;
    EXPECT_EQ(bins[4 + 3 * (k - 1)], k) << k;
  }
}

TEST(Quantization, FollowsTheFormulaInDoubleArithmetic)
{
  // lo = 0, hi = 49, N = 49, v = 1: in exact arithmetic (1/49)*49 = 1, but evaluated in
  // doubles as written, (1.0 / 49.0) * 49 = 0.9999999999999999 and the bin is 0. The core
  // follows the double evaluation (as numpy or any straightforward oracle would).
  const std::vector<double> v = { 0, 1, 49 };
  QuantizedModel m;
  quantize(v.data(), nullptr, 3, 49, m);
  ASSERT_LT((1.0 - 0.0) / (49.0 - 0.0) * 49, 1.0);
  EXPECT_EQ(m.bins[1], 0);
  EXPECT_EQ(m.bins[2], 48);
  const std::vector<int> w = { 0, 1, 49 };
  quantize(w.data(), nullptr, 3, 49, m); // the integer lookup path agrees
  EXPECT_EQ(m.bins[1], 0);
}

TEST(Quantization, ConstantModelIsAllBinZero)
{
  const std::vector<double> v(10, 42.5);
  QuantizedModel m;
  quantize(v.data(), nullptr, 10, 256, m);
  EXPECT_TRUE(m.isConstant());
  EXPECT_EQ(m.lo, 42.5);
  EXPECT_EQ(m.hi, 42.5);
  EXPECT_EQ(m.validCount, 10);
  for (uint16_t b : m.bins)
  {
    EXPECT_EQ(b, 0);
  }
  // Constant among the valid voxels, with invalid ones around.
  const std::vector<float> w = { kNaNf, 3.0f, kInff, 3.0f };
  quantize(w.data(), nullptr, 4, 16, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ kInvalidBin, 0, kInvalidBin, 0 }));
  EXPECT_EQ(m.validCount, 2);
}

TEST(Quantization, NonFiniteVoxelsAreInvalidAndOutsideTheRange)
{
  // Valid: 1, 3, 2 -> lo = 1, hi = 3, N = 2: (v-1)/2*2 = v-1 -> 0, min(1, 2) = 1, 1.
  const std::vector<float> v = { kNaNf, 1.0f, kInff, 3.0f, -kInff, 2.0f };
  QuantizedModel m;
  quantize(v.data(), nullptr, 6, 2, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ kInvalidBin, 0, kInvalidBin, 1, kInvalidBin, 1 }));
  EXPECT_EQ(m.lo, 1.0);
  EXPECT_EQ(m.hi, 3.0);
  EXPECT_EQ(m.validCount, 3);
  EXPECT_FALSE(m.isValid(0));
  EXPECT_TRUE(m.isValid(1));
}

TEST(Quantization, OverlapMaskExcludesVoxelsFromRangeAndBins)
{
  // The 100 lies outside the overlap: range is [0, 4], N = 4 -> (v/4*4) = v.
  const std::vector<int> v = { 0, 100, 1, 2, 4 };
  const std::vector<uint8_t> overlap = { 1, 0, 1, 1, 1 };
  QuantizedModel m;
  quantize(v.data(), overlap.data(), 5, 4, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, kInvalidBin, 1, 2, 3 }));
  EXPECT_EQ(m.hi, 4.0);
  EXPECT_EQ(m.validCount, 4);
  double lo = -1, hi = -1;
  ASSERT_TRUE(validRange(v.data(), overlap.data(), 5, lo, hi));
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 4.0);
  ASSERT_TRUE(validRange(v.data(), nullptr, 5, lo, hi));
  EXPECT_EQ(hi, 100.0);
}

TEST(Quantization, VoxelsOutsideTheOverlapAndItsRangeAreNeverLookedUp)
{
  // Integer models go through a per-value table over [lo, hi] of the overlap. Voxels
  // outside the overlap may lie far outside that range (here 2e9 below lo, and above hi):
  // they must not index the table (FuzzCore found the out-of-bounds read; with int32 it
  // reads gigabytes away and crashes without AddressSanitizer too). Every type, both ends.
  const std::vector<uint8_t> overlap = { 1, 0, 1, 0, 1 };
  {
    const std::vector<int> v = { 1000, -2000000000, 1001, 2000000000, 1002 };
    QuantizedModel m;
    quantize(v.data(), overlap.data(), 5, 3, m);
    EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, kInvalidBin, 1, kInvalidBin, 2 }));
    EXPECT_EQ(m.lo, 1000.0);
    EXPECT_EQ(m.hi, 1002.0);
  }
  {
    const std::vector<uint8_t> v = { 50, 0, 51, 255, 52 };
    QuantizedModel m;
    quantize(v.data(), overlap.data(), 5, 3, m);
    EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, kInvalidBin, 1, kInvalidBin, 2 }));
  }
  {
    const std::vector<int16_t> v = { -1000, -32768, -999, 32767, -998 };
    QuantizedModel m;
    quantize(v.data(), overlap.data(), 5, 3, m);
    EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, kInvalidBin, 1, kInvalidBin, 2 }));
  }
}

TEST(Quantization, DenormalRangeGivesNoNaNEstimate)
{
  // hi - lo is the smallest denormal: N / (hi - lo) overflows to inf, and v = lo gives
  // 0 * inf = NaN in the bin estimate, which must not be cast to int (undefined; found by
  // FuzzCore under UBSan). The formula: lo -> bin 0, hi -> N - 1. Three voxels (the scalar
  // path) and seven (the SSE2 block and its tail), float and double.
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const int64_t n : { 3, 7 })
  {
    std::vector<double> v(static_cast<size_t>(n), 0.0);
    v[1] = tiny;
    QuantizedModel m;
    quantize(v.data(), nullptr, n, 4, m);
    std::vector<uint16_t> expected(static_cast<size_t>(n), 0);
    expected[1] = 3;
    EXPECT_EQ(m.bins, expected) << n << " doubles";
    std::vector<float> f(static_cast<size_t>(n), 0.0f);
    f[1] = std::numeric_limits<float>::denorm_min();
    quantize(f.data(), nullptr, n, 4, m);
    EXPECT_EQ(m.bins, expected) << n << " floats";
  }
}

TEST(Quantization, BinCountOutsideTwoTo4096Throws)
{
  const std::vector<float> v = { 0, 1, 2 };
  QuantizedModel m;
  for (int bad : { -3, 0, 1, 4097, 100000 })
  {
    try
    {
      quantize(v.data(), nullptr, 3, bad, m);
      ADD_FAILURE() << "no exception for " << bad << " bins";
    }
    catch (const std::invalid_argument& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("2 to 4096"), std::string::npos) << what;
    }
    EXPECT_THROW(checkBinCount(bad), std::invalid_argument);
  }
  EXPECT_NO_THROW(quantize(v.data(), nullptr, 3, 2, m));
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 1, 1 }));
  EXPECT_NO_THROW(quantize(v.data(), nullptr, 3, 4096, m));
  // floor(1/2*4096) = 2048, 2 -> 4095.
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 2048, 4095 }));
}

TEST(Quantization, NoValidVoxelThrows)
{
  QuantizedModel m;
  const std::vector<float> allNaN = { kNaNf, kNaNf, kInff };
  try
  {
    quantize(allNaN.data(), nullptr, 3, 8, m);
    ADD_FAILURE() << "no exception";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("no valid voxel"), std::string::npos) << e.what();
  }
  const std::vector<uint8_t> v = { 1, 2 };
  const std::vector<uint8_t> none = { 0, 0 };
  EXPECT_THROW(quantize(v.data(), none.data(), 2, 8, m), std::invalid_argument);
  EXPECT_THROW(quantize(v.data(), nullptr, 0, 8, m), std::invalid_argument);
  double lo, hi;
  EXPECT_FALSE(validRange(allNaN.data(), nullptr, 3, lo, hi));
}

TEST(Quantization, HugeMagnitudesDoNotOverflow)
{
  // hi - lo = 2 * DBL_MAX overflows to inf; the formula still gives
  // (v - lo)/(hi - lo) = 0, 1, 1/2, 3/4 -> N = 4: 0, 3, 2, 3.
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> v = { -big, big, 0.0, big / 2 };
  QuantizedModel m;
  quantize(v.data(), nullptr, 4, 4, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 3, 2, 3 }));
  EXPECT_EQ(m.lo, -big);
  EXPECT_EQ(m.hi, big);
  // N = 8: 3/4*8 = 6, 1/2*8 = 4.
  quantize(v.data(), nullptr, 4, 8, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 7, 4, 6 }));
  // Extreme float values too.
  const float fbig = std::numeric_limits<float>::max();
  const std::vector<float> f = { -fbig, fbig, 0.0f };
  quantize(f.data(), nullptr, 3, 2, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 1, 1 }));
  // Extreme 64-bit integers.
  const std::vector<long long> ll = {
    std::numeric_limits<long long>::min(), 0, std::numeric_limits<long long>::max()
  };
  quantize(ll.data(), nullptr, 3, 2, m);
  EXPECT_EQ(m.bins, (std::vector<uint16_t>{ 0, 1, 1 }));
}

template <typename T>
class QuantizationTyped : public ::testing::Test
{
};
using AllScalarTypes = ::testing::Types<char,
  signed char,
  unsigned char,
  short,
  unsigned short,
  int,
  unsigned int,
  long,
  unsigned long,
  long long,
  unsigned long long,
  float,
  double>;
TYPED_TEST_SUITE(QuantizationTyped, AllScalarTypes);

TYPED_TEST(QuantizationTyped, MatchesTheSpecFormulaOnRandomData)
{
  using T = TypeParam;
  std::mt19937_64 rng(12345);
  const int64_t n = 50000;
  // Both a narrow range (lookup path for integers) and the full range of the type.
  for (int wide = 0; wide < 2; ++wide)
  {
    std::vector<T> v(n);
    if constexpr (std::is_floating_point<T>::value)
    {
      const double span = wide ? 1e30 : 4.0;
      std::uniform_real_distribution<double> d(-span, 1.25 * span);
      for (auto& x : v)
      {
        x = static_cast<T>(d(rng));
      }
    }
    else
    {
      // Wide: every bit pattern of the type; narrow: 120 consecutive values.
      const int64_t first = std::is_signed<T>::value ? -20 : 3;
      for (auto& x : v)
      {
        const uint64_t r = rng();
        x = wide ? static_cast<T>(r) : static_cast<T>(first + static_cast<int64_t>(r % 120));
      }
      if (wide)
      {
        v[1] = std::numeric_limits<T>::max();
        v[2] = std::numeric_limits<T>::lowest();
      }
    }
    for (int bins : { 2, 3, 7, 256, 4096 })
    {
      QuantizedModel m;
      quantize(v.data(), nullptr, n, bins, m);
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      for (T x : v)
      {
        lo = std::min(lo, static_cast<double>(x));
        hi = std::max(hi, static_cast<double>(x));
      }
      ASSERT_EQ(m.lo, lo);
      ASSERT_EQ(m.hi, hi);
      int mismatches = 0;
      for (int64_t i = 0; i < n; ++i)
      {
        mismatches += m.bins[i] != specBin(static_cast<double>(v[i]), lo, hi, bins);
      }
      EXPECT_EQ(mismatches, 0) << "bins " << bins << " wide " << wide;
    }
  }
}

template <typename T>
class QuantizationFloating : public ::testing::Test
{
};
using FloatingTypes = ::testing::Types<float, double>;
TYPED_TEST_SUITE(QuantizationFloating, FloatingTypes);

TYPED_TEST(QuantizationFloating, MaskAndNonFiniteValuesAnywhereInALongArray)
{
  // Long enough for the vectorized path, with NaN, +-inf and masked voxels at every
  // position modulo 4, against the formula and the validity rule written out here.
  using T = TypeParam;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-7.0, 9.0);
  const int64_t n = 4099;
  std::vector<T> v(n);
  std::vector<uint8_t> overlap(n, 1);
  for (int64_t i = 0; i < n; ++i)
  {
    v[i] = static_cast<T>(u(rng));
    const int kind = static_cast<int>(rng() % 10);
    if (kind == 0)
    {
      v[i] = std::numeric_limits<T>::quiet_NaN();
    }
    else if (kind == 1)
    {
      v[i] = (rng() % 2 ? 1 : -1) * std::numeric_limits<T>::infinity();
    }
    else if (kind == 2)
    {
      overlap[i] = 0;
      v[i] = static_cast<T>(1000); // outside the overlap: must not widen the range
    }
  }
  for (const uint8_t* mask :
    { static_cast<const uint8_t*>(nullptr), static_cast<const uint8_t*>(overlap.data()) })
  {
    for (int bins : { 2, 13, 256, 4096 })
    {
      QuantizedModel m;
      quantize(v.data(), mask, n, bins, m);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      int64_t valid = 0;
      for (int64_t i = 0; i < n; ++i)
      {
        if (std::isfinite(static_cast<double>(v[i])) && (!mask || mask[i]))
        {
          lo = std::min(lo, static_cast<double>(v[i]));
          hi = std::max(hi, static_cast<double>(v[i]));
          ++valid;
        }
      }
      ASSERT_EQ(m.lo, lo);
      ASSERT_EQ(m.hi, hi);
      EXPECT_EQ(m.validCount, valid);
      int wrong = 0;
      for (int64_t i = 0; i < n; ++i)
      {
        const bool ok = std::isfinite(static_cast<double>(v[i])) && (!mask || mask[i]);
        const int expected = ok ? specBin(static_cast<double>(v[i]), lo, hi, bins) : kInvalidBin;
        wrong += m.bins[i] != expected;
      }
      EXPECT_EQ(wrong, 0) << "bins " << bins << (mask ? " with mask" : "");
    }
  }
}

TEST(Quantization, FloatsAtEveryBoundaryOfManyBinCounts)
{
  // Values placed on, just below and just above lo + k (hi - lo) / N.
  for (int bins : { 3, 10, 49, 255, 256, 1000, 4096 })
  {
    const double lo = -1.7;
    const double hi = 13.3;
    std::vector<double> v = { lo, hi };
    for (int k = 1; k < bins; ++k)
    {
      const double x = lo + (hi - lo) * k / bins;
      v.push_back(x);
      v.push_back(std::nextafter(x, -1e9));
      v.push_back(std::nextafter(x, 1e9));
    }
    QuantizedModel m;
    quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), bins, m);
    int mismatches = 0;
    for (size_t i = 0; i < v.size(); ++i)
    {
      mismatches += m.bins[i] != specBin(v[i], lo, hi, bins);
    }
    EXPECT_EQ(mismatches, 0) << bins;
  }
}

TEST(Quantization, ReusesStorageAndIsIndependentOfThreadCount)
{
  std::vector<float> v = randomSamples(300001, 7, std::normal_distribution<float>(0.0f, 100.0f));
  v[17] = kNaNf;
  QuantizedModel one;
  setThreadCount(1);
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), 256, one);
  const uint16_t* storage = one.bins.data();
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), 100, one);
  EXPECT_EQ(one.bins.data(), storage);
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), 256, one);
  for (int threads : { 2, 3, 5 })
  {
    setThreadCount(threads);
    QuantizedModel many;
    quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), 256, many);
    EXPECT_EQ(many.bins, one.bins) << threads;
    EXPECT_EQ(many.lo, one.lo);
    EXPECT_EQ(many.hi, one.hi);
    EXPECT_EQ(many.validCount, one.validCount);
  }
  setThreadCount(0);
  EXPECT_EQ(one.validCount, static_cast<int64_t>(v.size()) - 1);
}
