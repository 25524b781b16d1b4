#!/usr/bin/env bash
# Installs the peers of the comparison tools on Debian 12 (bookworm): scikit-image 0.19
# (skeletonize_3d), SciPy and NumPy for the Debian python3 (/usr/bin/python3) for
# tools/compare_skimage.py, and ITK 5.2 (libinsighttoolkit5-dev) for tools/compare_itk_io.py.
# Kept apart from install-deps.sh on purpose: only the comparisons need them, never the product.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

PACKAGES=(python3 python3-numpy python3-scipy python3-skimage libinsighttoolkit5-dev)

exec "$(dirname "${BASH_SOURCE[0]}")/apt-install.sh" install-bench-deps "${PACKAGES[@]}"
