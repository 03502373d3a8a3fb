"""The thesis's five-view fusion workspace (figure 3.8), for the GUI and for pvpython.

    left column     middle           right column
    A (slice)       fused 3D view    measure map of A (slice)
    B (slice)                        measure map of B (slice)

All five views show the InformationFusion output, which carries A, B (resampled onto A's
grid) and the measure maps on one grid, so one slice index means the same voxels in every
view. Cameras are linked (AddCameraLink) and the four slice representations share their
Slice property (a vtkSMPropertyLink), so the same part of the model shows everywhere; the
slices start at the volume's middle.

Each view is titled at its top (a Text source, "InfoFusion title <key>"): "A: <array>",
"B: <array>", "Fused (<strategy>)" and the two maps' names. The maps' colour legends lie
flat along the bottom of their views, with one decimal on their labels; the common camera
is zoomed so that the image fills the middle IMAGE_FRACTION of each view's height, leaving
the top to the title and the bottom to the legend, at any view size.

    from paraview.simple import *
    LoadPlugin(".../plugins/InfoFusion/InfoFusion.so", ns=globals())
    import sys; sys.path.insert(0, ".../plugins/InfoFusionWorkspace/python")
    import infofusion_workspace
    ws = infofusion_workspace.build_workspace(ct, mr)          # or fusion=an InformationFusion

The InfoFusion toolbar button of the InfoFusionWorkspace plugin calls
build_workspace_from_selection().
"""
import os

from paraview import servermanager, simple

PRESET = "InfoFusion Blue to Red"
FUSION_VOLUME = "Fusion Volume"
LAYOUT_NAME = "InfoFusion Workspace"
CAMERA_LINK = "InfoFusionWorkspaceCamera"
SLICE_LINK = "InfoFusionWorkspaceSlice"

# Cells of a vtkSMViewLayoutProxy: a split of cell i makes cells 2i+1 and 2i+2.
CELL_A, CELL_B, CELL_FUSED, CELL_MAP_A, CELL_MAP_B = 3, 4, 5, 13, 14
KEYS = ("A", "B", "fused", "map_A", "map_B")

# The image's share of a view's height (parallel projection: the same share at any view
# size); the margins above and below, 22 % of the height each, hold the title and the
# legend (about 48 pixels: enough in views from 220 pixels tall).
IMAGE_FRACTION = 0.56
TITLE_FONT_SIZE = 14
LEGEND = {  # the measure maps' colour legends (ScalarBarWidgetRepresentation properties)
    "Orientation": "Horizontal",
    "WindowLocation": "Lower Center",
    "ScalarBarLength": 0.5,
    "ScalarBarThickness": 8,
    "TitleFontSize": 12,
    "LabelFontSize": 11,
    "AutomaticLabelFormat": 1,
    "AddRangeLabels": 1,
    "RangeLabelFormat": "%.1f",   # "0.0" and "1.0", not ParaView's "0.0e+00" / "1.0e+00"
    "DrawTickMarks": 1,
}


class Workspace:
    """What build_workspace made: the layout, its five views, the fusion and the links."""

    def __init__(self, layout, views, representations, fusion, measure, camera_links, slice_link,
                 titles=None, legends=None):
        self.layout = layout
        self.views = views                     # keys: "A", "B", "fused", "map_A", "map_B"
        self.representations = representations  # same keys
        self.fusion = fusion
        self.measure = measure                 # "CE", "MI", "ER" or "EE"
        self.camera_links = camera_links       # names registered with the proxy manager
        self.slice_link = slice_link
        self.titles = titles or {}             # same keys: the Text sources of the titles
        self.legends = legends or {}           # "map_A", "map_B": their scalar bars

    @property
    def fused_representation_type(self):
        return self.representations["fused"].GetProperty("Representation").GetData()


def _numbered(name, number, separator=""):
    """name for the first workspace, then name2, name3 ... (or "name 2" with a space)."""
    return name if number == 1 else f"{name}{separator}{number}"


def _fusion_proxy_available():
    pxm = servermanager.ProxyManager().SMProxyManager    # this session's
    return pxm.HasDefinition("filters", "InformationFusion")


