# Run in the GUI's Python shell by panel_events.xml, after "Fusion Volume" was picked in the
# representation toolbar and B's colour map editor was opened: records what the
# representation's proxies hold and saves the view, for run_panel_test.py to judge.
import json
import os
import traceback

from paraview.simple import *  # noqa: F401,F403

output = os.environ["INFOFUSION_PANEL_OUTPUT"]
report = {"check": False}
try:
    fusion = FindSource("Fusion")
    view = GetActiveView()
    rep = GetDisplayProperties(fusion, view)
    report["representation"] = rep.GetProperty("Representation").GetData()
    report["color"] = list(rep.ColorArrayName)
    names = {}
    info = fusion.GetDataInformation().DataInformation.GetFieldDataInformation()
    for key in ("ArrayA", "ArrayB"):
        names[key] = info.GetArrayInformation(key).GetStringValue(0)
    report["names"] = names
    report["lut_a_is_per_array"] = rep.LookupTable is not None and \
        rep.LookupTable.SMProxy is GetColorTransferFunction(names["ArrayA"]).SMProxy
    report["lut_b_is_per_array"] = rep.LookupTableB is not None and \
        rep.LookupTableB.SMProxy is GetColorTransferFunction(names["ArrayB"]).SMProxy
    report["sof_b_is_per_array"] = rep.ScalarOpacityFunctionB is not None and \
        rep.ScalarOpacityFunctionB.SMProxy is GetOpacityTransferFunction(names["ArrayB"]).SMProxy
    report["range_b"] = list(fusion.PointData[names["ArrayB"]].GetRange())
    points = list(rep.LookupTableB.RGBPoints) if rep.LookupTableB is not None else []
    report["lut_b_range"] = [points[0], points[-4]] if points else []
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    Render(view)
    path = os.path.join(output, "panel_view.png")
    SaveScreenshot(path, view, ImageResolution=[400, 400], TransparentBackground=0)
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    pixels = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3]
    report["drawn"] = float((pixels.max(axis=1) > 8).mean())
    report["check"] = True
except Exception:
    report["error"] = traceback.format_exc()
with open(os.path.join(output, "panel_check.json"), "w") as f:
    json.dump(report, f, indent=1)
