#!/usr/bin/env bash
# A rank other than 0 fails during an evaluation with an error that is not numerical
# (tests/mpi/mpi_abort.cpp injects it): the job must end through MpiWorld::abort, within a
# time bound (no rank left waiting in a collective), exit non-zero, and its stderr must
# name the failing rank and its message. On 2 ranks (rank 1 of 2) and 3 (rank 1 of 3,
# with rank 2 also waiting).
# Usage: abort.sh MPI_ABORT "MPIRUN FLAGS... -np"
set -euo pipefail
exe=$1
read -r -a mpirun <<<"$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
bound=60  # seconds; the job itself takes about one (two small evaluations)

for np in 2 3; do
  echo "== -np $np, rank 1 fails"
  start=$(date +%s.%N)
  status=0
  timeout -k 5 "$bound" "${mpirun[@]}" "$np" "$exe" 1 >"$work/out" 2>"$work/err" || status=$?
  took=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
  cat "$work/out"
  [ "$status" -ne 124 ] && [ "$status" -ne 137 ] || fail "the job still ran after $bound s (a rank left waiting): $(cat "$work/err")"
  [ "$status" -ne 0 ] || fail "the job exited 0 after rank 1 failed"
  grep -q "^evaluation 1 on $np ranks: .*(rel " "$work/out" || fail "the evaluation before the failure did not agree: $(cat "$work/out" "$work/err")"
  grep -q "evaluation 2 returned\|served past" "$work/out" && fail "a rank went on after the failure: $(cat "$work/out")"
  expected="tclvm (MPI rank 1 of $np): error: injected by mpi_abort: the row statistics could not be read back from the device; ending the job"
  grep -qF "$expected" "$work/err" || fail "stderr does not name rank 1 and its error: $(cat "$work/err")"
  echo "exit status $status after $took s; stderr: $(grep -F "tclvm (MPI rank" "$work/err")"
done
echo "all agree"
