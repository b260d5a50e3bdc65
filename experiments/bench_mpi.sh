#!/usr/bin/env bash
# Strong scaling of `tclvm train` over MPI ranks (README "Many machines (MPI)"): one data
# set trained for a few L-BFGS iterations in one process and on 2, ... ranks; prints each
# run's ms per evaluation (the last progress line), its ratio to one process, and where
# each rank's time went.
# Usage: experiments/bench_mpi.sh [--table1 [CMU35_DIR]] [--table1-model] [BUILD_DIR] [FPS] [M] [ITERATIONS] [RANKS...]
#   defaults: build 150 200 5 2    (FPS 150 gives N = 97,310 generated frames)
#   --table1: Table 1's training set (CMU-35's 31 training trials from CMU35_DIR, else the
#   embedded generated gait, as `missing_data` takes them) with Table 1's mapping (FITC,
#   q = 3, 100 tied inducing points, rbf + bias + white) instead of the generated 20 subjects;
#   FPS is then unused.
#   --table1-model: on either data set, Table 1's whole model (the flags of the README's
#   Table 1 command over MPI ranks): the MLP back-constraint (mlp:10, mapped on rank 0),
#   FITC GPDM dynamics on differences with M inducing points, q = 3, no latent prior and
#   no hyperprior. Without it the model is the FITC mapping alone (with the N(0, I) prior
#   on X for the generated trials).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
table1=""
table1_dir=""
table1_model=""
while [ "${1:-}" = "--table1" ] || [ "${1:-}" = "--table1-model" ]; do
  if [ "$1" = "--table1-model" ]; then
    table1_model=1
    shift
    continue
  fi
  table1=1
  shift
  if [ -n "${1:-}" ] && [ -d "$1/30fps" -o -f "$1/35_01.amc" -o -d "$1/cmu35" ]; then table1_dir=$1; shift; fi
done
build=${1:-$root/build}
fps=${2:-150}
M=${3:-$([ -n "$table1" ] && echo 100 || echo 200)}
iterations=${4:-5}
shift $(( $# < 4 ? $# : 4 ))
ranks=("${@:-2}")
tclvm=$build/tools/tclvm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Root may start ranks (CI and containers run as root); ranks on one host share memory.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe --mca btl self,vader -np)

if [ -n "$table1" ]; then
  # The published model's objective: no latent prior, no hyperpriors (README, Table 1).
  data=(--no-latent-prior --no-hyperprior)
  [ -n "$table1_dir" ] && data+=(--data "$table1_dir")
  label="Table 1's training set (${table1_dir:-the embedded generated gait}), q = 3, M = $M tied, rbf + bias + white"
else
  "$tclvm" generate --out "$work/gen" --subjects 20 --fps "$fps" >/dev/null
  data=(--data "$work"/gen/*/*.amc)
  label="$(( ${#data[@]} - 1 )) generated trials at $fps fps; M = $M"
fi
model=()
if [ -n "$table1_model" ]; then
  model=(--latent-dim 3 --back-constraint mlp:10 --dynamics gp-fitc --dynamics-diff --dynamics-inducing "$M")
  [ -n "$table1" ] || model+=(--no-latent-prior --no-hyperprior)
  label="$label; Table 1's model: mlp:10 back-constraint, FITC GPDM dynamics on differences (M = $M)"
fi
echo "data: $label; $iterations iterations; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
one_ms=""
run() {  # label, command...
  local label=$1
  shift
  local log=$work/$label.log
  local TIMEFORMAT="%R s wall, %U s user + %S s system CPU (every rank, data loading included)"
  { time "$@" train "${data[@]}" "${model[@]}" --inducing "$M" --iterations "$iterations" --device cpu \
      --out "$work/$label.tclvm" >"$log" 2>&1 || { cat "$log"; exit 1; }; } 2>"$work/$label.time"
  echo "== $label"
  grep -E "^data:|^MPI" "$log" || true
  grep -E "^iter " "$log" | tail -1
  # ms per evaluation over the run (the last progress line's average), against one process.
  local ms
  ms=$(grep -E "^iter " "$log" | tail -1 | sed 's/.* \([0-9.]*\) ms\/iter.*/\1/')
  [ -z "$one_ms" ] && one_ms=$ms
  echo "ms per evaluation: $ms, $(awk -v a="$ms" -v b="$one_ms" 'BEGIN { printf "%.2f", a / b }') x one process's"
  grep -E "; objective" "$log" | sed 's/.*; objective/objective/'
  cat "$work/$label.time"
}
run one-process "$tclvm"
for P in "${ranks[@]}"; do run "ranks-$P" "${mpirun[@]}" "$P" "$tclvm"; done
