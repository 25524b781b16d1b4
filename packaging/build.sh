#!/usr/bin/env bash
# Installs the dependencies (Debian 12) and builds VirEn into build/ with Ninja and ccache.
# Usage: packaging/build.sh [extra cmake arguments]
# VIREN_WERROR=ON (as CI sets it) makes compiler warnings errors; unset, the build's own setting
# stays (OFF in a new build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/packaging/install-deps.sh"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# Relative paths in the cache keys: clones in other folders (CI) hit the same cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR=1
build="${VIREN_BUILD_DIR:-$root/build}"
jobs="${VIREN_JOBS:-$(nproc)}"
start=$(date +%s)
args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
if [ -n "${VIREN_WERROR:-}" ]; then args+=("-DVIREN_WERROR=$VIREN_WERROR"); fi
cmake -S "$root" -B "$build" -G Ninja "${args[@]}" "$@" >/dev/null
cmake --build "$build" -j "$jobs"
echo "build: done in $(( $(date +%s) - start )) s ($build)"
