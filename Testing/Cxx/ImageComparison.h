// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Screenshots for the rendering tests: capture, compare pixel by pixel, and check
// against a committed PNG baseline (Testing/Data/Baselines). With
// INFOFUSION_UPDATE_BASELINES=1 in the environment a test writes its baseline instead
// (then look at it before committing). A failing comparison writes the image and the
// difference into INFOFUSION_TEST_OUTPUT.
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkRenderWindow.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkWindowToImageFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

// Defaults compiled in by CMake; the environment variables of the same names override them.
#ifndef INFOFUSION_BASELINE_DIR_DEFAULT
#define INFOFUSION_BASELINE_DIR_DEFAULT "Testing/Data/Baselines"
#endif
#ifndef INFOFUSION_TEST_OUTPUT_DEFAULT
#define INFOFUSION_TEST_OUTPUT_DEFAULT "."
#endif
#ifndef INFOFUSION_DATA_DIR_DEFAULT
#define INFOFUSION_DATA_DIR_DEFAULT "../shared/data"
#endif

namespace testing_images
{

inline vtkSmartPointer<vtkImageData> Capture(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

struct Difference
{
  bool comparable = false; ///< same size and components
  double mean = 0.0;       ///< mean absolute difference per channel, in 0..255 levels
  int max = 0;
  double fractionOver = 0.0; ///< fraction of pixels with a channel differing by more than the threshold
  std::vector<unsigned char> map; ///< per pixel, the largest channel difference
};

inline const unsigned char* Bytes(vtkImageData* image)
{
  return static_cast<const unsigned char*>(image->GetScalarPointer());
}

inline Difference Compare(vtkImageData* a, vtkImageData* b, int threshold)
{
  Difference d;
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  const int ca = a->GetNumberOfScalarComponents(), cb = b->GetNumberOfScalarComponents();
  if (da[0] != db[0] || da[1] != db[1] || ca < 3 || cb < 3)
  {
    return d;
  }
  d.comparable = true;
  const int64_t pixels = int64_t(da[0]) * da[1];
  const unsigned char* pa = Bytes(a);
  const unsigned char* pb = Bytes(b);
  double sum = 0.0;
  int64_t over = 0;
  d.map.resize(pixels);
  for (int64_t p = 0; p < pixels; ++p)
  {
    int worst = 0;
    for (int c = 0; c < 3; ++c)
    {
      const int diff = std::abs(int(pa[ca * p + c]) - int(pb[cb * p + c]));
      sum += diff;
      worst = std::max(worst, diff);
    }
    d.map[p] = static_cast<unsigned char>(worst);
    d.max = std::max(d.max, worst);
    over += worst > threshold;
  }
  d.mean = sum / (3.0 * pixels);
  d.fractionOver = double(over) / pixels;
  return d;
}

/// Fraction of pixels that are not the background (all channels at most `level`).
inline double CoveredFraction(vtkImageData* image, int level = 2)
{
  int dims[3];
  image->GetDimensions(dims);
  const int comps = image->GetNumberOfScalarComponents();
  const unsigned char* p = Bytes(image);
  int64_t covered = 0;
  const int64_t pixels = int64_t(dims[0]) * dims[1];
  for (int64_t i = 0; i < pixels; ++i)
  {
    covered += p[comps * i] > level || p[comps * i + 1] > level || p[comps * i + 2] > level;
  }
  return double(covered) / pixels;
}

inline std::string Environment(const char* name, const char* fallback)
{
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

inline void WritePng(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->Write();
}

inline void WriteDifference(const Difference& d, vtkImageData* like, const std::string& path)
{
  int dims[3];
  like->GetDimensions(dims);
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(d.map.begin(), d.map.end(), static_cast<unsigned char*>(image->GetScalarPointer()));
  WritePng(image, path);
}

/// Checks `image` against Baselines/<name>.png: fails when more than maxFraction of
/// the pixels differ by more than `threshold` levels in some channel, or the mean
/// difference exceeds maxMean.
inline void ExpectMatchesBaseline(vtkImageData* image, const std::string& name,
  int threshold = 24, double maxFraction = 0.002, double maxMean = 0.5)
{
  const std::string baselines = Environment("INFOFUSION_BASELINE_DIR", INFOFUSION_BASELINE_DIR_DEFAULT);
  const std::string output = Environment("INFOFUSION_TEST_OUTPUT", INFOFUSION_TEST_OUTPUT_DEFAULT);
  mkdir(output.c_str(), 0755);
  const std::string baseline = baselines + "/" + name + ".png";
  if (Environment("INFOFUSION_UPDATE_BASELINES", "0") == "1")
  {
    WritePng(image, baseline);
  }
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(baseline.c_str()))
  {
    WritePng(image, output + "/" + name + ".png");
    ADD_FAILURE() << "no baseline " << baseline << "; the candidate is in " << output << "/"
                  << name << ".png (look at it, then copy it there)";
    return;
  }
  reader->SetFileName(baseline.c_str());
  reader->Update();
  const Difference d = Compare(image, reader->GetOutput(), threshold);
  std::cout << "[baseline " << name << "] mean " << d.mean << " max " << d.max << " over "
            << threshold << ": " << d.fractionOver * 100 << "% of pixels\n";
  const bool ok = d.comparable && d.fractionOver <= maxFraction && d.mean <= maxMean;
  if (!ok)
  {
    WritePng(image, output + "/" + name + ".png");
    if (d.comparable)
    {
      WriteDifference(d, image, output + "/" + name + ".diff.png");
    }
  }
  EXPECT_TRUE(d.comparable) << name << ": size differs from the baseline";
  EXPECT_LE(d.fractionOver, maxFraction) << name << ": see " << output;
  EXPECT_LE(d.mean, maxMean) << name << ": see " << output;
}

} // namespace testing_images
