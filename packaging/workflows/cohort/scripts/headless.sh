#!/bin/sh
# headless.sh COMMAND [ARGS...]: runs COMMAND with an X display for OpenGL (viren-cli report's
# key images). With DISPLAY set it is COMMAND itself; without, COMMAND runs on a private Xvfb
# that this script starts and stops. Xvfb picks a free display number itself (-displayfd), so
# parallel jobs on one node never race for the same number (as `xvfb-run -a` can).
# Exit status: COMMAND's; 3 when there is no display and no Xvfb, or Xvfb does not start.
set -u
if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "headless.sh: DISPLAY is not set and there is no Xvfb (Debian: apt install xvfb)" >&2
  exit 3
fi
dir=$(mktemp -d "${TMPDIR:-/tmp}/viren-xvfb.XXXXXX") || exit 3
Xvfb -displayfd 1 -screen 0 1280x1024x24 -nolisten tcp >"$dir/display" 2>"$dir/xvfb.log" &
xvfb=$!
cleanup() {
  kill "$xvfb" 2>/dev/null
  wait "$xvfb" 2>/dev/null
  rm -rf "$dir"
}
trap 'cleanup; exit 143' TERM
trap 'cleanup; exit 130' INT
# Xvfb writes the display number when it accepts connections: wait up to 20 s.
i=0
while ! grep -q '^[0-9][0-9]*$' "$dir/display" 2>/dev/null; do
  if ! kill -0 "$xvfb" 2>/dev/null || [ "$i" -ge 200 ]; then
    echo "headless.sh: Xvfb did not start:" >&2
    cat "$dir/xvfb.log" >&2
    cleanup
    exit 3
  fi
  sleep 0.1
  i=$((i + 1))
done
DISPLAY=":$(cat "$dir/display")"
export DISPLAY
"$@"
status=$?
cleanup
exit "$status"
