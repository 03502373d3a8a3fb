// SPDX-License-Identifier: BSD-3-Clause
#include "AutoFusion.h"

#include "ParallelFor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace infofusion
{
namespace
{
/// The non-empty cells of the histogram merged `fa` x `fb` bins at a time, in row-major
/// order; a merged cell sits at the centre of its fine bins.
struct Cells
{
  std::vector<double> i, j, weight;
  std::vector<int64_t> index; // I * coarseBinsB + J
  int factorA = 1, factorB = 1, coarseBinsB = 0;
};

int mergeFactor(int bins)
{
  return (bins + kAutoFitBins - 1) / kAutoFitBins;
}

Cells nonEmptyCells(const JointHistogram& joint)
{
  Cells cells;
  cells.factorA = mergeFactor(joint.binsA);
  cells.factorB = mergeFactor(joint.binsB);
  const int coarseA = (joint.binsA + cells.factorA - 1) / cells.factorA;
  cells.coarseBinsB = (joint.binsB + cells.factorB - 1) / cells.factorB;
  std::vector<uint64_t> coarse(static_cast<size_t>(coarseA) * cells.coarseBinsB, 0);
  for (int i = 0; i < joint.binsA; ++i)
  {
    for (int j = 0; j < joint.binsB; ++j)
    {
      coarse[static_cast<size_t>(i / cells.factorA) * cells.coarseBinsB + j / cells.factorB] +=
        joint.at(i, j);
    }
  }
  const double total = static_cast<double>(joint.total);
  const double centreA = (cells.factorA - 1) / 2.0, centreB = (cells.factorB - 1) / 2.0;
  for (int I = 0; I < coarseA; ++I)
  {
    for (int J = 0; J < cells.coarseBinsB; ++J)
    {
      const uint64_t n = coarse[static_cast<size_t>(I) * cells.coarseBinsB + J];
      if (n)
      {
        cells.i.push_back(static_cast<double>(I) * cells.factorA + centreA);
        cells.j.push_back(static_cast<double>(J) * cells.factorB + centreB);
        cells.weight.push_back(static_cast<double>(n) / total);
        cells.index.push_back(static_cast<int64_t>(I) * cells.coarseBinsB + J);
      }
    }
  }
  return cells;
}

struct Mixture
{
  std::vector<double> share, meanA, meanB;
  double varianceA = 4.0;
  double varianceB = 4.0;
  int size() const { return static_cast<int>(share.size()); }
};

/// The farthest-point start: the fullest cell, then the cell of largest weight x squared
/// distance to the nearest chosen centre (first on ties), until `classes` or no distinct
/// cell is left.
Mixture farthestPointStart(const Cells& cells, int classes)
{
  Mixture m;
  const size_t n = cells.weight.size();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  size_t pick = static_cast<size_t>(
    std::max_element(cells.weight.begin(), cells.weight.end()) - cells.weight.begin());
  for (int k = 0; k < classes; ++k)
  {
    m.meanA.push_back(cells.i[pick]);
    m.meanB.push_back(cells.j[pick]);
    double best = 0.0;
    size_t next = 0;
    for (size_t c = 0; c < n; ++c)
    {
      const double di = cells.i[c] - cells.i[pick];
      const double dj = cells.j[c] - cells.j[pick];
      nearest[c] = std::min(nearest[c], di * di + dj * dj);
      const double score = cells.weight[c] * nearest[c];
      if (score > best)
      {
        best = score;
        next = c;
      }
    }
    if (best <= 0.0)
    {
      break;
    }
    pick = next;
  }
  m.share.assign(m.meanA.size(), 1.0 / static_cast<double>(m.meanA.size()));
  return m;
}

/// What the E step needs of the mixture, computed once per step.
struct Precomputed
{
  std::vector<double> logShare;
  double halfInverseA = 0.0, halfInverseB = 0.0;
  explicit Precomputed(const Mixture& m)
    : logShare(m.share.size())
    , halfInverseA(0.5 / m.varianceA)
    , halfInverseB(0.5 / m.varianceB)
  {
    for (size_t c = 0; c < m.share.size(); ++c)
    {
      logShare[c] = m.share[c] > 0.0 ? std::log(m.share[c]) : 0.0;
    }
  }
};

/// Below e^-60 (1e-26) of the best class a class takes nothing: that skips no decision
/// and bounds the exponentials' range.
constexpr double kNegligible = -60.0;

/// e^d for kNegligible <= d <= 0, in plain double arithmetic (no call, no branch), so that
/// a loop of it vectorizes; within 2 ulp of std::exp. d = n ln2 + r with |r| <= ln2 / 2
/// (n rounded by the 1.5 * 2^52 shift, ln2 split so that n * ln2Hi is exact), e^r by its
/// Taylor polynomial to degree 13 (remainder below 5e-18), and 2^n put in the exponent.
inline double expNegative(double d)
{
  constexpr double log2e = 1.4426950408889634;
  constexpr double ln2Hi = 6.93147180369123816490e-01;
  constexpr double ln2Lo = 1.90821492927058770002e-10;
  constexpr double shift = 6755399441055744.0; // 1.5 * 2^52
  const double t = d * log2e + shift;
  const double n = t - shift;
  const double r = (d - n * ln2Hi) - n * ln2Lo;
  double p = 1.0 / 6227020800.0; // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  int64_t bits, shiftBits;
  std::memcpy(&bits, &t, sizeof bits);
  std::memcpy(&shiftBits, &shift, sizeof shiftBits);
  const int64_t scaleBits = (bits - shiftBits + 1023) << 52; // 2^n, n >= -87: normal
  double scale;
  std::memcpy(&scale, &scaleBits, sizeof scale);
  return p * scale;
}

/// Responsibilities of each class for one cell (shared covariance: the normalizing
/// constants cancel). A class of share 0 takes none.
void responsibilities(const Mixture& m, const Precomputed& p, double i, double j, double* r)
{
  const int k = m.size();
  double top = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < k; ++c)
  {
    const double di = i - m.meanA[c];
    const double dj = j - m.meanB[c];
    r[c] = m.share[c] > 0.0
      ? p.logShare[c] - (di * di * p.halfInverseA + dj * dj * p.halfInverseB)
      : -std::numeric_limits<double>::infinity();
    top = std::max(top, r[c]);
  }
  double sum = 0.0;
  for (int c = 0; c < k; ++c)
  {
    const double d = r[c] - top;
    r[c] = d > kNegligible ? expNegative(d) : 0.0;
    sum += r[c];
  }
  const double inverse = 1.0 / sum;
  for (int c = 0; c < k; ++c)
  {
    r[c] *= inverse;
  }
}

/// The E step's arrays, class by class over the cells (r[c * n + cell]), reused by every
/// step.
struct EmScratch
{
  std::vector<double> r, top, inverse;
};

/// One EM step: E with the current mixture, then M: shares, means, and the shared variance
/// around the new means from the same sums (sum w r x^2 - 2 mu sum w r x + mu^2 sum w r).
/// Serial: at most kAutoFitBins^2 cells, in one fixed order. Each stage is a loop over the
/// cells of one class, which vectorizes; the sums run over the cells in order, as
/// responsibilities() cell by cell would give them.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(INFOFUSION_NO_TARGET_CLONES)
// An AVX2 copy where the processor has it (4 lanes instead of SSE2's 2), chosen at load
// time. AVX2 brings no FMA here, so both copies round every operation alike: the same
// result on every machine.
__attribute__((target_clones("avx2", "default")))
#endif
void emStep(const Cells& cells, Mixture& m, EmScratch& s)
{
  const int k = m.size();
  const size_t n = cells.weight.size();
  const Precomputed pre(m);
  s.r.resize(static_cast<size_t>(k) * n);
  s.top.assign(n, -std::numeric_limits<double>::infinity());
  s.inverse.assign(n, 0.0);
  const double* __restrict ci = cells.i.data();
  const double* __restrict cj = cells.j.data();
  const double* __restrict w = cells.weight.data();
  double* __restrict top = s.top.data();
  double* __restrict inverse = s.inverse.data();
  for (int c = 0; c < k; ++c)
  {
    double* __restrict r = s.r.data() + static_cast<size_t>(c) * n;
    const double ma = m.meanA[c], mb = m.meanB[c];
    const double ha = pre.halfInverseA, hb = pre.halfInverseB;
    const double logShare =
      m.share[c] > 0.0 ? pre.logShare[c] : -std::numeric_limits<double>::infinity();
    for (size_t x = 0; x < n; ++x)
    {
      const double di = ci[x] - ma;
      const double dj = cj[x] - mb;
      r[x] = logShare - (di * di * ha + dj * dj * hb);
      top[x] = top[x] > r[x] ? top[x] : r[x];
    }
  }
  for (int c = 0; c < k; ++c)
  {
    double* __restrict r = s.r.data() + static_cast<size_t>(c) * n;
    for (size_t x = 0; x < n; ++x)
    {
      const double d = r[x] - top[x];
      const double e = expNegative(d > kNegligible ? d : kNegligible);
      r[x] = d > kNegligible ? e : 0.0;
      inverse[x] += r[x]; // the sum over classes, in class order
    }
  }
  for (size_t x = 0; x < n; ++x)
  {
    inverse[x] = 1.0 / inverse[x];
  }
  std::vector<double> mass(k, 0.0), sumI(k, 0.0), sumJ(k, 0.0), sumII(k, 0.0), sumJJ(k, 0.0);
  for (int c = 0; c < k; ++c)
  {
    double* __restrict r = s.r.data() + static_cast<size_t>(c) * n;
    double ms = 0.0, si = 0.0, sj = 0.0, sii = 0.0, sjj = 0.0;
    for (size_t x = 0; x < n; ++x)
    {
      const double i = ci[x], j = cj[x];
      const double wr = w[x] * (r[x] * inverse[x]);
      ms += wr;
      si += wr * i;
      sj += wr * j;
      sii += wr * i * i;
      sjj += wr * j * j;
    }
    mass[c] = ms;
    sumI[c] = si;
    sumJ[c] = sj;
    sumII[c] = sii;
    sumJJ[c] = sjj;
  }
  double totalMass = 0.0, va = 0.0, vb = 0.0;
  for (int q = 0; q < k; ++q)
  {
    totalMass += mass[q];
  }
  for (int q = 0; q < k; ++q)
  {
    m.share[q] = mass[q] / totalMass;
    if (mass[q] > 0.0)
    {
      m.meanA[q] = sumI[q] / mass[q];
      m.meanB[q] = sumJ[q] / mass[q];
    }
    va += sumII[q] - 2.0 * m.meanA[q] * sumI[q] + m.meanA[q] * m.meanA[q] * mass[q];
    vb += sumJJ[q] - 2.0 * m.meanB[q] * sumJ[q] + m.meanB[q] * m.meanB[q] * mass[q];
  }
  m.varianceA = std::max(kAutoMinimumVariance, va / totalMass);
  m.varianceB = std::max(kAutoMinimumVariance, vb / totalMass);
}

/// EM steps from `m` until no mean moves by kAutoMeanTolerance bins and no share by
/// kAutoShareTolerance, or `iterations` steps; returns the steps made.
int emToConvergence(const Cells& cells, Mixture& m, EmScratch& scratch, int iterations)
{
  int steps = 0;
  while (steps < iterations)
  {
    const Mixture before = m;
    emStep(cells, m, scratch);
    ++steps;
    double moved = 0.0, shifted = 0.0;
    for (int c = 0; c < m.size(); ++c)
    {
      moved = std::max({ moved, std::fabs(m.meanA[c] - before.meanA[c]),
        std::fabs(m.meanB[c] - before.meanB[c]) });
      shifted = std::max(shifted, std::fabs(m.share[c] - before.share[c]));
    }
    if (moved < kAutoMeanTolerance && shifted < kAutoShareTolerance)
    {
      break;
    }
  }
  return steps;
}

/// The mixture's log-likelihood of the (merged) histogram, per voxel, in nats: the
/// shared covariance's normalization included, since it differs between mixtures.
double logLikelihood(const Cells& cells, const Mixture& m)
{
  const Precomputed pre(m);
  double sum = 0.0;
  for (size_t x = 0; x < cells.weight.size(); ++x)
  {
    double top = -std::numeric_limits<double>::infinity();
    std::vector<double> terms(static_cast<size_t>(m.size()));
    for (int c = 0; c < m.size(); ++c)
    {
      const double di = cells.i[x] - m.meanA[c], dj = cells.j[x] - m.meanB[c];
      terms[c] = m.share[c] > 0.0
        ? pre.logShare[c] - (di * di * pre.halfInverseA + dj * dj * pre.halfInverseB)
        : -std::numeric_limits<double>::infinity();
      top = std::max(top, terms[c]);
    }
    double e = 0.0;
    for (double t : terms)
    {
      e += std::exp(t - top);
    }
    sum += cells.weight[x] * (top + std::log(e));
  }
  return sum - 0.5 * std::log(m.varianceA * m.varianceB);
}

/// Each class's variance of each model around its mean (responsibility-weighted, not the
/// shared one) over that model's variance over the whole histogram.
std::vector<std::array<double, 2>> withinClassShares(const Cells& cells, const Mixture& m)
{
  const size_t n = cells.weight.size();
  double meanI = 0.0, meanJ = 0.0, varI = 0.0, varJ = 0.0;
  for (size_t x = 0; x < n; ++x)
  {
    meanI += cells.weight[x] * cells.i[x];
    meanJ += cells.weight[x] * cells.j[x];
  }
  for (size_t x = 0; x < n; ++x)
  {
    varI += cells.weight[x] * (cells.i[x] - meanI) * (cells.i[x] - meanI);
    varJ += cells.weight[x] * (cells.j[x] - meanJ) * (cells.j[x] - meanJ);
  }
  const int k = m.size();
  std::vector<double> mass(k, 0.0), sumI(k, 0.0), sumJ(k, 0.0), r(k);
  const Precomputed pre(m);
  for (size_t x = 0; x < n; ++x)
  {
    responsibilities(m, pre, cells.i[x], cells.j[x], r.data());
    for (int c = 0; c < k; ++c)
    {
      const double wr = cells.weight[x] * r[c];
      const double di = cells.i[x] - m.meanA[c], dj = cells.j[x] - m.meanB[c];
      mass[c] += wr;
      sumI[c] += wr * di * di;
      sumJ[c] += wr * dj * dj;
    }
  }
  std::vector<std::array<double, 2>> shares(static_cast<size_t>(k), { 0.0, 0.0 });
  for (int c = 0; c < k; ++c)
  {
    if (mass[c] > 0.0)
    {
      shares[c][0] = varI > 0.0 ? sumI[c] / mass[c] / varI : 0.0;
      shares[c][1] = varJ > 0.0 ? sumJ[c] / mass[c] / varJ : 0.0;
    }
  }
  return shares;
}

/// The classes of share 0 removed (in order).
void dropEmptyClasses(Mixture& m)
{
  Mixture kept = m;
  kept.share.clear();
  kept.meanA.clear();
  kept.meanB.clear();
  for (int c = 0; c < m.size(); ++c)
  {
    if (m.share[c] > 0.0)
    {
      kept.share.push_back(m.share[c]);
      kept.meanA.push_back(m.meanA[c]);
      kept.meanB.push_back(m.meanB[c]);
    }
  }
  m = kept;
}

/// Squared distance in units of the shared deviations.
double mahalanobis2(const Mixture& m, double i, double j, int c)
{
  const double di = i - m.meanA[c], dj = j - m.meanB[c];
  return di * di / m.varianceA + dj * dj / m.varianceB;
}

/// The two classes whose means lie closest, when within kAutoDuplicateDistance shared
/// deviations (keep < freed); false otherwise.
bool closestPair(const Mixture& m, int& keep, int& freed)
{
  keep = freed = -1;
  double closest = kAutoDuplicateDistance * kAutoDuplicateDistance;
  for (int c = 0; c < m.size(); ++c)
  {
    for (int q = c + 1; q < m.size(); ++q)
    {
      const double d = m.share[c] > 0.0 && m.share[q] > 0.0
        ? mahalanobis2(m, m.meanA[q], m.meanB[q], c)
        : std::numeric_limits<double>::infinity();
      if (d < closest)
      {
        closest = d;
        keep = c;
        freed = q;
      }
    }
  }
  return keep >= 0;
}

/// Class `freed` merged into `keep` (share-weighted means); `freed` is left with share 0.
void mergeInto(Mixture& m, int keep, int freed)
{
  const double total = m.share[keep] + m.share[freed];
  if (total > 0.0)
  {
    m.meanA[keep] = (m.share[keep] * m.meanA[keep] + m.share[freed] * m.meanA[freed]) / total;
    m.meanB[keep] = (m.share[keep] * m.meanB[keep] + m.share[freed] * m.meanB[freed]) / total;
  }
  m.share[keep] = total;
  m.share[freed] = 0.0;
}

/// The cells to restart a freed class at, among the cells whose nearest live class is
/// the merged one `keep` (the freed class splits that cluster, as SMEM's split does): the
/// kAutoReseedCandidates cells of largest weight x d^2 (d the Mahalanobis distance to
/// `keep`: where it explains the most voxels worst), in that order (first on ties).
std::vector<size_t> reseedCandidates(const Cells& cells, const Mixture& m, int keep)
{
  const size_t n = cells.weight.size();
  std::vector<double> near2(n, 0.0);
  for (size_t x = 0; x < n; ++x)
  {
    const double own = mahalanobis2(m, cells.i[x], cells.j[x], keep);
    bool nearest = true;
    for (int c = 0; c < m.size() && nearest; ++c)
    {
      nearest = c == keep || !(m.share[c] > 0.0) || mahalanobis2(m, cells.i[x], cells.j[x], c) >= own;
    }
    near2[x] = nearest ? own : 0.0;
  }
  std::vector<size_t> order(n);
  for (size_t x = 0; x < n; ++x)
  {
    order[x] = x;
  }
  auto score = [&](size_t x) { return cells.weight[x] * near2[x]; };
  const size_t top = std::min<size_t>(n, static_cast<size_t>(kAutoReseedCandidates));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
    [&](size_t p, size_t q) { return score(p) > score(q) || (score(p) == score(q) && p < q); });
  std::vector<size_t> picks;
  for (size_t t = 0; t < top && score(order[t]) > 0.0; ++t)
  {
    picks.push_back(order[t]);
  }
  return picks;
}

