"""The five-view workspace looks right (issue 12, item 4), on the phantom: every view is
titled at its top ("A: CT", "B: MR_T1", "Fused (<strategy>)", the two maps' names), the
measure maps' colour legends lie flat at the bottom of their views with one-decimal labels,
and, in the rendered layout at 1200 x 600 and at 960 x 480 (maps 240 pixels tall), each title and legend is drawn inside its view,
whole, and off the image (the pixels each one adds lie in rows the image does not
occupy); the four slice views start at the volume's middle slice."""
import os
import sys

import numpy as np

from infofusion_images import read_png
from infofusion_testing import Checker, load_plugin, parse_args

args = parse_args()
sys.path.insert(0, os.path.join(os.path.dirname(args.plugin), "..", "InfoFusionWorkspace", "python"))
simple = load_plugin(args, globals())
import infofusion_workspace as workspace  # noqa: E402
from paraview import servermanager  # noqa: E402

check = Checker()
SLICE_KEYS = ("A", "B", "map_A", "map_B")

phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48], Spacing=[3.0, 3.0, 3.0])  # noqa: F821
ws = workspace.build_workspace(simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1),
                               strategy="NMCE")
ws.layout.SetSize(1200, 600)
for view in ws.views.values():
    simple.Render(view)

# Titles: the Text sources' text, each shown in its own view only, at the top.
wanted = {"A": "A: CT", "B": "B: MR_T1", "fused": "Fused (NMCE)",
          "map_A": "CE_A_Normalized", "map_B": "CE_B_Normalized"}
check.check(set(ws.titles) == set(wanted), f"a title for each view: {sorted(ws.titles)}")
for key, text in wanted.items():
    source = ws.titles.get(key)
    check.check(source is not None and source.Text == text,
                f"view {key} is titled {source.Text if source else None!r}, not {text!r}")
    if source is None:
        continue
    for other, view in ws.views.items():
        rep = servermanager.GetRepresentation(source, view)   # (does not create one)
        shown = rep is not None and rep.Visibility == 1
        check.check(shown == (other == key), f"the title of {key} is {'' if shown else 'not '}shown in {other}")
    rep = servermanager.GetRepresentation(source, ws.views[key])
    check.check(rep is not None and rep.WindowLocation == "Upper Center", f"{key}'s title sits at the top centre")

# Legends: the maps', flat along the bottom, labelled 0.0 ... 1.0 (not 1.0e+00).
check.check(set(ws.legends) == {"map_A", "map_B"}, f"legends for the two maps: {sorted(ws.legends)}")
for key, bar in ws.legends.items():
    array = ws.representations[key].ColorArrayName[1]
    check.check(bar.Visibility == 1 and bar.Title == array,
                f"{key}'s legend is shown, titled {bar.Title!r} ({array})")
    check.check(bar.Orientation == "Horizontal" and bar.WindowLocation == "Lower Center",
                f"{key}'s legend: {bar.Orientation}, {bar.WindowLocation}")
    labels = [bar.RangeLabelFormat % value for value in (0.0, 1.0)]
    check.check(labels == ["0.0", "1.0"], f"{key}'s range labels read {labels}")
    check.check(bar.TitleFontSize <= 14 and bar.LabelFontSize <= 14,
                f"{key}'s legend fonts: title {bar.TitleFontSize}, labels {bar.LabelFontSize}")


def shown_legends(view):
    return [r for r in view.Representations
            if r.SMProxy.GetXMLName() == "ScalarBarWidgetRepresentation" and r.Visibility == 1]


for key, view in ws.views.items():
    legends = shown_legends(view)
    want = [ws.legends[key].SMProxy] if key in ws.legends else []
    check.check([r.SMProxy for r in legends] == want, f"view {key} shows {len(legends)} colour legends, "
                f"not {len(want)}")

# Middle slices.
extent = ws.fusion.GetDataInformation().GetExtent()
middle = (extent[5] - extent[4]) // 2
slices = {key: ws.representations[key].Slice for key in SLICE_KEYS}
check.check(all(value == middle for value in slices.values()),
            f"the slice views start at the middle slice {middle}: {slices}")
check.check(all(ws.representations[key].SliceMode == "XY Plane" for key in SLICE_KEYS), "axial slices")


# Pixels: each view saved at its size in the layout, with and without its title / legend.
def shot(key, name):
    view = ws.views[key]
    path = os.path.join(args.output, f"{key}_{name}.png")
    simple.Render(view)
    simple.SaveScreenshot(path, view, ImageResolution=list(view.ViewSize), TransparentBackground=0)
    return read_png(path).astype(int)


def rows_and_columns(mask):
    rows, columns = np.where(mask)
    return (rows.min(), rows.max(), columns.min(), columns.max()) if len(rows) else None


def differs(a, b):
    return np.abs(a - b).max(axis=-1) > 16


def check_pixels(size):
    ws.layout.SetSize(*size)
    label = f"{size[0]}x{size[1]}"
    for key in ws.views:
        view = ws.views[key]
        data_rep = ws.representations[key]
        title_rep = servermanager.GetRepresentation(ws.titles[key], view)
        bar = ws.legends.get(key)

        def parts(data, title, legend, name):
            data_rep.Visibility = int(data)
            title_rep.Visibility = int(title)
            if bar is not None:
                bar.Visibility = int(legend)
            return shot(key, f"{label}_{name}")

        empty = parts(False, False, False, "empty")
        image = rows_and_columns(differs(parts(True, False, False, "image"), empty))
        title = rows_and_columns(differs(parts(False, True, False, "title"), empty))
        legend = rows_and_columns(differs(parts(False, False, True, "legend"), empty)) if bar else None
        full = parts(True, True, True, "full")
        height, width = full.shape[:2]
        print(f"{label} {key}: {width}x{height}, rows/columns of the image {image}, title {title}, legend {legend}")
        check.check(image is not None and title is not None, f"view {key} draws its image and its title")
        if image is None or title is None:
            continue
        check.check(title[1] < image[0], f"{key}'s title (rows {title[0]}-{title[1]}) is above the image "
                    f"(from row {image[0]})")
        check.check(title[0] > 0 and title[2] > 0 and title[3] < width - 1,
                    f"{key}'s title is whole inside its view (rows from {title[0]}, columns {title[2]}-{title[3]})")
        if bar is not None:
            check.check(legend is not None, f"{key}'s legend is drawn")
            if legend is not None:
                check.check(legend[0] > image[1], f"{key}'s legend (rows {legend[0]}-{legend[1]}) is below the "
                            f"image (to row {image[1]})")
                check.check(legend[1] < height - 1 and legend[2] > 0 and legend[3] < width - 1,
                            f"{key}'s legend is whole inside its view (rows to {legend[1]}, columns "
                            f"{legend[2]}-{legend[3]} of {width})")
                check.check(legend[3] - legend[2] > 0.3 * width, f"{key}'s legend is wide enough to read "
                            f"({legend[3] - legend[2]} of {width} columns)")
                check.check(legend[1] - legend[0] >= 20, f"{key}'s legend has room for its labels and title "
                            f"({legend[1] - legend[0] + 1} rows)")



for size in ([1200, 600], [960, 480]):
    check_pixels(size)

simple.SaveScreenshot(os.path.join(args.output, "workspace.png"), ws.layout, ImageResolution=[1200, 600])
# pvpython crashes in its exit-time teardown after rendering unless the session is closed.
simple.Disconnect()
check.close()
