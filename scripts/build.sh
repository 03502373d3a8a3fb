#!/usr/bin/env bash
# Configures and builds InfoFusion in ./build (Release, Ninja, against ParaView 5.11's VTK).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${INFOFUSION_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DINFOFUSION_DATA_DIR="${INFOFUSION_DATA_DIR:-$root/../shared/data}" > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)"
echo "[infofusion] built: $build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so"
