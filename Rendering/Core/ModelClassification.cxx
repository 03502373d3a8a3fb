// SPDX-License-Identifier: BSD-3-Clause
#include "ModelClassification.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace infofusion
{
namespace render
{

void ModelClassification::assign(const std::vector<float>& rgba, double lo, double hi,
  const FusionVolume::Range& codes)
{
  const size_t n = rgba.size() / 4;
  if (n < 2 || rgba.size() % 4 != 0)
  {
    throw std::invalid_argument("a transfer function table needs at least 2 RGBA entries");
  }
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
  {
    throw std::invalid_argument("a transfer function table needs a finite range lo < hi");
  }
  for (float v : rgba)
  {
    if (!(v >= 0.0f && v <= 1.0f))
    {
      throw std::invalid_argument("transfer function entries must lie in [0, 1]");
    }
  }
  this->Table = rgba;
  // code c stands for value codes.lo + c (codes.hi - codes.lo) / 65535.
  const double valuePerCode = (codes.hi - codes.lo) / FusionVolume::kMaxCode;
  const double entriesPerValue = double(n - 1) / (hi - lo);
  this->Scale = static_cast<float>(valuePerCode * entriesPerValue);
  this->Offset = static_cast<float>((codes.lo - lo) * entriesPerValue);

  this->MaxLevels.clear();
  std::vector<float> level(n);
  for (size_t i = 0; i < n; ++i)
  {
    level[i] = rgba[4 * i + 3];
  }
  this->MaxLevels.push_back(level);
  for (size_t width = 2; width <= n; width *= 2)
  {
    const std::vector<float>& prev = this->MaxLevels.back();
    std::vector<float> next(n - width + 1);
    for (size_t i = 0; i + width <= n; ++i)
    {
      next[i] = std::max(prev[i], prev[i + width / 2]);
    }
    this->MaxLevels.push_back(std::move(next));
  }
}

float ModelClassification::maxOpacity(uint16_t codeLo, uint16_t codeHi) const
{
  const int n = this->size();
  if (n == 0)
  {
    return 0.0f;
  }
  const float last = float(n - 1);
  const float pl = std::min(last, std::max(0.0f, codeLo * this->Scale + this->Offset));
  const float ph = std::min(last, std::max(0.0f, codeHi * this->Scale + this->Offset));
  // One entry of margin each side: a sample's position is computed in float and may
  // round past the cell's extreme codes.
  const int i0 = std::max(0, static_cast<int>(std::floor(std::min(pl, ph))) - 1);
  const int i1 = std::min(n - 1, static_cast<int>(std::ceil(std::max(pl, ph))) + 1);
  const int length = i1 - i0 + 1;
  int l = 0;
  while ((2 << l) <= length)
  {
    ++l;
  }
  const std::vector<float>& level = this->MaxLevels[l];
  return std::max(level[i0], level[i1 - (1 << l) + 1]);
}

} // namespace render
} // namespace infofusion
