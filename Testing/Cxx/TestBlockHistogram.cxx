// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 4: the triple histogram P3 of 3-voxel blocks (every axis, both directions)
// and its pair marginals P12, P13, P23. Hand cases are worked out in the comments.
#include "BlockHistogram.h"
#include "BlockHistogramTables.h"
#include "HigherOrderReference.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using namespace infofusion;

namespace
{

using reference::makeModel;
using reference::randomBins;

BlockHistogram buildOf(const std::vector<uint16_t>& bins, int n, const GridShape& s)
{
  BlockHistogram h;
  h.build(makeModel(bins, n), s);
  return h;
}

/// The tables of a hand case: the non-zero counts of P3 (both directions) and of its
/// marginals, every other entry 0, and the blocks counted one way.
reference::HigherOrder handTables(std::map<std::array<int, 3>, uint64_t> p3,
  std::map<std::array<int, 2>, uint64_t> p12,
  std::map<std::array<int, 2>, uint64_t> p13,
  std::map<std::array<int, 2>, uint64_t> p23,
  uint64_t blocks)
{
  reference::HigherOrder t;
  t.p3 = std::move(p3);
  t.p12 = std::move(p12);
  t.p13 = std::move(p13);
  t.p23 = std::move(p23);
  t.blocks = blocks;
  t.total = 2 * blocks;
  return t;
}

/// Every P3, P12, P13, P23 entry of the histogram equals the one of `ref` (hand-worked,
/// or the brute-force reference), zeros included when N is small.
void expectTables(const BlockHistogram& h,
  const reference::HigherOrder& ref,
  int n,
  const std::string& what)
{
  ASSERT_EQ(h.total(), ref.total) << what;
  EXPECT_EQ(h.total(), 2 * ref.blocks) << what;
  std::set<std::array<int, 3>> canonical;
  for (const auto& kv : ref.p3)
  {
    const auto& t = kv.first;
    canonical.insert({ std::min(t[0], t[2]), t[1], std::max(t[0], t[2]) });
  }
  EXPECT_EQ(h.distinctTriples(), canonical.size()) << what;
  for (const auto& kv : ref.p3)
  {
    const auto& t = kv.first;
    ASSERT_EQ(h.tripleCount(t[0], t[1], t[2]), kv.second) << what;
  }
  for (const auto& kv : ref.p12)
  {
    ASSERT_EQ(h.pairCount12(kv.first[0], kv.first[1]), kv.second) << what;
  }
  for (const auto& kv : ref.p13)
  {
    ASSERT_EQ(h.pairCount13(kv.first[0], kv.first[1]), kv.second) << what;
  }
  for (const auto& kv : ref.p23)
  {
    ASSERT_EQ(h.pairCount23(kv.first[0], kv.first[1]), kv.second) << what;
  }
  // And nothing where the reference has nothing (all entries when N is small).
  if (n <= 16)
  {
    for (int u = 0; u < n; ++u)
      for (int v = 0; v < n; ++v)
      {
        ASSERT_EQ(h.pairCount12(u, v), ref.P12(u, v)) << what;
        ASSERT_EQ(h.pairCount13(u, v), ref.P13(u, v)) << what;
        ASSERT_EQ(h.pairCount23(u, v), ref.P23(u, v)) << what;
        for (int w = 0; w < n; ++w)
        {
          ASSERT_EQ(h.tripleCount(u, v, w), ref.P3(u, v, w)) << what;
          // P3(u,v,w) = P3(w,v,u): every block is read both ways.
          ASSERT_EQ(h.tripleCount(u, v, w), h.tripleCount(w, v, u)) << what;
        }
      }
  }
}

/// Every entry of the histogram equals the brute-force reference's.
void expectMatchesReference(const BlockHistogram& h,
  const std::vector<uint16_t>& bins,
  const GridShape& s,
  int n,
  const std::string& what)
{
  expectTables(h, reference::computeHigherOrder(bins, s), n, what);
}

/// The histogram's tables as the reference holds them: its non-zero entries over N bins.
reference::HigherOrder tablesOf(const BlockHistogram& h, int n)
{
  reference::HigherOrder t;
  auto keep = [](auto& table, const auto& key, uint64_t count)
  {
    if (count)
    {
      table[key] = count;
    }
  };
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v)
    {
      keep(t.p12, std::array<int, 2>{ u, v }, h.pairCount12(u, v));
      keep(t.p13, std::array<int, 2>{ u, v }, h.pairCount13(u, v));
      keep(t.p23, std::array<int, 2>{ u, v }, h.pairCount23(u, v));
      for (int w = 0; w < n; ++w)
      {
        keep(t.p3, std::array<int, 3>{ u, v, w }, h.tripleCount(u, v, w));
      }
    }
  t.total = h.total();
  t.blocks = h.total() / 2;
  return t;
}

