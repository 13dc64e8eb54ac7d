#!/usr/bin/env bash
# Seed 003 (binary friction mixtures, issue #25): packings of equal or bidisperse spheres with
# species friction made by box compression and by pouring (cases/deposition/), their bulk packing
# fraction against friction, the effective friction of the mixtures; then docs/friction_mixtures.md.
#   scripts/run_friction_mixtures.sh [jobs, default 1] [sets, default "single binary arithmetic sizes rates seeds steps"]
# Sets (each run: cases/deposition/<protocol>.prm with --set overrides -> results/friction_mixtures/
# <name>/; a complete run's summary.json, profile.csv and provenance go to data/friction_mixtures/
# <name>/, in git; complete runs are skipped: delete to rerun):
#   single  one friction mu for all, both protocols (box_mu<mu>, pour_mu<mu>), mu in MUS
#   binary  x = 0.5, 0.8 of A (box_x<x>_<muA>_<muB>, pour_x...), mu_A != mu_B, geometric mixing
#           mu_AB = sqrt(mu_A mu_B); the grids MUS_BINARY_POUR and MUS_BINARY_BOX (both the paper's
#           eleven frictions by default, 110 mixtures per x)
#   arithmetic  as binary on the grid MUS_ARITH (0.01 0.1 0.3 1), both protocols, with mu_AB = (mu_A + mu_B) / 2
#           (<protocol>_x<x>_<muA>_<muB>_arith; the paper's Fig. 5c, d)
#   sizes   pouring with d_B = alpha d_A, alpha = 1.2, 1.4, x = 0.2, 0.5, 0.8, mu_A, mu_B in
#           MUS_SIZES, the diagonal included (pour_a<alpha>_x<x>_<muA>_<muB>)
#   rates   box compression at strain rates 0.0025 (the paper's), 0.04 / tau for mu = 0.01, 0.5, 1
#           (box_rate<r>_mu<mu>; 0.01 is the study's rate: box_mu<mu>)
#   seeds   the scatter of single runs: pouring seeds 2-4 at mu = 0.5 and 1 (pour_mu<mu>_seed<s>), box
#           compression at mu = 0.01, 0.5, 1 with the seeds BOX_SEEDS but 1 (box_mu<mu>_seed<s>; seed 1
#           is the set single's box_mu<mu>)
#   steps   the bias of BOX_SPC: box compression at the case's 30 steps per contact time, mu = 0.01, 0.5,
#           1, seeds BOX_SEEDS (box_spc30_mu<mu>_seed<s>), against the study's runs of the same seeds
# About 50 s per box compression (2000 spheres, 0.01 / tau, 10 steps per contact time) and 7-25 s per
# pouring (1500), two runs at a time on the 2-core vm: the default sets take about 3 h.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${1:-1}"
sets="${2-single binary arithmetic sizes rates seeds steps}"
MUS="${MUS-0.01 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1}"
MUS_BINARY_POUR="${MUS_BINARY_POUR-$MUS}"
MUS_BINARY_BOX="${MUS_BINARY_BOX-$MUS}"
MUS_ARITH="${MUS_ARITH-0.01 0.1 0.3 1}"
MUS_SIZES="${MUS_SIZES-0.01 0.3 1}"
BOX_SEEDS="${BOX_SEEDS-1 2 3 4 5 6 7 8 9 10}"
# Box compression at 10 steps per contact time: the case's 30 costs 2.5 times more, and 30 paired seeds
# show no bias (-0.0003 +- 0.0009 in phi, a single run scatters by 0.004; docs/friction_mixtures.md,
# "Time step"; the set steps); pouring at the case's 30.
BOX_SPC="${BOX_SPC-10}"
box="DEM/Steps_per_contact_time=$BOX_SPC"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for s in $sets; do
  case "$s" in single|binary|arithmetic|sizes|rates|seeds|steps) ;; *) echo "$0: unknown set '$s' (single binary arithmetic sizes rates seeds steps)" >&2; exit 2;; esac
