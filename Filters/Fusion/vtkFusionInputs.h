// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionInputs
 * @brief   the two models of a fusion, validated and on A's grid
 *
 * Shared by vtkInformationMeasures and vtkInformationFusion (SPEC section 1):
 * picks each input's scalar array, refuses what the measures cannot use, and
 * resamples B onto A's grid (trilinear, through the core) when the grids differ.
 * Not wrapped: a plain helper for the filters' RequestData.
 */
#ifndef vtkFusionInputs_h
#define vtkFusionInputs_h

#include "GridGeometry.h"
#include "TrilinearResampler.h"

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;
class vtkInformationVector;

class vtkFusionInputs
{
public:
  vtkImageData* ImageA = nullptr;
  vtkImageData* ImageB = nullptr;
  vtkDataArray* ArrayA = nullptr;
  /// B's values on A's grid: B's own array when the grids agree, else a float copy.
  vtkSmartPointer<vtkDataArray> ArrayBOnGridA;
  /// 1 where A's voxel lies inside B; empty when every voxel overlaps.
  std::vector<uint8_t> Overlap;
  bool Resampled = false;
  int64_t OverlapCount = 0;
  infofusion::GridGeometry GridA;
  infofusion::GridGeometry GridB;
  /// Keep the empty placeholder arrays of a rank that owns no voxel alive.
  vtkSmartPointer<vtkDataArray> PlaceholderA, PlaceholderB;

  /// Fetches both inputs (port 0 = A, port 1 = B) and their arrays, by name when a
  /// name is given, else the active point scalars, else the first point array, and
  /// checks them. Cheap: no voxel is touched. Returns false and fills `error` with a
  /// message for the user on bad input.
  bool Gather(vtkInformationVector** inputVector, const char* arrayNameA,
    const char* arrayNameB, std::string& error);

  /// The same from images already in hand (a distributed rank's working sub-extents).
  /// With `allowEmpty` (a rank owning no voxel), empty images pass and get empty float
  /// placeholder arrays.
  bool Use(vtkImageData* imageA, vtkDataArray* arrayA, vtkImageData* imageB,
    vtkDataArray* arrayB, bool allowEmpty, std::string& error);

  /// The named point array (or the default choice above); nullptr if there is none.
  static vtkDataArray* PickArray(vtkImageData* image, const char* name);

  /// Puts B on A's grid (after Gather): B's own array when the grids agree, else a
  /// trilinear float copy and the overlap mask. False with a message when nothing
  /// overlaps.
  /// With `allowNoOverlap` (a distributed rank: the overlap is checked over all ranks)
  /// a rank's own sub-extent may miss B.
  bool ResampleB(std::string& error, bool allowNoOverlap = false);

  /// Array name for B on the output: B's own name, or "<name>_B" when A has it too.
  std::string OutputNameB() const;
  /// B on A's grid under OutputNameB() (a shallow copy when it had to be renamed).
  vtkSmartPointer<vtkDataArray> OutputArrayB() const;

  /// Reads an image's placement into the core's geometry (extent start folded into
  /// the origin).
  static infofusion::GridGeometry GeometryOf(vtkImageData* image);
  /// Reads both grids and takes B's array as it is (before any resampling).
  void Place(vtkDataArray* arrayB);
  /// Checks that an array is one-component and non-empty; false with a message.
  static bool CheckScalarArray(vtkDataArray* array, vtkImageData* image, const char* which,
    std::string& error);
};

#endif
