// SPDX-License-Identifier: BSD-3-Clause
// SPEC 13's viewpoint-class channel, the opacity fit (Rendering/Core/ViewpointVisibility.h)
// and the transfer functions built on them (AutomaticTransferFunctions.h).
#include "AutomaticTransferFunctions.h"
#include "ParallelFor.h"
#include "ViewpointVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

using namespace infofusion;
using namespace infofusion::render;

namespace
{
/// A 32^3 volume: class 1 a ball of radius `inner` at the centre, class 2 the shell out to
/// radius `outer`, empty outside.
ClassVolume nestedBalls(double inner, double outer)
{
  ClassVolume v;
  v.shape = GridShape{ 32, 32, 32 };
  v.classes = 2;
  v.label.resize(static_cast<size_t>(v.shape.voxelCount()));
  for (int64_t z = 0; z < 32; ++z)
    for (int64_t y = 0; y < 32; ++y)
      for (int64_t x = 0; x < 32; ++x)
      {
        const double r = std::sqrt((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5));
        v.label[static_cast<size_t>(v.shape.index(x, y, z))] = r <= inner ? 1 : r <= outer ? 2 : 0;
      }
  return v;
}
} // namespace

TEST(ViewpointVisibility, TwelveUnitViewpointsInOppositePairs)
{
  const auto views = icosahedronViewpoints();
  ASSERT_EQ(views.size(), 12u);
  for (const auto& v : views)
  {
    EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.0, 1e-12);
    int opposite = 0;
    for (const auto& w : views)
    {
      opposite += std::fabs(v[0] + w[0]) + std::fabs(v[1] + w[1]) + std::fabs(v[2] + w[2]) < 1e-12;
    }
    EXPECT_EQ(opposite, 1);
  }
}

TEST(ViewpointVisibility, AnOpaqueShellHidesWhatItEncloses)
{
  const ClassVolume v = nestedBalls(6.0, 12.0);
  const ChannelVisibility hidden = classVisibility(v, { 0.5, 1.0 }, icosahedronViewpoints());
  EXPECT_EQ(hidden.p[0], 0.0);
  EXPECT_DOUBLE_EQ(hidden.p[1], 1.0);
  // A transparent shell shows the core, which then takes more than its volume's share
  // per sample seen (nothing in front of it).
  const ChannelVisibility open = classVisibility(v, { 0.5, 0.01 }, icosahedronViewpoints());
  EXPECT_GT(open.p[0], 0.5);
  EXPECT_NEAR(open.p[0] + open.p[1], 1.0, 1e-12);
  ASSERT_EQ(open.visibility.size(), 24u);
  for (double x : open.visibility)
  {
    EXPECT_GT(x, 0.0);
  }
}

TEST(ViewpointVisibility, SameChannelForAnyThreadCount)
{
  const ClassVolume v = nestedBalls(5.0, 13.0);
  setThreadCount(1);
  const ChannelVisibility one = classVisibility(v, { 0.3, 0.07 }, icosahedronViewpoints());
  setThreadCount(3);
  const ChannelVisibility three = classVisibility(v, { 0.3, 0.07 }, icosahedronViewpoints());
  setThreadCount(0);
  EXPECT_EQ(one.visibility, three.visibility); // bit for bit
  EXPECT_EQ(one.p, three.p);
}

TEST(ViewpointVisibility, TheFitReachesAUniformTarget)
{
  const ClassVolume v = nestedBalls(6.0, 13.0);
  const OpacityFit fit = fitClassOpacities(v, { 1.0, 1.0 }, icosahedronViewpoints());
  EXPECT_LT(fit.kl, 0.01) << "p " << fit.p[0] << " " << fit.p[1];
  EXPECT_NEAR(fit.p[0], 0.5, 0.06);
  // The shell in front must be the more transparent for the core to be seen as much.
  EXPECT_LT(fit.opacity[1], fit.opacity[0]);
  for (double a : fit.opacity)
  {
    EXPECT_GE(a, kMinimumClassOpacity);
    EXPECT_LE(a, kMaximumClassOpacity);
  }
  EXPECT_DOUBLE_EQ(klDivergenceBits(fit.p, fit.q), fit.kl);
  EXPECT_GE(fit.iterations, 1);
}

TEST(ViewpointVisibility, KlDivergenceInBits)
{
  EXPECT_DOUBLE_EQ(klDivergenceBits({ 0.5, 0.5 }, { 0.5, 0.5 }), 0.0);
  EXPECT_DOUBLE_EQ(klDivergenceBits({ 1.0, 0.0 }, { 0.5, 0.5 }), 1.0);
  EXPECT_TRUE(std::isinf(klDivergenceBits({ 0.5, 0.5 }, { 1.0, 0.0 })));
}

TEST(ViewpointVisibility, BadInputsAreRefused)
{
  ClassVolume v = nestedBalls(6.0, 12.0);
  const auto views = icosahedronViewpoints();
  EXPECT_THROW(classVisibility(v, { 0.5 }, views), std::invalid_argument);
  EXPECT_THROW(classVisibility(v, { 0.5, 1.5 }, views), std::invalid_argument);
  EXPECT_THROW(fitClassOpacities(v, { 0.0, 0.0 }, views), std::invalid_argument);
  v.label[0] = 3;
  EXPECT_THROW(classVisibility(v, { 0.5, 0.5 }, views), std::invalid_argument);
  v.label.pop_back();
  EXPECT_THROW(classVisibility(v, { 0.5, 0.5 }, views), std::invalid_argument);
}

