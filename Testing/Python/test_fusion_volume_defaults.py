"""'Fusion Volume' draws as soon as it is picked (issue 12, items 1 and 2): Show(fusion),
rep.SetRepresentationType('Fusion Volume') and nothing else gives a picture with both
models in it. Picking the type colours by A's array (the field data string ArrayA) with
ParaView's per-array transfer functions rescaled to A's range, and sets B's colour and
opacity transfer functions to ParaView's per-array ones for B's array (ArrayB), rescaled to
B's range and locked there, so that ParaView's automatic rescale (which would give them A's
range) leaves them alone. What the user set is kept: a colour array, a LookupTableB, a
locked range, a state file's properties. With the colour array cleared, the representation
still draws A, with its defaults. The panel groups (item 3) are checked at the proxy
level: the groups holding Shade, UseCropping and the cropping box show for 'Fusion
Volume', and B's transfer functions have their own group widget."""
import os

import numpy as np

from infofusion_fusion_volume import black_view, screenshot
from infofusion_images import difference, read_png
from infofusion_testing import Checker, MessageCapture, load_plugin, parse_args

args = parse_args()
simple = load_plugin(args, globals())
from paraview import servermanager  # noqa: E402

check = Checker()
SIZE = [300, 300]
FUSION_VOLUME = "Fusion Volume"

# The phantom at 3 mm: the same head as the default grid, quickly. The output's active
# scalars are "Fused", A is CT and B is MR_T1. The thesis's MILTT takes B in a third of the
# head, with B on the surface (AUTO, the default, takes B in 3 % of it, inside), so that
# B's share of the picture can be seen.
phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48], Spacing=[3.0, 3.0, 3.0])  # noqa: F821
fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                           InputB=simple.OutputPort(phantom, 1), Strategy="MILTT")
fusion.UpdatePipeline()
info = fusion.GetDataInformation().DataInformation
field = info.GetFieldDataInformation()
NAME_A = field.GetArrayInformation("ArrayA").GetStringValue(0)
NAME_B = field.GetArrayInformation("ArrayB").GetStringValue(0)
RANGE_A = fusion.PointData[NAME_A].GetRange()
RANGE_B = fusion.PointData[NAME_B].GetRange()
print(f"A = {NAME_A} {RANGE_A}, B = {NAME_B} {RANGE_B}, active scalars "
      f"{info.GetPointDataInformation().GetAttributeInformation(0).GetName()}")
check.check((NAME_A, NAME_B) == ("CT", "MR_T1"), f"the fusion's models are {NAME_A} and {NAME_B}")

view = black_view(simple, SIZE)


def shot(name):
    return read_png(screenshot(simple, view, args.output, name, SIZE))


def drawn(pixels):
    """Fraction of pixels that are not the black background."""
    return float((pixels.max(axis=-1) > 8).mean())


def x_range(tf, stride):
    """First and last x of a transfer function's control points (RGBPoints: 4 a point,
    Points: 4 a point)."""
    points = list(tf.RGBPoints if stride == "rgb" else tf.Points)
    return points[0], points[-4]


def close(a, b):
    return all(abs(x - y) <= 1e-6 * max(1.0, abs(y)) for x, y in zip(a, b))


# --- Picking the type, nothing else set ------------------------------------------------
rep = simple.Show(fusion, view)
check.check(rep.Representation != FUSION_VOLUME and rep.ColorArrayName[1] == "",
            f"Show draws {rep.Representation!r} coloured by {rep.ColorArrayName[1]!r} first")
rep.SetRepresentationType(FUSION_VOLUME)
simple.Render(view)   # ParaView's first render resets the camera to the data
picture = shot("picked")
print(f"picked: {100 * drawn(picture):.1f}% of the pixels drawn")
check.check(rep.Representation == FUSION_VOLUME, f"the type is {rep.Representation!r}")
check.check(list(rep.ColorArrayName) == ["POINTS", NAME_A],
            f"coloured by A's array: {list(rep.ColorArrayName)}")
check.check(drawn(picture) > 0.10, f"the picture is not empty ({100 * drawn(picture):.1f}% drawn)")

lut_a, sof_a = simple.GetColorTransferFunction(NAME_A), simple.GetOpacityTransferFunction(NAME_A)
lut_b, sof_b = simple.GetColorTransferFunction(NAME_B), simple.GetOpacityTransferFunction(NAME_B)
check.check(rep.LookupTable is not None and rep.LookupTable.SMProxy is lut_a.SMProxy,
            "A's colour map is ParaView's per-array one for A's array")
check.check(rep.ScalarOpacityFunction is not None and rep.ScalarOpacityFunction.SMProxy is sof_a.SMProxy,
            "A's opacity is ParaView's per-array one for A's array")
