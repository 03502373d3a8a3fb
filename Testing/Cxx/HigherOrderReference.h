// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file HigherOrderReference.h
/// A brute-force oracle for SPEC section 4, written as plainly as possible for the tests:
/// every block is listed, P3 is a std::map over ordered triples, the marginals are sums over
/// that map, and each voxel's terms are summed in the documented order (x, y, z; for ER the
/// block ending at the voxel from below before the one from above). Its per-block terms use
/// the same double expressions as the fast code (BlockHistogramTables.h), so its maps must
/// match bit for bit; its globals come from the entropies, with no map and no table code.
#include "GridShape.h"
#include "Quantization.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <vector>

namespace infofusion
{
namespace reference
{

struct HigherOrder
{
  std::map<std::array<int, 3>, uint64_t> p3; // ordered (x1, x2, x3)
  std::map<std::array<int, 2>, uint64_t> p12, p13, p23;
  uint64_t total = 0;  // sum of P3
  uint64_t blocks = 0; // one direction
  std::vector<float> er, ee;
  double entropyRate = 0.0;    // H(X1,X2,X3) - H(X1,X2)
  double erasureEntropy = 0.0; // 3 H(X1,X2,X3) - H(X1,X2) - H(X1,X3) - H(X2,X3)

  uint64_t P3(int a, int b, int c) const { return get(p3, { a, b, c }); }
  uint64_t P12(int a, int b) const { return get(p12, { a, b }); }
  uint64_t P13(int a, int b) const { return get(p13, { a, b }); }
  uint64_t P23(int a, int b) const { return get(p23, { a, b }); }

