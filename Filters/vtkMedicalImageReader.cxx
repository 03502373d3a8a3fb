// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMedicalImageReader.h"

#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

// ITK stays in this file: ParaView's client-server wrapping parses the header.
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{
// The largest voxel payload a header may describe; more is refused before anything is
// allocated (a fuzzed header can ask for exabytes).
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 35; // 32 GiB
// MetaImage and NRRD headers are text; a longer one is not a header.
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;
constexpr double kPi = 3.14159265358979323846;

/// A refusal; the message completes "Cannot read '<file>': ".
struct ReadError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

template <typename... Parts>
[[noreturn]] void Fail(const Parts&... parts)
{
  std::ostringstream message;
  (message << ... << parts);
  throw ReadError(message.str());
}

enum class Format
{
  Unknown,
  NIfTI,
  MetaImage,
  NRRD,
  DICOM
};

const char* FormatName(Format format)
{
  switch (format)
  {
    case Format::NIfTI:
      return "NIfTI";
    case Format::MetaImage:
      return "MetaImage";
    case Format::NRRD:
      return "NRRD";
    case Format::DICOM:
      return "DICOM";
    default:
      return "";
  }
}

std::string Lower(std::string text)
{
  std::transform(text.begin(),
    text.end(),
    text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string Trim(const std::string& text)
{
  const char* space = " \t\r\n";
  const std::size_t first = text.find_first_not_of(space);
  if (first == std::string::npos)
  {
    return std::string();
  }
  return text.substr(first, text.find_last_not_of(space) - first + 1);
}

bool EndsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
    text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// A header excerpt fit for an error message: short, printable.
std::string Printable(const std::string& text)
{
  std::string shown = text.substr(0, 48);
  for (char& c : shown)
  {
    if (!std::isprint(static_cast<unsigned char>(c)))
    {
      c = '?';
    }
  }
  return shown + (text.size() > 48 ? "..." : "");
}

// Longest first: ".nii.gz" before ".gz"-less ".nii".
const std::array<std::pair<const char*, Format>, 6> kExtensions = { {
  { ".nii.gz", Format::NIfTI },
  { ".nii", Format::NIfTI },
  { ".mha", Format::MetaImage },
  { ".mhd", Format::MetaImage },
  { ".nrrd", Format::NRRD },
  { ".nhdr", Format::NRRD },
} };

Format FormatFromExtension(const fs::path& path)
{
  const std::string name = Lower(path.filename().string());
  for (const auto& entry : kExtensions)
  {
    if (EndsWith(name, entry.first))
    {
      return entry.second;
    }
  }
  return Format::Unknown;
}

/// "stroke_T1.nii.gz" -> "stroke_T1".
std::string StemWithoutExtension(const fs::path& path)
{
  const std::string name = path.filename().string();
  const std::string lower = Lower(name);
  for (const auto& entry : kExtensions)
  {
    if (EndsWith(lower, entry.first) && lower.size() > std::strlen(entry.first))
    {
      return name.substr(0, name.size() - std::strlen(entry.first));
    }
  }
  return name;
}

std::string JoinSizes(const std::vector<std::uint64_t>& sizes)
{
  std::ostringstream text;
  for (std::size_t i = 0; i < sizes.size(); ++i)
  {
    text << (i ? " x " : "") << sizes[i];
  }
  return text.str();
}

/// Bytes of `sizes` voxels of `elementBytes` each, refused on overflow or above the cap.
std::uint64_t CheckedVoxelBytes(const std::vector<std::uint64_t>& sizes, std::uint64_t elementBytes)
{
  std::uint64_t total = elementBytes;
  for (std::uint64_t size : sizes)
  {
    if (size == 0)
    {
      Fail("has an empty dimension (", JoinSizes(sizes), ")");
    }
    if (total > kMaxImageBytes / size)
    {
      Fail("describes ",
        JoinSizes(sizes),
        " voxels of ",
        elementBytes,
        " bytes, more than the 32 GiB this reader accepts");
    }
    total *= size;
  }
  return total;
}

std::uint64_t FileSize(const fs::path& path)
{
  std::error_code error;
  const std::uintmax_t size = fs::file_size(path, error);
  if (error)
  {
    Fail("cannot get the size of '", path.string(), "': ", error.message());
  }
  return static_cast<std::uint64_t>(size);
}

std::string ReadPrefix(const fs::path& path, std::size_t maxBytes)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    Fail("cannot be opened: ", std::strerror(errno));
  }
  std::string text(maxBytes, '\0');
  in.read(&text[0], static_cast<std::streamsize>(maxBytes));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

bool HasDicomPreamble(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  char head[132];
  in.read(head, sizeof(head));
  return in.gcount() == static_cast<std::streamsize>(sizeof(head)) &&
    std::memcmp(head + 128, "DICM", 4) == 0;
}

bool FolderHoldsDicom(const fs::path& folder)
{
  std::error_code error;
  fs::directory_iterator entry(folder, error), end;
  for (int examined = 0; !error && entry != end && examined < 10000;
       entry.increment(error), ++examined)
  {
    if (entry->is_regular_file(error) && HasDicomPreamble(entry->path()))
    {
      return true;
    }
  }
  return false;
}

long long ParseInteger(const std::string& text, const char* field)
{
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || errno != 0 || Trim(end).size() != 0)
  {
    Fail("has an invalid ", field, " '", Printable(text), "'");
  }
  return value;
}

std::vector<std::string> SplitWords(const std::string& text)
{
  std::istringstream stream(text);
  std::vector<std::string> words;
  for (std::string word; stream >> word;)
  {
    words.push_back(word);
  }
  return words;
}

/// Positive integer sizes, exactly `count` of them.
std::vector<std::uint64_t> ParseSizes(const std::string& text, std::size_t count, const char* field)
{
  const std::vector<std::string> words = SplitWords(text);
  if (words.size() != count)
  {
    Fail("has ",
      words.size(),
      " values in ",
      field,
      " '",
      Printable(text),
      "' where ",
      count,
      " are needed");
  }
  std::vector<std::uint64_t> sizes;
  for (const std::string& word : words)
  {
    errno = 0;
    char* end = nullptr;
    const long long size = std::strtoll(word.c_str(), &end, 10);
    if (errno != 0 || *end != '\0' || size < 1 || size > std::numeric_limits<int>::max())
    {
      Fail("has an invalid ", field, " '", Printable(text), "' (sizes must be 1 to 2^31-1)");
    }
    sizes.push_back(static_cast<std::uint64_t>(size));
  }
  return sizes;
}

bool ParseDouble(const std::string& text, double& value)
{
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && errno != ERANGE && Trim(end).empty();
}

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

std::string Describe(const DataCheck& check, const fs::path& headerFile)
{
  return check.file == headerFile ? std::string("the file")
                                  : "the data file '" + check.file.string() + "'";
}

void VerifyRawSize(const DataCheck& check, const fs::path& headerFile)
{
  const std::uint64_t size = FileSize(check.file);
  const std::uint64_t available =
    check.atEnd ? size : (size > check.offset ? size - check.offset : 0);
  if (available < check.bytes)
  {
    Fail(Describe(check, headerFile),
      " holds ",
      available,
      " bytes of voxel data where the header",
      " describes ",
      check.bytes,
      ": it is truncated");
  }
}

/// zlib's reason for a gzread failure, without the path it puts in front.
std::string GzipReason(gzFile file, const fs::path& path)
{
  int code = 0;
  std::string reason = gzerror(file, &code);
  const std::string prefix = path.string() + ": ";
  if (reason.compare(0, prefix.size(), prefix) == 0)
  {
    reason.erase(0, prefix.size());
  }
  return reason;
}

/// Decompressed bytes of the gzip file (zlib's gzread: concatenated members, and a file
/// that is not gzip at all reads as itself, as ITK's NIfTI reader sees it), up to `needed`.
std::uint64_t GzipStreamBytes(const fs::path& path,
  std::uint64_t needed,
  const std::function<void(double)>& progress)
{
  gzFile file = gzopen(path.c_str(), "rb");
  if (!file)
  {
    Fail("cannot be opened: ", std::strerror(errno));
  }
  gzbuffer(file, 1 << 18);
  std::vector<char> buffer(1 << 20);
  std::uint64_t total = 0;
  std::uint64_t sinceProgress = 0;
  while (total < needed)
  {
    const int got = gzread(file, buffer.data(), static_cast<unsigned>(buffer.size()));
    if (got < 0)
    {
      const std::string reason = GzipReason(file, path);
      gzclose(file);
      Fail("its gzip stream is corrupt after ", total, " bytes (zlib: ", reason, ")");
    }
    if (got == 0)
    {
      break;
    }
    total += static_cast<std::uint64_t>(got);
    sinceProgress += static_cast<std::uint64_t>(got);
    if (sinceProgress > (std::uint64_t(16) << 20))
    {
      sinceProgress = 0;
      progress(static_cast<double>(total) / static_cast<double>(needed));
    }
  }
  gzclose(file);
  return total;
}

/// Decompressed bytes of the zlib (or gzip) stream at `offset`, up to `needed`.
std::uint64_t ZlibStreamBytes(const fs::path& path,
  std::uint64_t offset,
  std::uint64_t compressedBytes,
  std::uint64_t needed)
{
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  if (!in)
  {
    Fail("cannot reach its compressed voxel data at byte ", offset);
  }
  z_stream stream{};
  if (inflateInit2(&stream, 15 + 32) != Z_OK) // 15 + 32: zlib or gzip header
  {
    Fail("cannot start zlib");
  }
  std::vector<unsigned char> input(1 << 16), output(1 << 20);
  std::uint64_t total = 0;
  std::uint64_t left =
    compressedBytes ? compressedBytes : std::numeric_limits<std::uint64_t>::max();
  std::string failure;
  while (total < needed)
  {
    if (stream.avail_in == 0)
    {
      const std::uint64_t want = std::min<std::uint64_t>(input.size(), left);
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(want));
      stream.avail_in = static_cast<uInt>(in.gcount());
      stream.next_in = input.data();
      left -= stream.avail_in;
      if (stream.avail_in == 0)
      {
        break;
      }
    }
    stream.next_out = output.data();
    stream.avail_out = static_cast<uInt>(output.size());
    const int code = inflate(&stream, Z_NO_FLUSH);
    total += output.size() - stream.avail_out;
    if (code == Z_STREAM_END)
    {
      break;
    }
    if (code != Z_OK && code != Z_BUF_ERROR)
    {
      failure = stream.msg ? stream.msg : "error " + std::to_string(code);
      break;
    }
  }
  inflateEnd(&stream);
  if (!failure.empty() && total < needed)
  {
    Fail("its compressed voxel data is corrupt after ", total, " bytes (zlib: ", failure, ")");
  }
  return total;
}

