// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMedicalImageWriter.h"

#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMatrix3x3.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

// ITK stays in this file: ParaView's client-server wrapping parses the header.
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace
{
/// A refusal; the message completes "Cannot write '<file>': ".
struct WriteError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

template <typename... Parts>
[[noreturn]] void Refuse(const Parts&... parts)
{
  std::ostringstream message;
  (message << ... << parts);
  throw WriteError(message.str());
}

enum class Format
{
  Unknown,
  NIfTI,
  NRRD,
  MetaImage
};

struct Extension
{
  const char* text;
  Format format;
};

// Longest first: ".nii.gz" before ".nii".
const std::array<Extension, 6> kExtensions = { {
  { ".nii.gz", Format::NIfTI },
  { ".nii", Format::NIfTI },
  { ".nrrd", Format::NRRD },
  { ".nhdr", Format::NRRD },
  { ".mha", Format::MetaImage },
  { ".mhd", Format::MetaImage },
} };

std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix)
{
  return text.size() > suffix.size() &&
    text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The extension of `name` among the six (lower case), or nullptr.
const Extension* ExtensionOf(const std::string& name)
{
  const std::string lower = Lower(name);
  for (const Extension& extension : kExtensions)
  {
    if (EndsWith(lower, extension.text))
    {
      return &extension;
    }
  }
  return nullptr;
}

itk::IOComponentEnum ItkTypeFor(int vtkType)
{
  switch (vtkType)
  {
    case VTK_UNSIGNED_CHAR:
      return itk::IOComponentEnum::UCHAR;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return itk::IOComponentEnum::CHAR;
    case VTK_UNSIGNED_SHORT:
      return itk::IOComponentEnum::USHORT;
    case VTK_SHORT:
      return itk::IOComponentEnum::SHORT;
    case VTK_UNSIGNED_INT:
      return itk::IOComponentEnum::UINT;
    case VTK_INT:
      return itk::IOComponentEnum::INT;
    case VTK_UNSIGNED_LONG:
      return itk::IOComponentEnum::ULONG;
    case VTK_LONG:
      return itk::IOComponentEnum::LONG;
    case VTK_UNSIGNED_LONG_LONG:
      return itk::IOComponentEnum::ULONGLONG;
    case VTK_LONG_LONG:
      return itk::IOComponentEnum::LONGLONG;
    case VTK_ID_TYPE:
      return sizeof(vtkIdType) == 8 ? itk::IOComponentEnum::LONGLONG : itk::IOComponentEnum::INT;
    case VTK_FLOAT:
      return itk::IOComponentEnum::FLOAT;
    case VTK_DOUBLE:
      return itk::IOComponentEnum::DOUBLE;
    default:
      return itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  }
}

std::string PointArrayNames(vtkPointData* pointData)
{
  std::string names;
  for (int i = 0; i < pointData->GetNumberOfArrays(); ++i)
  {
    const char* name = pointData->GetArrayName(i);
    names += (names.empty() ? "'" : ", '") + std::string(name ? name : "") + "'";
  }
  return names.empty() ? "none" : names;
}

/// A folder beside the target that ITK writes into; removed with whatever it still holds.
struct TemporaryFolder
{
  fs::path Path;
  ~TemporaryFolder()
  {
    if (!this->Path.empty())
    {
      std::error_code ignored;
      fs::remove_all(this->Path, ignored);
    }
  }
};

fs::path MakeTemporaryFolder(const fs::path& folder, const std::string& name)
{
  std::random_device entropy;
  std::error_code error;
  for (int attempt = 0; attempt < 16; ++attempt)
  {
    std::ostringstream tag;
    tag << std::hex << entropy() << entropy();
    const fs::path candidate = folder / ("." + name + ".writing-" + tag.str());
    if (fs::create_directory(candidate, error))
    {
      return candidate;
    }
    if (error)
    {
      Refuse("its folder '", folder.string(), "' cannot be written (", error.message(), ")");
    }
  }
  Refuse("no temporary folder could be made in '", folder.string(), "'");
}

/// Bytes that zlib's raw deflate makes of `data` with this level and strategy.
std::size_t DeflatedSize(const unsigned char* data, std::size_t size, int level, int strategy)
{
  z_stream stream{};
  if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, strategy) != Z_OK)
  {
    return size;
  }
  std::vector<unsigned char> packed(deflateBound(&stream, static_cast<uLong>(size)) + 64);
  stream.next_in = const_cast<unsigned char*>(data);
  stream.avail_in = static_cast<uInt>(size);
  stream.next_out = packed.data();
  stream.avail_out = static_cast<uInt>(packed.size());
  deflate(&stream, Z_FINISH);
  const std::size_t total = stream.total_out;
  deflateEnd(&stream);
  return total;
}

