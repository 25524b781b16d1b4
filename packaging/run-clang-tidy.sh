#!/usr/bin/env bash
# Runs clang-tidy (the checks in .clang-tidy; every finding is an error) over VirEn's own
# sources in a build's compile_commands.json, two files at a time.
# Usage: packaging/run-clang-tidy.sh [FILE_REGEX]
#   FILE_REGEX, relative to the source root (default '(app|modules|ui|tests)/', the whole tree),
#   picks the translation units, e.g. 'modules/(core|[a-z]+/logic)/' for the logic libraries.
# Needs a build first (packaging/build.sh): the generated moc and ui headers must exist.
# VIREN_BUILD_DIR picks the build (default build/), VIREN_JOBS the parallel runs (default nproc).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VIREN_BUILD_DIR:-$root/build}"
jobs="${VIREN_JOBS:-$(nproc)}"
runner="$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)"
tidy="$(command -v clang-tidy-14 || command -v clang-tidy || true)"
if [ -z "$runner" ] || [ -z "$tidy" ]; then
  echo "run-clang-tidy: clang-tidy not found (Debian: apt-get install clang-tidy)" >&2
  exit 2
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "run-clang-tidy: no $build/compile_commands.json: build first (packaging/build.sh)" >&2
  exit 2
fi
files="^$root/${1:-(app|modules|ui|tests)/}"
start=$(date +%s)
# Headers: only VirEn's own (under the source tree, not a build folder's generated ones); the
# header filter needs the absolute root, which is why it is here and not in .clang-tidy.
# The compile commands are GCC's: clang ignores the GCC-only optimisation flags (a warning that
# is not a finding), and -Wno-error keeps VIREN_WERROR's -Werror from turning clang's own
# warnings into anonymous errors (they still fail the run, each under its clang-diagnostic name).
# GCC-only flags clang rejects outright (an "unknown argument" error) are taken out of a copy of
# the compile commands: -fvect-cost-model (RegionGrower.cpp, modules/segmentation/logic).
db="$(mktemp -d)"
trap 'rm -rf "$db"' EXIT
sed -e 's/ -fvect-cost-model=[a-z]*//g' "$build/compile_commands.json" >"$db/compile_commands.json"
"$runner" -clang-tidy-binary "$tidy" -p "$db" -j "$jobs" -quiet \
  -header-filter="^$root/(app|modules|ui|tests)/" \
  -extra-arg=-Wno-ignored-optimization-argument -extra-arg=-Wno-unknown-warning-option \
  -extra-arg=-Wno-error \
  "$files"
echo "clang-tidy: done in $(( $(date +%s) - start )) s"
