#!/usr/bin/env bash
# Göncü & Luding (seed 002) in 2D (issue #24): isotropic compression-decompression cycles of
# deformable grains with the Eq. 1-3 fits, and the biaxial peak friction angle against the size
# dispersion; then docs/goncu2010.md.
#   scripts/run_goncu2010.sh [parallel jobs, default 1] [frictions, default "0 0.01 0.1 0.5 1 10"] [dispersions, default "0.1 0.3 0.5 0.9"]
# (an empty list, "", runs none of that kind)
# Cycles: cases/goncu2010/cycles.prm per friction -> results/goncu2010/cycles_mu<mu>/.
# Dispersion: cases/jerves2021/biaxial.prm (1438 dense rigid discs, mu = 0.5) with
# Sample/Size dispersion = s -> results/goncu2010/biaxial_s<s>/ (s = 0.664 is the Jerves run
# n1438_mu0.5 of data/jerves2021, used as it is). The friction dependence of the biaxial peak is
# the Jerves study's (data/jerves2021/n1438_mu*).
# A complete run's summary.json and its CSV go to data/goncu2010/<name>/ (in git); complete runs
# are skipped (delete the folder to run one again); a cycles run resumes from its checkpoint.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${1:-1}"
frictions="${2-0 0.01 0.1 0.5 1 10}"
dispersions="${3-0.1 0.3 0.5 0.9}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$0: jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
for x in $frictions $dispersions; do
  [[ "$x" =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "$0: frictions and dispersions are numbers >= 0, got '$x'" >&2; exit 2; }
done
mkdir -p "$here/results"
"$here/scripts/setup.sh" > "$here/results/setup.log" 2>&1 || { cat "$here/results/setup.log"; exit 1; }
cd "$here"
complete() { [ -f "$1/summary.json" ] && grep -q '"complete": true' "$1/summary.json"; }
archive() { # run folder, then the files to keep (summary.json last: it marks the copy complete)
  local from="$1" to="data/goncu2010/$(basename "$1")" f
  shift
  mkdir -p "$to"
  for f in "$@" provenance.txt summary.json; do
    cp "$from/$f" "$to/.$f.tmp" && mv "$to/.$f.tmp" "$to/$f"
  done
  echo "goncu2010: $from archived in $to"
}
run_one() {
  local kind="${1% *}" x="${1#* }" name out rc=0 t0
  if [ "$kind" = cycles ]; then name="cycles_mu$x"; else name="biaxial_s$x"; fi
  out="results/goncu2010/$name"
  if complete "data/goncu2010/$name"; then echo "goncu2010: data/goncu2010/$name is complete, skipped"; return 0; fi
  if ! complete "$out"; then
    echo "goncu2010: running $name -> $out"
    mkdir -p "$out"
    echo "$(date -u +%FT%TZ) $(build/softgrains --version | cut -d' ' -f2-), $(nproc) cores" >> "$out/provenance.txt"
    t0="$(date +%s)"
    if [ "$kind" = cycles ]; then
      build/softgrains cases/goncu2010/cycles.prm --set "Materials/Grain friction=$x" --set "Output/Directory=$out" \
        --set "Threads=1" --resume > /dev/null || rc=$?
    else
      build/softgrains cases/jerves2021/biaxial.prm --set "Sample/Size dispersion=$x" --set "Output/Directory=$out" \
        > /dev/null || rc=$?
    fi
    if [ "$rc" -ne 0 ]; then echo "goncu2010: $name FAILED (exit code $rc; see $out/log)"; return 1; fi
    echo "goncu2010: $name done in $(( $(date +%s) - t0 )) s"
  fi
  if [ "$kind" = cycles ]; then archive "$out" compaction.csv; else archive "$out" biaxial.csv; fi
}
export -f complete archive run_one
status=0
{ for mu in $frictions; do echo "cycles $mu"; done; for s in $dispersions; do echo "biaxial $s"; done; } |
  xargs -P "$jobs" -I{} bash -c 'run_one "{}"' || status=$?
/usr/bin/python3 scripts/goncu2010_report.py data/goncu2010 data/jerves2021
exit "$status"
