#!/usr/bin/env bash
# Runs a command under a private Xvfb (24-bit screen). `xvfb-run -a` races when tests run
# in parallel (two tests pick the same free display, and the first to finish kills the
# other's server); `Xvfb -displayfd` creates no lock file, so other X servers may take
# its display. Here Xvfb is started on an explicit, randomly chosen display: it takes
# /tmp/.X<n>-lock atomically (holding its pid) and exits if that display is taken, and
# we retry with another number.
set -euo pipefail
dir="$(mktemp -d)"
server=""
cleanup() {
  if [ -n "$server" ]; then
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
  fi
  rm -rf "$dir"
}
trap cleanup EXIT
trap 'cleanup; exit 143' INT TERM

display=""
for attempt in $(seq 20); do
  n=$(( 100 + (RANDOM % 900) ))
  Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >"$dir/log" 2>&1 &
  server=$!
  for _ in $(seq 200); do
    if ! kill -0 "$server" 2>/dev/null; then
      break # display taken (or another failure): try another number
    fi
    if [ -S "/tmp/.X11-unix/X$n" ] && grep -qs "$server" "/tmp/.X$n-lock"; then
      display=":$n" # our server holds the lock and listens
      break
    fi
    sleep 0.05
  done
  if [ -n "$display" ]; then
    break
  fi
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  server=""
done
if [ -z "$display" ]; then
  echo "run-with-xvfb: could not start Xvfb after 20 attempts:" >&2
  cat "$dir/log" >&2
  exit 1
fi
export DISPLAY="$display"
"$@"
