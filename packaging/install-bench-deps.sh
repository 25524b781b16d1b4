#!/usr/bin/env bash
# Installs what tools/compare_skimage.py needs on Debian 12 (bookworm): scikit-image 0.19
# (skeletonize_3d), SciPy and NumPy for the Debian python3 (/usr/bin/python3). Kept apart from
# install-deps.sh on purpose: only the thinning comparison with scikit-image needs them.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

PACKAGES=(python3 python3-numpy python3-scipy python3-skimage)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-bench-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-bench-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-bench-deps: done"
