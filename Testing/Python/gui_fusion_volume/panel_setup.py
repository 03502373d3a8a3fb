# Run by the real `paraview` at start-up (--script): the phantom's fusion shown as ParaView
# shows it (Outline), active, so that panel_events.xml can pick "Fusion Volume" in the
# representation toolbar as a user would. The output folder comes from the environment.
import os

from infofusion_gui import record_setup
from paraview.simple import *  # noqa: F401,F403


def setup(view, report):
    phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48], Spacing=[3.0, 3.0, 3.0])  # noqa: F405
    fusion = InformationFusion(InputA=OutputPort(phantom, 0), InputB=OutputPort(phantom, 1))  # noqa: F405
    RenameSource("Fusion", fusion)
    rep = Show(fusion, view)
    report["representation"] = rep.GetProperty("Representation").GetData()
    report["color"] = list(rep.ColorArrayName)
    return fusion


record_setup(os.path.join(os.environ["INFOFUSION_PANEL_OUTPUT"], "panel_setup.json"), setup)