/// The same counts in both histograms (of N bins): total, distinct triples, every pair
/// and triple entry.
void expectSameCounts(const BlockHistogram& h,
  const BlockHistogram& expected,
  int n,
  const std::string& what)
{
  EXPECT_EQ(h.distinctTriples(), expected.distinctTriples()) << what;
  expectTables(h, tablesOf(expected, n), n, what);
}

} // namespace

namespace
{
/// A hand case, N = 2: the bins on the grid, and the tables worked out by hand.
struct HandCase
{
  std::string name;
  std::vector<uint16_t> bins;
  GridShape shape;
  reference::HigherOrder tables;
  uint64_t distinctTriples; // canonical (min(u,w), v, max(u,w))
};

void PrintTo(const HandCase& c, std::ostream* os)
{
  *os << c.name;
}

class BlockHistogramHandCase : public ::testing::TestWithParam<HandCase>
{
};
} // namespace

TEST_P(BlockHistogramHandCase, TablesAreTheHandWorkedOnes)
{
  const HandCase& c = GetParam();
  const BlockHistogram h = buildOf(c.bins, 2, c.shape);
  EXPECT_EQ(h.binCount(), 2);
  expectTables(h, c.tables, 2, c.name + " by hand");
  EXPECT_EQ(h.distinctTriples(), c.distinctTriples);
  expectMatchesReference(h, c.bins, c.shape, 2, c.name + " against the brute force");
}