// ---------------------------------------------------------------------------------------
// Header validation, before ITK parses anything.

std::uint16_t Swap16(std::uint16_t v)
{
  return static_cast<std::uint16_t>((v >> 8) | (v << 8));
}

std::uint32_t Swap32(std::uint32_t v)
{
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

/// NIfTI-1: the 348-byte header, read as niftilib reads it (either byte order).
DataCheck ValidateNifti(const fs::path& path)
{
  const bool compressed = EndsWith(Lower(path.filename().string()), ".gz");
  unsigned char header[348];
  std::size_t got = 0;
  if (compressed)
  {
    gzFile file = gzopen(path.c_str(), "rb");
    if (!file)
    {
      Fail("cannot be opened: ", std::strerror(errno));
    }
    const int n = gzread(file, header, sizeof(header));
    const std::string reason = n < 0 ? GzipReason(file, path) : "";
    gzclose(file);
    if (n < 0)
    {
      Fail("is not a readable gzip stream (zlib: ", reason, ")");
    }
    got = static_cast<std::size_t>(n);
  }
  else
  {
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(header), sizeof(header));
    got = static_cast<std::size_t>(in.gcount());
  }
  if (got < sizeof(header))
  {
    Fail("is too short for a NIfTI-1 header (",
      got,
      compressed ? " bytes decompressed" : " bytes",
      ", 348 needed)");
  }

  std::uint32_t sizeofHeader;
  std::memcpy(&sizeofHeader, header, 4);
  bool swap = false;
  if (sizeofHeader != 348)
  {
    if (Swap32(sizeofHeader) == 348)
    {
      swap = true;
    }
    else if (sizeofHeader == 540 || Swap32(sizeofHeader) == 540)
    {
      Fail("is a NIfTI-2 file; ITK 5.2 reads NIfTI-1 only");
    }
    else
    {
      Fail("is not a NIfTI-1 file (sizeof_hdr is ",
        static_cast<std::int32_t>(sizeofHeader),
        ", not 348)");
    }
  }
  auto int16At = [&](std::size_t offset)
  {
    std::uint16_t raw;
    std::memcpy(&raw, header + offset, 2);
    return static_cast<std::int16_t>(swap ? Swap16(raw) : raw);
  };
  auto floatAt = [&](std::size_t offset)
  {
    std::uint32_t raw;
    std::memcpy(&raw, header + offset, 4);
    raw = swap ? Swap32(raw) : raw;
    float value;
    std::memcpy(&value, &raw, 4);
    return value;
  };
  if (std::memcmp(header + 344, "n+1\0", 4) != 0)
  {
    Fail("has no single-file NIfTI-1 magic \"n+1\" (magic is \"",
      Printable(std::string(reinterpret_cast<char*>(header + 344), 3)),
      "\"); Analyze and two-file NIfTI are not read");
  }

  const int rank = int16At(40);
  if (rank < 1 || rank > 7)
  {
    Fail("has an invalid dim[0] = ", rank, " (must be 1 to 7)");
  }
  std::array<int, 8> dim{};
  for (int i = 1; i <= 7; ++i)
  {
    dim[i] = i <= rank ? int16At(40 + 2 * i) : 1;
    if (dim[i] < 1)
    {
      Fail("has an invalid dimension dim[", i, "] = ", dim[i]);
    }
  }
  if (dim[5] > 1)
  {
    Fail("stores ", dim[5], " values per voxel (dim[5]); only single-component images are read");
  }
  if (dim[6] > 1 || dim[7] > 1)
  {
    Fail("has more than 5 dimensions (dim[6] = ",
      dim[6],
      ", dim[7] = ",
      dim[7],
      "); only 1-D to 4-D images are read");
  }

  const int datatype = int16At(70);
  std::uint64_t bytesPerVoxel = 0;
  switch (datatype)
  {
    case 2:   // UINT8
    case 256: // INT8
      bytesPerVoxel = 1;
      break;
    case 4:   // INT16
    case 512: // UINT16
      bytesPerVoxel = 2;
      break;
    case 8:   // INT32
    case 768: // UINT32
    case 16:  // FLOAT32
      bytesPerVoxel = 4;
      break;
    case 64:   // FLOAT64
    case 1024: // INT64
    case 1280: // UINT64
      bytesPerVoxel = 8;
      break;
    case 32:   // COMPLEX64
    case 128:  // RGB24
    case 1792: // COMPLEX128
    case 2048: // COMPLEX256
    case 2304: // RGBA32
      Fail("stores multi-component voxels (NIfTI datatype ",
        datatype,
        ", RGB or complex); only single-component images are read");
    default:
      Fail("has an unsupported NIfTI datatype ", datatype);
  }

  for (int i = 1; i <= std::min(rank, 3); ++i)
  {
    const float spacing = floatAt(76 + 4 * i);
    if (!std::isfinite(spacing) || spacing == 0.0f)
    {
      Fail("has an invalid voxel spacing pixdim[",
        i,
        "] = ",
        spacing,
        " (must be finite and non-zero)");
    }
  }
  // ITK's orientation code aborts the process (vnl's assert_finite) on a non-finite
  // qform or sform; a huge one overflows on the way there.
  constexpr float kLargestCoordinate = 1.0e9f;
  auto usable = [&](float value)
  { return std::isfinite(value) && std::abs(value) <= kLargestCoordinate; };
  for (int i = 0; i <= rank; ++i)
  {
    if (!usable(floatAt(76 + 4 * i)))
    {
      Fail("has an unusable pixdim[", i, "] = ", floatAt(76 + 4 * i));
    }
  }
  for (std::size_t offset = 256; offset < 328; offset += 4) // quatern_b..qoffset_z, srow_x..z
  {
    if (!usable(floatAt(offset)))
    {
      Fail("has an unusable ",
        offset < 280 ? "qform" : "sform",
        " entry ",
        floatAt(offset),
        " (not finite, or beyond 1e9)");
    }
  }
  const float voxOffset = floatAt(108);
  if (!std::isfinite(voxOffset) || voxOffset < 0.0f || voxOffset > 1.0e9f)
  {
    Fail("has an invalid vox_offset ", voxOffset);
  }

  DataCheck check;
  check.kind = compressed ? DataCheck::Kind::GzipStream : DataCheck::Kind::RawFile;
  check.file = path;
  // niftilib reads a single-file image from max(vox_offset, 348).
  check.offset = std::max<std::uint64_t>(static_cast<std::uint64_t>(voxOffset), 348);
  check.sizes = {
    std::uint64_t(dim[1]), std::uint64_t(dim[2]), std::uint64_t(dim[3]), std::uint64_t(dim[4])
  };
  // On disk: ITK turns scaled voxels into float, but the file holds datatype's bytes.
  check.elementBytes = bytesPerVoxel;
  check.bytes = CheckedVoxelBytes(check.sizes, check.elementBytes);
  return check;
}

