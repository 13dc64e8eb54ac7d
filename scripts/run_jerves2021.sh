#!/usr/bin/env bash
# The Jerves & Galindo-Torres study (seed 004, issue #24): biaxial compression of dense packings of
# rigid discs for the paper's 12 grain frictions and three sample sizes, then docs/jerves2021.md.
#   scripts/run_jerves2021.sh [sizes, default "1438 2876 5752"] [parallel jobs, default 1] [frictions, default the paper's 12] [rotations: free (default) or fixed]
# e.g. scripts/run_jerves2021.sh 1438 2        (the smallest size, two runs at a time)
#      scripts/run_jerves2021.sh "2876" 2 "0.5"
#      scripts/run_jerves2021.sh 1438 2 "0.5 1" fixed   (discs that cannot turn: folders n<N>_mu<mu>_fixed)
# Each run: results/jerves2021/n<N>_mu<mu>/ (log, biaxial.csv, contacts_isotropic.csv; not in git).
# A complete run's summary.json and biaxial.csv, its contacts reduced to a table per degree of
# branch angle (contacts_by_angle.csv) and Eq. 12 under other readings (eq12_variants.json), go to
# data/jerves2021/n<N>_mu<mu>/ (a few kB, in git), from
# which scripts/jerves2021_report.py writes the report. Complete runs are skipped (delete the
# folder to run one again); biaxial runs take no checkpoints, so an interrupted run starts over.
# The frictions of a size share one frictionless compaction (Biaxial/Preparation file:
# results/jerves2021/n<N>[_fixed].preparation, written by the first runs, read by the others, which
# then repeat step for step what they would have computed; about half of each run's steps).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
paper_frictions="0.01 0.05 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1"
sizes="${1:-1438 2876 5752}"
jobs="${2:-1}"
frictions="${3:-$paper_frictions}"
rotations="${4:-free}"
[[ "$rotations" =~ ^(free|fixed)$ ]] || { echo "$0: rotations must be 'free' or 'fixed', got '$rotations'" >&2; exit 2; }
suffix=""; [ "$rotations" = fixed ] && suffix="_fixed"
export rotations suffix
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for n in $sizes; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "$0: sizes are numbers of discs, got '$n'" >&2; exit 2; }
done
for mu in $frictions; do
  [[ "$mu" =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "$0: frictions are numbers >= 0, got '$mu'" >&2; exit 2; }
done
mkdir -p "$here/results"
"$here/scripts/setup.sh" > "$here/results/setup.log" 2>&1 || { cat "$here/results/setup.log"; exit 1; }
cd "$here"
complete() { [ -f "$1/summary.json" ] && grep -q '"complete": true' "$1/summary.json"; }
# A run that ended NOT VALID (a locked sample, exit code 3) is a finding too: archived, not rerun.
not_valid() { [ -f "$1/summary.json" ] && grep -q '"not_valid":' "$1/summary.json"; }
archive() {
  local from="$1" to="data/jerves2021/$(basename "$1")" f
  mkdir -p "$to"
  /usr/bin/python3 scripts/jerves2021_report.py --reduce "$from/contacts_isotropic.csv" "$to/.contacts_by_angle.csv.tmp"
  mv "$to/.contacts_by_angle.csv.tmp" "$to/contacts_by_angle.csv"
  /usr/bin/python3 scripts/jerves2021_report.py --variants "$from/contacts_isotropic.csv" "$from/summary.json" "$to/eq12_variants.json"
  for f in biaxial.csv provenance.txt summary.json; do # summary.json last: it marks the copy complete
    cp "$from/$f" "$to/.$f.tmp" && mv "$to/.$f.tmp" "$to/$f"
  done
  echo "jerves2021: $from archived in $to"
}
run_one() {
  local n="${1% *}" mu="${1#* }" name out rc=0 t0
  name="n${n}_mu${mu}${suffix}"
  out="results/jerves2021/$name"
  if complete "data/jerves2021/$name"; then echo "jerves2021: data/jerves2021/$name is complete, skipped"; return 0; fi
  if not_valid "data/jerves2021/$name"; then echo "jerves2021: data/jerves2021/$name is archived NOT VALID, skipped"; return 0; fi
  if ! complete "$out" && ! not_valid "$out"; then
    echo "jerves2021: running N = $n, mu = $mu -> $out"
    mkdir -p "$out"
    echo "$(date -u +%FT%TZ) $(build/softgrains --version | cut -d' ' -f2-), $(nproc) cores" > "$out/provenance.txt"
    t0="$(date +%s)"
    build/softgrains cases/jerves2021/biaxial.prm --set "Sample/Number of grains=$n" --set "Materials/Grain friction=$mu" \
      --set "Sample/Grain rotations=$rotations" --set "Biaxial/Preparation file=$PWD/results/jerves2021/n${n}${suffix}.preparation" \
      --set "Output/Directory=$out" > /dev/null || rc=$?
    if [ "$rc" -eq 3 ] && not_valid "$out"; then
      echo "jerves2021: N = $n, mu = $mu NOT VALID after $(( $(date +%s) - t0 )) s (see $out/log): archived as such"
    elif [ "$rc" -ne 0 ]; then echo "jerves2021: N = $n, mu = $mu FAILED (exit code $rc; see $out/log)"; return 1
    else echo "jerves2021: N = $n, mu = $mu done in $(( $(date +%s) - t0 )) s"; fi
  fi
  archive "$out"
}
export -f complete not_valid archive run_one
status=0
for n in $sizes; do for mu in $frictions; do echo "$n $mu"; done; done | xargs -P "$jobs" -I{} bash -c 'run_one "{}"' || status=$?
/usr/bin/python3 scripts/jerves2021_report.py data/jerves2021
exit "$status"
