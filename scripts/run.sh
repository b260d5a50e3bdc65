#!/usr/bin/env bash
# The main job: builds tclvm, then runs the missing-data experiment (Table 1 of the paper).
# Without --data it runs on the embedded generated gait; with --data DIR on CMU files
# (a folder holding 35.asf and 30fps/35_NN.amc, e.g. ../shared/data/cmu35).
# Every other flag goes to the experiment driver (see: build/experiments/missing_data --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root"
exec "$root/build/experiments/missing_data" --out "${TCLVM_OUT:-$root/out}" "$@"
