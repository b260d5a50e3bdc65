#!/usr/bin/env bash
# GPy comparison for bench_fitc. Makes one virtual environment per GPy version
# (scripts/gpy_env.sh), then times GPy's multi-output FITC and VarDTC sparse GP-LVMs
# through the optimiser's own objective call, checks their gradients, and prints the ratio
# to tclvm's CPU backend, OpenCL and its default device (what a command gets without
# --device), all timed by bench_fitc in the same run (scripts/bench_gpy.py says how).
#   scripts/bench_gpy.sh [--reps R] [--data Y.npy]
# Env: GPY_VERSIONS (default "1.13.2 1.15.0": the last to need numpy < 2, and PyPI's newest
#      here), BUILD (default build/), GPY_VENV_PREFIX (default .venv-gpy- in the checkout).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
build="${BUILD:-$root/build}"
# Both sides on one thread, GPy's venvs and malloc settings: scripts/gpy_env.sh.
source "$here/gpy_env.sh"

if [[ ! -x "$build/experiments/bench_fitc" ]]; then
  echo "bench_gpy: $build/experiments/bench_fitc not found; build first (scripts/build.sh)" >&2
  exit 1
fi
# The CPU backend, OpenCL (fused FITC passes, then unfused) and the default device, on the
# shape of bench_gpy.py's stand-in (the generated data; time depends on the shape only).
# bench_fitc's rows end in: wall ms, CPU ms, ratio, GFLOP/s; each becomes
# --tclvm "LABEL=WALL_MS,CPU_MS" for bench_gpy.py.
table="$(env -u TCLVM_DATA "$build/experiments/bench_fitc" --device cpu,opencl,default --iterations 0 --no-scaling --reps 20)"
echo "$table"
tclvm_rows=()
while IFS= read -r row; do
  tclvm_rows+=(--tclvm "$row")
done < <(echo "$table" | awk '/^  [a-z]/ && NF >= 5 && $(NF-3) ~ /^[0-9.]+$/ && $(NF-2) ~ /^[0-9.]+$/ {
  label = $1; for (i = 2; i <= NF - 4; i++) label = label " " $i
  printf "%s=%s,%s\n", label, $(NF-3), $(NF-2) }')
if [[ ${#tclvm_rows[@]} -lt 4 ]]; then  # at least the CPU backend and the default device
  echo "bench_gpy: expected timing rows for cpu and the default device from bench_fitc, found $(( ${#tclvm_rows[@]} / 2 ))" >&2
  exit 1
fi

for version in ${GPY_VERSIONS:-1.13.2 1.15.0}; do
  python="$(gpy_python "$version")"
  "$python" "$here/bench_gpy.py" "${tclvm_rows[@]}" "$@"
done
