#!/usr/bin/env bash
# The main job: builds tclvm, then runs the missing-data experiment (Table 1 of the paper):
# the nearest-neighbour row and the GP-LVM rows for q = 3, 4, 5, both reconstructions.
# Without --data it runs on the embedded generated gait; with --data DIR on CMU files
# (a folder holding 35.asf and 30fps/35_NN.amc, e.g. ../shared/data/cmu35).
# Results go to out/ in this checkout unless --out DIR is given (relative to where you are).
# Every other flag goes to the experiment driver (see: build/experiments/missing_data --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
# The whole table (nearest neighbour and the GP-LVM rows) unless --method is given;
# out/ of the checkout unless --out is given.
method=(--method all)
out=(--out "$root/out")
for a in "$@"; do
  case "$a" in
    --method|--method=*) method=() ;;
    --out|--out=*) out=() ;;
  esac
done
exec "$root/build/experiments/missing_data" "${method[@]}" "${out[@]}" "$@"
