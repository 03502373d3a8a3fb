"""The "Fusion Volume" representation from pvpython (SPEC section 8, issue 4): the fused
phantom rendered through ParaView's per-array transfer functions, compared with a committed
baseline, plus checks that need no baseline: the picture is not empty, Red-Green has no
blue and Grey no colour, switching the colour mode changes the picture, cropping removes
pixels, B's colour map changes only the pixels where B shows, B's defaults show B, and
ParaView's interactive renders reach the mapper's interactive settings; the GPU path gives
the CPU path's picture within the baselines' tolerance."""
import os

import numpy as np

from infofusion_fusion_volume import (SIZE, aim, black_view, crop_top_half, phantom_transfer_functions,
                                      points, screenshot, show_fusion_volume)
from infofusion_images import BASELINE_DIR, compare, compare_with_baseline, difference, read_png
from infofusion_testing import Checker, MessageCapture, load_plugin, parse_args

args = parse_args()
simple = load_plugin(args, globals())

check = Checker()
BASELINE = "FusionVolumeRepresentation.png"

# The phantom at 2 mm (96 x 96 x 72): the same head as the default grid, in less time.
phantom = MultimodalHeadPhantom(Dimensions=[96, 96, 72], Spacing=[2.0, 2.0, 2.0])  # noqa: F821
# The baseline was drawn from the thesis's MILTT over every voxel: pinned, as the
# defaults (AUTO, the automatic foreground) are not what this image tests.
fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                           InputB=simple.OutputPort(phantom, 1), Strategy="MILTT", Foreground="All")
fusion.UpdatePipeline()

view = black_view(simple, SIZE)
rep = show_fusion_volume(simple, fusion, view)
lut_a, opacity_a, lut_b, opacity_b = phantom_transfer_functions(simple)
rep.LookupTableB = lut_b
rep.ScalarOpacityFunctionB = opacity_b

# From the front left, with the top half cropped away to show the inside. The camera is
# set after a first render, which would reset it.
aim(simple, view)
crop_top_half(rep, fusion.GetDataInformation().GetBounds())


def shot(name):
    return read_png(screenshot(simple, view, args.output, name, SIZE))


def foreground(pixels):
    return pixels.max(axis=-1) > 8


def rays():
    rep.SMProxy.UpdatePropertyInformation()
    return int(rep.GetPropertyValue("FusionLastRayCount"))


npix = SIZE[0] * SIZE[1]
full = shot("fusion_transfer_functions")  # the baseline
covered = foreground(full)
colours = len(np.unique(full.reshape(-1, 3), axis=0))
print(f"transfer functions: {100 * covered.mean():.1f}% of pixels covered, {colours} colours")
check.check(0.10 < covered.mean() < 0.90,
            f"the head covers 10-90% of the picture ({100 * covered.mean():.1f}%)")
check.check(colours > 200, f"the picture is not flat ({colours} distinct colours)")
result = compare_with_baseline(os.path.join(args.output, "fusion_transfer_functions.png"), BASELINE,
                               args.output)
check.check(result is not None and result.ok, f"matches the baseline {BASELINE}: {result}")
still_rays = rays()
check.check(still_rays > 0.1 * npix,
            f"a still render casts a ray per pixel of the head ({still_rays} rays)")

# Red-Green: A red, B green, no blue anywhere (shading is off: no white highlights).
rep.FusionColorMode = "Red-Green"
red_green = shot("fusion_red_green")
red = (red_green[..., 0].astype(int) > red_green[..., 1].astype(int) + 30).mean()
green = (red_green[..., 1].astype(int) > red_green[..., 0].astype(int) + 30).mean()
print(f"red-green: largest blue {red_green[..., 2].max()}, {100 * red:.1f}% red, "
      f"{100 * green:.1f}% green pixels")
check.check(red_green[..., 2].max() <= 2, f"Red-Green has no blue (largest {red_green[..., 2].max()})")
check.check(red > 0.01 and green > 0.01,
            f"both A (red, {100 * red:.1f}%) and B (green, {100 * green:.1f}%) show")
switched = compare(red_green, full)
check.check(switched.fraction > 0.05, f"switching FusionColorMode changes the picture: {switched}")
baseline_path = os.path.join(BASELINE_DIR, BASELINE)
if os.path.exists(baseline_path):
    check.check(not compare(red_green, read_png(baseline_path)).ok,
                "the baseline comparison rejects the Red-Green picture")

