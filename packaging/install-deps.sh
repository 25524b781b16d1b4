#!/usr/bin/env bash
# Installs every build, run and test dependency of VirEn Workstation on Debian 12 (bookworm).
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # Qt 5.15 and VTK 9.1 (built on Qt5; its CMake config needs MPI's C bindings)
  qtbase5-dev qtbase5-dev-tools libqt5opengl5-dev libqt5svg5-dev
  libvtk9-dev libvtk9-qt-dev mpi-default-dev
  # DICOM through GDCM (with its VTK bridge)
  libgdcm-dev libvtkgdcm-dev libgdcm-tools
  # enhancement filters and video, camera maths, 6-DOF devices, compression
  libopencv-dev libglm-dev libhidapi-dev zlib1g-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # headless rendering and GUI tests
  xvfb xauth x11-apps xdotool imagemagick mesa-utils libgl1-mesa-dri
  # the bundled sample study (InVesalius "Cranium" head CT) and its converter
  invesalius-examples python3 python3-numpy
  # fuzzing (libFuzzer ships with clang)
  clang libclang-rt-14-dev
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
