#!/usr/bin/env bash
# GPy comparison for bench_fitc. Makes one virtual environment per GPy version (from
# Debian's /usr/bin/python3, never a test dependency), then times GPy's multi-output FITC
# and VarDTC sparse GP-LVMs through the optimiser's own objective call, checks their
# gradients, and prints the ratio to tclvm's CPU backend (scripts/bench_gpy.py says how).
#   scripts/bench_gpy.sh [--reps R] [--data Y.npy]
# Env: GPY_VERSIONS (default "1.13.2 1.15.0": the last to need numpy < 2, and PyPI's newest
#      here), BUILD (default build/), GPY_VENV_PREFIX (default .venv-gpy- in the checkout).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
build="${BUILD:-$root/build}"
base_python=/usr/bin/python3
[[ -x $base_python ]] || base_python="$(command -v python3)"
# Both sides on one thread (tclvm's CPU backend is single-threaded); glibc malloc kept from
# returning GPy's N x M temporaries to the OS between evaluations (its best times).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
export MALLOC_MMAP_THRESHOLD_=268435456 MALLOC_TRIM_THRESHOLD_=1073741824

if [[ ! -x "$build/experiments/bench_fitc" ]]; then
  echo "bench_gpy: $build/experiments/bench_fitc not found; build first (scripts/build.sh)" >&2
  exit 1
fi
# Same shape as bench_gpy.py's stand-in (the generated data; time depends on the shape).
line="$(env -u TCLVM_DATA "$build/experiments/bench_fitc" --device cpu --iterations 0 --no-scaling --reps 20 |
        grep 'ms per objective' | head -1)"
echo "tclvm: $line"
cpu_ms="$(echo "$line" | sed -n 's/.*process CPU \([0-9.]*\) ms each.*/\1/p')"

for version in ${GPY_VERSIONS:-1.13.2 1.15.0}; do
  venv="${GPY_VENV_PREFIX:-$root/.venv-gpy-}$version"
  if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import GPy" 2>/dev/null; then
    echo "bench_gpy: installing GPy $version into $venv"
    "$base_python" -m venv "$venv"
    "$venv/bin/pip" install --quiet --upgrade pip
    pins=()
    # GPy 1.13 needs numpy < 2 and scipy < 1.14 (it uses names scipy.linalg removed).
    [[ $version == 1.13.* ]] && pins=("numpy<2" "scipy<1.14")
    # GPy imports matplotlib at import time.
    "$venv/bin/pip" install --quiet "${pins[@]}" matplotlib "GPy==$version"
  fi
  "$venv/bin/python" "$here/bench_gpy.py" --tclvm-ms "$cpu_ms" "$@"
done