/// Compresses the file `from` into the gzip file `to`, as one gzip member (any gzip reader,
/// niftilib's included, reads it). The data is cut into 4 MiB pieces deflated side by side,
/// each ended by a sync flush so that their streams join into one, as pigz does; the CRC-32s
/// are combined. Each piece is deflated at zlib's default level (niftilib's own), unless a
/// sample of it (8 slices of 16 KiB) shows it to be noise to deflate (float voxels of a noisy
/// volume: run-length coding packs the sample within 2 % of level 1), which then takes
/// Z_RLE, several times faster for the same size. niftilib's own .nii.gz writing (one thread,
/// level 6 throughout) took about 2 s for the thesis-size fused phantom.
void GzipFile(const fs::path& from, const fs::path& to)
{
  constexpr std::size_t kPiece = std::size_t(4) << 20;
  constexpr std::size_t kSample = std::size_t(128) << 10;
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::ifstream in(from, std::ios::binary);
  std::ofstream outFile(to, std::ios::binary | std::ios::trunc);
  if (!in || !outFile)
  {
    Refuse("cannot compress into '", to.string(), "'");
  }
  const unsigned char header[10] = { 0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3 }; // deflate, Unix
  outFile.write(reinterpret_cast<const char*>(header), sizeof(header));
  std::vector<std::vector<unsigned char>> input(threads), output(threads);
  std::vector<std::string> failures(threads);
  std::vector<uLong> crcs(threads);
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t total = 0;
  bool last = false;
  while (!last)
  {
    // One round: up to `threads` pieces; the last piece of the file is finished (Z_FINISH).
    unsigned pieces = 0;
    for (; pieces < threads && !last; ++pieces)
    {
      input[pieces].resize(kPiece);
      in.read(reinterpret_cast<char*>(input[pieces].data()), static_cast<std::streamsize>(kPiece));
      input[pieces].resize(static_cast<std::size_t>(in.gcount()));
      last = in.peek() == std::ifstream::traits_type::eof();
    }
    auto deflatePiece = [&](unsigned i)
    {
      const bool finish = last && i + 1 == pieces;
      int level = Z_DEFAULT_COMPRESSION;
      int strategy = Z_DEFAULT_STRATEGY;
      const std::size_t size = input[i].size();
      if (size >= kSample)
      {
        // 8 slices of 16 KiB spread over the piece (its start alone may be background).
        std::vector<unsigned char> sample;
        sample.reserve(kSample);
        for (std::size_t slice = 0; slice < 8; ++slice)
        {
          const std::size_t start = std::min(slice * size / 8, size - kSample / 8);
          sample.insert(sample.end(), input[i].begin() + static_cast<std::ptrdiff_t>(start),
            input[i].begin() + static_cast<std::ptrdiff_t>(start + kSample / 8));
        }
        const std::size_t runs = DeflatedSize(sample.data(), sample.size(), 1, Z_RLE);
        const std::size_t fast = DeflatedSize(sample.data(), sample.size(), 1, Z_DEFAULT_STRATEGY);
        if (runs <= fast + fast / 50)
        {
          level = 1;
          strategy = Z_RLE;
        }
      }
      z_stream stream{};
      if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, strategy) != Z_OK)
      {
        failures[i] = "zlib cannot start";
        return;
      }
      std::vector<unsigned char>& packed = output[i];
      packed.resize(deflateBound(&stream, static_cast<uLong>(input[i].size())) + 64);
      stream.next_in = input[i].data();
      stream.avail_in = static_cast<uInt>(input[i].size());
      stream.next_out = packed.data();
      stream.avail_out = static_cast<uInt>(packed.size());
      const int code = deflate(&stream, finish ? Z_FINISH : Z_SYNC_FLUSH);
      if (code != (finish ? Z_STREAM_END : Z_OK) || stream.avail_in != 0)
      {
        failures[i] = "zlib failed (" + std::to_string(code) + ")";
      }
      packed.resize(packed.size() - stream.avail_out);
      deflateEnd(&stream);
      crcs[i] = crc32(0L, input[i].data(), static_cast<uInt>(input[i].size()));
    };
    std::vector<std::thread> workers;
    for (unsigned i = 1; i < pieces; ++i)
    {
      workers.emplace_back(deflatePiece, i);
    }
    deflatePiece(0);
    for (std::thread& worker : workers)
    {
      worker.join();
    }
    for (unsigned i = 0; i < pieces; ++i)
    {
      if (!failures[i].empty())
      {
        Refuse("compressing it failed: ", failures[i]);
      }
      outFile.write(reinterpret_cast<const char*>(output[i].data()),
        static_cast<std::streamsize>(output[i].size()));
      crc = crc32_combine(crc, crcs[i], static_cast<z_off_t>(input[i].size()));
      total += input[i].size();
    }
  }
  const std::uint32_t size = static_cast<std::uint32_t>(total & 0xffffffffu);
  const std::uint32_t check = static_cast<std::uint32_t>(crc);
  const unsigned char trailer[8] = { static_cast<unsigned char>(check),
    static_cast<unsigned char>(check >> 8), static_cast<unsigned char>(check >> 16),
    static_cast<unsigned char>(check >> 24), static_cast<unsigned char>(size),
    static_cast<unsigned char>(size >> 8), static_cast<unsigned char>(size >> 16),
    static_cast<unsigned char>(size >> 24) };
  outFile.write(reinterpret_cast<const char*>(trailer), sizeof(trailer));
  outFile.close();
  if (!outFile || in.bad())
  {
    Refuse("compressing it into '", to.string(), "' failed (is the disk full?)");
  }
}

