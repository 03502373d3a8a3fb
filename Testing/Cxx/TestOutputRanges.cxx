// SPDX-License-Identifier: BSD-3-Clause
// Issue 14, item 1: every point array the filters and the reader output carries its
// ranges in its information (vtkFusionOutput::CacheRanges), equal to what VTK computes
// afresh on a copy, NaN and +-inf included, so that ParaView's data information costs no
// pass. The cached keys are read directly; VTK's own answer comes from a DeepCopy whose
// keys are removed (a fresh array has no cache).
#include "vtkFusionOutput.h"
#include "vtkInformationFusion.h"
#include "vtkInformationMeasures.h"
#include "vtkIntensityQuantization.h"
#include "vtkMedicalImageReader.h"
#include "vtkMultimodalHeadPhantom.h"
#include "vtkMultimodalRegistration.h"

#include "TwoModelInputs.h"

#include "ParallelFor.h"

#include "vtkCharArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationInformationVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkLongLongArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSOADataArrayTemplate.h"
#include "vtkShortArray.h"
#include "vtkSignedCharArray.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedIntArray.h"
#include "vtkUnsignedShortArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using two_model_inputs::ConnectedTo;
using two_model_inputs::InputPair;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// The same double: both NaN, or equal with the same sign (-0 is not +0).
bool Same(double a, double b)
{
  if (std::isnan(a) || std::isnan(b))
  {
    return std::isnan(a) && std::isnan(b);
  }
  return a == b && std::signbit(a) == std::signbit(b);
}

std::string Pair(const double r[2])
{
  std::ostringstream s;
  s.precision(17);
  s << "[" << r[0] << ", " << r[1] << "]";
  return s.str();
}

/// The cached range of component `c` under `key` (PER_COMPONENT or PER_FINITE_COMPONENT).
bool Cached(vtkDataArray* array, vtkInformationInformationVectorKey* key, int c, double r[2])
{
  vtkInformation* info = array->GetInformation();
  vtkInformationVector* per = info->Get(key);
  if (!per || per->GetNumberOfInformationObjects() <= c)
  {
    return false;
  }
  vtkInformation* ci = per->GetInformationObject(c);
  if (!ci->Has(vtkDataArray::COMPONENT_RANGE()))
  {
    return false;
  }
  ci->Get(vtkDataArray::COMPONENT_RANGE(), r);
  return true;
}

void RemoveKeys(vtkDataArray* array)
{
  vtkInformation* info = array->GetInformation();
  info->Remove(vtkAbstractArray::PER_COMPONENT());
  info->Remove(vtkAbstractArray::PER_FINITE_COMPONENT());
  info->Remove(vtkDataArray::L2_NORM_RANGE());
  info->Remove(vtkDataArray::L2_NORM_FINITE_RANGE());
}

