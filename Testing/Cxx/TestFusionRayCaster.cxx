// SPDX-License-Identifier: BSD-3-Clause
// The VTK-free ray caster (SPEC section 8) against closed forms, and its invariances:
// thread count, macro-cell leaping, the two cropping paths.
#include "FusionRayCaster.h"
#include "FusionVolume.h"
#include "ModelClassification.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace render = infofusion::render;

namespace
{

/// An orthographic view straight down +z: ray (px, py) runs through voxel column (px, py)
/// from z = 0 (near plane) to z = nz - 1 (far plane).
render::RayCastView AxialView(int nx, int ny, int nz)
{
  render::RayCastView view;
  view.ndcToIndex = { { nx / 2.0, 0, 0, nx / 2.0 - 0.5, 0, ny / 2.0, 0, ny / 2.0 - 0.5, 0, 0,
    (nz - 1) / 2.0, (nz - 1) / 2.0, 0, 0, 0, 1 } };
  view.indexToWorld = { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  view.viewport = { { nx, ny } };
  view.rect = { { 0, 0, nx, ny } };
  return view;
}

/// An oblique perspective view (a projective NDC-to-index map) over a 64 x 64 image.
render::RayCastView ObliqueView(int nx, int ny, int nz)
{
  render::RayCastView view;
  const double c = std::cos(0.5), s = std::sin(0.5);
  const double sx = nx * 0.8, sy = ny * 0.8, sz = nz * 1.5;
  // rotation about y of a box scaled to the volume, centred on it, with a mild
  // perspective (w grows towards the far plane).
  view.ndcToIndex = { { c * sx / 2, 0, s * sz / 2, nx / 2.0, 0, sy / 2, 0.1 * sy, ny / 2.0,
    -s * sx / 2, 0, c * sz / 2, nz / 2.0, 0, 0, 0.05, 1 } };
  view.indexToWorld = { { 1.2, 0, 0, 0, 1.0, 0, 0, 0, 2.5 } };
  view.viewport = { { 64, 64 } };
  view.rect = { { 0, 0, 64, 64 } };
  return view;
}

/// A fused volume of A, B and w (any arithmetic types) on a dims[0] x dims[1] x dims[2] grid.
template <typename TA, typename TB, typename TW>
void Fill(render::FusionVolume& volume, const int dims[3], const TA* a, const TB* b, const TW* w)
{
  volume.reset(dims);
  volume.setChannel(render::FusionVolume::ModelA, a);
  volume.setChannel(render::FusionVolume::ModelB, b);
  volume.setChannel(render::FusionVolume::Weight, w);
  volume.finish();
}

std::vector<float> ConstantTable(float r, float g, float b, float a)
{
  return { r, g, b, a, r, g, b, a };
}

/// A ramp of n entries: colour and opacity rising from 0 at lo to `top` at hi, with the
/// lowest `zeroFraction` of the range fully transparent.
std::vector<float> RampTable(int n, float top, double zeroFraction, int channel)
{
  std::vector<float> t(4 * n);
  for (int i = 0; i < n; ++i)
  {
    const float x = float(i) / (n - 1);
    t[4 * i] = channel == 0 ? x : 0.3f * x;
    t[4 * i + 1] = channel == 1 ? x : 0.2f;
    t[4 * i + 2] = 1.0f - x;
    t[4 * i + 3] = x < zeroFraction ? 0.0f : top * x;
  }
  return t;
}

/// A fused volume of A, B and w, each model classified by one colour and opacity (a
/// ConstantTable) over the transfer function range [0, top], cast along AxialView.
struct ConstantModels
{
  int dims[3];
  render::FusionVolume volume;
  render::ModelClassification classA, classB;
  ConstantModels(const int grid[3],
    const float* a,
    const float* b,
    const float* w,
    const std::vector<float>& tableA,
    double topA,
    const std::vector<float>& tableB,
    double topB)
    : dims{ grid[0], grid[1], grid[2] }
  {
    Fill(volume, dims, a, b, w);
    classA.assign(tableA, 0.0, topA, volume.rangeA());
    classB.assign(tableB, 0.0, topB, volume.rangeB());
  }

  std::vector<uint8_t> CastAxial(const render::RayCastSettings& s,
    render::RayCastStatistics* stats = nullptr) const
  {
    std::vector<uint8_t> image(size_t(dims[0]) * dims[1] * 4);
    const auto view = AxialView(dims[0], dims[1], dims[2]);
    render::castRays(volume, classA, classB, view, s, image.data(), stats);
    return image;
  }
};

uint8_t ExpectedByte(double v)
{
  return static_cast<uint8_t>(std::lround(std::min(1.0, std::max(0.0, v)) * 255.0));
}

struct Scene
{
  int dims[3] = { 40, 36, 30 };
  std::vector<float> a, b, w;
  render::FusionVolume volume;
  render::ModelClassification classA, classB;
  render::RayCastSettings settings; ///< what Render casts with

  /// A: a bright sphere in a dark (transparent) background; B: a smooth wave; w: B in
  /// the upper half of x, with a soft transition. Rendered with the default settings but
  /// for the sample distance.
  explicit Scene(double sampleDistance = render::RayCastSettings().sampleDistance)
  {
    settings.sampleDistance = sampleDistance;
    const int64_t n = int64_t(dims[0]) * dims[1] * dims[2];
    a.resize(n);
    b.resize(n);
    w.resize(n);
    for (int z = 0; z < dims[2]; ++z)
    {
      for (int y = 0; y < dims[1]; ++y)
      {
        for (int x = 0; x < dims[0]; ++x)
        {
          const int64_t i = (int64_t(z) * dims[1] + y) * dims[0] + x;
          const double r = std::sqrt((x - 20.0) * (x - 20.0) + (y - 18.0) * (y - 18.0) +
            (z - 15.0) * (z - 15.0));
          a[i] = static_cast<float>(r < 11.0 ? 1000.0 - 40.0 * r : 5.0 * ((x * 7 + y * 3) % 5));
          b[i] = static_cast<float>(r < 13.0 ? 50.0 + 40.0 * std::sin(0.4 * x) * std::cos(0.3 * z) : 0.0);
          w[i] = static_cast<float>(std::min(1.0, std::max(0.0, (x - 18.0) / 4.0)));
        }
      }
    }
    Fill(volume, dims, a.data(), b.data(), w.data());
    classA.assign(RampTable(256, 0.2f, 0.3, 0), 0.0, 1000.0, volume.rangeA());
    classB.assign(RampTable(256, 0.15f, 0.5, 1), 0.0, 90.0, volume.rangeB());
  }

  /// The views of the whole scene: ObliqueView's perspective, or AxialView's down +z.
  render::RayCastView Oblique() const { return ObliqueView(dims[0], dims[1], dims[2]); }
  render::RayCastView Axial() const { return AxialView(dims[0], dims[1], dims[2]); }

  std::vector<uint8_t> Render(const render::RayCastView& view,
    render::RayCastStatistics* stats = nullptr) const
  {
    std::vector<uint8_t> image(size_t(view.rect[2]) * view.rect[3] * 4, 7);
    render::castRays(volume, classA, classB, view, settings, image.data(), stats);
    return image;
  }
};

int64_t CountOpaquePixels(const std::vector<uint8_t>& image)
{
  int64_t count = 0;
  for (size_t i = 3; i < image.size(); i += 4)
  {
    count += image[i] > 0;
  }
  return count;
}

} // namespace

// One constant model along an axial ray: n samples of opacity alpha, each corrected to
// 1 - (1 - alpha)^(d/u), composite to 1 - (1 - alpha)^(n d / u); colour = c * that.
TEST(FusionRayCaster, ConstantSlabMatchesClosedForm)
{
  const int dims[3] = { 4, 3, 9 };
  const int64_t n = 4 * 3 * 9;
  std::vector<float> a(n, 100.0f), b(n, 7.0f);
  for (double weight : { 0.0, 1.0, 0.5 })
  {
    std::vector<float> w(n, static_cast<float>(weight));
    const auto tableA = ConstantTable(0.2f, 0.4f, 0.6f, 0.1f);
    const auto tableB = ConstantTable(0.9f, 0.1f, 0.0f, 0.3f);
    const ConstantModels slab(dims, a.data(), b.data(), w.data(), tableA, 200.0, tableB, 20.0);
    render::RayCastSettings settings;
    settings.sampleDistance = 0.5;
    settings.unitDistanceA = 1.0;
    settings.unitDistanceB = 1.0;
    settings.terminationOpacity = 2.0f; // never: the closed form has no termination
    const std::vector<uint8_t> image = slab.CastAxial(settings);

    const double alpha = (1 - weight) * 0.1 + weight * 0.3;
    const int samples = 17; // z = 0, 0.5, ..., 8
    const double total = 1.0 - std::pow(1.0 - alpha, samples * 0.5);
    const double colour[3] = { (1 - weight) * 0.2 + weight * 0.9, (1 - weight) * 0.4 + weight * 0.1,
      (1 - weight) * 0.6 };
    for (int p = 0; p < 12; ++p)
    {
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_NEAR(image[4 * p + c], ExpectedByte(colour[c] * total), 1) << "w " << weight << " channel " << c;
      }
      EXPECT_NEAR(image[4 * p + 3], ExpectedByte(total), 1) << "w " << weight;
    }
  }
}

