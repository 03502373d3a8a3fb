// SPDX-License-Identifier: BSD-3-Clause
/**
 * @namespace vtkFusionOutput
 * @brief     what the fusion filters share when they write their output
 *
 * A namespace of free functions (and the ThreadScope guard), not a class: pipeline
 * plumbing common to vtkInformationMeasures and vtkInformationFusion (and used by
 * vtkMultimodalRegistration and vtkMultimodalHeadPhantom): both inputs' whole extents,
 * A's grid on the output, field-data scalars, and the thread-count guard; and the ranges
 * every output array carries (CacheRanges), so that ParaView's data information costs no
 * pass. Not wrapped.
 */
#ifndef vtkFusionOutput_h
#define vtkFusionOutput_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <vector>

class vtkDataArray;
class vtkFieldData;
class vtkImageData;
class vtkInformation;
class vtkInformationVector;

namespace vtkFusionOutput
{
/// Two required vtkImageData inputs, InputA on port 0 and InputB on port 1.
void FillTwoImageInputs(int port, vtkInformation* info);
/// Output whole extent, spacing, origin and direction are A's.
int CopyInformationFromA(vtkInformationVector** inputVector, vtkInformationVector* outputVector);
/// Both inputs are requested whole: the measures are global.
int RequestWholeInputs(vtkInformationVector** inputVector);
/// Asks each input for piece 0 of 1 without ghosts: the fusion filters say themselves
/// which extent they need (RequestWholeInputs, or a rank's working extent), and an input
/// that can produce sub-extents must not split that request again.
void RequestSinglePieces(vtkInformationVector** inputVector);
/// True when the two inputs' pipeline information gives the same grid (whole extent,
/// spacing, origin, direction): then B can be read on A's sub-extent.
bool SameGridInformation(vtkInformationVector** inputVector);
/// The values of `array` (on an image of extent `from`) inside the sub-extent `to`, which
/// must lie in `from`: a new array of the same type, name and components.
vtkSmartPointer<vtkDataArray> CropArray(vtkDataArray* array, const int from[6], const int to[6]);
/// A new image on the sub-extent `to` of `image` (same spacing, origin, direction) whose
/// only point array is `array` cropped (set as scalars); `to` may be empty.
vtkSmartPointer<vtkImageData> CropImage(vtkImageData* image, vtkDataArray* array, const int to[6]);
/// Replaces (or adds) a one-value double array in field data.
void SetFieldValue(vtkFieldData* fieldData, const char* name, double value);
void SetFieldString(vtkFieldData* fieldData, const char* name, const char* value);

/// \name Ranges cached in an array's information
/// VTK 9.2 (ParaView 5.11) keeps what vtkDataArray::GetRange and GetFiniteRange compute in
/// the array's information: PER_COMPONENT and PER_FINITE_COMPONENT (one COMPONENT_RANGE
/// per component) and, for more than one component, L2_NORM_RANGE and
/// L2_NORM_FINITE_RANGE. A key that is present is used as it is; the array's Modified()
/// removes them. So these are set after the last write and Modified() of an execution.
/// The values are VTK's own bit for bit (with VTK's sequential SMP backend, ParaView's
/// default): a range skips NaN, a finite range also +-inf; a component with no such value
/// gives VTK's starting pair [vtkTypeTraits<T>::Max(), Min()] (for float [1e38, -1e38]),
/// and an L2 range [sqrt(1e299), NaN]; ties of -0 and +0 keep the first in the array;
/// squared norms are summed in double, component by component. An array with no tuple
/// gets no key (VTK caches nothing for it). One parallel pass (infofusion::parallelFor)
/// over the array, a second over the components that hold an infinity. Arrays that are
/// not of the AOS layout go through VTK's own GetRange and GetFiniteRange.
/// INFOFUSION_RANGE_CACHE=0 in the environment turns all of this off (for measurements).
///@{
/// Computes and sets the ranges of `array` (replacing any present).
void CacheRanges(vtkDataArray* array);
/// Same, unless the array already holds every key: for arrays passed through from an
/// input, or kept from an earlier execution (any write since went with a Modified()).
void CacheRangesIfMissing(vtkDataArray* array);
/// CacheRangesIfMissing for every data array of `data` (an output's point data).
void CacheMissingRanges(vtkFieldData* data);
/// True when every key GetRange/GetFiniteRange read (for each component, and the L2
/// norms for several components) is present.
bool HasCachedRanges(vtkDataArray* array);
/// False where INFOFUSION_RANGE_CACHE=0.
bool RangeCachingEnabled();
/// The cached ranges of an array, to put back after a Modified() that changed no value.
struct SavedRanges
{
  bool Valid = false;
  int Components = 0;
  vtkIdType Tuples = 0;
  std::vector<double> Range, FiniteRange; // 2 a component
  double L2Range[2] = { 0, 0 }, L2FiniteRange[2] = { 0, 0 };
};
/// Valid when HasCachedRanges(array).
SavedRanges SaveRanges(vtkDataArray* array);
/// Sets saved ranges again; false (nothing set) when `saved` is not valid or was taken
/// from an array of another shape. The caller vouches that no value changed.
bool RestoreRanges(vtkDataArray* array, const SavedRanges& saved);
/// Sets the keys from known ranges (2 values a component each; l2 and l2Finite are
/// read only for several components).
void SetCachedRanges(vtkDataArray* array, const double* range, const double* finiteRange,
  const double* l2 = nullptr, const double* l2Finite = nullptr);
///@}

/// Sets the core's thread count for a scope and restores it after.
class ThreadScope
{
public:
  explicit ThreadScope(int threads);
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

private:
  bool Changed;
};
}

#endif
