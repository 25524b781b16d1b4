#!/usr/bin/env bash
# Checks that every tracked C++ file (.cpp, .h) is formatted as the repository's .clang-format
# says (clang-format 14, Debian 12's). Changes nothing; prints each difference and exits 1 if
# any. To fix: clang-format -i FILE... (or this script's file list piped to clang-format -i).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
clang_format="${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}"
if [ -z "$clang_format" ]; then
  echo "check-format: clang-format not found (Debian: apt-get install clang-format)" >&2
  exit 2
fi
mapfile -d '' files < <(git ls-files -z -- '*.cpp' '*.h')
if [ "${#files[@]}" -eq 0 ]; then
  echo "check-format: no tracked C++ files (not a git checkout?)" >&2
  exit 2
fi
if ! "$clang_format" --dry-run -Werror "${files[@]}"; then
  echo "check-format: files above differ from .clang-format; run clang-format -i on them" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted ($("$clang_format" --version | head -1))"
