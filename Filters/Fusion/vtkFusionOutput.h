// SPDX-License-Identifier: BSD-3-Clause
/**
 * @namespace vtkFusionOutput
 * @brief     what the fusion filters share when they write their output
 *
 * A namespace of free functions (and the ThreadScope guard), not a class: pipeline
 * plumbing common to vtkInformationMeasures and vtkInformationFusion (and used by
 * vtkMultimodalRegistration and vtkMultimodalHeadPhantom): both inputs' whole extents,
 * A's grid on the output, field-data scalars, and the thread-count guard. Not wrapped.
 */
#ifndef vtkFusionOutput_h
#define vtkFusionOutput_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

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
