#!/usr/bin/env bash
# The scale run of issue 6: a 1024 x 1024 x 256 phantom pair (268 M voxels) fused with NMER
# under 2 MPI ranks (mpiexec pvbatch --symmetric), one thread per rank. Prints each rank's
# piece, time and peak memory (VmHWM); fails unless both ranks produced their fused piece.
#   scripts/scale_run.sh [nx ny nz]     (default 1024 1024 256; needs about 17 GB)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${INFOFUSION_BUILD_DIR:-$root/build}"
plugin="$build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so"
[ -f "$plugin" ] || "$root/scripts/build.sh"
dims=("${@:-1024 1024 256}")
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
start=$(date +%s)
INFOFUSION_NUM_THREADS=1 timeout 3000 mpiexec --allow-run-as-root --oversubscribe -n 2 \
  pvbatch --symmetric "$root/Benchmarks/scale_nmer.py" --plugin "$plugin" \
  --dimensions ${dims[*]} 2>&1 | tee "$log" | grep '^\[scale\]'
echo "[scale] wall $(( $(date +%s) - start )) s for the whole mpiexec run"
# Count occurrences, not lines: the two ranks share one pipe, and their lines can interleave
# into one (a CI run printed both ranks' reports on a single line).
finished=$(grep -o 'Fused present' "$log" | wc -l)
[ "$finished" -eq 2 ] || { echo "[scale] $finished of 2 ranks finished"; exit 1; }
