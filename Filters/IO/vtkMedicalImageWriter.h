// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMedicalImageWriter
 * @brief   writes one point array of a volume as NIfTI, NRRD or MetaImage through ITK
 *
 * FileName ends in .nii, .nii.gz, .nrrd, .nhdr, .mha or .mhd (any case); the extension
 * picks the format: NIfTI-1 (.nii.gz gzip-compressed on every core, at zlib's default
 * level or, for pieces of noise, run-length coded), NRRD (.nhdr with its voxels in a
 * detached .raw or .raw.gz beside it), MetaImage (.mhd with a detached .raw or .zraw).
 *
 * One point array is written: ArrayName, or the active scalars when ArrayName is empty. It
 * must have one component; its VTK type is kept (float, double and the integer types).
 *
 * Geometry: the input's spacing, origin and direction matrix are in ITK's physical space,
 * LPS millimetres, as vtkMedicalImageReader gives them. The writer hands them to ITK
 * unchanged (an extent that does not start at 0 moves the origin to the first voxel, a
 * negative spacing flips its direction column), so each file holds them in its own
 * convention: NIfTI's qform and sform in RAS (ITK turns LPS to RAS), NRRD's space
 * directions and MetaImage's TransformMatrix in LPS. vtkMedicalImageReader reads the file
 * back to the same voxels at the same physical points (NIfTI stores its geometry as float32,
 * so positions agree to about 1e-5 mm).
 *
 * Refused with a vtkErrorMacro, before anything is written: no input or an empty image; a
 * 2-D (or 1-D) image; no such point array, or no active scalars when ArrayName is empty;
 * several components; an unsupported type; an extension of none of the six formats; a
 * direction matrix that is not orthonormal; an unwritable or missing folder. ITK writes into
 * a temporary folder beside the target, then the files are renamed into place (detached
 * voxels first, the header last), so a failure leaves no partial file and an earlier file of
 * that name untouched.
 *
 * Serial: it writes the whole extent from one process. Its WriterProxy does not declare
 * supports_parallel, so ParaView does not offer it on a server of several MPI ranks.
 */
#ifndef vtkMedicalImageWriter_h
#define vtkMedicalImageWriter_h

#include "InfoFusionIOModule.h"
#include "vtkWriter.h"

class vtkImageData;

class INFOFUSIONIO_EXPORT vtkMedicalImageWriter : public vtkWriter
{
public:
  static vtkMedicalImageWriter* New();
  vtkTypeMacro(vtkMedicalImageWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The file to write (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd).
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// The point array to write; empty (the default) writes the active scalars.
  vtkSetStringMacro(ArrayName);
  vtkGetStringMacro(ArrayName);
  ///@}

  ///@{
  /// Compress the voxels of .nrrd, .nhdr (gzip), .mha and .mhd (zlib) files; default on.
  /// NIfTI follows its name: .nii.gz is always compressed, .nii never.
  vtkSetMacro(UseCompression, vtkTypeBool);
  vtkGetMacro(UseCompression, vtkTypeBool);
  vtkBooleanMacro(UseCompression, vtkTypeBool);
  ///@}

  /// 1 when `path` ends in one of the six extensions this writer writes.
  static int CanWriteFile(const char* path);

protected:
  vtkMedicalImageWriter();
  ~vtkMedicalImageWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  char* ArrayName = nullptr;
  vtkTypeBool UseCompression = 1;

private:
  vtkMedicalImageWriter(const vtkMedicalImageWriter&) = delete;
  void operator=(const vtkMedicalImageWriter&) = delete;
};

#endif
