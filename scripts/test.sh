#!/usr/bin/env bash
# Builds tclvm and runs the whole test suite (ctest); finds the CMU data at ../shared/data
# or $TCLVM_DATA, and skips (with a warning) the tests that need it when it is absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root/build"
# deps.sh installed PoCL, so an OpenCL device must exist: its absence fails the OpenCL
# agreement tests instead of skipping them (TCLVM_REQUIRE_OPENCL=0 to skip).
export TCLVM_REQUIRE_OPENCL=${TCLVM_REQUIRE_OPENCL:-1}
ctest --output-on-failure -j "${TCLVM_JOBS:-$(nproc)}" "$@"