/// "Key = Value" lines up to ElementDataFile, as MetaIO reads them.
DataCheck ValidateMetaImage(const fs::path& path)
{
  const std::string text = ReadPrefix(path, kMaxHeaderBytes);
  std::map<std::string, std::string> fields;
  std::size_t position = 0;
  bool complete = false;
  while (position < text.size())
  {
    const std::size_t end = text.find('\n', position);
    const std::string line =
      Trim(text.substr(position, end == std::string::npos ? std::string::npos : end - position));
    position = end == std::string::npos ? text.size() : end + 1;
    if (line.empty())
    {
      continue;
    }
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos)
    {
      Fail("is not a MetaImage header: the line '", Printable(line), "' is not 'Key = Value'");
    }
    const std::string key = Lower(Trim(line.substr(0, equals)));
    fields[key] = Trim(line.substr(equals + 1));
    if (key == "elementdatafile")
    {
      complete = true;
      break;
    }
  }
  if (!complete)
  {
    Fail("is not a complete MetaImage header (no ElementDataFile field",
      text.size() >= kMaxHeaderBytes ? " in its first MiB)" : ")");
  }
  auto field = [&](const char* key) -> const std::string*
  {
    const auto found = fields.find(key);
    return found == fields.end() ? nullptr : &found->second;
  };

  if (const std::string* type = field("objecttype"))
  {
    if (Lower(*type) != "image")
    {
      Fail("is a MetaIO '", Printable(*type), "' object, not an Image");
    }
  }
  const std::string* ndimsText = field("ndims");
  if (!ndimsText)
  {
    Fail("is not a complete MetaImage header (no NDims field)");
  }
  const long long ndims = ParseInteger(*ndimsText, "NDims");
  if (ndims < 1 || ndims > 4)
  {
    Fail("has NDims = ", ndims, "; only 1-D to 4-D images are read");
  }
  const std::string* dimSize = field("dimsize");
  if (!dimSize)
  {
    Fail("is not a complete MetaImage header (no DimSize field)");
  }
  DataCheck check;
  check.sizes = ParseSizes(*dimSize, static_cast<std::size_t>(ndims), "DimSize");

  for (const char* key : { "elementspacing", "elementsize" })
  {
    if (const std::string* spacing = field(key))
    {
      const std::vector<std::string> words = SplitWords(*spacing);
      if (words.size() < static_cast<std::size_t>(ndims))
      {
        Fail("has ",
          words.size(),
          " values in ",
          key == std::string("elementspacing") ? "ElementSpacing" : "ElementSize",
          " '",
          Printable(*spacing),
          "' where ",
          ndims,
          " are needed");
      }
      for (std::size_t i = 0; i < static_cast<std::size_t>(ndims); ++i)
      {
        double value;
        if (!ParseDouble(words[i], value) || !std::isfinite(value) || value <= 0.0)
        {
          Fail("has an invalid ",
            key == std::string("elementspacing") ? "ElementSpacing" : "ElementSize",
            " '",
            Printable(*spacing),
            "' (spacing must be finite and positive)");
        }
      }
    }
  }
  if (const std::string* channels = field("elementnumberofchannels"))
  {
    const long long count = ParseInteger(*channels, "ElementNumberOfChannels");
    if (count != 1)
    {
      Fail("has ",
        count,
        " channels per voxel (ElementNumberOfChannels); only single-component",
        " images are read");
    }
  }
  const std::string* elementType = field("elementtype");
  if (!elementType)
  {
    Fail("is not a complete MetaImage header (no ElementType field)");
  }
  // The least bytes each type may take (MetaIO's MET_LONG has varied); ITK's size is final.
  static const std::map<std::string, std::uint64_t> scalarTypes = { { "MET_CHAR", 1 },
    { "MET_UCHAR", 1 },
    { "MET_SHORT", 2 },
    { "MET_USHORT", 2 },
    { "MET_INT", 4 },
    { "MET_UINT", 4 },
    { "MET_LONG", 4 },
    { "MET_ULONG", 4 },
    { "MET_LONG_LONG", 8 },
    { "MET_ULONG_LONG", 8 },
    { "MET_FLOAT", 4 },
    { "MET_DOUBLE", 8 } };
  const auto scalarType = scalarTypes.find(*elementType);
  if (scalarType == scalarTypes.end())
  {
    if (EndsWith(*elementType, "_ARRAY"))
    {
      Fail("is vector-valued (ElementType ",
        Printable(*elementType),
        "); only single-component images are read");
    }
    Fail("has an unsupported ElementType '", Printable(*elementType), "'");
  }
  CheckedVoxelBytes(check.sizes, scalarType->second);
  if (const std::string* binary = field("binarydata"))
  {
    if (Lower(*binary) == "false")
    {
      Fail("stores its voxels as text (BinaryData = False), which this reader does not read");
    }
  }
  bool compressed = false;
  if (const std::string* flag = field("compresseddata"))
  {
    compressed = Lower(*flag) == "true";
  }
  long long headerSize = 0;
  if (const std::string* skip = field("headersize"))
  {
    headerSize = ParseInteger(*skip, "HeaderSize");
    if (headerSize < -1)
    {
      Fail("has an invalid HeaderSize ", headerSize);
    }
  }
  if (const std::string* size = field("compresseddatasize"))
  {
    const long long bytes = ParseInteger(*size, "CompressedDataSize");
    if (bytes < 0)
    {
      Fail("has an invalid CompressedDataSize ", bytes);
    }
    check.compressedBytes = static_cast<std::uint64_t>(bytes);
  }

  const std::string dataFile = *field("elementdatafile");
  if (dataFile.empty())
  {
    Fail("has an empty ElementDataFile");
  }
  if (dataFile == "LIST" || dataFile.find_first_of(" \t") != std::string::npos)
  {
    Fail("spreads its voxels over several files (ElementDataFile = ",
      Printable(dataFile),
      "), which this reader does not read");
  }
  if (dataFile == "LOCAL" || dataFile == "Local" || dataFile == "local")
  {
    check.file = path;
    check.offset = position;
  }
  else
  {
    const fs::path data(dataFile);
    check.file = data.is_absolute() ? data : path.parent_path() / data;
    std::error_code error;
    if (!fs::is_regular_file(check.file, error))
    {
      Fail("its data file '", check.file.string(), "' does not exist");
    }
  }
  if (headerSize == -1)
  {
    check.atEnd = !compressed;
  }
  else
  {
    check.offset += static_cast<std::uint64_t>(headerSize);
  }
  check.kind = compressed ? DataCheck::Kind::ZlibStream : DataCheck::Kind::RawFile;
  return check;
}

