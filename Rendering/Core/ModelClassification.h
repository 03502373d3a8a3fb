// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ModelClassification.h
/// One model's transfer function as the ray caster uses it: a table of straight
/// (r, g, b, opacity) entries over [lo, hi] of the model's values, looked up with
/// linear interpolation from the model's 16-bit codes (values beyond the table clamp to
/// its ends, like vtkColorTransferFunction's and vtkPiecewiseFunction's Clamping). A
/// range-maximum table of the opacity answers "can anything in this macro cell show?".
#include <cstdint>
#include <vector>

#include "FusionVolume.h"

namespace infofusion
{
namespace render
{

class ModelClassification
{
public:
  /// rgba: n >= 2 entries, 4 floats each in [0, 1], sampled at lo + i (hi - lo) / (n - 1).
  /// codes: the physical range the model's 16-bit codes span. Throws on bad input.
  void assign(const std::vector<float>& rgba, double lo, double hi,
    const FusionVolume::Range& codes);

  int size() const { return static_cast<int>(this->Table.size() / 4); }
  const float* table() const { return this->Table.data(); }
  /// Table position of a (possibly interpolated) code: position = code * scale + offset.
  float scale() const { return this->Scale; }
  float offset() const { return this->Offset; }

  /// Largest opacity any code in [codeLo, codeHi] can be classified with.
  float maxOpacity(uint16_t codeLo, uint16_t codeHi) const;

private:
  std::vector<float> Table;
  std::vector<std::vector<float>> MaxLevels; // MaxLevels[l][i] = max opacity of entries i .. i + 2^l - 1
  float Scale = 0.0f;
  float Offset = 0.0f;
};

} // namespace render
} // namespace infofusion
