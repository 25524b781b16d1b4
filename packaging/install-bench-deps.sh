#!/usr/bin/env bash
# Installs what tools/compare_skimage.py needs on Debian 12 (bookworm): scikit-image 0.19
# (skeletonize_3d), SciPy and NumPy for the Debian python3 (/usr/bin/python3). Kept apart from
# install-deps.sh on purpose: only the thinning comparison with scikit-image needs them.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

PACKAGES=(python3 python3-numpy python3-scipy python3-skimage)

exec "$(dirname "${BASH_SOURCE[0]}")/apt-install.sh" install-bench-deps "${PACKAGES[@]}"
