#!/usr/bin/env bash
# Installs, builds and runs the whole test suite headless: logic unit tests, rendering and GUI
# tests under Xvfb, and a short smoke run of the benchmarks (figures printed, never asserted).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VIREN_BUILD_DIR:-$root/build}"
"$root/packaging/build.sh"
start=$(date +%s)
# Software OpenGL (Mesa llvmpipe) under a virtual X server. -noreset: by default Xvfb resets
# when its last client leaves and refuses connections meanwhile, which fails the next GUI test.
xvfb-run -a -s "-screen 0 1600x1200x24 -noreset" \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
echo "tests: done in $(( $(date +%s) - start )) s"
