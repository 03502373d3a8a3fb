// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMedicalImageWriter.h"

#include "MedicalImageFormats.h"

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
  infofusion::header::ThrowComposed<WriteError>(parts...);
}

using infofusion::formats::Extension;
using infofusion::formats::ExtensionOf;
using infofusion::formats::Format;
using infofusion::formats::ItkTypeFor;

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

constexpr std::size_t kGzipPiece = std::size_t(4) << 20;
constexpr std::size_t kGzipSample = std::size_t(128) << 10;

/// A piece's deflate settings: zlib's default level, or level 1 with Z_RLE when 8 slices of
/// 16 KiB spread over the piece (its start alone may be background) show it to be noise,
/// which run-length coding packs within 2 % of level 1.
void ChooseDeflate(const std::vector<unsigned char>& piece, int& level, int& strategy)
{
  level = Z_DEFAULT_COMPRESSION;
  strategy = Z_DEFAULT_STRATEGY;
  const std::size_t size = piece.size();
  if (size < kGzipSample)
  {
    return;
  }
  std::vector<unsigned char> sample;
  sample.reserve(kGzipSample);
  for (std::size_t slice = 0; slice < 8; ++slice)
  {
    const std::size_t start = std::min(slice * size / 8, size - kGzipSample / 8);
    sample.insert(sample.end(),
      piece.begin() + static_cast<std::ptrdiff_t>(start),
      piece.begin() + static_cast<std::ptrdiff_t>(start + kGzipSample / 8));
  }
  const std::size_t runs = DeflatedSize(sample.data(), sample.size(), 1, Z_RLE);
  const std::size_t fast = DeflatedSize(sample.data(), sample.size(), 1, Z_DEFAULT_STRATEGY);
  if (runs <= fast + fast / 50)
  {
    level = 1;
    strategy = Z_RLE;
  }
}

/// Raw-deflates one piece into `packed`, ended by a sync flush so that the pieces' streams
/// join into one (Z_FINISH for the file's last piece). Returns the failure, or "".
std::string DeflatePiece(const std::vector<unsigned char>& input,
  bool finish,
  std::vector<unsigned char>& packed)
{
  int level = Z_DEFAULT_COMPRESSION;
  int strategy = Z_DEFAULT_STRATEGY;
  ChooseDeflate(input, level, strategy);
  z_stream stream{};
  if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, strategy) != Z_OK)
  {
    return "zlib cannot start";
  }
  std::string failure;
  packed.resize(deflateBound(&stream, static_cast<uLong>(input.size())) + 64);
  stream.next_in = const_cast<unsigned char*>(input.data());
  stream.avail_in = static_cast<uInt>(input.size());
  stream.next_out = packed.data();
  stream.avail_out = static_cast<uInt>(packed.size());
  const int code = deflate(&stream, finish ? Z_FINISH : Z_SYNC_FLUSH);
  if (code != (finish ? Z_STREAM_END : Z_OK) || stream.avail_in != 0)
  {
    failure = "zlib failed (" + std::to_string(code) + ")";
  }
  packed.resize(packed.size() - stream.avail_out);
  deflateEnd(&stream);
  return failure;
}

/// Reads the next round of at most input.size() pieces; `last` once the file has no more.
/// Returns the pieces read.
unsigned ReadPieces(std::ifstream& in, std::vector<std::vector<unsigned char>>& input, bool& last)
{
  unsigned pieces = 0;
  for (; pieces < input.size() && !last; ++pieces)
  {
    input[pieces].resize(kGzipPiece);
    in.read(
      reinterpret_cast<char*>(input[pieces].data()), static_cast<std::streamsize>(kGzipPiece));
    input[pieces].resize(static_cast<std::size_t>(in.gcount()));
    last = in.peek() == std::ifstream::traits_type::eof();
  }
  return pieces;
}

/// The gzip trailer: the CRC-32 and the size modulo 2^32, little-endian.
void WriteGzipTrailer(std::ofstream& out, uLong crc, std::uint64_t total)
{
  const std::uint32_t size = static_cast<std::uint32_t>(total & 0xffffffffu);
  const std::uint32_t check = static_cast<std::uint32_t>(crc);
  const unsigned char trailer[8] = { static_cast<unsigned char>(check),
    static_cast<unsigned char>(check >> 8),
    static_cast<unsigned char>(check >> 16),
    static_cast<unsigned char>(check >> 24),
    static_cast<unsigned char>(size),
    static_cast<unsigned char>(size >> 8),
    static_cast<unsigned char>(size >> 16),
    static_cast<unsigned char>(size >> 24) };
  out.write(reinterpret_cast<const char*>(trailer), sizeof(trailer));
}

