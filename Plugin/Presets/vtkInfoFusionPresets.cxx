// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInfoFusionPresets.h"

#include "vtkInfoFusionPresetData.h"

#include "vtkObjectFactory.h"
#include "vtkSMTransferFunctionPresets.h"

#include <vtk_jsoncpp.h>

#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkInfoFusionPresets);

bool vtkInfoFusionPresets::Register()
{
  vtkSMTransferFunctionPresets* presets = vtkSMTransferFunctionPresets::GetInstance();
  if (!presets)
  {
    return false;
  }
  if (presets->HasPreset(GetBlueToRedName()))
  {
    return true;
  }
  Json::CharReaderBuilder builder;
  std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
  Json::Value root;
  std::string errors;
  const std::string text = vtkInfoFusionPresetJson;
  if (!reader->parse(text.data(), text.data() + text.size(), &root, &errors) || !root.isArray())
  {
    vtkGenericWarningMacro("InfoFusion: the built-in colour preset is not valid JSON: " << errors);
    return false;
  }
  for (const Json::Value& preset : root)
  {
    presets->AddPreset(preset["Name"].asCString(), preset);
  }
  return presets->HasPreset(GetBlueToRedName());
}

void vtkInfoFusionPresets::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Preset: " << GetBlueToRedName() << "\n";
}

namespace
{
// Runs when the plugin's libraries are loaded (ParaView GUI, pvpython, pvbatch).
struct RegisterOnLoad
{
  RegisterOnLoad() { vtkInfoFusionPresets::Register(); }
};
const RegisterOnLoad registerOnLoad;
}
