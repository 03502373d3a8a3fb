#!/usr/bin/env bash
# Runs a command under a private Xvfb (24-bit screen). `xvfb-run -a` races when tests run
# in parallel (two tests pick the same free display, and the first to finish kills the
# other's server); `Xvfb -displayfd` creates no lock file, so other X servers may take
# its display. Here Xvfb is started on an explicit, randomly chosen display: it takes
# /tmp/.X<n>-lock atomically (holding its pid) and exits if that display is taken, and
# we retry with another number. The server only counts as started once a real client
# (xdpyinfo) has connected to it: a listening socket alone was not enough under load
# (a CI run saw "bad X server connection" on a display whose socket and lock were ours).
# -noreset keeps the server from resetting between clients, which is when connecting
# clients can be refused.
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

# Succeeds when the lock of display $1 holds exactly the pid $2.
holds_lock() {
  local pid
  pid="$(tr -d ' \n' <"/tmp/.X$1-lock" 2>/dev/null || true)"
  [ "$pid" = "$2" ]
}

display=""
for attempt in $(seq 20); do
  n=$(( 100 + (RANDOM % 900) ))
  Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp -noreset >"$dir/log" 2>&1 &
  server=$!
  for _ in $(seq 400); do
    if ! kill -0 "$server" 2>/dev/null; then
      break # display taken (or another failure): try another number
    fi
    if [ -S "/tmp/.X11-unix/X$n" ] && holds_lock "$n" "$server" &&
       xdpyinfo -display ":$n" >/dev/null 2>&1; then
      display=":$n" # our server holds the lock and a client got through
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
status=0
"$@" || status=$?
if [ "$status" -ne 0 ] && ! kill -0 "$server" 2>/dev/null; then
  # The command failed and our server is gone: say so, with the server's own words.
  echo "run-with-xvfb: Xvfb on $display exited while the command ran; its log:" >&2
  cat "$dir/log" >&2
fi
exit "$status"
