// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RandomSamples.h
/// Reproducible random test data: n draws of a standard distribution from a seeded
/// std::mt19937, in order.
#include <cstddef>
#include <random>
#include <vector>

namespace infofusion
{

/// n draws of `distribution` (a <random> distribution) from std::mt19937(seed).
template <typename Distribution>
std::vector<typename Distribution::result_type> randomSamples(size_t n,
  unsigned seed,
  Distribution distribution)
{
  std::mt19937 rng(seed);
  std::vector<typename Distribution::result_type> samples(n);
  for (auto& x : samples)
  {
    x = distribution(rng);
  }
  return samples;
}

} // namespace infofusion
