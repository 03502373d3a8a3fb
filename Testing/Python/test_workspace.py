"""The five-view workspace (thesis figure 3.8) that the InfoFusion toolbar button builds,
built here from pvpython with the same module: five views in the figure's places, one
camera for all (moving any view moves the other four), one slice for the four slice
views, the measure maps in the "InfoFusion Blue to Red" preset, the fused view in
'Fusion Volume' where the plugin has it; and clear errors for bad input."""
import os
import sys

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOImage import vtkPNGReader

from infofusion_testing import Checker, load_plugin, parse_args, require_data

args = parse_args()
require_data(args, "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
sys.path.insert(0, os.path.join(os.path.dirname(args.plugin), "..", "InfoFusionWorkspace", "python"))
simple = load_plugin(args, globals())
import infofusion_workspace as workspace  # noqa: E402

check = Checker()
PRESET = "InfoFusion Blue to Red"

t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
ws = workspace.build_workspace(t1, flair, strategy="NMCE")

# Placement: A and B on the left, fused in the middle, the maps on the right.
views = simple.GetViewsInLayout(ws.layout)
check.check(len(views) == 5, f"the layout holds {len(views)} views, not 5")
where = {key: ws.layout.GetViewLocation(view) for key, view in ws.views.items()}
check.check(where == {"A": 3, "B": 4, "fused": 5, "map_A": 13, "map_B": 14}, f"cells {where}")
check.check(ws.layout.GetSplitDirection(0) == ws.layout.SMProxy.HORIZONTAL
            and ws.layout.GetSplitDirection(1) == ws.layout.SMProxy.VERTICAL
            and ws.layout.GetSplitDirection(6) == ws.layout.SMProxy.VERTICAL,
            "left and right columns are split top/bottom, the row left/middle/right")
check.check(ws.measure == "CE", f"NMCE shows CE maps, not {ws.measure}")

# The fused view shows the fusion in 'Fusion Volume' (SPEC 8), A red and B green.
rep = ws.representations["fused"]
check.check(ws.fused_representation_type == "Fusion Volume",
            f"the fused view uses {ws.fused_representation_type!r}, not 'Fusion Volume'")
check.check(rep.FusionColorMode == "Red-Green", f"the fused view's colour mode is {rep.FusionColorMode}")
check.check(rep.ColorArrayName[1] == "stroke_T1", f"the fused view is coloured by {rep.ColorArrayName[1]}")
check.check(rep.LookupTableB.SMProxy is simple.GetColorTransferFunction("stroke_FLAIR").SMProxy,
            "B's colour map is stroke_FLAIR's")
check.check(rep.Input.SMProxy is ws.fusion.SMProxy, "the fused view shows the fusion")

# The maps: the strategy's normalized arrays, coloured by the preset over [0, 1].
for key, model in (("map_A", "A"), ("map_B", "B")):
    r = ws.representations[key]
    name = f"CE_{model}_Normalized"
    check.check(r.ColorArrayName[1] == name, f"{key} is coloured by {r.ColorArrayName[1]}, not {name}")
    check.check(r.GetProperty("Representation").GetData() == "Slice", f"{key} is a slice")
    ctf = r.LookupTable.GetClientSideObject()
    for value, want in ((0.0, (0, 0, 1)), (0.5, (0, 1, 0)), (1.0, (1, 0, 0))):
        rgb = [0.0, 0.0, 0.0]
        ctf.GetColor(value, rgb)
        check.check(max(abs(x - y) for x, y in zip(rgb, want)) < 0.02,
                    f"{key}: colour at {value} is {rgb}, the preset's is {want}")
    reference = simple.GetColorTransferFunction("PresetReference")
    reference.ApplyPreset(PRESET, True)
    reference.RescaleTransferFunction(0.0, 1.0)
    check.check(np.allclose(list(r.LookupTable.RGBPoints), list(reference.RGBPoints)),
                f"{key}'s colour map is the {PRESET!r} preset over [0, 1]")
for key, name in (("A", "stroke_T1"), ("B", "stroke_FLAIR")):
    r = ws.representations[key]
    check.check(r.ColorArrayName[1] == name, f"view {key} shows {r.ColorArrayName[1]}, not {name}")

# The rendered workspace is not empty: each view draws data over its background.
ws.layout.SetSize(1200, 600)
path = os.path.join(args.output, "workspace.png")
simple.SaveScreenshot(path, ws.layout, ImageResolution=[1200, 600])
check.check(os.path.getsize(path) > 20000, f"the workspace screenshot has {os.path.getsize(path)} bytes")
for key, view in ws.views.items():
    view_path = os.path.join(args.output, f"view_{key}.png")
    simple.SaveScreenshot(view_path, view, ImageResolution=[300, 300])
    reader = vtkPNGReader()
    reader.SetFileName(view_path)
    reader.Update()
    pixels = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
    background = pixels[0]
    drawn = np.mean(np.any(np.abs(pixels - background) > 20, axis=1))
    check.check(drawn > 0.05, f"view {key} draws data on {drawn:.1%} of its pixels (> 5%)")

# Linked cameras: move each view in turn; the other four follow.
for moved in ("A", "map_B", "fused"):
    camera = ws.views[moved].GetActiveCamera()
    camera.Azimuth(25)
    camera.Elevation(10)
    camera.Zoom(1.3)
    simple.Render(ws.views[moved])
    position = np.array(ws.views[moved].CameraPosition)
    scale = ws.views[moved].CameraParallelScale
    for key, view in ws.views.items():
        check.check(np.allclose(view.CameraPosition, position, atol=1e-6)
                    and abs(view.CameraParallelScale - scale) < 1e-9,
                    f"moving view {moved} moves view {key}'s camera")

# Linked slices: one index for the four slice views; the middle slice to start with.
dims = ws.fusion.GetDataInformation().GetExtent()
check.check(all(ws.representations[k].Slice == (dims[5] - dims[4]) // 2 for k in ("A", "B", "map_A", "map_B")),
            "every slice view starts at the middle slice")
ws.representations["map_A"].Slice = 30
slices = [ws.representations[k].Slice for k in ("A", "B", "map_A", "map_B")]
check.check(slices == [30] * 4, f"setting map A's slice to 30 moves all four: {slices}")

# From the selection, as the toolbar button does: one InformationFusion, or two volumes.
simple.SetActiveSource(ws.fusion)
again = workspace.build_workspace_from_selection()
check.check(again.fusion.SMProxy is ws.fusion.SMProxy, "a selected fusion is reused, not duplicated")
selection = simple.servermanager.ProxyManager().GetSelectionModel("ActiveSources")
selection.Select(t1.SMProxy, selection.CLEAR_AND_SELECT)
selection.Select(flair.SMProxy, selection.SELECT)
pair = workspace.build_workspace_from_selection()
check.check(pair.fusion.InputA.SMProxy is t1.SMProxy and pair.fusion.InputB.SMProxy is flair.SMProxy,
            "two selected volumes become InputA and InputB, in selection order")
check.check(len(simple.GetLayouts()) >= 3, "each call builds its own layout")
check.check(len(set(ws.camera_links) | set(again.camera_links) | set(pair.camera_links)) == 12
            and len({ws.slice_link, again.slice_link, pair.slice_link}) == 3,
            "each workspace has links of its own")
before = np.array(pair.views["A"].CameraPosition)
ws.views["B"].GetActiveCamera().Azimuth(-40)
simple.Render(ws.views["B"])
check.check(np.allclose(ws.views["map_A"].CameraPosition, ws.views["B"].CameraPosition),
            "the first workspace stays linked after more were built")
check.check(np.allclose(pair.views["A"].CameraPosition, before),
            "another workspace's cameras do not follow")

# Bad input: a clear RuntimeError, never a crash.
for label, call in (("nothing selected", lambda: (selection.Clear(), workspace.build_workspace_from_selection())),
                    ("no B", lambda: workspace.build_workspace(t1, None)),
                    ("a fusion as A", lambda: workspace.build_workspace(ws.fusion, flair)),
                    ("a reader as the fusion", lambda: workspace.build_workspace(fusion=t1)),
                    ("not a proxy", lambda: workspace.build_workspace("stroke_T1", flair))):
    try:
        call()
        check.check(False, f"{label}: no error")
    except RuntimeError as error:
        check.check(str(error).startswith("InfoFusion workspace:"), f"{label}: {error}")
        print(f"{label}: {error}")
# pvpython crashes in its exit-time teardown after rendering unless the session is closed.
simple.Disconnect()
check.close()
