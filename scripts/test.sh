#!/usr/bin/env bash
# Builds tclvm and runs the whole test suite (ctest); finds the CMU data at ../shared/data
# or $TCLVM_DATA, and skips (with a warning) the tests that need it when it is absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${TCLVM_JOBS:-$(nproc)}" "$@"