/// niftilib ignores failed writes: check that the file ITK wrote is complete. A .nii holds
/// vox_offset + bytes; a .nii.gz's gzip trailer (ISIZE) records that size modulo 2^32.
void CheckNiftiFile(const fs::path& path, bool compressed, std::uint64_t bytes)
{
  unsigned char header[348];
  int got = 0;
  if (compressed)
  {
    gzFile file = gzopen(path.c_str(), "rb");
    if (!file)
    {
      Refuse("ITK's NIfTI writer left no readable file");
    }
    got = gzread(file, header, sizeof(header));
    gzclose(file);
  }
  else
  {
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(header), sizeof(header));
    got = static_cast<int>(in.gcount());
  }
  if (got != static_cast<int>(sizeof(header)))
  {
    Refuse("ITK's NIfTI writer left an incomplete header (", got, " of 348 bytes)");
  }
  float voxOffset = 0.0f;
  std::memcpy(&voxOffset, header + 108, 4); // written in this machine's byte order
  const std::uint64_t expected = static_cast<std::uint64_t>(voxOffset) + bytes;
  std::error_code error;
  const std::uint64_t size = fs::file_size(path, error);
  if (error)
  {
    Refuse("ITK's NIfTI writer left no file (", error.message(), ")");
  }
  if (!compressed)
  {
    if (size != expected)
    {
      Refuse("ITK's NIfTI writer wrote ", size, " bytes where ", expected,
        " were expected (is the disk full?)");
    }
    return;
  }
  std::ifstream in(path, std::ios::binary);
  unsigned char trailer[4] = { 0, 0, 0, 0 };
  if (size >= 18)
  {
    in.seekg(static_cast<std::streamoff>(size - 4));
    in.read(reinterpret_cast<char*>(trailer), 4);
  }
  const std::uint32_t isize = std::uint32_t(trailer[0]) | (std::uint32_t(trailer[1]) << 8) |
    (std::uint32_t(trailer[2]) << 16) | (std::uint32_t(trailer[3]) << 24);
  if (size < 18 || !in || isize != static_cast<std::uint32_t>(expected & 0xffffffffu))
  {
    Refuse("ITK's NIfTI writer left an incomplete gzip stream (is the disk full?)");
  }
}

