# Run by the real `paraview` at start-up (--script), after --plugins loaded InfoFusion and
# InfoFusionWorkspace: opens the stroke pair, fuses it and shows the fused volume in the
# active view, then selects the fusion so the toolbar button (clicked by gui_workspace.xml)
# builds the workspace for it. Parameters come from the environment (run_gui_test.py).
import os

from infofusion_gui import record_setup
from paraview.simple import *  # noqa: F401,F403


def setup(view, report):
    data = os.environ["INFOFUSION_GUI_DATA"]
    t1 = OpenDataFile(os.path.join(data, "stroke_T1.nii.gz"))
    flair = OpenDataFile(os.path.join(data, "stroke_FLAIR.nii.gz"))
    RenameSource("stroke_T1", t1)
    RenameSource("stroke_FLAIR", flair)
    fusion = InformationFusion(InputA=t1, InputB=flair)  # noqa: F405
    fusion.Strategy = "MILTT"
    rep = Show(fusion, view)
    report["available"] = list(rep.GetProperty("Representation").Available)
    # The plugin's fused volume (SPEC 8), A (T1) red and B (FLAIR) green.
    rep.SetRepresentationType("Fusion Volume")
    ColorBy(rep, ("POINTS", "stroke_T1"))
    rep.LookupTableB = GetColorTransferFunction("stroke_FLAIR")
    rep.ScalarOpacityFunctionB = GetOpacityTransferFunction("stroke_FLAIR")
    rep.FusionColorMode = "Red-Green"
    report["fused_representation"] = rep.GetProperty("Representation").GetData()
    return fusion


record_setup(os.path.join(os.environ["INFOFUSION_GUI_OUTPUT"], "gui_setup.json"), setup)
