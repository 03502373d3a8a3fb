#!/usr/bin/env bash
# Runs a command under a private Xvfb (24-bit screen). Unlike `xvfb-run -a`, whose free-
# display search races when tests run in parallel (two tests on :99, and the first to
# finish kills the other's server), Xvfb -displayfd picks a free display atomically.
set -euo pipefail
dir="$(mktemp -d)"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$dir/display" >"$dir/log" 2>&1 &
server=$!
cleanup() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
trap 'cleanup; exit 143' INT TERM
for _ in $(seq 200); do
  if grep -q '^[0-9][0-9]*$' "$dir/display" 2>/dev/null; then
    break
  fi
  if ! kill -0 "$server" 2>/dev/null; then
    echo "run-with-xvfb: Xvfb did not start:" >&2
    cat "$dir/log" >&2
    exit 1
  fi
  sleep 0.05
done
export DISPLAY=":$(head -n1 "$dir/display")"
"$@"
