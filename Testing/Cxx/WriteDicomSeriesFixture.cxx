// SPDX-License-Identifier: BSD-3-Clause
// Writes small DICOM series with ITK's GDCMImageIO, for the reader's pvpython tests:
//   WriteDicomSeriesFixture <folder>
// <folder>/series      one series, 6 slices of 10 x 8 int16, 0.7 x 0.9 mm pixels, 2.5 mm
//                      apart, oblique orientation; the files are named in the reverse order
//                      of their positions, so the reader has to sort them.
// <folder>/two_series  a 3-slice and a 5-slice series side by side.
// Voxel (i, j, k) holds Value(i, j, k); geometry.txt lists what a reader must find.
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace
{
using SliceImage = itk::Image<short, 3>;

constexpr int kColumns = 10;
constexpr int kRows = 8;
const double kPixelSpacing[2] = { 0.7, 0.9 };
constexpr double kSliceSpacing = 2.5;
const double kFirstPosition[3] = { -12.5, 20.25, 31.0 };

short Value(int i, int j, int k)
{
  return static_cast<short>(100 * k + 10 * j + i - 250);
}

/// Columns: the row direction, the column direction, the normal (a rotation of 30 degrees
/// about z, then 20 about x).
void Direction(double d[3][3])
{
  const double a = 30.0 * 3.14159265358979323846 / 180.0;
  const double b = 20.0 * 3.14159265358979323846 / 180.0;
  const double rz[3][3] = {
    { std::cos(a), -std::sin(a), 0 }, { std::sin(a), std::cos(a), 0 }, { 0, 0, 1 }
  };
  const double rx[3][3] = {
    { 1, 0, 0 }, { 0, std::cos(b), -std::sin(b) }, { 0, std::sin(b), std::cos(b) }
  };
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      d[r][c] = 0.0;
      for (int m = 0; m < 3; ++m)
      {
        d[r][c] += rx[r][m] * rz[m][c];
      }
    }
  }
}

void WriteSeries(const std::filesystem::path& folder,
  const std::string& seriesUid,
  int slices,
  int valueOffset,
  bool reverseNames,
  const std::string& prefix)
{
  std::filesystem::create_directories(folder);
  double d[3][3];
  Direction(d);
  for (int k = 0; k < slices; ++k)
  {
    auto image = SliceImage::New();
    SliceImage::RegionType region;
    region.SetSize({ { kColumns, kRows, 1 } });
    image->SetRegions(region);
    image->Allocate();
    SliceImage::SpacingType spacing;
    spacing[0] = kPixelSpacing[0];
    spacing[1] = kPixelSpacing[1];
    spacing[2] = kSliceSpacing;
    image->SetSpacing(spacing);
    SliceImage::PointType origin;
    SliceImage::DirectionType direction;
    for (int r = 0; r < 3; ++r)
    {
      origin[r] = kFirstPosition[r] + k * kSliceSpacing * d[r][2];
      for (int c = 0; c < 3; ++c)
      {
        direction[r][c] = d[r][c];
      }
    }
    image->SetOrigin(origin);
    image->SetDirection(direction);
    for (int j = 0; j < kRows; ++j)
    {
      for (int i = 0; i < kColumns; ++i)
      {
        image->SetPixel({ { i, j, 0 } }, static_cast<short>(Value(i, j, k) + valueOffset));
      }
    }

    itk::MetaDataDictionary& tags = image->GetMetaDataDictionary();
    const std::string root = "1.2.826.0.1.3680043.9.7133.42.";
    itk::EncapsulateMetaData<std::string>(tags, "0008|0060", "MR");
    itk::EncapsulateMetaData<std::string>(tags, "0010|0010", "Fixture^Reader");
    itk::EncapsulateMetaData<std::string>(tags, "0010|0020", "INFOFUSION");
    itk::EncapsulateMetaData<std::string>(tags, "0020|000d", root + "1");
    itk::EncapsulateMetaData<std::string>(tags, "0020|000e", seriesUid);
    itk::EncapsulateMetaData<std::string>(tags, "0020|0052", root + "2");
    itk::EncapsulateMetaData<std::string>(
      tags, "0008|0018", seriesUid + "." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(tags, "0020|0013", std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(tags, "0018|0050", "2.5");
    itk::EncapsulateMetaData<std::string>(tags, "0028|0004", "MONOCHROME2");

    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    auto writer = itk::ImageFileWriter<SliceImage>::New();
    char name[32];
    std::snprintf(name, sizeof(name), "%s%04d", prefix.c_str(), reverseNames ? slices - 1 - k : k);
    writer->SetFileName((folder / name).string());
    writer->SetInput(image);
    writer->SetImageIO(io);
    writer->Update();
  }
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " <output folder>\n";
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  try
  {
    std::filesystem::remove_all(out / "series");
    std::filesystem::remove_all(out / "two_series");
    WriteSeries(out / "series", "1.2.826.0.1.3680043.9.7133.42.10", 6, 0, true, "IM");
    WriteSeries(out / "two_series", "1.2.826.0.1.3680043.9.7133.42.20", 3, 1000, false, "A");
    WriteSeries(out / "two_series", "1.2.826.0.1.3680043.9.7133.42.21", 5, 0, false, "B");
  }
  catch (const std::exception& error)
  {
    std::cerr << "WriteDicomSeriesFixture: " << error.what() << "\n";
    return 1;
  }
  double d[3][3];
  Direction(d);
  std::ofstream geometry(out / "geometry.txt");
  geometry.precision(17);
  geometry << "dimensions " << kColumns << " " << kRows << " 6\n";
  geometry << "spacing " << kPixelSpacing[0] << " " << kPixelSpacing[1] << " " << kSliceSpacing
           << "\n";
  geometry << "origin " << kFirstPosition[0] << " " << kFirstPosition[1] << " " << kFirstPosition[2]
           << "\n";
  geometry << "direction";
  for (auto& row : d)
  {
    for (double value : row)
    {
      geometry << " " << value;
    }
  }
  geometry << "\nvalue 100*k + 10*j + i - 250\n";
  return 0;
}
