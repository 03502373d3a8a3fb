// SPDX-License-Identifier: BSD-3-Clause
#include "ChannelMeasures.h"

#include "ParallelFor.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace
{

constexpr int64_t kMapChunk = 1 << 15;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// perBin as floats, with one extra NaN entry that invalid voxels are sent to.
std::vector<float> floatTable(const std::vector<double>& perBin, int bins)
{
  std::vector<float> table(static_cast<size_t>(bins) + 1);
  for (int i = 0; i < bins; ++i)
  {
    table[i] = static_cast<float>(perBin[i]);
  }
  table[bins] = std::numeric_limits<float>::quiet_NaN();
  return table;
}

void checkMapArguments(const QuantizedModel& model,
  const QuantizedModel& other,
  const std::vector<double>& perBin)
{
  if (model.bins.size() != other.bins.size())
  {
    throw std::invalid_argument("InfoFusion: mapping a per-bin table needs two models with the "
                                "same number of voxels (" +
      std::to_string(model.bins.size()) + " and " + std::to_string(other.bins.size()) + ").");
  }
  checkBinCount(model.binCount);
  if (perBin.size() < static_cast<size_t>(model.binCount))
  {
    throw std::invalid_argument("InfoFusion: the per-bin table has " +
      std::to_string(perBin.size()) + " entries for a model with " +
      std::to_string(model.binCount) + " bins.");
  }
}

/// Refuses a joint histogram whose cells do not match its bin counts, or that is empty
/// (then `what` is undefined).
void checkJointHistogram(const JointHistogram& joint, const char* what)
{
  const int na = joint.binsA;
  const int nb = joint.binsB;
  if (na <= 0 || nb <= 0 ||
    joint.counts.size() != static_cast<size_t>(na) * static_cast<size_t>(nb))
  {
    throw std::invalid_argument("InfoFusion: the joint histogram is malformed (" +
      std::to_string(joint.counts.size()) + " cells for " + std::to_string(na) + " x " +
      std::to_string(nb) + " bins).");
  }
  if (joint.total == 0)
  {
    throw std::invalid_argument("InfoFusion: no voxel is valid in both models (the joint "
                                "histogram is empty); the " +
      std::string(what) + " are undefined.");
  }
}

/// The joint histogram's marginal counts n_i, n_j, their log2 (0 for an empty bin) and
/// those of the total T.
struct Marginals
{
  std::vector<uint64_t> rowCount, colCount;
  std::vector<double> logRow, logCol;
  double total = 0.0;
  double logTotal = 0.0;
};

Marginals marginalsOf(const JointHistogram& joint)
{
  const int na = joint.binsA;
  const int nb = joint.binsB;
  Marginals m;
  m.rowCount.assign(na, 0);
  m.colCount.assign(nb, 0);
  for (int i = 0; i < na; ++i)
  {
    const uint64_t* row = joint.counts.data() + static_cast<size_t>(i) * nb;
    uint64_t s = 0;
    for (int j = 0; j < nb; ++j)
    {
      s += row[j];
      m.colCount[j] += row[j];
    }
    m.rowCount[i] = s;
  }
  m.total = static_cast<double>(joint.total);
  m.logTotal = std::log2(m.total);
  m.logRow.assign(na, 0.0);
  m.logCol.assign(nb, 0.0);
  for (int i = 0; i < na; ++i)
  {
    m.logRow[i] = m.rowCount[i] ? std::log2(static_cast<double>(m.rowCount[i])) : 0.0;
  }
  for (int j = 0; j < nb; ++j)
  {
    m.logCol[j] = m.colCount[j] ? std::log2(static_cast<double>(m.colCount[j])) : 0.0;
  }
  return m;
}

/// Calls cell(i, j, n_ij) for every non-empty cell of the rows i that wanted(i) accepts,
/// in a fixed order (row-major), and rowDone(i) after each of those rows.
template <typename Wanted, typename Cell, typename RowDone>
void forEachNonEmptyCell(const JointHistogram& joint,
  Wanted&& wanted,
  Cell&& cell,
  RowDone&& rowDone)
{
  const int nb = joint.binsB;
  for (int i = 0; i < joint.binsA; ++i)
  {
    if (!wanted(i))
    {
      continue;
    }
    const uint64_t* row = joint.counts.data() + static_cast<size_t>(i) * nb;
    for (int j = 0; j < nb; ++j)
    {
      if (row[j])
      {
        cell(i, j, row[j]);
      }
    }
    rowDone(i);
  }
}

/// One pass over the table, one log per non-empty cell:
///   CE_A(i) = sum_j n_ij (log n_i - log n_ij) / n_i
///   MI_A(i) = sum_j n_ij (log n_ij + log T - log n_i - log n_j) / n_i
/// and the same down the columns for B. The sums are left in `out`'s per-bin tables, for
/// finishPerBin to divide. Returns sum n_ij (log T - log n_ij).
double accumulatePerBinTerms(const JointHistogram& joint, const Marginals& m, ChannelMeasures& out)
{
  double* ceB = out.conditionalEntropyPerBinB.data();
  double* miB = out.mutualInformationPerBinB.data();
  double jointSum = 0.0;
  double ceSum = 0.0;
  double miSum = 0.0;
  auto cell = [&](int i, int j, uint64_t n)
  {
    const double li = m.logRow[i];
    const double dn = static_cast<double>(n);
    const double lij = std::log2(dn);
    const double pointwise = dn * (lij + m.logTotal - li - m.logCol[j]);
    ceSum += dn * (li - lij);
    miSum += pointwise;
    ceB[j] += dn * (m.logCol[j] - lij);
    miB[j] += pointwise;
    jointSum += dn * (m.logTotal - lij);
  };
  auto rowDone = [&](int i)
  {
    out.conditionalEntropyPerBinA[i] = ceSum;
    out.mutualInformationPerBinA[i] = miSum;
    ceSum = 0.0;
    miSum = 0.0;
  };
  auto notEmpty = [&](int i) { return m.rowCount[i] != 0; }; // empty: NaN (finishPerBin)
  forEachNonEmptyCell(joint, notEmpty, cell, rowDone);
  return jointSum;
}

enum class Model
{
  A,
  B
};

/// One model's p(k) and its per-bin tables: the sums divided by n_k, NaN for an empty
/// bin. Returns sum n_k (log T - log n_k).
double finishPerBin(const Marginals& m, Model model, ChannelMeasures& out)
{
  const bool a = model == Model::A;
  const std::vector<uint64_t>& count = a ? m.rowCount : m.colCount;
  const std::vector<double>& logCount = a ? m.logRow : m.logCol;
  std::vector<double>& probability = a ? out.probabilityA : out.probabilityB;
  std::vector<double>& conditionalEntropy =
    a ? out.conditionalEntropyPerBinA : out.conditionalEntropyPerBinB;
  std::vector<double>& mutualInformation =
    a ? out.mutualInformationPerBinA : out.mutualInformationPerBinB;
  double entropy = 0.0;
  for (size_t k = 0; k < count.size(); ++k)
  {
    const double nk = static_cast<double>(count[k]);
    probability[k] = nk / m.total;
    if (count[k])
    {
      entropy += nk * (m.logTotal - logCount[k]);
      conditionalEntropy[k] /= nk;
      mutualInformation[k] /= nk;
    }
    else
    {
      conditionalEntropy[k] = kNaN;
      mutualInformation[k] = kNaN;
    }
  }
  return entropy;
}

} // namespace

