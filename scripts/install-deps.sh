#!/bin/sh
# Install, with apt-get, only the Debian 12 packages creepkit needs that are missing.
# Idempotent: with everything present it installs nothing and exits 0.
# Usage: sh scripts/install-deps.sh        (as root, or with sudo available)
set -eu

# C++ build
PKGS="build-essential make cmake ninja-build pkg-config git
libeigen3-dev libhdf5-dev libfftw3-dev libboost-program-options-dev nlohmann-json3-dev librandom123-dev
libgtest-dev libgmock-dev googletest libbenchmark-dev
clang libclang-rt-14-dev libomp-dev"  # the sanitizer build of `make test` (Clang, its ASan/UBSan runtimes, OpenMP)
# The LAMMPS backend (lammps/, docs/lammps.md): LAMMPS 2022-01 and its headers, MPI, the fmt headers LAMMPS'
# headers include
PKGS="$PKGS lammps liblammps-dev libopenmpi-dev openmpi-bin libfmt-dev"
# Tools and Python cross-checks (Debian's /usr/bin/python3, never pyenv's)
PKGS="$PKGS hdf5-tools python3 python3-numpy python3-h5py python3-mdanalysis python3-matplotlib"
# The Python module creepkit (python/): pybind11 headers and CMake config, pytest for its tests
PKGS="$PKGS pybind11-dev python3-pybind11 python3-dev python3-pytest"

missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -z "$missing" ]; then
  echo "install-deps: all $(echo $PKGS | wc -w) packages present"
  exit 0
fi

echo "install-deps: installing:$missing"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: error: not root and no sudo; missing packages:$missing" >&2
    echo "install-deps: run as root: apt-get install -y$missing" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
echo "install-deps: done"
