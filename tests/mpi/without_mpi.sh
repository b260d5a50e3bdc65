#!/usr/bin/env bash
# A build without MPI (-DTCLVM_MPI=OFF, or no MPI found) started as a rank of a job
# refuses to train, saying why, and writes nothing (tests/CMakeLists.txt). The job is
# what mpirun's environment says (OMPI_COMM_WORLD_SIZE), so no mpirun is needed here.
# Usage: without_mpi.sh TCLVM
set -euo pipefail
tclvm=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
status=0
OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$tclvm" train --iterations 2 --inducing 10 --device cpu \
  --out "$work/m.tclvm" >"$work/log" 2>&1 || status=$?
cat "$work/log"
[ "$status" -ne 0 ] || fail "a rank of a 2-rank job trained with a build without MPI (exit 0)"
grep -q "built without MPI" "$work/log" || fail "the refusal does not say the build has no MPI"
[ ! -e "$work/m.tclvm" ] || fail "the refused run wrote its --out"
# One process of the same build trains as always.
"$tclvm" train --iterations 2 --inducing 10 --device cpu --out "$work/m.tclvm" >"$work/one.log" 2>&1 ||
  fail "one process did not train: $(cat "$work/one.log")"
echo "refused on a rank, trained in one process"
