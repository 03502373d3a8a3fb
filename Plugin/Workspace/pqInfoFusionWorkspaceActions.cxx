// SPDX-License-Identifier: BSD-3-Clause
#include "pqInfoFusionWorkspaceActions.h"

#include "pqCoreUtilities.h"
#include "pqPVApplicationCore.h"
#include "pqPythonManager.h"
#include "vtkPVPluginTracker.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QString>
#include <QStyle>

namespace
{
/// The folder of infofusion_workspace.py: python/ beside the library the tracker loaded.
QString WorkspacePythonDirectory()
{
  vtkPVPluginTracker* tracker = vtkPVPluginTracker::GetInstance();
  for (unsigned int i = 0; i < tracker->GetNumberOfPlugins(); ++i)
  {
    const char* name = tracker->GetPluginName(i);
    const char* file = tracker->GetPluginFileName(i);
    if (name && file && QString(name) == "InfoFusionWorkspace" && tracker->GetPluginLoaded(i))
    {
      return QFileInfo(QString::fromUtf8(file)).absoluteDir().filePath("python");
    }
  }
  return QString();
}

/// A Python string literal for any path (no escapes to get wrong).
QString PythonLiteral(const QString& text)
{
  return QString("bytes.fromhex('%1').decode('utf-8')")
    .arg(QString::fromLatin1(text.toUtf8().toHex()));
}
}

//-----------------------------------------------------------------------------
pqInfoFusionWorkspaceActions::pqInfoFusionWorkspaceActions(QObject* parent)
  : QActionGroup(parent)
{
  // Not exclusive: a push button, not a choice.
  this->setExclusive(false);
  QAction* action = new QAction(tr("Fusion Workspace"), this);
  action->setObjectName("actionInfoFusionWorkspace");
  action->setToolTip(tr("Build the five-view fusion workspace (thesis figure 3.8) for the two "
                        "selected volumes (A first) or the selected Information Fusion filter"));
  action->setIcon(QApplication::style()->standardIcon(QStyle::SP_FileDialogListView));
  this->addAction(action);
  QObject::connect(action, &QAction::triggered, this, &pqInfoFusionWorkspaceActions::buildWorkspace);
}

//-----------------------------------------------------------------------------
void pqInfoFusionWorkspaceActions::buildWorkspace()
{
  pqPVApplicationCore* core = pqPVApplicationCore::instance();
  pqPythonManager* python = core ? core->pythonManager() : nullptr;
  const QString folder = WorkspacePythonDirectory();
  const QString module = QDir(folder).filePath("infofusion_workspace.py");
  if (!python || folder.isEmpty() || !QFileInfo::exists(module))
  {
    QMessageBox::critical(pqCoreUtilities::mainWidget(), tr("InfoFusion workspace"),
      !python ? tr("The fusion workspace needs ParaView's Python support.")
              : tr("Cannot find infofusion_workspace.py in '%1'.").arg(folder));
    return;
  }
  // Errors (a bad selection, a failed fusion) are raised in Python with a reason and
  // reach the Output Messages window.
  const QString code = QString("import sys\n"
                               "_infofusion_dir = %1\n"
                               "if _infofusion_dir not in sys.path:\n"
                               "    sys.path.insert(0, _infofusion_dir)\n"
                               "try:\n"
                               "    import infofusion_workspace\n"
                               "    infofusion_workspace.build_workspace_from_selection()\n"
                               "except Exception as _infofusion_error:\n"
                               "    import paraview\n"
                               "    paraview.print_error(str(_infofusion_error))\n")
                         .arg(PythonLiteral(folder));
  python->executeCode(code.toUtf8());
}
