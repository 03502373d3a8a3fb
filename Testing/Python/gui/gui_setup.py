# Run by the real `paraview` at start-up (--script), after --plugins loaded InfoFusion and
# InfoFusionWorkspace: opens the stroke pair, fuses it and shows the fused volume in the
# active view, then selects the fusion so the toolbar button (clicked by gui_workspace.xml)
# builds the workspace for it. Parameters come from the environment (run_gui_test.py).
import json
import os
import traceback

from paraview.simple import *  # noqa: F401,F403

output = os.environ["INFOFUSION_GUI_OUTPUT"]
report = {"setup": False}
try:
    data = os.environ["INFOFUSION_GUI_DATA"]
    t1 = OpenDataFile(os.path.join(data, "stroke_T1.nii.gz"))
    flair = OpenDataFile(os.path.join(data, "stroke_FLAIR.nii.gz"))
    RenameSource("stroke_T1", t1)
    RenameSource("stroke_FLAIR", flair)
    fusion = InformationFusion(InputA=t1, InputB=flair)  # noqa: F405
    fusion.Strategy = "MILTT"
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    rep = Show(fusion, view)
    available = list(rep.GetProperty("Representation").Available)
    report["available"] = available
    # The plugin's fused volume (SPEC 8), A (T1) red and B (FLAIR) green.
    rep.SetRepresentationType("Fusion Volume")
    ColorBy(rep, ("POINTS", "stroke_T1"))
    rep.LookupTableB = GetColorTransferFunction("stroke_FLAIR")
    rep.ScalarOpacityFunctionB = GetOpacityTransferFunction("stroke_FLAIR")
    rep.FusionColorMode = "Red-Green"
    report["fused_representation"] = rep.GetProperty("Representation").GetData()
    view.ResetCamera(False)
    Render(view)
    SetActiveSource(fusion)
    report["setup"] = True
except Exception:
    report["error"] = traceback.format_exc()
with open(os.path.join(output, "gui_setup.json"), "w") as f:
    json.dump(report, f, indent=1)
