#!/usr/bin/env bash
# `mpirun -np P tclvm train` end to end, on the embedded generated gait (tests/CMakeLists.txt):
#  1. -np 2 trains the same model as one process in 20 iterations (objective to 1e-9),
#     with parameters held by --fix, with FITC GPDM dynamics (whose checkpoint then
#     resumes on 3 ranks as in one process) and with an MLP back-constraint (alone, with
#     --fix on its weights, and in the Table 1 structure); a model with the exact GP
#     dynamics or the exact GP mapping is refused, naming its flag and what is supported;
#  2. a rank killed (SIGKILL) mid-training ends the whole job with an error naming it, and
#     the last checkpoint rank 0 wrote is intact (tclvm info reads and checks it);
#  3. that checkpoint resumes with another P (-np 3) to the same result as one process;
#  4. Ctrl-C (SIGINT to mpirun: the ranks have process groups of their own, so a terminal
#     signals mpirun alone): mpirun sends SIGTERM to every rank and kills them
#     odls_base_sigkill_timeout seconds later; within that
#     time rank 0 writes the model where its segment began, and resuming it on 2 ranks
#     gives the uninterrupted one-process run;
#  5. SIGINT to rank 0 alone: the job ends cleanly (exit 130, no kill), the model written.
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
fail() { echo "FAIL: $*" >&2; exit 1; }  # stderr: also from inside $(...)
common=(--inducing 25 --device cpu)
# The final objective of a run's brief report ("objective A -> B": B).
final_objective() { sed -n 's/.*; objective .* -> \([^ ]*\)$/\1/p' "$1" | tail -1; }
same() {  # relative difference of two numbers below $3
  awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(d <= tol * s) }'
}

# Trains NAME in one process and on 2 ranks for ITERATIONS with the extra flags, and
# checks that both reach the same objective and the same model (tclvm info).
same_on_two_ranks() {  # NAME ITERATIONS FLAGS...
  local name=$1 iterations=$2
  shift 2
  "$tclvm" train "${common[@]}" "$@" --iterations "$iterations" --out "$work/$name-1.tclvm" >"$work/$name-1.log"
  "${mpirun[@]}" 2 "$tclvm" train "${common[@]}" "$@" --iterations "$iterations" --out "$work/$name-2.tclvm" \
    >"$work/$name-2.log"
  grep -q "MPI: 2 ranks" "$work/$name-2.log" || fail "the 2-rank run did not say it ran on 2 ranks: $(cat "$work/$name-2.log")"
  local a b
  a=$(final_objective "$work/$name-1.log"); b=$(final_objective "$work/$name-2.log")
  echo "one process: $a, 2 ranks: $b"
  same "$b" "$a" 1e-9 || fail "2 ranks reached objective $b, one process $a"
  diff <("$tclvm" info "$work/$name-1.tclvm" | tail -n +2) <("$tclvm" info "$work/$name-2.tclvm" | tail -n +2) ||
    fail "tclvm info of the two models differs"
}

echo "== 1. 20 iterations on 2 ranks and in one process"
same_on_two_ranks plain 20

echo "== 1b. --fix on 2 ranks and in one process"
same_on_two_ranks fix 10 --fix "mapping.log white.variance" --fix "X[*,0]"
grep -q "^fixed: " "$work/fix-2.log" || fail "the 2-rank run did not say what it held fixed: $(cat "$work/fix-2.log")"

echo "== 1c. GPDM dynamics (FITC) on 2 ranks and in one process; resumed on 3 ranks, split by sequences"
same_on_two_ranks gpdm 10 --dynamics gp-fitc --dynamics-diff --dynamics-inducing 12 --checkpoint-every 5
cp "$work/gpdm-2.tclvm" "$work/gpdm-r1.tclvm"
cp "$work/gpdm-2.tclvm" "$work/gpdm-r3.tclvm"
"$tclvm" train --device cpu --resume "$work/gpdm-r1.tclvm" --iterations 20 --checkpoint-every 5 \
  --out "$work/gpdm-r1.tclvm" >"$work/gpdm-r1.log"
"${mpirun[@]}" 3 "$tclvm" train --device cpu --resume "$work/gpdm-r3.tclvm" --iterations 20 --checkpoint-every 5 \
  --out "$work/gpdm-r3.tclvm" >"$work/gpdm-r3.log"
grep -q "MPI: 3 ranks" "$work/gpdm-r3.log" || fail "the resumed GPDM run did not run on 3 ranks: $(cat "$work/gpdm-r3.log")"
a=$(final_objective "$work/gpdm-r1.log"); b=$(final_objective "$work/gpdm-r3.log")
echo "GPDM resumed in one process: $a, on 3 ranks: $b"
same "$b" "$a" 1e-9 || fail "the GPDM model resumed on 3 ranks reached $b, in one process $a"

echo "== 1d. back-constraints, mapped on rank 0: the MLP with its output biases fixed; the Table 1 structure"
same_on_two_ranks mlp 10 --back-constraint mlp:10 --fix "back_constraint.mlp0.b2*"
grep -q "^back-constraint: " "$work/mlp-2.log" || fail "the 2-rank run did not say its back-constraint: $(cat "$work/mlp-2.log")"
same_on_two_ranks table1 10 --latent-dim 3 --back-constraint mlp:10 --dynamics gp-fitc --dynamics-diff \
  --dynamics-inducing 12

