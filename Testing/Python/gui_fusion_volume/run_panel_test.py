"""ctest driver of the Fusion Volume panel test (issue 12, items 1-3) in the real `paraview`:
runs it under Xvfb with both InfoFusion plugins, panel_setup.py (the phantom's fusion,
shown as ParaView shows it) and panel_events.xml (the representation toolbar's
"Fusion Volume", the panel's checks, B's colour map editor), then judges what
panel_check.py recorded: the picture is drawn, coloured by A's array with A's per-array
transfer functions, and B's are its per-array ones over B's range.

    python3 run_panel_test.py --paraview paraview --xvfb-run Testing/run-with-xvfb.sh \\
        --plugin-dir build/lib/paraview-5.11/plugins --output out/
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from infofusion_gui import (driver_arguments, paraview_command, paraview_env, remove_old,  # noqa: E402
                            run_paraview, verdict)


def main():
    parser = driver_arguments(timeout=300, data=False)
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    remove_old(args.output, ("panel_setup.json", "panel_check.json", "panel_view.png"))

    env = paraview_env(INFOFUSION_PANEL_OUTPUT=args.output,
                       INFOFUSION_PANEL_CHECK=os.path.join(HERE, "panel_check.py"))
    command = paraview_command(args, [f"--script={os.path.join(HERE, 'panel_setup.py')}",
                                      f"--test-script={os.path.join(HERE, 'panel_events.xml')}",
                                      f"--test-directory={args.output}"])
    failures = []
    run_paraview(command, env, args.timeout, os.path.join(args.output, "paraview.log"), failures)

    def load(name):
        path = os.path.join(args.output, name)
        return json.load(open(path)) if os.path.exists(path) else {}

    setup, result = load("panel_setup.json"), load("panel_check.json")
    print("setup:", json.dumps(setup))
    print("check:", json.dumps(result))

    def check(condition, message):
        if not condition:
            failures.append(message)

    check(setup.get("setup"), f"panel_setup.py failed: {setup.get('error')}")
    check(setup.get("representation") != "Fusion Volume" and setup.get("color", [None, ""])[1] == "",
          f"the fusion is first shown uncoloured, not as Fusion Volume: {setup}")
    check(result.get("check"), f"panel_check.py did not run or failed: {result.get('error')}")
    names = result.get("names", {})
    check(result.get("representation") == "Fusion Volume", "the toolbar picked Fusion Volume")
    check(result.get("color") == ["POINTS", names.get("ArrayA")],
          f"picking it coloured by A's array {names.get('ArrayA')}: {result.get('color')}")
    check(result.get("lut_a_is_per_array"), "A's colour map is its per-array one")
    check(result.get("lut_b_is_per_array") and result.get("sof_b_is_per_array"),
          "B's colour map and opacity are its per-array ones")
    lut_b, range_b = result.get("lut_b_range", []), result.get("range_b", [])
    check(len(lut_b) == 2 and len(range_b) == 2
          and all(abs(x - y) <= 1e-6 * max(1.0, abs(y)) for x, y in zip(lut_b, range_b)),
          f"B's colour map spans B's range {range_b}: {lut_b}")
    check(result.get("drawn", 0.0) > 0.10, f"the fused volume is drawn ({result.get('drawn')} of the view)")
    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