rep.FusionColorMode = "Grey"
grey = shot("fusion_grey").astype(int)
spread = int((grey.max(axis=-1) - grey.min(axis=-1)).max())
check.check(spread <= 1 and foreground(grey.astype(np.uint8)).mean() > 0.1,
            f"Grey is grey (largest channel spread {spread}) and not empty")
rep.FusionColorMode = "Transfer Functions"

# Cropping: without it the top of the head comes back; with it, pixels go and none appear.
rep.UseCropping = 0
uncropped = foreground(shot("fusion_uncropped"))
rep.UseCropping = 1
print(f"cropped: {100 * covered.mean():.1f}% of pixels covered "
      f"(uncropped {100 * uncropped.mean():.1f}%)")
check.check(covered.mean() < 0.85 * uncropped.mean(), "cropping removes pixels")
check.check((covered & ~uncropped).mean() < 0.001, "cropping adds no pixels outside the uncropped head")

# B's colour map changes only the pixels where B shows, and changes them. B shows where
# it adds green to the Red-Green picture, widened by a pixel for the texture's filtering.
# Green there is B's intensity over [0, 1], at least 0.13 where B's opacity is not zero, so
# a contribution that rounds to 0 green is below 0.5 / 0.13 < 4 levels in any colour.
TINY_B = 4
b_green = red_green[..., 1] > 0
padded = np.pad(b_green, 1)
b_shows = np.max([padded[1 + dy:1 + dy + SIZE[1], 1 + dx:1 + dx + SIZE[0]]
                  for dy in (-1, 0, 1) for dx in (-1, 0, 1)], axis=0)
other_lut = simple.GetColorTransferFunction("InfoFusionTestOtherB")
other_lut.AutomaticRescaleRangeMode = "Never"
other_lut.RGBPoints = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0]
rep.LookupTableB = other_lut
recoloured = shot("fusion_other_lut_b")
rep.LookupTableB = lut_b
change = difference(full, recoloured)
outside = int(change[~b_shows].max()) if (~b_shows).any() else 0
print(f"B shows on {100 * b_shows.mean():.1f}% of pixels; another LookupTableB changes "
      f"{100 * (change > 2).mean():.1f}%, by at most {outside} levels elsewhere")
check.check(b_shows.mean() > 0.05, f"B shows on part of the picture ({100 * b_shows.mean():.1f}%)")
check.check((change > 2).mean() > 0.5 * b_green.mean(), "another LookupTableB recolours where B shows")
check.check(outside <= TINY_B,
            f"another LookupTableB changes nothing where B does not show (at most {outside} levels)")

# Unset B transfer functions: the documented defaults (grey ramp, linear opacity) show B
# where it showed, unlike a zero opacity.
no_b_opacity = simple.GetOpacityTransferFunction("InfoFusionTestNoB")
no_b_opacity.Points = points([0.0, 0.0, 1.0, 0.0])
rep.ScalarOpacityFunctionB = no_b_opacity
without_b = shot("fusion_without_b")
check.check(int(difference(full, without_b)[~b_shows].max()) <= TINY_B,
            "a zero opacity for B changes nothing where B does not show")
rep.LookupTableB = None
rep.ScalarOpacityFunctionB = None
defaults = shot("fusion_default_b")
check.check((difference(defaults, without_b) > 2)[b_green].mean() > 0.5,
            "with B's transfer functions unset B still shows (the defaults)")
rep.LookupTableB = lut_b
rep.ScalarOpacityFunctionB = opacity_b
again = shot("fusion_transfer_functions_again")
check.check(difference(again, full).max() <= 1, "restoring the transfer functions restores the picture")

# FusionArrayA/B override the field data's names: swapped, each model meets the other's
# transfer functions; emptied again, the field data's names come back.
with MessageCapture():
    rep.FusionArrayA = "MR_T1"
    rep.FusionArrayB = "CT"
    swapped = shot("fusion_arrays_swapped")
