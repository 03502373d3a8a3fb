// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target over the whole VTK-free core path of one fusion:
// quantization -> joint histogram -> channel measures -> block histograms -> higher-order
// measures -> normalization and collapse -> the fusion rule -> composition.
//
// The input picks the grid (0 to 16 voxels per axis), the value type of each model, the
// values (NaN, +-inf, denormals, huge magnitudes, or raw bits), an overlap mask, the bin
// count (legal or not), the strategy (the 20 rule strategies, MCE ... NMI3), the reference,
// the threshold and the
// collapse percentages (legal or not). Illegal input must end in std::invalid_argument;
// anything else (a crash, a sanitizer report, another exception, a hang) is a finding.
// Each input is run at 1 and at 2 threads and the outputs must be bit-identical.
#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "FusionRules.h"
#include "GridShape.h"
#include "HigherOrderMeasures.h"
#include "JointHistogram.h"
#include "Normalization.h"
#include "ParallelFor.h"
#include "Quantization.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

namespace
{
using namespace infofusion;

double SpecialValue(FuzzedDataProvider& in)
{
  static const double kSpecial[] = { 0.0, -0.0, 1.0, -1.0, 0.5, 255.0, -1000.0, 1e-310,
    -4.9e-324, 1.17549435e-38, 1.4e-45, 3.4028234e38, -3.4028234e38, 1.7976931348623157e308,
    -1.7976931348623157e308, 1e300, -1e300, std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
    9007199254740993.0, -9223372036854775808.0, 18446744073709551615.0, 32767.0, -32768.0 };
  return kSpecial[in.ConsumeIntegralInRange<size_t>(0, sizeof(kSpecial) / sizeof(double) - 1)];
}

template <typename T>
std::vector<T> Values(FuzzedDataProvider& in, int64_t count)
{
  std::vector<T> values(static_cast<size_t>(count));
  const int mode = in.ConsumeIntegralInRange<int>(0, 3);
  for (auto& v : values)
  {
    if (mode == 0 || (mode == 3 && in.ConsumeBool()))
    {
      // Raw bits (any float bit pattern: NaN payloads, denormals, infinities).
      T raw{};
      for (size_t b = 0; b < sizeof(T); ++b)
      {
        const uint8_t byte = in.ConsumeIntegral<uint8_t>();
        std::memcpy(reinterpret_cast<unsigned char*>(&raw) + b, &byte, 1);
      }
      v = raw;
    }
    else if (mode == 1)
    {
      v = static_cast<T>(in.ConsumeIntegralInRange<int>(0, 7)); // few levels: ties, constants
    }
    else
    {
      const double d = SpecialValue(in);
      if constexpr (std::numeric_limits<T>::is_integer)
      {
        // Only values the type holds (a float-to-int conversion out of range is UB).
        if (std::isfinite(d) && d >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
          d < static_cast<double>(std::numeric_limits<T>::max()))
        {
          v = static_cast<T>(d);
        }
        else
        {
          v = d < 0 ? std::numeric_limits<T>::lowest() : std::numeric_limits<T>::max();
        }
      }
      else
      {
        v = static_cast<T>(d);
      }
    }
  }
  return values;
}

/// One model's values, type-erased enough for quantize and composeFused.
struct Model
{
  int type = 0; // 0 float, 1 double, 2 int16, 3 uint8, 4 uint64
  std::vector<float> f;
  std::vector<double> d;
  std::vector<int16_t> s;
  std::vector<uint8_t> u;
  std::vector<uint64_t> l;