// A sample's opacity ends the ray once the accumulated opacity reaches the threshold.
TEST(FusionRayCaster, EarlyTerminationStopsAtThreshold)
{
  const int dims[3] = { 2, 2, 50 };
  std::vector<float> a(200, 1.0f), w(200, 0.0f);
  const auto halfOpaque = ConstantTable(1, 1, 1, 0.5f);
  const ConstantModels column(dims, a.data(), a.data(), w.data(), halfOpaque, 2.0, halfOpaque, 2.0);
  render::RayCastSettings settings;
  settings.terminationOpacity = 0.9f;
  render::RayCastStatistics stats;
  const std::vector<uint8_t> image = column.CastAxial(settings, &stats);
  // 1 - 0.5^k >= 0.9 first at k = 4 samples.
  EXPECT_EQ(stats.samples, 4 * 4);
  EXPECT_EQ(image[3], ExpectedByte(1 - std::pow(0.5, 4)));
}

TEST(FusionRayCaster, IdenticalForAnyThreadCount)
{
  Scene scene(0.7);
  scene.settings.shade = true;
  const auto view = scene.Oblique();
  scene.settings.threads = 1;
  const auto reference = scene.Render(view);
  ASSERT_GT(CountOpaquePixels(reference), 500);
  for (int threads : { 2, 3, 7 })
  {
    scene.settings.threads = threads;
    EXPECT_EQ(scene.Render(view), reference) << threads << " threads";
  }
}