std::uint64_t NrrdTypeBytes(const std::string& type)
{
  std::string name = Lower(type);
  if (EndsWith(name, "_t"))
  {
    name.resize(name.size() - 2);
  }
  // teem's spellings of each type, by size ("_t" dropped).
  static const std::pair<std::uint64_t, const char*> spellings[] = {
    { 1, "|signed char|int8|uchar|unsigned char|uint8|" },
    { 2, "|short|short int|signed short|signed short int|int16|" },
    { 2, "|ushort|unsigned short|unsigned short int|uint16|" },
    { 4, "|int|signed int|int32|uint|unsigned int|uint32|float|" },
    { 8, "|longlong|long long|long long int|signed long long|signed long long int|int64|" },
    { 8, "|ulonglong|unsigned long long|unsigned long long int|uint64|double|" },
  };
  for (const auto& entry : spellings)
  {
    if (name.find('|') == std::string::npos &&
      std::strstr(entry.second, ("|" + name + "|").c_str()))
    {
      return entry.first;
    }
  }
  Fail("has an unsupported NRRD type '", Printable(type), "'");
}

/// "NRRD000x", then "field: value" lines up to a blank line (or the end of a .nhdr).
DataCheck ValidateNrrd(const fs::path& path)
{
  const std::string text = ReadPrefix(path, kMaxHeaderBytes);
  if (text.size() < 8 || text.compare(0, 7, "NRRD000") != 0 ||
    !std::isdigit(static_cast<unsigned char>(text[7])))
  {
    Fail("is not a NRRD file (it does not start with NRRD000x)");
  }
  std::map<std::string, std::string> fields;
  std::size_t position = text.find('\n');
  position = position == std::string::npos ? text.size() : position + 1;
  bool blankLineEnds = false;
  while (position < text.size())
  {
    const std::size_t end = text.find('\n', position);
    std::string line =
      text.substr(position, end == std::string::npos ? std::string::npos : end - position);
    position = end == std::string::npos ? text.size() : end + 1;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.empty())
    {
      blankLineEnds = true;
      break;
    }
    if (line[0] == '#' || line.find(":=") != std::string::npos)
    {
      continue; // comments and key/value pairs
    }
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos)
    {
      Fail("has a header line that is not 'field: value': '", Printable(line), "'");
    }
    std::string key = Lower(Trim(line.substr(0, colon)));
    key.erase(std::remove(key.begin(), key.end(), ' '), key.end()); // "data file" == "datafile"
    fields[key] = Trim(line.substr(colon + 2));
  }
  if (!blankLineEnds && text.size() >= kMaxHeaderBytes)
  {
    Fail("has a NRRD header longer than 1 MiB");
  }
  auto field = [&](const char* key) -> const std::string*
  {
    const auto found = fields.find(key);
    return found == fields.end() ? nullptr : &found->second;
  };
  auto required = [&](const char* key, const char* shown) -> const std::string&
  {
    const std::string* value = field(key);
    if (!value)
    {
      Fail("is not a complete NRRD header (no '", shown, "' field)");
    }
    return *value;
  };

  const long long dimension = ParseInteger(required("dimension", "dimension"), "dimension");
  if (dimension < 1 || dimension > 5)
  {
    Fail("has dimension ", dimension, "; only images up to 4-D (and one component axis) are read");
  }
  DataCheck check;
  check.sizes =
    ParseSizes(required("sizes", "sizes"), static_cast<std::size_t>(dimension), "'sizes' field");
  check.elementBytes = NrrdTypeBytes(required("type", "type"));
  check.bytes = CheckedVoxelBytes(check.sizes, check.elementBytes);

  const std::string encoding = Lower(required("encoding", "encoding"));
  const bool raw = encoding == "raw";
  static const char* const encodings[] = {
    "raw", "gzip", "gz", "bzip2", "bz2", "ascii", "text", "txt", "hex"
  };
  if (std::none_of(std::begin(encodings),
        std::end(encodings),
        [&](const char* name) { return encoding == name; }))
  {
    Fail("has an unsupported NRRD encoding '", Printable(encoding), "'");
  }
  if (const std::string* spacings = field("spacings"))
  {
    const std::vector<std::string> words = SplitWords(*spacings);
    if (words.size() != static_cast<std::size_t>(dimension))
    {
      Fail("has ", words.size(), " spacings where the dimension is ", dimension);
    }
    for (const std::string& word : words)
    {
      double value;
      if (Lower(word) != "nan" &&
        (!ParseDouble(word, value) || !std::isfinite(value) || value == 0.0))
      {
        Fail("has an invalid spacing '", Printable(word), "' (must be finite and non-zero)");
      }
    }
  }
  if (const std::string* directions = field("spacedirections"))
  {
    const std::vector<std::string> words = SplitWords(*directions);
    if (words.size() != static_cast<std::size_t>(dimension))
    {
      Fail("has ", words.size(), " space directions where the dimension is ", dimension);
    }
    for (const std::string& word : words)
    {
      if (Lower(word) == "none")
      {
        continue;
      }
      if (word.size() < 3 || word.front() != '(' || word.back() != ')')
      {
        Fail("has an invalid space direction '", Printable(word), "'");
      }
      std::istringstream parts(word.substr(1, word.size() - 2));
      double norm = 0.0;
      int count = 0;
      for (std::string part; std::getline(parts, part, ',');)
      {
        double value;
        if (!ParseDouble(Trim(part), value) || !std::isfinite(value))
        {
          Fail("has an invalid space direction '", Printable(word), "'");
        }
        norm += value * value;
        ++count;
      }
      if (count < 1 || count > 3 || !(norm > 0.0) || !std::isfinite(norm))
      {
        Fail("has an invalid space direction '",
          Printable(word),
          "' (it must be a finite, non-zero vector)");
      }
    }
  }
  long long byteSkip = 0;
  if (const std::string* skip = field("byteskip"))
  {
    byteSkip = ParseInteger(*skip, "byte skip");
    if (byteSkip < -1)
    {
      Fail("has an invalid byte skip ", byteSkip);
    }
  }
  long long lineSkip = 0;
  if (const std::string* skip = field("lineskip"))
  {
    lineSkip = ParseInteger(*skip, "line skip");
    if (lineSkip < 0)
    {
      Fail("has an invalid line skip ", lineSkip);
    }
  }

  if (const std::string* dataFile = field("datafile"))
  {
    if (dataFile->empty() || *dataFile == "LIST" || dataFile->compare(0, 5, "LIST ") == 0 ||
      dataFile->find_first_of(" \t") != std::string::npos)
    {
      Fail("spreads its voxels over several files (data file: ",
        Printable(*dataFile),
        "), which this reader does not read");
    }
    const fs::path data(*dataFile);
    check.file = data.is_absolute() ? data : path.parent_path() / data;
    std::error_code error;
    if (!fs::is_regular_file(check.file, error))
    {
      Fail("its data file '", check.file.string(), "' does not exist");
    }
  }
  else
  {
    if (!blankLineEnds)
    {
      Fail("has no voxel data (no blank line ends the header and there is no 'data file' field)");
    }
    check.file = path;
    check.offset = position;
  }
  // teem itself refuses short compressed and text data; raw data is checked here too.
  if (raw && lineSkip == 0)
  {
    check.kind = DataCheck::Kind::RawFile;
    check.atEnd = byteSkip == -1;
    check.offset += static_cast<std::uint64_t>(std::max<long long>(byteSkip, 0));
  }
  return check;
}

