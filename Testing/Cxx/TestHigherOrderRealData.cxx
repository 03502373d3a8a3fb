// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 4 on real volumes (../shared/data, see its README.md): a slab against the
// brute-force oracle, bit-identical maps and globals for any thread count, and N = 4096 on
// a real CT within a small memory budget. Reads NIfTI through ITK in the test only, and
// quantizes with the SPEC section 2 formula written out here.
#include "BlockHistogram.h"
#include "HigherOrderMeasures.h"
#include "HigherOrderReference.h"
#include "ParallelFor.h"

#include "RealDataVolume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace infofusion;

namespace
{

using Volume = RealDataVolume;

const Volume& load(const std::string& name)
{
  return loadRealData(name);
}

/// SPEC section 2: bin(v) = min(N-1, floor((v - lo) / (hi - lo) * N)) over the finite
/// voxels' range; non-finite voxels are invalid.
QuantizedModel quantizeSpec(const std::vector<float>& values, int n)
{
  QuantizedModel m;
  m.binCount = n;
  double lo = 0, hi = 0;
  bool any = false;
  for (float v : values)
  {
    if (std::isfinite(v))
    {
      lo = any ? std::min(lo, double(v)) : v;
      hi = any ? std::max(hi, double(v)) : v;
      any = true;
    }
  }
  m.lo = lo;
  m.hi = hi;
  m.bins.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i)
  {
    const float v = values[i];
    if (!std::isfinite(v))
    {
      m.bins[i] = kInvalidBin;
      continue;
    }
    ++m.validCount;
    m.bins[i] = lo == hi
      ? 0
      : static_cast<uint16_t>(std::min<double>(n - 1, std::floor((v - lo) / (hi - lo) * n)));
  }
  return m;
}

struct Result
{
  std::vector<float> er, ee;
  HigherOrderGlobals globals;
  uint64_t distinct = 0, memory = 0;
};

Result measure(const QuantizedModel& m, const GridShape& s)
{
  BlockHistogram h;
  h.build(m, s);
  Result r;
  r.er.resize(m.bins.size());
  r.ee.resize(m.bins.size());
  computeHigherOrderMaps(m, s, h, r.er.data(), r.ee.data(), &r.globals);
  r.distinct = h.distinctTriples();
  r.memory = h.memoryBytes();
  return r;
}

} // namespace

TEST(HigherOrderRealData, SlabMatchesBruteForceAt256Bins)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz");
  const Volume& t1 = load("stroke_T1.nii.gz");
  ASSERT_EQ(t1.shape.nx, 124);
  ASSERT_EQ(t1.shape.ny, 160);
  ASSERT_EQ(t1.shape.nz, 140);
  const QuantizedModel full = quantizeSpec(t1.values, 256);
  // Planes 64..75: the middle of the brain, with background around it.
  const int64_t z0 = 64, nz = 12;
  const GridShape s{ t1.shape.nx, t1.shape.ny, nz };
  QuantizedModel slab = full;
  slab.bins.assign(full.bins.begin() + t1.shape.index(0, 0, z0),
    full.bins.begin() + t1.shape.index(0, 0, z0 + nz));
  slab.validCount = static_cast<int64_t>(slab.bins.size());
  const reference::HigherOrder ref = reference::computeHigherOrder(slab.bins, s);
  ASSERT_GT(ref.p3.size(), 10000u) << "a slab with real variety";
  for (int threads : { 1, 2 })
  {
    setThreadCount(threads);
    BlockHistogram h;
    h.build(slab, s);
    EXPECT_EQ(h.total(), ref.total);
    for (const auto& kv : ref.p3)
    {
      ASSERT_EQ(h.tripleCount(kv.first[0], kv.first[1], kv.first[2]), kv.second);
    }
    for (const auto& kv : ref.p13)
    {
      ASSERT_EQ(h.pairCount13(kv.first[0], kv.first[1]), kv.second);
    }
    std::vector<float> er(slab.bins.size()), ee(slab.bins.size());
    HigherOrderGlobals g;
    computeHigherOrderMaps(slab, s, h, er.data(), ee.data(), &g);
    EXPECT_TRUE(reference::sameBits(er, ref.er)) << threads;
    EXPECT_TRUE(reference::sameBits(ee, ref.ee)) << threads;
    EXPECT_NEAR(g.entropyRate, ref.entropyRate, 1e-9);
    EXPECT_NEAR(g.erasureEntropy, ref.erasureEntropy, 1e-9);
    EXPECT_GT(g.entropyRate, 0.5);
    EXPECT_GT(g.erasureEntropy, g.entropyRate);
  }
  setThreadCount(0);
}

