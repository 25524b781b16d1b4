#!/bin/sh
# with_window_manager.sh WM COMMAND...: runs COMMAND on $DISPLAY with window manager WM started
# first ("none": bare X, as Xvfb gives it), and stops the window manager afterwards.
wm="$1"
shift
if [ "$wm" != none ]; then
  command -v "$wm" >/dev/null || { echo "window manager $wm is not installed (packaging/install-deps.sh)"; exit 1; }
  "$wm" >/dev/null 2>&1 &
  pid=$!
  sleep 1  # let it take the screen before the window maps
fi
"$@"
rc=$?
[ -n "${pid:-}" ] && kill "$pid" 2>/dev/null
exit $rc
