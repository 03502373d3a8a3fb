// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RealDataVolume.h
/// For the real-data tests: a volume of ../shared/data (INFOFUSION_DATA_DIR) read once
/// through ITK as float, with the NIfTI scaling applied. ITK stays in the tests; the core
/// never sees it.
#include "GridShape.h"

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkNiftiImageIO.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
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

inline const RealDataVolume& loadRealData(const std::string& name)
{
  static std::map<std::string, RealDataVolume> cache;
  auto found = cache.find(name);
  if (found != cache.end())
  {
    return found->second;
  }
  const char* dir = std::getenv("INFOFUSION_DATA_DIR");
  const std::string path = std::string(dir ? dir : "../shared/data") + "/" + name;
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
