// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   pqFusionModelBWidget
 * @brief   the properties panel's "Fusion Volume: Model B" group: B's colour map and opacity
 *
 * The group widget (panel_widget="InfoFusionModelB", xml/FusionVolumeRepresentation.xml) of
 * the LookupTableB and ScalarOpacityFunctionB properties of the "Fusion Volume"
 * representation type. It names B's array and the transfer functions in use, and has:
 *
 * - "Edit B's Colour Map...": a window holding ParaView's colour map editor widgets
 *   (a pqProxyWidget of B's colour transfer function, as the Color Map Editor dock shows
 *   for the colouring array: colour and opacity curves, presets, range, colour space);
 *   changes apply at once and re-render. When LookupTableB or ScalarOpacityFunctionB is
 *   unset, B's per-array ones are set first (ParaView's GetColorTransferFunction and
 *   GetOpacityTransferFunction of B's array, rescaled to B's range), as picking Fusion
 *   Volume does.
 * - "Rescale to B's Range": both of B's transfer functions to B's data range. (The editor's
 *   own "rescale to data range" buttons act on the colouring array, A's, so the window
 *   hides them.)
 *
 * Only in the GUI (this plugin, InfoFusionWorkspace); without it, the panel shows
 * ParaView's own widgets for the two properties.
 */
#ifndef pqFusionModelBWidget_h
#define pqFusionModelBWidget_h

#include "pqPropertyWidget.h"

#include <QPointer>

class QDialog;
class QLabel;
class QPushButton;
class vtkEventQtSlotConnect;
class vtkSMPropertyGroup;

class pqFusionModelBWidget : public pqPropertyWidget
{
  Q_OBJECT
  typedef pqPropertyWidget Superclass;

public:
  pqFusionModelBWidget(vtkSMProxy* proxy, vtkSMPropertyGroup* group, QWidget* parent = nullptr);
  ~pqFusionModelBWidget() override;

  /// B's point array: FusionArrayB when set, else the input's field data string ArrayB.
  QString arrayNameB() const;

public Q_SLOTS:
  /// Opens (or raises) the window editing B's colour map and opacity.
  void editColorMap();
  /// Rescales B's colour and opacity transfer functions to B's data range.
  void rescaleToDataRange();

private Q_SLOTS:
  void updateState();

private:
  Q_DISABLE_COPY(pqFusionModelBWidget)

  /// Sets LookupTableB / ScalarOpacityFunctionB, where unset, to B's per-array ones fitted
  /// to B's range. Returns B's colour transfer function (nullptr without B's array).
  vtkSMProxy* ensureTransferFunctions();
  bool rangeOfB(double range[2]) const;
  void renderViews();

  QLabel* Description;
  QPushButton* EditButton;
  QPushButton* RescaleButton;
  QPointer<QDialog> Editor;
  vtkEventQtSlotConnect* Connector;    // the representation's B properties
  vtkEventQtSlotConnect* LutConnector; // the range of B's colour map in use (queued)
};

#endif
