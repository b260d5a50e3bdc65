#!/usr/bin/env bash
# Line and function coverage of lib/ by the whole test suite: an instrumented build in
# ./build-coverage (-DTCLVM_COVERAGE=ON, cmake/Coverage.cmake), ctest, then lcov.
# Prints the summary and writes build-coverage/coverage/:
#   lib.info        the lcov trace of lib/
#   uncovered.txt   per file: line coverage, the uncovered lines, the functions never called
#   html/index.html genhtml's browsable report
# Extra arguments go to ctest (e.g. -R kinematics for a quick look at one area).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/deps.sh"
jobs=${TCLVM_JOBS:-$(nproc)}
build="$root/build-coverage"
out="$build/coverage"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTCLVM_COVERAGE=ON "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$jobs"

# Counters of an earlier run would add to this one's.
find "$build" -name '*.gcda' -delete
rm -rf "$out"
mkdir -p "$out"
echo "coverage: running the test suite (instrumented -O1 build: slower than Release)"
export TCLVM_REQUIRE_OPENCL=${TCLVM_REQUIRE_OPENCL:-1}
# lib/ at -O1 with counters runs the time-bounded tests a few times slower (time_limits.h).
export TCLVM_TIME_LIMIT_SCALE=${TCLVM_TIME_LIMIT_SCALE:-5}
suite=0
(cd "$build" && ctest -j "$jobs" --output-on-failure "$@") || suite=$?

echo "coverage: collecting counters"
lcov --quiet --capture --directory "$build" --base-directory "$root" --output-file "$out/all.info" \
  --rc lcov_branch_coverage=0 >/dev/null
lcov --quiet --extract "$out/all.info" "$root/lib/*" --output-file "$out/lib.info" >/dev/null

# Per file: lines hit / found, then the uncovered line numbers (as ranges) and the
# functions with no call (demangled), from the DA: and FNDA: records of the trace.
awk -v root="$root/" '
  function flush(   r) {
    if (file == "") return
    printf "%-48s %5d/%-5d lines %6.1f%%   %3d/%-3d functions\n", file, hit, found,
           found ? 100 * hit / found : 100, fhit, ffound
    if (ranges != "") print "    uncovered lines: " ranges
    for (r = 1; r <= nuncalled; ++r) print "    never called: " uncalled[r]
  }
  function add_range() {
    if (start == 0) return
    ranges = ranges (ranges == "" ? "" : ",") (start == last ? start : start "-" last)
    start = 0
  }
  /^SF:/ { file = substr($0, 4); sub(root, "", file); hit = found = fhit = ffound = 0
           ranges = ""; start = 0; nuncalled = 0; delete fnline; next }
  /^FN:/ { split(substr($0, 4), a, ","); fnline[a[2]] = a[1]; next }
  /^FNDA:/ { split(substr($0, 6), a, ","); ++ffound
             if (a[1] > 0) ++fhit; else uncalled[++nuncalled] = a[2] " (line " fnline[a[2]] ")"; next }
  /^DA:/ { split(substr($0, 4), a, ","); ++found
           if (a[2] > 0) { ++hit; next }
           if (start != 0 && a[1] == last + 1) { last = a[1]; next }
           add_range(); start = last = a[1]; next }
  /^end_of_record/ { add_range(); flush(); file = ""; next }
' "$out/lib.info" | c++filt > "$out/uncovered.txt"

genhtml --quiet "$out/lib.info" --output-directory "$out/html" --title "tclvm lib/" >/dev/null 2>&1 ||
  echo "coverage: genhtml failed; the text report is complete"

echo
echo "coverage of lib/ ($(date -u +%Y-%m-%d), $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo 'no git')):"
lcov --summary "$out/lib.info" 2>&1 | grep -E "lines|functions"
echo "per file, uncovered lines and functions never called: $out/uncovered.txt"
echo "browsable: $out/html/index.html"
if [ "$suite" -ne 0 ]; then
  echo "coverage: the test suite failed (ctest exit $suite): the numbers above cover a failing run" >&2
  exit "$suite"
fi
