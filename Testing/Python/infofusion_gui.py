"""What the GUI tests (gui/, gui_first_hour/, gui_fusion_volume/) share, with the standard
library only: an 8-bit PNG reader, the real `paraview` command line with both InfoFusion
plugins, its run under Xvfb in its own process group, the check for ../shared/data, the
drivers' verdict, and the report of the start-up scripts that paraview runs (--script).

The drivers run under plain python3 and put this folder on sys.path; paraview_env() puts
it on the PYTHONPATH of the paraview they start, for its --script and Python shell."""
import argparse
import json
import os
import signal
import struct
import subprocess
import traceback
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SKIP = 77  # the GUI tests' ctest SKIP_RETURN_CODE


class Image:
    """Packed RGB rows: pixel (x, y) is data[3 * (y * width + x):][:3]."""

    def __init__(self, width, height, data):
        self.width, self.height, self.data = width, height, bytes(data)
        assert len(self.data) == 3 * width * height

    def pixel(self, x, y):
        i = 3 * (y * self.width + x)
        return tuple(self.data[i:i + 3])

    def crop(self, x, y, width, height):
        x0, y0 = max(0, x), max(0, y)
        x1, y1 = min(self.width, x + width), min(self.height, y + height)
        rows = [self.data[3 * (row * self.width + x0):3 * (row * self.width + x1)] for row in range(y0, y1)]
        return Image(x1 - x0, y1 - y0, b"".join(rows))

    def row(self, y):
        return self.data[3 * y * self.width:3 * (y + 1) * self.width]


def read_png(path):
    """An 8-bit RGB or RGBA PNG (no interlacing), as VTK and ParaView write them, as an
    Image (alpha dropped)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path} is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError(f"{path}: only 8-bit RGB/RGBA, not interlaced, is read here")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    out, previous, i = bytearray(), bytearray(stride), 0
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
        if channels == 3:
            out += line
        else:
            rgb = bytearray(3 * width)
            for channel in range(3):
                rgb[channel::3] = line[channel::4]
            out += rgb
        previous = line
    return Image(width, height, out)


def driver_arguments(timeout, data=True):
    """The drivers' common command line (ctest's, in Testing/Python/*.cmake): paraview,
    the command that gives it a private X server, the build's plugins, the data folder
    (where `data`), the output folder and paraview's time limit."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--paraview", required=True)
    parser.add_argument("--xvfb-run", required=True,
                        help="a command that runs its arguments under a private X server "
                             "(Testing/run-with-xvfb.sh)")
    parser.add_argument("--plugin-dir", required=True, help="the build's lib/paraview-5.11/plugins")
    if data:
        parser.add_argument("--data", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--timeout", type=int, default=timeout, help="seconds paraview may run")
    return parser


def missing_data(data, names):
    """None when `data` holds every file of `names`; otherwise, having said which are
    missing, the exit status: SKIP, or 1 (a failure) where INFOFUSION_REQUIRE_DATA=1
    (.ci/run) asks for the real volumes of ../shared/data."""
    missing = [name for name in names if not os.path.exists(os.path.join(data, name))]
    if not missing:
        return None
    required = os.environ.get("INFOFUSION_REQUIRE_DATA") == "1"
    print(f"{'FAIL' if required else 'SKIP'}: {data} lacks {', '.join(missing)} (the real "
          "volumes of ../shared/data); this test needs them", flush=True)
    return 1 if required else SKIP


def remove_old(output, names):
    """Removes what an earlier run left in `output` under `names`."""
    for name in names:
        path = os.path.join(output, name)
        if os.path.exists(path):
            os.remove(path)


def paraview_env(paths=(), **variables):
    """This process's environment for paraview: `variables`, INFOFUSION_NUM_THREADS=2, and
    `paths` and this folder first on PYTHONPATH."""
    python_path = [*paths, HERE, os.environ.get("PYTHONPATH")]
    return dict(os.environ, INFOFUSION_NUM_THREADS="2",
                PYTHONPATH=os.pathsep.join(filter(None, python_path)), **variables)


def paraview_command(args, options, leading=()):
    """The real paraview (args.paraview) under args.xvfb_run, `leading` options first, with
    both InfoFusion plugins of args.plugin_dir, then `options` (--script, --test-script,
    --test-directory ...); it exits when its test script ends."""
    return [args.xvfb_run, args.paraview, *leading, "--dr",
            f"--plugin-search-paths={args.plugin_dir}/InfoFusion,{args.plugin_dir}/InfoFusionWorkspace",
            "--plugins=InfoFusion,InfoFusionWorkspace", *options, "--exit"]


def run_paraview(command, env, timeout, log_path, failures):
    """Runs `command`, its output into log_path, in its own process group, so that a hang
    is ended with the X server and paraview; a non-zero exit or a timeout goes into
    `failures`. Returns what it wrote."""
    print(" ".join(command), flush=True)
    with open(log_path, "w") as log:
        process = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        try:
            if process.wait(timeout=timeout) != 0:
                failures.append(f"paraview exited with {process.returncode} (a pqcheck failed, an "
                                f"event found no widget, or it crashed; see {log_path})")
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
            failures.append(f"paraview did not finish within {timeout} s")
    with open(log_path) as log:
        return log.read()


def verdict(failures):
    """Prints the failures and their count; the driver's exit status."""
    for failure in failures:
        print("FAIL:", failure)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


def record_setup(path, setup):
    """For a start-up script (paraview --script): in the active render view, without the
    orientation axes, setup(view, report) shows what the test starts from and returns the
    source to leave active; then the camera is reset and the view rendered. `report`
    (its "setup" true when all went well, else the traceback under "error") is written to
    `path` as JSON, for the driver to judge."""
    from paraview import simple

    report = {"setup": False}
    try:
        view = simple.GetActiveViewOrCreate("RenderView")
        view.OrientationAxesVisibility = 0
        active = setup(view, report)
        view.ResetCamera(False)
        simple.Render(view)
        simple.SetActiveSource(active)
        report["setup"] = True
    except Exception:
        report["error"] = traceback.format_exc()
    with open(path, "w") as f:
        json.dump(report, f, indent=1)
