// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkInfoFusionPresets
 * @brief   registers InfoFusion's colour presets with ParaView
 *
 * SPEC section 7: the colour-coded measure maps run from blue (minimum of the
 * normalized, collapsed map) to red (maximum). Loading the plugin registers the
 * preset "InfoFusion Blue to Red" (a static initializer in this library calls
 * Register()), so pvpython can do `lut.ApplyPreset('InfoFusion Blue to Red', True)`.
 */
#ifndef vtkInfoFusionPresets_h
#define vtkInfoFusionPresets_h

#include "InfoFusionPresetsModule.h"
#include "vtkObject.h"

class INFOFUSIONPRESETS_EXPORT vtkInfoFusionPresets : public vtkObject
{
public:
  static vtkInfoFusionPresets* New();
  vtkTypeMacro(vtkInfoFusionPresets, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The preset's name.
  static const char* GetBlueToRedName() { return "InfoFusion Blue to Red"; }

  /// Adds the presets to ParaView's preset list unless they are there already.
  /// Returns true when they are available afterwards.
  static bool Register();

protected:
  vtkInfoFusionPresets() = default;
  ~vtkInfoFusionPresets() override = default;

private:
  vtkInfoFusionPresets(const vtkInfoFusionPresets&) = delete;
  void operator=(const vtkInfoFusionPresets&) = delete;
};

#endif
