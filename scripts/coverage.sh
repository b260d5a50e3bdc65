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
# functions with no call (demangled), from the FN:, FNDA: and DA: records of the trace.
# A function counts once per source definition (its file and line): gcov lists each compiled
# copy of a constructor or destructor (complete, base, deleting) apart, and none at all of a
# copy inlined into its caller. So a function is called when any copy of it was, or when its
# first line ran (inlined). The last line is the total over lib/.
awk -v root="$root/" '
  function flush(   r, l) {
    if (file == "") return
    for (r = 1; r <= nf; ++r) {
      l = fl[r]
      if (fcount[l] > 0 || dahit[l] > 0) ++fhit
      else uncalled[++nuncalled] = fname[l] " (line " l ")"
    }
    printf "%-48s %5d/%-5d lines %6.1f%%   %3d/%-3d functions\n", file, hit, found,
           found ? 100 * hit / found : 100, fhit, nf
    if (ranges != "") print "    uncovered lines: " ranges
    for (r = 1; r <= nuncalled; ++r) print "    never called: " uncalled[r]
    total_f += nf; total_fhit += fhit
  }
  function add_range() {
    if (start == 0) return
    ranges = ranges (ranges == "" ? "" : ",") (start == last ? start : start "-" last)
    start = 0
  }
  /^SF:/ { file = substr($0, 4); sub(root, "", file); hit = found = fhit = nf = 0
           ranges = ""; start = 0; nuncalled = 0
           delete fnline; delete fcount; delete fname; delete fl; delete dahit; next }
  /^FN:/ { split(substr($0, 4), a, ","); fnline[a[2]] = a[1]; next }
  /^FNDA:/ { split(substr($0, 6), a, ","); l = fnline[a[2]]
             if (!(l in fcount)) { fcount[l] = 0; fname[l] = a[2]; fl[++nf] = l }
             fcount[l] += a[1]; next }
  /^DA:/ { split(substr($0, 4), a, ","); ++found; dahit[a[1]] = a[2]
           if (a[2] > 0) { ++hit; next }
           if (start != 0 && a[1] == last + 1) { last = a[1]; next }
           add_range(); start = last = a[1]; next }
  /^end_of_record/ { add_range(); flush(); file = ""; next }
  END { printf "source functions called: %.1f%% (%d of %d: any compiled copy called, or inlined and run)\n",
        total_f ? 100 * total_fhit / total_f : 100, total_fhit, total_f }
' "$out/lib.info" | c++filt > "$out/uncovered.txt"

genhtml --quiet "$out/lib.info" --output-directory "$out/html" --title "tclvm lib/" >/dev/null 2>&1 ||
  echo "coverage: genhtml failed; the text report is complete"

echo
echo "coverage of lib/ ($(date -u +%Y-%m-%d), $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo 'no git')):"
lcov --summary "$out/lib.info" 2>&1 | grep -E "lines|functions"
echo "  $(tail -n 1 "$out/uncovered.txt")"
echo "per file, uncovered lines and functions never called: $out/uncovered.txt"
echo "browsable: $out/html/index.html"
if [ "$suite" -ne 0 ]; then
  echo "coverage: the test suite failed (ctest exit $suite): the numbers above cover a failing run" >&2
  exit "$suite"
fi
