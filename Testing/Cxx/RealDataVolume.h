// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RealDataVolume.h
/// For the real-data tests: a volume of ../shared/data (INFOFUSION_DATA_DIR) read once
/// through ITK as float, with the NIfTI scaling applied. ITK stays in the tests; the core
/// never sees it. A test that needs volumes starts with INFOFUSION_REQUIRE_REAL_DATA(...):
/// without them (a fresh machine) it is skipped, saying which file is missing.
#include "GridShape.h"

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkNiftiImageIO.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace infofusion
{

struct RealDataVolume
{
  std::vector<float> values;
  GridShape shape;
};

inline std::string realDataPath(const std::string& name)
{
  const char* dir = std::getenv("INFOFUSION_DATA_DIR");
  return std::string(dir ? dir : "../shared/data") + "/" + name;
}

/// Why a test needing these volumes cannot run ("" when every one is there).
inline std::string missingRealData(std::initializer_list<const char*> names)
{
  std::string missing;
  for (const char* name : names)
  {
    if (!std::ifstream(realDataPath(name)).good())
    {
      missing += (missing.empty() ? "" : ", ") + realDataPath(name);
    }
  }
  return missing.empty() ? missing
                         : "missing real data " + missing +
      " (../shared/data, or INFOFUSION_DATA_DIR): this test needs it";
}

/// INFOFUSION_REQUIRE_DATA=1 (set by .ci/run): absent real volumes fail, not skip.
inline bool realDataRequired()
{
  const char* value = std::getenv("INFOFUSION_REQUIRE_DATA");
  return value && std::string(value) == "1";
}

inline const RealDataVolume& loadRealData(const std::string& name)
{
  static std::map<std::string, RealDataVolume> cache;
  auto found = cache.find(name);
  if (found != cache.end())
  {
    return found->second;
  }
  const std::string path = realDataPath(name);
  if (!std::ifstream(path).good())
  {
    ADD_FAILURE() << "missing real data file " << path << " (set INFOFUSION_DATA_DIR)";
  }
  using Image = itk::Image<float, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetImageIO(itk::NiftiImageIO::New());
  reader->SetFileName(path);
  reader->Update();
  Image* image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  RealDataVolume v;
  v.shape = GridShape{ static_cast<int64_t>(size[0]), static_cast<int64_t>(size[1]),
    static_cast<int64_t>(size[2]) };
  const size_t n = static_cast<size_t>(v.shape.voxelCount());
  v.values.assign(image->GetBufferPointer(), image->GetBufferPointer() + n);
  return cache.emplace(name, std::move(v)).first->second;
}

} // namespace infofusion

/// Skips the calling test (GTEST_SKIP, so ctest reports it as skipped), saying which
/// files are missing, unless every named volume of the real data is there; fails it
/// instead under INFOFUSION_REQUIRE_DATA=1.
#define INFOFUSION_REQUIRE_REAL_DATA(...)                                                   \
  do                                                                                        \
  {                                                                                         \
    const std::string infofusionMissing = ::infofusion::missingRealData({ __VA_ARGS__ });   \
    if (!infofusionMissing.empty() && ::infofusion::realDataRequired())                     \
    {                                                                                       \
      FAIL() << infofusionMissing << " (INFOFUSION_REQUIRE_DATA=1)";                        \
    }                                                                                       \
    if (!infofusionMissing.empty())                                                         \
    {                                                                                       \
      GTEST_SKIP() << infofusionMissing;                                                    \
    }                                                                                       \
  } while (0)
