// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file MedicalImageHeader.h
/// The header validation of vtkMedicalImageReader, before ITK sees a file: NIfTI-1,
/// MetaImage and NRRD headers are parsed from their bytes and refused when ITK could read
/// out of bounds, allocate more than kMaxImageBytes, or give a geometry VTK cannot use.
/// VTK-free and ITK-free (plain C++17 over bytes), so that Testing/Fuzz/FuzzHeaders.cxx
/// calls it on raw fuzzer input. Every refusal is a ReadError whose message completes
/// "Cannot read '<file>': " (docs/bad-inputs.md lists them).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace infofusion
{
namespace header
{
namespace fs = std::filesystem;

/// The largest voxel payload a header may describe; more is refused before anything is
/// allocated (a fuzzed header can ask for exabytes).
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 35; // 32 GiB
/// MetaImage and NRRD headers are text; a longer one is not a header.
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;
constexpr std::size_t kNiftiHeaderBytes = 348;
/// Largest |D^T D - I| entry a direction matrix may have.
constexpr double kOrthonormalTolerance = 1e-3;

/// A refusal; the message completes "Cannot read '<file>': ".
struct ReadError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Throws an Error whose message is `parts` streamed one after another (the writer's
/// refusals are made so too).
template <typename Error, typename... Parts>
[[noreturn]] void ThrowComposed(const Parts&... parts)
{
  std::ostringstream message;
  (message << ... << parts);
  throw Error(message.str());
}

template <typename... Parts>
[[noreturn]] void Fail(const Parts&... parts)
{
  ThrowComposed<ReadError>(parts...);
}

std::string Lower(std::string text);
std::string Trim(const std::string& text);
bool EndsWith(const std::string& text, const std::string& suffix);
/// A header excerpt fit for an error message: short, printable.
std::string Printable(const std::string& text);
std::string JoinSizes(const std::vector<std::uint64_t>& sizes);
/// Bytes of `sizes` voxels of `elementBytes` each, refused on a zero size, on overflow
/// or above kMaxImageBytes.
std::uint64_t CheckedVoxelBytes(const std::vector<std::uint64_t>& sizes, std::uint64_t elementBytes);
long long ParseInteger(const std::string& text, const char* field);
std::vector<std::string> SplitWords(const std::string& text);
/// Positive integer sizes (1 to 2^31-1), exactly `count` of them.
std::vector<std::uint64_t> ParseSizes(const std::string& text, std::size_t count, const char* field);
bool ParseDouble(const std::string& text, double& value);
std::uint16_t Swap16(std::uint16_t v);
std::uint32_t Swap32(std::uint32_t v);

/// Where the voxels are and how much of them the header describes, for the check that
/// they are all there. ITK 5.2 does not make it: it zero-fills short .nii, .nii.gz, .mhd.
struct DataCheck
{
  enum class Kind
  {
    None,       // left to ITK (which does refuse short NRRD, DICOM)
    RawFile,    // the voxels lie uncompressed in File from Offset
    GzipStream, // File is a gzip stream whose decompressed bytes from Offset are the voxels
    ZlibStream  // a zlib stream starts at Offset in File
  };
  Kind kind = Kind::None;
  fs::path file;
  std::uint64_t offset = 0;
  bool atEnd = false;                // RawFile: the voxels are the file's last bytes
  std::vector<std::uint64_t> sizes;  // every axis on disk, components included
  std::uint64_t elementBytes = 0;    // 0: take ITK's component size
  std::uint64_t bytes = 0;           // filled in once elementBytes is known
  std::uint64_t compressedBytes = 0; // ZlibStream: the header's CompressedDataSize, 0 if none
};

/// "the file" or "the data file '<path>'", for messages.
std::string Describe(const DataCheck& check, const fs::path& headerFile);

/// NIfTI-1 from the first `got` bytes of the (decompressed) file at `path`.
DataCheck ValidateNiftiHeader(
  const unsigned char* header, std::size_t got, bool compressed, const fs::path& path);
/// A MetaImage header from the file's first bytes (at most kMaxHeaderBytes); a detached
/// ElementDataFile is looked up beside `path`.
DataCheck ValidateMetaImageHeader(const std::string& text, const fs::path& path);
/// A NRRD header (attached or .nhdr) from the file's first bytes (at most kMaxHeaderBytes).
DataCheck ValidateNrrdHeader(const std::string& text, const fs::path& path);

/// Refuses a RawFile check whose data file of `fileSize` bytes holds fewer voxel bytes
/// than check.bytes; `what` names the file in the message (Describe()).
void CheckRawSize(const DataCheck& check, std::uint64_t fileSize, const std::string& what);

/// Refuses a row-major direction matrix (columns = axes) that is not finite, is singular,
/// or is not orthonormal within kOrthonormalTolerance.
void CheckDirection(const double direction[9]);
} // namespace header
} // namespace infofusion
