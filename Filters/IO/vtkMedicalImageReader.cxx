// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMedicalImageReader.h"

#include "MedicalImageFormats.h"
#include "MedicalImageHeader.h"
#include "vtkFusionOutput.h"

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
constexpr double kPi = 3.14159265358979323846;
// The header checks (VTK- and ITK-free, so that Testing/Fuzz can fuzz them on raw bytes).
using namespace infofusion::header;
using infofusion::formats::ExtensionOf;
using infofusion::formats::Format;
using infofusion::formats::VtkTypeFor;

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

Format FormatFromExtension(const fs::path& path)
{
  const auto* extension = ExtensionOf(path.filename().string());
  return extension ? extension->format : Format::Unknown;
}

/// "stroke_T1.nii.gz" -> "stroke_T1".
std::string StemWithoutExtension(const fs::path& path)
{
  const std::string name = path.filename().string();
  const auto* extension = ExtensionOf(name);
  return extension ? name.substr(0, name.size() - std::strlen(extension->text)) : name;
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


void VerifyRawSize(const DataCheck& check, const fs::path& headerFile)
{
  CheckRawSize(check, FileSize(check.file), Describe(check, headerFile));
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


/// What it takes to read a float NIfTI's voxels without niftilib, which replaces every NaN
/// and infinite float32 or float64 voxel with 0 (nifti_read_buffer). The scaling is ITK
/// 5.2's NiftiImageIO: niftilib keeps scl_slope and scl_inter only when finite (else 0);
/// a slope of 0 means 1; MustRescale() compares to 1 and 0 within double epsilon; each voxel
/// becomes T(double(raw) * slope + inter).
struct NiftiFloatPayload
{
  bool Active = false; // on-disk datatype FLOAT32 (16) or FLOAT64 (64)
  bool Swap = false;   // the file's byte order is not this machine's
  bool Rescale = false;
  double Slope = 1.0;
  double Inter = 0.0;
};

NiftiFloatPayload FloatPayloadOf(const unsigned char* header)
{
  NiftiFloatPayload payload;
  std::uint32_t sizeofHeader;
  std::memcpy(&sizeofHeader, header, 4);
  payload.Swap = sizeofHeader != 348; // ValidateNiftiHeader accepted 348 or its swap
  std::uint16_t datatype;
  std::memcpy(&datatype, header + 70, 2);
  datatype = payload.Swap ? Swap16(datatype) : datatype;
  payload.Active = datatype == 16 || datatype == 64;
  auto floatAt = [&](std::size_t offset)
  {
    std::uint32_t raw;
    std::memcpy(&raw, header + offset, 4);
    raw = payload.Swap ? Swap32(raw) : raw;
    float value;
    std::memcpy(&value, &raw, 4);
    return std::isfinite(value) ? value : 0.0f; // niftilib's FIXED_FLOAT
  };
  payload.Slope = static_cast<double>(floatAt(112));
  payload.Inter = static_cast<double>(floatAt(116));
  constexpr double epsilon = std::numeric_limits<double>::epsilon();
  if (std::abs(payload.Slope) < epsilon)
  {
    payload.Slope = 1.0;
  }
  payload.Rescale = std::abs(payload.Slope) > epsilon &&
    (std::abs(payload.Slope - 1.0) > epsilon || std::abs(payload.Inter) > epsilon);
  return payload;
}

template <typename T>
void SwapAndScale(T* values, std::size_t count, const NiftiFloatPayload& payload)
{
  static_assert(sizeof(T) == 4 || sizeof(T) == 8, "float or double");
  if (payload.Swap)
  {
    auto* bytes = reinterpret_cast<unsigned char*>(values);
    for (std::size_t i = 0; i < count; ++i)
    {
      std::reverse(bytes + i * sizeof(T), bytes + (i + 1) * sizeof(T));
    }
  }
  if (payload.Rescale)
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      double scaled = static_cast<double>(values[i]) * payload.Slope;
      scaled += payload.Inter;
      values[i] = static_cast<T>(scaled);
    }
  }
}

