// SPDX-License-Identifier: BSD-3-Clause
// AUTO (SPEC 11): classes from the joint histogram, each shown by the model in which it
// stands apart.
#include "AutoFusion.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

using namespace infofusion;

namespace
{
/// Adds a Gaussian blob of `count` voxels at (ci, cj) with standard deviation s bins.
void addBlob(JointHistogram& h, double ci, double cj, double s, double count)
{
  for (int i = 0; i < h.binsA; ++i)
    for (int j = 0; j < h.binsB; ++j)
    {
      const double d = ((i - ci) * (i - ci) + (j - cj) * (j - cj)) / (2 * s * s);
      const uint64_t n = static_cast<uint64_t>(std::floor(count * std::exp(-d) / (2 * M_PI * s * s)));
      h.counts[static_cast<size_t>(i) * h.binsB + j] += n;
      h.total += n;
    }
}

JointHistogram emptyHistogram(int bins)
{
  JointHistogram h;
  h.binsA = h.binsB = bins;
  h.counts.assign(static_cast<size_t>(bins) * bins, 0);
  return h;
}

/// A bins x bins histogram of the given cells, each {i (A's bin), j (B's bin), count}.
JointHistogram histogramOfCells(int bins, std::initializer_list<std::array<uint64_t, 3>> cells)
{
  JointHistogram h = emptyHistogram(bins);
  for (const auto& c : cells)
  {
    h.counts[static_cast<size_t>(c[0] * bins + c[1])] = c[2];
    h.total += c[2];
  }
  return h;
}

/// A CT/MR-like pair: soft tissues share A's bins but spread over B's; bone and air
/// share B's dark bins but stand apart in A.
JointHistogram ctMrLike()
{
  JointHistogram h = emptyHistogram(128);
  addBlob(h, 60, 40, 2, 40000);  // tissue 1: A 60, B 40
  addBlob(h, 62, 80, 2, 30000);  // tissue 2: A 62 (close), B 80 (apart)
  addBlob(h, 61, 110, 2, 20000); // tissue 3
  addBlob(h, 120, 6, 2, 15000);  // bone: A apart, B dark
  addBlob(h, 4, 5, 2, 5000);     // air: A apart, B dark
  return h;
}
} // namespace

TEST(AutoFusion, EachClassShowsTheModelInWhichItStandsApart)
{
  const AutoFusionRule rule = fitAutoRule(ctMrLike(), 5);
  ASSERT_EQ(rule.classes.size(), 5u);
  int fromA = 0, fromB = 0;
  for (const AutoClass& c : rule.classes)
  {
    const bool softTissue = c.meanA > 50 && c.meanA < 70;
    EXPECT_EQ(c.shows, softTissue ? 1 : 0)
      << "class at (" << c.meanA << ", " << c.meanB << ") share " << c.share;
    (c.shows ? fromB : fromA)++;
  }
  EXPECT_EQ(fromA, 2);
  EXPECT_EQ(fromB, 3);
  EXPECT_NEAR(rule.shareFromB, 90000.0 / 110000.0, 0.01);
  EXPECT_NE(rule.describe().find("5 classes"), std::string::npos);
}

TEST(AutoFusion, SameRuleForAnyThreadCount)
{
  const JointHistogram h = ctMrLike();
  setThreadCount(1);
  const AutoFusionRule one = fitAutoRule(h);
  setThreadCount(3);
  const AutoFusionRule three = fitAutoRule(h);
  setThreadCount(0);
  ASSERT_EQ(one.classes.size(), three.classes.size());
  for (size_t c = 0; c < one.classes.size(); ++c)
  {
    EXPECT_EQ(one.classes[c].meanA, three.classes[c].meanA); // bit for bit
    EXPECT_EQ(one.classes[c].meanB, three.classes[c].meanB);
    EXPECT_EQ(one.classes[c].share, three.classes[c].share);
  }
  EXPECT_EQ(one.cellShows, three.cellShows);
}

TEST(AutoFusion, FewerDistinctCellsThanClasses)
{
  const AutoFusionRule rule = fitAutoRule(histogramOfCells(8, { { 1, 2, 10 }, { 5, 6, 30 } }));
  EXPECT_EQ(rule.classes.size(), 2u);
  const AutoFusionRule single = fitAutoRule(histogramOfCells(8, { { 0, 3, 5 } }));
  ASSERT_EQ(single.classes.size(), 1u);
  EXPECT_EQ(single.classes[0].shows, 0); // alone, no overlap in either model: ties go to A
}

TEST(AutoFusion, EmptyHistogramIsRefused)
{
  EXPECT_THROW(fitAutoRule(emptyHistogram(4)), std::invalid_argument);
}

namespace
{
/// Four voxels of two 4-bin models: both valid in cell (0, 3), B only, both valid in cell
/// (3, 0), neither.
void fourVoxels(QuantizedModel& a, QuantizedModel& b)
{
  a.binCount = b.binCount = 4;
  a.bins = { 0, kInvalidBin, 3, kInvalidBin };
  b.bins = { 3, 2, 0, kInvalidBin };
}
} // namespace

