// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMedicalImageReader
 * @brief   reads NIfTI, MetaImage, NRRD and DICOM series through ITK, keeping the geometry
 *
 * FileName is one of
 * - a NIfTI-1 file (.nii, .nii.gz), a MetaImage (.mha, .mhd) or a NRRD (.nrrd, .nhdr);
 * - a folder holding a DICOM series (the series with the most slices is read when the
 *   folder holds several);
 * - one file of a DICOM series (a file with the DICM preamble): the series it belongs to,
 *   from its folder, is read.
 *
 * The output keeps ITK's physical space, which is LPS for every format (NIfTI's RAS is
 * turned to LPS by ITK): spacing, origin and the direction matrix
 * (vtkImageData::SetDirectionMatrix) map index to the same millimetres ITK uses. One point
 * array, named after the file without its extension (the folder's name for DICOM), holds
 * the voxels in their native type; NIfTI data with scl_slope/scl_inter is scaled and
 * becomes float. NaN and infinite float voxels are kept in every format: a float NIfTI's
 * voxels are read by this class (niftilib would set them to 0), scaled exactly as ITK 5.2
 * scales them. Images with more than one component per voxel are refused. A 4-D image
 * gives its first volume, with a warning.
 *
 * Header fields are validated before ITK sees the file, and the voxel data is checked to be
 * all there (ITK 5.2 fills a truncated .nii, .nii.gz or .mhd with zeros without an error);
 * every failure is a vtkErrorMacro naming the file, and leaves the output empty.
 * RequestInformation reads the header once; RequestData reads the voxels.
 *
 * Sub-extents (CAN_PRODUCE_SUB_EXTENT): RequestData makes exactly the UPDATE_EXTENT asked
 * (a piece of a distributed run, a downstream crop; an empty one gives an empty image
 * with the usual array), equal voxel for voxel to the whole read. A DICOM series reads
 * only the slices of the extent and an uncompressed MetaImage streams them through ITK;
 * NIfTI, NRRD and compressed MetaImage are read whole (ITK 5.2 cannot stream them) and cut.
 */
#ifndef vtkMedicalImageReader_h
#define vtkMedicalImageReader_h

#include "InfoFusionIOModule.h"
#include "vtkImageAlgorithm.h"

#include <memory> // for std::unique_ptr

class INFOFUSIONIO_EXPORT vtkMedicalImageReader : public vtkImageAlgorithm
{
public:
  static vtkMedicalImageReader* New();
  vtkTypeMacro(vtkMedicalImageReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The file or DICOM folder to read.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /// 1 when the path is worth trying: an existing file with a supported extension, a file
  /// with the DICOM preamble, or a folder holding one. ParaView's reader factory asks this.
  /// It does not validate the contents; RequestInformation does, with a precise error.
  int CanReadFile(const char* path);

  /// The point array's name, known after UpdateInformation; empty before or on failure.
  const char* GetArrayName();

  /// "NIfTI", "MetaImage", "NRRD" or "DICOM", known after UpdateInformation.
  const char* GetFormatName();

protected:
  vtkMedicalImageReader();
  ~vtkMedicalImageReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;

private:
  vtkMedicalImageReader(const vtkMedicalImageReader&) = delete;
  void operator=(const vtkMedicalImageReader&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