def _ensure_fusion_plugin():
    """The workspace needs InfoFusion's filters; load the plugin beside this one if needed."""
    if not _fusion_proxy_available():
        here = os.path.dirname(os.path.abspath(__file__))
        candidate = os.path.normpath(os.path.join(here, "..", "..", "InfoFusion", "InfoFusion.so"))
        if not os.path.exists(candidate):
            raise RuntimeError("InfoFusion workspace: the InfoFusion plugin is not loaded "
                               f"and {candidate} does not exist; load InfoFusion.so first")
        simple.LoadPlugin(candidate, ns=simple.__dict__)
    if not hasattr(simple, "InformationFusion"):
        # Plugins loaded by the GUI do not always add their constructors to paraview.simple.
        servermanager.updateModules()
        simple._add_functions(simple.__dict__)


def _source_proxy(value):
    """A pipeline proxy (OutputPort(p, i) is a Proxy too, with Port = i), or an error."""
    if value is not None and not isinstance(value, servermanager.Proxy):
        raise RuntimeError(f"InfoFusion workspace: {value!r} is not a pipeline source")
    return value


def _is_fusion(proxy):
    proxy = _source_proxy(proxy)
    return proxy is not None and proxy.SMProxy.GetXMLName() == "InformationFusion" \
        and proxy.SMProxy.GetXMLGroup() == "filters"


def _field_string(info, name):
    array = info.GetFieldDataInformation().GetArrayInformation(name)
    if array is None or array.GetNumberOfStringValues() < 1:
        return None
    return array.GetStringValue(0)


def _point_arrays(proxy):
    info = proxy.GetDataInformation().DataInformation.GetPointDataInformation()
    return [info.GetArrayInformation(i).GetName() for i in range(info.GetNumberOfArrays())]


def _measure_of(arrays):
    """The measure whose normalized maps the fusion output carries (the strategy's)."""
    for measure in ("CE", "MI", "ER", "EE", "I2", "I3"):
        if f"{measure}_A_Normalized" in arrays and f"{measure}_B_Normalized" in arrays:
            return measure
    raise RuntimeError("InfoFusion workspace: the fusion output has no <M>_A_Normalized / "
                       f"<M>_B_Normalized maps; its point arrays are {arrays}")


def _grey_lut(name, low, high):
    lut = simple.GetColorTransferFunction(name)
    lut.ApplyPreset("Grayscale", True)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(low, high)
    return lut


def _slice_view(name):
    view = simple.CreateView("RenderView", registrationName=name)
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.OrientationAxesVisibility = 0
    return view


def _show_slice(fusion, view, array, middle):
    rep = simple.Show(fusion, view)
    rep.SetRepresentationType("Slice")
    rep.SliceMode = "XY Plane"
    rep.Slice = middle
    simple.ColorBy(rep, ("POINTS", array))
    return rep


def _show_title(view, text, name):
    """The view's title, centred at its top: a Text source shown in that view only."""
    source = simple.Text(registrationName=name, Text=text)
    rep = simple.Show(source, view)
    rep.WindowLocation = "Upper Center"
    rep.FontSize = TITLE_FONT_SIZE
    rep.Justification = "Center"
    return source


def _style_legend(rep, view):
    """A measure map's colour legend: flat along the view's bottom, below the image."""
    rep.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(rep.LookupTable, view)
    for name, value in LEGEND.items():
        setattr(bar, name, value)
    bar.Title = rep.ColorArrayName[1]
    bar.ComponentTitle = ""
    return bar


def _frame_camera(views, bounds):
    """One camera for all views (they are linked): looking down z at the volume's centre,
    zoomed so that the larger of its x and y extents fills IMAGE_FRACTION of a view's
    height. (The views' sizes are not known for sure while the layout is being built; the
    workspace's views are no narrower than 0.7 of their height, so the image fits their
    width too.)"""
    centre = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    half = max(0.5 * (bounds[1] - bounds[0]), 0.5 * (bounds[3] - bounds[2]), 1e-6)
    distance = 4.0 * max(half, 0.5 * (bounds[5] - bounds[4]))
    for view in views:
        view.CameraFocalPoint = centre
        view.CameraPosition = [centre[0], centre[1], centre[2] + distance]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.CameraParallelScale = half / IMAGE_FRACTION


