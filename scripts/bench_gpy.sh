#!/usr/bin/env bash
# GPy comparison for bench_fitc (issue 4). Makes its own virtual environment (never a test
# dependency), then times GPy on the Table 1 shape and prints the ratio to tclvm.
#   scripts/bench_gpy.sh [--tclvm-ms MS] [--data Y.npy] [--reps R]
# Without --tclvm-ms it runs bench_fitc (from $BUILD, default build/) to get the number.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
venv="${GPY_VENV:-$root/.venv-gpy}"
build="${BUILD:-$root/build}"
if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  # GPy 1.13 needs numpy < 2 and scipy < 1.14 (it uses scipy.linalg's removed names).
  "$venv/bin/pip" install --quiet "numpy<2" "scipy<1.14" matplotlib GPy  # GPy imports matplotlib at import time
fi
# One thread everywhere, as tclvm's CPU backend; glibc malloc kept from returning big
# blocks to the OS between evaluations (numpy allocates N x M temporaries each call).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
export MALLOC_MMAP_THRESHOLD_=268435456 MALLOC_TRIM_THRESHOLD_=1073741824
args=("$@")
if [[ " ${args[*]-} " != *" --tclvm-ms "* ]]; then
  if [[ -x "$build/experiments/bench_fitc" ]]; then
    line="$("$build/experiments/bench_fitc" --devices cpu --iterations 0 --no-scaling | grep 'ms per objective' | head -1)"
    echo "tclvm: $line"
    ms="$(echo "$line" | awk '{print $2}')"
    args+=(--tclvm-ms "$ms")
  fi
fi
exec "$venv/bin/python" "$here/bench_gpy.py" "${args[@]}"