struct Request
{
  std::string FileName;
  std::string ArrayName;
  bool Compress = true;
};

void WriteImage(vtkImageData* image, const Request& request)
{
  // --- The file name and format.
  const fs::path target(request.FileName);
  const std::string name = target.filename().string();
  const Extension* extension = ExtensionOf(name);
  if (!extension)
  {
    Refuse("its extension is none of .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd");
  }
  const std::string stem = name.substr(0, name.size() - std::strlen(extension->text));

  // --- The image and its array.
  if (!image)
  {
    Refuse("the input is not an image (vtkImageData)");
  }
  int extent[6];
  image->GetExtent(extent);
  std::array<std::uint64_t, 3> dims{};
  for (int axis = 0; axis < 3; ++axis)
  {
    const long long size =
      static_cast<long long>(extent[2 * axis + 1]) - static_cast<long long>(extent[2 * axis]) + 1;
    if (size < 1)
    {
      Refuse("the input image is empty (extent ", extent[0], " ", extent[1], " ", extent[2], " ",
        extent[3], " ", extent[4], " ", extent[5], ")");
    }
    dims[axis] = static_cast<std::uint64_t>(size);
  }
  const int flat = (dims[0] == 1) + (dims[1] == 1) + (dims[2] == 1);
  if (flat > 0)
  {
    Refuse("the input is ", 3 - flat, "-D (", dims[0], " x ", dims[1], " x ", dims[2],
      " voxels); this writer writes 3-D volumes only");
  }
  vtkPointData* pointData = image->GetPointData();
  vtkDataArray* array = nullptr;
  std::string arrayName = request.ArrayName;
  if (arrayName.empty())
  {
    array = pointData->GetScalars();
    if (!array)
    {
      Refuse("ArrayName is empty and the input has no active point scalars (its point arrays: ",
        PointArrayNames(pointData), ")");
    }
    arrayName = array->GetName() ? array->GetName() : "";
  }
  else
  {
    array = pointData->GetArray(arrayName.c_str());
    if (!array)
    {
      if (pointData->GetAbstractArray(arrayName.c_str()))
      {
        Refuse("the point array '", arrayName, "' is not numeric");
      }
      Refuse("the input has no point array named '", arrayName, "' (its point arrays: ",
        PointArrayNames(pointData), ")");
    }
  }
  if (array->GetNumberOfComponents() != 1)
  {
    Refuse("the point array '", arrayName, "' has ", array->GetNumberOfComponents(),
      " components per voxel; NIfTI, NRRD and MetaImage volumes are written with one (choose "
      "a one-component array, or extract a component first)");
  }
  const std::uint64_t voxels = dims[0] * dims[1] * dims[2];
  if (static_cast<std::uint64_t>(array->GetNumberOfTuples()) != voxels)
  {
    Refuse("the point array '", arrayName, "' has ", array->GetNumberOfTuples(),
      " values for ", voxels, " voxels");
  }
  const itk::IOComponentEnum componentType = ItkTypeFor(array->GetDataType());
  if (componentType == itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE)
  {
    Refuse("the point array '", arrayName, "' has the type ", array->GetDataTypeAsString(),
      ", which these formats do not store");
  }

  // --- Geometry, in ITK's terms: the physical point of the first voxel, positive spacing,
  // the direction's columns (a negative spacing flips its column).
  double origin[3];
  image->TransformIndexToPhysicalPoint(extent[0], extent[2], extent[4], origin);
  double spacing[3];
  image->GetSpacing(spacing);
  double direction[3][3];
  vtkMatrix3x3* matrix = image->GetDirectionMatrix();
  for (int row = 0; row < 3; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      direction[row][column] = matrix->GetElement(row, column);
    }
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!std::isfinite(spacing[axis]) || spacing[axis] == 0.0)
    {
      Refuse("its spacing ", spacing[0], " ", spacing[1], " ", spacing[2],
        " is not finite and non-zero");
    }
    if (spacing[axis] < 0.0)
    {
      spacing[axis] = -spacing[axis];
      for (int row = 0; row < 3; ++row)
      {
        direction[row][axis] = -direction[row][axis];
      }
    }
    if (!std::isfinite(origin[axis]))
    {
      Refuse("its origin is not finite");
    }
  }
  double worst = 0.0; // largest |D^T D - I| entry
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      double dot = 0.0;
      for (int row = 0; row < 3; ++row)
      {
        dot += direction[row][i] * direction[row][j];
      }
      const double deviation = std::abs(dot - (i == j ? 1.0 : 0.0));
      worst = std::isfinite(deviation) ? std::max(worst, deviation) : 1e300;
    }
  }
  if (worst > 1e-3) // vtkMedicalImageReader's tolerance
  {
    Refuse("its direction matrix is not orthonormal (|D^T D - I| reaches ", worst,
      "); these formats store a rotation or reflection");
  }

  // --- The folder: it must exist; everything is written in a temporary folder in it.
  fs::path folder = target.parent_path();
  if (folder.empty())
  {
    folder = ".";
  }
  std::error_code error;
  const fs::file_status folderStatus = fs::status(folder, error);
  if (!fs::exists(folderStatus))
  {
    Refuse("its folder '", folder.string(), "' does not exist");
  }
  if (!fs::is_directory(folderStatus))
  {
    Refuse("'", folder.string(), "' is not a folder");
  }
  if (fs::is_directory(fs::status(target, error)))
  {
    Refuse("it is a folder");
  }

  // A contiguous copy only when the array does not store its values as one block.
  vtkSmartPointer<vtkDataArray> block = array;
  if (!array->HasStandardMemoryLayout())
  {
    block.TakeReference(vtkDataArray::CreateDataArray(array->GetDataType()));
    block->DeepCopy(array);
  }

  TemporaryFolder temporary;
  temporary.Path = MakeTemporaryFolder(folder, name);
  // ITK picks the format from the extension, in lower case; the stem is kept, since a
  // detached data file is named after it. A .nii.gz is written as .nii by ITK, then
  // compressed here (GzipFile).
  const bool gzipNifti = std::string(extension->text) == ".nii.gz";
  const fs::path written = temporary.Path / (stem + extension->text);
  const fs::path itkFile = gzipNifti ? temporary.Path / (stem + ".nii") : written;

  itk::ImageIOBase::Pointer io;
  switch (extension->format)
  {
    case Format::NIfTI:
      io = itk::NiftiImageIO::New();
      break;
    case Format::NRRD:
      io = itk::NrrdImageIO::New();
      break;
    default:
      io = itk::MetaImageIO::New();
      break;
  }
  io->SetNumberOfDimensions(3);
  itk::ImageIORegion region(3);
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    io->SetDimensions(axis, static_cast<itk::SizeValueType>(dims[axis]));
    io->SetSpacing(axis, spacing[axis]);
    io->SetOrigin(axis, origin[axis]);
    io->SetDirection(axis,
      std::vector<double>{ direction[0][axis], direction[1][axis], direction[2][axis] });
    region.SetIndex(axis, 0);
    region.SetSize(axis, static_cast<itk::SizeValueType>(dims[axis]));
  }
  io->SetPixelType(itk::IOPixelEnum::SCALAR);
  io->SetComponentType(componentType);
  io->SetNumberOfComponents(1);
  io->SetUseCompression(extension->format != Format::NIfTI && request.Compress);
  io->SetFileName(itkFile.string());
  io->SetIORegion(region);
  const std::uint64_t bytes = voxels * static_cast<std::uint64_t>(io->GetComponentSize());
  if (bytes != voxels * static_cast<std::uint64_t>(block->GetDataTypeSize()))
  {
    Refuse("ITK's ", io->GetComponentSize(), "-byte type does not match the array's ",
      block->GetDataTypeSize(), "-byte values");
  }
  try
  {
    io->Write(block->GetVoidPointer(0));
  }
  catch (const itk::ExceptionObject& failure)
  {
    std::string reason = failure.GetDescription();
    while (!reason.empty() && std::isspace(static_cast<unsigned char>(reason.back())))
    {
      reason.pop_back();
    }
    Refuse("ITK failed to write it: ", reason);
  }
  catch (const std::exception& failure)
  {
    Refuse("ITK failed to write it: ", failure.what());
  }
  if (!fs::is_regular_file(itkFile, error) || fs::file_size(itkFile, error) == 0)
  {
    Refuse("ITK's writer left no file");
  }
  if (extension->format == Format::NIfTI)
  {
    CheckNiftiFile(itkFile, false, bytes);
  }
  if (gzipNifti)
  {
    GzipFile(itkFile, written);
    fs::remove(itkFile, error);
    CheckNiftiFile(written, true, bytes);
  }

  // --- Into place: detached voxel files first, the header last (its final name may differ
  // from ITK's in the extension's case).
  std::vector<fs::path> moved;
  auto undo = [&]()
  {
    for (const fs::path& path : moved)
    {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  };
  for (const fs::directory_entry& entry : fs::directory_iterator(temporary.Path, error))
  {
    if (entry.path().filename() == written.filename())
    {
      continue;
    }
    const fs::path destination = folder / entry.path().filename();
    fs::rename(entry.path(), destination, error);
    if (error)
    {
      undo();
      Refuse("its data file '", destination.string(), "' cannot be put in place (",
        error.message(), ")");
    }
    moved.push_back(destination);
  }
  if (error)
  {
    undo();
    Refuse("the temporary folder cannot be listed (", error.message(), ")");
  }
  fs::rename(written, target, error);
  if (error)
  {
    undo();
    Refuse("it cannot be put in place (", error.message(), ")");
  }
}
} // namespace

