// SPDX-License-Identifier: BSD-3-Clause
// The core's distributed paths (Reduction.h) against the serial ones: "ranks" are threads
// of this process, each holding a slab of the grid plus the ghost voxels it reads, joined
// by an in-process Reduction. Every result must equal the serial one bit for bit.
#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "HigherOrderMeasures.h"
#include "JointHistogram.h"
#include "Normalization.h"
#include "Quantization.h"
#include "Reduction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <condition_variable>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace infofusion;

namespace
{

/// The collective state the simulated ranks share: each call deposits every rank's data,
/// waits for all, and reads the combination.
class Exchange
{
public:
  explicit Exchange(int ranks)
    : ranks_(ranks)
    , deposits_(ranks)
  {
  }

  std::vector<std::vector<uint64_t>> allDeposits(int rank, std::vector<uint64_t> mine)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const uint64_t round = round_;
    deposits_[rank] = std::move(mine);
    if (++arrived_ == ranks_)
    {
      snapshot_ = deposits_;
      arrived_ = 0;
      ++round_;
      ready_.notify_all();
    }
    else
    {
      ready_.wait(lock, [&] { return round_ != round; });
    }
    return snapshot_;
  }

private:
  int ranks_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::vector<uint64_t>> deposits_, snapshot_;
  int arrived_ = 0;
  uint64_t round_ = 0;
};

class ThreadReduction final : public Reduction
{
public:
  ThreadReduction(Exchange& exchange, int rank, int ranks)
    : exchange_(exchange)
    , rank_(rank)
    , ranks_(ranks)
  {
  }
  int processCount() const override { return ranks_; }
  int processIndex() const override { return rank_; }
  void sum(uint64_t* values, int64_t count) override
  {
    const auto all = exchange_.allDeposits(rank_, std::vector<uint64_t>(values, values + count));
    std::fill(values, values + count, 0);
    for (const auto& d : all)
    {
      for (int64_t i = 0; i < count; ++i)
      {
        values[i] += d[i];
      }
    }
  }
  void minimum(double* values, int64_t count) override { combine(values, count, true); }
  void maximum(double* values, int64_t count) override { combine(values, count, false); }
  std::vector<uint64_t> gather(const std::vector<uint64_t>& local) override
  {
    std::vector<uint64_t> out;
    for (const auto& d : exchange_.allDeposits(rank_, local))
    {
      out.insert(out.end(), d.begin(), d.end());
    }
    return out;
  }

private:
  void combine(double* values, int64_t count, bool takeMin)
  {
    std::vector<uint64_t> bits(count);
    std::memcpy(bits.data(), values, count * sizeof(double));
    const auto all = exchange_.allDeposits(rank_, bits);
    for (int64_t i = 0; i < count; ++i)
    {
      for (const auto& d : all)
      {
        double v;
        std::memcpy(&v, &d[i], sizeof v);
        values[i] = takeMin ? std::min(values[i], v) : std::max(values[i], v);
      }
    }
  }
  Exchange& exchange_;
  int rank_, ranks_;
};

/// Runs body(rank, reduction) on `ranks` threads at once.
void runRanks(int ranks, const std::function<void(int, Reduction&)>& body)
{
  Exchange exchange(ranks);
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> errors(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        ThreadReduction reduction(exchange, r, ranks);
        try
        {
          body(r, reduction);
        }
        catch (...)
        {
          errors[r] = std::current_exception();
        }
      });
  }
  for (auto& t : threads)
  {
    t.join();
  }
  for (auto& e : errors)
  {
    if (e)
    {
      std::rethrow_exception(e);
    }
  }
}

/// Rank r owns the z slab [owned0, owned1) and holds [held0, held1) (2 ghost planes).
struct Slab
{
  int64_t owned0, owned1, held0, held1;
};

std::vector<Slab> slabs(int64_t nz, int ranks, int ghost)
{
  std::vector<Slab> out;
  for (int r = 0; r < ranks; ++r)
  {
    Slab s;
    s.owned0 = nz * r / ranks;
    s.owned1 = nz * (r + 1) / ranks;
    s.held0 = s.owned1 > s.owned0 ? std::max<int64_t>(0, s.owned0 - ghost) : 0;
    s.held1 = s.owned1 > s.owned0 ? std::min<int64_t>(nz, s.owned1 + ghost) : 0;
    out.push_back(s);
  }
  return out;
}

template <typename T>
std::vector<T> planes(const std::vector<T>& values, const GridShape& shape, int64_t z0, int64_t z1)
{
  const int64_t plane = shape.nx * shape.ny;
  return std::vector<T>(values.begin() + z0 * plane, values.begin() + z1 * plane);
}