void computeChannelMeasures(const JointHistogram& joint, ChannelMeasures& out)
{
  checkJointHistogram(joint, "channel measures");
  const int na = joint.binsA;
  const int nb = joint.binsB;
  const Marginals m = marginalsOf(joint);
  out.probabilityA.resize(na);
  out.probabilityB.resize(nb);
  out.conditionalEntropyPerBinA.assign(na, 0.0);
  out.mutualInformationPerBinA.assign(na, 0.0);
  out.conditionalEntropyPerBinB.assign(nb, 0.0);
  out.mutualInformationPerBinB.assign(nb, 0.0);

  const double jointSum = accumulatePerBinTerms(joint, m, out);
  const double entropyA = finishPerBin(m, Model::A, out);
  const double entropyB = finishPerBin(m, Model::B, out);

  out.entropyA = entropyA / m.total;
  out.entropyB = entropyB / m.total;
  out.jointEntropy = jointSum / m.total;
  out.conditionalEntropyBgivenA = out.jointEntropy - out.entropyA;
  out.conditionalEntropyAgivenB = out.jointEntropy - out.entropyB;
  out.mutualInformation = out.entropyA + out.entropyB - out.jointEntropy;
}

void computeSpecificInformations(const JointHistogram& joint, ChannelMeasures& out)
{
  checkJointHistogram(joint, "specific informations");
  const int na = joint.binsA;
  const int nb = joint.binsB;
  if (out.conditionalEntropyPerBinA.size() != static_cast<size_t>(na) ||
    out.conditionalEntropyPerBinB.size() != static_cast<size_t>(nb))
  {
    throw std::invalid_argument("InfoFusion: the specific informations need the channel "
                                "measures of the same joint histogram (computeChannelMeasures).");
  }
  // I2 from the CE tables: H(B) - H(B | a=x); NaN (empty bin) stays NaN.
  out.specificInformation2PerBinA.resize(na);
  out.specificInformation2PerBinB.resize(nb);
  for (int i = 0; i < na; ++i)
  {
    out.specificInformation2PerBinA[i] = out.entropyB - out.conditionalEntropyPerBinA[i];
  }
  for (int j = 0; j < nb; ++j)
  {
    out.specificInformation2PerBinB[j] = out.entropyA - out.conditionalEntropyPerBinB[j];
  }
  // I3 in one row-major pass over the non-empty cells (their rows and columns are not
  // empty, so no NaN I2 is read): I3_A(i) = sum_j n_ij I2_B(j) / n_i, and down the columns.
  const double* i2A = out.specificInformation2PerBinA.data();
  const double* i2B = out.specificInformation2PerBinB.data();
  out.specificInformation3PerBinA.assign(na, 0.0);
  out.specificInformation3PerBinB.assign(nb, 0.0);
  double* i3B = out.specificInformation3PerBinB.data();
  std::vector<uint64_t> colCount(nb, 0);
  uint64_t rowCount = 0;
  double sum = 0.0;
  auto cell = [&](int i, int j, uint64_t n)
  {
    const double dn = static_cast<double>(n);
    rowCount += n;
    colCount[j] += n;
    sum += dn * i2B[j];
    i3B[j] += dn * i2A[i];
  };
  auto rowDone = [&](int i)
  {
    out.specificInformation3PerBinA[i] = rowCount ? sum / static_cast<double>(rowCount) : kNaN;
    rowCount = 0;
    sum = 0.0;
  };
  auto everyRow = [](int) { return true; };
  forEachNonEmptyCell(joint, everyRow, cell, rowDone);
  for (int j = 0; j < nb; ++j)
  {
    i3B[j] = colCount[j] ? i3B[j] / static_cast<double>(colCount[j]) : kNaN;
  }
}

