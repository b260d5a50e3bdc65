#!/usr/bin/env bash
# Installs the Debian 12 packages tclvm builds and runs with, only those missing. ccache makes
# rebuilds, and the second build of python_pip_install, cache lookups (scripts/build.sh uses it).
set -euo pipefail
packages=(cmake g++ make pkg-config ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo
          libclblast-dev libeigen3-dev libnlopt-cxx-dev libboost-program-options-dev catch2
          python3-numpy python3-matplotlib python3-venv nodejs chromium lcov
          python3-dev pybind11-dev python3-pytest libopenmpi-dev openmpi-bin ccache)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "tclvm: installing Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
