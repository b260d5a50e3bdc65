#!/usr/bin/env bash
# `mpirun -np P tclvm train` end to end, on the embedded generated gait (tests/CMakeLists.txt):
#  1. -np 2 trains the same model as one process in 20 iterations (objective to 1e-9),
#     and with parameters held by --fix;
#  2. a rank killed (SIGKILL) mid-training ends the whole job with an error naming it, and
#     the last checkpoint rank 0 wrote is intact (tclvm info reads and checks it);
#  3. that checkpoint resumes with another P (-np 3) to the same result as one process.
# Usage: train_cli.sh TCLVM "MPIRUN FLAGS... -np"
set -euo pipefail
tclvm=$1
read -r -a mpirun <<<"$2"
work=$(mktemp -d)
job=""
cleanup() {
  [ -n "$job" ] && kill "$job" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
common=(--inducing 25 --device cpu)
# The final objective of a run's brief report ("objective A -> B": B).
final_objective() { sed -n 's/.*; objective .* -> \([^ ]*\)$/\1/p' "$1" | tail -1; }
same() {  # relative difference of two numbers below $3
  awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(d <= tol * s) }'
}

echo "== 1. 20 iterations on 2 ranks and in one process"
"$tclvm" train "${common[@]}" --iterations 20 --out "$work/one.tclvm" >"$work/one.log"
"${mpirun[@]}" 2 "$tclvm" train "${common[@]}" --iterations 20 --out "$work/two.tclvm" >"$work/two.log"
grep -q "MPI: 2 ranks" "$work/two.log" || fail "the 2-rank run did not say it ran on 2 ranks: $(cat "$work/two.log")"
a=$(final_objective "$work/one.log"); b=$(final_objective "$work/two.log")
echo "one process: $a, 2 ranks: $b"
same "$b" "$a" 1e-9 || fail "2 ranks reached objective $b, one process $a"
diff <("$tclvm" info "$work/one.tclvm" | tail -n +2) <("$tclvm" info "$work/two.tclvm" | tail -n +2) ||
  fail "tclvm info of the two models differs"

echo "== 1b. --fix on 2 ranks and in one process"
fix=(--fix "mapping.log white.variance" --fix "X[*,0]")
"$tclvm" train "${common[@]}" "${fix[@]}" --iterations 10 --out "$work/fix1.tclvm" >"$work/fix1.log"
"${mpirun[@]}" 2 "$tclvm" train "${common[@]}" "${fix[@]}" --iterations 10 --out "$work/fix2.tclvm" >"$work/fix2.log"
grep -q "^fixed: " "$work/fix2.log" || fail "the 2-rank run did not say what it held fixed: $(cat "$work/fix2.log")"
a=$(final_objective "$work/fix1.log"); b=$(final_objective "$work/fix2.log")
echo "with --fix, one process: $a, 2 ranks: $b"
same "$b" "$a" 1e-9 || fail "with --fix 2 ranks reached objective $b, one process $a"
diff <("$tclvm" info "$work/fix1.tclvm" | tail -n +2) <("$tclvm" info "$work/fix2.tclvm" | tail -n +2) ||
  fail "tclvm info of the two --fix models differs"

echo "== 2. a rank killed during training"
"${mpirun[@]}" 2 "$tclvm" train "${common[@]}" --iterations 100000 --checkpoint-every 5 \
  --out "$work/killed.tclvm" >"$work/killed.log" 2>&1 &
job=$!
for _ in $(seq 600); do
  [ -f "$work/killed.tclvm" ] && break
  kill -0 "$job" 2>/dev/null || fail "training ended before its first checkpoint: $(cat "$work/killed.log")"
  sleep 0.1
done
[ -f "$work/killed.tclvm" ] || fail "no checkpoint after 60 s"
# Rank 1: the child of mpirun whose environment says so.
victim=""
for pid in $(pgrep -P "$job"); do
  if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$pid; fi
done
[ -n "$victim" ] || fail "rank 1 not found among mpirun's children"
kill -KILL "$victim"
status=0
for _ in $(seq 600); do kill -0 "$job" 2>/dev/null || break; sleep 0.1; done
kill -0 "$job" 2>/dev/null && fail "the job still runs 60 s after rank 1 was killed"
wait "$job" || status=$?
job=""
echo "mpirun exit status $status; its last words:"
tail -n 6 "$work/killed.log"
[ "$status" -ne 0 ] || fail "mpirun exited 0 after a rank was killed"
grep -qi "signal 9\|killed" "$work/killed.log" || fail "mpirun did not say a rank was killed"
"$tclvm" info "$work/killed.tclvm" >"$work/info.log" || fail "the checkpoint is not intact: $(cat "$work/info.log")"
done_iterations=$(sed -n 's/^  training: \([0-9]*\) iterations.*/\1/p' "$work/info.log")
[ -n "$done_iterations" ] || fail "the checkpoint records no training: $(cat "$work/info.log")"
echo "checkpoint intact:$(grep "^  training:" "$work/info.log")"
target=$((done_iterations + 20))

echo "== 3. the checkpoint resumed on 3 ranks and in one process"
cp "$work/killed.tclvm" "$work/resume1.tclvm"
cp "$work/killed.tclvm" "$work/resume3.tclvm"
"$tclvm" train --device cpu --resume "$work/resume1.tclvm" --iterations "$target" --checkpoint-every 5 \
  --out "$work/resume1.tclvm" >"$work/resume1.log"
"${mpirun[@]}" 3 "$tclvm" train --device cpu --resume "$work/resume3.tclvm" --iterations "$target" --checkpoint-every 5 \
  --out "$work/resume3.tclvm" >"$work/resume3.log"
grep -q "MPI: 3 ranks" "$work/resume3.log" || fail "the resumed run did not run on 3 ranks: $(cat "$work/resume3.log")"
a=$(final_objective "$work/resume1.log"); b=$(final_objective "$work/resume3.log")
echo "resumed in one process: $a, on 3 ranks: $b"
same "$b" "$a" 1e-9 || fail "resumed on 3 ranks reached $b, in one process $a"
echo "all agree"