def _show_fused(fusion, view, name_a, name_b, range_a, range_b):
    """Fusion Volume (SPEC 8, both models with their own TFs) where the plugin has it."""
    rep = simple.Show(fusion, view)
    available = list(rep.GetProperty("Representation").Available)
    if FUSION_VOLUME in available:
        rep.SetRepresentationType(FUSION_VOLUME)
        simple.ColorBy(rep, ("POINTS", name_a))
        lut_a = _grey_lut(name_a, *range_a)
        lut_b = _grey_lut(name_b, *range_b)
        rep.LookupTable = lut_a
        rep.ScalarOpacityFunction = simple.GetOpacityTransferFunction(name_a)
        rep.LookupTableB = lut_b
        rep.ScalarOpacityFunctionB = simple.GetOpacityTransferFunction(name_b)
        for name, (low, high) in ((name_a, range_a), (name_b, range_b)):
            simple.GetOpacityTransferFunction(name).RescaleTransferFunction(low, high)
        rep.FusionColorMode = "Red-Green"   # the thesis's 3D figures: A red, B green
    else:
        # Without the fused mapper: ParaView's volume of the chosen intensities.
        rep.SetRepresentationType("Volume")
        simple.ColorBy(rep, ("POINTS", "Fused"))
        _grey_lut("Fused", 0.0, 1.0)
        simple.GetOpacityTransferFunction("Fused").RescaleTransferFunction(0.0, 1.0)
    return rep


