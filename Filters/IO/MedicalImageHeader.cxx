// SPDX-License-Identifier: BSD-3-Clause
// VTK-free, ITK-free header validation of vtkMedicalImageReader (see MedicalImageHeader.h).
#include "MedicalImageHeader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>

namespace infofusion
{
namespace header
{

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

std::uint16_t Swap16(std::uint16_t v)
{
  return static_cast<std::uint16_t>((v >> 8) | (v << 8));
}

std::uint32_t Swap32(std::uint32_t v)
{
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

std::string Describe(const DataCheck& check, const fs::path& headerFile)
{
  return check.file == headerFile ? std::string("the file")
                                  : "the data file '" + check.file.string() + "'";
}

void CheckRawSize(const DataCheck& check, std::uint64_t fileSize, const std::string& what)
{
  const std::uint64_t available =
    check.atEnd ? fileSize : (fileSize > check.offset ? fileSize - check.offset : 0);
  if (available < check.bytes)
  {
    Fail(what,
      " holds ",
      available,
      " bytes of voxel data where the header",
      " describes ",
      check.bytes,
      ": it is truncated");
  }
}

void CheckDirection(const double direction[9])
{
  for (int i = 0; i < 9; ++i)
  {
    if (!std::isfinite(direction[i]))
    {
      Fail("has a non-finite origin or orientation");
    }
  }
  const double* m = direction;
  const double determinant = m[0] * (m[4] * m[8] - m[5] * m[7]) -
    m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (!(std::abs(determinant) >= 1e-6))
  {
    Fail("has a degenerate orientation (its direction matrix is singular)");
  }
  // Columns are the axes' unit vectors: D^T D must be the identity. ITK writes them in
  // double from float headers, so 1e-3 leaves room for rounding and nothing else.
  double worst = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      double dot = 0.0;
      for (int row = 0; row < 3; ++row)
      {
        dot += direction[3 * row + a] * direction[3 * row + b];
      }
      worst = std::max(worst, std::abs(dot - (a == b ? 1.0 : 0.0)));
    }
  }
  if (!(worst <= kOrthonormalTolerance))
  {
    std::ostringstream rows;
    rows.precision(6);
    for (int row = 0; row < 3; ++row)
    {
      rows << (row ? "; " : "") << direction[3 * row] << " " << direction[3 * row + 1] << " "
           << direction[3 * row + 2];
    }
    Fail("has a direction matrix that is not orthonormal (rows ",
      rows.str(),
      "; D^T D differs from the identity by ",
      worst,
      ")");
  }
}

namespace
{
/// The fields of a NIfTI-1 header, in the file's byte order.
struct NiftiFields
{
  const unsigned char* header;
  bool swap;

  std::int16_t Int16At(std::size_t offset) const
  {
    std::uint16_t raw;
    std::memcpy(&raw, header + offset, 2);
    return static_cast<std::int16_t>(swap ? Swap16(raw) : raw);
  }