  void fill(FuzzedDataProvider& in, int64_t count)
  {
    type = in.ConsumeIntegralInRange<int>(0, 4);
    switch (type)
    {
      case 0: f = Values<float>(in, count); break;
      case 1: d = Values<double>(in, count); break;
      case 2: s = Values<int16_t>(in, count); break;
      case 3: u = Values<uint8_t>(in, count); break;
      default: l = Values<uint64_t>(in, count); break;
    }
  }
  template <typename F>
  void visit(F&& f_) const
  {
    switch (type)
    {
      case 0: f_(f.data()); break;
      case 1: f_(d.data()); break;
      case 2: f_(s.data()); break;
      case 3: f_(u.data()); break;
      default: f_(l.data()); break;
    }
  }
};

struct Result
{
  std::vector<uint16_t> binsA, binsB;
  std::vector<float> maps; // CE, MI, ER, EE of both, then normalized, fused
  std::vector<uint8_t> source, redGreen;
  std::vector<double> globals;
  bool refused = false;
};

struct Case
{
  GridShape shape;
  Model a, b;
  std::vector<uint8_t> overlap;
  bool useOverlap = false;
  int bins = 256;
  FusionParameters parameters;
  double collapse[4] = { 0, 0, 0, 0 };
};

void Append(std::vector<float>& to, const std::vector<float>& from)
{
  to.insert(to.end(), from.begin(), from.end());
}

/// Among one model's maps, the one of measure m.
const std::vector<float>& MapOf(Measure m,
  const std::vector<float>& ce,
  const std::vector<float>& mi,
  const std::vector<float>& er,
  const std::vector<float>& ee,
  const std::vector<float>& i2,
  const std::vector<float>& i3)
{
  switch (m)
  {
    case Measure::ConditionalEntropy:
      return ce;
    case Measure::MutualInformation:
      return mi;
    case Measure::EntropyRate:
      return er;
    case Measure::SpecificInformation2:
      return i2;
    case Measure::SpecificInformation3:
      return i3;
    case Measure::ErasureEntropy:
    default:
      return ee;
  }
}

Result Run(const Case& c)
{
  Result r;
  const int64_t n = c.shape.voxelCount();
  const uint8_t* overlap = c.useOverlap ? c.overlap.data() : nullptr;
  try
  {
    QuantizedModel qa, qb;
    c.a.visit([&](const auto* values) { quantize(values, overlap, n, c.bins, qa); });
    c.b.visit([&](const auto* values) { quantize(values, overlap, n, c.bins, qb); });
    if (qa.bins.size() != static_cast<size_t>(n) || qb.bins.size() != static_cast<size_t>(n) ||
      qa.binCount != c.bins || qb.binCount != c.bins)
    {
      std::fprintf(stderr, "quantize returned %zu/%zu bins of %d/%d\n", qa.bins.size(),
        qb.bins.size(), qa.binCount, qb.binCount);
      std::abort();
    }
    for (int64_t v = 0; v < n; ++v)
    {
      if ((qa.bins[v] != kInvalidBin && qa.bins[v] >= c.bins) ||
        (qb.bins[v] != kInvalidBin && qb.bins[v] >= c.bins))
      {
        std::fprintf(stderr, "bin out of range at voxel %lld\n", static_cast<long long>(v));
        std::abort();
      }
    }
    r.binsA = qa.bins;
    r.binsB = qb.bins;

    std::vector<float> ceA(n), ceB(n), miA(n), miB(n), erA(n), erB(n), eeA(n), eeB(n);
    std::vector<float> i2A(n), i2B(n), i3A(n), i3B(n);
    bool channel = true;
    try
    {
      JointHistogram joint;
      computeJointHistogram(qa, qb, joint);
      ChannelMeasures measures;
      computeChannelMeasures(joint, measures);
      mapChannelMeasuresToVoxels(qa, qb, measures, ceA.data(), ceB.data(), miA.data(), miB.data());
      computeSpecificInformations(joint, measures);
      mapSpecificInformationsToVoxels(
        qa, qb, measures, i2A.data(), i2B.data(), i3A.data(), i3B.data());
      r.globals.insert(r.globals.end(), { measures.entropyA, measures.entropyB,
        measures.jointEntropy, measures.mutualInformation });
    }
    catch (const std::invalid_argument&)
    {
      channel = false; // no voxel valid in both: the channel is refused, the blocks still run
    }
    HigherOrderGlobals ga, gb;
    {
      BlockHistogram histogram;
      histogram.build(qa, c.shape);
      computeHigherOrderMaps(qa, c.shape, histogram, erA.data(), eeA.data(), &ga);
    }
    {
      BlockHistogram histogram;
      histogram.build(qb, c.shape);
      computeHigherOrderMaps(qb, c.shape, histogram, erB.data(), eeB.data(), &gb);
    }
    r.globals.insert(
      r.globals.end(), { ga.entropyRate, ga.erasureEntropy, gb.entropyRate, gb.erasureEntropy });
    if (!channel)
    {
      r.refused = true;
      r.maps = erA;
      Append(r.maps, erB);
      Append(r.maps, eeA);
      Append(r.maps, eeB);
      return r;
    }

    const FusionStrategy s = c.parameters.strategy;
    const Measure m = measureOf(s);
    const std::vector<float>& rawA = MapOf(m, ceA, miA, erA, eeA, i2A, i3A);
    const std::vector<float>& rawB = MapOf(m, ceB, miB, erB, eeB, i2B, i3B);
    std::vector<float> normA(n), normB(n), fused(n);
    normalizeAndCollapse(rawA.data(), n, c.collapse[0], c.collapse[1], normA.data());
    normalizeAndCollapse(rawB.data(), n, c.collapse[2], c.collapse[3], normB.data());
    for (int64_t v = 0; v < n; ++v)
    {
      if (!std::isnan(normA[v]) && !(normA[v] >= 0.0f && normA[v] <= 1.0f))
      {
        std::fprintf(stderr, "normalized value %g outside [0, 1]\n", normA[v]);
        std::abort();
      }
    }
    r.source.resize(n);
    r.redGreen.resize(3 * n);
    const bool normalized = isNormalized(s);
    decideSource(c.parameters, normalized ? normA.data() : rawA.data(),
      normalized ? normB.data() : rawB.data(), qa, qb, r.source.data());
    c.a.visit([&](const auto* va) {
      c.b.visit([&](const auto* vb) {
        composeFused(va, vb, qa, qb, r.source.data(), n, fused.data(), r.redGreen.data());
      });
    });
    for (int64_t v = 0; v < n; ++v)
    {
      if (r.source[v] > 1 || (!std::isnan(fused[v]) && !(fused[v] >= 0.0f && fused[v] <= 1.0f)))
      {
        std::fprintf(stderr, "source %d / fused %g out of range\n", r.source[v], fused[v]);
        std::abort();
      }
    }
    for (const auto* map : { &ceA,
           &ceB,
           &miA,
           &miB,
           &i2A,
           &i2B,
           &i3A,
           &i3B,
           &erA,
           &erB,
           &eeA,
           &eeB,
           &normA,
           &normB,
           &fused })
    {
      Append(r.maps, *map);
    }
  }
  catch (const std::invalid_argument&)
  {
    r.refused = true; // illegal input: refused with an exception, as it must be
  }
  return r;
}

bool SameBits(const Result& x, const Result& y)
{
  auto same = [](const auto& p, const auto& q) {
    return p.size() == q.size() &&
      (p.empty() || std::memcmp(p.data(), q.data(), p.size() * sizeof(p[0])) == 0);
  };
  return x.refused == y.refused && same(x.binsA, y.binsA) && same(x.binsB, y.binsB) &&
    same(x.maps, y.maps) && same(x.source, y.source) && same(x.redGreen, y.redGreen) &&
    same(x.globals, y.globals);
}

double Percent(FuzzedDataProvider& in)
{
  switch (in.ConsumeIntegralInRange<int>(0, 7))
  {
    case 0: return 0.0;
    case 1: return 100.0;
    case 2: return -1.0;                                     // illegal
    case 3: return 100.5;                                    // illegal
    case 4: return std::numeric_limits<double>::quiet_NaN(); // illegal
    default: return in.ConsumeFloatingPointInRange<double>(0.0, 100.0);
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  FuzzedDataProvider in(data, size);
  Case c;
  c.shape.nx = in.ConsumeIntegralInRange<int>(0, 16);
  c.shape.ny = in.ConsumeIntegralInRange<int>(0, 16);
  c.shape.nz = in.ConsumeIntegralInRange<int>(0, 16);
  // 4096 bins is rare: its 16 M-entry joint histogram takes about a second under ASan.
  switch (in.ConsumeIntegralInRange<int>(0, 31))
  {
    case 0: c.bins = in.ConsumeIntegralInRange<int>(-5, 1); break;                   // illegal
    case 1: c.bins = in.ConsumeIntegralInRange<int>(kMaxBins + 1, kMaxBins + 3); break; // illegal
    case 2: c.bins = std::numeric_limits<int>::min() + in.ConsumeIntegralInRange<int>(0, 1); break;
    case 3: c.bins = kMaxBins; break;
    case 4: c.bins = in.ConsumeIntegralInRange<int>(kMinBins, kMaxBins); break;
    default: c.bins = in.ConsumeIntegralInRange<int>(kMinBins, 300); break;
  }
  // AUTO (decided apart, by decideAutoSource) is not one of the rules driven here.
  c.parameters.strategy =
    strategyFromIndex(in.ConsumeIntegralInRange<int>(0, static_cast<int>(FusionStrategy::NMI3)));
  c.parameters.reference = in.ConsumeBool() ? infofusion::Model::B : infofusion::Model::A;
  switch (in.ConsumeIntegralInRange<int>(0, 4))
  {
    case 0: c.parameters.threshold = std::numeric_limits<double>::quiet_NaN(); break; // illegal
    case 1: c.parameters.threshold = std::numeric_limits<double>::infinity(); break;
    default: c.parameters.threshold = in.ConsumeFloatingPointInRange<double>(-1.0, 13.0); break;
  }
  for (double& p : c.collapse)
  {
    p = Percent(in);
  }
  const int64_t n = c.shape.voxelCount();
  c.useOverlap = in.ConsumeBool();
  if (c.useOverlap)
  {
    c.overlap.resize(static_cast<size_t>(n));
    const int density = in.ConsumeIntegralInRange<int>(0, 3); // 0: none overlaps
    for (auto& o : c.overlap)
    {
      o = density == 3 ? 1 : (in.ConsumeIntegralInRange<int>(0, 2) < density ? 1 : 0);
    }
  }
  c.a.fill(in, n);
  c.b.fill(in, n);

  setThreadCount(1);
  const Result one = Run(c);
  setThreadCount(2);
  const Result two = Run(c);
  setThreadCount(0);
  if (!SameBits(one, two))
  {
    std::fprintf(stderr, "1 and 2 threads differ (%lld x %lld x %lld, %d bins, %s)\n",
      static_cast<long long>(c.shape.nx), static_cast<long long>(c.shape.ny),
      static_cast<long long>(c.shape.nz), c.bins, strategyName(c.parameters.strategy));
    std::abort();
  }
  return 0;
}
