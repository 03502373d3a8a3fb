// SPDX-License-Identifier: BSD-3-Clause
#include "pqFusionModelBWidget.h"

#include "FusionVolumeProxyQueries.h"
#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqCoreUtilities.h"
#include "pqDataRepresentation.h"
#include "pqProxyWidget.h"
#include "pqUndoStack.h"
#include "vtkCommand.h"
#include "vtkEventQtSlotConnect.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMPropertyGroup.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>

namespace
{
using infofusion::proxies::FieldString;
using infofusion::proxies::InputInformation;
using infofusion::proxies::IsLocked;

/// The x range of a transfer function's control points, or false.
bool ControlPointRange(vtkSMProxy* tf, double range[2])
{
  auto proxy = vtkSMTransferFunctionProxy::SafeDownCast(tf);
  return proxy && proxy->GetRange(range);
}
}

//-----------------------------------------------------------------------------
pqFusionModelBWidget::pqFusionModelBWidget(
  vtkSMProxy* proxy, vtkSMPropertyGroup* group, QWidget* parent)
  : Superclass(proxy, parent)
  , Connector(vtkEventQtSlotConnect::New())
  , LutConnector(vtkEventQtSlotConnect::New())
{
  Q_UNUSED(group);
  this->setChangeAvailableAsChangeFinished(true);

  auto layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->Description = new QLabel(this);
  this->Description->setObjectName("ModelBDescription");
  this->Description->setWordWrap(true);
  layout->addWidget(this->Description);

  auto buttons = new QHBoxLayout();
  this->EditButton = new QPushButton(tr("Edit B's Colour Map..."), this);
  this->EditButton->setObjectName("EditModelBColorMap");
  this->EditButton->setToolTip(tr("Open ParaView's colour map editor on model B's colour and "
                                  "opacity transfer functions (LookupTableB, "
                                  "ScalarOpacityFunctionB)"));
  this->RescaleButton = new QPushButton(tr("Rescale to B's Range"), this);
  this->RescaleButton->setObjectName("RescaleModelBToDataRange");
  this->RescaleButton->setToolTip(tr("Rescale B's colour and opacity transfer functions to "
                                     "the range of B's array"));
  buttons->addWidget(this->EditButton);
  buttons->addWidget(this->RescaleButton);
  layout->addLayout(buttons);

  QObject::connect(this->EditButton, &QPushButton::clicked, this, &pqFusionModelBWidget::editColorMap);
  QObject::connect(
    this->RescaleButton, &QPushButton::clicked, this, &pqFusionModelBWidget::rescaleToDataRange);
  for (const char* name : { "LookupTableB", "ScalarOpacityFunctionB", "FusionArrayB" })
  {
    if (vtkSMProperty* property = proxy->GetProperty(name))
    {
      this->Connector->Connect(property, vtkCommand::ModifiedEvent, this, SLOT(updateState()));
    }
  }
  this->updateState();
}

//-----------------------------------------------------------------------------
pqFusionModelBWidget::~pqFusionModelBWidget()
{
  this->Connector->Delete();
  this->LutConnector->Delete();
}

//-----------------------------------------------------------------------------
QString pqFusionModelBWidget::arrayNameB() const
{
  vtkSMProxy* repr = this->proxy();
  QString name;
  if (repr->GetProperty("FusionArrayB"))
  {
    name = QString::fromUtf8(vtkSMPropertyHelper(repr, "FusionArrayB").GetAsString());
  }
  if (name.isEmpty())
  {
    name = QString::fromStdString(FieldString(repr, "ArrayB"));
  }
  return name;
}

//-----------------------------------------------------------------------------
bool pqFusionModelBWidget::rangeOfB(double range[2]) const
{
  const QString name = this->arrayNameB();
  vtkPVDataInformation* info = InputInformation(this->proxy());
  vtkPVDataSetAttributesInformation* points = info ? info->GetPointDataInformation() : nullptr;
  vtkPVArrayInformation* array =
    points && !name.isEmpty() ? points->GetArrayInformation(name.toUtf8().data()) : nullptr;
  if (!array || array->GetNumberOfComponents() != 1)
  {
    return false;
  }
  array->GetComponentFiniteRange(0, range);
  return range[0] <= range[1];
}