namespace
{
/// Three classes on a 48^3 grid of 1.5 mm: a body (label 1, shown from B) around a bone
/// core (label 2, from A) with a small lesion (label 3, from B) inside the body.
struct ThreeClasses
{
  GridShape shape{ 48, 48, 48 };
  std::vector<uint8_t> label;
  std::vector<float> a, b;
  ThreeClasses()
  {
    for (int64_t z = 0; z < 48; ++z)
      for (int64_t y = 0; y < 48; ++y)
        for (int64_t x = 0; x < 48; ++x)
        {
          const double r = std::sqrt((x - 23.5) * (x - 23.5) + (y - 23.5) * (y - 23.5) + (z - 23.5) * (z - 23.5));
          const double rl = std::sqrt((x - 30.0) * (x - 30.0) + (y - 23.5) * (y - 23.5) + (z - 23.5) * (z - 23.5));
          const uint8_t l = r <= 6 ? 2 : rl <= 3 ? 3 : r <= 20 ? 1 : 0;
          const double wobble = static_cast<double>((x * 7 + y * 13 + z * 5) % 11) / 10.0; // 0 .. 1
          label.push_back(l);
          a.push_back(static_cast<float>(l == 2 ? 1000 + 50 * wobble : l ? 40 + 4 * wobble : -1000));
          b.push_back(static_cast<float>(l == 3 ? 0.9 : l == 2 ? 0.1 : l ? 0.5 + 0.05 * wobble : 0.0));
        }
  }
};
} // namespace

TEST(AutomaticTransferFunctions, EveryClassAPlateauInItsModelAndAHueOfItsOwn)
{
  const ThreeClasses s;
  const std::vector<uint8_t> shows = { 1, 0, 1 };
  const AutomaticTransferFunctions tf = computeAutomaticTransferFunctions(
    s.shape, { 1.5, 1.5, 1.5 }, s.label.data(), s.a.data(), s.b.data(), shows, 24);
  ASSERT_EQ(tf.classes.size(), 3u);
  EXPECT_EQ(tf.coarse.nx, 24);
  const ClassTransferFunction& body = tf.classes[0];
  const ClassTransferFunction& bone = tf.classes[1];
  const ClassTransferFunction& lesion = tf.classes[2];
  EXPECT_EQ(body.model, 1);
  EXPECT_EQ(bone.model, 0);
  EXPECT_GE(body.lo, 0.5 - 1e-6);
  EXPECT_LE(body.hi, 0.55 + 1e-6);
  EXPECT_GE(bone.lo, 1000.0 - 1e-3);
  EXPECT_LE(bone.hi, 1050.0 + 1e-3);
  EXPECT_FLOAT_EQ(static_cast<float>(lesion.lo), 0.9f);
  // A uniform target: every class near a third of the visibility.
  for (const ClassTransferFunction& c : tf.classes)
  {
    EXPECT_NEAR(c.q, 1.0 / 3.0, 1e-12);
    EXPECT_GT(c.p, 0.2) << "class " << c.label;
    EXPECT_GE(c.opacity, kMinimumClassOpacity);
    EXPECT_LE(c.opacity, kMaximumClassOpacity);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_LT(c.dark[k], c.light[k]); // lighter with the intensity
    }
  }
  EXPECT_LT(tf.kl, 0.05);
  // The body in front is the most transparent.
  EXPECT_LT(body.opacity, bone.opacity);
  EXPECT_NE(classHue(1), classHue(2));
  EXPECT_NE(classHue(2), classHue(3));
  EXPECT_EQ(classHue(1), classHue(11)); // the palette repeats
}

TEST(AutomaticTransferFunctions, SameForAnyThreadCountAndRefusesBadLabels)
{
  ThreeClasses s;
  const std::vector<uint8_t> shows = { 1, 0, 1 };
  setThreadCount(1);
  const AutomaticTransferFunctions one = computeAutomaticTransferFunctions(
    s.shape, { 1, 1, 1 }, s.label.data(), s.a.data(), s.b.data(), shows, 24);
  setThreadCount(3);
  const AutomaticTransferFunctions three = computeAutomaticTransferFunctions(
    s.shape, { 1, 1, 1 }, s.label.data(), s.a.data(), s.b.data(), shows, 24);
  setThreadCount(0);
  ASSERT_EQ(one.classes.size(), three.classes.size());
  for (size_t c = 0; c < one.classes.size(); ++c)
  {
    EXPECT_EQ(one.classes[c].opacity, three.classes[c].opacity); // bit for bit
    EXPECT_EQ(one.classes[c].p, three.classes[c].p);
  }
  EXPECT_THROW(computeAutomaticTransferFunctions(s.shape, { 1, 1, 1 }, s.label.data(), s.a.data(),
                 s.b.data(), { 1, 0 }, 24),
    std::invalid_argument); // label 3 above two classes
  std::fill(s.label.begin(), s.label.end(), uint8_t(0));
  EXPECT_THROW(computeAutomaticTransferFunctions(s.shape, { 1, 1, 1 }, s.label.data(), s.a.data(),
                 s.b.data(), shows, 24),
    std::invalid_argument); // nothing labelled
}
