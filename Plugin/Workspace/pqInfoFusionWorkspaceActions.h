// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqInfoFusionWorkspaceActions
 * @brief The InfoFusion toolbar: one action that builds the thesis's five-view
 * workspace (figure 3.8) for the selected volumes or the selected InformationFusion.
 *
 * The layout is built by infofusion_workspace.py (build_workspace_from_selection), which
 * lives in python/ beside this plugin's library, through ParaView's pqPythonManager, so
 * the GUI and pvpython scripts build the very same workspace.
 */
#ifndef pqInfoFusionWorkspaceActions_h
#define pqInfoFusionWorkspaceActions_h

#include <QActionGroup>

class pqInfoFusionWorkspaceActions : public QActionGroup
{
  Q_OBJECT

public:
  explicit pqInfoFusionWorkspaceActions(QObject* parent);
  ~pqInfoFusionWorkspaceActions() override = default;

private Q_SLOTS:
  void buildWorkspace();

private:
  Q_DISABLE_COPY(pqInfoFusionWorkspaceActions)
};

#endif