// The tables as worked out by hand, one line a table (clang-format would split them).
// clang-format off
INSTANTIATE_TEST_SUITE_P(BlockHistogram,
  BlockHistogramHandCase,
  ::testing::Values(
    // Bins 0 1 1 0 1 along x. Blocks (one direction): s0 = (0,1,1), s1 = (1,1,0),
    // s2 = (1,0,1). Read both ways: s0 -> (0,1,1), (1,1,0); s1 -> (1,1,0), (0,1,1);
    // s2 -> (1,0,1) twice. So P3(0,1,1) = 2, P3(1,1,0) = 2, P3(1,0,1) = 2, the rest 0;
    // total 6 = 2 x 3 blocks.
    HandCase{ "FiveVoxels", { 0, 1, 1, 0, 1 }, GridShape{ 5, 1, 1 },
      handTables({ { { 0, 1, 1 }, 2 }, { { 1, 1, 0 }, 2 }, { { 1, 0, 1 }, 2 } },
        // P12(u,v) = sum_w P3(u,v,w): P12(0,1) = P3(0,1,1) = 2, P12(1,0) = P3(1,0,1) = 2,
        // P12(1,1) = P3(1,1,0) = 2, P12(0,0) = 0.
        { { { 0, 1 }, 2 }, { { 1, 0 }, 2 }, { { 1, 1 }, 2 } },
        // P13(u,w) = sum_v P3(u,v,w): P13(0,1) = P3(0,1,1) = 2, P13(1,0) = P3(1,1,0) = 2,
        // P13(1,1) = P3(1,0,1) = 2, P13(0,0) = 0.
        { { { 0, 1 }, 2 }, { { 1, 0 }, 2 }, { { 1, 1 }, 2 } },
        // P23(v,w) = sum_u P3(u,v,w): P23(1,1) = P3(0,1,1) = 2, P23(1,0) = P3(1,1,0) = 2,
        // P23(0,1) = P3(1,0,1) = 2, P23(0,0) = 0.
        { { { 1, 1 }, 2 }, { { 1, 0 }, 2 }, { { 0, 1 }, 2 } }, 3),
      // (0,1,1) stands for (0,1,1) and (1,1,0); (1,0,1).
      2 },
    // Bins 0 0 0 1 0 0 0 along x. Blocks: s0 = (0,0,0), s1 = (0,0,1), s2 = (0,1,0),
    // s3 = (1,0,0), s4 = (0,0,0). Both ways: (0,0,0) 4 times (s0, s4), (0,0,1) twice (s1,
    // s3 reversed), (1,0,0) twice, (0,1,0) twice. Total 10 = 2 x 5 blocks.
    HandCase{ "SevenVoxels", { 0, 0, 0, 1, 0, 0, 0 }, GridShape{ 7, 1, 1 },
      handTables({ { { 0, 0, 0 }, 4 }, { { 0, 0, 1 }, 2 }, { { 1, 0, 0 }, 2 }, { { 0, 1, 0 }, 2 } },
        // P12(0,0) = P3(0,0,0) + P3(0,0,1) = 6; P12(1,0) = P3(1,0,0) = 2;
        // P12(0,1) = P3(0,1,0) = 2; P12(1,1) = 0.
        { { { 0, 0 }, 6 }, { { 1, 0 }, 2 }, { { 0, 1 }, 2 } },
        // P13(0,0) = P3(0,0,0) + P3(0,1,0) = 6; P13(0,1) = P3(0,0,1) = 2; P13(1,0) = 2.
        { { { 0, 0 }, 6 }, { { 0, 1 }, 2 }, { { 1, 0 }, 2 } },
        // P23(0,0) = P3(0,0,0) + P3(1,0,0) = 6; P23(0,1) = P3(0,0,1) = 2;
        // P23(1,0) = P3(0,1,0) = 2.
        { { { 0, 0 }, 6 }, { { 0, 1 }, 2 }, { { 1, 0 }, 2 } }, 5),
      // (0,0,0), (0,0,1) [= (1,0,0)], (0,1,0).
      3 },
    // 3x3 image (rows y = 0, 1, 2):
    //   0 0 1
    //   0 1 1
    //   1 1 1
    // x blocks (rows): (0,0,1), (0,1,1), (1,1,1). y blocks (columns): (0,0,1), (0,1,1),
    // (1,1,1). No z. Both ways: (0,0,1) = 2, (1,0,0) = 2, (0,1,1) = 2, (1,1,0) = 2,
    // (1,1,1) = 4. Total 12 = 2 x 6 blocks.
    HandCase{ "TwoDimensionalImage", { 0, 0, 1, 0, 1, 1, 1, 1, 1 }, GridShape{ 3, 3, 1 },
      handTables({ { { 0, 0, 1 }, 2 }, { { 1, 0, 0 }, 2 }, { { 0, 1, 1 }, 2 }, { { 1, 1, 0 }, 2 },
                   { { 1, 1, 1 }, 4 } },
        // P12: (0,0) = 2, (1,0) = 2, (0,1) = 2, (1,1) = P3(1,1,0) + P3(1,1,1) = 6.
        { { { 0, 0 }, 2 }, { { 1, 0 }, 2 }, { { 0, 1 }, 2 }, { { 1, 1 }, 6 } },
        // P13: (0,1) = P3(0,0,1) + P3(0,1,1) = 4, (1,0) = 4, (1,1) = P3(1,1,1) = 4,
        // (0,0) = 0.
        { { { 0, 1 }, 4 }, { { 1, 0 }, 4 }, { { 1, 1 }, 4 } },
        // P23: (0,0) = P3(1,0,0) = 2, (0,1) = P3(0,0,1) = 2, (1,0) = P3(1,1,0) = 2,
        // (1,1) = P3(0,1,1) + P3(1,1,1) = 6.
        { { { 0, 0 }, 2 }, { { 0, 1 }, 2 }, { { 1, 0 }, 2 }, { { 1, 1 }, 6 } }, 6),
      // (0,0,1) [= (1,0,0)], (0,1,1) [= (1,1,0)], (1,1,1).
      3 }),
  [](const ::testing::TestParamInfo<HandCase>& info) { return info.param.name; });