TEST(HigherOrderRealData, OneAndTwoThreadsAreBitIdentical)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz");
  const Volume& t1 = load("stroke_T1.nii.gz");
  for (int bins : { 16, 256 })
  {
    const QuantizedModel m = quantizeSpec(t1.values, bins);
    setThreadCount(1);
    const Result one = measure(m, t1.shape);
    for (int threads : { 2, 3 })
    {
      setThreadCount(threads);
      const Result r = measure(m, t1.shape);
      EXPECT_TRUE(reference::sameBits(r.er, one.er)) << bins << " bins, " << threads;
      EXPECT_TRUE(reference::sameBits(r.ee, one.ee)) << bins << " bins, " << threads;
      EXPECT_EQ(std::memcmp(&r.globals.entropyRate, &one.globals.entropyRate, sizeof(double)), 0);
      EXPECT_EQ(
        std::memcmp(&r.globals.erasureEntropy, &one.globals.erasureEntropy, sizeof(double)), 0);
      EXPECT_EQ(r.globals.blocks, one.globals.blocks);
      EXPECT_EQ(r.distinct, one.distinct);
    }
    // Every voxel of this fully valid volume has a block; all values are >= 0 bits.
    int64_t finite = 0;
    for (size_t i = 0; i < one.er.size(); ++i)
    {
      ASSERT_TRUE(std::isfinite(one.er[i])) << i;
      ASSERT_GE(one.er[i], 0.0f);
      if (std::isfinite(one.ee[i]))
      {
        ASSERT_GE(one.ee[i], 0.0f);
        ++finite;
      }
    }
    // A voxel has a centred block unless it sits on the two end faces of every axis.
    EXPECT_EQ(finite, t1.shape.voxelCount() - 8) << "only the 8 corner voxels lack a centred block";
    EXPECT_GT(one.globals.entropyRate, 0.1);
    EXPECT_LT(one.globals.entropyRate, std::log2(double(bins)));
  }
  setThreadCount(0);
}

TEST(HigherOrderRealData, FourThousandBinsOnARealCT)
{
  INFOFUSION_REQUIRE_REAL_DATA("invesalius_cranium_CT.nii.gz");
  // The CT spans -1024..2986 HU, so 4096 bins keep nearly every distinct value apart.
  const Volume& ct = load("invesalius_cranium_CT.nii.gz");
  ASSERT_EQ(ct.shape.voxelCount(), 256 * 256 * 108);
  const QuantizedModel m = quantizeSpec(ct.values, 4096);
  BlockHistogram h;
  h.build(m, ct.shape);
  EXPECT_EQ(h.binCount(), 4096);
  EXPECT_GT(h.distinctTriples(), 100000u);
  // Proportional to the distinct triples (about 45 to 90 bytes each, plus the sparse pair
  // tables) and nowhere near the 68.7 GB of a dense 4096^3 byte table.
  EXPECT_LT(h.memoryBytes(), 128 * h.distinctTriples() + (uint64_t(64) << 20));
  EXPECT_LT(h.memoryBytes(), uint64_t(4096) * 4096 * 4096 / 32);
  std::vector<float> er(m.bins.size()), ee(m.bins.size());
  HigherOrderGlobals g;
  computeHigherOrderMaps(m, ct.shape, h, er.data(), ee.data(), &g);
  EXPECT_GT(g.entropyRate, 0.5);
  EXPECT_GT(g.erasureEntropy, 0.5);
  EXPECT_EQ(g.blocks, h.total() / 2);
  int64_t finite = 0;
  for (size_t i = 0; i < er.size(); ++i)
  {
    finite += std::isfinite(er[i]);
    ASSERT_FALSE(er[i] < 0.0f) << i;
    ASSERT_FALSE(ee[i] < 0.0f) << i;
  }
  EXPECT_EQ(finite, ct.shape.voxelCount());
  // Symmetry on the sparse tables.
  const int64_t mid = ct.shape.index(128, 128, 54);
  const int u = m.bins[mid - 1], v = m.bins[mid], w = m.bins[mid + 1];
  EXPECT_GE(h.tripleCount(u, v, w), 1u);
  EXPECT_EQ(h.tripleCount(u, v, w), h.tripleCount(w, v, u));
  EXPECT_EQ(h.pairCount23(v, w), h.pairCount12(w, v));
}