/// Compresses the file `from` into the gzip file `to`, as one gzip member (any gzip reader,
/// niftilib's included, reads it). The data is cut into 4 MiB pieces deflated side by side,
/// each ended by a sync flush so that their streams join into one, as pigz does; the CRC-32s
/// are combined. Each piece is deflated at zlib's default level (niftilib's own), unless a
/// sample of it shows it to be noise to deflate (float voxels of a noisy volume), which then
/// takes Z_RLE, several times faster for the same size (ChooseDeflate). niftilib's own
/// .nii.gz writing (one thread, level 6 throughout) took about 2 s for the thesis-size fused
/// phantom.
void GzipFile(const fs::path& from, const fs::path& to)
{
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
    const unsigned pieces = ReadPieces(in, input, last);
    auto deflatePiece = [&](unsigned i)
    {
      failures[i] = DeflatePiece(input[i], last && i + 1 == pieces, output[i]);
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
  WriteGzipTrailer(outFile, crc, total);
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

/// The target's file name and format.
struct Target
{
  fs::path Path;
  std::string Name;
  std::string Stem;
  const Extension* Ext = nullptr;
};

Target TargetOf(const std::string& fileName)
{
  Target target;
  target.Path = fs::path(fileName);
  target.Name = target.Path.filename().string();
  target.Ext = ExtensionOf(target.Name);
  if (!target.Ext)
  {
    Refuse("its extension is none of .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd");
  }
  target.Stem = target.Name.substr(0, target.Name.size() - std::strlen(target.Ext->text));
  return target;
}

/// The image's voxels along each axis (its extent into `extent`); refused unless 3-D.
std::array<std::uint64_t, 3> VolumeDimensions(vtkImageData* image, int extent[6])
{
  if (!image)
  {
    Refuse("the input is not an image (vtkImageData)");
  }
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
  return dims;
}

/// The point array to write: the one named, or the active scalars when none is; its name
/// into `arrayName`.
vtkDataArray* ChooseArray(vtkPointData* pointData,
  const std::string& requested,
  std::string& arrayName)
{
  arrayName = requested;
  if (arrayName.empty())
  {
    vtkDataArray* scalars = pointData->GetScalars();
    if (!scalars)
    {
      Refuse("ArrayName is empty and the input has no active point scalars (its point arrays: ",
        PointArrayNames(pointData), ")");
    }
    arrayName = scalars->GetName() ? scalars->GetName() : "";
    return scalars;
  }
  vtkDataArray* array = pointData->GetArray(arrayName.c_str());
  if (!array)
  {
    if (pointData->GetAbstractArray(arrayName.c_str()))
    {
      Refuse("the point array '", arrayName, "' is not numeric");
    }
    Refuse("the input has no point array named '",
      arrayName,
      "' (its point arrays: ",
      PointArrayNames(pointData),
      ")");
  }
  return array;
}

/// ITK's component type of the array, refused unless one value per voxel of a type the
/// formats store.
itk::IOComponentEnum CheckedComponentType(vtkDataArray* array,
  const std::string& arrayName,
  std::uint64_t voxels)
{
  if (array->GetNumberOfComponents() != 1)
  {
    Refuse("the point array '", arrayName, "' has ", array->GetNumberOfComponents(),
      " components per voxel; NIfTI, NRRD and MetaImage volumes are written with one (choose "
      "a one-component array, or extract a component first)");
  }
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
  return componentType;
}

/// Geometry in ITK's terms: the physical point of the first voxel, positive spacing, the
/// direction's columns (a negative spacing flips its column).
struct ItkGeometry
{
  double Origin[3];
  double Spacing[3];
  double Direction[3][3];
};

/// The largest |D^T D - I| entry of a direction (1e300 when not finite).
double OrthonormalDeviation(const double direction[3][3])
{
  double worst = 0.0;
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
  return worst;
}

ItkGeometry GeometryOf(vtkImageData* image, const int extent[6])
{
  ItkGeometry g;
  image->TransformIndexToPhysicalPoint(extent[0], extent[2], extent[4], g.Origin);
  image->GetSpacing(g.Spacing);
  vtkMatrix3x3* matrix = image->GetDirectionMatrix();
  for (int row = 0; row < 3; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      g.Direction[row][column] = matrix->GetElement(row, column);
    }
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!std::isfinite(g.Spacing[axis]) || g.Spacing[axis] == 0.0)
    {
      Refuse("its spacing ",
        g.Spacing[0],
        " ",
        g.Spacing[1],
        " ",
        g.Spacing[2],
        " is not finite and non-zero");
    }
    if (g.Spacing[axis] < 0.0)
    {
      g.Spacing[axis] = -g.Spacing[axis];
      for (int row = 0; row < 3; ++row)
      {
        g.Direction[row][axis] = -g.Direction[row][axis];
      }
    }
    if (!std::isfinite(g.Origin[axis]))
    {
      Refuse("its origin is not finite");
    }
  }
  const double worst = OrthonormalDeviation(g.Direction);
  if (worst > 1e-3) // vtkMedicalImageReader's tolerance
  {
    Refuse("its direction matrix is not orthonormal (|D^T D - I| reaches ", worst,
      "); these formats store a rotation or reflection");
  }
  return g;
}