// clang-format on

TEST(BlockHistogram, LineAlongAnyAxisGivesTheSameTables)
{
  const std::vector<uint16_t> bins = { 0, 0, 0, 1, 0, 0, 0 };
  const BlockHistogram hx = buildOf(bins, 2, GridShape{ 7, 1, 1 });
  EXPECT_EQ(hx.total(), 10u);
  for (const GridShape& s : { GridShape{ 1, 7, 1 }, GridShape{ 1, 1, 7 } })
  {
    expectSameCounts(buildOf(bins, 2, s),
      hx,
      2,
      "line along " + std::string(s.ny == 7 ? "y" : "z") + " against x");
  }
}

TEST(BlockHistogram, VolumesThinnerThanThreeHaveNoBlocksThere)
{
  // 2x2x2: no axis is 3 long, so there is no block at all: every count is 0.
  const BlockHistogram none = buildOf(std::vector<uint16_t>(8, 1), 2, GridShape{ 2, 2, 2 });
  expectTables(none, handTables({}, {}, {}, {}, 0), 2, "2x2x2");
  EXPECT_EQ(none.total(), 0u);
  EXPECT_EQ(none.distinctTriples(), 0u);
  // 2x2x5: only z is long enough: 4 columns x 3 blocks, all (1,1,1), both ways.
  const BlockHistogram zOnly = buildOf(std::vector<uint16_t>(20, 1), 2, GridShape{ 2, 2, 5 });
  EXPECT_EQ(zOnly.total(), 24u);
  EXPECT_EQ(zOnly.tripleCount(1, 1, 1), 24u);
  EXPECT_EQ(zOnly.pairCount12(1, 1), 24u);
  // Empty grid.
  const BlockHistogram empty = buildOf({}, 2, GridShape{ 0, 0, 0 });
  EXPECT_EQ(empty.total(), 0u);
}

TEST(BlockHistogram, InvalidVoxelsBreakBlocks)
{
  // 0 0 0 X 0 0 0: only s0 = (0,0,0) and s4 = (0,0,0) fit; s1, s2, s3 contain voxel 3.
  const std::vector<uint16_t> bins = { 0, 0, 0, kInvalidBin, 0, 0, 0 };
  const BlockHistogram h = buildOf(bins, 2, GridShape{ 7, 1, 1 });
  EXPECT_EQ(h.total(), 4u);
  EXPECT_EQ(h.tripleCount(0, 0, 0), 4u);
  EXPECT_EQ(h.pairCount12(0, 0), 4u);
  EXPECT_EQ(h.pairCount13(0, 0), 4u);
  EXPECT_EQ(h.distinctTriples(), 1u);
  // All invalid: nothing.
  const BlockHistogram none =
    buildOf(std::vector<uint16_t>(27, kInvalidBin), 4, GridShape{ 3, 3, 3 });
  EXPECT_EQ(none.total(), 0u);
}

TEST(BlockHistogram, MatchesBruteForceOnRandomVolume)
{
  const GridShape s{ 17, 13, 11 };
  const std::vector<uint16_t> bins = randomBins(s, 7, 0.05, 1234);
  for (int threads : { 1, 2, 3 })
  {
    setThreadCount(threads);
    const BlockHistogram h = buildOf(bins, 7, s);
    expectMatchesReference(h, bins, s, 7, "17x13x11 N=7, threads " + std::to_string(threads));
    for (int u = 0; u < 7; ++u)
      for (int v = 0; v < 7; ++v)
      {
        // P23(v,w) = P12(w,v) and P13 is symmetric, by P3(u,v,w) = P3(w,v,u).
        EXPECT_EQ(h.pairCount23(v, u), h.pairCount12(u, v));
        EXPECT_EQ(h.pairCount13(u, v), h.pairCount13(v, u));
        for (int w = 0; w < 7; ++w)
        {
          EXPECT_EQ(h.tripleCount(u, v, w), h.tripleCount(w, v, u));
        }
      }
  }
  setThreadCount(0);
}

