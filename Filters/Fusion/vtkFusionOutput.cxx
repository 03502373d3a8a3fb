// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionOutput.h"

#include "FiniteValues.h"
#include "ParallelFor.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationInformationVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkPointData.h"
#include "vtkStringArray.h"
#include "vtkTypeTraits.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

namespace vtkFusionOutput
{

namespace
{
// ---------------------------------------------------------------------------------------
// Ranges as vtkDataArray::ComputeScalarRange / ComputeVectorRange (vtkDataArrayPrivate.txx,
// VTK 9.2) compute them, in one parallel pass. VTK's per-value update
// (vtkMathUtilities::UpdateRange) skips NaN and otherwise amounts to min = min(min, v),
// max = max(max, v) from [vtkTypeTraits<T>::Max(), Min()], the first of equal values
// kept; its norm loop sums value * value in double from 0.0, component by component, and
// keeps min/max of the sums (std::min/std::max: NaN sums skipped; the finite kind skips
// infinite sums too), square-rooted at the end. Here the lanes and chunks compare in the
// same strict way, so every value agrees; the one thing their order could change, which of
// -0 and +0 a zero minimum or maximum is, is taken from the first zero of the component
// afterwards (the first zero is what VTK's sequential loop keeps).

constexpr double kDoubleMax = VTK_DOUBLE_MAX; // vtkTypeTraits<double>::Max()
constexpr double kDoubleMin = VTK_DOUBLE_MIN;
constexpr int64_t kMinChunk = 1 << 16;

using infofusion::isFiniteValue;

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define INFOFUSION_RANGES_SSE41 1
#define INFOFUSION_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define INFOFUSION_ALWAYS_INLINE inline
#endif

/// min/max of v[begin, end) (one component), NaN skipped, in independent lanes.
template <typename T, bool FiniteOnly>
INFOFUSION_ALWAYS_INLINE void LaneMinMaxBody(
  const T* v, int64_t begin, int64_t end, T& outMin, T& outMax)
{
  constexpr int L = sizeof(T) >= 8 ? 8 : static_cast<int>(64 / sizeof(T));
  const T initMin = vtkTypeTraits<T>::Max();
  const T initMax = vtkTypeTraits<T>::Min();
  T lo[L], hi[L];
  for (int k = 0; k < L; ++k)
  {
    lo[k] = initMin;
    hi[k] = initMax;
  }
  int64_t i = begin;
  for (; i + L <= end; i += L)
  {
    const T* p = v + i;
    for (int k = 0; k < L; ++k)
    {
      const T x = p[k];
      if constexpr (FiniteOnly)
      {
        // A value left out becomes the starting value, which changes no lane.
        const bool ok = isFiniteValue(x);
        const T forMin = ok ? x : initMin;
        const T forMax = ok ? x : initMax;
        lo[k] = forMin < lo[k] ? forMin : lo[k];
        hi[k] = forMax > hi[k] ? forMax : hi[k];
      }
      else
      {
        lo[k] = x < lo[k] ? x : lo[k];
        hi[k] = x > hi[k] ? x : hi[k];
      }
    }
  }
  T mn = initMin, mx = initMax;
  for (int k = 0; k < L; ++k)
  {
    mn = lo[k] < mn ? lo[k] : mn;
    mx = hi[k] > mx ? hi[k] : mx;
  }
  for (; i < end; ++i)
  {
    const T x = v[i];
    if (!FiniteOnly || isFiniteValue(x))
    {
      mn = x < mn ? x : mn;
      mx = x > mx ? x : mx;
    }
  }
  outMin = mn;
  outMax = mx;
}

/// The squared norm's accumulator: exact integers where VTK's double sum is exact too
/// (8- and 16-bit components), double (VTK's own arithmetic) otherwise.
template <typename T, int NC>
using SquareOf = typename std::conditional<std::is_integral<T>::value && sizeof(T) == 1 &&
    NC >= 1 && NC <= 4,
  int32_t,
  typename std::conditional<std::is_integral<T>::value && sizeof(T) <= 2, int64_t,
    double>::type>::type;

template <typename T>
struct TuplePartial
{
  std::vector<T> Min, Max, FiniteMin, FiniteMax;
  double Norm[2] = { kDoubleMax, kDoubleMin };
  double FiniteNorm[2] = { kDoubleMax, kDoubleMin };
};

/// One tuple's squared norm into the norms' ranges (the finite kind skips infinite sums).
template <typename S, bool ExactSquares>
INFOFUSION_ALWAYS_INLINE void UpdateNorm(
  S sum, S& sMin, S& sMax, double& fsMin, double& fsMax)
{
  sMin = sum < sMin ? sum : sMin;
  sMax = sum > sMax ? sum : sMax;
  if constexpr (!ExactSquares)
  {
    const bool ok = !std::isinf(sum);
    const double forMin = ok ? sum : kDoubleMax, forMax = ok ? sum : kDoubleMin;
    fsMin = forMin < fsMin ? forMin : fsMin;
    fsMax = forMax > fsMax ? forMax : fsMax;
  }
}

/// The ranges of the squared norms so far: exact integers (S) where they can be, and the
/// finite kind for double sums.
template <typename S, bool ExactSquares>
struct NormRange
{
  S Min = ExactSquares ? std::numeric_limits<S>::max() : static_cast<S>(kDoubleMax);
  S Max = ExactSquares ? static_cast<S>(-1) : static_cast<S>(kDoubleMin);
  double FiniteMin = kDoubleMax;
  double FiniteMax = kDoubleMin;
};

/// One tuple of nc components into each component's running min and max and, with
/// TrackFinite, finite min and max (a value left out becomes the starting value, which
/// changes nothing); returns the tuple's squared norm.
template <typename T, typename S, bool TrackFinite>
INFOFUSION_ALWAYS_INLINE S AddTuple(const T* x, int nc, T* mn, T* mx, T* fmn, T* fmx)
{
  const T initMin = vtkTypeTraits<T>::Max();
  const T initMax = vtkTypeTraits<T>::Min();
  S sum = 0;
  for (int c = 0; c < nc; ++c)
  {
    const T value = x[c];
    mn[c] = value < mn[c] ? value : mn[c];
    mx[c] = value > mx[c] ? value : mx[c];
    if constexpr (TrackFinite)
    {
      const bool ok = isFiniteValue(value);
      const T forMin = ok ? value : initMin, forMax = ok ? value : initMax;
      fmn[c] = forMin < fmn[c] ? forMin : fmn[c];
      fmx[c] = forMax > fmx[c] ? forMax : fmx[c];
    }
    const S d = static_cast<S>(value);
    sum += d * d;
  }
  return sum;
}

/// The tuples [begin, end) of NC (> 0) components. The accumulators are locals, copied
/// into `out` at the end: stores through pointers of a char type would alias the values
/// read and keep the loop from registers.
template <typename T, int NC, typename S, bool ExactSquares>
INFOFUSION_ALWAYS_INLINE void FixedTupleRanges(const T* v,
  int64_t begin,
  int64_t end,
  TuplePartial<T>& out,
  NormRange<S, ExactSquares>& norm)
{
  constexpr bool floating = std::is_floating_point<T>::value;
  const T initMin = vtkTypeTraits<T>::Max();
  const T initMax = vtkTypeTraits<T>::Min();
  T mn[NC], mx[NC], fmn[NC], fmx[NC];
  for (int c = 0; c < NC; ++c)
  {
    mn[c] = fmn[c] = initMin;
    mx[c] = fmx[c] = initMax;
  }
  S sMin = norm.Min, sMax = norm.Max;
  double fsMin = norm.FiniteMin, fsMax = norm.FiniteMax;
  for (int64_t t = begin; t < end; ++t)
  {
    const S sum = AddTuple<T, S, floating>(v + t * NC, NC, mn, mx, fmn, fmx);
    UpdateNorm<S, ExactSquares>(sum, sMin, sMax, fsMin, fsMax);
  }
  norm.Min = sMin;
  norm.Max = sMax;
  norm.FiniteMin = fsMin;
  norm.FiniteMax = fsMax;
  for (int c = 0; c < NC; ++c)
  {
    out.Min[c] = mn[c];
    out.Max[c] = mx[c];
    out.FiniteMin[c] = floating ? fmn[c] : mn[c];
    out.FiniteMax[c] = floating ? fmx[c] : mx[c];
  }
}

/// The tuples [begin, end) of a component count known at run time only: the accumulators
/// are `out`'s vectors, already at their starting values.
template <typename T, typename S, bool ExactSquares>
INFOFUSION_ALWAYS_INLINE void AnyTupleRanges(const T* v,
  int nc,
  int64_t begin,
  int64_t end,
  TuplePartial<T>& out,
  NormRange<S, ExactSquares>& norm)
{
  T* mn = out.Min.data();
  T* mx = out.Max.data();
  T* fmn = out.FiniteMin.data();
  T* fmx = out.FiniteMax.data();
  for (int64_t t = begin; t < end; ++t)
  {
    const S sum = AddTuple<T, S, true>(v + t * nc, nc, mn, mx, fmn, fmx);
    UpdateNorm<S, ExactSquares>(sum, norm.Min, norm.Max, norm.FiniteMin, norm.FiniteMax);
  }
}

/// Every component's range and finite range and the squared norms' ranges of the tuples
/// [begin, end), in one loop (NC: the component count, 0 when only known at run time).
template <typename T, int NC>
INFOFUSION_ALWAYS_INLINE void TupleRangesBody(
  const T* v, int components, int64_t begin, int64_t end, TuplePartial<T>& out)
{
  const int nc = NC > 0 ? NC : components;
  using S = SquareOf<T, NC>;
  constexpr bool exactSquares = !std::is_same<S, double>::value;
  const T initMin = vtkTypeTraits<T>::Max();
  const T initMax = vtkTypeTraits<T>::Min();
  out.Min.assign(nc, initMin);
  out.Max.assign(nc, initMax);
  out.FiniteMin.assign(nc, initMin);
  out.FiniteMax.assign(nc, initMax);
  NormRange<S, exactSquares> norm;
  if constexpr (NC > 0)
  {
    FixedTupleRanges<T, NC>(v, begin, end, out, norm);
  }
  else
  {
    AnyTupleRanges(v, nc, begin, end, out, norm);
  }
  if constexpr (exactSquares)
  {
    // Every tuple has a sum; converted once (exact: below 2^53).
    out.Norm[0] = out.FiniteNorm[0] = std::min(kDoubleMax, static_cast<double>(norm.Min));
    out.Norm[1] = out.FiniteNorm[1] = std::max(kDoubleMin, static_cast<double>(norm.Max));
  }
  else
  {
    out.Norm[0] = norm.Min;
    out.Norm[1] = norm.Max;
    out.FiniteNorm[0] = norm.FiniteMin;
    out.FiniteNorm[1] = norm.FiniteMax;
  }
}

// The same loops compiled for SSE4.1 as well, chosen at run time: the baseline x86-64
// (SSE2) has no byte or 32-bit integer min/max and no widening loads, and the 3-byte
// tuples of FusedRedGreen run 4x faster with them. Same operations, same results.
#ifdef INFOFUSION_RANGES_SSE41
#define INFOFUSION_TARGET_SSE41 __attribute__((target("sse4.1")))
bool HasSse41()
{
  static const bool has = __builtin_cpu_supports("sse4.1");
  return has;
}
#else
#define INFOFUSION_TARGET_SSE41
constexpr bool HasSse41()
{
  return false;
}
#endif

template <typename T, bool FiniteOnly>
INFOFUSION_TARGET_SSE41 void LaneMinMaxSse41(const T* v,
  int64_t begin,
  int64_t end,
  T& outMin,
  T& outMax)
{
  LaneMinMaxBody<T, FiniteOnly>(v, begin, end, outMin, outMax);
}

template <typename T, int NC>
INFOFUSION_TARGET_SSE41 void TupleRangesSse41(const T* v,
  int components,
  int64_t begin,
  int64_t end,
  TuplePartial<T>& out)
{
  TupleRangesBody<T, NC>(v, components, begin, end, out);
}

/// The SSE4.1 build of a loop where the CPU has SSE4.1, else the baseline one.
template <typename Loop>
Loop ForThisCpu(Loop sse41, Loop baseline)
{
  return HasSse41() ? sse41 : baseline;
}

template <typename T, bool FiniteOnly>
void LaneMinMax(const T* v, int64_t begin, int64_t end, T& outMin, T& outMax)
{
  ForThisCpu(&LaneMinMaxSse41<T, FiniteOnly>, &LaneMinMaxBody<T, FiniteOnly>)(
    v, begin, end, outMin, outMax);
}

template <typename T, int NC>
void TupleRanges(const T* v, int components, int64_t begin, int64_t end, TuplePartial<T>& out)
{
  ForThisCpu(&TupleRangesSse41<T, NC>, &TupleRangesBody<T, NC>)(v, components, begin, end, out);
}

struct ComputedRanges
{
  std::vector<double> Range, FiniteRange;
  double L2[2] = { 0, 0 }, L2Finite[2] = { 0, 0 };
};

/// The first zero (either sign) of component `c`; false when there is none.
template <typename T>
bool FirstZero(const T* v, int nc, int c, int64_t n, T& zero)
{
  for (int64_t t = 0; t < n; ++t)
  {
    const T x = v[t * nc + c];
    if (x == T(0))
    {
      zero = x;
      return true;
    }
  }
  return false;
}

/// A component's ends as they are reduced: range and finite range.
template <typename T>
struct ComponentEnds
{
  std::vector<T> Min, Max, FiniteMin, FiniteMax;
  explicit ComponentEnds(int nc)
    : Min(nc, vtkTypeTraits<T>::Max())
    , Max(nc, vtkTypeTraits<T>::Min())
    , FiniteMin(nc, vtkTypeTraits<T>::Max())
    , FiniteMax(nc, vtkTypeTraits<T>::Min())
  {
  }
};

/// min and max of the chunks' lo[k] and hi[k], in chunk order.
template <typename T>
void MergeChunks(const std::vector<T>& lo, const std::vector<T>& hi, T& a, T& z)
{
  a = vtkTypeTraits<T>::Max();
  z = vtkTypeTraits<T>::Min();
  for (size_t k = 0; k < lo.size(); ++k)
  {
    a = lo[k] < a ? lo[k] : a;
    z = hi[k] > z ? hi[k] : z;
  }
}

/// One component: the range in one parallel pass; the finite range is the same unless
/// an end is infinite, which takes a pass of its own.
template <typename T>
void SingleComponentRanges(const T* v, int64_t n, ComponentEnds<T>& ends)
{
  using infofusion::parallelFor;
  const int chunks = infofusion::parallelChunkCount(n, kMinChunk);
  std::vector<T> lo(chunks), hi(chunks);
  parallelFor(
    0,
    n,
    [&](int64_t b, int64_t e, int chunk) { LaneMinMax<T, false>(v, b, e, lo[chunk], hi[chunk]); },
    kMinChunk);
  T a, z;
  MergeChunks(lo, hi, a, z);
  ends.Min[0] = ends.FiniteMin[0] = a;
  ends.Max[0] = ends.FiniteMax[0] = z;
  if (std::is_floating_point<T>::value &&
    (std::isinf(static_cast<double>(a)) || std::isinf(static_cast<double>(z))))
  {
    parallelFor(
      0,
      n,
      [&](int64_t b, int64_t e, int chunk) { LaneMinMax<T, true>(v, b, e, lo[chunk], hi[chunk]); },
      kMinChunk);
    MergeChunks(lo, hi, ends.FiniteMin[0], ends.FiniteMax[0]);
  }
}

/// Several components: every range and the norms in one parallel pass (TupleRanges),
/// the chunks merged in order; the norms' ranges go into out.L2 and out.L2Finite.
template <typename T>
void TupleComponentRanges(const T* v,
  int nc,
  int64_t n,
  ComponentEnds<T>& ends,
  ComputedRanges& out)
{
  const int chunks = infofusion::parallelChunkCount(n, kMinChunk);
  std::vector<TuplePartial<T>> partial(chunks);
  infofusion::parallelFor(
    0,
    n,
    [&](int64_t b, int64_t e, int chunk)
    {
      switch (nc)
      {
        case 2:
          TupleRanges<T, 2>(v, nc, b, e, partial[chunk]);
          break;
        case 3:
          TupleRanges<T, 3>(v, nc, b, e, partial[chunk]);
          break;
        case 4:
          TupleRanges<T, 4>(v, nc, b, e, partial[chunk]);
          break;
        default:
          TupleRanges<T, 0>(v, nc, b, e, partial[chunk]);
      }
    },
    kMinChunk);
  double norm[2] = { kDoubleMax, kDoubleMin }, finiteNorm[2] = { kDoubleMax, kDoubleMin };
  for (const TuplePartial<T>& p : partial)
  {
    for (int c = 0; c < nc; ++c)
    {
      ends.Min[c] = p.Min[c] < ends.Min[c] ? p.Min[c] : ends.Min[c];
      ends.Max[c] = p.Max[c] > ends.Max[c] ? p.Max[c] : ends.Max[c];
      ends.FiniteMin[c] = p.FiniteMin[c] < ends.FiniteMin[c] ? p.FiniteMin[c] : ends.FiniteMin[c];
      ends.FiniteMax[c] = p.FiniteMax[c] > ends.FiniteMax[c] ? p.FiniteMax[c] : ends.FiniteMax[c];
    }
    norm[0] = p.Norm[0] < norm[0] ? p.Norm[0] : norm[0];
    norm[1] = p.Norm[1] > norm[1] ? p.Norm[1] : norm[1];
    finiteNorm[0] = p.FiniteNorm[0] < finiteNorm[0] ? p.FiniteNorm[0] : finiteNorm[0];
    finiteNorm[1] = p.FiniteNorm[1] > finiteNorm[1] ? p.FiniteNorm[1] : finiteNorm[1];
  }
  out.L2[0] = std::sqrt(norm[0]);
  out.L2[1] = std::sqrt(norm[1]);
  out.L2Finite[0] = std::sqrt(finiteNorm[0]);
  out.L2Finite[1] = std::sqrt(finiteNorm[1]);
}

/// A zero end takes the sign of the component's first zero, as VTK's sequential loop
/// keeps it (the lanes' and chunks' order could have picked the other).
template <typename T>
void SignFirstZeroEnds(const T* v, int nc, int64_t n, ComponentEnds<T>& ends)
{
  for (int c = 0; c < nc; ++c)
  {
    T* four[4] = { &ends.Min[c], &ends.Max[c], &ends.FiniteMin[c], &ends.FiniteMax[c] };
    const bool anyZero = std::any_of(four, four + 4, [](const T* e) { return *e == T(0); });
    T zero;
    if (!anyZero || !FirstZero(v, nc, c, n, zero))
    {
      continue;
    }
    for (T* e : four)
    {
      if (*e == T(0))
      {
        *e = zero;
      }
    }
  }
}

template <typename T>
void ComputeTyped(const T* v, int nc, int64_t n, ComputedRanges& out)
{
  ComponentEnds<T> ends(nc);
  if (nc == 1)
  {
    SingleComponentRanges(v, n, ends);
  }
  else
  {
    TupleComponentRanges(v, nc, n, ends, out);
  }
  if constexpr (std::is_floating_point<T>::value)
  {
    SignFirstZeroEnds(v, nc, n, ends);
  }
  out.Range.resize(2 * nc);
  out.FiniteRange.resize(2 * nc);
  for (int c = 0; c < nc; ++c)
  {
    out.Range[2 * c] = static_cast<double>(ends.Min[c]);
    out.Range[2 * c + 1] = static_cast<double>(ends.Max[c]);
    out.FiniteRange[2 * c] = static_cast<double>(ends.FiniteMin[c]);
    out.FiniteRange[2 * c + 1] = static_cast<double>(ends.FiniteMax[c]);
  }
}

void RemoveRangeKeys(vtkDataArray* array)
{
  if (!array->HasInformation())
  {
    return;
  }
  vtkInformation* info = array->GetInformation();
  info->Remove(vtkAbstractArray::PER_COMPONENT());
  info->Remove(vtkAbstractArray::PER_FINITE_COMPONENT());
  info->Remove(vtkDataArray::L2_NORM_RANGE());
  info->Remove(vtkDataArray::L2_NORM_FINITE_RANGE());
}

bool HasComponentKeys(vtkInformation* info, vtkInformationInformationVectorKey* key, int nc)
{
  vtkInformationVector* per = info->Get(key);
  if (!per || per->GetNumberOfInformationObjects() < nc)
  {
    return false;
  }
  for (int c = 0; c < nc; ++c)
  {
    vtkInformation* ci = per->GetInformationObject(c);
    if (!ci || !ci->Has(vtkDataArray::COMPONENT_RANGE()))
    {
      return false;
    }
  }
  return true;
}
} // namespace

bool RangeCachingEnabled()
{
  const char* flag = std::getenv("INFOFUSION_RANGE_CACHE");
  return !(flag && std::strcmp(flag, "0") == 0);
}

void SetCachedRanges(vtkDataArray* array, const double* range, const double* finiteRange,
  const double* l2, const double* l2Finite)
{
  const int nc = array->GetNumberOfComponents();
  vtkInformation* info = array->GetInformation();
  struct
  {
    vtkInformationInformationVectorKey* key;
    const double* values;
  } kinds[2] = { { vtkAbstractArray::PER_COMPONENT(), range },
    { vtkAbstractArray::PER_FINITE_COMPONENT(), finiteRange } };
  for (const auto& kind : kinds)
  {
    vtkNew<vtkInformationVector> per;
    per->SetNumberOfInformationObjects(nc);
    for (int c = 0; c < nc; ++c)
    {
      per->GetInformationObject(c)->Set(vtkDataArray::COMPONENT_RANGE(), kind.values + 2 * c, 2);
    }
    info->Set(kind.key, per);
  }
  if (nc > 1 && l2 && l2Finite)
  {
    info->Set(vtkDataArray::L2_NORM_RANGE(), l2, 2);
    info->Set(vtkDataArray::L2_NORM_FINITE_RANGE(), l2Finite, 2);
  }
}

bool HasCachedRanges(vtkDataArray* array)
{
  if (!array || !array->HasInformation())
  {
    return false;
  }
  vtkInformation* info = array->GetInformation();
  const int nc = array->GetNumberOfComponents();
  return HasComponentKeys(info, vtkAbstractArray::PER_COMPONENT(), nc) &&
    HasComponentKeys(info, vtkAbstractArray::PER_FINITE_COMPONENT(), nc) &&
    (nc == 1 ||
      (info->Has(vtkDataArray::L2_NORM_RANGE()) && info->Has(vtkDataArray::L2_NORM_FINITE_RANGE())));
}

void CacheRanges(vtkDataArray* array)
{
  if (!array || !RangeCachingEnabled())
  {
    return;
  }
  const int nc = array->GetNumberOfComponents();
  const int64_t n = array->GetNumberOfTuples();
  RemoveRangeKeys(array);
  if (n == 0 || nc < 1)
  {
    return; // VTK caches nothing for an empty array
  }
  ComputedRanges computed;
  bool typed = array->GetArrayType() == vtkAbstractArray::AoSDataArrayTemplate;
  if (typed)
  {
    switch (array->GetDataType())
    {
      vtkTemplateMacro(
        ComputeTyped(static_cast<const VTK_TT*>(array->GetVoidPointer(0)), nc, n, computed));
      default:
        typed = false;
    }
  }
  if (!typed)
  {
    // Another layout or type: VTK's own computation, which caches as it goes.
    double r[2];
    for (int c = nc > 1 ? -1 : 0; c < nc; ++c)
    {
      array->GetRange(r, c);
      array->GetFiniteRange(r, c);
    }
    return;
  }
  SetCachedRanges(array, computed.Range.data(), computed.FiniteRange.data(), computed.L2,
    computed.L2Finite);
}

void CacheRangesIfMissing(vtkDataArray* array)
{
  if (array && !HasCachedRanges(array))
  {
    CacheRanges(array);
  }
}

void CacheMissingRanges(vtkFieldData* data)
{
  if (!data)
  {
    return;
  }
  for (int i = 0; i < data->GetNumberOfArrays(); ++i)
  {
    CacheRangesIfMissing(data->GetArray(i));
  }
}

SavedRanges SaveRanges(vtkDataArray* array)
{
  SavedRanges saved;
  if (!HasCachedRanges(array))
  {
    return saved;
  }
  vtkInformation* info = array->GetInformation();
  const int nc = array->GetNumberOfComponents();
  saved.Components = nc;
  saved.Tuples = array->GetNumberOfTuples();
  saved.Range.resize(2 * nc);
  saved.FiniteRange.resize(2 * nc);
  for (int c = 0; c < nc; ++c)
  {
    info->Get(vtkAbstractArray::PER_COMPONENT())
      ->GetInformationObject(c)
      ->Get(vtkDataArray::COMPONENT_RANGE(), &saved.Range[2 * c]);
    info->Get(vtkAbstractArray::PER_FINITE_COMPONENT())
      ->GetInformationObject(c)
      ->Get(vtkDataArray::COMPONENT_RANGE(), &saved.FiniteRange[2 * c]);
  }
  if (nc > 1)
  {
    info->Get(vtkDataArray::L2_NORM_RANGE(), saved.L2Range);
    info->Get(vtkDataArray::L2_NORM_FINITE_RANGE(), saved.L2FiniteRange);
  }
  saved.Valid = true;
  return saved;
}

bool RestoreRanges(vtkDataArray* array, const SavedRanges& saved)
{
  if (!array || !saved.Valid || !RangeCachingEnabled() ||
    saved.Components != array->GetNumberOfComponents() ||
    saved.Tuples != array->GetNumberOfTuples())
  {
    return false;
  }
  SetCachedRanges(
    array, saved.Range.data(), saved.FiniteRange.data(), saved.L2Range, saved.L2FiniteRange);
  return true;
}

void FillTwoImageInputs(int port, vtkInformation* info)
{
  (void)port;
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
}

int CopyInformationFromA(vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inA = inputVector[0]->GetInformationObject(0);
  vtkInformation* out = outputVector->GetInformationObject(0);
  if (!inA || !out)
  {
    return 0;
  }
  const auto sdd = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
  if (inA->Has(sdd))
  {
    out->Set(sdd, inA->Get(sdd), 6);
  }
  if (inA->Has(vtkDataObject::SPACING()))
  {
    out->Set(vtkDataObject::SPACING(), inA->Get(vtkDataObject::SPACING()), 3);
  }
  if (inA->Has(vtkDataObject::ORIGIN()))
  {
    out->Set(vtkDataObject::ORIGIN(), inA->Get(vtkDataObject::ORIGIN()), 3);
  }
  if (inA->Has(vtkDataObject::DIRECTION()))
  {
    out->Set(vtkDataObject::DIRECTION(), inA->Get(vtkDataObject::DIRECTION()), 9);
  }
  return 1;
}

int RequestWholeInputs(vtkInformationVector** inputVector)
{
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* in = inputVector[port]->GetInformationObject(0);
    if (!in)
    {
      continue;
    }
    const auto sdd = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
    if (in->Has(sdd))
    {
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), in->Get(sdd), 6);
    }
  }
  return 1;
}