QuantizedModel randomModel(const GridShape& shape, int bins, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 3 * bins);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> v(shape.voxelCount());
  for (auto& x : v)
  {
    // Smooth-ish values with repeats (as in images), and 5% invalid voxels.
    x = unit(rng) < 0.05 ? std::numeric_limits<float>::quiet_NaN()
                         : static_cast<float>(value(rng) / 3);
  }
  QuantizedModel m;
  quantize(v.data(), nullptr, shape.voxelCount(), bins, m);
  return m;
}

bool sameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST(DistributedMeasures, BlockHistogramAndMapsEqualTheSerialOnes)
{
  const GridShape shape{ 13, 11, 17 };
  const int bins = 7;
  const QuantizedModel model = randomModel(shape, bins, 5u);
  BlockHistogram serial;
  serial.build(model, shape);
  std::vector<float> erSerial(shape.voxelCount()), eeSerial(shape.voxelCount());
  HigherOrderGlobals globalsSerial;
  computeHigherOrderMaps(model, shape, serial, erSerial.data(), eeSerial.data(), &globalsSerial);

  for (int ranks : { 2, 3, 5 })
  {
    const std::vector<Slab> parts = slabs(shape.nz, ranks, 2);
    std::vector<std::vector<float>> er(ranks), ee(ranks);
    std::vector<HigherOrderGlobals> globals(ranks);
    std::vector<uint64_t> totals(ranks), distinct(ranks);
    std::vector<std::vector<uint64_t>> samples(ranks);
    runRanks(ranks,
      [&](int r, Reduction& reduction)
      {
        const Slab& s = parts[r];
        const GridShape local{ shape.nx, shape.ny, s.held1 - s.held0 };
        QuantizedModel piece = model;
        piece.bins = planes(model.bins, shape, s.held0, s.held1);
        const CountRegion owned{ 0, shape.nx, 0, shape.ny, s.owned0 - s.held0,
          s.owned1 - s.held0 };
        BlockHistogram h;
        h.build(piece, local, owned, &reduction);
        totals[r] = h.total();
        distinct[r] = h.distinctTriples();
        for (int u = 0; u < bins; ++u)
        {
          for (int v = 0; v < bins; ++v)
          {
            samples[r].push_back(h.pairCount12(u, v));
            samples[r].push_back(h.pairCount13(u, v));
            for (int w = 0; w < bins; ++w)
            {
              samples[r].push_back(h.tripleCount(u, v, w));
            }
          }
        }
        er[r].resize(local.voxelCount());
        ee[r].resize(local.voxelCount());
        computeHigherOrderMaps(piece, local, h, er[r].data(), ee[r].data(), &globals[r]);
      });
    std::vector<uint64_t> expected;
    for (int u = 0; u < bins; ++u)
    {
      for (int v = 0; v < bins; ++v)
      {
        expected.push_back(serial.pairCount12(u, v));
        expected.push_back(serial.pairCount13(u, v));
        for (int w = 0; w < bins; ++w)
        {
          expected.push_back(serial.tripleCount(u, v, w));
        }
      }
    }
    for (int r = 0; r < ranks; ++r)
    {
      SCOPED_TRACE("rank " + std::to_string(r) + " of " + std::to_string(ranks));
      EXPECT_EQ(totals[r], serial.total());
      EXPECT_EQ(distinct[r], serial.distinctTriples());
      EXPECT_EQ(samples[r], expected);
      EXPECT_EQ(globals[r].entropyRate, globalsSerial.entropyRate);
      EXPECT_EQ(globals[r].erasureEntropy, globalsSerial.erasureEntropy);
      const Slab& s = parts[r];
      const int64_t plane = shape.nx * shape.ny;
      int64_t mismatches = 0;
      for (int64_t z = s.owned0; z < s.owned1; ++z)
      {
        for (int64_t i = 0; i < plane; ++i)
        {
          const int64_t g = z * plane + i, l = (z - s.held0) * plane + i;
          mismatches += !sameBits(er[r][l], erSerial[g]) || !sameBits(ee[r][l], eeSerial[g]);
        }
      }
      EXPECT_EQ(mismatches, 0) << "voxels whose ER or EE differ from the serial map";
    }
  }
}