TEST(BlockHistogram, SparsePairTablesAtLargeBinCounts)
{
  // N > 1024 takes the sparse pair tables; bins near 4095 exercise the top of the 12-bit
  // key fields ((4095, 4095, 4095) packs to all ones).
  const GridShape s{ 9, 8, 7 };
  std::vector<uint16_t> bins = randomBins(s, 40, 0.05, 99);
  for (auto& b : bins)
  {
    if (b != kInvalidBin)
    {
      b = static_cast<uint16_t>(b < 20 ? 4095 - b : b * 97);
    }
  }
  bins[0] = bins[1] = bins[2] = 4095;
  const BlockHistogram h = buildOf(bins, 4096, s);
  EXPECT_GE(h.tripleCount(4095, 4095, 4095), 2u);
  expectMatchesReference(h, bins, s, 4096, "9x8x7 N=4096");
  setThreadCount(2);
  const BlockHistogram h2 = buildOf(bins, 2048 * 2, s);
  expectMatchesReference(h2, bins, s, 4096, "9x8x7 N=4096, 2 threads");
  setThreadCount(0);
}

TEST(BlockHistogram, ThreadCountDoesNotChangeCounts)
{
  const GridShape s{ 40, 30, 50 };
  std::vector<uint16_t> bins = randomBins(s, 12, 0.02, 7);
  // Runs of equal keys, as in real images.
  for (size_t i = 0; i < bins.size() / 2; ++i)
  {
    bins[i] = 3;
  }
  setThreadCount(1);
  const BlockHistogram one = buildOf(bins, 12, s);
  for (int threads : { 2, 3, 5 })
  {
    setThreadCount(threads);
    expectSameCounts(buildOf(bins, 12, s), one, 12, std::to_string(threads) + " threads");
  }
  setThreadCount(0);
}

TEST(BlockHistogram, MemoryFollowsDistinctTriplesNotNCubed)
{
  // A smooth 64^3 ramp at N = 4096 has few distinct triples: the tables must be tiny
  // next to N^3 (68.7 GB as bytes), and proportional to the distinct triples.
  const GridShape s{ 64, 64, 64 };
  std::vector<uint16_t> bins(static_cast<size_t>(s.voxelCount()));
  for (int64_t z = 0; z < 64; ++z)
    for (int64_t y = 0; y < 64; ++y)
      for (int64_t x = 0; x < 64; ++x)
      {
        bins[s.index(x, y, z)] = static_cast<uint16_t>((x + y + z) * 21);
      }
  const BlockHistogram h = buildOf(bins, 4096, s);
  EXPECT_GT(h.distinctTriples(), 100u);
  EXPECT_LT(h.memoryBytes(), uint64_t(4) << 20);
  EXPECT_LT(h.memoryBytes(), 200 * h.distinctTriples() + (uint64_t(64) << 10));
  EXPECT_LT(h.memoryBytes(), uint64_t(4096) * 4096 * 4096 / 1000);
  // Dense pair tables stay small for small N.
  const BlockHistogram h16 = buildOf(std::vector<uint16_t>(bins.size(), 5), 16, s);
  EXPECT_EQ(h16.distinctTriples(), 1u);
  EXPECT_LT(h16.memoryBytes(), uint64_t(256) << 10);
}

TEST(BlockHistogram, RebuildReplacesTheTables)
{
  BlockHistogram h;
  h.build(makeModel({ 0, 0, 0, 1, 0, 0, 0 }, 2), GridShape{ 7, 1, 1 });
  EXPECT_EQ(h.tripleCount(0, 0, 0), 4u);
  h.build(makeModel({ 2, 2, 2, 2 }, 3), GridShape{ 4, 1, 1 });
  EXPECT_EQ(h.binCount(), 3);
  EXPECT_EQ(h.total(), 4u);
  EXPECT_EQ(h.tripleCount(2, 2, 2), 4u);
  EXPECT_EQ(h.tripleCount(0, 0, 0), 0u);
  BlockHistogram moved = std::move(h);
  EXPECT_EQ(moved.tripleCount(2, 2, 2), 4u);
}