int VtkTypeFor(itk::IOComponentEnum type)
{
  switch (type)
  {
    case itk::IOComponentEnum::UCHAR:
      return VTK_UNSIGNED_CHAR;
    case itk::IOComponentEnum::CHAR:
      return VTK_SIGNED_CHAR;
    case itk::IOComponentEnum::USHORT:
      return VTK_UNSIGNED_SHORT;
    case itk::IOComponentEnum::SHORT:
      return VTK_SHORT;
    case itk::IOComponentEnum::UINT:
      return VTK_UNSIGNED_INT;
    case itk::IOComponentEnum::INT:
      return VTK_INT;
    case itk::IOComponentEnum::ULONG:
      return VTK_UNSIGNED_LONG;
    case itk::IOComponentEnum::LONG:
      return VTK_LONG;
    case itk::IOComponentEnum::ULONGLONG:
      return VTK_UNSIGNED_LONG_LONG;
    case itk::IOComponentEnum::LONGLONG:
      return VTK_LONG_LONG;
    case itk::IOComponentEnum::FLOAT:
      return VTK_FLOAT;
    case itk::IOComponentEnum::DOUBLE:
      return VTK_DOUBLE;
    default:
      return -1;
  }
}

/// Column `axis` of ITK's direction, padded to 3-D.
std::array<double, 3> DirectionColumn(const itk::ImageIOBase& io, unsigned axis)
{
  std::array<double, 3> column{ 0.0, 0.0, 0.0 };
  const unsigned rank = io.GetNumberOfDimensions();
  if (axis >= rank)
  {
    column[axis] = 1.0;
    return column;
  }
  const std::vector<double> direction = io.GetDirection(axis);
  for (unsigned row = 0; row < 3; ++row)
  {
    column[row] = row < rank && row < direction.size() ? direction[row] : 0.0;
  }
  return column;
}

std::array<double, 3> OriginOf(const itk::ImageIOBase& io)
{
  std::array<double, 3> origin{ 0.0, 0.0, 0.0 };
  for (unsigned i = 0; i < std::min(3u, io.GetNumberOfDimensions()); ++i)
  {
    origin[i] = io.GetOrigin(i);
  }
  return origin;
}

double Determinant(const double m[9])
{
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
    m[2] * (m[3] * m[7] - m[4] * m[6]);
}

/// `reason` as the end of a sentence.
std::string Sentence(std::string reason)
{
  reason = Trim(reason);
  if (reason.empty() || std::string(".!?").find(reason.back()) == std::string::npos)
  {
    reason += '.';
  }
  return reason;
}

/// A failed read must not leave the previous file's voxels in the output, and leaves an
/// empty extent, so that the pipeline does not add errors of its own.
void ClearOutput(vtkInformation* outInfo)
{
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  if (vtkImageData* output = vtkImageData::GetData(outInfo))
  {
    output->Initialize();
  }
}

/// Runs an ITK call, turning its exception into a ReadError (the caller adds the file).
template <typename Call>
void ItkCall(const char* what, Call&& call)
{
  try
  {
    call();
  }
  catch (const itk::ExceptionObject& error)
  {
    Fail(what, " failed in ITK: ", Trim(error.GetDescription()));
  }
}
} // namespace

//-----------------------------------------------------------------------------------------
struct vtkMedicalImageReader::Internals
{
  // What RequestInformation learned; RequestData reads with it.
  bool Valid = false;
  Format Kind = Format::Unknown;
  fs::path Path;
  std::string ArrayName;
  std::vector<std::string> Warnings;

  itk::ImageIOBase::Pointer IO;        // single file: its header is read
  std::vector<std::uint64_t> ItkSizes; // every ITK axis (a 4-D image has 4)
  std::vector<std::string> SliceFiles; // DICOM series, sorted along the slice normal
  DataCheck Check;

  int Dimensions[3] = { 0, 0, 0 };
  double Spacing[3] = { 1.0, 1.0, 1.0 };
  double Origin[3] = { 0.0, 0.0, 0.0 };
  double Direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; // row-major
  int VtkType = -1;
  itk::IOComponentEnum ComponentType = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  std::uint64_t ComponentBytes = 0;
  std::uint64_t VolumeVoxels = 0;

  void ReadHeader(const std::string& fileName);
  void AdoptGeometry(const itk::ImageIOBase& io);
  void ReadDicomHeader(const fs::path& folder, const fs::path& chosenFile);
  vtkSmartPointer<vtkDataArray> ReadVoxels(const std::function<void(double)>& progress,
    const std::function<bool()>& aborted);
  void ReadDicomSlices(vtkDataArray* voxels,
    const std::function<void(double)>& progress,
    const std::function<bool()>& aborted);
};

