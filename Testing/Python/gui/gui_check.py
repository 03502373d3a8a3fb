# Typed into the GUI's Python shell by gui_workspace.xml after the toolbar button was
# clicked: records what the GUI holds (layouts, views, links, representations) and saves
# the fused view and the whole workspace as PNGs, for run_gui_test.py to judge.
import json
import os
import traceback

from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403

output = os.environ["INFOFUSION_GUI_OUTPUT"]
report = {"check": False}
try:
    layouts = GetLayouts()
    report["layouts"] = sorted(name for name, _ in layouts.keys())
    workspace = GetLayoutByName("InfoFusion Workspace")
    report["workspace"] = workspace is not None
    if workspace is not None:
        views = GetViewsInLayout(workspace)
        report["views"] = len(views)
        report["view_names"] = sorted(servermanager.ProxyManager().GetProxyName("views", v) for v in views)
        fused = FindViewOrCreate("InfoFusion fused", "RenderView")
        report["fused_representations"] = [
            rep.GetProperty("Representation").GetData() for rep in fused.Representations
            if rep.GetProperty("Representation") is not None and rep.Visibility]
        pxm = servermanager.ProxyManager()
        report["links"] = sorted(pxm.GetLinkName(i) for i in range(pxm.GetNumberOfLinks()))
        SaveScreenshot(os.path.join(output, "gui_fused_view.png"), fused, ImageResolution=[400, 400])
        # The view gui_setup.py filled, in the first layout.
        first = FindViewOrCreate("RenderView1", "RenderView")
        report["first_view_representations"] = [
            rep.GetProperty("Representation").GetData() for rep in first.Representations
            if rep.GetProperty("Representation") is not None and rep.Visibility]
        SaveScreenshot(os.path.join(output, "gui_first_view.png"), first, ImageResolution=[400, 400])
        SaveScreenshot(os.path.join(output, "gui_workspace.png"), workspace, ImageResolution=[1200, 600])
    second = GetLayoutByName("InfoFusion Workspace 2")
    report["second_workspace_views"] = len(GetViewsInLayout(second)) if second is not None else 0
    pair = FindSource("InformationFusion2")
    if pair is not None:
        pxm = servermanager.ProxyManager()
        report["second_fusion_inputs"] = [pxm.GetProxyName("sources", pair.InputA),
                                          pxm.GetProxyName("sources", pair.InputB)]
    report["sources"] = sorted(name for name, _ in GetSources().keys())
    report["check"] = True
except Exception:
    report["error"] = traceback.format_exc()
with open(os.path.join(output, "gui_check.json"), "w") as f:
    json.dump(report, f, indent=1)