TEST(BlockHistogram, QueriesOutsideTheRangeAreZero)
{
  const BlockHistogram unbuilt;
  EXPECT_EQ(unbuilt.binCount(), 0);
  EXPECT_EQ(unbuilt.total(), 0u);
  EXPECT_EQ(unbuilt.tripleCount(0, 0, 0), 0u);
  EXPECT_EQ(unbuilt.pairCount12(0, 0), 0u);
  EXPECT_EQ(unbuilt.memoryBytes(), 0u);
  EXPECT_THROW(unbuilt.tables(), std::logic_error);
  const BlockHistogram h = buildOf({ 1, 1, 1 }, 2, GridShape{ 3, 1, 1 });
  EXPECT_EQ(h.tripleCount(1, 1, 1), 2u);
  EXPECT_EQ(h.tripleCount(2, 1, 1), 0u);
  EXPECT_EQ(h.tripleCount(-1, 1, 1), 0u);
  EXPECT_EQ(h.pairCount12(1, 2), 0u);
  EXPECT_EQ(h.pairCount13(-1, 0), 0u);
}

TEST(BlockHistogram, RejectsBadInput)
{
  BlockHistogram h;
  try
  {
    h.build(makeModel(std::vector<uint16_t>(10, 0), 2), GridShape{ 3, 3, 1 });
    FAIL() << "size mismatch accepted";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("10 voxels"), std::string::npos) << what;
    EXPECT_NE(what.find("3x3x1"), std::string::npos) << what;
  }
  EXPECT_THROW(h.build(makeModel({ 0, 1, 2 }, 2), GridShape{ 3, 1, 1 }), std::invalid_argument);
  EXPECT_THROW(h.build(makeModel({ 0, 0, 0 }, 1), GridShape{ 3, 1, 1 }), std::invalid_argument);
  EXPECT_THROW(h.build(makeModel({ 0, 0, 0 }, 4097), GridShape{ 3, 1, 1 }), std::invalid_argument);
  EXPECT_THROW(h.build(makeModel({}, 2), GridShape{ -1, 1, 0 }), std::invalid_argument);
  EXPECT_EQ(h.binCount(), 0);
}

TEST(BlockHistogramTables, CountsBeyondTheSlotFieldAreKept)
{
  // A triple slot keeps 28 bits of count; more moves to the overflow map, exactly.
  detail::TripleTable t(4);
  const uint64_t key = detail::packTriple(4095, 4095, 4095);
  const uint64_t other = detail::packTriple(0, 0, 0);
  const uint64_t big = detail::TripleTable::kSaturated - 3;
  t.add(key, detail::mixHash(key), big);
  t.add(other, detail::mixHash(other), 1);
  EXPECT_EQ(t.count(key, detail::mixHash(key)), big);
  for (int i = 0; i < 10; ++i)
  {
    t.add(key, detail::mixHash(key), 1);
  }
  EXPECT_EQ(t.count(key, detail::mixHash(key)), big + 10);
  t.add(key, detail::mixHash(key), uint64_t(1) << 40);
  EXPECT_EQ(t.count(key, detail::mixHash(key)), big + 10 + (uint64_t(1) << 40));
  EXPECT_EQ(t.count(other, detail::mixHash(other)), 1u);
  // A new key with a huge first count, and growth with saturated slots in it.
  const uint64_t third = detail::packTriple(1, 2, 3);
  t.add(third, detail::mixHash(third), uint64_t(1) << 33);
  for (uint64_t k = 0; k < 1000; ++k)
  {
    const uint64_t kk = detail::packTriple(k % 7, k / 7, 9);
    t.add(kk, detail::mixHash(kk), 2);
  }
  EXPECT_EQ(t.count(key, detail::mixHash(key)), big + 10 + (uint64_t(1) << 40));
  EXPECT_EQ(t.count(third, detail::mixHash(third)), uint64_t(1) << 33);
  EXPECT_EQ(t.count(other, detail::mixHash(other)), 1u);
  EXPECT_EQ(t.size(), 1003u);
}
