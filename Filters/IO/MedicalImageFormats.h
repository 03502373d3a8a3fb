// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file MedicalImageFormats.h
/// What vtkMedicalImageReader and vtkMedicalImageWriter both know of the files: the six
/// extensions and the format each names, and which VTK and ITK component types stand for
/// each other. Included by their .cxx files only: it names ITK, which the classes' headers
/// must not (ParaView's client-server wrapping parses them).
#include "MedicalImageHeader.h" // Lower, EndsWith

#include "vtkType.h"

#include <itkImageIOBase.h>

#include <array>
#include <string>

namespace infofusion
{
namespace formats
{

enum class Format
{
  Unknown,
  NIfTI,
  MetaImage,
  NRRD,
  DICOM ///< a folder of slices: the reader's only
};

struct Extension
{
  const char* text;
  Format format;
};

// Longest first: ".nii.gz" before ".nii".
constexpr std::array<Extension, 6> kExtensions = { {
  { ".nii.gz", Format::NIfTI },
  { ".nii", Format::NIfTI },
  { ".mha", Format::MetaImage },
  { ".mhd", Format::MetaImage },
  { ".nrrd", Format::NRRD },
  { ".nhdr", Format::NRRD },
} };

/// The extension among the six (in any case) that the file name `name` ends with and
/// that is not all of it, or nullptr.
inline const Extension* ExtensionOf(const std::string& name)
{
  const std::string lower = header::Lower(name);
  for (const Extension& extension : kExtensions)
  {
    if (header::EndsWith(lower, extension.text))
    {
      return &extension;
    }
  }
  return nullptr;
}

/// A VTK component type and the ITK one it is written as. An ITK type is read back as the
/// first VTK type of this list that it stands for (VTK_SIGNED_CHAR, not VTK_CHAR; VTK_INT
/// or VTK_LONG_LONG, not VTK_ID_TYPE).
struct ComponentType
{
  int vtk;
  itk::IOComponentEnum itk;
};

inline const std::array<ComponentType, 14>& ComponentTypes()
{
  using Itk = itk::IOComponentEnum;
  static const std::array<ComponentType, 14> types = { {
    { VTK_UNSIGNED_CHAR, Itk::UCHAR },
    { VTK_SIGNED_CHAR, Itk::CHAR },
    { VTK_CHAR, Itk::CHAR },
    { VTK_UNSIGNED_SHORT, Itk::USHORT },
    { VTK_SHORT, Itk::SHORT },
    { VTK_UNSIGNED_INT, Itk::UINT },
    { VTK_INT, Itk::INT },
    { VTK_UNSIGNED_LONG, Itk::ULONG },
    { VTK_LONG, Itk::LONG },
    { VTK_UNSIGNED_LONG_LONG, Itk::ULONGLONG },
    { VTK_LONG_LONG, Itk::LONGLONG },
    { VTK_ID_TYPE, sizeof(vtkIdType) == 8 ? Itk::LONGLONG : Itk::INT },
    { VTK_FLOAT, Itk::FLOAT },
    { VTK_DOUBLE, Itk::DOUBLE },
  } };
  return types;
}

/// The ITK component type a VTK array type is written as; UNKNOWNCOMPONENTTYPE for none.
inline itk::IOComponentEnum ItkTypeFor(int vtkType)
{
  for (const ComponentType& type : ComponentTypes())
  {
    if (type.vtk == vtkType)
    {
      return type.itk;
    }
  }
  return itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
}

/// The VTK array type an ITK component type is read as; -1 for none.
inline int VtkTypeFor(itk::IOComponentEnum itkType)
{
  for (const ComponentType& type : ComponentTypes())
  {
    if (type.itk == itkType)
    {
      return type.vtk;
    }
  }
  return -1;
}

} // namespace formats
} // namespace infofusion