/// The target's folder: it must exist, and the target must not be a folder.
fs::path CheckedFolder(const fs::path& target)
{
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
  return folder;
}

/// ITK's writer for the format, set up for the volume, writing `itkFile`.
itk::ImageIOBase::Pointer MakeImageIO(Format format,
  const std::array<std::uint64_t, 3>& dims,
  const ItkGeometry& g,
  itk::IOComponentEnum componentType,
  bool compress,
  const fs::path& itkFile)
{
  itk::ImageIOBase::Pointer io;
  switch (format)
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
    io->SetSpacing(axis, g.Spacing[axis]);
    io->SetOrigin(axis, g.Origin[axis]);
    io->SetDirection(axis,
      std::vector<double>{ g.Direction[0][axis], g.Direction[1][axis], g.Direction[2][axis] });
    region.SetIndex(axis, 0);
    region.SetSize(axis, static_cast<itk::SizeValueType>(dims[axis]));
  }
  io->SetPixelType(itk::IOPixelEnum::SCALAR);
  io->SetComponentType(componentType);
  io->SetNumberOfComponents(1);
  io->SetUseCompression(format != Format::NIfTI && compress);
  io->SetFileName(itkFile.string());
  io->SetIORegion(region);
  return io;
}

/// Writes the block through ITK; ITK's exceptions become refusals.
void WriteWithItk(itk::ImageIOBase* io, vtkDataArray* block)
{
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
}

/// Into place: detached voxel files first, the header `written` last (its final name may
/// differ from ITK's in the extension's case); what was moved is removed again on failure.
void MoveIntoPlace(const fs::path& temporary,
  const fs::path& written,
  const fs::path& folder,
  const fs::path& target)
{
  std::error_code error;
  std::vector<fs::path> moved;
  auto undo = [&]()
  {
    for (const fs::path& path : moved)
    {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  };
  for (const fs::directory_entry& entry : fs::directory_iterator(temporary, error))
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

void WriteImage(vtkImageData* image, const Request& request)
{
  const Target target = TargetOf(request.FileName);
  int extent[6];
  const std::array<std::uint64_t, 3> dims = VolumeDimensions(image, extent);
  std::string arrayName;
  vtkDataArray* array = ChooseArray(image->GetPointData(), request.ArrayName, arrayName);
  const std::uint64_t voxels = dims[0] * dims[1] * dims[2];
  const itk::IOComponentEnum componentType = CheckedComponentType(array, arrayName, voxels);
  const ItkGeometry geometry = GeometryOf(image, extent);
  const fs::path folder = CheckedFolder(target.Path);

  // A contiguous copy only when the array does not store its values as one block.
  vtkSmartPointer<vtkDataArray> block = array;
  if (!array->HasStandardMemoryLayout())
  {
    block.TakeReference(vtkDataArray::CreateDataArray(array->GetDataType()));
    block->DeepCopy(array);
  }

  // Everything is written in a temporary folder beside the target. ITK picks the format
  // from the extension, in lower case; the stem is kept, since a detached data file is
  // named after it. A .nii.gz is written as .nii by ITK, then compressed here (GzipFile).
  TemporaryFolder temporary;
  temporary.Path = MakeTemporaryFolder(folder, target.Name);
  const bool gzipNifti = std::string(target.Ext->text) == ".nii.gz";
  const fs::path written = temporary.Path / (target.Stem + target.Ext->text);
  const fs::path itkFile = gzipNifti ? temporary.Path / (target.Stem + ".nii") : written;
  const itk::ImageIOBase::Pointer io =
    MakeImageIO(target.Ext->format, dims, geometry, componentType, request.Compress, itkFile);
  const std::uint64_t bytes = voxels * static_cast<std::uint64_t>(io->GetComponentSize());
  if (bytes != voxels * static_cast<std::uint64_t>(block->GetDataTypeSize()))
  {
    Refuse("ITK's ",
      io->GetComponentSize(),
      "-byte type does not match the array's ",
      block->GetDataTypeSize(),
      "-byte values");
  }
  WriteWithItk(io, block);
  std::error_code error;
  if (!fs::is_regular_file(itkFile, error) || fs::file_size(itkFile, error) == 0)
  {
    Refuse("ITK's writer left no file");
  }
  if (target.Ext->format == Format::NIfTI)
  {
    CheckNiftiFile(itkFile, false, bytes);
  }
  if (gzipNifti)
  {
    GzipFile(itkFile, written);
    fs::remove(itkFile, error);
    CheckNiftiFile(written, true, bytes);
  }
  MoveIntoPlace(temporary.Path, written, folder, target.Path);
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