done
source "$here/scripts/study_lib.sh"
study_setup "$here"
# One job: "<name> <protocol> <--set arguments ...>".
run_one() {
  local name="$1" protocol="$2" f args=()
  shift 2
  for f in "$@"; do args+=(--set "$f"); done
  study_run friction_mixtures "$name" "cases/deposition/$protocol.prm" profile.csv "${args[@]}" --set "Output/Snapshots=false"
}
export -f run_one
binary() { # name protocol x muA muB alpha [more --set overrides]
  echo "$1 $2 Materials/Number_of_materials=2 Materials/Material_fractions=$3,$(/usr/bin/python3 -c "print(round(1-$3,6))")" \
       "Materials/Material_friction=$4,$5 Spheres/Material_radius_ratios=1,$6" "${@:7}"
}
jobs_list() {
  local mu a b x al
  for s in $sets; do
    case "$s" in
      single) for mu in $MUS; do
                echo "box_mu$mu box_compression Materials/Grain_friction=$mu $box"
                echo "pour_mu$mu pouring Materials/Grain_friction=$mu"
              done;;
      binary) for x in 0.5 0.8; do
                for a in $MUS_BINARY_BOX; do for b in $MUS_BINARY_BOX; do
                  [ "$a" = "$b" ] || binary "box_x${x}_${a}_${b}" box_compression "$x" "$a" "$b" 1 "$box"
                done; done
                for a in $MUS_BINARY_POUR; do for b in $MUS_BINARY_POUR; do
                  [ "$a" = "$b" ] || binary "pour_x${x}_${a}_${b}" pouring "$x" "$a" "$b" 1
                done; done
              done;;
      arithmetic) for x in 0.5 0.8; do for a in $MUS_ARITH; do for b in $MUS_ARITH; do
                [ "$a" = "$b" ] && continue
                binary "pour_x${x}_${a}_${b}_arith" pouring "$x" "$a" "$b" 1 Materials/Friction_mixing_rule=arithmetic
                binary "box_x${x}_${a}_${b}_arith" box_compression "$x" "$a" "$b" 1 Materials/Friction_mixing_rule=arithmetic "$box"
              done; done; done;;
      sizes)  for al in 1.2 1.4; do for x in 0.2 0.5 0.8; do for a in $MUS_SIZES; do for b in $MUS_SIZES; do
                binary "pour_a${al}_x${x}_${a}_${b}" pouring "$x" "$a" "$b" "$al"
              done; done; done; done;;
      rates)  for r in 0.0025 0.04; do for mu in 0.01 0.5 1; do
                echo "box_rate${r}_mu$mu box_compression Materials/Grain_friction=$mu Box_compression/Strain_rate=$r $box"
              done; done;;
      seeds)  for mu in 0.5 1; do for sd in 2 3 4; do
                echo "pour_mu${mu}_seed$sd pouring Materials/Grain_friction=$mu Spheres/Seed=$sd"
              done; done
              for mu in 0.01 0.5 1; do for sd in $BOX_SEEDS; do
                [ "$sd" = 1 ] && continue
                echo "box_mu${mu}_seed$sd box_compression Materials/Grain_friction=$mu Spheres/Seed=$sd $box"
              done; done;;
      steps)  for mu in 0.01 0.5 1; do for sd in $BOX_SEEDS; do
                echo "box_spc30_mu${mu}_seed$sd box_compression Materials/Grain_friction=$mu Spheres/Seed=$sd DEM/Steps_per_contact_time=30"
              done; done;;
    esac
  done
}
status=0
# Spaces inside a parameter's path are written as '_' in the list and restored here.
jobs_list | xargs -P "$jobs" -I{} bash -c 'set -- {}; n=$1; p=$2; shift 2; a=(); for f in "$@"; do k="${f%%=*}"; a+=("${k//_/ }=${f#*=}"); done; run_one "$n" "$p" "${a[@]}"' || status=$?
/usr/bin/python3 scripts/friction_mixtures_report.py data/friction_mixtures
exit "$status"