/// One round of merge and restart: the closest pair merged, the freed class restarted at
/// each candidate cell with that cell's weight as its share, EM to convergence from each;
/// `m` becomes the candidate of highest log-likelihood if it beats `m`'s. False when
/// nothing changed (no close pair, no candidate, no gain, or no EM step left).
bool reseedRound(const Cells& cells, Mixture& m, EmScratch& scratch, int& stepsLeft)
{
  int keep = -1, freed = -1;
  if (!closestPair(m, keep, freed))
  {
    return false;
  }
  Mixture merged = m;
  mergeInto(merged, keep, freed);
  const double total = merged.share[keep];
  double best = logLikelihood(cells, m);
  bool improved = false;
  for (size_t x : reseedCandidates(cells, merged, keep))
  {
    if (stepsLeft <= 0)
    {
      break;
    }
    Mixture candidate = merged;
    candidate.meanA[freed] = cells.i[x];
    candidate.meanB[freed] = cells.j[x];
    candidate.share[freed] = std::min(cells.weight[x], 0.5 * total);
    candidate.share[keep] = total - candidate.share[freed];
    stepsLeft -= emToConvergence(cells, candidate, scratch, stepsLeft);
    const double likelihood = logLikelihood(cells, candidate);
    if (likelihood > best)
    {
      best = likelihood;
      m = candidate;
      improved = true;
    }
  }
  return improved;
}