// Leaping only skips samples that add nothing, so the image is the same to the byte,
// with fewer samples classified.
TEST(FusionRayCaster, MacroCellLeapingChangesNoPixel)
{
  Scene scene(0.5);
  for (const auto& view : { scene.Oblique(), scene.Axial() })
  {
    render::RayCastStatistics leaping, marching;
    scene.settings.leapEmptySpace = true;
    const auto withLeaps = scene.Render(view, &leaping);
    scene.settings.leapEmptySpace = false;
    const auto without = scene.Render(view, &marching);
    EXPECT_EQ(withLeaps, without);
    EXPECT_GT(leaping.leapedMacroCells, 0);
    EXPECT_LT(leaping.samples, marching.samples);
    EXPECT_EQ(marching.leapedMacroCells, 0);
  }
}

// The sub-volume fast path (rays clipped to the box) and the general 27-region test
// agree where they describe the same region, and cropping removes exactly the columns
// outside it.
TEST(FusionRayCaster, CroppingPathsAgree)
{
  Scene scene(0.5);
  const auto view = scene.Axial();
  const auto full = scene.Render(view);
  scene.settings.cropping = true;
  scene.settings.croppingPlanes = { { 10.0, 24.0, -1.0, 100.0, -1.0, 100.0 } };
  scene.settings.croppingFlags = 0x2000;
  const auto subVolume = scene.Render(view);
  int general = 0;
  for (int z = 0; z < 3; ++z)
  {
    for (int y = 0; y < 3; ++y)
    {
      general |= 1 << (1 + 3 * y + 9 * z);
    }
  }
  scene.settings.croppingFlags = general;
  const auto regions = scene.Render(view);
  EXPECT_EQ(subVolume, regions);
  int64_t kept = 0;
  for (int y = 0; y < scene.dims[1]; ++y)
  {
    for (int x = 0; x < scene.dims[0]; ++x)
    {
      const size_t p = 4 * (size_t(y) * scene.dims[0] + x);
      for (int c = 0; c < 4; ++c)
      {
        if (x >= 10 && x <= 24)
        {
          ASSERT_EQ(subVolume[p + c], full[p + c]) << x << "," << y;
          kept += subVolume[p + 3] > 0 && c == 3;
        }
        else
        {
          ASSERT_EQ(subVolume[p + c], 0) << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(kept, 100);
  // Inverting the mask keeps the complement: together they cover what the full image shows.
  scene.settings.croppingFlags = 0x7FFFFFF & ~general;
  const auto outside = scene.Render(view);
  for (int x = 10; x <= 24; ++x)
  {
    EXPECT_EQ(outside[4 * x + 3], 0);
  }
  EXPECT_GT(CountOpaquePixels(outside), 0);
}

// w = 0 shows only A, w = 1 only B: changing the other model's table changes nothing.
TEST(FusionRayCaster, WeightSelectsTheModel)
{
  Scene scene;
  for (float weight : { 0.0f, 1.0f })
  {
    std::vector<float> w(scene.w.size(), weight);
    render::FusionVolume volume;
    Fill(volume, scene.dims, scene.a.data(), scene.b.data(), w.data());
    render::ModelClassification other;
    other.assign(ConstantTable(1, 0, 1, 0.9f), 0.0, 1.0, weight == 0 ? volume.rangeB() : volume.rangeA());
    render::RayCastSettings settings;
    const auto view = scene.Oblique();
    std::vector<uint8_t> one(64 * 64 * 4), two(64 * 64 * 4);
    render::castRays(volume, scene.classA, scene.classB, view, settings, one.data());
    if (weight == 0)
    {
      render::castRays(volume, scene.classA, other, view, settings, two.data());
    }
    else
    {
      render::castRays(volume, other, scene.classB, view, settings, two.data());
    }
    EXPECT_EQ(one, two) << "w = " << weight;
    EXPECT_GT(CountOpaquePixels(one), 100);
  }
}

// Jitter moves each ray's samples by a pixel-hashed fraction of a step: a different
// image of the same coverage, still identical for any thread count and with leaping.
TEST(FusionRayCaster, JitterIsDeterministic)
{
  Scene scene(0.8);
  const auto view = scene.Oblique();
  const auto regular = scene.Render(view);
  scene.settings.jitter = true;
  scene.settings.threads = 1;
  const auto jittered = scene.Render(view);
  EXPECT_NE(regular, jittered);
  scene.settings.threads = 3;
  EXPECT_EQ(scene.Render(view), jittered);
  scene.settings.leapEmptySpace = false;
  EXPECT_EQ(scene.Render(view), jittered);
  const int64_t a = CountOpaquePixels(regular), b = CountOpaquePixels(jittered);
  EXPECT_NEAR(double(a), double(b), 0.02 * a);
}

TEST(FusionRayCaster, ShadingDarkensAndBrightensButKeepsCoverage)
{
  Scene scene;
  const auto view = scene.Oblique();
  const auto flat = scene.Render(view);
  scene.settings.shade = true;
  const auto shaded = scene.Render(view);
  EXPECT_NE(flat, shaded);
  // Shading changes colour, never opacity.
  for (size_t i = 3; i < flat.size(); i += 4)
  {
    ASSERT_EQ(flat[i], shaded[i]);
  }
}

TEST(ModelClassification, MaxOpacityCoversEveryCodeInRange)
{
  render::FusionVolume::Range codes{ -50.0, 300.0 };
  std::vector<float> table(4 * 100);
  for (int i = 0; i < 100; ++i)
  {
    table[4 * i + 3] = (i % 17 == 3) ? 0.01f * i : 0.0f;
  }
  render::ModelClassification c;
  c.assign(table, 0.0, 250.0, codes);
  for (int lo = 0; lo < 65536; lo += 997)
  {
    for (int hi = lo; hi < 65536; hi += 1531)
    {
      float brute = 0.0f;
      for (int code = lo; code <= hi; code += 1)
      {
        const float p = std::min(99.0f, std::max(0.0f, code * c.scale() + c.offset()));
        const int i = std::min(98, int(p));
        brute = std::max({ brute, table[4 * i + 3], table[4 * i + 7] });
      }
      ASSERT_GE(c.maxOpacity(uint16_t(lo), uint16_t(hi)), brute) << lo << ".." << hi;
    }
  }
  // A range entirely inside the transparent part is transparent.
  const uint16_t below = 0; // code 0 is -50, clamped to the table's first entry
  EXPECT_EQ(c.maxOpacity(below, below), 0.0f);
}

TEST(FusionVolume, CodesRangesAndNaN)
{
  const int dims[3] = { 2, 2, 2 };
  const double a[8] = { -10, 0, 10, std::numeric_limits<double>::quiet_NaN(), 5, 5, 5, 5 };
  const uint8_t w[8] = { 0, 1, 1, 0, 2, 0, 0, 0 };
  render::FusionVolume v;
  Fill(v, dims, a, a, w);
  EXPECT_EQ(v.rangeA().lo, -10);
  EXPECT_EQ(v.rangeA().hi, 10);
  const uint16_t* voxels = v.voxels();
  const int k = render::FusionVolume::kStride; // codes per voxel
  EXPECT_EQ(voxels[0 * k], 0);      // minimum
  EXPECT_EQ(voxels[1 * k], 32768);  // 0 is half way: round(0.5 * 65535)
  EXPECT_EQ(voxels[2 * k], 65535);  // maximum
  EXPECT_EQ(voxels[3 * k], 0);      // NaN codes as the minimum
  EXPECT_EQ(voxels[4 * k + 2], 65535); // w = 2 clamps to 1
  EXPECT_EQ(v.macroDimensions()[0], 1);
  EXPECT_EQ(v.macroRanges()[1], 65535);
}

TEST(FusionRayCaster, BadInputThrows)
{
  render::FusionVolume v;
  const int flat[3] = { 5, 5, 1 };
  EXPECT_THROW(v.reset(flat), std::invalid_argument);
  render::ModelClassification c;
  EXPECT_THROW(c.assign({ 0, 0, 0, 1 }, 0, 1, {}), std::invalid_argument);
  EXPECT_THROW(c.assign(ConstantTable(0, 0, 0, 1), 1, 1, {}), std::invalid_argument);
  EXPECT_THROW(c.assign(ConstantTable(0, 0, 0, 2), 0, 1, {}), std::invalid_argument);
  std::vector<uint8_t> image(16);
  EXPECT_THROW(render::castRays(v, c, c, AxialView(2, 2, 2), {}, image.data()), std::invalid_argument);
  Scene scene;
  render::RayCastSettings settings;
  settings.sampleDistance = 0.0;
  std::vector<uint8_t> big(64 * 64 * 4);
  EXPECT_THROW(render::castRays(scene.volume, scene.classA, scene.classB,
                 ObliqueView(40, 36, 30), settings, big.data()),
    std::invalid_argument);
}

namespace
{
/// The scene's points lo..hi (inclusive) along `axis` as a volume of its own, A and B coded
/// over the whole scene's ranges (as the VTK mapper codes a piece of a distributed image).
render::FusionVolume MakePiece(const Scene& scene, int axis, int lo, int hi)
{
  int dims[3] = { scene.dims[0], scene.dims[1], scene.dims[2] };
  dims[axis] = hi - lo + 1;
  const int64_t n = int64_t(dims[0]) * dims[1] * dims[2];
  std::vector<float> a(n), b(n), w(n);
  for (int z = 0; z < dims[2]; ++z)
  {
    for (int y = 0; y < dims[1]; ++y)
    {
      for (int x = 0; x < dims[0]; ++x)
      {
        int q[3] = { x, y, z };
        q[axis] += lo;
        const int64_t from = (int64_t(q[2]) * scene.dims[1] + q[1]) * scene.dims[0] + q[0];
        const int64_t to = (int64_t(z) * dims[1] + y) * dims[0] + x;
        a[to] = scene.a[from];
        b[to] = scene.b[from];
        w[to] = scene.w[from];
      }
    }
  }
  render::FusionVolume piece;
  piece.reset(dims);
  piece.setChannel(render::FusionVolume::ModelA, a.data(), scene.volume.rangeA());
  piece.setChannel(render::FusionVolume::ModelB, b.data(), scene.volume.rangeB());
  piece.setChannel(render::FusionVolume::Weight, w.data());
  piece.finish();
  return piece;
}
} // namespace

// Distributed rendering: two pieces sharing a layer of points, each cast on the whole
// volume's lattice, take exactly the whole volume's samples between them (none twice, none
// lost, also for rays that run inside the shared face), and their pictures composited front
// to back (premultiplied "over", as IceT's ordered compositing does) give the whole picture
// up to the rounding of the two 8-bit pictures.
TEST(FusionRayCaster, PiecesCompositeToTheWholeImage)
{
  Scene scene(0.5);
  render::RayCastSettings& settings = scene.settings;
  settings.leapEmptySpace = false;    // so that sample counts add up
  settings.terminationOpacity = 2.0f; // no early termination either
  for (int axis : { 2, 0 }) // across the rays (+z), and along them (some rays in the face)
  {
    for (bool jitter : { false, true })
    {
      const render::RayCastView view = scene.Axial();
      settings.jitter = jitter;
      render::RayCastStatistics wholeStats;
      const std::vector<uint8_t> whole = scene.Render(view, &wholeStats);

      const int split = 15;
      const render::FusionVolume front = MakePiece(scene, axis, 0, split);
      const render::FusionVolume back = MakePiece(scene, axis, split, scene.dims[axis] - 1);
      render::RayCastView frontView = view, backView = view;
      frontView.wholeDims = backView.wholeDims = { { scene.dims[0], scene.dims[1], scene.dims[2] } };
      backView.offset[axis] = split;
      std::vector<uint8_t> f(whole.size()), b(whole.size());
      render::RayCastStatistics fs, bs;
      render::castRays(front, scene.classA, scene.classB, frontView, settings, f.data(), &fs);
      render::castRays(back, scene.classA, scene.classB, backView, settings, b.data(), &bs);
      EXPECT_EQ(fs.samples + bs.samples, wholeStats.samples)
        << "axis " << axis << ", jitter " << jitter;
      int largest = 0;
      for (size_t i = 0; i < whole.size(); i += 4)
      {
        const double keep = 1.0 - f[i + 3] / 255.0;
        for (int c = 0; c < 4; ++c)
        {
          const double over = f[i + c] + keep * b[i + c];
          largest = std::max(largest, int(std::lround(std::abs(over - whole[i + c]))));
        }
      }
      EXPECT_LE(largest, 1) << "axis " << axis << ", jitter " << jitter;
    }
  }
}
