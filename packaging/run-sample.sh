#!/usr/bin/env bash
# Installs, builds and opens the workstation on the bundled sample study: the InVesalius
# "Cranium" head CT (256 x 256 x 108, from Debian's invesalius-examples), converted to NRRD.
# Extra arguments go to `viren` (e.g. --screenshot out.png).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VIREN_BUILD_DIR:-$root/build}"
"$root/packaging/build.sh"
sample="$build/sample/cranium.nrrd"
if [ ! -f "$sample" ]; then
  mkdir -p "$build/sample"
  /usr/bin/python3 "$root/packaging/fetch-sample.py" "$sample"
fi
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  echo "run-sample: no display; running under xvfb-run" >&2
  exec xvfb-run -a -s "-screen 0 1600x1000x24 -noreset" "$build/bin/viren" "$sample" "$@"
fi
exec "$build/bin/viren" "$sample" "$@"