TEST(AutoFusion, VoxelsValidInOneModelTakeThatModel)
{
  const AutoFusionRule rule = fitAutoRule(histogramOfCells(4, { { 0, 3, 10 }, { 3, 0, 10 } }));
  QuantizedModel a, b;
  fourVoxels(a, b);
  uint8_t source[4];
  decideAutoSource(rule, a, b, source);
  EXPECT_EQ(source[1], 1); // only B valid
  EXPECT_EQ(source[3], 0); // neither: A
  EXPECT_EQ(source[0], rule.cellShows[0 * 4 + 3]);
  EXPECT_EQ(source[2], rule.cellShows[3 * 4 + 0]);
  QuantizedModel wrong = a;
  wrong.binCount = 5;
  EXPECT_THROW(decideAutoSource(rule, wrong, b, source), std::invalid_argument);
}

TEST(AutoFusion, ClassLabelsAreTheCellsClassesPlusOne)
{
  const AutoFusionRule rule = fitAutoRule(histogramOfCells(4, { { 0, 3, 10 }, { 3, 0, 10 } }));
  ASSERT_EQ(rule.cellClass.size(), rule.cellShows.size());
  QuantizedModel a, b;
  fourVoxels(a, b);
  uint8_t label[4];
  decideAutoClass(rule, a, b, label);
  EXPECT_EQ(label[0], rule.cellClass[0 * 4 + 3] + 1);
  EXPECT_EQ(label[2], rule.cellClass[3 * 4 + 0] + 1);
  EXPECT_NE(label[0], label[2]); // two cells far apart: two classes
  EXPECT_EQ(label[1], kNoAutoClass); // valid in one model only
  EXPECT_EQ(label[3], kNoAutoClass);
  for (size_t cell : { size_t(0 * 4 + 3), size_t(3 * 4 + 0) })
  {
    // A cell with voxels shows its class's model.
    EXPECT_EQ(rule.cellShows[cell], rule.classes[rule.cellClass[cell]].shows);
  }
}

namespace
{
/// A CT/MR pair's body: most of the foreground in a few bins of A (the CT's soft tissue)
/// and spread over B (the MR shows what lies inside), with bone (A apart, B dark), a
/// partial-volume rim of air and fat (B bright).
JointHistogram bodyLike()
{
  JointHistogram h = emptyHistogram(128);
  addBlob(h, 60, 60, 1.5, 400000); // the body: narrow in A; its spread in B comes next
  addBlob(h, 61, 45, 1.5, 150000);
  addBlob(h, 59, 75, 1.5, 150000);
  addBlob(h, 110, 12, 3, 20000); // bone
  addBlob(h, 20, 40, 3, 15000);  // air at the skin
  addBlob(h, 64, 115, 2, 15000); // fat
  return h;
}
} // namespace

TEST(AutoFusion, TheBodyShowsTheModelThatVariesInsideIt)
{
  const AutoFusionRule rule = fitAutoRule(bodyLike(), 4);
  const AutoClass* body = nullptr;
  for (const AutoClass& c : rule.classes)
  {
    if (c.share >= kAutoDominantShare)
    {
      body = &c;
    }
  }
  ASSERT_NE(body, nullptr) << rule.describe();
  // The body stands apart about as well in either model; B varies inside it, A does not.
  EXPECT_LE(std::fabs(body->confusionA - body->confusionB),
    kAutoTie * std::max(body->confusionA, body->confusionB)) << rule.describe();
  EXPECT_GT(body->withinB, body->withinA);
  EXPECT_EQ(body->shows, 1) << rule.describe();
  EXPECT_LT(body->confusionA, body->confusionB) << "the confusions alone would pick A";
  for (const AutoClass& c : rule.classes)
  {
    if (c.meanA > 90) // the bone stands apart in A
    {
      EXPECT_EQ(c.shows, 0) << rule.describe();
    }
  }
}

TEST(AutoFusion, TwoClassesOnOneClusterAreMerged)
{
  // One round blob and a small far one, fitted with 5 classes: whatever EM does with the
  // spare classes, no two classes of the rule lie within kAutoDuplicateDistance shared
  // deviations of each other.
  JointHistogram h = emptyHistogram(64);
  addBlob(h, 20, 20, 3, 100000);
  addBlob(h, 50, 50, 2, 5000);
  const AutoFusionRule rule = fitAutoRule(h, 5);
  for (size_t c = 0; c < rule.classes.size(); ++c)
  {
    for (size_t q = c + 1; q < rule.classes.size(); ++q)
    {
      const double da = rule.classes[c].meanA - rule.classes[q].meanA;
      const double db = rule.classes[c].meanB - rule.classes[q].meanB;
      EXPECT_GE(da * da / rule.varianceA + db * db / rule.varianceB,
        kAutoDuplicateDistance * kAutoDuplicateDistance) << rule.describe();
    }
  }
  double total = 0.0;
  for (const AutoClass& c : rule.classes)
  {
    total += c.share;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}