void vtkMedicalImageReader::Internals::ReadHeader(const std::string& fileName)
{
  this->Path = fs::path(fileName);
  std::error_code error;
  const fs::file_status status = fs::status(this->Path, error);
  if (!fs::exists(status))
  {
    Fail("the file does not exist");
  }
  if (fs::is_directory(status))
  {
    this->ReadDicomHeader(this->Path, fs::path());
    return;
  }
  if (!fs::is_regular_file(status))
  {
    Fail("it is not a regular file");
  }
  if (FileSize(this->Path) == 0)
  {
    Fail("the file is empty");
  }
  this->Kind = FormatFromExtension(this->Path);
  switch (this->Kind)
  {
    case Format::NIfTI:
      this->Check = ValidateNifti(this->Path);
      this->IO = itk::NiftiImageIO::New();
      break;
    case Format::MetaImage:
      this->Check = ValidateMetaImage(this->Path);
      this->IO = itk::MetaImageIO::New();
      break;
    case Format::NRRD:
      this->Check = ValidateNrrd(this->Path);
      this->IO = itk::NrrdImageIO::New();
      break;
    default:
      if (HasDicomPreamble(this->Path))
      {
        this->ReadDicomHeader(this->Path.parent_path(), this->Path);
        return;
      }
      Fail("it is neither NIfTI (.nii, .nii.gz), MetaImage (.mha, .mhd), NRRD (.nrrd, .nhdr),",
        " a DICOM file nor a DICOM folder");
  }
  this->ArrayName = StemWithoutExtension(this->Path);
  const std::string name = this->Path.string();
  bool recognised = false;
  ItkCall("CanReadFile", [&] { recognised = this->IO->CanReadFile(name.c_str()); });
  if (!recognised)
  {
    Fail("ITK's ", FormatName(this->Kind), " reader does not recognise the file");
  }
  this->IO->SetFileName(name);
  ItkCall("reading the header", [&] { this->IO->ReadImageInformation(); });
  this->AdoptGeometry(*this->IO);

  DataCheck& check = this->Check;
  check.bytes =
    CheckedVoxelBytes(check.sizes, check.elementBytes ? check.elementBytes : this->ComponentBytes);
  if (check.kind == DataCheck::Kind::RawFile)
  {
    VerifyRawSize(check, this->Path);
  }
}

void vtkMedicalImageReader::Internals::AdoptGeometry(const itk::ImageIOBase& io)
{
  const unsigned rank = io.GetNumberOfDimensions();
  if (rank < 1 || rank > 4)
  {
    Fail("has ", rank, " dimensions; only 1-D to 4-D images are read");
  }
  if (io.GetNumberOfComponents() != 1)
  {
    Fail("has ",
      io.GetNumberOfComponents(),
      " components per voxel (",
      itk::ImageIOBase::GetPixelTypeAsString(io.GetPixelType()),
      " pixels); only single-component images are read");
  }
  this->ComponentType = io.GetComponentType();
  this->VtkType = VtkTypeFor(this->ComponentType);
  if (this->VtkType < 0)
  {
    Fail("has an unsupported pixel type '",
      itk::ImageIOBase::GetComponentTypeAsString(this->ComponentType),
      "'");
  }
  this->ComponentBytes = io.GetComponentSize();
  if (this->ComponentBytes !=
    static_cast<std::uint64_t>(vtkDataArray::GetDataTypeSize(this->VtkType)))
  {
    Fail("has ",
      this->ComponentBytes,
      "-byte ",
      itk::ImageIOBase::GetComponentTypeAsString(this->ComponentType),
      " voxels, which do not match VTK's type");
  }
  this->ItkSizes.clear();
  for (unsigned axis = 0; axis < rank; ++axis)
  {
    this->ItkSizes.push_back(io.GetDimensions(axis));
  }
  CheckedVoxelBytes(this->ItkSizes, this->ComponentBytes);

  std::vector<std::uint64_t> volume;
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    const std::uint64_t size = axis < rank ? io.GetDimensions(axis) : 1;
    if (size < 1 || size > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    {
      Fail("has an invalid size ", size, " along axis ", axis);
    }
    this->Dimensions[axis] = static_cast<int>(size);
    volume.push_back(size);
    const double spacing = axis < rank ? io.GetSpacing(axis) : 1.0;
    if (!std::isfinite(spacing) || spacing <= 0.0)
    {
      Fail("has an invalid voxel spacing ",
        spacing,
        " along axis ",
        axis,
        " (must be finite and positive)");
    }
    this->Spacing[axis] = spacing;
    const std::array<double, 3> column = DirectionColumn(io, axis);
    for (unsigned row = 0; row < 3; ++row)
    {
      this->Direction[3 * row + axis] = column[row];
    }
  }
  const std::array<double, 3> origin = OriginOf(io);
  std::copy(origin.begin(), origin.end(), this->Origin);
  for (int i = 0; i < 9; ++i)
  {
    if (!std::isfinite(this->Direction[i]) || (i < 3 && !std::isfinite(this->Origin[i])))
    {
      Fail("has a non-finite origin or orientation");
    }
  }
  if (std::abs(Determinant(this->Direction)) < 1e-6)
  {
    Fail("has a degenerate orientation (its direction matrix is singular)");
  }
  this->VolumeVoxels = CheckedVoxelBytes(volume, 1);
  if (rank == 4 && io.GetDimensions(3) > 1)
  {
    this->Warnings.push_back("it is 4-D with " + std::to_string(io.GetDimensions(3)) +
      " volumes; only the first volume is read");
  }
}

