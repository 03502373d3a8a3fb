"""ctest driver of the whole-window GUI test (issue 12, item 8): a new user's first hour in
the real `paraview`, under Xvfb, with both InfoFusion plugins and no start-up script.
first_hour.xml opens the stroke pair (File > Open), adds the fusion (Filters > InfoFusion >
Information Fusion, InputA and InputB in ParaView's input dialog), picks Fusion Volume in
the representation toolbar, edits B's colour map (the panel's model B button, a preset in
the editor it opens), crops (Use Cropping, the box in the panel) and saves the fused volume
as .nii.gz (File > Save Data, the Medical Image Writer, Array Name = Fused).

After each step first_hour_shell.snap() records the GUI's state and captures the screen
(`xwd -root`, with each shown dialog's own `xwd -id` laid over it: no window manager keeps
dialogs above their main window here). This script turns the captures into PNGs of the
main window and judges them: the steps' states, the fused volume drawn in the render view
(pixels that are neither the background nor grey outline or widget), B's editor window
shown with B's new colours, the view changed by the edit and by the crop, the writer's
dialog shown, and the saved file read back (pvpython, verify_saved.py) holding the Fused
array the GUI held. --images DIR also writes the README's pictures there (gui-*.png).

    python3 run_first_hour_test.py --paraview paraview --pvpython pvpython \\
        --xvfb-run Testing/run-with-xvfb.sh --plugin-dir build/lib/paraview-5.11/plugins \\
        --data ../shared/data --output out/ [--images docs/images]
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [HERE, os.path.dirname(HERE)]
import screen  # noqa: E402
from infofusion_gui import (driver_arguments, missing_data, paraview_command,  # noqa: E402
                            paraview_env, read_png, run_paraview, verdict)

DATA = ("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
READERS = ("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
FUSION = "InformationFusion1"
STEPS = ("1-opened", "2-inputs", "3-fusion", "4-picked", "5-fusion-volume", "6-model-b-editor",
         "7-model-b-edited", "8-cropped", "9-save", "10-saved")
# The README's pictures (docs/images), one a walk-through step.
PICTURES = {"1-opened": "gui-1-open.png", "2-inputs": "gui-2-fusion-inputs.png",
            "5-fusion-volume": "gui-3-fusion-volume.png", "6-model-b-editor": "gui-4-model-b-editor.png",
            "8-cropped": "gui-5-cropped.png", "9-save": "gui-6-save.png"}
GEOMETRY = (1200, 900)  # the main window, inside run-with-xvfb.sh's 1280x1024 screen
INFERNO_FIRST = (0.001462, 0.000466, 0.013866)  # the first colour of "Inferno (matplotlib)"
CROP_ORIGIN_Z, CROP_SCALE_Z = -57.3, 0.36  # first_hour.xml's box


def compose(step, output):
    """The main window after `step` as an Image: the screen's capture cropped to it, each
    shown dialog's own capture laid over it (bottom of xwininfo's list first)."""
    with open(os.path.join(output, step + ".json")) as f:
        report = json.load(f)
    windows = report.get("windows", [])
    main = [w for w in windows if w["name"].startswith("ParaView 5") and w["map_state"] == "IsViewable"]
    if not main:
        raise ValueError(f"{step}: no main window among {[w['name'] for w in windows]}")
    main = main[0]
    root = screen.read_xwd(os.path.join(output, step + ".xwd"))
    picture = bytearray(root.crop(main["x"], main["y"], main["width"], main["height"]).data)
    width, height = main["width"], main["height"]
    for window in reversed(windows):
        if not window.get("capture"):
            continue
        dialog = screen.read_xwd(os.path.join(output, window["capture"]))
        x0, y0 = window["x"] - main["x"], window["y"] - main["y"]
        for y in range(max(0, y0), min(height, y0 + dialog.height)):
            x1, x2 = max(0, x0), min(width, x0 + dialog.width)
            if x1 < x2:
                source = dialog.row(y - y0)[3 * (x1 - x0):3 * (x2 - x0)]
                picture[3 * (y * width + x1):3 * (y * width + x2)] = source
    return screen.Image(width, height, picture), report


def view_rect(image, background, view_size):
    """The render view's (x, y, width, height) in the picture: the longest run of rows and
    the span of columns of the background colour, checked against the view's size."""
    bg = bytes(background)
    rows = [image.row(y).count(bg) > max(100, view_size[0] // 4) for y in range(image.height)]
    best, start = (0, 0), None
    for y, is_view in enumerate(rows + [False]):
        if is_view and start is None:
            start = y
        elif not is_view and start is not None:
            if y - start > best[1] - best[0]:
                best = (start, y)
            start = None
    y0, y1 = best
    xs = []
    for y in (y0 + 3, (y0 + y1) // 2, y1 - 4):
        row = image.row(y)
        first, last = 0, len(row) - 3
        while first <= last and row[first:first + 3] != bg:
            first += 3
        while last >= first and row[last:last + 3] != bg:
            last -= 3
        xs.append((first // 3, last // 3))
    x0, x1 = min(x for x, _ in xs), max(x for _, x in xs) + 1
    return x0, y0, x1 - x0, y1 - y0


def drawn_fraction(image, rect, background, axes_corner=140):
    """Of the view's pixels (less the orientation axes' bottom-left corner), those that
    differ from the background by more than 40 in a channel and are coloured (not the grey
    or white of an outline or the cropping box's widget)."""
    x0, y0, width, height = rect
    drawn = total = 0
    for y in range(y0, y0 + height, 2):
        row = image.row(y)
        for x in range(x0, x0 + width, 2):
            if x < x0 + axes_corner and y > y0 + height - axes_corner:
                continue
            r, g, b = row[3 * x], row[3 * x + 1], row[3 * x + 2]
            total += 1
            if max(abs(r - background[0]), abs(g - background[1]), abs(b - background[2])) > 40 \
                    and max(r, g, b) - min(r, g, b) >= 16:
                drawn += 1
    return drawn / max(1, total)


def changed_fraction(first, second, rect):
    """Of the view's pixels, those that differ between two pictures by more than 40."""
    x0, y0, width, height = rect
    changed = total = 0
    for y in range(y0, y0 + height, 2):
        a, b = first.row(y), second.row(y)
        for x in range(x0, x0 + width, 2):
            total += 1
            i = 3 * x
            if max(abs(a[i] - b[i]), abs(a[i + 1] - b[i + 1]), abs(a[i + 2] - b[i + 2])) > 40:
                changed += 1
    return changed / max(1, total)


def near(colour, target, tolerance):
    return max(abs(c - t) for c, t in zip(colour, target)) <= tolerance


def run_first_hour(args, env, failures):
    command = paraview_command(args, [f"--data-directory={os.path.abspath(args.data)}",
                                      f"--test-script={os.path.join(HERE, 'first_hour.xml')}",
                                      f"--test-directory={os.path.abspath(args.output)}"],
                               leading=["-geometry", f"{GEOMETRY[0]}x{GEOMETRY[1]}+0+0"])
    started = time.time()
    log = run_paraview(command, env, args.timeout, os.path.join(args.output, "paraview.log"), failures)
    print(f"paraview ran {time.time() - started:.0f} s", flush=True)
    print(log[-4000:])


def verify_saved(args, path):
    result = subprocess.run([args.pvpython, os.path.join(HERE, "verify_saved.py"), "--plugin",
                             os.path.join(args.plugin_dir, "InfoFusion", "InfoFusion.so"), "--file", path],
                            capture_output=True, text=True, timeout=300)
    for line in result.stdout.splitlines():
        if line.startswith("VERIFY "):
            return json.loads(line[len("VERIFY "):])
    return {"read": False, "error": f"pvpython exited {result.returncode}: {result.stdout[-2000:]}"
                                    f"{result.stderr[-2000:]}"}


def judge(args, failures):
    def check(condition, message):
        if not condition:
            failures.append(message)
        return condition

    pictures, reports = {}, {}
    for step in STEPS:
        if not os.path.exists(os.path.join(args.output, step + ".json")):
            failures.append(f"no {step}.json: the GUI did not get to step {step}")
            continue
        try:
            pictures[step], reports[step] = compose(step, args.output)
        except Exception as error:  # a capture missing or unreadable
            failures.append(f"{step}: the screen capture could not be read: {error}")
            continue
        screen.write_png(pictures[step], os.path.join(args.output, step + ".png"))
        report = reports[step]
        check("error" not in report and "capture_error" not in report,
              f"{step}: {report.get('error', '')}{report.get('capture_error', '')}")
        summary = {k: v for k, v in report.items() if k != "windows"}
        for fusion in summary.get("fusions", {}).values():  # B's colour map: its first point
            if fusion.get("lut_b_rgb"):
                fusion["lut_b_rgb"] = fusion["lut_b_rgb"][:4] + ["..."]
        shown = [w["name"] for w in report.get("windows", []) if w["map_state"] == "IsViewable"]
        print(step, json.dumps(summary), "windows shown:", shown)
    for path in glob.glob(os.path.join(args.output, "*.xwd")):
        os.remove(path)

    def fusion(step):
        return reports.get(step, {}).get("fusions", {}).get(FUSION, {})

    def shown(step, prefix):
        return [w for w in reports.get(step, {}).get("windows", [])
                if w["name"].startswith(prefix) and w["map_state"] == "IsViewable"]

    # 1. Both volumes opened with the plugin's reader.
    sources = reports.get("1-opened", {}).get("sources", {})
    check(sources == {name: "MedicalImageReader" for name in READERS},
          f"File > Open made {sources}, not the two Medical Image Readers {READERS}")
    # 2. The input dialog, then the fusion of A and B (first shown as ParaView shows it).
    check(shown("2-inputs", "Change Input Dialog"), "ParaView's input dialog was not shown for the fusion")
    first = fusion("3-fusion")
    check(first.get("inputs") == list(READERS) and first.get("ArrayA") == "stroke_T1"
          and first.get("ArrayB") == "stroke_FLAIR" and first.get("points", 0) > 0,
          f"the fusion's inputs and arrays: {first.get('inputs')}, {first.get('ArrayA')}, "
          f"{first.get('ArrayB')} ({first.get('points')} points)")
    check(first.get("representation") != "Fusion Volume", "the fusion was shown as Fusion Volume "
          "before the toolbar picked it")
    # 3. Fusion Volume, coloured by A with B's per-array transfer functions, drawn.
    picked = fusion("4-picked")
    check(picked.get("representation") == "Fusion Volume" and picked.get("color") == ["POINTS", "stroke_T1"]
          and picked.get("lut_b_is_per_array") and picked.get("sof_b"),
          f"picking Fusion Volume gave {picked.get('representation')}, colour {picked.get('color')}, "
          f"B's colour map {picked.get('lut_b')} (per-array: {picked.get('lut_b_is_per_array')}), "
          f"B's opacity set: {picked.get('sof_b')}")
    state = reports.get("5-fusion-volume", {})
    background = [int(round(255 * c)) for c in state.get("background", [0, 0, 0])]
    view_size = state.get("view_size", [0, 0])
    rect = None
    if "5-fusion-volume" in pictures:
        rect = view_rect(pictures["5-fusion-volume"], background, view_size)
        print(f"render view at {rect} (its size {view_size}), background {background}")
        if not check(abs(rect[2] - view_size[0]) <= 8 and abs(rect[3] - view_size[1]) <= 8,
                     f"the render view was not found in the picture: {rect}, its size {view_size}"):
            rect = None
    drawn = {}
    if rect:
        for step in ("4-picked", "5-fusion-volume", "7-model-b-edited", "8-cropped"):
            if step in pictures:
                drawn[step] = drawn_fraction(pictures[step], rect, background)
        print("drawn:", {k: f"{v:.1%}" for k, v in drawn.items()})
        check(drawn.get("5-fusion-volume", 0) >= 0.05,
              f"the fused volume is not drawn: {drawn.get('5-fusion-volume', 0):.1%} of the view (< 5%)")
    # 4. B's colour map editor shown, with the preset's colours; B's colour map changed.
    editors = shown("6-model-b-editor", "Model B Colour Map: stroke_FLAIR")
    if check(editors and editors[0].get("capture"), "B's colour map editor window was not shown "
             f"(windows: {[w['name'] for w in reports.get('6-model-b-editor', {}).get('windows', [])]})"):
        editor = read_png(os.path.join(args.output, "6-model-b-editor.png")).crop(
            editors[0]["x"], editors[0]["y"], editors[0]["width"], editors[0]["height"])
        colours = {editor.pixel(x, y) for y in range(0, editor.height, 2) for x in range(0, editor.width, 2)}
        inferno = [c for c in colours if near(c, (188, 55, 84), 30) or near(c, (249, 142, 9), 30)]
        print(f"B's editor: {editor.width}x{editor.height}, {len(colours)} colours, {len(inferno)} of "
              "them Inferno's orange or red")
        check(len(colours) >= 50 and len(inferno) >= 3, "B's editor window shows no colour map with the "
              f"preset's colours ({len(colours)} colours, {len(inferno)} Inferno-like)")
    edited = fusion("6-model-b-editor")
    rgb = edited.get("lut_b_rgb") or [0, 0, 0, 0]
    check(edited.get("lut_b_is_per_array") and near(rgb[1:4], INFERNO_FIRST, 1e-3),
          f"B's colour map {edited.get('lut_b')} does not start with Inferno's colour: {rgb[:4]}")
    check(not shown("7-model-b-edited", "Model B Colour Map"), "B's editor did not close")
    if rect and "5-fusion-volume" in pictures and "7-model-b-edited" in pictures:
        change = changed_fraction(pictures["5-fusion-volume"], pictures["7-model-b-edited"], rect)
        print(f"B's preset changed {change:.1%} of the view")
        check(change >= 0.02, f"B's new colour map changed only {change:.1%} of the view (< 2%)")
        check(drawn.get("7-model-b-edited", 0) >= 0.05, "the fused volume is not drawn after B's edit")
    # 5. Cropped: the box set, the picture changed.
    cropped = fusion("8-cropped")
    check(cropped.get("use_cropping") == 1
          and abs(cropped.get("cropping_origin", [0, 0, 0])[2] - CROP_ORIGIN_Z) < 1e-6
          and abs(cropped.get("cropping_scale", [0, 0, 0])[2] - CROP_SCALE_Z) < 1e-6,
          f"cropping: UseCropping {cropped.get('use_cropping')}, origin {cropped.get('cropping_origin')}, "
          f"scale {cropped.get('cropping_scale')}, not on with z {CROP_ORIGIN_Z}, {CROP_SCALE_Z}")
    if rect and "7-model-b-edited" in pictures and "8-cropped" in pictures:
        change = changed_fraction(pictures["7-model-b-edited"], pictures["8-cropped"], rect)
        print(f"cropping changed {change:.1%} of the view")
        check(change >= 0.03, f"cropping changed only {change:.1%} of the view (< 3%)")
        check(drawn.get("8-cropped", 0) >= 0.03, "the cropped volume is not drawn")
    # 6. The writer's dialog, then the file, read back, holds the GUI's Fused array.
    check(shown("9-save", "Configure Writer (Medical Image Writer)"),
          "File > Save Data did not show the Medical Image Writer's options")
    path = os.path.join(args.output, "fused.nii.gz")
    held = fusion("10-saved").get("fused") or {}
    if check(os.path.exists(path), "File > Save Data wrote no fused.nii.gz") and check(held, "no Fused array"):
        saved = verify_saved(args, path)
        print("saved:", json.dumps(saved))
        print("held: ", json.dumps(held))
        if check(saved.get("read"), f"fused.nii.gz could not be read back: {saved.get('error')}"):
            check(saved["count"] == held["count"] and saved["dimensions"] == held["dimensions"]
                  and saved["components"] == 1 and saved["type"] == held["type"],
                  f"fused.nii.gz holds {saved['count']} {saved['type']} voxels {saved['dimensions']}, the "
                  f"GUI's Fused {held['count']} {held['type']} {held['dimensions']}")
            check(saved["min"] == held["min"] and saved["max"] == held["max"]
                  and abs(saved["sum"] - held["sum"]) <= 1e-9 * max(1.0, abs(held["sum"]))
                  and abs(saved["sum2"] - held["sum2"]) <= 1e-9 * max(1.0, abs(held["sum2"])),
                  "fused.nii.gz's voxels are not the Fused array's: range, sum, sum of squares "
                  f"{saved['min']}, {saved['max']}, {saved['sum']}, {saved['sum2']} against {held['min']}, "
                  f"{held['max']}, {held['sum']}, {held['sum2']}")
            check(all(abs(a - b) <= 1e-3 for a, b in zip(saved["bounds"], held["bounds"])),
                  f"fused.nii.gz's bounds {saved['bounds']} are not the fusion's {held['bounds']}")

    if args.images:
        os.makedirs(args.images, exist_ok=True)
        for step, name in PICTURES.items():
            if step in pictures:
                screen.write_png(pictures[step], os.path.join(args.images, name))
                print("wrote", os.path.join(args.images, name))


def main():
    parser = driver_arguments(timeout=420)
    parser.add_argument("--pvpython", required=True)
    parser.add_argument("--images", help="also write the README's pictures (gui-*.png) here")
    args = parser.parse_args()
    # The GUI opens the stroke pair: without ../shared/data (a fresh machine) the test is
    # skipped, saying why.
    status = missing_data(args.data, DATA)
    if status is not None:
        return status
    tools = [tool for tool in ("xwd", "xwininfo") if shutil.which(tool) is None]
    if tools:
        print(f"FAIL: {', '.join(tools)} not found (Debian packages x11-apps and x11-utils; "
              "scripts/install-dependencies.sh installs them)", flush=True)
        return 1
    os.makedirs(args.output, exist_ok=True)
    for pattern in ("*.xwd", "*.json", "*.png", "fused.nii.gz", "paraview.log"):
        for path in glob.glob(os.path.join(args.output, pattern)):
            os.remove(path)

    env = paraview_env([HERE], INFOFUSION_FIRST_HOUR_OUTPUT=os.path.abspath(args.output))
    failures = []
    run_first_hour(args, env, failures)
    judge(args, failures)
    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
