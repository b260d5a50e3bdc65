#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (README
# "Robustness"): configures and builds ./build-asan (-DTCLVM_SANITIZE=ON: -O1 -g1, every
# library, test and tool instrumented), then runs ctest there. A sanitizer report fails its
# test: ASan stops at the first bad access, UBSan is built without recovery, and a leak
# (LeakSanitizer, at each process's exit) makes the exit code non-zero. No report is
# suppressed but PoCL's own leaks in its kernel compiler (scripts/lsan.supp says which and why).
# Extra arguments go to ctest (e.g. -R mocap for one area).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/deps.sh"
jobs=${TCLVM_JOBS:-$(nproc)}
build="$root/build-asan"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -DTCLVM_SANITIZE=ON "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$jobs"

# Tests inherit these, and so do the tclvm processes they start.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
export TCLVM_REQUIRE_OPENCL=${TCLVM_REQUIRE_OPENCL:-1}
cd "$build"
start=$(date +%s)
status=0
ctest --output-on-failure -j "$jobs" "$@" || status=$?
echo "sanitized suite: $(( $(date +%s) - start )) s (ctest exit $status)"
exit "$status"