void mapPerBinToVoxels(const QuantizedModel& model,
  const QuantizedModel& other,
  const std::vector<double>& perBin,
  float* out)
{
  checkMapArguments(model, other, perBin);
  const int bins = model.binCount;
  const std::vector<float> table = floatTable(perBin, bins);
  const float* lut = table.data();
  const uint16_t* own = model.bins.data();
  const uint16_t* partner = other.bins.data();
  const uint16_t invalidSlot = static_cast<uint16_t>(bins);
  parallelFor(
    0,
    static_cast<int64_t>(model.bins.size()),
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const uint16_t b = own[v];
        const bool valid = (b != kInvalidBin) & (partner[v] != kInvalidBin);
        out[v] = lut[valid ? b : invalidSlot];
      }
    },
    kMapChunk);
}

namespace
{
/// Two per-bin tables of A and two of B mapped to every voxel in one pass (each voxel's
/// two bins are read once); NaN where the voxel is not valid in both models. Any output
/// may be null.
void mapFourTables(const QuantizedModel& a,
  const QuantizedModel& b,
  const std::vector<double>& perBinA0,
  const std::vector<double>& perBinA1,
  const std::vector<double>& perBinB0,
  const std::vector<double>& perBinB1,
  float* outA0,
  float* outA1,
  float* outB0,
  float* outB1)
{
  checkMapArguments(a, b, perBinA0);
  checkMapArguments(a, b, perBinA1);
  checkMapArguments(b, a, perBinB0);
  checkMapArguments(b, a, perBinB1);
  const int na = a.binCount;
  const int nb = b.binCount;
  const std::vector<float> tA0 = floatTable(perBinA0, na);
  const std::vector<float> tA1 = floatTable(perBinA1, na);
  const std::vector<float> tB0 = floatTable(perBinB0, nb);
  const std::vector<float> tB1 = floatTable(perBinB1, nb);
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsB = b.bins.data();
  parallelFor(
    0,
    static_cast<int64_t>(a.bins.size()),
    [&](int64_t begin, int64_t end, int)
    {
      for (int64_t v = begin; v < end; ++v)
      {
        const uint16_t ba = binsA[v];
        const uint16_t bb = binsB[v];
        const bool valid = (ba != kInvalidBin) & (bb != kInvalidBin);
        const uint16_t ia = valid ? ba : static_cast<uint16_t>(na);
        const uint16_t ib = valid ? bb : static_cast<uint16_t>(nb);
        if (outA0)
        {
          outA0[v] = tA0[ia];
        }
        if (outA1)
        {
          outA1[v] = tA1[ia];
        }
        if (outB0)
        {
          outB0[v] = tB0[ib];
        }
        if (outB1)
        {
          outB1[v] = tB1[ib];
        }
      }
    },
    kMapChunk);
}
} // namespace

void mapChannelMeasuresToVoxels(const QuantizedModel& a,
  const QuantizedModel& b,
  const ChannelMeasures& measures,
  float* ceA,
  float* ceB,
  float* miA,
  float* miB)
{
  mapFourTables(a,
    b,
    measures.conditionalEntropyPerBinA,
    measures.mutualInformationPerBinA,
    measures.conditionalEntropyPerBinB,
    measures.mutualInformationPerBinB,
    ceA,
    miA,
    ceB,
    miB);
}

void mapSpecificInformationsToVoxels(const QuantizedModel& a,
  const QuantizedModel& b,
  const ChannelMeasures& measures,
  float* i2A,
  float* i2B,
  float* i3A,
  float* i3B)
{
  mapFourTables(a,
    b,
    measures.specificInformation2PerBinA,
    measures.specificInformation3PerBinA,
    measures.specificInformation2PerBinB,
    measures.specificInformation3PerBinB,
    i2A,
    i3A,
    i2B,
    i3B);
}

} // namespace infofusion
