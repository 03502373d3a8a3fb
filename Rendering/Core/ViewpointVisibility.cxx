// SPDX-License-Identifier: BSD-3-Clause
#include "ViewpointVisibility.h"

#include "ParallelFor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace infofusion
{
namespace render
{
namespace
{
using Vector = std::array<double, 3>;

Vector cross(const Vector& a, const Vector& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

Vector normalized(const Vector& a)
{
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return { a[0] / n, a[1] / n, a[2] / n };
}

void checkInputs(const ClassVolume& volume, const std::vector<double>& opacity)
{
  if (static_cast<int64_t>(volume.label.size()) != volume.shape.voxelCount() || volume.classes < 1 ||
    volume.classes > 255)
  {
    throw std::invalid_argument("classVisibility: the labels do not fill the volume's shape, or "
                                "the class count is not 1 to 255");
  }
  if (static_cast<int>(opacity.size()) != volume.classes)
  {
    throw std::invalid_argument("classVisibility: " + std::to_string(opacity.size()) +
      " opacities for " + std::to_string(volume.classes) + " classes");
  }
  for (double a : opacity)
  {
    if (!(a >= 0.0 && a <= 1.0))
    {
      throw std::invalid_argument("classVisibility: an opacity outside [0, 1]");
    }
  }
  for (uint8_t l : volume.label)
  {
    if (l > volume.classes)
    {
      throw std::invalid_argument("classVisibility: a label above the class count");
    }
  }
}

/// One viewpoint's image plane: rays along `direction`, starting on the bounding sphere.
struct ViewGeometry
{
  Vector direction{}, u{}, w{}, centre{};
  double radius = 0.0;

  ViewGeometry(const ClassVolume& volume, const Vector& viewpoint)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int64_t n = k == 0 ? volume.shape.nx : k == 1 ? volume.shape.ny : volume.shape.nz;
      const double extent = static_cast<double>(n - 1) * volume.spacing[k];
      this->centre[k] = extent / 2.0;
      this->radius += (extent / 2.0 + volume.spacing[k]) * (extent / 2.0 + volume.spacing[k]);
    }
    this->radius = std::sqrt(this->radius);
    const Vector v = normalized(viewpoint);
    this->direction = { -v[0], -v[1], -v[2] };
    // The axis least along the direction makes a well-conditioned basis.
    int least = 0;
    for (int k = 1; k < 3; ++k)
    {
      if (std::fabs(this->direction[k]) < std::fabs(this->direction[least]))
      {
        least = k;
      }
    }
    Vector axis{ 0.0, 0.0, 0.0 };
    axis[least] = 1.0;
    this->u = normalized(cross(this->direction, axis));
    this->w = cross(this->direction, this->u);
  }
};

/// Composites one ray front to back, adding T * alpha per class into `sums`.
void castRay(const ClassVolume& volume, const std::vector<double>& opacity, const ViewGeometry& view,
  double a, double b, double step, double termination, double* sums)
{
  Vector origin;
  for (int k = 0; k < 3; ++k)
  {
    origin[k] = view.centre[k] - view.radius * view.direction[k] + a * view.u[k] + b * view.w[k];
  }
  // The ray's stretch inside the voxels' box (half a voxel beyond the outer centres).
  double t0 = 0.0, t1 = 2.0 * view.radius;
  const int64_t dims[3] = { volume.shape.nx, volume.shape.ny, volume.shape.nz };
  for (int k = 0; k < 3; ++k)
  {
    const double lo = -0.5 * volume.spacing[k];
    const double hi = (static_cast<double>(dims[k]) - 0.5) * volume.spacing[k];
    if (std::fabs(view.direction[k]) < 1e-12)
    {
      if (origin[k] < lo || origin[k] >= hi)
      {
        return;
      }
      continue;
    }
    double e0 = (lo - origin[k]) / view.direction[k];
    double e1 = (hi - origin[k]) / view.direction[k];
    if (e0 > e1)
    {
      std::swap(e0, e1);
    }
    t0 = std::max(t0, e0);
    t1 = std::min(t1, e1);
  }
  double transparency = 1.0;
  for (double t = t0 + 0.5 * step; t < t1 && 1.0 - transparency < termination; t += step)
  {
    int64_t index[3];
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k)
    {
      index[k] = static_cast<int64_t>(std::floor((origin[k] + t * view.direction[k]) / volume.spacing[k] + 0.5));
      inside = index[k] >= 0 && index[k] < dims[k];
    }
    if (!inside)
    {
      continue;
    }
    const uint8_t l = volume.label[static_cast<size_t>(volume.shape.index(index[0], index[1], index[2]))];
    if (l == 0)
    {
      continue;
    }
    const double alpha = opacity[l - 1];
    sums[l - 1] += transparency * alpha;
    transparency *= 1.0 - alpha;
  }
}
} // namespace

std::vector<std::array<double, 3>> icosahedronViewpoints()
{
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vector> points;
  for (double s : { -1.0, 1.0 })
  {
    for (double t : { -phi, phi })
    {
      points.push_back(normalized({ 0.0, s, t }));
      points.push_back(normalized({ s, t, 0.0 }));
      points.push_back(normalized({ t, 0.0, s }));
    }
  }
  return points;
}

