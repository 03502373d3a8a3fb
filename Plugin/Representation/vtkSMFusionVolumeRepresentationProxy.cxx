// SPDX-License-Identifier: BSD-3-Clause
#include "vtkSMFusionVolumeRepresentationProxy.h"

#include "FusionVolumeProxyQueries.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkObjectFactory.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"

#include <cstring>

namespace
{
const char* const FUSION_VOLUME = "Fusion Volume";

using infofusion::proxies::FieldString;
using infofusion::proxies::InputInformation;
using infofusion::proxies::IsLocked;
}

vtkStandardNewMacro(vtkSMFusionVolumeRepresentationProxy);

//----------------------------------------------------------------------------
vtkSMFusionVolumeRepresentationProxy::vtkSMFusionVolumeRepresentationProxy() = default;

//----------------------------------------------------------------------------
vtkSMFusionVolumeRepresentationProxy::~vtkSMFusionVolumeRepresentationProxy()
{
  if (this->ObservedParent)
  {
    this->ObservedParent->RemoveObserver(this->ObserverTag);
  }
}

//----------------------------------------------------------------------------
void vtkSMFusionVolumeRepresentationProxy::CreateVTKObjects()
{
  this->Superclass::CreateVTKObjects();
  vtkSMProxy* parent = this->GetParentProxy();
  if (parent && !this->ObservedParent)
  {
    this->ObservedParent = parent;
    // Not yet seen as "Fusion Volume": a representation created with that type (a
    // representation hint) is initialized by its first update as well.
    this->WasFusionVolume = false;
    this->ObserverTag = parent->AddObserver(
      vtkCommand::UpdateEvent, this, &vtkSMFusionVolumeRepresentationProxy::ParentUpdated);
    // ParaView shows Shade without the panel's advanced toggle for "Volume" only
    // (panel_visibility_default_for_representation names one type). Its group's decorator
    // (xml/FusionVolumeRepresentation.xml) hides it for every type other than the volume
    // ones, so "default" shows it for "Fusion Volume" as well and changes nothing else.
    if (vtkSMProperty* shade = parent->GetProperty("Shade"))
    {
      shade->SetPanelVisibility("default");
    }
  }
}

//----------------------------------------------------------------------------
void vtkSMFusionVolumeRepresentationProxy::ParentUpdated()
{
  vtkSMProxy* parent = this->ObservedParent;
  if (this->Initializing || !parent || !parent->GetProperty("Representation"))
  {
    return;
  }
  const char* type = vtkSMPropertyHelper(parent, "Representation").GetAsString();
  const bool fusion = type && std::strcmp(type, FUSION_VOLUME) == 0;
  const bool picked = fusion && !this->WasFusionVolume;
  this->WasFusionVolume = fusion;
  vtkSMSessionProxyManager* pxm = this->GetSessionProxyManager();
  if (!picked || (pxm && pxm->GetInLoadXMLState()))
  {
    return; // not a change to "Fusion Volume", or a state file's own properties
  }
  this->Initializing = true;
  vtkSMFusionVolumeRepresentationProxy::InitializeFusionVolume(parent);
  this->Initializing = false;
}

//----------------------------------------------------------------------------
vtkPVArrayInformation* vtkSMFusionVolumeRepresentationProxy::PointArrayInformation(
  vtkSMProxy* repr, const std::string& name)
{
  vtkPVDataInformation* info = InputInformation(repr);
  vtkPVDataSetAttributesInformation* points = info ? info->GetPointDataInformation() : nullptr;
  return points && !name.empty() ? points->GetArrayInformation(name.c_str()) : nullptr;
}

//----------------------------------------------------------------------------
std::string vtkSMFusionVolumeRepresentationProxy::GetModelArrayName(vtkSMProxy* repr, int model)
{
  const char* property = model == 0 ? "FusionArrayA" : "FusionArrayB";
  std::string name;
  if (repr && repr->GetProperty(property))
  {
    const char* value = vtkSMPropertyHelper(repr, property).GetAsString();
    name = value ? value : "";
  }
  if (name.empty())
  {
    name = FieldString(repr, model == 0 ? "ArrayA" : "ArrayB");
  }
  vtkPVArrayInformation* array = PointArrayInformation(repr, name);
  return array && array->GetNumberOfComponents() == 1 ? name : std::string();
}

//----------------------------------------------------------------------------
bool vtkSMFusionVolumeRepresentationProxy::InitializeFusionVolume(vtkSMProxy* repr)
{
  auto pvrepr = vtkSMPVRepresentationProxy::SafeDownCast(repr);
  if (!pvrepr)
  {
    return false;
  }
  bool changed = false;
  // As vtkSMPVRepresentationProxy::SetRepresentationType does for "Volume": colour by an
  // array (here A's, not the first one, which is "Fused"), then fit its transfer functions.
  const std::string nameA = GetModelArrayName(repr, 0);
  if (!pvrepr->GetUsingScalarColoring() && !nameA.empty() &&
    pvrepr->SetScalarColoring(nameA.c_str(), vtkDataObject::POINT))
  {
    pvrepr->RescaleTransferFunctionToDataRange(/*extend=*/true, /*force=*/true);
    changed = true;
  }
  changed = InitializeTransferFunctionsB(repr) || changed;
  return changed;
}

//----------------------------------------------------------------------------
bool vtkSMFusionVolumeRepresentationProxy::InitializeTransferFunctionsB(vtkSMProxy* repr)
{
  vtkSMProperty* lutProperty = repr ? repr->GetProperty("LookupTableB") : nullptr;
  vtkSMProperty* sofProperty = repr ? repr->GetProperty("ScalarOpacityFunctionB") : nullptr;
  const std::string nameB = GetModelArrayName(repr, 1);
  if (!lutProperty || !sofProperty || nameB.empty())
  {
    return false;
  }
  const bool setLut = vtkSMPropertyHelper(lutProperty).GetAsProxy() == nullptr;
  const bool setSof = vtkSMPropertyHelper(sofProperty).GetAsProxy() == nullptr;
  if (!setLut && !setSof)
  {
    return false;
  }

  vtkNew<vtkSMTransferFunctionManager> manager;
  vtkSMSessionProxyManager* pxm = repr->GetSessionProxyManager();
  vtkSMProxy* lut = manager->GetColorTransferFunction(nameB.c_str(), pxm);
  vtkSMProxy* sof = manager->GetOpacityTransferFunction(nameB.c_str(), pxm);
  double range[2] = { 0.0, -1.0 };
  PointArrayInformation(repr, nameB)->GetComponentFiniteRange(0, range);
  const bool fit = range[0] <= range[1] && !IsLocked(lut);
  if (setLut && lut)
  {
    if (fit)
    {
      vtkSMTransferFunctionProxy::RescaleTransferFunction(lut, range[0], range[1], false);
      vtkSMPropertyHelper(lut, "AutomaticRescaleRangeMode")
        .Set(vtkSMTransferFunctionManager::NEVER);
      lut->UpdateVTKObjects();
    }
    vtkSMPropertyHelper(lutProperty).Set(lut);
  }
  if (setSof && sof)
  {
    if (fit)
    {
      vtkSMTransferFunctionProxy::RescaleTransferFunction(sof, range[0], range[1], false);
    }
    vtkSMPropertyHelper(sofProperty).Set(sof);
  }
  repr->UpdateVTKObjects();
  return true;
}

//----------------------------------------------------------------------------
void vtkSMFusionVolumeRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ObservedParent: " << this->ObservedParent.GetPointer() << endl;
  os << indent << "WasFusionVolume: " << this->WasFusionVolume << endl;
}
