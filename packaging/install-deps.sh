#!/usr/bin/env bash
# Installs every build, run and test dependency of VirEn Workstation on Debian 12 (bookworm).
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # Qt 5.15 and VTK 9.1 (built on Qt5; its CMake config needs MPI's C bindings)
  qtbase5-dev qtbase5-dev-tools libqt5opengl5-dev libqt5svg5-dev libqt5charts5-dev
  libvtk9-dev libvtk9-qt-dev mpi-default-dev
  # DICOM through GDCM (with its VTK bridge)
  libgdcm-dev libvtkgdcm-dev libgdcm-tools
  # enhancement filters and video, camera maths, 6-DOF devices, compression
  libopencv-dev libglm-dev libhidapi-dev zlib1g-dev libdeflate-dev
  # NIfTI's reference quaternion conversion (nifticlib)
  libnifti2-dev
  # DICOM networking (DCMTK) and the local study database (SQLite through Qt SQL)
  libdcmtk-dev libqt5sql5-sqlite
  # the PACS tests: a real DICOM server (Orthanc) and DCMTK's own tools as a second peer
  orthanc dcmtk
  # the cohort workflow (packaging/workflows/)
  snakemake
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # headless rendering and GUI tests
  xvfb xauth x11-apps xdotool imagemagick mesa-utils libgl1-mesa-dri
  # a window manager for the layout tests (title bar and borders count against the screen)
  openbox
  # the bundled sample study (InVesalius "Cranium" head CT) and its converter
  invesalius-examples python3 python3-numpy
  # fuzzing (libFuzzer ships with clang)
  clang libclang-rt-14-dev
  # the format check and static analysis (packaging/check-format.sh, run-clang-tidy.sh)
  clang-format clang-tidy
)

here="$(dirname "${BASH_SOURCE[0]}")"
"$here/apt-install.sh" install-deps "${PACKAGES[@]}"

# The 6-DOF devices' udev rule (packaging/udev/70-viren-6dof.rules): the logged-in user may open
# their hidraw nodes. Installed as root; udev reloaded where there is one (a container without
# udev just gets the file, and the script does not fail).
rule="$here/udev/70-viren-6dof.rules"
if [ "$(id -u)" -eq 0 ]; then
  mkdir -p /etc/udev/rules.d
  install -m 0644 "$rule" /etc/udev/rules.d/70-viren-6dof.rules
  echo "install-deps: installed /etc/udev/rules.d/70-viren-6dof.rules (6-DOF devices)"
  if command -v udevadm >/dev/null 2>&1; then
    if udevadm control --reload-rules 2>/dev/null && udevadm trigger 2>/dev/null; then
      echo "install-deps: udev rules reloaded; plug the 6-DOF device in again"
    else
      echo "install-deps: udev is not running here (a container?): the rule applies once it is"
    fi
  fi
else
  echo "install-deps: not root: to use 6-DOF devices without root, run" \
    "sudo install -m 0644 $rule /etc/udev/rules.d/ && sudo udevadm control --reload-rules" \
    "&& sudo udevadm trigger"
fi
