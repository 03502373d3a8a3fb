"""Imported by the GUI's Python shell during first_hour.xml (run_first_hour_test.py puts
this folder on PYTHONPATH): snap(step) records what the GUI holds after a step (sources,
the fusion's inputs, representation, B's colour map, cropping, the Fused array's
statistics) and captures the screen: `xwd -root`, each shown dialog with `xwd -id`, and
`xwininfo` for the windows' names, places and map states. Under Xvfb no window manager
keeps a dialog above its main window, so run_first_hour_test.py lays each shown dialog's
own capture over the screen's. The output folder is INFOFUSION_FIRST_HOUR_OUTPUT."""
import json
import os
import subprocess
import traceback

import screen
from paraview import servermanager
from paraview.simple import (GetActiveView, GetColorTransferFunction, GetDisplayProperties,
                             GetSettingsProxy, GetSources)

OUTPUT = os.environ["INFOFUSION_FIRST_HOUR_OUTPUT"]
MAIN_WINDOW = "ParaView 5"


def _points(tf, name):
    prop = tf.GetProperty(name) if tf is not None else None
    return [float(x) for x in prop] if prop is not None else None


def _array_statistics(proxy, name):
    """Count, range, sum and sum of squares of a point array of proxy's output, read from
    the (builtin session's) VTK object itself."""
    from vtkmodules.util import numpy_support

    image = proxy.GetClientSideObject().GetOutputDataObject(0)
    array = image.GetPointData().GetArray(name)
    if array is None:
        return None
    values = numpy_support.vtk_to_numpy(array).astype("float64")
    return {"count": int(values.size), "min": float(values.min()), "max": float(values.max()),
            "sum": float(values.sum()), "sum2": float((values * values).sum()),
            "type": array.GetDataTypeAsString(), "dimensions": list(image.GetDimensions()),
            "bounds": list(image.GetBounds())}


def _fusion_state(proxy, view, pxm):
    fusion = {"inputs": [pxm.GetProxyName("sources", proxy.InputA),
                         pxm.GetProxyName("sources", proxy.InputB)],
              "strategy": str(proxy.Strategy)}
    info = proxy.GetDataInformation().DataInformation
    fusion["points"] = info.GetNumberOfPoints()
    field = info.GetFieldDataInformation()
    for key in ("ArrayA", "ArrayB"):
        array = field.GetArrayInformation(key)
        fusion[key] = array.GetStringValue(0) if array is not None else None
    if view is None:
        return fusion
    rep = GetDisplayProperties(proxy, view)
    fusion["visible"] = int(rep.Visibility)
    fusion["representation"] = rep.GetProperty("Representation").GetData()
    fusion["color"] = list(rep.ColorArrayName)
    lut_b = rep.LookupTableB
    fusion["lut_b"] = pxm.GetProxyName("lookup_tables", lut_b.SMProxy) if lut_b else None
    fusion["lut_b_rgb"] = _points(lut_b, "RGBPoints")
    fusion["lut_b_is_per_array"] = bool(
        lut_b is not None and fusion["ArrayB"]
        and lut_b.SMProxy is GetColorTransferFunction(fusion["ArrayB"]).SMProxy)
    fusion["sof_b"] = rep.ScalarOpacityFunctionB is not None
    fusion["use_cropping"] = int(rep.UseCropping)
    fusion["cropping_origin"] = list(rep.CroppingOrigin)
    fusion["cropping_scale"] = list(rep.CroppingScale)
    return fusion


def _state(statistics):
    state = {}
    pxm = servermanager.ProxyManager()
    sources = {pxm.GetProxyName("sources", p.SMProxy): p for p in GetSources().values()}
    state["sources"] = {name: proxy.GetXMLName() for name, proxy in sources.items()}
    view = GetActiveView()
    if view is not None:
        state["view_size"] = list(view.ViewSize)
        palette = GetSettingsProxy("ColorPalette")
        if int(view.UseColorPaletteForBackground) and palette is not None:
            state["background"] = list(palette.Background)
        else:
            state["background"] = list(view.Background)
    for name, proxy in sources.items():
        if proxy.GetXMLName() == "InformationFusion":
            fusion = _fusion_state(proxy, view, pxm)
            if statistics:
                fusion["fused"] = _array_statistics(proxy, "Fused")
            state.setdefault("fusions", {})[name] = fusion
    return state


def _map_state(window_id):
    info = subprocess.run(["xwininfo", "-id", window_id], timeout=60, capture_output=True,
                          text=True).stdout
    for line in info.splitlines():
        if "Map State:" in line:
            return line.split(":", 1)[1].strip()
    return "?"


def snap(step, statistics=False):
    """Records the GUI's state after `step` in <step>.json and captures the screen as
    <step>.xwd, each shown dialog as <step>.<window id>.xwd."""
    report = {"step": step}
    try:
        report.update(_state(statistics or step.endswith("saved")))
    except Exception:
        report["error"] = traceback.format_exc()
    try:
        subprocess.run(["xwd", "-root", "-silent", "-out", os.path.join(OUTPUT, step + ".xwd")],
                       check=True, timeout=60)
        tree = subprocess.run(["xwininfo", "-root", "-tree"], check=True, timeout=60,
                              capture_output=True, text=True).stdout
        windows = screen.top_level_windows(tree)
        for window in windows:
            window["map_state"] = _map_state(window["id"])
            if window["map_state"] == "IsViewable" and window["width"] > 20 and \
                    window["height"] > 20 and not window["name"].startswith(MAIN_WINDOW):
                window["capture"] = f"{step}.{window['id']}.xwd"
                subprocess.run(["xwd", "-id", window["id"], "-silent", "-out",
                                os.path.join(OUTPUT, window["capture"])], check=True, timeout=60)
        report["windows"] = windows
    except Exception:
        report["capture_error"] = traceback.format_exc()
    text = json.dumps(report, indent=1, default=str)
    with open(os.path.join(OUTPUT, step + ".json"), "w") as f:
        f.write(text)
