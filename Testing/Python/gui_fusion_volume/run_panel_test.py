"""ctest driver of the Fusion Volume panel test (issue 12, items 1-3) in the real `paraview`:
runs it under Xvfb with both InfoFusion plugins, panel_setup.py (the phantom's fusion,
shown as ParaView shows it) and panel_events.xml (the representation toolbar's
"Fusion Volume", the panel's checks, B's colour map editor), then judges what
panel_check.py recorded: the picture is drawn, coloured by A's array with A's per-array
transfer functions, and B's are its per-array ones over B's range.

    python3 run_panel_test.py --paraview paraview --xvfb-run Testing/run-with-xvfb.sh \\
        --plugin-dir build/lib/paraview-5.11/plugins --output out/
"""
import argparse
import json
import os
import signal
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--paraview", required=True)
    parser.add_argument("--xvfb-run", required=True, help="Testing/run-with-xvfb.sh")
    parser.add_argument("--plugin-dir", required=True, help="the build's lib/paraview-5.11/plugins")
    parser.add_argument("--output", required=True)
    parser.add_argument("--timeout", type=int, default=300)
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    for name in ("panel_setup.json", "panel_check.json", "panel_view.png"):
        if os.path.exists(os.path.join(args.output, name)):
            os.remove(os.path.join(args.output, name))

    env = dict(os.environ, INFOFUSION_PANEL_OUTPUT=args.output,
               INFOFUSION_PANEL_CHECK=os.path.join(HERE, "panel_check.py"), INFOFUSION_NUM_THREADS="2")
    command = [args.xvfb_run, args.paraview, "--dr",
               f"--plugin-search-paths={args.plugin_dir}/InfoFusion,{args.plugin_dir}/InfoFusionWorkspace",
               "--plugins=InfoFusion,InfoFusionWorkspace",
               f"--script={os.path.join(HERE, 'panel_setup.py')}",
               f"--test-script={os.path.join(HERE, 'panel_events.xml')}",
               f"--test-directory={args.output}", "--exit"]
    failures = []
    with open(os.path.join(args.output, "paraview.log"), "w") as log:
        process = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        try:
            if process.wait(timeout=args.timeout) != 0:
                failures.append(f"paraview exited with {process.returncode} (a pqcheck failed or it "
                                f"crashed; see {log.name})")
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGTERM)
            process.wait()
            failures.append(f"paraview did not finish within {args.timeout} s")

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
    for failure in failures:
        print("FAIL:", failure)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
