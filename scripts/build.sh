#!/usr/bin/env bash
# Installs what is missing, then configures and builds tclvm (Release) into ./build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/deps.sh"
jobs=${TCLVM_JOBS:-$(nproc)}
# ccache, where installed, makes rebuilds of unchanged sources (other checkouts too) free.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build "$root/build" -j "$jobs"