rep.FusionArrayA = ""
rep.FusionArrayB = ""
unswapped = shot("fusion_arrays_from_field_data")
check.check(compare(swapped, full).fraction > 0.05, "FusionArrayA/FusionArrayB choose the models' arrays")
check.check(difference(unswapped, full).max() <= 1, "empty FusionArrayA/FusionArrayB read the field data again")
rep.SMProxy.UpdatePropertyInformation()
check.check(rep.GetPropertyValue("FusionLastRayCastSeconds") > 0.0, "the last ray-cast time is reported")
# The read-only figures are Python attributes too (issue 22), hidden from the GUI's panel.
try:
    rep.SMProxy.UpdatePropertyInformation()
    seconds, count = rep.FusionLastRayCastSeconds, rep.FusionLastRayCount
    check.check(seconds == rep.GetPropertyValue("FusionLastRayCastSeconds") and seconds > 0.0 and count > 0,
                f"rep.FusionLastRayCastSeconds ({seconds}) and rep.FusionLastRayCount ({count}) read from Python")
    check.check(all(hasattr(rep, name) for name in ("FusionLastHitRayCount", "FusionLastImageSampleDistance",
                                                   "FusionLastUsedCoarseLevel", "FusionLastUsedGPU")),
                "every FusionLast* figure is a Python attribute")
except AttributeError as error:
    check.check(False, f"the FusionLast* figures are Python attributes ({error})")
for name in ("FusionLastRayCount", "FusionLastRayCastSeconds"):
    visibility = rep.SMProxy.GetProperty(name).GetPanelVisibility()
    check.check(visibility not in ("default", "advanced"), f"{name} is not a widget of the panel ({visibility})")

# Interactive renders: ParaView's InteractiveRender (desired update rate 5) and
# FusionForceInteractive both cast one ray per 2 x 2 pixels (FusionInteractiveImageSampleDistance)
# when the distance is fixed (FusionInteractiveFrameRate 0; the adaptive distance, which
# depends on the machine's speed, is tested in C++).
rep.FusionInteractiveFrameRate = 0
view.StillRender()
still = rays()
view.InteractiveRender()
interactive = rays()
rep.FusionForceInteractive = 1
view.StillRender()
forced = rays()
rep.FusionForceInteractive = 0
view.StillRender()
back = rays()
print(f"rays: still {still}, interactive {interactive}, forced {forced}, still again {back}")
check.check(still == still_rays and back == still, "still renders cast every pixel's ray")
check.check(abs(interactive - still / 4) < 0.1 * still / 4,
            "ParaView's interactive render casts a quarter of the rays")
check.check(forced == interactive, "FusionForceInteractive casts as many rays as an interactive render")
rep.FusionInteractiveFrameRate = 10

# The GPU path (FusionRenderPath: VTK's GPU ray caster with the mix in a shader, on this
# machine's Mesa llvmpipe) draws the committed CPU baseline within its tolerance, jittered
# as the CPU path; back on the CPU path the picture is the CPU's again, to the byte.
rep.FusionRenderPath = "GPU (OpenGL)"
gpu_full = shot("fusion_gpu_path")
rep.SMProxy.UpdatePropertyInformation()
check.check(rep.GetPropertyValue("FusionLastUsedGPU") == 1, "the GPU path rendered the frame")
check.check(foreground(gpu_full).mean() > 0.1, "the GPU path's picture is not empty")
result = compare_with_baseline(os.path.join(args.output, "fusion_gpu_path.png"), BASELINE,
                               args.output)
print(f"GPU path vs the CPU baseline: {result}")
check.check(result is not None and result.ok,
            f"the GPU path's picture matches the CPU path's baseline {BASELINE}: {result}")
rep.FusionColorMode = "Red-Green"
gpu_red_green = shot("fusion_gpu_path_red_green")
check.check(not compare(gpu_red_green, gpu_full).ok, "FusionColorMode reaches the GPU path")
check.check(gpu_red_green[..., 2].max() <= 2, "the GPU path's Red-Green has no blue")
rep.FusionColorMode = "Transfer Functions"
rep.FusionRenderPath = "CPU"
cpu_again = shot("fusion_cpu_path_again")
rep.SMProxy.UpdatePropertyInformation()
check.check(difference(cpu_again, full).max() == 0 and
            rep.GetPropertyValue("FusionLastUsedGPU") == 0,
            "back on the CPU path: the CPU's picture, to the byte")

# Colouring by another array than A's classifies A with that array's transfer functions:
# the representation says so.
with MessageCapture() as messages:
    simple.ColorBy(rep, ("POINTS", "MR_T1"))
    shot("fusion_coloured_by_b")