/// Cached keys of `array` against VTK's computation on a fresh copy: every component's
/// range and finite range, and for several components the L2 norm's two ranges. Then the
/// array's own GetRange/GetFiniteRange answer from the cache (the information vectors
/// are the same objects after the calls: VTK made no pass).
void ExpectCachedRangesAreVtks(vtkDataArray* array, const std::string& where)
{
  ASSERT_NE(array, nullptr) << where;
  const std::string what = where + ": array '" + (array->GetName() ? array->GetName() : "") +
    "' (" + array->GetDataTypeAsString() + ", " + std::to_string(array->GetNumberOfComponents()) +
    " components, " + std::to_string(array->GetNumberOfTuples()) + " tuples)";
  const int nc = array->GetNumberOfComponents();
  vtkInformation* info = array->GetInformation();
  if (array->GetNumberOfTuples() == 0)
  {
    EXPECT_FALSE(info->Has(vtkAbstractArray::PER_COMPONENT())) << what;
    return;
  }
  ASSERT_TRUE(vtkFusionOutput::HasCachedRanges(array)) << what << " carries no cached ranges";

  vtkSmartPointer<vtkDataArray> fresh;
  fresh.TakeReference(array->NewInstance());
  fresh->DeepCopy(array);
  RemoveKeys(fresh);
  ASSERT_FALSE(vtkFusionOutput::HasCachedRanges(fresh)) << what;

  for (int c = 0; c < nc; ++c)
  {
    double got[2], want[2];
    ASSERT_TRUE(Cached(array, vtkAbstractArray::PER_COMPONENT(), c, got)) << what;
    fresh->GetRange(want, c);
    EXPECT_TRUE(Same(got[0], want[0]) && Same(got[1], want[1]))
      << what << " component " << c << " range: cached " << Pair(got) << ", VTK " << Pair(want);
    ASSERT_TRUE(Cached(array, vtkAbstractArray::PER_FINITE_COMPONENT(), c, got)) << what;
    fresh->GetFiniteRange(want, c);
    EXPECT_TRUE(Same(got[0], want[0]) && Same(got[1], want[1]))
      << what << " component " << c << " finite range: cached " << Pair(got) << ", VTK "
      << Pair(want);
  }
  if (nc > 1)
  {
    double got[2], want[2];
    ASSERT_TRUE(info->Has(vtkDataArray::L2_NORM_RANGE())) << what;
    info->Get(vtkDataArray::L2_NORM_RANGE(), got);
    fresh->GetRange(want, -1);
    EXPECT_TRUE(Same(got[0], want[0]) && Same(got[1], want[1]))
      << what << " L2 norm range: cached " << Pair(got) << ", VTK " << Pair(want);
    ASSERT_TRUE(info->Has(vtkDataArray::L2_NORM_FINITE_RANGE())) << what;
    info->Get(vtkDataArray::L2_NORM_FINITE_RANGE(), got);
    fresh->GetFiniteRange(want, -1);
    EXPECT_TRUE(Same(got[0], want[0]) && Same(got[1], want[1]))
      << what << " L2 norm finite range: cached " << Pair(got) << ", VTK " << Pair(want);
  }

  // The array answers from its cache.
  vtkInformationVector* per = info->Get(vtkAbstractArray::PER_COMPONENT());
  vtkInformationVector* finite = info->Get(vtkAbstractArray::PER_FINITE_COMPONENT());
  for (int c = nc > 1 ? -1 : 0; c < nc; ++c)
  {
    double r[2];
    array->GetRange(r, c);
    array->GetFiniteRange(r, c);
  }
  EXPECT_EQ(info->Get(vtkAbstractArray::PER_COMPONENT()), per) << what << " was recomputed";
  EXPECT_EQ(info->Get(vtkAbstractArray::PER_FINITE_COMPONENT()), finite)
    << what << " was recomputed";
}

void ExpectEveryPointArray(vtkImageData* image, const std::string& where, int atLeast = 1)
{
  ASSERT_NE(image, nullptr) << where;
  vtkPointData* pd = image->GetPointData();
  EXPECT_GE(pd->GetNumberOfArrays(), atLeast) << where;
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    ExpectCachedRangesAreVtks(pd->GetArray(i), where);
  }
}

/// Fills `array` (n tuples of its components) with f(i) for value i.
template <typename ArrayT, typename F>
vtkSmartPointer<ArrayT> Filled(int components, vtkIdType tuples, F f, const char* name = "v")
{
  auto array = vtkSmartPointer<ArrayT>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  for (vtkIdType i = 0; i < tuples * components; ++i)
  {
    array->SetValue(i, f(i));
  }
  return array;
}

/// CacheRanges at 1, 2 and 3 threads (chunks of 65536 tuples), each compared with VTK.
void ExpectAtThreadCounts(vtkDataArray* array, const std::string& what)
{
  for (int threads : { 1, 2, 3 })
  {
    infofusion::setThreadCount(threads);
    RemoveKeys(array);
    vtkFusionOutput::CacheRanges(array);
    ExpectCachedRangesAreVtks(array, what + " at " + std::to_string(threads) + " threads");
  }
  infofusion::setThreadCount(0);
}

