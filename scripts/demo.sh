#!/usr/bin/env bash
# The main job: install, build, then fuse the built-in multimodal head phantom's CT and
# MR and write the fused volume (.vti) and PNG pictures into an output folder.
# Usage: scripts/demo.sh [output-folder]   (default: ./infofusion-output)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(mkdir -p "${1:-$root/infofusion-output}" && cd "${1:-$root/infofusion-output}" && pwd)"
"$root/scripts/install-dependencies.sh"
"$root/scripts/build.sh"
build="${INFOFUSION_BUILD_DIR:-$root/build}"
# ParaView renders through X11 here: without a display, fused_3d.png is drawn under a
# private Xvfb (the tests' wrapper, which cannot collide with another X server).
runner=()
[ -n "${DISPLAY:-}" ] || runner=("$root/Testing/run-with-xvfb.sh")
"${runner[@]}" pvpython --force-offscreen-rendering "$root/scripts/fuse.py" \
  --plugin "$build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so" --output "$out"
echo "[infofusion] output folder: $out"
