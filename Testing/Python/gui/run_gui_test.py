"""ctest driver of the GUI test: runs the real `paraview` (under xvfb-run) with both
InfoFusion plugins, gui_setup.py and the recorded-event script gui_workspace.xml, then
judges what the GUI wrote: the pipeline browser checks (paraview's exit status), the
workspace's five views and links, and the pixels of the fused view and the workspace.

    python3 run_gui_test.py --paraview paraview --xvfb-run Testing/run-with-xvfb.sh \
        --plugin-dir build/lib/paraview-5.11/plugins --data ../shared/data --output out/
"""
import argparse
import json
import os
import signal
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def read_png(path):
    """RGB rows of a PNG (8-bit RGB or RGBA, as VTK writes them), with the stdlib only."""
    import struct
    import zlib

    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path} is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", chunk[:10])
            if depth != 8 or colour not in (2, 6):
                raise ValueError(f"{path}: only 8-bit RGB/RGBA is read here")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous, i = [], bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = previous[x], previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, channels)])
        previous = line
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--paraview", required=True)
    parser.add_argument("--xvfb-run", required=True,
                        help="a command that runs its arguments under a private X server")
    parser.add_argument("--plugin-dir", required=True, help="the build's lib/paraview-5.11/plugins")
    parser.add_argument("--data", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--timeout", type=int, default=400)
    parser.add_argument("--require-fusion-volume", action="store_true")
    args = parser.parse_args()
    # The GUI opens the stroke pair: without ../shared/data (a fresh machine) the test is
    # skipped (77, its ctest SKIP_RETURN_CODE), saying why.
    missing = [name for name in ("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
               if not os.path.exists(os.path.join(args.data, name))]
    if missing:
        required = os.environ.get("INFOFUSION_REQUIRE_DATA") == "1"  # .ci/run: fail instead
        print(f"{'FAIL' if required else 'SKIP'}: {args.data} lacks {', '.join(missing)} (the real "
              "volumes of ../shared/data); this test needs them", flush=True)
        return 1 if required else 77
    os.makedirs(args.output, exist_ok=True)
    for name in ("gui_setup.json", "gui_check.json", "gui_notes.txt", "gui_fused_view.png",
                 "gui_first_view.png", "gui_workspace.png"):
        if os.path.exists(os.path.join(args.output, name)):
            os.remove(os.path.join(args.output, name))

    env = dict(os.environ, INFOFUSION_GUI_DATA=args.data, INFOFUSION_GUI_OUTPUT=args.output,
               INFOFUSION_GUI_CHECK=os.path.join(HERE, "gui_check.py"),
               INFOFUSION_GUI_NOTE=os.path.join(HERE, "gui_note.py"),
               INFOFUSION_GUI_SELECT_PAIR=os.path.join(HERE, "gui_select_pair.py"), INFOFUSION_NUM_THREADS="2")
    command = [args.xvfb_run, args.paraview, "--dr",
               f"--plugin-search-paths={args.plugin_dir}/InfoFusion,{args.plugin_dir}/InfoFusionWorkspace", "--plugins=InfoFusion,InfoFusionWorkspace",
               f"--script={os.path.join(HERE, 'gui_setup.py')}",
               f"--test-script={os.path.join(HERE, 'gui_workspace.xml')}",
               f"--test-directory={args.output}", "--exit"]
    print(" ".join(command), flush=True)
    failures = []
    # Its own process group, so a hang is ended with xvfb-run's X server and paraview.
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=args.timeout)
        print(output)
        if process.returncode != 0:
            failures.append(f"paraview exited with {process.returncode} (a pqcheck failed or it crashed)")
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        print(output)
        failures.append(f"paraview did not finish within {args.timeout} s")

    def load(name):
        path = os.path.join(args.output, name)
        if not os.path.exists(path):
            failures.append(f"the GUI wrote no {name}")
            return {}
        try:
            with open(path) as f:
                report = json.load(f)
        except ValueError as error:
            failures.append(f"{name} is not JSON: {error}")
            return {}
        print(name, json.dumps(report, indent=1))
        return report

    setup, check = load("gui_setup.json"), load("gui_check.json")
    notes_path = os.path.join(args.output, "gui_notes.txt")
    notes = open(notes_path).read().split() if os.path.exists(notes_path) else []
    print("pipeline browser clicks made active:", notes)
    if notes != ["stroke_T1", "stroke_FLAIR", "InformationFusion1", "IntensityQuantization1"]:
        failures.append(f"clicking the pipeline browser's rows /0/0, /0/1, /0/0/0, then the Filters "
                        f"menu's Intensity Quantization, made {notes} active, not stroke_T1, "
                        "stroke_FLAIR, InformationFusion1, IntensityQuantization1")
    if setup and not setup.get("setup"):
        failures.append("gui_setup.py failed: " + setup.get("error", "?"))
    if check and not check.get("check"):
        failures.append("gui_check.py failed: " + check.get("error", "?"))
    if check.get("check"):
        for name in ("stroke_T1", "stroke_FLAIR", "InformationFusion1"):
            if name not in check.get("sources", []):
                failures.append(f"no {name} among the GUI's sources {check.get('sources')}")
        if check.get("second_workspace_views") != 5 or \
                check.get("second_fusion_inputs") != ["stroke_T1", "stroke_FLAIR"]:
            failures.append("with both readers selected, the button made a workspace of "
                            f"{check.get('second_workspace_views')} views and a fusion of "
                            f"{check.get('second_fusion_inputs')}, not 5 views and stroke_T1, stroke_FLAIR")
        if not check.get("workspace"):
            failures.append(f"the toolbar button made no 'InfoFusion Workspace' layout "
                            f"(layouts {check.get('layouts')})")
        if check.get("views") != 5:
            failures.append(f"the workspace holds {check.get('views')} views, not 5")
        # Each workspace: four camera links around its fused view, one slice link.
        for prefix, slice_link in (("InfoFusionWorkspaceCamera.", "InfoFusionWorkspaceSlice"),
                                   ("InfoFusionWorkspaceCamera2.", "InfoFusionWorkspaceSlice2")):
            camera_links = [n for n in check.get("links", []) if n.startswith(prefix)]
            if len(camera_links) != 4:
                failures.append(f"{len(camera_links)} {prefix}* camera links, not 4: {check.get('links')}")
            if slice_link not in check.get("links", []):
                failures.append(f"no {slice_link} link")
        wanted = "Fusion Volume" if args.require_fusion_volume else setup.get("fused_representation")
        if wanted not in check.get("fused_representations", []):
            failures.append(f"the fused view shows {check.get('fused_representations')}, not {wanted!r}")
        if args.require_fusion_volume and check.get("first_view_representations") != ["Fusion Volume"]:
            failures.append(f"the first view shows {check.get('first_view_representations')}, "
                            "not just 'Fusion Volume'")

    for name, least in (("gui_first_view.png", 0.10), ("gui_fused_view.png", 0.10), ("gui_workspace.png", 0.15)):
        path = os.path.join(args.output, name)
        if not os.path.exists(path):
            failures.append(f"no {name}")
            continue
        rows = read_png(path)
        corner = rows[2][2]   # the view's background
        pixels = [p for row in rows for p in row]
        differs = sum(1 for p in pixels if max(abs(p[k] - corner[k]) for k in range(3)) > 24)
        fraction = differs / len(pixels)
        print(f"{name}: {len(rows[0])}x{len(rows)}, {fraction:.1%} of the pixels differ from the background")
        if fraction < least:
            failures.append(f"{name}: only {fraction:.1%} of the pixels show data (< {least:.0%})")

    for failure in failures:
        print("FAIL:", failure)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