check.check(close(x_range(lut_a, "rgb"), RANGE_A) and close(x_range(sof_a, "pwf"), RANGE_A),
            f"A's transfer functions span A's range: {x_range(lut_a, 'rgb')}, {x_range(sof_a, 'pwf')}")
check.check(rep.LookupTableB is not None and rep.LookupTableB.SMProxy is lut_b.SMProxy,
            "LookupTableB is GetColorTransferFunction(B's array)")
check.check(rep.ScalarOpacityFunctionB is not None and rep.ScalarOpacityFunctionB.SMProxy is sof_b.SMProxy,
            "ScalarOpacityFunctionB is GetOpacityTransferFunction(B's array)")
check.check(close(x_range(lut_b, "rgb"), RANGE_B) and close(x_range(sof_b, "pwf"), RANGE_B),
            f"B's transfer functions span B's range {RANGE_B}: {x_range(lut_b, 'rgb')}, "
            f"{x_range(sof_b, 'pwf')}")
check.check(lut_b.AutomaticRescaleRangeMode == "Never", f"B's range is locked: {lut_b.AutomaticRescaleRangeMode}")

# Both models show with these defaults: in Red-Green A is red and B green (each with its own
# opacity function), and B's colour map recolours part of the picture.
rep.FusionColorMode = "Red-Green"
red_green = shot("picked_red_green").astype(int)
red = float((red_green[..., 0] > red_green[..., 1] + 30).mean())
green = float((red_green[..., 1] > red_green[..., 0] + 30).mean())
print(f"red-green: {100 * red:.1f}% red (A), {100 * green:.1f}% green (B)")
check.check(red > 0.01 and green > 0.01,
            f"both A (red, {100 * red:.1f}%) and B (green, {100 * green:.1f}%) show")
rep.FusionColorMode = "Transfer Functions"
saved_points = list(lut_b.RGBPoints)
lut_b.RGBPoints = [RANGE_B[0], 0.0, 1.0, 0.0, RANGE_B[1], 0.0, 1.0, 0.0]   # B all green
b_green = shot("picked_b_green").astype(int)
lut_b.RGBPoints = saved_points
recoloured = float((difference(picture, b_green.astype(np.uint8)) > 8).mean())
greener = float(((b_green[..., 1] - picture[..., 1].astype(int)) > 8).mean())
print(f"B's colour map recolours {100 * recoloured:.1f}% of the pixels "
      f"({100 * greener:.1f}% greener)")
check.check(greener > 0.02, f"B's colours appear: recolouring B's map turns {100 * greener:.1f}% green")
check.check(difference(shot("picked_again"), picture).max() <= 1, "restoring B's map restores the picture")

# ParaView's automatic rescale (what the GUI's Apply does in "Grow and update on 'Apply'")
# spans each transfer function over its users' colouring arrays; B's would grow to A's
# range, but it is locked. A's follows A.
manager = servermanager.vtkSMTransferFunctionManager()
manager.ResetAllTransferFunctionRangesUsingCurrentData(servermanager.ActiveConnection.Session.GetSessionProxyManager(), False)
check.check(close(x_range(lut_b, "rgb"), RANGE_B),
            f"after an automatic rescale B's map still spans B's range: {x_range(lut_b, 'rgb')}")
check.check(close(x_range(lut_a, "rgb"), RANGE_A),
            f"after an automatic rescale A's map spans A's range: {x_range(lut_a, 'rgb')}")

# --- The colour array cleared: A's defaults (a grey ramp, a linear opacity) --------------
simple.ColorBy(rep, None)
cleared = shot("no_colour_array")
print(f"no colour array: {100 * drawn(cleared):.1f}% drawn")
check.check(rep.ColorArrayName[1] == "", f"the colour array is cleared ({rep.ColorArrayName[1]!r})")
check.check(drawn(cleared) > 0.10, f"without a colour array A still draws ({100 * drawn(cleared):.1f}%)")
check.check(difference(cleared, picture).max() > 8, "A's defaults are not A's colour map")
simple.ColorBy(rep, ("POINTS", NAME_A))
check.check(difference(shot("colour_array_again"), picture).max() <= 1,
            "colouring by A again restores ParaView's transfer functions")

# --- What the user set is kept ---------------------------------------------------------
other = simple.GetColorTransferFunction("InfoFusionTestOtherB")
other.RGBPoints = [0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0]
rep.LookupTableB = other
rep.SetRepresentationType("Outline")
rep.SetRepresentationType(FUSION_VOLUME)
check.check(rep.LookupTableB.SMProxy is other.SMProxy, "a LookupTableB set by the user is kept")
rep.LookupTableB = None
rep.ScalarOpacityFunctionB = None
rep.SetRepresentationType("Outline")
rep.SetRepresentationType(FUSION_VOLUME)
check.check(rep.LookupTableB is not None and rep.LookupTableB.SMProxy is lut_b.SMProxy
            and rep.ScalarOpacityFunctionB.SMProxy is sof_b.SMProxy,
            "picking the type again sets B's unset transfer functions again")