  float FloatAt(std::size_t offset) const
  {
    std::uint32_t raw;
    std::memcpy(&raw, header + offset, 4);
    raw = swap ? Swap32(raw) : raw;
    float value;
    std::memcpy(&value, &raw, 4);
    return value;
  }
};

/// The header's byte order from sizeof_hdr (348 either way; NIfTI-2's 540 is refused),
/// once the whole header is there; then the single-file magic.
NiftiFields NiftiByteOrder(const unsigned char* header, std::size_t got, bool compressed)
{
  if (got < kNiftiHeaderBytes)
  {
    Fail("is too short for a NIfTI-1 header (",
      got,
      compressed ? " bytes decompressed" : " bytes",
      ", 348 needed)");
  }
  std::uint32_t sizeofHeader;
  std::memcpy(&sizeofHeader, header, 4);
  const bool swap = sizeofHeader != 348 && Swap32(sizeofHeader) == 348;
  if (sizeofHeader != 348 && !swap)
  {
    if (sizeofHeader == 540 || Swap32(sizeofHeader) == 540)
    {
      Fail("is a NIfTI-2 file; ITK 5.2 reads NIfTI-1 only");
    }
    Fail("is not a NIfTI-1 file (sizeof_hdr is ",
      static_cast<std::int32_t>(sizeofHeader),
      ", not 348)");
  }
  if (std::memcmp(header + 344, "n+1\0", 4) != 0)
  {
    Fail("has no single-file NIfTI-1 magic \"n+1\" (magic is \"",
      Printable(std::string(reinterpret_cast<const char*>(header + 344), 3)),
      "\"); Analyze and two-file NIfTI are not read");
  }
  return { header, swap };
}

/// dim[0] (the rank, 1 to 7) and dim[1] to dim[7] (1 beyond the rank), refused unless
/// a single-component image of up to 4 dimensions.
std::array<int, 8> NiftiDimensions(const NiftiFields& fields)
{
  std::array<int, 8> dim{};
  const int rank = fields.Int16At(40);
  if (rank < 1 || rank > 7)
  {
    Fail("has an invalid dim[0] = ", rank, " (must be 1 to 7)");
  }
  dim[0] = rank;
  for (int i = 1; i <= 7; ++i)
  {
    dim[i] = i <= rank ? fields.Int16At(40 + 2 * i) : 1;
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
  return dim;
}

/// The bytes of one voxel of NIfTI datatype `datatype` on disk; multi-component and
/// unknown types are refused.
std::uint64_t NiftiBytesPerVoxel(int datatype)
{
  switch (datatype)
  {
    case 2:   // UINT8
    case 256: // INT8
      return 1;
    case 4:   // INT16
    case 512: // UINT16
      return 2;
    case 8:   // INT32
    case 768: // UINT32
    case 16:  // FLOAT32
      return 4;
    case 64:   // FLOAT64
    case 1024: // INT64
    case 1280: // UINT64
      return 8;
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
}

/// The spacings, pixdim, qform and sform: ITK's orientation code aborts the process
/// (vnl's assert_finite) on a non-finite qform or sform; a huge one overflows on the way
/// there.
void CheckNiftiGeometry(const NiftiFields& fields, int rank)
{
  for (int i = 1; i <= std::min(rank, 3); ++i)
  {
    const float spacing = fields.FloatAt(76 + 4 * i);
    if (!std::isfinite(spacing) || spacing == 0.0f)
    {
      Fail("has an invalid voxel spacing pixdim[",
        i,
        "] = ",
        spacing,
        " (must be finite and non-zero)");
    }
  }
  constexpr float kLargestCoordinate = 1.0e9f;
  auto usable = [&](float value)
  { return std::isfinite(value) && std::abs(value) <= kLargestCoordinate; };
  for (int i = 0; i <= rank; ++i)
  {
    if (!usable(fields.FloatAt(76 + 4 * i)))
    {
      Fail("has an unusable pixdim[", i, "] = ", fields.FloatAt(76 + 4 * i));
    }
  }
  for (std::size_t offset = 256; offset < 328; offset += 4) // quatern_b..qoffset_z, srow_x..z
  {
    if (!usable(fields.FloatAt(offset)))
    {
      Fail("has an unusable ",
        offset < 280 ? "qform" : "sform",
        " entry ",
        fields.FloatAt(offset),
        " (not finite, or beyond 1e9)");
    }
  }
}
} // namespace

/// NIfTI-1: the 348-byte header, read as niftilib reads it (either byte order).
DataCheck ValidateNiftiHeader(const unsigned char* header,
  std::size_t got,
  bool compressed,
  const fs::path& path)
{
  const NiftiFields fields = NiftiByteOrder(header, got, compressed);
  const std::array<int, 8> dim = NiftiDimensions(fields);
  const std::uint64_t bytesPerVoxel = NiftiBytesPerVoxel(fields.Int16At(70));
  CheckNiftiGeometry(fields, dim[0]);
  const float voxOffset = fields.FloatAt(108);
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

namespace
{
/// A text header's fields, by lower-case name.
struct HeaderFields
{
  std::map<std::string, std::string> values;

  /// The field's value, or null when the header does not have it.
  const std::string* find(const char* key) const
  {
    const auto found = values.find(key);
    return found == values.end() ? nullptr : &found->second;
  }
};

/// The line that starts at `position` (without its '\n'); `position` moves past it.
std::string NextLine(const std::string& text, std::size_t& position)
{
  const std::size_t end = text.find('\n', position);
  std::string line =
    text.substr(position, end == std::string::npos ? std::string::npos : end - position);
  position = end == std::string::npos ? text.size() : end + 1;
  return line;
}

/// The integer field `key` (`shown` in messages), 0 when absent, refused below `least`.
long long IntegerField(const HeaderFields& fields,
  const char* key,
  const char* shown,
  long long least)
{
  const std::string* text = fields.find(key);
  if (!text)
  {
    return 0;
  }
  const long long value = ParseInteger(*text, shown);
  if (value < least)
  {
    Fail("has an invalid ", shown, " ", value);
  }
  return value;
}

/// A detached data file, named relative to the header's folder; it must exist.
fs::path DetachedDataFile(const std::string& name, const fs::path& headerPath)
{
  const fs::path data(name);
  const fs::path file = data.is_absolute() ? data : headerPath.parent_path() / data;
  std::error_code error;
  if (!fs::is_regular_file(file, error))
  {
    Fail("its data file '", file.string(), "' does not exist");
  }
  return file;
}

/// MetaIO's "Key = Value" lines up to ElementDataFile; `position` becomes the offset of
/// the line after it (where local voxels start).
HeaderFields ReadMetaImageFields(const std::string& text, std::size_t& position)
{
  HeaderFields fields;
  position = 0;
  while (position < text.size())
  {
    const std::string line = Trim(NextLine(text, position));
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
    fields.values[key] = Trim(line.substr(equals + 1));
    if (key == "elementdatafile")
    {
      return fields;
    }
  }
  Fail("is not a complete MetaImage header (no ElementDataFile field",
    text.size() >= kMaxHeaderBytes ? " in its first MiB)" : ")");
}

/// ElementSpacing or ElementSize (`shown`), when present: `ndims` finite, positive values.
void CheckMetaImageSpacing(const std::string* spacing, const char* shown, long long ndims)
{
  if (!spacing)
  {
    return;
  }
  const std::vector<std::string> words = SplitWords(*spacing);
  if (words.size() < static_cast<std::size_t>(ndims))
  {
    Fail("has ",
      words.size(),
      " values in ",
      shown,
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
        shown,
        " '",
        Printable(*spacing),
        "' (spacing must be finite and positive)");
    }
  }
}

/// ObjectType, NDims, DimSize and the spacings: the image's sizes.
std::vector<std::uint64_t> MetaImageSizes(const HeaderFields& fields)
{
  if (const std::string* type = fields.find("objecttype"))
  {
    if (Lower(*type) != "image")
    {
      Fail("is a MetaIO '", Printable(*type), "' object, not an Image");
    }
  }
  const std::string* ndimsText = fields.find("ndims");
  if (!ndimsText)
  {
    Fail("is not a complete MetaImage header (no NDims field)");
  }
  const long long ndims = ParseInteger(*ndimsText, "NDims");
  if (ndims < 1 || ndims > 4)
  {
    Fail("has NDims = ", ndims, "; only 1-D to 4-D images are read");
  }
  const std::string* dimSize = fields.find("dimsize");
  if (!dimSize)
  {
    Fail("is not a complete MetaImage header (no DimSize field)");
  }
  std::vector<std::uint64_t> sizes =
    ParseSizes(*dimSize, static_cast<std::size_t>(ndims), "DimSize");
  CheckMetaImageSpacing(fields.find("elementspacing"), "ElementSpacing", ndims);
  CheckMetaImageSpacing(fields.find("elementsize"), "ElementSize", ndims);
  return sizes;
}

/// ElementNumberOfChannels and ElementType: the least bytes an element may take (MetaIO's
/// MET_LONG has varied); ITK's size is final.
std::uint64_t MetaImageElementBytes(const HeaderFields& fields)
{
  if (const std::string* channels = fields.find("elementnumberofchannels"))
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
  const std::string* elementType = fields.find("elementtype");
  if (!elementType)
  {
    Fail("is not a complete MetaImage header (no ElementType field)");
  }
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
  return scalarType->second;
}

/// BinaryData, CompressedData, HeaderSize, CompressedDataSize and ElementDataFile: where
/// the voxels lie, into `check` (LOCAL voxels start at `position`).
void LocateMetaImageData(const HeaderFields& fields,
  const fs::path& path,
  std::size_t position,
  DataCheck& check)
{
  if (const std::string* binary = fields.find("binarydata"))
  {
    if (Lower(*binary) == "false")
    {
      Fail("stores its voxels as text (BinaryData = False), which this reader does not read");
    }
  }
  const std::string* flag = fields.find("compresseddata");
  const bool compressed = flag && Lower(*flag) == "true";
  const long long headerSize = IntegerField(fields, "headersize", "HeaderSize", -1);
  check.compressedBytes =
    static_cast<std::uint64_t>(IntegerField(fields, "compresseddatasize", "CompressedDataSize", 0));

  const std::string dataFile = *fields.find("elementdatafile");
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
    check.file = DetachedDataFile(dataFile, path);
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
}
} // namespace

/// "Key = Value" lines up to ElementDataFile, as MetaIO reads them.
DataCheck ValidateMetaImageHeader(const std::string& text, const fs::path& path)
{
  std::size_t position = 0;
  const HeaderFields fields = ReadMetaImageFields(text, position);
  DataCheck check;
  check.sizes = MetaImageSizes(fields);
  CheckedVoxelBytes(check.sizes, MetaImageElementBytes(fields));
  LocateMetaImageData(fields, path, position, check);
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

namespace
{
/// The "field: value" lines after the magic line, up to a blank line (`blankLineEnds`:
/// the voxels follow it, from `position`) or the end of the text (a detached header).
/// Comments and key/value pairs (":=") are skipped; field names are lower case, spaces
/// dropped ("data file" == "datafile").
HeaderFields ReadNrrdFields(const std::string& text, std::size_t& position, bool& blankLineEnds)
{
  HeaderFields fields;
  position = 0;
  NextLine(text, position); // NRRD000x
  blankLineEnds = false;
  while (position < text.size())
  {
    std::string line = NextLine(text, position);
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
      continue;
    }
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos)
    {
      Fail("has a header line that is not 'field: value': '", Printable(line), "'");
    }
    std::string key = Lower(Trim(line.substr(0, colon)));
    key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
    fields.values[key] = Trim(line.substr(colon + 2));
  }
  if (!blankLineEnds && text.size() >= kMaxHeaderBytes)
  {
    Fail("has a NRRD header longer than 1 MiB");
  }
  return fields;
}

const std::string& RequiredNrrdField(const HeaderFields& fields, const char* key, const char* shown)
{
  const std::string* value = fields.find(key);
  if (!value)
  {
    Fail("is not a complete NRRD header (no '", shown, "' field)");
  }
  return *value;
}

/// Any of teem's encodings is accepted here (ITK refuses those it cannot read itself).
void CheckNrrdEncoding(const std::string& encoding)
{
  static const char* const encodings[] = {
    "raw", "gzip", "gz", "bzip2", "bz2", "ascii", "text", "txt", "hex"
  };
  if (std::none_of(std::begin(encodings),
        std::end(encodings),
        [&](const char* name) { return encoding == name; }))
  {
    Fail("has an unsupported NRRD encoding '", Printable(encoding), "'");
  }
}

/// One spacing per axis, each finite and non-zero, or "nan" (an axis without one).
void CheckNrrdSpacings(const std::string& spacings, long long dimension)
{
  const std::vector<std::string> words = SplitWords(spacings);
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

/// "(x,y,z)" with 1 to 3 finite components and a finite, non-zero norm.
void CheckNrrdSpaceDirection(const std::string& word)
{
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

/// One space direction per axis, "none" for an axis without one.
void CheckNrrdSpaceDirections(const std::string& directions, long long dimension)
{
  const std::vector<std::string> words = SplitWords(directions);
  if (words.size() != static_cast<std::size_t>(dimension))
  {
    Fail("has ", words.size(), " space directions where the dimension is ", dimension);
  }
  for (const std::string& word : words)
  {
    if (Lower(word) != "none")
    {
      CheckNrrdSpaceDirection(word);
    }
  }
}

/// Where the voxels lie: the detached "data file" (one file only), or after the header's
/// blank line. Raw data without line skips is checked for its size (teem itself refuses
/// short compressed and text data).
void LocateNrrdData(const HeaderFields& fields,
  const fs::path& path,
  std::size_t position,
  bool blankLineEnds,
  bool raw,
  DataCheck& check)
{
  const long long byteSkip = IntegerField(fields, "byteskip", "byte skip", -1);
  const long long lineSkip = IntegerField(fields, "lineskip", "line skip", 0);
  if (const std::string* dataFile = fields.find("datafile"))
  {
    if (dataFile->empty() || *dataFile == "LIST" || dataFile->compare(0, 5, "LIST ") == 0 ||
      dataFile->find_first_of(" \t") != std::string::npos)
    {
      Fail("spreads its voxels over several files (data file: ",
        Printable(*dataFile),
        "), which this reader does not read");
    }
    check.file = DetachedDataFile(*dataFile, path);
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
  if (raw && lineSkip == 0)
  {
    check.kind = DataCheck::Kind::RawFile;
    check.atEnd = byteSkip == -1;
    check.offset += static_cast<std::uint64_t>(std::max<long long>(byteSkip, 0));
  }
}
} // namespace

/// "NRRD000x", then "field: value" lines up to a blank line (or the end of a .nhdr).
DataCheck ValidateNrrdHeader(const std::string& text, const fs::path& path)
{
  if (text.size() < 8 || text.compare(0, 7, "NRRD000") != 0 ||
    !std::isdigit(static_cast<unsigned char>(text[7])))
  {
    Fail("is not a NRRD file (it does not start with NRRD000x)");
  }
  std::size_t position = 0;
  bool blankLineEnds = false;
  const HeaderFields fields = ReadNrrdFields(text, position, blankLineEnds);

  const long long dimension =
    ParseInteger(RequiredNrrdField(fields, "dimension", "dimension"), "dimension");
  if (dimension < 1 || dimension > 5)
  {
    Fail("has dimension ", dimension, "; only images up to 4-D (and one component axis) are read");
  }
  DataCheck check;
  check.sizes = ParseSizes(RequiredNrrdField(fields, "sizes", "sizes"),
    static_cast<std::size_t>(dimension),
    "'sizes' field");
  check.elementBytes = NrrdTypeBytes(RequiredNrrdField(fields, "type", "type"));
  check.bytes = CheckedVoxelBytes(check.sizes, check.elementBytes);

  const std::string encoding = Lower(RequiredNrrdField(fields, "encoding", "encoding"));
  CheckNrrdEncoding(encoding);
  if (const std::string* spacings = fields.find("spacings"))
  {
    CheckNrrdSpacings(*spacings, dimension);
  }
  if (const std::string* directions = fields.find("spacedirections"))
  {
    CheckNrrdSpaceDirections(*directions, dimension);
  }
  LocateNrrdData(fields, path, position, blankLineEnds, encoding == "raw", check);
  return check;
}
} // namespace header
} // namespace infofusion
