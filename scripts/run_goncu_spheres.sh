#!/usr/bin/env bash
# Göncü & Luding (seed 002) in 3D (issue #25): isotropic compression-decompression cycles of
# polydisperse spheres with the linear spring-dashpot law, one per friction, with the Eq. 1-3 fits,
# and triaxial tests per friction with the hypoplastic calibration, and per polydispersity w at
# mu = 0.4 from frictionless preparations at v_0 = 0.70 (their Table 4) and brought to p0 = 154.1 kPa
# (their Table 5), and the cycle with disks in 2D per friction; then docs/goncu_spheres.md.
#   scripts/run_goncu_spheres.sh [jobs, default 1] [cycle frictions, default "0 0.01 0.1 0.5 1 10"]
#                                [triaxial frictions, default "0 0.01 0.05 0.1 0.2 0.3 0.5 1 10"]
#                                [triaxial polydispersities, default "1 1.5 2 2.5 3 3.5 4 4.5 5"]
#                                [the same at p0 = 154.1 kPa, default "1 1.5 2 2.5 3 3.5 4 4.5 5"]
#                                [disk cycle frictions (2D), default "0 0.1 0.5 1"]
# Runs: cases/goncu_spheres/isotropic_cycle.prm (or triaxial.prm) with Materials/Grain friction =
# mu -> results/goncu_spheres/cycle_mu<mu>/ (triaxial_mu<mu>/); a complete run's summary.json and
# CSV go to data/goncu_spheres/<name>/ (in git; complete runs are skipped: delete to rerun).
# About 7 minutes per cycle and 40 s per triaxial test on one core (1000 spheres).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${1:-1}"
frictions="${2-0 0.01 0.1 0.5 1 10}"
triaxial="${3-0 0.01 0.05 0.1 0.2 0.3 0.5 1 10}"
poly="${4-1 1.5 2 2.5 3 3.5 4 4.5 5}"
poly_p0="${5-1 1.5 2 2.5 3 3.5 4 4.5 5}"
disks="${6-0 0.1 0.5 1}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for x in $frictions $triaxial $poly $poly_p0 $disks; do
  [[ "$x" =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "$0: frictions and polydispersities are numbers >= 0, got '$x'" >&2; exit 2; }
done
source "$here/scripts/study_lib.sh"
study_setup "$here"
run_one() {
  local kind="${1% *}" mu="${1#* }" csv=triaxial.csv prm=cases/goncu_spheres/triaxial.prm
  if [ "$kind" = cycle ]; then csv=cycle.csv prm=cases/goncu_spheres/isotropic_cycle.prm; fi
  if [ "$kind" = poly ]; then # Table 4: v_0 = 0.70 prepared without friction, sheared at mu = 0.4
    study_run goncu_spheres "triaxial_w$mu" "$prm" "$csv" --set "Spheres/Polydispersity=$mu" \
      --set "Materials/Grain friction=0.4" --set "Triaxial/Preparation friction=0"
    return
  fi
  if [ "$kind" = disks ]; then # the cycle in 2D (cases/goncu_spheres/isotropic_cycle_disks.prm)
    # Rattlers: fewer than 3 contacts without friction, 2 with (isostatic Z = 4 and 3 in 2D; as
    # the NSCD study of docs/goncu2010.md)
    local rattler=3
    [ "$mu" = 0 ] || rattler=2
    study_run goncu_spheres "disks_mu$mu" cases/goncu_spheres/isotropic_cycle_disks.prm cycle.csv \
      --set "Materials/Grain friction=$mu" --set "Spheres/Rattler contacts=$rattler"
    return
  fi
  if [ "$kind" = poly_p0 ]; then # Table 5: the same samples brought to p0 = 154.1 kPa
    study_run goncu_spheres "triaxial_p0_w$mu" "$prm" "$csv" --set "Spheres/Polydispersity=$mu" \
      --set "Materials/Grain friction=0.4" --set "Triaxial/Preparation friction=0" --set "Triaxial/Initial pressure=154.1e3"
    return
  fi
  study_run goncu_spheres "${kind}_mu$mu" "$prm" "$csv" --set "Materials/Grain friction=$mu"
}
export -f run_one
status=0
{ for mu in $frictions; do echo "cycle $mu"; done; for mu in $triaxial; do echo "triaxial $mu"; done
  for w in $poly; do echo "poly $w"; done; for w in $poly_p0; do echo "poly_p0 $w"; done
  for mu in $disks; do echo "disks $mu"; done; } | xargs -P "$jobs" -I{} bash -c 'run_one "{}"' || status=$?
/usr/bin/python3 scripts/goncu_spheres_report.py data/goncu_spheres
exit "$status"
