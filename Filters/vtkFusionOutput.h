// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionOutput
 * @brief   what the fusion filters share when they write their output
 *
 * Pipeline plumbing common to vtkInformationMeasures and vtkInformationFusion:
 * both inputs' whole extents, A's grid on the output, field-data scalars, and the
 * thread-count guard. Not wrapped.
 */
#ifndef vtkFusionOutput_h
#define vtkFusionOutput_h

#include "vtkType.h"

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