void vtkMedicalImageReader::Internals::ReadDicomHeader(const fs::path& folder,
  const fs::path& chosenFile)
{
  this->Kind = Format::DICOM;
  std::error_code error;
  const fs::path canonicalFolder = fs::weakly_canonical(folder, error);
  this->ArrayName = (error ? folder : canonicalFolder).filename().string();
  if (this->ArrayName.empty() || this->ArrayName == ".")
  {
    this->ArrayName = "DICOM";
  }

  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true); // split a series whose slices differ in size or orientation
  std::vector<std::string> seriesIds;
  ItkCall("scanning the folder for DICOM series",
    [&]
    {
      names->SetDirectory(folder.string());
      seriesIds = names->GetSeriesUIDs();
    });
  if (seriesIds.empty())
  {
    Fail("GDCM found no DICOM series in the folder '", folder.string(), "'");
  }
  std::vector<std::string> chosen;
  if (!chosenFile.empty())
  {
    const fs::path wanted = fs::weakly_canonical(chosenFile, error);
    for (const std::string& id : seriesIds)
    {
      std::vector<std::string> files;
      ItkCall("listing a DICOM series", [&] { files = names->GetFileNames(id); });
      for (const std::string& file : files)
      {
        std::error_code ignored;
        if (fs::weakly_canonical(fs::path(file), ignored) == wanted)
        {
          chosen = files;
        }
      }
      if (!chosen.empty())
      {
        break;
      }
    }
    if (chosen.empty())
    {
      Fail("it is a DICOM file, but GDCM found no series holding it in its folder");
    }
  }
  else
  {
    std::string largestId;
    for (const std::string& id : seriesIds)
    {
      std::vector<std::string> files;
      ItkCall("listing a DICOM series", [&] { files = names->GetFileNames(id); });
      if (files.size() > chosen.size())
      {
        chosen = files;
        largestId = id;
      }
    }
    if (seriesIds.size() > 1)
    {
      this->Warnings.push_back("the folder holds " + std::to_string(seriesIds.size()) +
        " DICOM series; reading " + largestId + ", which has the most slices (" +
        std::to_string(chosen.size()) + ")");
    }
  }
  this->SliceFiles = chosen;
  if (this->SliceFiles.empty())
  {
    Fail("its DICOM series has no slices");
  }

  auto first = itk::GDCMImageIO::New();
  first->SetFileName(this->SliceFiles.front());
  ItkCall("reading the first slice's header", [&] { first->ReadImageInformation(); });
  this->AdoptGeometry(*first);
  const std::size_t sliceCount = this->SliceFiles.size();
  if (sliceCount == 1)
  {
    // One (possibly multi-frame) file: read as a single-file image.
    this->IO = first;
    return;
  }
  if (first->GetNumberOfDimensions() > 2 && first->GetDimensions(2) > 1)
  {
    Fail("its series mixes ",
      sliceCount,
      " files with multi-frame ones (",
      first->GetDimensions(2),
      " frames in '",
      this->SliceFiles.front(),
      "')");
  }
  auto last = itk::GDCMImageIO::New();
  last->SetFileName(this->SliceFiles.back());
  ItkCall("reading the last slice's header", [&] { last->ReadImageInformation(); });

  // Slice spacing and stacking direction from the first and last positions (as ITK's
  // ImageSeriesReader does), so a tilted stack keeps its true geometry.
  const std::array<double, 3> p0 = OriginOf(*first);
  const std::array<double, 3> pn = OriginOf(*last);
  const double step[3] = { pn[0] - p0[0], pn[1] - p0[1], pn[2] - p0[2] };
  const double distance = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
  if (!std::isfinite(distance) || distance < 1e-6)
  {
    this->Warnings.push_back("its slices share one position; the slice spacing is taken from "
                             "the header instead");
  }
  else
  {
    this->Spacing[2] = distance / static_cast<double>(sliceCount - 1);
    double alongNormal = 0.0;
    for (int row = 0; row < 3; ++row)
    {
      alongNormal += this->Direction[3 * row + 2] * step[row] / distance;
      this->Direction[3 * row + 2] = step[row] / distance;
    }
    if (std::abs(alongNormal) < 0.9995)
    {
      this->Warnings.push_back("its slices are stacked at " +
        std::to_string(std::acos(std::min(1.0, std::abs(alongNormal))) * 180.0 / kPi) +
        " degrees from their normal (gantry tilt); the direction matrix follows the stack");
    }
    if (std::abs(Determinant(this->Direction)) < 1e-6)
    {
      Fail("has a degenerate slice stack (the stacking direction lies in the slice plane)");
    }
  }
  if (sliceCount > static_cast<std::size_t>(std::numeric_limits<int>::max()))
  {
    Fail("has too many slices");
  }
  this->Dimensions[2] = static_cast<int>(sliceCount);
  this->ItkSizes = { std::uint64_t(this->Dimensions[0]),
    std::uint64_t(this->Dimensions[1]),
    std::uint64_t(sliceCount) };
  this->VolumeVoxels = CheckedVoxelBytes(this->ItkSizes, 1);
  CheckedVoxelBytes(this->ItkSizes, this->ComponentBytes);
}

vtkSmartPointer<vtkDataArray> vtkMedicalImageReader::Internals::ReadVoxels(
  const std::function<void(double)>& progress,
  const std::function<bool()>& aborted)
{
  const DataCheck& check = this->Check;
  if (check.kind == DataCheck::Kind::GzipStream)
  {
    const std::uint64_t needed = check.offset + check.bytes;
    const std::uint64_t got =
      GzipStreamBytes(check.file, needed, [&](double f) { progress(0.3 * f); });
    if (got < needed)
    {
      Fail("its gzip stream ends after ",
        got,
        " decompressed bytes where the header needs ",
        needed,
        " (",
        check.offset,
        " before the voxels, ",
        check.bytes,
        " of voxels): it is truncated");
    }
  }
  else if (check.kind == DataCheck::Kind::ZlibStream)
  {
    const std::uint64_t got =
      ZlibStreamBytes(check.file, check.offset, check.compressedBytes, check.bytes);
    if (got < check.bytes)
    {
      Fail(Describe(check, this->Path),
        " decompresses to ",
        got,
        " bytes of voxel data where the header describes ",
        check.bytes,
        ": it is truncated");
    }
  }
  progress(0.3);

  vtkSmartPointer<vtkDataArray> voxels;
  try
  {
    voxels.TakeReference(vtkDataArray::CreateDataArray(this->VtkType));
    voxels->SetNumberOfTuples(static_cast<vtkIdType>(this->VolumeVoxels));
  }
  catch (const std::bad_alloc&)
  {
    Fail("there is not enough memory for ", this->VolumeVoxels, " voxels");
  }
  if (!voxels || voxels->GetNumberOfTuples() != static_cast<vtkIdType>(this->VolumeVoxels))
  {
    Fail("there is not enough memory for ", this->VolumeVoxels, " voxels");
  }
  if (aborted())
  {
    return nullptr;
  }
  if (!this->IO)
  {
    this->ReadDicomSlices(voxels, progress, aborted);
    return voxels;
  }

  // The whole image as one region; a 4-D image is read whole, then cut to its first volume
  // (not every ITK reader honours a smaller region).
  const unsigned rank = static_cast<unsigned>(this->ItkSizes.size());
  itk::ImageIORegion region(rank);
  std::uint64_t allVoxels = 1;
  for (unsigned axis = 0; axis < rank; ++axis)
  {
    region.SetIndex(axis, 0);
    region.SetSize(axis, this->ItkSizes[axis]);
    allVoxels *= this->ItkSizes[axis];
  }
  this->IO->SetIORegion(region);
  const std::uint64_t itkBytes = this->IO->GetImageSizeInBytes();
  if (itkBytes != allVoxels * this->ComponentBytes)
  {
    Fail("ITK's reader would write ",
      itkBytes,
      " bytes where ",
      allVoxels * this->ComponentBytes,
      " were expected");
  }
  if (allVoxels == this->VolumeVoxels)
  {
    ItkCall("reading the voxels", [&] { this->IO->Read(voxels->GetVoidPointer(0)); });
  }
  else
  {
    std::vector<unsigned char> whole;
    try
    {
      whole.resize(static_cast<std::size_t>(itkBytes));
    }
    catch (const std::bad_alloc&)
    {
      Fail("there is not enough memory for its ", itkBytes, " bytes");
    }
    ItkCall("reading the voxels", [&] { this->IO->Read(whole.data()); });
    std::memcpy(voxels->GetVoidPointer(0),
      whole.data(),
      static_cast<std::size_t>(this->VolumeVoxels * this->ComponentBytes));
  }
  progress(0.95);
  return voxels;
}