/// TwoModelInputs' smooth float volume with NaN, +inf and -inf voxels.
vtkSmartPointer<vtkImageData> NonFiniteVolume(int n, double phase, const char* name)
{
  auto image = two_model_inputs::SmoothVolume(n, phase, name);
  vtkDataArray* values = image->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < values->GetNumberOfValues(); ++i)
  {
    if (i % 97 == 5)
    {
      values->SetComponent(i, 0, std::numeric_limits<float>::quiet_NaN());
    }
    else if (i % 131 == 7)
    {
      values->SetComponent(i, 0, std::numeric_limits<float>::infinity());
    }
    else if (i % 149 == 11)
    {
      values->SetComponent(i, 0, -std::numeric_limits<float>::infinity());
    }
  }
  return image;
}

/// An int16 volume on another grid than NonFiniteVolume's (B is resampled onto A's).
vtkSmartPointer<vtkImageData> ShortVolume(int n, const char* name)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(1.1, 0.9, 1.05);
  image->SetOrigin(-0.5, 0.25, 0.0);
  vtkNew<vtkShortArray> values;
  values->SetName(name);
  values->SetNumberOfValues(static_cast<vtkIdType>(n) * n * n);
  for (vtkIdType i = 0; i < values->GetNumberOfValues(); ++i)
  {
    const int x = static_cast<int>(i % n), y = static_cast<int>((i / n) % n);
    values->SetValue(i, static_cast<short>((x * 37 + y * 11) % 400 - 120));
  }
  image->GetPointData()->SetScalars(values);
  return image;
}
} // namespace

// ---------------------------------------------------------------------------------------
// The helper on its own, over the cases VTK treats in a particular way.

TEST(OutputRanges, FloatNaNInfinitiesAndSignedZeros)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const vtkIdType n = 300000; // several chunks
  struct Case
  {
    const char* name;
    float (*value)(vtkIdType);
  };
  const Case cases[] = {
    { "smooth", [](vtkIdType i) { return static_cast<float>(std::sin(0.001 * i)); } },
    { "NaN and +-inf", [](vtkIdType i) {
        return i % 7 == 0 ? std::numeric_limits<float>::quiet_NaN()
          : i % 11 == 0   ? std::numeric_limits<float>::infinity()
          : i % 13 == 0   ? -std::numeric_limits<float>::infinity()
                          : static_cast<float>(i % 1000) - 500.0f;
      } },
    { "all NaN", [](vtkIdType) { return std::numeric_limits<float>::quiet_NaN(); } },
    { "all +inf", [](vtkIdType) { return std::numeric_limits<float>::infinity(); } },
    { "NaN and -inf only", [](vtkIdType i) {
        return i % 2 ? std::numeric_limits<float>::quiet_NaN()
                     : -std::numeric_limits<float>::infinity();
      } },
    { "above VTK's float start (1e38)",
      [](vtkIdType i) { return i % 3 ? std::numeric_limits<float>::max() : 2e38f; } },
    { "-0 first, then +0 and positives",
      [](vtkIdType i) { return i == 70000 ? -0.0f : (i > 70000 && i % 5 == 0 ? 0.0f : 1.0f + i); } },
    { "+0 first, then -0", [](vtkIdType i) { return i == 200000 ? 0.0f : (i > 200000 ? -0.0f : 3.0f); } },
    { "nonpositive, -0 first", [](vtkIdType i) { return i == 131072 ? -0.0f : (i % 3 ? -1.0f * i : 0.0f); } },
    // The first zero in a later lane (index 70005) than a zero of the other sign (70016):
    { "-0 first (lane 5), +0 later (lane 0)",
      [](vtkIdType i) { return i == 70005 ? -0.0f : (i == 70016 ? 0.0f : 2.0f + i); } },
    { "+0 first (lane 5), -0 later (lane 0), nonpositive",
      [](vtkIdType i) { return i == 70005 ? 0.0f : (i == 70016 ? -0.0f : -2.0f - i); } },
    { "-0 first in chunk 0's last lane, +0 in every other place",
      [](vtkIdType i) { return i == 15 ? -0.0f : (i % 16 == 0 ? 0.0f : 1.0f); } },
    { "NaN first, zeros later", [](vtkIdType i) { return i < 100000 ? std::numeric_limits<float>::quiet_NaN() : (i % 2 ? -0.0f : 0.0f); } },
  };
  (void)nan;
  (void)inf;
  for (const Case& c : cases)
  {
    auto array = Filled<vtkFloatArray>(1, n, c.value);
    ExpectAtThreadCounts(array, std::string("float, ") + c.name);
  }
  // Short and empty arrays: one chunk, a tail shorter than a lane; no tuple, no key.
  for (vtkIdType count : { 1, 3, 17, 65537 })
  {
    auto array = Filled<vtkFloatArray>(1, count, [](vtkIdType i) { return i % 2 ? -0.0f : 0.0f; });
    ExpectAtThreadCounts(array, "float zeros, " + std::to_string(count) + " tuples");
  }
  auto empty = Filled<vtkFloatArray>(1, 0, [](vtkIdType) { return 0.0f; });
  vtkFusionOutput::CacheRanges(empty);
  ExpectCachedRangesAreVtks(empty, "empty float");
}