TEST(DistributedMeasures, ChannelAndSpecificInformationMapsEqualTheSerialOnes)
{
  // As vtkFusionMeasureCache does: each rank counts the joint histogram of the voxels it
  // owns, the counts are summed over the ranks, and every rank makes the per-bin tables
  // (CE, MI, I2, I3) from the sum and maps them on the voxels it holds.
  const GridShape shape{ 13, 11, 17 };
  const int bins = 9;
  const QuantizedModel a = randomModel(shape, bins, 21u);
  const QuantizedModel b = randomModel(shape, bins, 22u);
  JointHistogram joint;
  computeJointHistogram(a, b, joint);
  ChannelMeasures serial;
  computeChannelMeasures(joint, serial);
  computeSpecificInformations(joint, serial);
  const int64_t n = shape.voxelCount();
  std::vector<float> serialMaps(8 * n);
  mapChannelMeasuresToVoxels(
    a, b, serial, &serialMaps[0], &serialMaps[n], &serialMaps[2 * n], &serialMaps[3 * n]);
  mapSpecificInformationsToVoxels(
    a, b, serial, &serialMaps[4 * n], &serialMaps[5 * n], &serialMaps[6 * n], &serialMaps[7 * n]);
  for (int ranks : { 2, 3, 5 })
  {
    const std::vector<Slab> parts = slabs(shape.nz, ranks, 2);
    std::vector<ChannelMeasures> tables(ranks);
    std::vector<std::vector<float>> maps(ranks);
    runRanks(ranks,
      [&](int r, Reduction& reduction)
      {
        const Slab& s = parts[r];
        QuantizedModel ownedA = a, ownedB = b, heldA = a, heldB = b;
        ownedA.bins = planes(a.bins, shape, s.owned0, s.owned1);
        ownedB.bins = planes(b.bins, shape, s.owned0, s.owned1);
        heldA.bins = planes(a.bins, shape, s.held0, s.held1);
        heldB.bins = planes(b.bins, shape, s.held0, s.held1);
        JointHistogram h;
        computeJointHistogram(ownedA, ownedB, h);
        h.counts.resize(static_cast<size_t>(h.binsA) * h.binsB, 0);
        reduction.sum(h.counts.data(), static_cast<int64_t>(h.counts.size()));
        reduction.sum(&h.total, 1);
        computeChannelMeasures(h, tables[r]);
        computeSpecificInformations(h, tables[r]);
        const int64_t m = static_cast<int64_t>(heldA.bins.size());
        maps[r].resize(8 * m);
        mapChannelMeasuresToVoxels(
          heldA, heldB, tables[r], &maps[r][0], &maps[r][m], &maps[r][2 * m], &maps[r][3 * m]);
        mapSpecificInformationsToVoxels(heldA,
          heldB,
          tables[r],
          &maps[r][4 * m],
          &maps[r][5 * m],
          &maps[r][6 * m],
          &maps[r][7 * m]);
      });
    for (int r = 0; r < ranks; ++r)
    {
      SCOPED_TRACE("rank " + std::to_string(r) + " of " + std::to_string(ranks));
      const ChannelMeasures& t = tables[r];
      auto same = [](const std::vector<double>& x, const std::vector<double>& y)
      { return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * 8) == 0; };
      EXPECT_TRUE(same(t.specificInformation2PerBinA, serial.specificInformation2PerBinA));
      EXPECT_TRUE(same(t.specificInformation3PerBinA, serial.specificInformation3PerBinA));
      EXPECT_TRUE(same(t.specificInformation2PerBinB, serial.specificInformation2PerBinB));
      EXPECT_TRUE(same(t.specificInformation3PerBinB, serial.specificInformation3PerBinB));
      EXPECT_TRUE(same(t.conditionalEntropyPerBinA, serial.conditionalEntropyPerBinA));
      EXPECT_EQ(t.mutualInformation, serial.mutualInformation);
      const Slab& s = parts[r];
      const int64_t plane = shape.nx * shape.ny;
      const int64_t m = static_cast<int64_t>(maps[r].size() / 8);
      int64_t mismatches = 0;
      for (int k = 0; k < 8; ++k)
      {
        for (int64_t z = s.held0; z < s.held1; ++z)
        {
          for (int64_t i = 0; i < plane; ++i)
          {
            mismatches += !sameBits(
              maps[r][k * m + (z - s.held0) * plane + i], serialMaps[k * n + z * plane + i]);
          }
        }
      }
      EXPECT_EQ(mismatches, 0) << "voxels whose CE, MI, I2 or I3 differ from the serial map";
    }
  }
}