check.check("while model A is 'CT'" in messages.output,
            f"colouring by B's array warns that A is CT: {messages.output[:300]!r}")
simple.ColorBy(rep, ("POINTS", "CT"))
rep.LookupTable = lut_a
rep.ScalarOpacityFunction = opacity_a

# An image with a direction matrix (stroke T1/FLAIR, as read, x and y flipped): ParaView's
# cropping box is physical, so the whole box crops nothing and half of it keeps some.
simple.Hide(fusion, view)
if check.has_data(args, "the oriented stroke image", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"):
    stroke = InformationFusion(  # noqa: F821
        InputA=simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz")),
        InputB=simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz")),
        Strategy="MILTT", Foreground="All")
    stroke_rep = simple.Show(stroke, view)
    stroke_rep.SetRepresentationType("Fusion Volume")
    simple.ColorBy(stroke_rep, ("POINTS", "stroke_T1"))
    stroke_rep.RescaleTransferFunctionToDataRange(True)
    for tf in (simple.GetColorTransferFunction("stroke_FLAIR"), simple.GetOpacityTransferFunction("stroke_FLAIR")):
        tf.RescaleTransferFunction(0.0, 255.0)
    stroke_rep.LookupTableB = simple.GetColorTransferFunction("stroke_FLAIR")
    stroke_rep.ScalarOpacityFunctionB = simple.GetOpacityTransferFunction("stroke_FLAIR")
    stroke_bounds = stroke.GetDataInformation().GetBounds()
    centre = [0.5 * (stroke_bounds[2 * i] + stroke_bounds[2 * i + 1]) for i in range(3)]
    view.CameraFocalPoint = centre  # from above, so that a cut in x halves the silhouette
    view.CameraPosition = [centre[0], centre[1], centre[2] + 500.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    stroke_full = shot("stroke_uncropped")
    stroke_rep.UseCropping = 1
    stroke_box = shot("stroke_whole_box")
    stroke_rep.CroppingOrigin = [0.5 * stroke_bounds[0], 0.0, 0.0]  # x below the middle
    stroke_rep.CroppingScale = [0.5, 1.0, 1.0]
    stroke_half = shot("stroke_half_box")
    kept = foreground(stroke_half).mean() / foreground(stroke_full).mean()
    print(f"oriented image: {100 * foreground(stroke_full).mean():.1f}% covered, whole box "
          f"{100 * foreground(stroke_box).mean():.1f}%, half box keeps {100 * kept:.0f}%")
    check.check(foreground(stroke_full).mean() > 0.05, "the oriented stroke image shows")
    check.check(difference(stroke_full, stroke_box).max() <= 1,
                "cropping to the whole physical box of an oriented image crops nothing")
    # Stroke's index x axis leans 0.11 towards z and 0.016 towards y, so the index-space box
    # enclosing the physical half box spans about (70 + 24) / 140 of x: two thirds, not a half.
    check.check(0.5 < kept < 0.8, f"the physical half box keeps about two thirds of the oriented image "
                f"({100 * kept:.0f}%)")
    # The GPU path on the oriented, cropped image: the same picture.
    stroke_rep.FusionRenderPath = "GPU (OpenGL)"
    stroke_gpu = shot("stroke_half_box_gpu")
    stroke_versus = compare(stroke_gpu, stroke_half)
    print(f"oriented, cropped image, GPU path vs CPU path: {stroke_versus}")
    check.check(foreground(stroke_gpu).mean() > 0.03 and stroke_versus.ok,
                f"the GPU path draws the oriented, cropped image as the CPU path: {stroke_versus}")
    simple.Delete(stroke_rep)

# A volume without B or the weight: an error, no picture, no crash.
ct_only = simple.Show(simple.OutputPort(phantom, 0), view)
with MessageCapture() as messages:
    ct_only.SetRepresentationType("Fusion Volume")
    simple.ColorBy(ct_only, ("POINTS", "CT"))
    shot("fusion_bad_input")
# Views go before the interpreter: ParaView's teardown at exit can crash with a live view.
simple.Delete(ct_only)
simple.Delete(rep)
simple.Delete(view)
check.check("error" in messages.output.lower(),
            f"rendering the phantom's CT alone reports an error: {messages.output[:300]!r}")
check.close()
