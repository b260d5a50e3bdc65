#!/usr/bin/env bash
# Table 1's q = 3 row (the authors' procedure, the published configuration) trained under
# different summation orders of FITC's row sums, on both backends: the spread a Table 1
# number has when nothing but the order of floating-point additions changes. The fused
# passes' knobs (TCLVM_FITC_TUNING, lib/compute/opencl/tuning.cpp) change only how the rows
# are grouped into partial sums: rows per block on the CPU backend; rows per step and
# work-items on OpenCL. Every configuration is deterministic run to run.
#   bash scripts/table1_spread.sh --data ../shared/data/cmu35 [--out DIR] [--latent-dims Q]
# Prints one line per configuration (objective, authors' leg / body), then per device and
# overall: min-max, median, mean and standard deviation of the two errors.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD:-$root/build}"
data="" out="$root/out/table1-spread" q=3
while [[ $# -gt 0 ]]; do
  case $1 in
    --data) data=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --latent-dims) q=$2; shift 2 ;;
    -h|--help) sed -n '2,10s/^# \{0,1\}//p' "$0"; exit 0 ;;
    *) echo "table1_spread: unknown argument '$1' (accepted: --data DIR, --out DIR, --latent-dims Q)" >&2; exit 2 ;;
  esac
done
driver="$build/experiments/missing_data"
[[ -x $driver ]] || { echo "table1_spread: $driver not found; build first (scripts/build.sh)" >&2; exit 1; }
data_args=()
[[ -n $data ]] && data_args=(--data "$data")

# device | TCLVM_FITC_TUNING ("" = the tuning table's default)
configs=(
  "opencl|" "opencl|rows=16" "opencl|rows=24" "opencl|rows=40" "opencl|rows=64"
  "opencl|items=2" "opencl|items=3" "opencl|items=6" "opencl|items=8"
  "cpu|" "cpu|rows=16" "cpu|rows=32" "cpu|rows=64" "cpu|rows=128" "cpu|rows=192" "cpu|rows=512"
)
mkdir -p "$out"
results="$out/spread.txt"
: > "$results"
start=$SECONDS
n=0
for c in "${configs[@]}"; do
  device=${c%%|*} tuning=${c#*|}
  label="$device${tuning:+ $tuning}"
  n=$((n + 1))
  dir="$out/${device}_${tuning:-default}"
  log="$(TCLVM_FITC_TUNING="$tuning" "$driver" --method gplvm --latent-dims "$q" --reconstruction authors \
           "${data_args[@]}" --device "$device" --out "$dir" 2>&1)" || {
    echo "$log" >&2
    echo "table1_spread: $label failed (above)" >&2
    exit 1
  }
  objective="$(echo "$log" | sed -n 's/.*trained in .*objective \([-0-9.e+]*\).*/\1/p' | head -1)"
  row="$(echo "$log" | awk '$1 == "GP-LVM" && $4 == "authors" {print $7, $8; exit}')"
  [[ -n $row && -n $objective ]] || { echo "$log" >&2; echo "table1_spread: no authors' row for $label" >&2; exit 1; }
  printf '%-20s objective %10s  leg %s  body %s   (%d/%d, %d s)\n' "$label" "$objective" ${row} "$n" "${#configs[@]}" \
    $((SECONDS - start))
  echo "$device $objective $row" >> "$results"
done

# min-max, median, mean, sd of column `col` of the rows whose device matches `dev` ("" all).
stats() {
  awk -v dev="$1" -v col="$2" '$1 ~ "^" dev {v[n++] = $col; s += $col}
    END {
      for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (v[j] < v[i]) {t = v[i]; v[i] = v[j]; v[j] = t}
      m = s / n; for (i = 0; i < n; i++) ss += (v[i] - m) ^ 2
      med = n % 2 ? v[(n - 1) / 2] : (v[n / 2 - 1] + v[n / 2]) / 2
      sd = n > 1 ? sqrt(ss / (n - 1)) : 0  # (a ">" among printf arguments would redirect)
      printf "%.2f-%.2f, median %.2f, mean %.2f, sd %.2f", v[0], v[n - 1], med, m, sd
    }' "$results"
}
echo "q = $q, the authors' procedure, over the summation orders above (RMS degrees):"
for dev in opencl cpu ""; do
  count="$(awk -v dev="$dev" '$1 ~ "^" dev' "$results" | wc -l)"
  printf '  %-7s %2d runs  leg %s   body %s\n' "${dev:-all}" "$count" "$(stats "$dev" 3)" "$(stats "$dev" 4)"
done
echo "total time $((SECONDS - start)) s"