/// NIfTI-1: the 348-byte header, read as niftilib reads it (either byte order).
DataCheck ValidateNifti(const fs::path& path, NiftiFloatPayload& payload)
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
  DataCheck check = ValidateNiftiHeader(header, got, compressed, path);
  payload = FloatPayloadOf(header);
  return check;
}

DataCheck ValidateMetaImage(const fs::path& path)
{
  return ValidateMetaImageHeader(ReadPrefix(path, kMaxHeaderBytes), path);
}

DataCheck ValidateNrrd(const fs::path& path)
{
  return ValidateNrrdHeader(ReadPrefix(path, kMaxHeaderBytes), path);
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

/// The array name of a DICOM folder: its own name, "DICOM" where it has none.
std::string DicomArrayName(const fs::path& folder)
{
  std::error_code error;
  const fs::path canonicalFolder = fs::weakly_canonical(folder, error);
  const std::string name = (error ? folder : canonicalFolder).filename().string();
  return name.empty() || name == "." ? std::string("DICOM") : name;
}

/// The files of one DICOM series, in GDCM's order.
std::vector<std::string> SeriesFiles(itk::GDCMSeriesFileNames& names, const std::string& id)
{
  std::vector<std::string> files;
  ItkCall("listing a DICOM series", [&] { files = names.GetFileNames(id); });
  return files;
}

/// The first series that holds `chosenFile`.
std::vector<std::string> SeriesHolding(itk::GDCMSeriesFileNames& names,
  const std::vector<std::string>& seriesIds,
  const fs::path& chosenFile)
{
  std::error_code error;
  const fs::path wanted = fs::weakly_canonical(chosenFile, error);
  for (const std::string& id : seriesIds)
  {
    const std::vector<std::string> files = SeriesFiles(names, id);
    const bool holds = std::any_of(files.begin(),
      files.end(),
      [&](const std::string& file)
      {
        std::error_code ignored;
        return fs::weakly_canonical(fs::path(file), ignored) == wanted;
      });
    if (holds)
    {
      return files;
    }
  }
  Fail("it is a DICOM file, but GDCM found no series holding it in its folder");
}

/// The series with the most slices (the first of those), and its id.
std::vector<std::string> LargestSeries(itk::GDCMSeriesFileNames& names,
  const std::vector<std::string>& seriesIds,
  std::string& largestId)
{
  std::vector<std::string> largest;
  for (const std::string& id : seriesIds)
  {
    std::vector<std::string> files = SeriesFiles(names, id);
    if (files.size() > largest.size())
    {
      largest = std::move(files);
      largestId = id;
    }
  }
  return largest;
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
  NiftiFloatPayload NiftiFloat; // a float NIfTI's voxels are read here, not by niftilib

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
  /// The slice files of the series holding chosenFile, else of the largest series.
  std::vector<std::string> ChooseDicomSeries(const fs::path& folder, const fs::path& chosenFile);
  /// The slice spacing and stacking direction of a series from its first and last slices.
  void AdoptSliceStack(const itk::ImageIOBase& first, const itk::ImageIOBase& last);
  vtkSmartPointer<vtkDataArray> ReadVoxels(const std::function<void(double)>& progress,
    const std::function<bool()>& aborted);
  /// The voxels of `extent` (inside the whole extent, not empty), x fastest: the whole
  /// read for the whole extent; otherwise only the slices k0..k1 where the format allows
  /// it (a DICOM series, an uncompressed MetaImage), else the whole volume, cut to the box.
  vtkSmartPointer<vtkDataArray> ReadExtent(const int extent[6],
    const std::function<void(double)>& progress,
    const std::function<bool()>& aborted);
  void ReadDicomSlices(vtkDataArray* voxels,
    const std::function<void(double)>& progress,
    const std::function<bool()>& aborted,
    int firstSlice = 0,
    int lastSlice = -1);
  void CheckCompressedStream(const std::function<void(double)>& progress);
  /// The first volume of a float NIfTI, NaN and infinities kept (see NiftiFloatPayload).
  void ReadNiftiFloat(vtkDataArray* voxels, const std::function<void(double)>& progress);
  vtkSmartPointer<vtkDataArray> NewVoxelArray(std::uint64_t count);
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
      this->Check = ValidateNifti(this->Path, this->NiftiFloat);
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
  for (int i = 0; i < 3; ++i)
  {
    if (!std::isfinite(this->Origin[i]))
    {
      Fail("has a non-finite origin or orientation");
    }
  }
  CheckDirection(this->Direction); // finite, not singular, orthonormal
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
  this->ArrayName = DicomArrayName(folder);
  this->SliceFiles = this->ChooseDicomSeries(folder, chosenFile);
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
  this->AdoptSliceStack(*first, *last);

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

std::vector<std::string> vtkMedicalImageReader::Internals::ChooseDicomSeries(const fs::path& folder,
  const fs::path& chosenFile)
{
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
  if (!chosenFile.empty())
  {
    return SeriesHolding(*names, seriesIds, chosenFile);
  }
  std::string largestId;
  std::vector<std::string> chosen = LargestSeries(*names, seriesIds, largestId);
  if (seriesIds.size() > 1)
  {
    this->Warnings.push_back("the folder holds " + std::to_string(seriesIds.size()) +
      " DICOM series; reading " + largestId + ", which has the most slices (" +
      std::to_string(chosen.size()) + ")");
  }
  return chosen;
}

void vtkMedicalImageReader::Internals::AdoptSliceStack(const itk::ImageIOBase& first,
  const itk::ImageIOBase& last)
{
  // Slice spacing and stacking direction from the first and last positions (as ITK's
  // ImageSeriesReader does), so a tilted stack keeps its true geometry.
  const std::size_t sliceCount = this->SliceFiles.size();
  const std::array<double, 3> p0 = OriginOf(first);
  const std::array<double, 3> pn = OriginOf(last);
  const double step[3] = { pn[0] - p0[0], pn[1] - p0[1], pn[2] - p0[2] };
  const double distance = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
  if (!std::isfinite(distance) || distance < 1e-6)
  {
    this->Warnings.push_back("its slices share one position; the slice spacing is taken from "
                             "the header instead");
    return;
  }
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

void vtkMedicalImageReader::Internals::CheckCompressedStream(
  const std::function<void(double)>& progress)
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
}

void vtkMedicalImageReader::Internals::ReadNiftiFloat(vtkDataArray* voxels,
  const std::function<void(double)>& progress)
{
  if (this->ComponentBytes != 4 && this->ComponentBytes != 8)
  {
    Fail("has ", this->ComponentBytes, "-byte float voxels, where NIfTI stores 4 or 8");
  }
  // The first volume: niftilib's data starts at max(vox_offset, 348) (Check.offset).
  const std::uint64_t bytes = this->VolumeVoxels * this->ComponentBytes;
  auto* target = static_cast<char*>(voxels->GetVoidPointer(0));
  std::uint64_t got = 0;
  if (this->Check.kind == DataCheck::Kind::GzipStream)
  {
    gzFile file = gzopen(this->Path.c_str(), "rb");
    if (!file)
    {
      Fail("cannot be opened: ", std::strerror(errno));
    }
    gzbuffer(file, 1 << 18);
    if (gzseek(file, static_cast<z_off_t>(this->Check.offset), SEEK_SET) < 0)
    {
      const std::string reason = GzipReason(file, this->Path);
      gzclose(file);
      Fail("cannot reach its voxel data at byte ", this->Check.offset, " (zlib: ", reason, ")");
    }
    while (got < bytes)
    {
      const unsigned chunk = static_cast<unsigned>(std::min<std::uint64_t>(bytes - got, 1u << 30));
      const int n = gzread(file, target + got, chunk);
      if (n < 0)
      {
        const std::string reason = GzipReason(file, this->Path);
        gzclose(file);
        Fail("its gzip stream is corrupt in the voxel data (zlib: ", reason, ")");
      }
      if (n == 0)
      {
        break;
      }
      got += static_cast<std::uint64_t>(n);
      progress(0.3 + 0.6 * static_cast<double>(got) / static_cast<double>(bytes));
    }
    gzclose(file);
  }
  else
  {
    std::ifstream in(this->Path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(this->Check.offset));
    if (!in)
    {
      Fail("cannot reach its voxel data at byte ", this->Check.offset);
    }
    in.read(target, static_cast<std::streamsize>(bytes));
    got = static_cast<std::uint64_t>(in.gcount());
  }
  if (got < bytes)
  {
    Fail("holds ", got, " bytes of voxel data for its first volume, where the header describes ",
      bytes, ": it is truncated");
  }
  const std::size_t count = static_cast<std::size_t>(this->VolumeVoxels);
  if (this->ComponentBytes == 4)
  {
    SwapAndScale(reinterpret_cast<float*>(target), count, this->NiftiFloat);
  }
  else
  {
    SwapAndScale(reinterpret_cast<double*>(target), count, this->NiftiFloat);
  }
  progress(0.95);
}

vtkSmartPointer<vtkDataArray> vtkMedicalImageReader::Internals::NewVoxelArray(std::uint64_t count)
{
  vtkSmartPointer<vtkDataArray> voxels;
  try
  {
    voxels.TakeReference(vtkDataArray::CreateDataArray(this->VtkType));
    voxels->SetNumberOfTuples(static_cast<vtkIdType>(count));
  }
  catch (const std::bad_alloc&)
  {
    Fail("there is not enough memory for ", count, " voxels");
  }
  if (!voxels || voxels->GetNumberOfTuples() != static_cast<vtkIdType>(count))
  {
    Fail("there is not enough memory for ", count, " voxels");
  }
  return voxels;
}

vtkSmartPointer<vtkDataArray> vtkMedicalImageReader::Internals::ReadVoxels(
  const std::function<void(double)>& progress,
  const std::function<bool()>& aborted)
{
  this->CheckCompressedStream(progress);
  vtkSmartPointer<vtkDataArray> voxels = this->NewVoxelArray(this->VolumeVoxels);
  if (aborted())
  {
    return nullptr;
  }
  if (!this->IO)
  {
    this->ReadDicomSlices(voxels, progress, aborted);
    return voxels;
  }
  if (this->Kind == Format::NIfTI && this->NiftiFloat.Active)
  {
    this->ReadNiftiFloat(voxels, progress);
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
  const std::function<bool()>& aborted,
  int firstSlice,
  int lastSlice)
{
  const std::size_t sliceVoxels =
    static_cast<std::size_t>(this->Dimensions[0]) * static_cast<std::size_t>(this->Dimensions[1]);
  const std::size_t sliceBytes = sliceVoxels * static_cast<std::size_t>(this->ComponentBytes);
  auto* target = static_cast<unsigned char*>(voxels->GetVoidPointer(0));
  double worstOffset = 0.0;
  std::size_t worstSlice = 0;
  // Slices firstSlice..lastSlice (all by default) go to `voxels` from its start.
  const std::size_t begin = static_cast<std::size_t>(std::max(0, firstSlice));
  const std::size_t count = lastSlice < 0
    ? this->SliceFiles.size()
    : std::min(this->SliceFiles.size(), static_cast<std::size_t>(lastSlice) + 1);
  for (std::size_t k = begin; k < count; ++k)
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
    ItkCall("reading a slice", [&] { io->Read(target + (k - begin) * sliceBytes); });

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
    progress(0.3 +
      0.65 * static_cast<double>(k + 1 - begin) / static_cast<double>(count - begin));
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

namespace
{
/// Copies the box `extent` out of `source`, which holds the slab of full
/// nx x ny slices k0..k1 (its first slice is slice k0 = extent[4]).
template <typename T>
void CropSlab(const T* source, T* target, const int dims[2], const int extent[6])
{
  const std::size_t nx = static_cast<std::size_t>(dims[0]);
  const std::size_t ny = static_cast<std::size_t>(dims[1]);
  const std::size_t rowLength = static_cast<std::size_t>(extent[1] - extent[0] + 1);
  for (int k = extent[4]; k <= extent[5]; ++k)
  {
    for (int j = extent[2]; j <= extent[3]; ++j)
    {
      const T* row = source + (static_cast<std::size_t>(k - extent[4]) * ny + j) * nx + extent[0];
      target = std::copy(row, row + rowLength, target);
    }
  }
}
} // namespace

vtkSmartPointer<vtkDataArray> vtkMedicalImageReader::Internals::ReadExtent(const int extent[6],
  const std::function<void(double)>& progress,
  const std::function<bool()>& aborted)
{
  if (extent[0] == 0 && extent[1] == this->Dimensions[0] - 1 && extent[2] == 0 &&
    extent[3] == this->Dimensions[1] - 1 && extent[4] == 0 &&
    extent[5] == this->Dimensions[2] - 1)
  {
    return this->ReadVoxels(progress, aborted);
  }
  const std::uint64_t sliceVoxels =
    static_cast<std::uint64_t>(this->Dimensions[0]) * static_cast<std::uint64_t>(this->Dimensions[1]);
  const int slabSlices = extent[5] - extent[4] + 1;
  vtkSmartPointer<vtkDataArray> slab; // full slices extent[4]..extent[5]
  const unsigned rank = static_cast<unsigned>(this->ItkSizes.size());
  if (!this->IO)
  {
    // A DICOM series: only the slices of the box are read.
    slab = this->NewVoxelArray(sliceVoxels * static_cast<std::uint64_t>(slabSlices));
    if (aborted())
    {
      return nullptr;
    }
    this->ReadDicomSlices(slab, progress, aborted, extent[4], extent[5]);
  }
  else if (rank == 3 && this->IO->CanStreamRead())
  {
    // ITK streams the slab (an uncompressed MetaImage); the voxel data was checked to be
    // all there in RequestInformation (VerifyRawSize).
    this->CheckCompressedStream(progress);
    slab = this->NewVoxelArray(sliceVoxels * static_cast<std::uint64_t>(slabSlices));
    if (aborted())
    {
      return nullptr;
    }
    itk::ImageIORegion region(rank);
    for (unsigned axis = 0; axis < 2; ++axis)
    {
      region.SetIndex(axis, 0);
      region.SetSize(axis, this->ItkSizes[axis]);
    }
    region.SetIndex(2, extent[4]);
    region.SetSize(2, static_cast<itk::SizeValueType>(slabSlices));
    this->IO->SetIORegion(region);
    // (GetImageSizeInBytes is the whole image's, not the region's: ITK reads the region.)
    if (region.GetNumberOfPixels() != sliceVoxels * static_cast<std::uint64_t>(slabSlices))
    {
      Fail("ITK's region of ", region.GetNumberOfPixels(), " voxels is not the ",
        sliceVoxels * static_cast<std::uint64_t>(slabSlices), " asked");
    }
    ItkCall("reading the voxels", [&] { this->IO->Read(slab->GetVoidPointer(0)); });
    progress(0.95);
  }
  else
  {
    // NIfTI, NRRD, compressed MetaImage, 4-D: ITK 5.2 reads these whole.
    slab = this->ReadVoxels(progress, aborted);
    if (!slab)
    {
      return nullptr;
    }
    // The whole volume is the slab of every slice: keep slices k0..k1 only.
    if (slabSlices != this->Dimensions[2])
    {
      vtkSmartPointer<vtkDataArray> tail =
        this->NewVoxelArray(sliceVoxels * static_cast<std::uint64_t>(slabSlices));
      std::memcpy(tail->GetVoidPointer(0),
        static_cast<const unsigned char*>(slab->GetVoidPointer(0)) +
          static_cast<std::size_t>(sliceVoxels * extent[4] * this->ComponentBytes),
        static_cast<std::size_t>(sliceVoxels * slabSlices * this->ComponentBytes));
      slab = tail;
    }
  }
  if (!slab || aborted())
  {
    return nullptr;
  }
  if (extent[0] == 0 && extent[1] == this->Dimensions[0] - 1 && extent[2] == 0 &&
    extent[3] == this->Dimensions[1] - 1)
  {
    return slab;
  }
  const std::uint64_t boxVoxels = static_cast<std::uint64_t>(extent[1] - extent[0] + 1) *
    static_cast<std::uint64_t>(extent[3] - extent[2] + 1) * static_cast<std::uint64_t>(slabSlices);
  vtkSmartPointer<vtkDataArray> box = this->NewVoxelArray(boxVoxels);
  switch (box->GetDataType())
  {
    vtkTemplateMacro(CropSlab(static_cast<const VTK_TT*>(slab->GetVoidPointer(0)),
      static_cast<VTK_TT*>(box->GetVoidPointer(0)), this->Dimensions, extent));
    default:
      Fail("has an unsupported VTK type ", box->GetDataType());
  }
  return box;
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
  // RequestData makes any sub-extent asked (a piece of a distributed run, a crop).
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkMedicalImageReader::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  Internals& impl = *this->Impl;
  const std::string fileName = this->FileName ? this->FileName : "";
  output->Initialize();
  if (!impl.Valid)
  {
    return 1; // RequestInformation has reported why; the output stays empty
  }
  // The extent asked (the whole one when nobody asked): a piece of a distributed run
  // arrives as a sub-extent (CAN_PRODUCE_SUB_EXTENT), possibly empty.
  int extent[6] = { 0, impl.Dimensions[0] - 1, 0, impl.Dimensions[1] - 1, 0,
    impl.Dimensions[2] - 1 };
  if (outInfo && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent);
  }
  bool empty = false;
  for (int axis = 0; axis < 3; ++axis)
  {
    empty = empty || extent[2 * axis + 1] < extent[2 * axis];
    if (!empty &&
      (extent[2 * axis] < 0 || extent[2 * axis + 1] > impl.Dimensions[axis] - 1))
    {
      vtkErrorMacro(<< "Cannot read '" << fileName << "': the requested extent " << extent[0]
                    << " " << extent[1] << " " << extent[2] << " " << extent[3] << " "
                    << extent[4] << " " << extent[5] << " is outside the whole extent 0 "
                    << impl.Dimensions[0] - 1 << " 0 " << impl.Dimensions[1] - 1 << " 0 "
                    << impl.Dimensions[2] - 1 << ".");
      return 0;
    }
  }
  if (empty)
  {
    // A piece that owns no voxel: the grid and an empty array of the usual name and type.
    vtkSmartPointer<vtkDataArray> none;
    none.TakeReference(vtkDataArray::CreateDataArray(impl.VtkType));
    none->SetName(impl.ArrayName.c_str());
    output->SetExtent(0, -1, 0, -1, 0, -1);
    output->SetSpacing(impl.Spacing);
    output->SetOrigin(impl.Origin);
    output->SetDirectionMatrix(impl.Direction);
    output->GetPointData()->SetScalars(none);
    this->UpdateProgress(1.0);
    return 1;
  }
  this->UpdateProgress(0.0);
  vtkSmartPointer<vtkDataArray> voxels;
  try
  {
    voxels = impl.ReadExtent(extent,
      [this](double fraction) { this->UpdateProgress(fraction); },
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

  output->SetExtent(extent);
  output->SetSpacing(impl.Spacing);
  output->SetOrigin(impl.Origin);
  output->SetDirectionMatrix(impl.Direction);
  voxels->SetName(impl.ArrayName.c_str());
  output->GetPointData()->SetScalars(voxels);
  vtkFusionOutput::CacheRanges(voxels); // ranges for ParaView's data information, one pass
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
