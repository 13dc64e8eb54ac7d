#!/usr/bin/env bash
# Seed 000 (particle roughness and packing, issue #25): rods, crosses and stars of spheres poured
# into a square box under gravity, their bumpiness set by the spheres per arm; the bulk and column
# packing fractions and the packing height against the bumpiness; then docs/roughness_packing.md.
#   scripts/run_roughness_packing.sh [jobs, default 1] [spheres per arm, default "3 4 5 7 9"]
# Runs: cases/deposition/shapes.prm with Spheres/Grain shape and Spheres per arm (945 rods, 567
# crosses, 405 stars: the paper's 3780, 2268, 1620 in a quarter of its box; starting gas 0.15, 0.1,
# 0.07) ->
# results/roughness_packing/<shape>_n<n>/; a complete run's summary.json, profile.csv and
# provenance go to data/roughness_packing/<shape>_n<n>/ (in git; complete runs are skipped).
# About 1-4 minutes per run on one core.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${1:-1}"
arms="${2-3 4 5 7 9}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for n in $arms; do [[ "$n" =~ ^[0-9]+$ ]] || { echo "$0: spheres per arm are integers, got '$n'" >&2; exit 2; }; done
source "$here/scripts/study_lib.sh"
study_setup "$here"
run_one() {
  local shape="${1% *}" n="${1#* }" count gas
  # The starting gas as dense as random addition allows in the narrow box (stars interlock least).
  case "$shape" in rod) count=945 gas=0.15;; cross) count=567 gas=0.1;; star) count=405 gas=0.07;; esac
  study_run roughness_packing "${shape}_n$n" cases/deposition/shapes.prm profile.csv --set "Spheres/Grain shape=$shape" \
    --set "Spheres/Spheres per arm=$n" --set "Spheres/Number of spheres=$count" --set "Spheres/Gas volume fraction=$gas" \
    --set "Output/Snapshots=false"
}
export -f run_one
status=0
{ for s in star cross rod; do for n in $arms; do echo "$s $n"; done; done; } | xargs -P "$jobs" -I{} bash -c 'run_one "{}"' || status=$?
/usr/bin/python3 scripts/roughness_packing_report.py data/roughness_packing
exit "$status"