double confusion(const Mixture& m, int c, bool modelB)
{
  const std::vector<double>& mean = modelB ? m.meanB : m.meanA;
  const double variance = modelB ? m.varianceB : m.varianceA;
  double sum = 0.0;
  for (int q = 0; q < m.size(); ++q)
  {
    if (q != c)
    {
      const double d = mean[c] - mean[q];
      sum += m.share[q] * std::exp(-d * d / (8.0 * variance));
    }
  }
  return sum;
}
} // namespace

AutoFusionRule fitAutoRule(const JointHistogram& joint, int classes, int iterations)
{
  if (joint.total == 0)
  {
    throw std::invalid_argument(
      "AUTO needs voxels valid in both models (the foreground overlap is empty)");
  }
  if (classes < 1 || iterations < 0)
  {
    throw std::invalid_argument("AUTO needs at least one class and no negative iteration count");
  }
  const Cells cells = nonEmptyCells(joint);
  Mixture m = farthestPointStart(cells, classes);
  EmScratch scratch;
  int steps = emToConvergence(cells, m, scratch, iterations);
  // Two classes on one cluster waste a class a small tissue (a CT's bone) needed: merge
  // them, restart the freed class where the mixture explains the data worst, and keep the
  // result when it explains the histogram better.
  int stepsLeft = iterations - steps;
  for (int round = 0; round < kAutoReseedRounds && reseedRound(cells, m, scratch, stepsLeft);
       ++round)
  {
  }
  steps = iterations - stepsLeft;
  // What is still one cluster is one class.
  for (int keep = -1, freed = -1; closestPair(m, keep, freed);)
  {
    mergeInto(m, keep, freed);
  }
  dropEmptyClasses(m);
  const std::vector<std::array<double, 2>> within = withinClassShares(cells, m);
  AutoFusionRule rule;
  rule.iterations = steps;
  rule.binsA = joint.binsA;
  rule.binsB = joint.binsB;
  rule.varianceA = m.varianceA;
  rule.varianceB = m.varianceB;
  for (int c = 0; c < m.size(); ++c)
  {
    AutoClass k;
    k.share = m.share[c];
    k.meanA = m.meanA[c];
    k.meanB = m.meanB[c];
    k.confusionA = confusion(m, c, false);
    k.confusionB = confusion(m, c, true);
    k.shows = k.confusionB < k.confusionA ? 1 : 0;
    k.withinA = within[static_cast<size_t>(c)][0];
    k.withinB = within[static_cast<size_t>(c)][1];
    if (k.share >= kAutoDominantShare &&
      std::fabs(k.confusionA - k.confusionB) <= kAutoTie * std::max(k.confusionA, k.confusionB))
    {
      // The class that is most of the foreground (the body) and overlaps the rest about
      // as little in either model: the model whose values vary more inside it, against
      // that model's variation over the whole foreground, shows what lies inside.
      k.shows = k.withinB > k.withinA ? 1 : 0;
    }
    rule.classes.push_back(k);
  }
  // Each (merged) cell's most likely class, then every fine cell from its merged cell.
  const size_t coarseCells =
    static_cast<size_t>(cells.coarseBinsB) * ((joint.binsA + cells.factorA - 1) / cells.factorA);
  std::vector<uint8_t> coarseShows(coarseCells, 0), coarseClass(coarseCells, 0);
  std::vector<double> r(static_cast<size_t>(m.size()));
  double fromB = 0.0;
  // Each cell takes the class whose Gaussian fits it best, the shares left out: a class's
  // size is no evidence at a cell, and with it the body (most of the voxels) would take
  // the edge of every small tissue next to it (the CT's cancellous bone).
  Mixture equal = m;
  std::fill(equal.share.begin(), equal.share.end(), 1.0 / m.size());
  const Precomputed pre(equal);
  for (size_t c = 0; c < cells.weight.size(); ++c)
  {
    responsibilities(equal, pre, cells.i[c], cells.j[c], r.data());
    const int best = static_cast<int>(std::max_element(r.begin(), r.end()) - r.begin());
    coarseShows[static_cast<size_t>(cells.index[c])] = rule.classes[best].shows;
    coarseClass[static_cast<size_t>(cells.index[c])] = static_cast<uint8_t>(best);
    fromB += coarseShows[static_cast<size_t>(cells.index[c])] ? cells.weight[c] : 0.0;
  }
  rule.cellShows.assign(static_cast<size_t>(joint.binsA) * joint.binsB, 0);
  rule.cellClass.assign(rule.cellShows.size(), 0);
  for (int i = 0; i < joint.binsA; ++i)
  {
    for (int j = 0; j < joint.binsB; ++j)
    {
      const size_t coarse =
        static_cast<size_t>(i / cells.factorA) * cells.coarseBinsB + j / cells.factorB;
      rule.cellShows[static_cast<size_t>(i) * joint.binsB + j] = coarseShows[coarse];
      rule.cellClass[static_cast<size_t>(i) * joint.binsB + j] = coarseClass[coarse];
    }
  }
  rule.shareFromB = fromB;
  return rule;
}