TEST(OutputRanges, DoubleAndItsOverflowingNorm)
{
  const vtkIdType n = 150000;
  auto single = Filled<vtkDoubleArray>(1, n, [](vtkIdType i) {
    return i % 5 == 0 ? std::numeric_limits<double>::quiet_NaN() : (i % 9 == 0 ? 2e299 : -1e-300 * i);
  });
  ExpectAtThreadCounts(single, "double beyond VTK's start (1e299)");
  // Squares that overflow to inf: excluded from the finite norm, not from the norm.
  auto pairs = Filled<vtkDoubleArray>(2, n, [](vtkIdType i) {
    return i % 17 == 0 ? 1e200 : (i % 23 == 0 ? std::numeric_limits<double>::quiet_NaN() : 0.5 * (i % 101));
  });
  ExpectAtThreadCounts(pairs, "double pairs, overflowing squares");
  auto nanPairs = Filled<vtkDoubleArray>(2, 1000, [](vtkIdType) { return kNaN; });
  ExpectAtThreadCounts(nanPairs, "double pairs, all NaN");
  auto infPairs = Filled<vtkDoubleArray>(3, 1000, [](vtkIdType i) { return i % 2 ? kInf : -kInf; });
  ExpectAtThreadCounts(infPairs, "double triples, all infinite");
}

TEST(OutputRanges, MultiComponentFloatWithNonFinite)
{
  const vtkIdType n = 140000;
  for (int components : { 2, 3, 4, 5, 9 })
  {
    auto array = Filled<vtkFloatArray>(components, n, [components](vtkIdType i) {
      const vtkIdType t = i / components;
      const int c = static_cast<int>(i % components);
      if (t % 19 == c)
      {
        return std::numeric_limits<float>::quiet_NaN();
      }
      if (t % 23 == c + 1)
      {
        return c % 2 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
      }
      return static_cast<float>(std::cos(0.01 * t + c)) * (c + 1);
    });
    ExpectAtThreadCounts(array, "float x" + std::to_string(components));
  }
}

TEST(OutputRanges, IntegerTypes)
{
  const vtkIdType n = 140000;
  ExpectAtThreadCounts(
    Filled<vtkUnsignedCharArray>(3, n, [](vtkIdType i) { return static_cast<unsigned char>((i * 7) % 256); }),
    "unsigned char x3 (FusedRedGreen's kind)");
  ExpectAtThreadCounts(
    Filled<vtkUnsignedCharArray>(1, n, [](vtkIdType i) { return static_cast<unsigned char>(1 + i % 3); }),
    "unsigned char, no 0 or 255");
  ExpectAtThreadCounts(
    Filled<vtkSignedCharArray>(2, n, [](vtkIdType i) { return static_cast<signed char>(i % 256 - 128); }),
    "signed char x2");
  ExpectAtThreadCounts(
    Filled<vtkCharArray>(1, n, [](vtkIdType i) { return static_cast<char>(i % 100); }), "char");
  ExpectAtThreadCounts(
    Filled<vtkShortArray>(1, n, [](vtkIdType i) { return static_cast<short>(i % 3000 - 1024); }),
    "int16");
  ExpectAtThreadCounts(
    Filled<vtkShortArray>(3, n, [](vtkIdType i) { return static_cast<short>(i % 2 ? -32768 : 32767); }),
    "int16 x3 at its limits");
  ExpectAtThreadCounts(
    Filled<vtkUnsignedShortArray>(1, n, [](vtkIdType i) { return static_cast<unsigned short>(i % 4096); }),
    "uint16");
  // Squares beyond 2^53: VTK's double sum rounds, and so must the cache.
  ExpectAtThreadCounts(
    Filled<vtkIntArray>(2, n, [](vtkIdType i) { return static_cast<int>((i * 2654435761u) & 0x7fffffff) - (1 << 30); }),
    "int32 x2");
  ExpectAtThreadCounts(
    Filled<vtkUnsignedIntArray>(4, n, [](vtkIdType i) { return static_cast<unsigned int>(i * 2654435761u); }),
    "uint32 x4");
  ExpectAtThreadCounts(
    Filled<vtkLongLongArray>(1, n, [](vtkIdType i) { return static_cast<long long>(i) * 1000000007LL - (1LL << 62); }),
    "int64");
  // One tuple, one value: the lanes' tail.
  ExpectAtThreadCounts(
    Filled<vtkUnsignedCharArray>(3, 1, [](vtkIdType i) { return static_cast<unsigned char>(i); }),
    "unsigned char x3, one tuple");
}

