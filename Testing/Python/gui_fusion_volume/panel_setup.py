# Run by the real `paraview` at start-up (--script): the phantom's fusion shown as ParaView
# shows it (Outline), active, so that panel_events.xml can pick "Fusion Volume" in the
# representation toolbar as a user would. The output folder comes from the environment.
import json
import os
import traceback

from paraview.simple import *  # noqa: F401,F403

output = os.environ["INFOFUSION_PANEL_OUTPUT"]
report = {"setup": False}
try:
    phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48], Spacing=[3.0, 3.0, 3.0])  # noqa: F405
    fusion = InformationFusion(InputA=OutputPort(phantom, 0), InputB=OutputPort(phantom, 1))  # noqa: F405
    RenameSource("Fusion", fusion)
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    rep = Show(fusion, view)
    report["representation"] = rep.GetProperty("Representation").GetData()
    report["color"] = list(rep.ColorArrayName)
    view.ResetCamera(False)
    Render(view)
    SetActiveSource(fusion)
    report["setup"] = True
except Exception:
    report["error"] = traceback.format_exc()
with open(os.path.join(output, "panel_setup.json"), "w") as f:
    json.dump(report, f, indent=1)
