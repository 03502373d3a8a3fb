#!/usr/bin/env bash
# Builds InfoFusion (scripts/build.sh) and runs the Google Benchmark harness on the stroke
# pair resampled to the thesis's size and to 8x (core measures, the whole InformationFusion
# filter, ITK's Mattes MI), the peak resident set of ER+EE in fresh processes, then the
# numpy peer on the same arrays (both sizes), prints a summary, and last times frames of
# the fused volume mapper beside VTK's CPU ray caster (under a private Xvfb).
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
echo "[infofusion] wrote $out, $out.rss.jsonl, $out.numpy.json, $out.render.json"