void RequestSinglePieces(vtkInformationVector** inputVector)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* in = inputVector[port]->GetInformationObject(0))
    {
      in->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      in->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
}

bool SameGridInformation(vtkInformationVector** inputVector)
{
  vtkInformation* a = inputVector[0]->GetInformationObject(0);
  vtkInformation* b = inputVector[1]->GetInformationObject(0);
  if (!a || !b)
  {
    return false;
  }
  auto same = [&](auto* key, int n, const double* defaults)
  {
    const bool ha = a->Has(key), hb = b->Has(key);
    double va[9], vb[9];
    for (int i = 0; i < n; ++i)
    {
      va[i] = ha ? a->Get(key)[i] : defaults[i];
      vb[i] = hb ? b->Get(key)[i] : defaults[i];
    }
    return std::equal(va, va + n, vb);
  };
  const auto whole = vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT();
  if (!a->Has(whole) || !b->Has(whole) || !std::equal(a->Get(whole), a->Get(whole) + 6, b->Get(whole)))
  {
    return false;
  }
  const double ones[3] = { 1, 1, 1 }, zeros[3] = { 0, 0, 0 };
  const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  return same(vtkDataObject::SPACING(), 3, ones) && same(vtkDataObject::ORIGIN(), 3, zeros) &&
    same(vtkDataObject::DIRECTION(), 9, identity);
}