  template <typename K>
  static uint64_t get(const std::map<K, uint64_t>& m, const K& k)
  {
    auto it = m.find(k);
    return it == m.end() ? 0 : it->second;
  }
};

/// -sum p log2 p over a map of counts (P3 or a pair marginal), p = count / total.
template <typename Key>
long double entropyOf(const std::map<Key, uint64_t>& m, long double total)
{
  long double h = 0;
  for (const auto& kv : m)
  {
    const long double p = kv.second / total;
    h -= p * std::log2(p);
  }
  return h;
}

inline HigherOrder computeHigherOrder(const std::vector<uint16_t>& bins, const GridShape& s)
{
  HigherOrder r;
  const int64_t step[3] = { 1, s.nx, s.nx * s.ny };
  const int64_t dims[3] = { s.nx, s.ny, s.nz };
  auto valid = [&](int64_t i) { return bins[i] != kInvalidBin; };
  // Does the block starting at (x,y,z) along `axis` fit in the grid and the valid region?
  auto fits = [&](int64_t x, int64_t y, int64_t z, int axis)
  {
    const int64_t c[3] = { x, y, z };
    for (int a = 0; a < 3; ++a)
    {
      if (c[a] < 0 || c[a] >= dims[a])
      {
        return false;
      }
    }
    if (c[axis] + 2 >= dims[axis])
    {
      return false;
    }
    const int64_t i = s.index(x, y, z);
    return valid(i) && valid(i + step[axis]) && valid(i + 2 * step[axis]);
  };

  for (int64_t z = 0; z < s.nz; ++z)
    for (int64_t y = 0; y < s.ny; ++y)
      for (int64_t x = 0; x < s.nx; ++x)
        for (int axis = 0; axis < 3; ++axis)
        {
          if (!fits(x, y, z, axis))
          {
            continue;
          }
          const int64_t i = s.index(x, y, z);
          const int a = bins[i], b = bins[i + step[axis]], c = bins[i + 2 * step[axis]];
          ++r.p3[{ a, b, c }];
          ++r.p3[{ c, b, a }];
          ++r.blocks;
        }
  for (const auto& kv : r.p3)
  {
    const auto& t = kv.first;
    r.p12[{ t[0], t[1] }] += kv.second;
    r.p13[{ t[0], t[2] }] += kv.second;
    r.p23[{ t[1], t[2] }] += kv.second;
    r.total += kv.second;
  }

  auto erTerm = [&](int x1, int x2, int x3)
  { return std::log2(static_cast<double>(r.P3(x1, x2, x3)) / static_cast<double>(r.P12(x1, x2))); };
  auto eeTerm = [&](int x1, int x2, int x3)
  {
    const double p = static_cast<double>(r.P3(x1, x2, x3));
    const double d = (static_cast<double>(r.P12(x1, x2)) * static_cast<double>(r.P23(x2, x3))) *
      static_cast<double>(r.P13(x1, x3));
    return std::log2((p * p * p) / d);
  };

  const float nan = std::numeric_limits<float>::quiet_NaN();
  r.er.assign(static_cast<size_t>(s.voxelCount()), nan);
  r.ee.assign(static_cast<size_t>(s.voxelCount()), nan);
  for (int64_t z = 0; z < s.nz; ++z)
    for (int64_t y = 0; y < s.ny; ++y)
      for (int64_t x = 0; x < s.nx; ++x)
      {
        const int64_t i = s.index(x, y, z);
        double erSum = 0.0, eeSum = 0.0;
        int erK = 0, eeK = 0;
        for (int axis = 0; axis < 3; ++axis)
        {
          const int64_t e = step[axis];
          const int64_t dx = axis == 0, dy = axis == 1, dz = axis == 2;
          // Ending at the voxel, coming from below: (i-2e, i-e, i).
          if (fits(x - 2 * dx, y - 2 * dy, z - 2 * dz, axis))
          {
            erSum += erTerm(bins[i - 2 * e], bins[i - e], bins[i]);
            ++erK;
          }
          // Ending at the voxel, coming from above: (i+2e, i+e, i).
          if (fits(x, y, z, axis))
          {
            erSum += erTerm(bins[i + 2 * e], bins[i + e], bins[i]);
            ++erK;
          }
          // Centred on the voxel: (i-e, i, i+e).
          if (fits(x - dx, y - dy, z - dz, axis))
          {
            eeSum += eeTerm(bins[i - e], bins[i], bins[i + e]);
            ++eeK;
          }
        }
        if (erK > 0)
        {
          r.er[i] = static_cast<float>((0.0 - erSum) / erK);
        }
        if (eeK > 0)
        {
          r.ee[i] = static_cast<float>((0.0 - eeSum) / eeK);
        }
      }

  if (r.total > 0)
  {
    const long double t = static_cast<long double>(r.total);
    const long double h123 = entropyOf(r.p3, t);
    const long double h12 = entropyOf(r.p12, t);
    const long double h13 = entropyOf(r.p13, t);
    const long double h23 = entropyOf(r.p23, t);
    r.entropyRate = static_cast<double>(h123 - h12);
    r.erasureEntropy = static_cast<double>(3 * h123 - h12 - h13 - h23);
  }
  return r;
}

/// Bitwise equality of two float maps (NaN only matches NaN).
inline bool sameBits(const std::vector<float>& a, const std::vector<float>& b)
{
  if (a.size() != b.size())
  {
    return false;
  }
  for (size_t i = 0; i < a.size(); ++i)
  {
    uint32_t x, y;
    std::memcpy(&x, &a[i], 4);
    std::memcpy(&y, &b[i], 4);
    if (x != y)
    {
      return false;
    }
  }
  return true;
}

/// A hand-made model: the given bins (kInvalidBin where invalid), range [0, 1].
inline QuantizedModel makeModel(const std::vector<uint16_t>& bins, int n)
{
  QuantizedModel m;
  m.bins = bins;
  m.binCount = n;
  m.lo = 0.0;
  m.hi = 1.0;
  for (uint16_t b : bins)
  {
    m.validCount += b != kInvalidBin;
  }
  return m;
}

/// Uniform random bins in [0, n), each voxel invalid (kInvalidBin) with probability
/// `invalidFraction`.
inline std::vector<uint16_t> randomBins(const GridShape& s,
  int n,
  double invalidFraction,
  unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bin(0, n - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<uint16_t> bins(static_cast<size_t>(s.voxelCount()));
  for (auto& b : bins)
  {
    b = u(rng) < invalidFraction ? kInvalidBin : static_cast<uint16_t>(bin(rng));
  }
  return bins;
}

} // namespace reference
} // namespace infofusion