ChannelVisibility classVisibility(const ClassVolume& volume, const std::vector<double>& opacity,
  const std::vector<std::array<double, 3>>& viewpoints, const VisibilitySettings& settings)
{
  checkInputs(volume, opacity);
  if (settings.raysPerSide < 1 || !(settings.sampleDistance > 0.0))
  {
    throw std::invalid_argument("classVisibility: raysPerSide must be positive, and the sample "
                                "distance too");
  }
  const int k = volume.classes;
  const int n = settings.raysPerSide;
  const int views = static_cast<int>(viewpoints.size());
  const double step =
    settings.sampleDistance * *std::min_element(volume.spacing.begin(), volume.spacing.end());
  std::vector<ViewGeometry> geometry;
  for (const Vector& v : viewpoints)
  {
    geometry.emplace_back(volume, v);
  }
  // One row of one view's image per work item; its sums land in its own slot.
  std::vector<double> rowSums(static_cast<size_t>(views) * n * k, 0.0);
  parallelFor(0, static_cast<int64_t>(views) * n, [&](int64_t begin, int64_t end, int) {
    for (int64_t item = begin; item < end; ++item)
    {
      const ViewGeometry& view = geometry[static_cast<size_t>(item / n)];
      const int row = static_cast<int>(item % n);
      double* sums = rowSums.data() + item * k;
      const double b = -view.radius + (row + 0.5) * 2.0 * view.radius / n;
      for (int column = 0; column < n; ++column)
      {
        const double a = -view.radius + (column + 0.5) * 2.0 * view.radius / n;
        castRay(volume, opacity, view, a, b, step, settings.terminationOpacity, sums);
      }
    }
  }, 1);
  ChannelVisibility result;
  result.viewpoints = views;
  result.classes = k;
  result.visibility.assign(static_cast<size_t>(views) * k, 0.0);
  result.p.assign(static_cast<size_t>(k), 0.0);
  double total = 0.0;
  for (int v = 0; v < views; ++v)
  {
    for (int row = 0; row < n; ++row)
    {
      for (int c = 0; c < k; ++c)
      {
        result.visibility[static_cast<size_t>(v) * k + c] +=
          rowSums[(static_cast<size_t>(v) * n + row) * k + c];
      }
    }
    for (int c = 0; c < k; ++c)
    {
      // p(v) uniform: each view's visibilities weigh alike.
      result.p[static_cast<size_t>(c)] += result.visibility[static_cast<size_t>(v) * k + c];
      total += result.visibility[static_cast<size_t>(v) * k + c];
    }
  }
  for (double& p : result.p)
  {
    p = total > 0.0 ? p / total : 0.0;
  }
  return result;
}

double klDivergenceBits(const std::vector<double>& p, const std::vector<double>& q)
{
  double kl = 0.0;
  for (size_t c = 0; c < p.size() && c < q.size(); ++c)
  {
    if (p[c] > 0.0)
    {
      kl += q[c] > 0.0 ? p[c] * std::log2(p[c] / q[c]) : std::numeric_limits<double>::infinity();
    }
  }
  return kl;
}

OpacityFit fitClassOpacities(const ClassVolume& volume, const std::vector<double>& q,
  const std::vector<std::array<double, 3>>& viewpoints, const VisibilitySettings& settings,
  double start)
{
  if (static_cast<int>(q.size()) != volume.classes)
  {
    throw std::invalid_argument("fitClassOpacities: the target needs one value per class");
  }
  double sum = 0.0;
  for (double x : q)
  {
    if (!(x >= 0.0) || !std::isfinite(x))
    {
      throw std::invalid_argument("fitClassOpacities: a target value is negative or not finite");
    }
    sum += x;
  }
  if (!(sum > 0.0))
  {
    throw std::invalid_argument("fitClassOpacities: the target is zero everywhere");
  }
  OpacityFit best;
  for (double x : q)
  {
    best.q.push_back(x / sum);
  }
  std::vector<double> opacity(q.size(), std::clamp(start, kMinimumClassOpacity, kMaximumClassOpacity));
  best.kl = std::numeric_limits<double>::infinity();
  for (int step = 0; step < kOpacityFitIterations; ++step)
  {
    const ChannelVisibility channel = classVisibility(volume, opacity, viewpoints, settings);
    const double kl = klDivergenceBits(channel.p, best.q);
    if (kl < best.kl)
    {
      best.kl = kl;
      best.opacity = opacity;
      best.p = channel.p;
      best.iterations = step + 1;
    }
    if (kl < kOpacityFitTolerance)
    {
      break;
    }
    for (size_t c = 0; c < opacity.size(); ++c)
    {
      if (!(best.q[c] > 0.0))
      {
        opacity[c] = kMinimumClassOpacity;
        continue;
      }
      // A class nobody sees gets the largest push the bounds allow.
      const double ratio = channel.p[c] > 0.0 ? best.q[c] / channel.p[c] : 1e6;
      const double logit = std::log(opacity[c] / (1.0 - opacity[c])) + 0.5 * std::log(ratio);
      opacity[c] = std::clamp(1.0 / (1.0 + std::exp(-logit)), kMinimumClassOpacity, kMaximumClassOpacity);
    }
  }
  return best;
}

} // namespace render
} // namespace infofusion
