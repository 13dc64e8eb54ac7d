#!/usr/bin/env bash
# The Cantor et al. 2020 study (issue #4): the five grain frictions of one study size as
# independent runs, then the report.
#   scripts/run_cantor2020.sh [reduced|mid|full|reduced_p1] [parallel jobs, default 1] [frictions, default "0 0.2 0.4 0.6 0.8"]
# (a subset of the frictions runs only those, e.g. "0.6 0.8"; the report still shows all done so far)
# reduced_p1: the reduced study on P1 triangle grains (cases/cantor2020/reduced_p1.prm), mu = 0 and
# 0.8 by default, reported next to the Q1/P0 curves in docs/cantor2020_element.md.
# Runs whose summary.json is complete are skipped; an interrupted run continues from its
# checkpoint (--resume), so an interrupted sweep loses at most a few minutes. Output:
# results/cantor2020/<size>_mu<mu>/ (everything: log, snapshots, checkpoint; not in git), and the
# report docs/cantor2020.md (full) or docs/cantor2020_<size>.md with its figures.
# A complete run's summary.json and compaction.csv (all the report reads, a few kB) are copied to
# data/cantor2020/<size>_mu<mu>/, which is in git, so the report can be regenerated anywhere.
# Run state (checkpoints, snapshots, logs) stays in results/, outside git.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
size="${1:-reduced}"
jobs="${2:-1}"
default_frictions="0 0.2 0.4 0.6 0.8"
[ "$size" = reduced_p1 ] && default_frictions="0 0.8"
frictions="${3:-$default_frictions}"
case "$size" in reduced|mid|full|reduced_p1) ;; *) echo "usage: $0 [reduced|mid|full|reduced_p1] [jobs] [frictions]" >&2; exit 2 ;; esac
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for mu in $frictions; do
  case "$mu" in 0|0.2|0.4|0.6|0.8) ;; *) echo "$0: frictions are among 0 0.2 0.4 0.6 0.8 (the study's), got '$mu'" >&2; exit 2 ;; esac
done
# Builds what is missing or out of date (incremental; seconds when nothing changed): a stale
# binary would not know the cases' newer parameters.
mkdir -p "$here/results"
"$here/scripts/setup.sh" > "$here/results/setup.log" 2>&1 || { cat "$here/results/setup.log"; exit 1; }
cd "$here"
complete() { [ -f "$1/summary.json" ] && grep -q '"complete": true' "$1/summary.json"; }
# Copies a complete run's report inputs ($2...) from results/ to data/ (temporary names, then
# renamed: an interrupted copy leaves no half file under the real name).
archive() {
  local from="$1" to="data/cantor2020/$(basename "$1")" f
  shift
  mkdir -p "$to"
  for f in "$@" summary.json; do # summary.json last: it marks the copy complete
    [ -f "$from/$f" ] || [ "$f" != provenance.txt ] || continue # older runs have none
    cp "$from/$f" "$to/.$f.tmp" && mv "$to/.$f.tmp" "$to/$f"
  done
  echo "cantor2020: $from archived in $to"
}
# A complete run: its report inputs into data/.
keep_result() { archive "$1" compaction.csv provenance.txt; }
export -f complete archive keep_result
run_one() {
  local mu="$1" out="results/cantor2020/${size}_mu$1"
  if complete "data/cantor2020/${size}_mu$1"; then
    echo "cantor2020: data/cantor2020/${size}_mu$1 is complete, skipped"
    return 0
  fi
  if complete "$out"; then
    keep_result "$out"
    return 0
  fi
  echo "cantor2020: running mu = $mu -> $out"
  mkdir -p "$out"
  # Provenance: the code each start or resume ran, as the binary says (the tree may have moved on
  # since setup built it).
  echo "$(date -u +%FT%TZ) $(build/softgrains --version | cut -d' ' -f2-), $(nproc) cores" >> "$out/provenance.txt"
  local rc=0 t0
  t0="$(date +%s)"
  build/softgrains "cases/cantor2020/$size.prm" --set "Materials/Grain friction=$mu" --set "Output/Directory=$out" \
    --set "Threads=$threads" --resume > /dev/null || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "cantor2020: mu = $mu done in $(( $(date +%s) - t0 )) s"
    keep_result "$out"
  elif [ "$rc" -eq 130 ]; then # SIGINT/SIGTERM: the checkpoint was written
    echo "cantor2020: mu = $mu interrupted; the same command resumes it"
    return 1
  else
    echo "cantor2020: mu = $mu FAILED (exit code $rc; see $out/log)"
    return 1
  fi
}
export -f run_one
# The cores are shared between the concurrent runs (FE threads of each run).
cores="$(nproc 2>/dev/null || echo 1)"
threads=$(( cores / jobs > 0 ? cores / jobs : 1 ))
export size threads
# Fig. 5: the single grain of the study's mesh template and Poisson ratio between four walls (seconds).
mesh="$(sed -n 's/^ *set Mesh *= *//p' "cases/cantor2020/$size.prm")"
nu="$(sed -n 's/^ *set Poisson ratio *= *//p' "cases/cantor2020/$size.prm")"
single="results/cantor2020/${size}_single_grain"
if ! complete "data/cantor2020/${size}_single_grain"; then
  if ! complete "$single"; then
    echo "cantor2020: single-grain calibration of $mesh -> $single"
    build/softgrains cases/single_grain_calibration.prm --set "Deformable grains/Mesh=$mesh" \
      --set "Deformable grains/Poisson ratio=$nu" --set "Output/Directory=$single" > /dev/null
  fi
  archive "$single" calibration.csv
fi
status=0
printf '%s\n' $frictions | xargs -P "$jobs" -I{} bash -c 'run_one {}' || status=$?
if [ "$size" = reduced_p1 ]; then # next to the Q1/P0 curves of the reduced study
  /usr/bin/python3 scripts/element_report.py
  exit "$status"
fi
# The report: the archived complete runs, and the partial ones still in results/.
runs=()
for mu in 0 0.2 0.4 0.6 0.8; do
  if complete "data/cantor2020/${size}_mu$mu"; then runs+=("data/cantor2020/${size}_mu$mu")
  elif [ -f "results/cantor2020/${size}_mu$mu/summary.json" ]; then runs+=("results/cantor2020/${size}_mu$mu")
  fi
done
name=cantor2020
[ "$size" = full ] || name="cantor2020_$size"
# Fig. 1 from the frictionless run's snapshots (results/ only: data/ keeps no snapshots).
fig1=()
[ -d "results/cantor2020/${size}_mu0/snapshots" ] && fig1=(--snapshots "results/cantor2020/${size}_mu0")
/usr/bin/python3 scripts/cantor2020_report.py --name "$name" --single-grain "data/cantor2020/${size}_single_grain" "${fig1[@]}" "${runs[@]}"
exit "$status"
