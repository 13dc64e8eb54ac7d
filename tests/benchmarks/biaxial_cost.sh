#!/usr/bin/env bash
# Accuracy against cost of the Jerves study's biaxial runs (issue #24; docs/accuracy_vs_cost.md,
# "Biaxial compression of the Jerves study"): cases/jerves2021/biaxial.prm (1438 dense discs) at
# mu = 0.5 and 0.01 with the inertial number I, the time step h and the final strain changed,
# against a reference run at I = 5e-4, h = 6e-4 (and a finer run at I = 2.5e-4, to show how far
# the reference is converged); a second sample (Seed = 2) gives the sample-to-sample scatter the
# differences are to be read against.
# The tolerance variants (*_tol*) shear one isotropic state (Biaxial/Preparation file
# results/biaxial_cost/n1438.preparation, written by the first of them) with the contact solver's
# tolerances and sweep cap changed, against a reference at 2.5e-5 / 2.5e-4 without the cap.
#   tests/benchmarks/biaxial_cost.sh [variants, default all; "tolerances" for the tolerance ones] [frictions, default "0.5 0.01"]
# Runs two at a time (the two frictions of a variant side by side, one core each), into
# results/biaxial_cost/<variant>_mu<mu>/, then prints the markdown table (biaxial_cost.py).
# A variant whose summary.json is complete is not run again (delete its folder to rerun).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
# Every variant sets the strain rate and the time step itself (rate = I / (d sqrt(rho / p0)) =
# I / 0.06; 0.01666 is the case's I = 1e-3, a hair below), so that the table does not move with
# the case file; the names say I, h and what else differs.
r25=0.004165; r5=0.00833; r1=0.01666; r2=0.03332
prep="Biaxial/Preparation file=$here/results/biaxial_cost/n1438.preparation"
declare -A sets=(
  [I5e-4_h6e-4]="Biaxial/Axial strain rate=$r5;Time stepping/Time step=6e-4"
  [I2.5e-4_h6e-4]="Biaxial/Axial strain rate=$r25;Time stepping/Time step=6e-4"
  [I1e-3_h6e-4]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4"
  [I1e-3_h1.2e-3]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=1.2e-3"
  [I1e-3_h1.2e-3_seed2]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=1.2e-3;Sample/Seed=2"
  [I1e-3_h1.2e-3_4pc]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=1.2e-3;Biaxial/Final axial strain=0.04"
  [I5e-4_h1.2e-3]="Biaxial/Axial strain rate=$r5;Time stepping/Time step=1.2e-3"
  [I2e-3_h1.2e-3]="Biaxial/Axial strain rate=$r2;Time stepping/Time step=1.2e-3"
  [I5e-4_h2.4e-3]="Biaxial/Axial strain rate=$r5;Time stepping/Time step=2.4e-3"
  [I1e-3_h2.4e-3]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=2.4e-3"
  [I2e-3_h2.4e-3]="Biaxial/Axial strain rate=$r2;Time stepping/Time step=2.4e-3"
  # The contact solver's tolerances (quadratic / maximum norm) and sweep cap, on one isotropic
  # state: the study's settings, all reading the preparation file the first one writes.
  [I1e-3_h6e-4_tol1e-4]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4;$prep"
  [I1e-3_h6e-4_tol2.5e-5_cap3e4]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4;$prep;Contact solver/Tolerance=2.5e-5;Contact solver/Maximum norm tolerance=2.5e-4;Contact solver/Maximum sweeps=30000"
  [I1e-3_h6e-4_tol1e-4_cap3e4]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4;$prep;Contact solver/Maximum sweeps=30000"
  [I1e-3_h6e-4_tol1e-3]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4;$prep;Contact solver/Tolerance=1e-3;Contact solver/Maximum norm tolerance=1e-2"
  [I1e-3_h6e-4_tol1e-2]="Biaxial/Axial strain rate=$r1;Time stepping/Time step=6e-4;$prep;Contact solver/Tolerance=1e-2;Contact solver/Maximum norm tolerance=1e-1"
)
tolerances="I1e-3_h6e-4_tol1e-4 I1e-3_h6e-4_tol2.5e-5_cap3e4 I1e-3_h6e-4_tol1e-4_cap3e4 I1e-3_h6e-4_tol1e-3 I1e-3_h6e-4_tol1e-2"
all="I1e-3_h6e-4 I1e-3_h1.2e-3 I1e-3_h1.2e-3_seed2 I2e-3_h1.2e-3 I1e-3_h2.4e-3 I1e-3_h1.2e-3_4pc I2e-3_h2.4e-3"
all="$all I5e-4_h1.2e-3 I5e-4_h2.4e-3 I5e-4_h6e-4 I2.5e-4_h6e-4 $tolerances"
variants="${1:-$all}"
[ "$variants" = tolerances ] && variants="$tolerances"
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