namespace
{
void checkRuleModels(const AutoFusionRule& rule, const QuantizedModel& a, const QuantizedModel& b)
{
  if (a.bins.size() != b.bins.size())
  {
    throw std::invalid_argument("AUTO: the models differ in voxel count");
  }
  if (a.binCount != rule.binsA || b.binCount != rule.binsB)
  {
    throw std::invalid_argument("AUTO: the models' bin counts differ from the rule's");
  }
}
} // namespace

void decideAutoClass(
  const AutoFusionRule& rule, const QuantizedModel& a, const QuantizedModel& b, uint8_t* label)
{
  checkRuleModels(rule, a, b);
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsB = b.bins.data();
  const uint8_t* table = rule.cellClass.data();
  const int64_t stride = rule.binsB;
  parallelFor(0, static_cast<int64_t>(a.bins.size()), [&](int64_t begin, int64_t end, int) {
    for (int64_t v = begin; v < end; ++v)
    {
      label[v] = binsA[v] != kInvalidBin && binsB[v] != kInvalidBin
        ? static_cast<uint8_t>(table[binsA[v] * stride + binsB[v]] + 1)
        : kNoAutoClass;
    }
  });
}

void decideAutoSource(
  const AutoFusionRule& rule, const QuantizedModel& a, const QuantizedModel& b, uint8_t* source)
{
  checkRuleModels(rule, a, b);
  const int64_t n = static_cast<int64_t>(a.bins.size());
  const uint16_t* binsA = a.bins.data();
  const uint16_t* binsB = b.bins.data();
  const uint8_t* table = rule.cellShows.data();
  const int64_t stride = rule.binsB;
  parallelFor(0, n, [&](int64_t begin, int64_t end, int) {
    for (int64_t v = begin; v < end; ++v)
    {
      const bool validA = binsA[v] != kInvalidBin;
      const bool validB = binsB[v] != kInvalidBin;
      source[v] = validA && validB ? table[binsA[v] * stride + binsB[v]]
                                   : static_cast<uint8_t>(!validA && validB ? 1 : 0);
    }
  });
}

std::string AutoFusionRule::describe() const
{
  std::ostringstream s;
  s.precision(4);
  s << "AUTO: " << this->classes.size()
    << " classes, a Gaussian mixture with one shared diagonal covariance fitted by EM ("
    << this->iterations << " steps) to the foreground joint histogram (sd "
    << std::sqrt(this->varianceA) << " bins of A, " << std::sqrt(this->varianceB)
    << " bins of B); each class shows the model in which it overlaps the other classes less; "
    << this->shareFromB * 100.0 << "% of the foreground from B. Classes (share, mean bin A, "
                                   "mean bin B, overlap in A, overlap in B -> model):";
  for (size_t c = 0; c < this->classes.size(); ++c)
  {
    const AutoClass& k = this->classes[c];
    s << (c ? "; " : " ") << k.share * 100.0 << "%, " << k.meanA << ", " << k.meanB << ", "
      << k.confusionA << ", " << k.confusionB << " -> " << (k.shows ? "B" : "A");
  }
  return s.str();
}

} // namespace infofusion
