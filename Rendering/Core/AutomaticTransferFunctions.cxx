// SPDX-License-Identifier: BSD-3-Clause
#include "AutomaticTransferFunctions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace infofusion
{
namespace render
{
namespace
{
/// The value at quantile `f` of `values` (reordered), by the nearest rank.
double quantile(std::vector<float>& values, double f)
{
  const size_t k = static_cast<size_t>(std::floor(f * static_cast<double>(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return static_cast<double>(values[k]);
}

/// The stride that brings `n` voxels to at most `side`.
int64_t strideFor(int64_t n, int side)
{
  return std::max<int64_t>(1, (n + side - 1) / side);
}
} // namespace

std::array<double, 3> classHue(int label)
{
  // Tableau 10: distinct hues, none of them grey.
  static const std::array<std::array<double, 3>, 10> palette = { {
    { 0.306, 0.475, 0.655 }, { 0.949, 0.557, 0.169 }, { 0.882, 0.341, 0.349 },
    { 0.463, 0.718, 0.698 }, { 0.349, 0.631, 0.310 }, { 0.929, 0.788, 0.282 },
    { 0.690, 0.478, 0.631 }, { 1.000, 0.616, 0.655 }, { 0.612, 0.459, 0.373 },
    { 0.729, 0.690, 0.675 },
  } };
  return palette[static_cast<size_t>((std::max(label, 1) - 1) % 10)];
}

AutomaticTransferFunctions computeAutomaticTransferFunctions(const GridShape& shape,
  const std::array<double, 3>& spacing, const uint8_t* label, const float* a, const float* b,
  const std::vector<uint8_t>& shows, int coarseSide)
{
  if (shape.voxelCount() <= 0 || shows.empty() || shows.size() > 255 || coarseSide < 1)
  {
    throw std::invalid_argument("automatic transfer functions: an empty grid, no class, or "
                                "more than 255 classes");
  }
  const int classes = static_cast<int>(shows.size());
  const int64_t sx = strideFor(shape.nx, coarseSide), sy = strideFor(shape.ny, coarseSide),
                sz = strideFor(shape.nz, coarseSide);
  ClassVolume coarse;
  coarse.shape = GridShape{ (shape.nx + sx - 1) / sx, (shape.ny + sy - 1) / sy, (shape.nz + sz - 1) / sz };
  coarse.spacing = { spacing[0] * sx, spacing[1] * sy, spacing[2] * sz };
  coarse.classes = classes;
  coarse.label.reserve(static_cast<size_t>(coarse.shape.voxelCount()));
  std::vector<std::vector<float>> values(static_cast<size_t>(classes));
  for (int64_t z = 0; z < shape.nz; z += sz)
  {
    for (int64_t y = 0; y < shape.ny; y += sy)
    {
      for (int64_t x = 0; x < shape.nx; x += sx)
      {
        const int64_t v = shape.index(x, y, z);
        const uint8_t l = label[v];
        if (l > classes)
        {
          throw std::invalid_argument("automatic transfer functions: a label above the class count");
        }
        const float value = l && shows[l - 1] ? b[v] : l ? a[v] : 0.0f;
        const bool finite = std::isfinite(value);
        coarse.label.push_back(finite ? l : 0);
        if (l && finite)
        {
          values[static_cast<size_t>(l - 1)].push_back(value);
        }
      }
    }
  }
  std::vector<double> q(static_cast<size_t>(classes), 0.0);
  bool any = false;
  for (int c = 0; c < classes; ++c)
  {
    q[static_cast<size_t>(c)] = values[static_cast<size_t>(c)].empty() ? 0.0 : 1.0;
    any = any || !values[static_cast<size_t>(c)].empty();
  }
  if (!any)
  {
    throw std::invalid_argument("automatic transfer functions: no labelled voxel on the coarse copy");
  }
  const OpacityFit fit = fitClassOpacities(coarse, q, icosahedronViewpoints());
  AutomaticTransferFunctions result;
  result.kl = fit.kl;
  result.iterations = fit.iterations;
  result.coarse = coarse.shape;
  for (int c = 0; c < classes; ++c)
  {
    std::vector<float>& v = values[static_cast<size_t>(c)];
    if (v.empty())
    {
      continue;
    }
    ClassTransferFunction f;
    f.label = c + 1;
    f.model = shows[static_cast<size_t>(c)] ? 1 : 0;
    f.voxels = static_cast<int64_t>(v.size());
    f.lo = quantile(v, kIntervalLow);
    f.hi = quantile(v, kIntervalHigh);
    f.opacity = fit.opacity[static_cast<size_t>(c)];
    f.p = fit.p[static_cast<size_t>(c)];
    f.q = fit.q[static_cast<size_t>(c)];
    const std::array<double, 3> hue = classHue(f.label);
    for (int k = 0; k < 3; ++k)
    {
      f.dark[k] = 0.45 * hue[k];
      f.light[k] = hue[k] + 0.5 * (1.0 - hue[k]);
    }
    result.classes.push_back(f);
  }
  return result;
}

} // namespace render
} // namespace infofusion
