#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the VTK-free cores, the C++ filter
# tests and the two libFuzzer targets' smoke runs (issue 6). Two extra build folders:
#   $INFOFUSION_ASAN_BUILD_DIR (./build-asan): g++, INFOFUSION_SANITIZE=ON; the GoogleTest
#       suites of the VTK-free cores (Filters/Common, Filters/Core, Filters/Sources/Core,
#       Rendering/Core; with the two ITK real-data suites) and TestFusionFilters (the VTK
#       filters and the reader, instrumented; VTK, ITK and ParaView are only linked).
#       g++, because Debian's ITK 5.2 headers refuse clang.
#   $INFOFUSION_FUZZ_BUILD_DIR (./build-fuzz): clang++, INFOFUSION_SANITIZE=ON and
#       INFOFUSION_FUZZ=ON; only Testing/Fuzz's FuzzCore and FuzzHeaders (no ITK).
# Any sanitizer report fails its test (-fno-sanitize-recover=all, halt_on_error).
#
#   scripts/sanitize.sh                 build both and run the tests with ctest
#   scripts/sanitize.sh --fuzz SECONDS  then fuzz each target for SECONDS more (the long
#                                       runs; the corpus grows in the build folder only)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan="${INFOFUSION_ASAN_BUILD_DIR:-$root/build-asan}"
fuzz="${INFOFUSION_FUZZ_BUILD_DIR:-$root/build-fuzz}"
data="${INFOFUSION_DATA_DIR:-$root/../shared/data}"
jobs="${INFOFUSION_SANITIZE_JOBS:-$(nproc)}"
fuzz_seconds=0
if [[ "${1:-}" == "--fuzz" ]]; then
  fuzz_seconds="${2:?--fuzz needs a number of seconds}"
fi
command -v clang++ > /dev/null || { echo "[sanitize] clang++ not found (apt-get install clang)"; exit 1; }

configure() { # folder, C compiler, C++ compiler, extra options...
  local dir="$1" cc="$2" cxx="$3"
  shift 3
  # -O1 with line tables: reports with file:line at a reasonable speed; asserts stay on.
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DINFOFUSION_SANITIZE=ON -DINFOFUSION_DATA_DIR="$data" "$@" \
    > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
}

start=$(date +%s)
configure "$fuzz" clang clang++ -DINFOFUSION_FUZZ=ON
cmake --build "$fuzz" -j "$jobs" --target FuzzCore FuzzHeaders
configure "$asan" gcc g++
cmake --build "$asan" -j "$jobs" --target TestParallelFor TestQuantization TestJointHistogram \
  TestChannelMeasures TestNormalization TestFusionRules TestTrilinearResampler TestBlockHistogram \
  TestHigherOrderMeasures TestHeadPhantom TestDistributedMeasures TestFusionRayCaster \
  TestChannelIdentitiesRealData \
  TestHigherOrderRealData TestFusionFilters
built=$(date +%s)

# Any report aborts the test, so ctest fails it. Leak checking stays on. ODR checking is
# off: VTK's and ITK's libraries (not ours) define some globals twice.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=0"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
(cd "$asan" && ctest --output-on-failure -j "$(nproc)" -R '^(Core|Filters)\.' \
  -E '^Core\.(Rendering)?IsVtkAndItkFree$')
(cd "$fuzz" && ctest --output-on-failure -j "$(nproc)" -R '^Fuzz\.')
tested=$(date +%s)
echo "[sanitize] builds $((built - start)) s, tests $((tested - built)) s"

if (( fuzz_seconds > 0 )); then
  for target in FuzzCore FuzzHeaders; do
    corpus="$fuzz/Testing/Fuzz/corpus-$target"
    mkdir -p "$corpus"
    "$fuzz/bin/$target" -max_total_time="$fuzz_seconds" -timeout=20 -rss_limit_mb=2048 \
      -print_final_stats=1 "$corpus" "$root/Testing/Fuzz/corpus/$target"
  done
fi