//-----------------------------------------------------------------------------
void pqFusionModelBWidget::updateState()
{
  vtkSMProxy* repr = this->proxy();
  const QString name = this->arrayNameB();
  vtkSMProxy* lut = vtkSMPropertyHelper(repr, "LookupTableB").GetAsProxy();
  vtkSMProxy* sof = vtkSMPropertyHelper(repr, "ScalarOpacityFunctionB").GetAsProxy();
  QString text = name.isEmpty() ? tr("No array for model B: the input is not an Information "
                                     "Fusion output; set Fusion Array B.")
                                : tr("Model B: %1.").arg(name);
  double range[2];
  if (lut && ControlPointRange(lut, range))
  {
    // ParaView registers the per-array map of X as "X.PVLookupTable".
    vtkSMSessionProxyManager* pxm = repr->GetSessionProxyManager();
    const char* registered = pxm ? pxm->GetProxyName("lookup_tables", lut) : nullptr;
    const QString perArray = name + ".PVLookupTable";
    const QString which = !registered ? tr("an unregistered colour map")
      : QString::fromUtf8(registered) == perArray
      ? tr("%1's colour map").arg(name)
      : tr("colour map %1").arg(QString::fromUtf8(registered));
    text += tr(" Drawn with %1 over [%2, %3]%4")
              .arg(which)
              .arg(QString::number(range[0], 'g', 4))
              .arg(QString::number(range[1], 'g', 4))
              .arg(sof ? tr(", and its opacity.") : tr("; opacity unset (a linear ramp)."));
  }
  else
  {
    text += tr(" Transfer functions unset: a grey ramp and a linear opacity over B's range.");
  }
  this->Description->setText(text);
  // Follow the map's range (the editor's rescales); queued, since this slot may be the
  // one the connection calls.
  this->LutConnector->Disconnect();
  if (lut && lut->GetProperty("RGBPoints"))
  {
    this->LutConnector->Connect(lut->GetProperty("RGBPoints"), vtkCommand::ModifiedEvent, this,
      SLOT(updateState()), nullptr, 0.0, Qt::QueuedConnection);
  }
  this->EditButton->setEnabled(!name.isEmpty());
  this->RescaleButton->setEnabled(!name.isEmpty() && (lut || sof));
}

//-----------------------------------------------------------------------------
vtkSMProxy* pqFusionModelBWidget::ensureTransferFunctions()
{
  vtkSMProxy* repr = this->proxy();
  const QString name = this->arrayNameB();
  if (name.isEmpty())
  {
    return nullptr;
  }
  vtkSMProxy* lut = vtkSMPropertyHelper(repr, "LookupTableB").GetAsProxy();
  vtkSMProxy* sof = vtkSMPropertyHelper(repr, "ScalarOpacityFunctionB").GetAsProxy();
  if (lut && sof)
  {
    return lut;
  }
  // What picking Fusion Volume does (vtkSMFusionVolumeRepresentationProxy, in the InfoFusion
  // plugin): B's per-array transfer functions, fitted to B's range and locked there.
  BEGIN_UNDO_SET(tr("Model B transfer functions"));
  vtkNew<vtkSMTransferFunctionManager> manager;
  vtkSMSessionProxyManager* pxm = repr->GetSessionProxyManager();
  vtkSMProxy* perArrayLut = manager->GetColorTransferFunction(name.toUtf8().data(), pxm);
  vtkSMProxy* perArraySof = manager->GetOpacityTransferFunction(name.toUtf8().data(), pxm);
  double range[2];
  const bool fit = this->rangeOfB(range) && !IsLocked(perArrayLut);
  if (!lut && perArrayLut)
  {
    if (fit)
    {
      vtkSMTransferFunctionProxy::RescaleTransferFunction(perArrayLut, range[0], range[1], false);
      vtkSMPropertyHelper(perArrayLut, "AutomaticRescaleRangeMode")
        .Set(vtkSMTransferFunctionManager::NEVER);
      perArrayLut->UpdateVTKObjects();
    }
    vtkSMPropertyHelper(repr, "LookupTableB").Set(perArrayLut);
    lut = perArrayLut;
  }
  if (!sof && perArraySof)
  {
    if (fit)
    {
      vtkSMTransferFunctionProxy::RescaleTransferFunction(perArraySof, range[0], range[1], false);
    }
    vtkSMPropertyHelper(repr, "ScalarOpacityFunctionB").Set(perArraySof);
  }
  repr->UpdateVTKObjects();
  END_UNDO_SET();
  Q_EMIT this->changeAvailable();
  this->renderViews();
  return lut;
}