TEST(OutputRanges, OtherLayoutsGoThroughVtk)
{
  vtkNew<vtkSOADataArrayTemplate<float>> soa;
  soa->SetName("soa");
  soa->SetNumberOfComponents(2);
  soa->SetNumberOfTuples(5000);
  for (vtkIdType t = 0; t < 5000; ++t)
  {
    soa->SetTypedComponent(t, 0, t % 7 == 0 ? std::numeric_limits<float>::infinity() : 0.5f * t);
    soa->SetTypedComponent(t, 1, t % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : -1.0f * t);
  }
  vtkFusionOutput::CacheRanges(soa);
  ExpectCachedRangesAreVtks(soa, "SOA float x2");
}

TEST(OutputRanges, KeptWhilePresentReplacedWhenAsked)
{
  auto array = Filled<vtkFloatArray>(1, 1000, [](vtkIdType i) { return 1.0f * i; });
  vtkFusionOutput::CacheRanges(array);
  const vtkFusionOutput::SavedRanges saved = vtkFusionOutput::SaveRanges(array);
  ASSERT_TRUE(saved.Valid);
  // Modified() drops the keys, as in VTK; RestoreRanges puts them back unchanged.
  array->Modified();
  EXPECT_FALSE(vtkFusionOutput::HasCachedRanges(array));
  EXPECT_TRUE(vtkFusionOutput::RestoreRanges(array, saved));
  ExpectCachedRangesAreVtks(array, "restored");
  // A shape that differs is refused.
  auto other = Filled<vtkFloatArray>(1, 999, [](vtkIdType i) { return 1.0f * i; });
  EXPECT_FALSE(vtkFusionOutput::RestoreRanges(other, saved));
  // CacheRangesIfMissing keeps present keys; CacheRanges replaces them.
  array->SetValue(0, -5.0f); // SetValue does not call Modified()
  vtkFusionOutput::CacheRangesIfMissing(array);
  double r[2];
  array->GetRange(r, 0);
  EXPECT_EQ(r[0], 0.0);
  vtkFusionOutput::CacheRanges(array);
  array->GetRange(r, 0);
  EXPECT_EQ(r[0], -5.0);
  ExpectCachedRangesAreVtks(array, "replaced");
}

TEST(OutputRanges, OffInTheEnvironment)
{
  auto array = Filled<vtkFloatArray>(1, 1000, [](vtkIdType i) { return 1.0f * i; });
  setenv("INFOFUSION_RANGE_CACHE", "0", 1);
  EXPECT_FALSE(vtkFusionOutput::RangeCachingEnabled());
  vtkFusionOutput::CacheRanges(array);
  EXPECT_FALSE(array->GetInformation()->Has(vtkAbstractArray::PER_COMPONENT()));
  unsetenv("INFOFUSION_RANGE_CACHE");
  EXPECT_TRUE(vtkFusionOutput::RangeCachingEnabled());
  vtkFusionOutput::CacheRanges(array);
  ExpectCachedRangesAreVtks(array, "on again");
}

// ---------------------------------------------------------------------------------------
// The filters' outputs.