TEST(DistributedMeasures, CountingOnlyTheOwnedRegionIsNeeded)
{
  // Negative control: without the exchange each rank's tables miss the others' blocks.
  const GridShape shape{ 9, 8, 12 };
  const QuantizedModel model = randomModel(shape, 5, 9u);
  BlockHistogram serial;
  serial.build(model, shape);
  const std::vector<Slab> parts = slabs(shape.nz, 2, 2);
  const Slab& s = parts[0];
  const GridShape local{ shape.nx, shape.ny, s.held1 - s.held0 };
  QuantizedModel piece = model;
  piece.bins = planes(model.bins, shape, s.held0, s.held1);
  BlockHistogram alone;
  alone.build(piece, local, CountRegion{ 0, shape.nx, 0, shape.ny, 0, s.owned1 - s.held0 },
    nullptr);
  EXPECT_LT(alone.total(), serial.total());
}

TEST(DistributedMeasures, NormalizationCutsAreGlobal)
{
  std::mt19937 rng(11u);
  std::normal_distribution<float> value(3.0f, 2.0f);
  std::vector<float> map(40000);
  for (size_t i = 0; i < map.size(); ++i)
  {
    map[i] = i % 97 == 0 ? std::numeric_limits<float>::quiet_NaN() : value(rng);
  }
  const double collapses[][2] = { { 0, 0 }, { 5, 2 }, { 10, 10 }, { 0, 100 }, { 37.5, 0 } };
  for (const auto& c : collapses)
  {
    std::vector<float> expected(map.size());
    const NormalizationSummary serial =
      normalizeAndCollapse(map.data(), map.size(), c[0], c[1], expected.data());
    for (int ranks : { 2, 3, 4 })
    {
      // Uneven parts, one of them empty.
      std::vector<size_t> cut = { 0, map.size() / 7, map.size() / 7, map.size() / 2, map.size() };
      cut.resize(ranks);
      cut.push_back(map.size());
      std::vector<float> out(map.size());
      std::vector<NormalizationSummary> summaries(ranks);
      runRanks(ranks,
        [&](int r, Reduction& reduction)
        {
          const size_t b = cut[r], e = cut[r + 1];
          summaries[r] = normalizeAndCollapse(
            map.data() + b, static_cast<int64_t>(e - b), c[0], c[1], out.data() + b, &reduction);
        });
      SCOPED_TRACE("collapse " + std::to_string(c[0]) + "/" + std::to_string(c[1]) + ", " +
        std::to_string(ranks) + " ranks");
      for (const auto& s : summaries)
      {
        EXPECT_EQ(s.minimum, serial.minimum);
        EXPECT_EQ(s.maximum, serial.maximum);
        EXPECT_EQ(s.lowCut, serial.lowCut);
        EXPECT_EQ(s.highCut, serial.highCut);
        EXPECT_EQ(s.finiteCount, serial.finiteCount);
      }
      EXPECT_EQ(0, std::memcmp(out.data(), expected.data(), out.size() * sizeof(float)));
    }
  }
}

TEST(DistributedMeasures, QuantizeWithTheGlobalRangeMatchesQuantize)
{
  std::vector<short> values(5000);
  std::mt19937 rng(3u);
  std::uniform_int_distribution<int> v(-300, 2000);
  for (auto& x : values)
  {
    x = static_cast<short>(v(rng));
  }
  QuantizedModel whole;
  quantize(values.data(), nullptr, values.size(), 64, whole);
  // A part holding neither extreme, binned over the whole range.
  QuantizedModel part;
  quantizeWithRange(values.data() + 100, nullptr, 1000, 64, whole.lo, whole.hi, part);
  EXPECT_TRUE(std::equal(part.bins.begin(), part.bins.end(), whole.bins.begin() + 100));
  QuantizedModel none;
  EXPECT_NO_THROW(quantizeWithRange<short>(nullptr, nullptr, 0, 64, whole.lo, whole.hi, none));
  EXPECT_EQ(none.bins.size(), 0u);
  EXPECT_THROW(quantizeWithRange(values.data(), nullptr, 10, 64, 5.0, 1.0, part),
    std::invalid_argument);
  EXPECT_THROW(quantizeWithRange(values.data(), nullptr, 10, 64, 0.5, 9.0, part),
    std::invalid_argument);
  EXPECT_THROW(quantizeWithRange(values.data(), nullptr, 10, 64, 0.0, 1e9, part),
    std::invalid_argument);
}

TEST(DistributedMeasures, CountRegionOutsideTheGridIsRefused)
{
  const GridShape shape{ 4, 4, 4 };
  const QuantizedModel model = randomModel(shape, 4, 1u);
  BlockHistogram h;
  EXPECT_THROW(h.build(model, shape, CountRegion{ 0, 5, 0, 4, 0, 4 }, nullptr),
    std::invalid_argument);
  EXPECT_THROW(h.build(model, shape, CountRegion{ 0, 4, 3, 2, 0, 4 }, nullptr),
    std::invalid_argument);
}
