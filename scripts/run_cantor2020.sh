#!/usr/bin/env bash
# The Cantor et al. 2020 study (issue #4): the five grain frictions of one study size as
# independent runs, then the report.
#   scripts/run_cantor2020.sh [reduced|mid|full] [parallel jobs, default 1]
# Runs whose summary.json is complete are skipped; an interrupted run continues from its
# checkpoint (--resume), so an interrupted sweep loses at most a few minutes. Output: results/cantor2020/<size>_mu<mu>/, docs/cantor2020.md and
# docs/cantor2020/*.png.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
size="${1:-reduced}"
jobs="${2:-1}"
case "$size" in reduced|mid|full) ;; *) echo "usage: $0 [reduced|mid|full] [jobs]" >&2; exit 2 ;; esac
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
# Builds what is missing or out of date (incremental; seconds when nothing changed): a stale
# binary would not know the cases' newer parameters.
"$here/scripts/setup.sh" > /dev/null
cd "$here"
run_one() {
  local mu="$1" out="results/cantor2020/${size}_mu$1"
  if [ -f "$out/summary.json" ] && grep -q '"complete": true' "$out/summary.json"; then
    echo "cantor2020: $out is complete, skipped"
    return 0
  fi
  echo "cantor2020: running mu = $mu -> $out"
  local rc=0
  build/softgrains "cases/cantor2020/$size.prm" --set "Materials/Grain friction=$mu" --set "Output/Directory=$out" \
    --set "Threads=$threads" --resume > /dev/null || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "cantor2020: mu = $mu done"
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
# Fig. 5: the single grain of the study's mesh template between four walls (seconds).
mesh="$(sed -n 's/^ *set Mesh *= *//p' "cases/cantor2020/$size.prm")"
single="results/cantor2020/${size}_single_grain"
if ! { [ -f "$single/summary.json" ] && grep -q '"complete": true' "$single/summary.json"; }; then
  echo "cantor2020: single-grain calibration of $mesh -> $single"
  build/softgrains cases/single_grain_calibration.prm --set "Deformable grains/Mesh=$mesh" \
    --set "Output/Directory=$single" > /dev/null
fi
status=0
printf '%s\n' 0 0.2 0.4 0.6 0.8 | xargs -P "$jobs" -I{} bash -c 'run_one {}' || status=$?
/usr/bin/python3 scripts/cantor2020_report.py --single-grain "$single" results/cantor2020/"${size}"_mu*
exit "$status"
