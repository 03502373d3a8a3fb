"""ctest driver of Install.LoadsInstalledPlugins (issue 12, item 6):

    cmake --install <build> --prefix <output>/prefix

then, each in a fresh process whose environment holds no build-tree path, with only the
installed plugins in reach, installed_plugins_check.py (which fuses the phantom and writes
and reads a .nii.gz) in:
  - pvpython, PV_PLUGIN_PATH=<prefix>/<libdir>/<PARAVIEW_PLUGIN_SUBDIR>;
  - pvpython, PV_PLUGIN_CONFIG_FILE=<prefix>/<libdir>/<parent of that>/InfoFusion.plugins.xml;
  - a pvserver started with PV_PLUGIN_PATH, and a pvpython client connected to it;
  - paraview (the GUI, under Xvfb, --script), with PV_PLUGIN_PATH, and with
    --plugin-search-paths + --plugins.
Checks: the installed files (both plugins, their libraries, the configuration file, the
LICENSE; no headers), that no installed library's RUNPATH names the build tree, and in every
process: both plugins loaded from the prefix, no InfoFusion library mapped from elsewhere,
the fusion's Fused in [0, 1], the file written and read back.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = os.path.join(HERE, "installed_plugins_check.py")
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "Python"))
from infofusion_pvserver import free_port, start_pvserver, stop_pvserver  # noqa: E402
PLUGINS = ("InfoFusion", "InfoFusionWorkspace")

parser = argparse.ArgumentParser()
for name in ("cmake", "build-dir", "output", "plugin-subdir", "pvpython", "pvserver", "paraview",
             "xvfb-run", "readelf", "license"):
    parser.add_argument("--" + name, required=True)
args = parser.parse_args()

failures = []
checks = 0


def check(condition, message):
    global checks
    checks += 1
    if not condition:
        failures.append(message)
        print("FAIL:", message, flush=True)


output = os.path.abspath(args.output)
prefix = os.path.join(output, "prefix")
shutil.rmtree(output, ignore_errors=True)
os.makedirs(output)

# --- Install.
command = [args.cmake, "--install", args.build_dir, "--prefix", prefix]
print("$", " ".join(command), flush=True)
done = subprocess.run(command, capture_output=True, text=True)
print("\n".join(done.stdout.splitlines()[-4:]))
check(done.returncode == 0, f"cmake --install exits 0 ({done.returncode}): {done.stderr[-2000:]}")

plugin_dir = os.path.join(prefix, args.plugin_subdir)
conf = os.path.join(os.path.dirname(plugin_dir), "InfoFusion.plugins.xml")
for plugin in PLUGINS:
    check(os.path.isfile(os.path.join(plugin_dir, plugin, plugin + ".so")),
          f"{plugin}/{plugin}.so is installed in {plugin_dir}")
libraries = sorted(glob.glob(os.path.join(plugin_dir, "InfoFusion", "libInfoFusion*.so")))
check(len(libraries) >= 8, f"the InfoFusion plugin's module libraries are installed: {libraries}")
check(os.path.isfile(conf), f"the plugin configuration file {conf} is installed")
if os.path.isfile(conf):
    text = open(conf).read()
    for plugin in PLUGINS:
        check(f'name="{plugin}"' in text and 'auto_load="1"' in text,
              f"{os.path.basename(conf)} lists {plugin}, auto-loaded: {text}")
check(not [name for name in os.listdir(plugin_dir) if name.endswith(".xml")],
      f"no .xml file in the PV_PLUGIN_PATH folder {plugin_dir} (ParaView would load it as a "
      f"plugin): {os.listdir(plugin_dir)}")
licenses = glob.glob(os.path.join(prefix, "share", "doc", "*", "LICENSE"))
check(len(licenses) == 1 and open(licenses[0]).read() == open(args.license).read(),
      f"the LICENSE is installed: {licenses}")
check(not os.path.exists(os.path.join(prefix, "include")),
      "no headers are installed (the plugin exports no CMake package)")
build_dir = os.path.realpath(args.build_dir)
for path in sorted(glob.glob(os.path.join(plugin_dir, "*", "*.so"))):
    dynamic = subprocess.run([args.readelf, "-d", path], capture_output=True, text=True).stdout
    paths = [line.split("[", 1)[1].rstrip("]") for line in dynamic.splitlines()
             if "RUNPATH" in line or "RPATH" in line]
    check(not any(build_dir in p for p in paths),
          f"{os.path.relpath(path, prefix)}: its RUNPATH names no build folder: {paths}")


# --- The installed plugins in fresh processes.
def clean_environment(**extra):
    env = {key: value for key, value in os.environ.items()
           if not key.startswith(("PV_PLUGIN", "PARAVIEW_", "INFOFUSION_")) and
           key not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["HOME"] = os.path.join(output, "home")  # paraview keeps no settings of the test's
    os.makedirs(env["HOME"], exist_ok=True)
    env.update(extra)
    return env


def run_case(label, command, env, timeout=240):
    work = os.path.join(output, label.replace(" ", "_").replace("/", "_"))
    os.makedirs(work)
    result_path = os.path.join(work, "result.json")
    env = dict(env, INFOFUSION_RESULT=result_path, INFOFUSION_WORK=work,
               INFOFUSION_PREFIX=prefix)
    started = time.perf_counter()
    done = subprocess.run(command, env=env, cwd=work, capture_output=True, text=True,
                          timeout=timeout)
    seconds = time.perf_counter() - started
    if not os.path.exists(result_path):
        check(False, f"{label}: no result (exit {done.returncode}); stderr: {done.stderr[-2000:]}")
        return None
    result = json.load(open(result_path))
    judge(label, result, done)
    print(f"--- {label}: {seconds:.1f} s, exit {done.returncode}; loaded "
          f"{[p[1] for p in result.get('plugins', []) if p[2] and p[1] != 'linked-in']}", flush=True)
    return result


def judge(label, result, done):
    check(not result["errors"], f"{label}: {''.join(result['errors'])[-2000:]}")
    loaded = {name: path for name, path, ok in result.get("server_plugins", result["plugins"])
              if ok}
    for plugin in PLUGINS:
        expected = os.path.join(plugin_dir, plugin, plugin + ".so")
        check(loaded.get(plugin) == expected,
              f"{label}: {plugin} is loaded from {expected}, not {loaded.get(plugin)}")
    if "server_plugins" in result:
        check(result.get("remote") is True, f"{label}: the client is connected to the server")
    foreign = [path for path in result["mapped"] if not path.startswith(prefix + os.sep)]
    check(not foreign, f"{label}: every InfoFusion library comes from the prefix: {foreign}")
    check(result.get("fused_range") is not None and 0.0 <= result["fused_range"][0] and
          result["fused_range"][1] <= 1.0 and result["fused_range"][1] > result["fused_range"][0],
          f"{label}: the phantom's fusion gives Fused in [0, 1]: {result.get('fused_range')}")
    check(result.get("reader") == "MedicalImageReader" and result.get("written", 0) > 0 and
          result.get("read_range") == result.get("fused_range"),
          f"{label}: Fused written as .nii.gz and read back: {result.get('written')} bytes, "
          f"{result.get('reader')}, {result.get('read_range')}")
    errors = [line for line in done.stderr.splitlines() if "ERR|" in line or "ERROR" in line]
    check(not errors, f"{label}: no error printed: {errors[:5]}")


pvpython = [args.pvpython, "--force-offscreen-rendering", CHILD]
run_case("pvpython with PV_PLUGIN_PATH", pvpython, clean_environment(PV_PLUGIN_PATH=plugin_dir))
run_case("pvpython with PV_PLUGIN_CONFIG_FILE", pvpython,
         clean_environment(PV_PLUGIN_CONFIG_FILE=conf))


port = free_port()
server_log = open(os.path.join(output, "pvserver.log"), "w")
server, listening = start_pvserver([args.pvserver, f"--server-port={port}", "--force-offscreen-rendering"],
                                   port, server_log, env=clean_environment(PV_PLUGIN_PATH=plugin_dir),
                                   cwd=output)
try:
    check(listening, f"pvserver listens on port {port}")
    if listening:
        run_case("pvserver with PV_PLUGIN_PATH, pvpython client", pvpython,
                 clean_environment(PV_PLUGIN_PATH=plugin_dir, INFOFUSION_SERVER_PORT=str(port)))
finally:
    stop_pvserver(server)
    server_log.close()

gui = [args.xvfb_run, args.paraview, "--dr", f"--script={CHILD}", "--exit"]
run_case("paraview with PV_PLUGIN_PATH", gui, clean_environment(PV_PLUGIN_PATH=plugin_dir))
search = ",".join(os.path.join(plugin_dir, plugin) for plugin in PLUGINS)
run_case("paraview with --plugin-search-paths --plugins",
         [args.xvfb_run, args.paraview, "--dr", f"--plugin-search-paths={search}",
          f"--plugins={','.join(PLUGINS)}", f"--script={CHILD}", "--exit"], clean_environment())

print(f"{checks} checks, {len(failures)} failed")
sys.exit(1 if failures else 0)
