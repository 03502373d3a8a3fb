// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkSMFusionVolumeRepresentationProxy
 * @brief   client-side proxy of the "Fusion Volume" type: draws as soon as it is picked
 *
 * The server-manager class of the FusionVolumeRepresentation subproxy
 * (xml/FusionVolumeRepresentation.xml: its <FusionVolumeRepresentationProxy> tag names this
 * class). It lives on the client (pvpython, paraview), where ParaView's own code sets the
 * representation type, and watches its parent, the image representation
 * (UniformGridRepresentation). When the parent's Representation becomes "Fusion Volume"
 * (vtkSMPVRepresentationProxy::SetRepresentationType, which the GUI's representation menu and
 * Python's rep.SetRepresentationType both call, or a plain rep.Representation = ...):
 *
 * - with no colour array set, it colours the parent by model A's point array (FusionArrayA,
 *   else the input's field data string "ArrayA" that InformationFusion writes), as
 *   ParaView's "Volume" type colours by the first point array: LookupTable and
 *   ScalarOpacityFunction become ParaView's per-array ones for A, rescaled to A's range;
 * - with LookupTableB or ScalarOpacityFunctionB unset, it sets them to ParaView's per-array
 *   transfer functions for model B (GetColorTransferFunction / GetOpacityTransferFunction of
 *   FusionArrayB, else the field data string "ArrayB"), rescaled to B's range; see
 *   InitializeTransferFunctionsB.
 *
 * Nothing happens while a state file is loaded (its properties are the user's) or when the
 * input carries no model arrays. ParaView's ProxyProperty links keep every change a proxy
 * property change: the colour map editor, undo and Python see them.
 *
 * The class must be loaded where the proxies live, so the InfoFusion plugin is loaded on the
 * client as well as on the server (as vtkFusionVolumeRepresentation already needs).
 */
#ifndef vtkSMFusionVolumeRepresentationProxy_h
#define vtkSMFusionVolumeRepresentationProxy_h

#include "InfoFusionRepresentationModule.h" // for export macro
#include "vtkSMRepresentationProxy.h"
#include "vtkWeakPointer.h" // for vtkWeakPointer

#include <string> // for std::string

class vtkPVArrayInformation;

class INFOFUSIONREPRESENTATION_EXPORT vtkSMFusionVolumeRepresentationProxy
  : public vtkSMRepresentationProxy
{
public:
  static vtkSMFusionVolumeRepresentationProxy* New();
  vtkTypeMacro(vtkSMFusionVolumeRepresentationProxy, vtkSMRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Model A's (model 0) or B's (model 1) point array for the image representation `repr`
   * (the parent of this subproxy, or any proxy with the exposed FusionArrayA/B and an
   * Input): the FusionArrayA/B property when set, else the input's field data string
   * "ArrayA"/"ArrayB". Empty when neither names a point array of the input.
   */
  static std::string GetModelArrayName(vtkSMProxy* repr, int model);

  /**
   * What picking "Fusion Volume" does (see the class comment), callable again: colours
   * `repr` by A's array when it has no colour array, then InitializeTransferFunctionsB.
   * Returns true when a property changed.
   */
  static bool InitializeFusionVolume(vtkSMProxy* repr);

  /**
   * Sets whichever of `repr`'s LookupTableB and ScalarOpacityFunctionB is unset to ParaView's
   * per-array colour / opacity transfer function of B's array, rescaled to B's data range.
   * The range is then locked (AutomaticRescaleRangeMode "Never"): ParaView's automatic
   * rescale on Apply spans every representation that uses a transfer function with the
   * range of the array that representation is coloured by, which for the fused volume is A's,
   * so an unlocked B colour map would grow to A's range. A transfer function already locked
   * keeps its range. Returns true when a property changed.
   */
  static bool InitializeTransferFunctionsB(vtkSMProxy* repr);

protected:
  vtkSMFusionVolumeRepresentationProxy();
  ~vtkSMFusionVolumeRepresentationProxy() override;

  /// Starts watching the parent proxy's updates.
  void CreateVTKObjects() override;

private:
  vtkSMFusionVolumeRepresentationProxy(const vtkSMFusionVolumeRepresentationProxy&) = delete;
  void operator=(const vtkSMFusionVolumeRepresentationProxy&) = delete;

  /// The parent's UpdateEvent: acts when its Representation has just become "Fusion Volume".
  void ParentUpdated();

  /// The input's array information of `name` (point data), or nullptr.
  static vtkPVArrayInformation* PointArrayInformation(vtkSMProxy* repr, const std::string& name);

  vtkWeakPointer<vtkSMProxy> ObservedParent;
  unsigned long ObserverTag = 0;
  bool WasFusionVolume = false;
  bool Initializing = false;
};

#endif
