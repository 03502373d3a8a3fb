// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionInputs
 * @brief   the two models of a fusion, validated and on A's grid
 *
 * Shared by vtkInformationMeasures and vtkInformationFusion (SPEC section 1):
 * refuses what the measures cannot use, and resamples B onto A's grid (trilinear,
 * through the core) when the grids differ. Its static functions also serve
 * vtkIntensityQuantization: the filters choose their arrays with VTK's input-array
 * information (SetInputArrayToProcess / GetInputArrayToProcess), which their string
 * properties (ArrayA, ArrayB, Array) set. Not wrapped: a plain helper for the filters.
 */
#ifndef vtkFusionInputs_h
#define vtkFusionInputs_h

#include "GridGeometry.h"
#include "TrilinearResampler.h"

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkAlgorithm;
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

  /// Takes both images (port 0 = A, port 1 = B, or a distributed rank's working
  /// sub-extents) and their arrays, and checks them. Cheap: no voxel is touched. Returns
  /// false and fills `error` with a message for the user on bad input. With
  /// `allowEmpty` (a rank owning no voxel), empty images pass and get empty float
  /// placeholder arrays.
  bool Use(vtkImageData* imageA, vtkDataArray* arrayA, vtkImageData* imageB,
    vtkDataArray* arrayB, bool allowEmpty, std::string& error);

  /// \name Which array of an input, by VTK's idiom
  /// The filters keep their choice of array in vtkAlgorithm's input-array information
  /// and read it with GetInputArrayToProcess. Their string properties set it through
  /// SelectPointArray.
  ///@{
  /// Input-array index `idx` selects the point array `name` of input `port`, or, for
  /// nullptr or "", that input's active point scalars. The algorithm is modified only
  /// when the selection changes. A selection by name keeps no INPUT_CONNECTION (VTK reads
  /// it as 0), so that ParaView 5.11 does not hand it to its post filters (see the .cxx).
  static void SelectPointArray(vtkAlgorithm* algorithm, int idx, int port, const char* name);
  /// The array name that index `idx` selects; nullptr when it selects an attribute (the
  /// active scalars).
  static const char* SelectedArrayName(vtkAlgorithm* algorithm, int idx);
  /// True when the algorithm's GetInputArrayToProcess(idx, inputVector) may run: the
  /// index was set, on a port and connection the algorithm has (VTK indexes inputVector
  /// without checking). False with a message otherwise.
  static bool CheckArraySelection(vtkAlgorithm* algorithm,
    int idx,
    vtkInformationVector** inputVector,
    std::string& error);
  /// What GetInputArrayToProcess(idx, ...) returned, completed as the filters have always
  /// done: when no name is selected and `image` has no active point scalars, its first
  /// point data array (nullptr when it has none).
  static vtkDataArray* OrFirstPointArray(vtkDataArray* selected,
    vtkAlgorithm* algorithm,
    int idx,
    vtkImageData* image);
  ///@}

  /// Puts B on A's grid (after Use): B's own array when the grids agree, else a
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