TEST(OutputRanges, Phantom)
{
  vtkNew<vtkMultimodalHeadPhantom> phantom;
  phantom->SetDimensions(40, 36, 30);
  phantom->SetNumberOfThreads(2);
  phantom->Update();
  ExpectEveryPointArray(phantom->GetOutput(0), "phantom CT", 3);
  ExpectEveryPointArray(phantom->GetOutput(1), "phantom MR", 3);
}

TEST(OutputRanges, FusionOfThePhantomOverStrategies)
{
  vtkNew<vtkMultimodalHeadPhantom> phantom;
  phantom->SetDimensions(40, 36, 30);
  auto fusion =
    ConnectedTo<vtkInformationFusion>(phantom->GetOutputPort(0), phantom->GetOutputPort(1));
  fusion->SetNumberOfThreads(2);
  fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll); // every map checked
  fusion->Update(); // the default strategy (AUTO)
  ExpectEveryPointArray(fusion->GetOutput(), std::string("fusion ") + fusion->GetStrategyName(), 9);
  // Decision-only changes keep the normalized maps (their ranges restored), others
  // normalize again; every execution's arrays are checked.
  for (const char* strategy : { "NMCE", "MMI", "NMER", "NMEE", "MILTT", "NMI2", "MCE" })
  {
    fusion->SetStrategyName(strategy);
    fusion->Update();
    ExpectEveryPointArray(fusion->GetOutput(), std::string("fusion ") + strategy, 9);
  }
  fusion->SetCollapseMinA(5);
  fusion->Update();
  ExpectEveryPointArray(fusion->GetOutput(), "fusion MCE, CollapseMinA 5", 9);
  fusion->SetReferenceModel(1);
  fusion->SetStrategyName("NMCE");
  fusion->Update();
  fusion->SetStrategyName("CEMTT");
  fusion->Update();
  ExpectEveryPointArray(fusion->GetOutput(), "fusion CEMTT, reference B", 9);
}

TEST(OutputRanges, FusionOfNonFiniteInputs)
{
  // A: float with NaN, +inf and -inf voxels; B: int16 on another grid, resampled, and of
  // the same array name (renamed in the output).
  InputPair inputs(NonFiniteVolume(24, 0.0, "scalars"), ShortVolume(22, "scalars"));
  int round = 0;
  for (const char* strategy : { "AUTO", "NMER", "MMI", "NMCE" })
  {
    const int foreground = round++ % 2 ? vtkTwoModelAlgorithm::ForegroundAll
                                       : vtkTwoModelAlgorithm::ForegroundAutomatic;
    auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
    fusion->SetStrategyName(strategy);
    fusion->SetForeground(foreground);
    fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
    fusion->Update();
    vtkImageData* out = fusion->GetOutput();
    ExpectEveryPointArray(out,
      std::string("non-finite fusion ") + strategy + (foreground ? ", automatic foreground" : ", all"),
      9);
    // The output does hold NaN (Fused where A is not valid) and A's infinities.
    double range[2], finite[2];
    out->GetPointData()->GetArray("scalars")->GetRange(range, 0);
    out->GetPointData()->GetArray("scalars")->GetFiniteRange(finite, 0);
    EXPECT_TRUE(std::isinf(range[0]) && std::isinf(range[1])) << Pair(range);
    EXPECT_TRUE(std::isfinite(finite[0]) && std::isfinite(finite[1])) << Pair(finite);
  }
  // Both inputs with NaN and infinities, on the same grid (B passed through).
  vtkNew<vtkTrivialProducer> c;
  c->SetOutput(NonFiniteVolume(24, 1.3, "other"));
  auto fusion = ConnectedTo<vtkInformationFusion>(inputs.a->GetOutputPort(), c->GetOutputPort());
  fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
  fusion->Update();
  ExpectEveryPointArray(fusion->GetOutput(), "non-finite fusion, same grid", 9);
  // The default output (AUTO: no map) carries its ranges too.
  fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsUsed);
  fusion->Update();
  ExpectEveryPointArray(fusion->GetOutput(), "non-finite fusion, default maps", 5);
}

