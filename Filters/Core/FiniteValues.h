// SPDX-License-Identifier: BSD-3-Clause
#ifndef infofusion_FiniteValues_h
#define infofusion_FiniteValues_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace infofusion
{

/// False for NaN and +-inf; true for every integer. Branch-free (|v| <= max), so that the
/// loops that test it vectorize.
template <typename T>
inline bool isFiniteValue(T v)
{
  if constexpr (std::is_floating_point<T>::value)
  {
    return std::fabs(v) <= std::numeric_limits<T>::max();
  }
  else
  {
    (void)v;
    return true;
  }
}

/// The finite values' range of a run of floats or doubles, and their count when asked;
/// minimum > maximum when none is finite.
template <typename T>
struct FiniteLaneRange
{
  T minimum = std::numeric_limits<T>::infinity();
  T maximum = -std::numeric_limits<T>::infinity();
  int64_t finite = 0; ///< counted only by finiteLaneRange<true>
};

/// Range (and, with CountFinite, count) of the finite values of values[begin, end),
/// branch-free in independent lanes so that it vectorizes: |v| <= max is false for NaN
/// and +-inf, and min and max do not depend on the order. Shared by the quantization (a
/// model's range) and the normalization (a map's range and finite count).
template <bool CountFinite, typename T>
FiniteLaneRange<T> finiteLaneRange(const T* values, int64_t begin, int64_t end)
{
  constexpr int kLanes = 16;
  // The lanes count in int32: flushed every 2^30 values.
  constexpr int64_t kSegment = int64_t(1) << 30;
  const T inf = std::numeric_limits<T>::infinity();
  const T top = std::numeric_limits<T>::max();
  T lmn[kLanes], lmx[kLanes];
  int32_t lfinite[kLanes];
  for (int l = 0; l < kLanes; ++l)
  {
    lmn[l] = inf;
    lmx[l] = -inf;
    lfinite[l] = 0;
  }
  FiniteLaneRange<T> r;
  for (int64_t segment = begin; segment < end; segment += kSegment)
  {
    const int64_t segmentEnd = std::min(end, segment + kSegment);
    int64_t i = segment;
    for (; i + kLanes <= segmentEnd; i += kLanes)
    {
      for (int l = 0; l < kLanes; ++l)
      {
        const T v = values[i + l];
        const bool ok = std::fabs(v) <= top;
        const T forMin = ok ? v : inf;
        const T forMax = ok ? v : -inf;
        lmn[l] = forMin < lmn[l] ? forMin : lmn[l];
        lmx[l] = forMax > lmx[l] ? forMax : lmx[l];
        if constexpr (CountFinite)
        {
          lfinite[l] += ok ? 1 : 0;
        }
      }
    }
    for (; i < segmentEnd; ++i)
    {
      const T v = values[i];
      const bool ok = std::fabs(v) <= top;
      lmn[0] = ok && v < lmn[0] ? v : lmn[0];
      lmx[0] = ok && v > lmx[0] ? v : lmx[0];
      if constexpr (CountFinite)
      {
        lfinite[0] += ok ? 1 : 0;
      }
    }
    if constexpr (CountFinite)
    {
      for (int l = 0; l < kLanes; ++l)
      {
        r.finite += lfinite[l];
        lfinite[l] = 0;
      }
    }
  }
  for (int l = 0; l < kLanes; ++l)
  {
    r.minimum = lmn[l] < r.minimum ? lmn[l] : r.minimum;
    r.maximum = lmx[l] > r.maximum ? lmx[l] : r.maximum;
  }
  return r;
}

} // namespace infofusion

#endif