def build_workspace(a=None, b=None, fusion=None, strategy=None, layout_name=LAYOUT_NAME):
    """Builds the five-view layout for models a and b, or for an existing InformationFusion.

    With only a and b, an InformationFusion(InputA=a, InputB=b) is created (strategy optional).
    Returns a Workspace. Raises RuntimeError with a reason on bad input.
    """
    _ensure_fusion_plugin()
    if fusion is not None:
        if not _is_fusion(fusion):
            raise RuntimeError("InfoFusion workspace: 'fusion' is not an InformationFusion filter")
        fusion = _source_proxy(fusion)
        a = a if a is not None else fusion.InputA
        b = b if b is not None else fusion.InputB
    if a is None or b is None:
        raise RuntimeError("InfoFusion workspace: give two volumes A and B, or an InformationFusion")
    if _is_fusion(a) or _is_fusion(b):
        raise RuntimeError("InfoFusion workspace: A and B must be the input volumes, "
                           "not InformationFusion filters (pass fusion=... instead)")
    if fusion is None:
        fusion = simple.InformationFusion(InputA=a, InputB=b)
    if strategy is not None:
        fusion.Strategy = strategy
    # The workspace shows the strategy's normalized maps, which the output carries only
    # when asked (AUTO, raw strategies): 'All' adds them.
    fusion.OutputMeasureMaps = "All"
    fusion.UpdatePipeline()

    info = fusion.GetDataInformation().DataInformation
    if info.GetNumberOfPoints() == 0:
        raise RuntimeError("InfoFusion workspace: the fusion produced no output "
                           "(see its error messages)")
    arrays = _point_arrays(fusion)
    name_a, name_b = _field_string(info, "ArrayA"), _field_string(info, "ArrayB")
    for name in (name_a, name_b):
        if not name or name not in arrays:
            raise RuntimeError(f"InfoFusion workspace: the fusion output lacks model array "
                               f"{name!r}; its point arrays are {arrays}")
    measure = _measure_of(arrays)
    strategy_info = info.GetFieldDataInformation().GetArrayInformation("Strategy")
    strategy_used = (strategy_info.GetStringValue(0)
                     if strategy_info is not None and strategy_info.GetNumberOfStringValues() > 0
                     else fusion.GetProperty("Strategy").GetData())
    extent = info.GetExtent()
    # Slice counts from the first slice along the slice axis (z for "XY Plane").
    middle = (extent[5] - extent[4]) // 2
    range_a = fusion.PointData[name_a].GetRange()
    range_b = fusion.PointData[name_b].GetRange()

    # Each workspace gets its own layout and link names; reusing a link name would unlink
    # an earlier workspace (AddCameraLink removes a link of the same name).
    pxm = servermanager.ProxyManager()
    links = {pxm.GetLinkName(i) for i in range(pxm.GetNumberOfLinks())}
    layouts = {name for name, _ in simple.GetLayouts().keys()}
    number = 1
    while _numbered(SLICE_LINK, number) in links or _numbered(layout_name, number, " ") in layouts:
        number += 1
    layout = simple.CreateLayout(_numbered(layout_name, number, " "))
    left = layout.SplitHorizontal(0, 0.3)          # cells 1 (left) and 2
    layout.SplitHorizontal(left + 1, 0.57)         # cells 5 (middle) and 6 (right)
    layout.SplitVertical(left, 0.5)                # cells 3 (A) and 4 (B)
    layout.SplitVertical(CELL_FUSED + 1, 0.5)      # cells 13 (map A) and 14 (map B)

    views, reps = {}, {}
    views["A"] = _slice_view("InfoFusion A")
    reps["A"] = _show_slice(fusion, views["A"], name_a, middle)
    _grey_lut(name_a, *range_a)
    views["B"] = _slice_view("InfoFusion B")
    reps["B"] = _show_slice(fusion, views["B"], name_b, middle)
    _grey_lut(name_b, *range_b)

    views["fused"] = simple.CreateView("RenderView", registrationName="InfoFusion fused")
    views["fused"].CameraParallelProjection = 1   # zoom then agrees with the slice views
    views["fused"].OrientationAxesVisibility = 1
    reps["fused"] = _show_fused(fusion, views["fused"], name_a, name_b, range_a, range_b)

    for key, model in (("map_A", "A"), ("map_B", "B")):
        array = f"{measure}_{model}_Normalized"
        views[key] = _slice_view(f"InfoFusion {array}")
        reps[key] = _show_slice(fusion, views[key], array, middle)
        lut = simple.GetColorTransferFunction(array)
        if not lut.ApplyPreset(PRESET, True):
            raise RuntimeError(f"InfoFusion workspace: preset {PRESET!r} is not registered")
        lut.AutomaticRescaleRangeMode = "Never"
        lut.RescaleTransferFunction(0.0, 1.0)   # normalized maps: blue 0, red 1 (SPEC 7)

    legends = {}
    for key in ("map_A", "map_B"):
        legends[key] = _style_legend(reps[key], views[key])

    text = {"A": f"A: {name_a}", "B": f"B: {name_b}", "fused": f"Fused ({strategy_used})",
            "map_A": f"{measure}_A_Normalized", "map_B": f"{measure}_B_Normalized"}
    titles = {}
    for key in KEYS:
        titles[key] = _show_title(views[key], text[key],
                                  _numbered(f"InfoFusion title {key}", number, " "))

    for key, cell in (("A", CELL_A), ("B", CELL_B), ("fused", CELL_FUSED),
                      ("map_A", CELL_MAP_A), ("map_B", CELL_MAP_B)):
        if not layout.AssignView(cell, views[key]):
            raise RuntimeError(f"InfoFusion workspace: could not place view {key} in cell {cell}")

    for view in views.values():
        view.ResetCamera(False)
    # One camera for all five: the fused view is the hub of four two-way links.
    camera_links = []
    for key in ("A", "B", "map_A", "map_B"):
        name = f"{_numbered(CAMERA_LINK, number)}.{key}"
        simple.AddCameraLink(views["fused"], views[key], name)
        camera_links.append(name)
    slice_link = servermanager.vtkSMPropertyLink()
    for key in ("A", "B", "map_A", "map_B"):
        slice_link.AddLinkedProperty(reps[key].SMProxy, "Slice", servermanager.vtkSMLink.INPUT)
        slice_link.AddLinkedProperty(reps[key].SMProxy, "Slice", servermanager.vtkSMLink.OUTPUT)
    pxm.RegisterLink(_numbered(SLICE_LINK, number), slice_link)

    simple.SetActiveSource(fusion)
    simple.SetActiveView(views["fused"])
    for view in views.values():
        simple.Render(view)   # a session's first render resets its camera: frame after it
    _frame_camera(list(views.values()), info.GetBounds())
    for key in ("A", "B", "map_A", "map_B"):
        reps[key].Slice = middle
    for view in views.values():
        simple.Render(view)
    return Workspace(layout, views, reps, fusion, measure, camera_links, _numbered(SLICE_LINK, number),
                     titles, legends)


def _selected_sources():
    model = servermanager.ProxyManager().GetSelectionModel("ActiveSources")
    proxies = []
    if model is not None:
        for i in range(model.GetNumberOfSelectedProxies()):
            proxy = servermanager._getPyProxy(model.GetSelectedProxy(i))
            if proxy is not None and proxy not in proxies:
                proxies.append(proxy)
    return proxies


def build_workspace_from_selection():
    """The toolbar button: two selected volumes (A first), or one selected InformationFusion."""
    selected = _selected_sources()
    if len(selected) == 1 and _is_fusion(selected[0]):
        return build_workspace(fusion=selected[0])
    if len(selected) == 2:
        return build_workspace(selected[0], selected[1])
    raise RuntimeError("InfoFusion workspace: select two volumes (A first, then B) or one "
                       f"Information Fusion filter in the Pipeline Browser ({len(selected)} selected)")