namespace
{
/// uint8: a bright ball on a zero background (so the automatic foreground leaves the
/// background out), with a ramp inside.
vtkSmartPointer<vtkImageData> ByteBallVolume(int n, const char* name)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(1.1, 0.9, 1.05);
  image->SetOrigin(-0.5, 0.25, 0.0);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetName(name);
  values->SetNumberOfValues(static_cast<vtkIdType>(n) * n * n);
  const double c = 0.5 * (n - 1);
  for (vtkIdType i = 0; i < values->GetNumberOfValues(); ++i)
  {
    const double x = static_cast<double>(i % n) - c, y = static_cast<double>((i / n) % n) - c,
                 z = static_cast<double>(i / (static_cast<vtkIdType>(n) * n)) - c;
    const bool inside = x * x + y * y + z * z < 0.16 * n * n;
    values->SetValue(i, inside ? static_cast<unsigned char>(60 + (i * 7) % 180) : 0);
  }
  image->GetPointData()->SetScalars(values);
  return image;
}
} // namespace

TEST(OutputRanges, FusionOfIntegerInputsRangesFromTheComposition)
{
  // Integer models take the composition's table path, which finds Fused's, Source's and
  // FusedRedGreen's ranges itself: they must equal VTK's, with and without a background.
  InputPair inputs(ByteBallVolume(26, "a"), ShortVolume(26, "b"));
  for (const char* strategy : { "AUTO", "MCE", "NMER", "MILTT" })
  {
    for (int foreground :
      { vtkTwoModelAlgorithm::ForegroundAutomatic, vtkTwoModelAlgorithm::ForegroundAll })
    {
      auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
      fusion->SetStrategyName(strategy);
      fusion->SetForeground(foreground);
      fusion->SetNumberOfThreads(2);
      fusion->Update();
      ExpectEveryPointArray(fusion->GetOutput(),
        std::string("integer fusion ") + strategy + (foreground ? ", automatic" : ", all"), 5);
    }
  }
}

TEST(OutputRanges, MeasuresAndQuantization)
{
  InputPair inputs(NonFiniteVolume(20, 0.0, "a"), ShortVolume(20, "b"));
  auto measures = ConnectedTo<vtkInformationMeasures>(inputs);
  measures->SetHigherOrder(true);
  measures->Update();
  ExpectEveryPointArray(measures->GetOutput(), "measures", 14);
  measures->SetBins(32);
  measures->Update();
  ExpectEveryPointArray(measures->GetOutput(), "measures, 32 bins", 14);

  vtkNew<vtkMultimodalHeadPhantom> phantom;
  phantom->SetDimensions(32, 32, 24);
  for (vtkAlgorithm* source : std::vector<vtkAlgorithm*>{ inputs.a, phantom })
  {
    vtkNew<vtkIntensityQuantization> quantization;
    quantization->SetInputConnection(source->GetOutputPort());
    quantization->SetBins(64);
    quantization->Update();
    ExpectEveryPointArray(
      vtkImageData::SafeDownCast(quantization->GetOutputDataObject(0)), "quantization", 2);
  }
}

TEST(OutputRanges, Registration)
{
  vtkNew<vtkMultimodalHeadPhantom> phantom;
  phantom->SetDimensions(24, 24, 20);
  vtkNew<vtkMultimodalRegistration> registration;
  registration->SetFixedImageConnection(phantom->GetOutputPort(0));
  registration->SetMovingImageConnection(phantom->GetOutputPort(1));
  registration->SetLevels(1);
  registration->SetIterations(3);
  registration->SetDeterministic(true);
  registration->Update();
  ExpectEveryPointArray(
    vtkImageData::SafeDownCast(registration->GetOutputDataObject(0)), "registration", 1);
}

TEST(OutputRanges, Reader)
{
  const char* dir = std::getenv("INFOFUSION_DATA_DIR");
  const std::string file = std::string(dir ? dir : "") + "/stroke_T1.nii.gz";
  vtkNew<vtkMedicalImageReader> reader;
  if (!dir || !reader->CanReadFile(file.c_str()))
  {
    GTEST_SKIP() << "no " << file;
  }
  reader->SetFileName(file.c_str());
  reader->Update();
  ExpectEveryPointArray(reader->GetOutput(), "reader " + file, 1);
}
