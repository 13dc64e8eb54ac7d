#!/usr/bin/env bash
# Accuracy against cost of the Jerves study's biaxial runs (issue #24; docs/accuracy_vs_cost.md,
# "Biaxial compression of the Jerves study"): cases/jerves2021/biaxial.prm (1438 dense discs) at
# mu = 0.5 and 0.01 with the knobs that cost time changed one at a time, against a reference run
# at half the inertial number and half the time step (and a finer run at a quarter of the
# inertial number, to show how far the reference is converged); a second sample (Seed = 2) at the
# study's settings gives the sample-to-sample scatter the errors are to be read against.
#   tests/benchmarks/biaxial_cost.sh [variants, default all] [frictions, default "0.5 0.01"]
# Runs two at a time (the two frictions of a variant side by side, one core each), into
# results/biaxial_cost/<variant>_mu<mu>/, then prints the markdown table (biaxial_cost.py).
# A variant whose summary.json is complete is not run again (delete its folder to rerun).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
declare -A sets=(
  [reference]="Biaxial/Axial strain rate=0.00833;Time stepping/Time step=6e-4"
  [study]=""
  [seed2]="Sample/Seed=2"
  [rate_x2]="Biaxial/Axial strain rate=0.03332"
  [step_x2]="Time stepping/Time step=2.4e-3"
  [strain_4pc]="Biaxial/Final axial strain=0.04"
  [rate_x2_step_x2]="Biaxial/Axial strain rate=0.03332;Time stepping/Time step=2.4e-3"
  [rate_half]="Biaxial/Axial strain rate=0.00833"
  [rate_half_step_x2]="Biaxial/Axial strain rate=0.00833;Time stepping/Time step=2.4e-3"
  [step_half]="Time stepping/Time step=6e-4"
  [finer]="Biaxial/Axial strain rate=0.004165;Time stepping/Time step=6e-4"
)
variants="${1:-study seed2 rate_x2 step_x2 strain_4pc rate_x2_step_x2 rate_half rate_half_step_x2 step_half reference finer}"
frictions="${2:-0.5 0.01}"
for v in $variants; do [ -n "${sets[$v]+x}" ] || { echo "$0: unknown variant '$v' (valid: ${!sets[*]})" >&2; exit 2; }; done
[ -x build/softgrains ] || { echo "$0: build/softgrains missing: run scripts/setup.sh first" >&2; exit 1; }
run() {
  local v="$1" mu="$2" out="results/biaxial_cost/${1}_mu${2}" args=() s
  if [ -f "$out/summary.json" ] && grep -q '"complete": true' "$out/summary.json"; then return 0; fi
  IFS=';' read -ra list <<< "${sets[$v]}"
  for s in "${list[@]}"; do args+=(--set "$s"); done
  mkdir -p "$out"
  build/softgrains cases/jerves2021/biaxial.prm --set "Materials/Grain friction=$mu" --set "Output/Directory=$out" \
    "${args[@]}" > /dev/null || { echo "biaxial_cost: $v mu = $mu FAILED (see $out/log)" >&2; return 1; }
  echo "biaxial_cost: $v mu = $mu done"
}
status=0
for v in $variants; do
  pids=()
  for mu in $frictions; do run "$v" "$mu" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
done
/usr/bin/python3 tests/benchmarks/biaxial_cost.py results/biaxial_cost $frictions
exit "$status"