//-----------------------------------------------------------------------------------------
vtkStandardNewMacro(vtkMedicalImageWriter);

vtkMedicalImageWriter::vtkMedicalImageWriter() = default;

vtkMedicalImageWriter::~vtkMedicalImageWriter()
{
  this->SetFileName(nullptr);
  this->SetArrayName(nullptr);
}

int vtkMedicalImageWriter::CanWriteFile(const char* path)
{
  return path && ExtensionOf(fs::path(path).filename().string()) ? 1 : 0;
}

int vtkMedicalImageWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

void vtkMedicalImageWriter::WriteData()
{
  const std::string fileName = this->FileName ? this->FileName : "";
  if (fileName.empty())
  {
    vtkErrorMacro(<< "No FileName is set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  Request request;
  request.FileName = fileName;
  request.ArrayName = this->ArrayName ? this->ArrayName : "";
  request.Compress = this->UseCompression != 0;
  try
  {
    WriteImage(vtkImageData::SafeDownCast(this->GetInput()), request);
  }
  catch (const std::exception& failure) // WriteError, and std::filesystem's or ITK's own
  {
    std::string reason = failure.what();
    if (!reason.empty() && std::string(".!?").find(reason.back()) == std::string::npos)
    {
      reason += '.';
    }
    vtkErrorMacro(<< "Cannot write '" << fileName << "': " << reason);
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
}

void vtkMedicalImageWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ArrayName: " << (this->ArrayName ? this->ArrayName : "(active scalars)")
     << "\n";
  os << indent << "UseCompression: " << this->UseCompression << "\n";
}
