// SPDX-License-Identifier: BSD-3-Clause
#ifndef FusionVolumeProxyQueries_h
#define FusionVolumeProxyQueries_h
/// \file FusionVolumeProxyQueries.h
/// What both the client-side proxy (vtkSMFusionVolumeRepresentationProxy) and the
/// properties panel's model B widget (Plugin/Workspace/pqFusionModelBWidget) ask of an
/// image representation proxy and its transfer functions. Inline, so that the workspace
/// plugin, which does not link this module, includes it (its CMakeLists.txt adds this
/// folder to its include path).

#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionManager.h"

#include <string>

namespace infofusion
{
namespace proxies
{

/// The data information of `repr`'s input, or nullptr.
inline vtkPVDataInformation* InputInformation(vtkSMProxy* repr)
{
  if (!repr || !repr->GetProperty("Input"))
  {
    return nullptr;
  }
  vtkSMPropertyHelper input(repr, "Input");
  auto source = vtkSMSourceProxy::SafeDownCast(input.GetAsProxy());
  return source ? source->GetDataInformation(input.GetOutputPort()) : nullptr;
}

/// The first value of the string array `name` of the input's field data (InformationFusion
/// writes "ArrayA" and "ArrayB"); "" when absent.
inline std::string FieldString(vtkSMProxy* repr, const char* name)
{
  vtkPVDataInformation* info = InputInformation(repr);
  vtkPVDataSetAttributesInformation* field = info ? info->GetFieldDataInformation() : nullptr;
  vtkPVArrayInformation* array = field ? field->GetArrayInformation(name) : nullptr;
  if (!array || array->GetNumberOfStringValues() < 1 || !array->GetStringValue(0))
  {
    return std::string();
  }
  return array->GetStringValue(0);
}

/// A transfer function's range is locked (AutomaticRescaleRangeMode "Never").
inline bool IsLocked(vtkSMProxy* tf)
{
  return tf && tf->GetProperty("AutomaticRescaleRangeMode") &&
    vtkSMPropertyHelper(tf, "AutomaticRescaleRangeMode").GetAsInt() ==
    vtkSMTransferFunctionManager::NEVER;
}

} // namespace proxies
} // namespace infofusion

#endif
