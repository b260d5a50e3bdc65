#!/usr/bin/env bash
# The main job: builds tclvm, then runs the missing-data experiment (Table 1 of the paper):
# the nearest-neighbour row and the GP-LVM rows for q = 3, 4, 5, both reconstructions.
# Without --data it runs on the embedded generated gait; with --data DIR on CMU files
# (a folder holding 35.asf and 30fps/35_NN.amc, e.g. ../shared/data/cmu35).
# Every other flag goes to the experiment driver (see: build/experiments/missing_data --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root"
# The whole table (nearest neighbour and the GP-LVM rows) unless --method is given.
method=(--method all)
for a in "$@"; do
  case "$a" in --method|--method=*) method=() ;; esac
done
exec "$root/build/experiments/missing_data" "${method[@]}" --out "${TCLVM_OUT:-$root/out}" "$@"
