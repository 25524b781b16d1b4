#!/usr/bin/env bash
# Installs the Debian packages given that are not installed yet (apt-get; root or sudo).
# Usage: packaging/apt-install.sh LABEL PACKAGE... (LABEL prefixes the messages).
# Shared by install-deps.sh and install-bench-deps.sh.
set -euo pipefail

label="$1"
shift
packages=("$@")

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "$label: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "$label: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "$label: done"