void vtkMedicalImageReader::Internals::ReadDicomSlices(vtkDataArray* voxels,
  const std::function<void(double)>& progress,
  const std::function<bool()>& aborted)
{
  const std::size_t sliceVoxels =
    static_cast<std::size_t>(this->Dimensions[0]) * static_cast<std::size_t>(this->Dimensions[1]);
  const std::size_t sliceBytes = sliceVoxels * static_cast<std::size_t>(this->ComponentBytes);
  auto* target = static_cast<unsigned char*>(voxels->GetVoidPointer(0));
  double worstOffset = 0.0;
  std::size_t worstSlice = 0;
  const std::size_t count = this->SliceFiles.size();
  for (std::size_t k = 0; k < count; ++k)
  {
    if (aborted())
    {
      return;
    }
    const std::string& file = this->SliceFiles[k];
    auto io = itk::GDCMImageIO::New();
    io->SetFileName(file);
    ItkCall("reading a slice header", [&] { io->ReadImageInformation(); });
    const unsigned rank = io->GetNumberOfDimensions();
    const std::uint64_t depth = rank > 2 ? io->GetDimensions(2) : 1;
    if (rank < 2 || io->GetDimensions(0) != static_cast<std::uint64_t>(this->Dimensions[0]) ||
      io->GetDimensions(1) != static_cast<std::uint64_t>(this->Dimensions[1]) || depth != 1 ||
      io->GetNumberOfComponents() != 1 || io->GetComponentType() != this->ComponentType)
    {
      Fail("its slice '",
        file,
        "' is ",
        io->GetDimensions(0),
        " x ",
        rank > 1 ? io->GetDimensions(1) : 1,
        " x ",
        depth,
        " ",
        itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType()),
        " with ",
        io->GetNumberOfComponents(),
        " component(s), where the series starts with ",
        this->Dimensions[0],
        " x ",
        this->Dimensions[1],
        " x 1 ",
        itk::ImageIOBase::GetComponentTypeAsString(this->ComponentType),
        " with 1");
    }
    itk::ImageIORegion region(rank);
    for (unsigned axis = 0; axis < rank; ++axis)
    {
      region.SetIndex(axis, 0);
      region.SetSize(axis, io->GetDimensions(axis));
    }
    io->SetIORegion(region);
    if (io->GetImageSizeInBytes() != sliceBytes)
    {
      Fail("its slice '",
        file,
        "' would give ",
        io->GetImageSizeInBytes(),
        " bytes, not ",
        sliceBytes);
    }
    ItkCall("reading a slice", [&] { io->Read(target + k * sliceBytes); });

    const std::array<double, 3> position = OriginOf(*io);
    double offset = 0.0;
    for (int row = 0; row < 3; ++row)
    {
      const double expected = this->Origin[row] +
        static_cast<double>(k) * this->Spacing[2] * this->Direction[3 * row + 2];
      offset += (position[row] - expected) * (position[row] - expected);
    }
    offset = std::sqrt(offset);
    if (offset > worstOffset)
    {
      worstOffset = offset;
      worstSlice = k;
    }
    progress(0.3 + 0.65 * static_cast<double>(k + 1) / static_cast<double>(count));
  }
  if (worstOffset > 0.1 * this->Spacing[2])
  {
    std::ostringstream text;
    text << "its slices are not evenly spaced (slice " << worstSlice << " lies " << worstOffset
         << " mm from an even " << this->Spacing[2]
         << " mm spacing; missing slices?); the volume assumes even spacing";
    this->Warnings.push_back(text.str());
  }
}

//-----------------------------------------------------------------------------------------
vtkStandardNewMacro(vtkMedicalImageReader);

vtkMedicalImageReader::vtkMedicalImageReader()
  : Impl(new Internals)
{
  this->SetNumberOfInputPorts(0);
}

vtkMedicalImageReader::~vtkMedicalImageReader()
{
  this->SetFileName(nullptr);
}

int vtkMedicalImageReader::CanReadFile(const char* path)
{
  if (!path || !*path)
  {
    return 0;
  }
  std::error_code error;
  const fs::path file(path);
  const fs::file_status status = fs::status(file, error);
  if (error)
  {
    return 0;
  }
  if (fs::is_directory(status))
  {
    return FolderHoldsDicom(file) ? 1 : 0;
  }
  if (!fs::is_regular_file(status))
  {
    return 0;
  }
  if (FormatFromExtension(file) != Format::Unknown)
  {
    return 1;
  }
  return HasDicomPreamble(file) ? 1 : 0;
}

const char* vtkMedicalImageReader::GetArrayName()
{
  return this->Impl->Valid ? this->Impl->ArrayName.c_str() : "";
}

const char* vtkMedicalImageReader::GetFormatName()
{
  return this->Impl->Valid ? FormatName(this->Impl->Kind) : "";
}

int vtkMedicalImageReader::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  *this->Impl = Internals();
  Internals& impl = *this->Impl;
  const std::string fileName = this->FileName ? this->FileName : "";
  if (fileName.empty())
  {
    vtkErrorMacro(<< "No FileName is set.");
    ClearOutput(outInfo);
    return 0;
  }
  try
  {
    impl.ReadHeader(fileName);
  }
  catch (const ReadError& error)
  {
    vtkErrorMacro(<< "Cannot read '" << fileName << "': " << Sentence(error.what()));
    ClearOutput(outInfo);
    return 0;
  }
  catch (const std::exception& error) // ITK's exceptions are std::exceptions too
  {
    vtkErrorMacro(<< "Cannot read '" << fileName << "': " << Sentence(error.what()));
    ClearOutput(outInfo);
    return 0;
  }
  for (const std::string& warning : impl.Warnings)
  {
    vtkWarningMacro(<< "'" << fileName << "': " << Sentence(warning));
  }
  impl.Warnings.clear();
  impl.Valid = true;

  const int extent[6] = {
    0, impl.Dimensions[0] - 1, 0, impl.Dimensions[1] - 1, 0, impl.Dimensions[2] - 1
  };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::SPACING(), impl.Spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), impl.Origin, 3);
  outInfo->Set(vtkDataObject::DIRECTION(), impl.Direction, 9);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, impl.VtkType, 1);
  return 1;
}

int vtkMedicalImageReader::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  Internals& impl = *this->Impl;
  const std::string fileName = this->FileName ? this->FileName : "";
  output->Initialize();
  if (!impl.Valid)
  {
    return 1; // RequestInformation has reported why; the output stays empty
  }
  this->UpdateProgress(0.0);
  vtkSmartPointer<vtkDataArray> voxels;
  try
  {
    voxels = impl.ReadVoxels([this](double fraction) { this->UpdateProgress(fraction); },
      [this]() { return this->GetAbortExecute() != 0; });
  }
  catch (const ReadError& error)
  {
    vtkErrorMacro(<< "Cannot read '" << fileName << "': " << Sentence(error.what()));
    output->Initialize();
    return 0;
  }
  catch (const std::exception& error)
  {
    vtkErrorMacro(<< "Cannot read '" << fileName << "': " << Sentence(error.what()));
    output->Initialize();
    return 0;
  }
  for (const std::string& warning : impl.Warnings)
  {
    vtkWarningMacro(<< "'" << fileName << "': " << Sentence(warning));
  }
  impl.Warnings.clear();
  if (!voxels || this->GetAbortExecute())
  {
    output->Initialize();
    return 1;
  }

  output->SetExtent(
    0, impl.Dimensions[0] - 1, 0, impl.Dimensions[1] - 1, 0, impl.Dimensions[2] - 1);
  output->SetSpacing(impl.Spacing);
  output->SetOrigin(impl.Origin);
  output->SetDirectionMatrix(impl.Direction);
  voxels->SetName(impl.ArrayName.c_str());
  output->GetPointData()->SetScalars(voxels);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMedicalImageReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Format: " << this->GetFormatName() << "\n";
  os << indent << "ArrayName: " << this->GetArrayName() << "\n";
}
