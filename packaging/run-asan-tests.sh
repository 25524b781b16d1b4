#!/usr/bin/env bash
# Builds the logic unit tests and the fuzz corpus replays with AddressSanitizer and
# UndefinedBehaviorSanitizer (the asan preset, in build-asan/, only the targets those tests need)
# and runs them: ctest labels unit and fuzz, under Xvfb because the CLI contract tests include
# `viren-cli render`. Any sanitizer report fails its test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
"$root/packaging/install-deps.sh"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# As packaging/build.sh: relative paths in the cache keys, so other clones hit the same cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR=1
jobs="${VIREN_JOBS:-$(nproc)}"
start=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
echo "asan build: done in $(( $(date +%s) - start )) s (build-asan)"
start=$(date +%s)
xvfb-run -a -s "-screen 0 1600x1200x24 -noreset" ctest --preset asan -j "$jobs"
echo "asan tests: done in $(( $(date +%s) - start )) s"