vtkSmartPointer<vtkDataArray> CropArray(vtkDataArray* array, const int from[6], const int to[6])
{
  vtkSmartPointer<vtkDataArray> out;
  out.TakeReference(array->NewInstance());
  out->SetName(array->GetName());
  const int components = array->GetNumberOfComponents();
  out->SetNumberOfComponents(components);
  const bool empty = to[0] > to[1] || to[2] > to[3] || to[4] > to[5];
  if (empty)
  {
    out->SetNumberOfTuples(0);
    return out;
  }
  const int64_t nx = from[1] - from[0] + 1, ny = from[3] - from[2] + 1;
  const int64_t width = to[1] - to[0] + 1;
  out->SetNumberOfTuples(width * (to[3] - to[2] + 1) * (to[5] - to[4] + 1));
  const size_t tuple = static_cast<size_t>(array->GetDataTypeSize()) * components;
  const char* src = static_cast<const char*>(array->GetVoidPointer(0));
  char* dst = static_cast<char*>(out->GetVoidPointer(0));
  for (int z = to[4]; z <= to[5]; ++z)
  {
    for (int y = to[2]; y <= to[3]; ++y)
    {
      const int64_t first = (to[0] - from[0]) + nx * ((y - from[2]) + ny * (z - from[4]));
      std::memcpy(dst, src + first * tuple, width * tuple);
      dst += width * tuple;
    }
  }
  return out;
}

vtkSmartPointer<vtkImageData> CropImage(vtkImageData* image, vtkDataArray* array, const int to[6])
{
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetSpacing(image->GetSpacing());
  out->SetOrigin(image->GetOrigin());
  out->SetDirectionMatrix(image->GetDirectionMatrix());
  out->SetExtent(const_cast<int*>(to));
  if (array)
  {
    vtkSmartPointer<vtkDataArray> cropped = CropArray(array, image->GetExtent(), to);
    out->GetPointData()->SetScalars(cropped);
  }
  return out;
}

void SetFieldValue(vtkFieldData* fieldData, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfValues(1);
  array->SetValue(0, value);
  fieldData->RemoveArray(name);
  fieldData->AddArray(array);
}

void SetFieldString(vtkFieldData* fieldData, const char* name, const char* value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fieldData->RemoveArray(name);
  fieldData->AddArray(array);
}

ThreadScope::ThreadScope(int threads)
  : Changed(threads > 0)
{
  if (this->Changed)
  {
    infofusion::setThreadCount(threads);
  }
}

ThreadScope::~ThreadScope()
{
  if (this->Changed)
  {
    infofusion::setThreadCount(0);
  }
}

}
