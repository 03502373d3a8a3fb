#!/usr/bin/env bash
# Builds InfoFusion (scripts/build.sh) and runs the Google Benchmark harness on the stroke
# pair resampled to the thesis's size and to 8x (core measures, the whole InformationFusion
# filter, ITK's Mattes MI), the peak resident set of ER+EE in fresh processes, then the
# numpy peer on the same arrays (both sizes), prints a summary, times the steps of a GUI
# Apply through the proxies (Benchmarks/clinical_steps.py: the phantom at 256x256x150 and the
# stroke pair at 512x512x300), and last times frames of the fused volume mapper beside VTK's
# CPU ray caster (under a private Xvfb).
#   scripts/benchmark.sh [out.json]   (BENCHMARK_REPETITIONS, default 5; extra flags in
#   BENCHMARK_ARGS, e.g. BENCHMARK_ARGS=--benchmark_filter=HigherOrder)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${INFOFUSION_BUILD_DIR:-$root/build}"
out="$(realpath -m "${1:-$build/benchmarks.json}")"
export INFOFUSION_DATA_DIR="${INFOFUSION_DATA_DIR:-$root/../shared/data}"
"$root/scripts/build.sh"
bench="$build/bin/InfoFusionBenchmarks"
[ -x "$bench" ] || { echo "[infofusion] $bench not built (is libbenchmark-dev installed?)"; exit 1; }
echo "[infofusion] load before: $(uptime)"
# shellcheck disable=SC2086
"$bench" --benchmark_format=json --benchmark_out="$out" --benchmark_out_format=json \
  --benchmark_repetitions="${BENCHMARK_REPETITIONS:-5}" --benchmark_report_aggregates_only=true \
  ${BENCHMARK_ARGS:-} > /dev/null
echo "[infofusion] benchmark results: $out"
for bins in 16 64 256 1024; do "$bench" --peak-rss=$bins; done | tee "$out.rss.jsonl"
"$bench" --write-workloads
python="$(command -v pvpython || command -v python3)"
"$python" "$root/Benchmarks/numpy_peer.py" | tee "$out.numpy.json"
python3 "$root/Benchmarks/summarize.py" "$out" "$out.numpy.json"
# Issue 14: the steps of a GUI Apply through the proxies (reads, ParaView's data information
# of each input and output, first InformationFusion executions) with each step's peak RSS:
# the phantom pair at 256x256x150, then the stroke pair resampled to 512x512x300 (written
# once into $INFOFUSION_BENCH_DIR; INFOFUSION_BENCH_CLINICAL=0 skips it).
if command -v pvpython > /dev/null; then
  plugin="$build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so"
  pvpython "$root/Benchmarks/clinical_steps.py" --plugin "$plugin" --data "$INFOFUSION_DATA_DIR" \
    --workload phantom --dimensions 256 256 150 | tee "$out.steps.phantom.log"
  if [ "${INFOFUSION_BENCH_CLINICAL:-1}" != 0 ]; then
    pvpython "$root/Benchmarks/clinical_steps.py" --plugin "$plugin" --data "$INFOFUSION_DATA_DIR" \
      --work "${INFOFUSION_BENCH_DIR:-/tmp}" | tee "$out.steps.clinical.log"
  fi
fi
# Frame times at 512x512 (Benchmarks/FusionRenderBenchmarks.cxx); RENDER_BENCHMARK_ARGS
# passes extra flags.
render="$build/bin/FusionRenderBenchmarks"
if [ -x "$render" ]; then
  # shellcheck disable=SC2086
  "$root/Testing/run-with-xvfb.sh" "$render" --benchmark_out="$out.render.json" \
    --benchmark_out_format=json --benchmark_repetitions="${BENCHMARK_REPETITIONS:-5}" \
    --benchmark_report_aggregates_only=true ${RENDER_BENCHMARK_ARGS:-} 2>/dev/null \
    | grep -E '^(Benchmark|BM_|-)' | grep -v '_stddev\|_cv'
fi
echo "[infofusion] load after: $(uptime)"
echo "[infofusion] wrote $out, $out.rss.jsonl, $out.numpy.json, $out.steps.*.log, $out.render.json"
