// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target over the medical image reader's header validation
// (Filters/IO/MedicalImageHeader.h), the check every NIfTI-1, MetaImage and NRRD file passes
// before ITK sees it. The first byte picks the format (and, for NIfTI, whether the file
// counts as .nii.gz); the rest is the file. A header must either be refused with a
// ReadError or describe a payload that (1) is the exact, overflow-free product of its sizes
// and element size, (2) is at most kMaxImageBytes, and (3) once CheckRawSize accepts it,
// lies inside the file. The direction check runs on 9 doubles taken from the input.
#include "MedicalImageHeader.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace infofusion::header;

namespace
{
void Require(bool condition, const char* what)
{
  if (!condition)
  {
    std::fprintf(stderr, "FuzzHeaders: %s\n", what);
    std::abort();
  }
}

void CheckAccepted(const DataCheck& check, std::uint64_t fileSize, std::uint64_t elementBytes)
{
  Require(!check.sizes.empty() && check.sizes.size() <= 7, "accepted a rank outside 1..7");
  unsigned __int128 product = elementBytes;
  for (std::uint64_t size : check.sizes)
  {
    Require(size >= 1, "accepted a zero size");
    product *= size;
    Require(product <= kMaxImageBytes, "accepted more than kMaxImageBytes (or an overflow)");
  }
  DataCheck sized = check;
  sized.bytes = CheckedVoxelBytes(sized.sizes, elementBytes);
  Require(sized.bytes == static_cast<std::uint64_t>(product), "CheckedVoxelBytes is not exact");
  if (sized.kind != DataCheck::Kind::RawFile)
  {
    return;
  }
  try
  {
    CheckRawSize(sized, fileSize, "the file");
  }
  catch (const ReadError&)
  {
    return; // a file that lies about its size is refused
  }
  if (sized.atEnd)
  {
    Require(sized.bytes <= fileSize, "accepted a payload larger than the file");
  }
  else
  {
    Require(sized.offset <= fileSize && sized.bytes <= fileSize - sized.offset,
      "accepted a payload beyond the end of the file");
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 1)
  {
    return 0;
  }
  const std::uint8_t selector = data[0];
  const unsigned char* file = data + 1;
  const std::size_t fileSize = size - 1;
  // A path in a folder that does not exist: a detached data file is never found, so no
  // fuzz input reaches the real file system beyond a stat.
  const fs::path folder = "/nonexistent-infofusion-fuzz";
  try
  {
    switch (selector % 4)
    {
      case 0:
      case 1:
      {
        const bool compressed = selector % 4 == 1;
        const DataCheck check = ValidateNiftiHeader(file,
          std::min(fileSize, kNiftiHeaderBytes),
          compressed,
          folder / (compressed ? "f.nii.gz" : "f.nii"));
        Require(check.offset >= kNiftiHeaderBytes, "NIfTI voxels start inside the header");
        Require(check.elementBytes >= 1 && check.elementBytes <= 8, "odd NIfTI element size");
        CheckAccepted(check, fileSize, check.elementBytes);
        break;
      }
      case 2:
      {
        const std::string text(reinterpret_cast<const char*>(file),
          std::min(fileSize, kMaxHeaderBytes));
        const DataCheck check = ValidateMetaImageHeader(text, folder / "f.mha");
        // MetaImage leaves the element size to ITK (1 to 8 bytes): check the largest.
        CheckAccepted(check, fileSize, 8);
        CheckAccepted(check, fileSize, 1);
        break;
      }
      default:
      {
        const std::string text(reinterpret_cast<const char*>(file),
          std::min(fileSize, kMaxHeaderBytes));
        const DataCheck check = ValidateNrrdHeader(text, folder / "f.nrrd");
        CheckAccepted(check, fileSize, check.elementBytes);
        break;
      }
    }
  }
  catch (const ReadError& error)
  {
    Require(std::strlen(error.what()) > 0, "a refusal without a message");
  }
  // The direction check on the input's first 72 bytes read as doubles.
  if (fileSize >= 72)
  {
    double direction[9];
    std::memcpy(direction, file, sizeof(direction));
    try
    {
      CheckDirection(direction);
      for (int a = 0; a < 3; ++a)
      {
        double norm = 0.0;
        for (int row = 0; row < 3; ++row)
        {
          Require(std::isfinite(direction[3 * row + a]), "accepted a non-finite direction");
          norm += direction[3 * row + a] * direction[3 * row + a];
        }
        Require(std::abs(norm - 1.0) <= 2 * kOrthonormalTolerance, "accepted a non-unit axis");
      }
    }
    catch (const ReadError&)
    {
    }
  }
  return 0;
}
