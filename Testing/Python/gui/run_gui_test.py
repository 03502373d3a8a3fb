"""ctest driver of the GUI test: runs the real `paraview` (under xvfb-run) with both
InfoFusion plugins, gui_setup.py and the recorded-event script gui_workspace.xml, then
judges what the GUI wrote: the pipeline browser checks (paraview's exit status), the
workspace's five views and links, and the pixels of the fused view and the workspace.

    python3 run_gui_test.py --paraview paraview --xvfb-run Testing/run-with-xvfb.sh \
        --plugin-dir build/lib/paraview-5.11/plugins --data ../shared/data --output out/
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from infofusion_gui import (driver_arguments, missing_data, paraview_command,  # noqa: E402
                            paraview_env, read_png, remove_old, run_paraview, verdict)


def main():
    parser = driver_arguments(timeout=400)
    parser.add_argument("--require-fusion-volume", action="store_true")
    args = parser.parse_args()
    # The GUI opens the stroke pair: without ../shared/data (a fresh machine) the test is
    # skipped, saying why.
    status = missing_data(args.data, ("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"))
    if status is not None:
        return status
    os.makedirs(args.output, exist_ok=True)
    remove_old(args.output, ("gui_setup.json", "gui_check.json", "gui_notes.txt", "gui_fused_view.png",
                             "gui_first_view.png", "gui_workspace.png"))

    env = paraview_env(INFOFUSION_GUI_DATA=args.data, INFOFUSION_GUI_OUTPUT=args.output,
                       INFOFUSION_GUI_CHECK=os.path.join(HERE, "gui_check.py"),
                       INFOFUSION_GUI_NOTE=os.path.join(HERE, "gui_note.py"),
                       INFOFUSION_GUI_SELECT_PAIR=os.path.join(HERE, "gui_select_pair.py"))
    command = paraview_command(args, [f"--script={os.path.join(HERE, 'gui_setup.py')}",
                                      f"--test-script={os.path.join(HERE, 'gui_workspace.xml')}",
                                      f"--test-directory={args.output}"])
    failures = []
    print(run_paraview(command, env, args.timeout, os.path.join(args.output, "paraview.log"), failures))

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
        image = read_png(path)
        corner = image.pixel(2, 2)   # the view's background
        pixels = [image.pixel(x, y) for y in range(image.height) for x in range(image.width)]
        differs = sum(1 for p in pixels if max(abs(p[k] - corner[k]) for k in range(3)) > 24)
        fraction = differs / len(pixels)
        print(f"{name}: {image.width}x{image.height}, {fraction:.1%} of the pixels differ from the background")
        if fraction < least:
            failures.append(f"{name}: only {fraction:.1%} of the pixels show data (< {least:.0%})")

    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