with MessageCapture():
    simple.ColorBy(rep, ("POINTS", NAME_B))
    rep.SetRepresentationType("Outline")
    rep.SetRepresentationType(FUSION_VOLUME)
check.check(rep.ColorArrayName[1] == NAME_B, "a colour array the user chose is kept, as for 'Volume'")
simple.ColorBy(rep, ("POINTS", NAME_A))

# A second output whose B map the user locked at [0, 0.5] keeps that range.
second = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                           InputB=simple.OutputPort(phantom, 1), Strategy="NMCE")
second.UpdatePipeline()
lut_b.RescaleTransferFunction(0.0, 0.5)
sof_b.RescaleTransferFunction(0.0, 0.5)
simple.Hide(fusion, view)
rep2 = simple.Show(second, view)
rep2.SetRepresentationType(FUSION_VOLUME)
check.check(rep2.LookupTableB.SMProxy is lut_b.SMProxy and close(x_range(lut_b, "rgb"), (0.0, 0.5)),
            f"a locked B map keeps its range: {x_range(lut_b, 'rgb')}")
simple.Delete(rep2)
simple.Delete(second)
simple.Show(fusion, view)

# --- A state file: its properties, not the defaults ------------------------------------
# Saved with B's map unset and no colour array: loading gives the same, although the
# representation it creates is 'Fusion Volume' from the start.
rep.LookupTableB = None
rep.ScalarOpacityFunctionB = None
simple.ColorBy(rep, None)
state = os.path.join(args.output, "fusion_volume.pvsm")
simple.SaveState(state)
simple.ResetSession()
simple.LoadState(state)
loaded = [p for p in simple.GetSources().values() if p.SMProxy.GetXMLName() == "InformationFusion"]
rep = simple.GetDisplayProperties(loaded[0], simple.GetActiveView()) if loaded else None
check.check(rep is not None and rep.Representation == FUSION_VOLUME, "the state file shows the fusion as Fusion Volume")
if rep is not None:
    check.check(rep.ColorArrayName[1] == "" and rep.LookupTableB is None and rep.ScalarOpacityFunctionB is None,
                f"a state file's properties are kept (colour {rep.ColorArrayName[1]!r}, "
                f"LookupTableB {rep.LookupTableB})")

# --- The panel (item 3), at the proxy level ---------------------------------------------
# pqProxyWidget puts a property in the last group that holds it and shows the group where
# its decorator allows.
def last_group(smproxy, name):
    prop = smproxy.GetProperty(name)
    found = None
    for i in range(smproxy.GetNumberOfPropertyGroups()):
        group = smproxy.GetPropertyGroup(i)
        if any(group.GetProperty(j) is prop for j in range(group.GetNumberOfProperties())):
            found = group
    return found


def decorator_values(group):
    values, stack = [], [group.GetHints()] if group and group.GetHints() else []
    while stack:
        element = stack.pop()
        if element.GetAttribute("property") == "Representation":
            values.append(element.GetAttribute("value"))
        stack.extend(element.GetNestedElement(i) for i in range(element.GetNumberOfNestedElements()))
    return values


smproxy = rep.SMProxy if rep is not None else None
if smproxy is not None:
    for name in ("Shade", "UseCropping", "ScalarOpacityFunction", "CroppingOrigin", "CroppingScale"):
        values = decorator_values(last_group(smproxy, name))
        check.check(FUSION_VOLUME in values and "Volume" in values,
                    f"{name}'s panel group shows for Volume and Fusion Volume: {values}")
    box = last_group(smproxy, "CroppingOrigin")
    check.check(box is not None and box.GetPanelWidget() == "InteractiveBox", "the cropping box is the box widget")
    model_b = last_group(smproxy, "LookupTableB")
    check.check(model_b is not None and model_b.GetPanelWidget() == "InfoFusionModelB"
                and last_group(smproxy, "ScalarOpacityFunctionB") is model_b
                and decorator_values(model_b) == [FUSION_VOLUME],
                "B's transfer functions have the InfoFusionModelB group widget under Fusion Volume")
    check.check(smproxy.GetProperty("Shade").GetPanelVisibility() == "default",
                "Shade shows without the advanced toggle")
    check.check(FUSION_VOLUME not in decorator_values(last_group(smproxy, "BlendMode")),
                "the Volume type's other settings (BlendMode) stay Volume only")

# Views go before the interpreter: ParaView's teardown at exit can crash with a live view.
simple.Disconnect()
check.close()