//-----------------------------------------------------------------------------
void pqFusionModelBWidget::editColorMap()
{
  vtkSMProxy* lut = this->ensureTransferFunctions();
  if (!lut)
  {
    return;
  }
  if (this->Editor)
  {
    auto existing = this->Editor->findChild<pqProxyWidget*>("Properties");
    if (existing && existing->proxy() == lut)
    {
      this->Editor->show();
      this->Editor->raise();
      this->Editor->activateWindow();
      return;
    }
    this->Editor->close();
  }

  auto dialog = new QDialog(pqCoreUtilities::mainWidget());
  dialog->setObjectName("InfoFusionModelBColorMapEditor");
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->setWindowTitle(tr("Model B Colour Map: %1").arg(this->arrayNameB()));
  auto layout = new QVBoxLayout(dialog);
  auto note = new QLabel(tr("Colour and opacity of model B (%1) in the Fusion Volume. Changes "
                            "apply at once.")
                           .arg(this->arrayNameB()),
    dialog);
  note->setWordWrap(true);
  layout->addWidget(note);

  // ParaView's colour/opacity editor reads the active representation when it changes (and
  // does not expect none): this window goes first, before the editor exists, so that it
  // closes, taking the editor with it, when the fused representation stops being the
  // active one.
  vtkSMProxy* repr = this->proxy();
  QPointer<QDialog> guard(dialog);
  auto closeUnlessActive = [guard, repr]() {
    pqDataRepresentation* active = pqActiveObjects::instance().activeRepresentation();
    if (guard && (!active || active->getProxy() != repr))
    {
      delete guard->findChild<pqProxyWidget*>("Properties");
      guard->close();
    }
  };
  QObject::connect(&pqActiveObjects::instance(),
    QOverload<pqRepresentation*>::of(&pqActiveObjects::representationChanged), dialog,
    closeUnlessActive);
  QObject::connect(&pqActiveObjects::instance(), &pqActiveObjects::viewChanged, dialog,
    closeUnlessActive);

  // In a scroll area, as in ParaView's Color Map Editor dock, so that the colour and
  // opacity curves keep their height in a small window.
  auto scroll = new QScrollArea(dialog);
  scroll->setObjectName("ScrollArea");
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto editor = new pqProxyWidget(lut, scroll);
  editor->setObjectName("Properties");
  editor->setApplyChangesImmediately(true);
  editor->filterWidgets(false);
  // Its "rescale to data range" buttons act on the colouring array's (A's) range: hidden;
  // the panel's "Rescale to B's Range" does it for B. Custom ranges stay.
  for (const char* name : { "ResetRangeToData", "ResetRangeToDataOverTime", "ResetRangeToVisibleData" })
  {
    if (auto button = editor->findChild<QWidget*>(name))
    {
      button->hide();
    }
  }
  scroll->setWidget(editor);
  layout->addWidget(scroll, 1);

  auto advanced = new QCheckBox(tr("Show advanced properties"), dialog);
  advanced->setObjectName("ShowAdvanced");
  QObject::connect(advanced, &QCheckBox::toggled, editor, [editor](bool on) {
    editor->filterWidgets(on);
    for (const char* name : { "ResetRangeToData", "ResetRangeToDataOverTime", "ResetRangeToVisibleData" })
    {
      if (auto button = editor->findChild<QWidget*>(name))
      {
        button->hide();
      }
    }
  });
  layout->addWidget(advanced);
  auto box = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
  QObject::connect(box, &QDialogButtonBox::rejected, dialog, &QDialog::close);
  layout->addWidget(box);

  QObject::connect(editor, &pqProxyWidget::changeFinished, dialog, []() {
    pqApplicationCore::instance()->render();
  });
  this->Editor = dialog;
  dialog->resize(480, 760);
  dialog->show();
  dialog->raise();
}

//-----------------------------------------------------------------------------
void pqFusionModelBWidget::rescaleToDataRange()
{
  double range[2];
  if (!this->rangeOfB(range))
  {
    return;
  }
  BEGIN_UNDO_SET(tr("Rescale model B's transfer functions"));
  for (const char* name : { "LookupTableB", "ScalarOpacityFunctionB" })
  {
    if (vtkSMProxy* tf = vtkSMPropertyHelper(this->proxy(), name).GetAsProxy())
    {
      vtkSMTransferFunctionProxy::RescaleTransferFunction(tf, range[0], range[1], false);
    }
  }
  END_UNDO_SET();
  this->updateState();
  this->renderViews();
}

//-----------------------------------------------------------------------------
void pqFusionModelBWidget::renderViews()
{
  pqApplicationCore::instance()->render();
}