echo "== 1e. models whose terms link rows across ranks are refused, naming the flag"
for flags in "--dynamics gp" "--approx full"; do
  read -r -a f <<<"$flags"
  status=0
  "${mpirun[@]}" 2 "$tclvm" train "${common[@]}" "${f[@]}" --iterations 2 --out "$work/refused.tclvm" \
    >"$work/refused.log" 2>&1 || status=$?
  [ "$status" -ne 0 ] || fail "mpirun -np 2 with $flags exited 0"
  grep -q -- "(${f[0]}" "$work/refused.log" || fail "the refusal of $flags does not name ${f[0]}: $(cat "$work/refused.log")"
  grep -q "Over MPI ranks tclvm trains the FITC mapping" "$work/refused.log" ||
    fail "the refusal of $flags does not say what is supported: $(cat "$work/refused.log")"
  [ ! -e "$work/refused.tclvm" ] || fail "the refused run with $flags wrote its --out"
  echo "$flags: $(grep -m1 -o "error: training over MPI ranks[^;]*; [^.]*" "$work/refused.log")"
done

echo "== 1f. learned output scales are refused over ranks, naming the flag"
status=0
"${mpirun[@]}" 2 "$tclvm" train "${common[@]}" --learn-scales --iterations 2 --out "$work/refused.tclvm" \
  >"$work/refused.log" 2>&1 || status=$?
[ "$status" -ne 0 ] || fail "mpirun -np 2 with --learn-scales exited 0"
grep -q -- "learned output scales (--learn-scales) are not split across ranks" "$work/refused.log" ||
  fail "the refusal of --learn-scales does not say why: $(cat "$work/refused.log")"
[ ! -e "$work/refused.tclvm" ] || fail "the refused run with --learn-scales wrote its --out"

# Starts a long 2-rank training in the background (job = its mpirun; extra mpirun flags
# first) and returns once it has written its first checkpoint, so that a signal lands in
# the middle of training.
start_long_run() {  # OUT LOG [MPIRUN FLAGS...]
  local out=$1 log=$2
  shift 2
  "${mpirun[@]:0:${#mpirun[@]}-1}" "$@" "${mpirun[-1]}" 2 "$tclvm" train "${common[@]}" --iterations 100000 \
    --checkpoint-every 5 --out "$out" >"$log" 2>&1 &
  job=$!
  for _ in $(seq 600); do
    [ -f "$out" ] && return 0
    kill -0 "$job" 2>/dev/null || fail "training ended before its first checkpoint: $(cat "$log")"
    sleep 0.1
  done
  fail "no checkpoint after 60 s"
}
# The pid of rank R of the job: the child of mpirun whose environment says so.
rank_pid() {  # R
  local pid
  for pid in $(pgrep -P "$job"); do
    if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1"; then echo "$pid"; return 0; fi
  done
  fail "rank $1 not found among mpirun's children"
}
# Waits for the job to end (at most 60 s); its exit status in $status.
wait_job() {
  for _ in $(seq 600); do kill -0 "$job" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$job" 2>/dev/null && fail "the job still runs 60 s after the signal"
  status=0
  wait "$job" || status=$?
  job=""
}
# The model rank 0 wrote on the signal: intact, recording it; prints its iterations.
signal_model_iterations() {  # MODEL LOG
  grep -q "stopped by SIG" "$2" || fail "rank 0 did not stop on the signal: $(cat "$2")"
  grep -q "^wrote $1" "$2" || fail "rank 0 did not write the model after the signal: $(cat "$2")"
  "$tclvm" info "$1" >"$1.info" || fail "the model written at the signal is not intact: $(cat "$1.info")"
  grep -q "^  training: .*SIGNAL" "$1.info" || fail "the model does not record the signal: $(cat "$1.info")"
  sed -n 's/^  training: \([0-9]*\) iterations.*/\1/p' "$1.info"
}

echo "== 2. a rank killed during training"
start_long_run "$work/killed.tclvm" "$work/killed.log"
kill -KILL "$(rank_pid 1)"
wait_job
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

echo "== 4. Ctrl-C: SIGINT to mpirun"
# 3 s for rank 0 to finish its evaluation and write (mpirun's default is 1 s; README).
start_long_run "$work/ctrlc.tclvm" "$work/ctrlc.log" --mca odls_base_sigkill_timeout 3
kill -INT "$job"
wait_job
echo "mpirun exit status $status; rank 0's last words:"
grep -A3 "^SIGNAL" "$work/ctrlc.log" || true
[ "$status" -ne 0 ] || fail "mpirun exited 0 after Ctrl-C"
kept=$(signal_model_iterations "$work/ctrlc.tclvm" "$work/ctrlc.log")
target=$((kept + 10))
"${mpirun[@]}" 2 "$tclvm" train --device cpu --resume "$work/ctrlc.tclvm" --iterations "$target" --checkpoint-every 5 \
  --out "$work/ctrlc.tclvm" >"$work/ctrlc_resumed.log"
"$tclvm" train "${common[@]}" --iterations "$target" --checkpoint-every 5 --out "$work/straight.tclvm" >"$work/straight.log"
a=$(final_objective "$work/straight.log"); b=$(final_objective "$work/ctrlc_resumed.log")
echo "kept iteration $kept; resumed on 2 ranks to $target: $b, uninterrupted in one process: $a"
same "$b" "$a" 1e-9 || fail "the resumed run reached $b, the uninterrupted one $a"

echo "== 5. SIGINT to rank 0 alone"
start_long_run "$work/rank0.tclvm" "$work/rank0.log"
kill -INT "$(rank_pid 0)"
wait_job
echo "mpirun exit status $status"
[ "$status" -eq 130 ] || fail "the job ended with status $status, not rank 0's 130: $(cat "$work/rank0.log")"
grep -q "signal\|Killed" "$work/rank0.log" && fail "a rank was killed: $(cat "$work/rank0.log")"
kept=$(signal_model_iterations "$work/rank0.tclvm" "$work/rank0.log")
echo "model written at iteration $kept"
echo "all agree"
