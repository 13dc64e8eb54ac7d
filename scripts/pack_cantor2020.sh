#!/usr/bin/env bash
# Packs every unfinished run of one study size for the next machine (data/cantor2020/README.md):
#   scripts/pack_cantor2020.sh [reduced|mid|full, default full]
# Stop the sweep first (kill -TERM its process group: each run writes its checkpoint and exits).
# For each results/cantor2020/<size>_mu<mu>/ without a complete summary.json and with a
# checkpoint (of the run or of its rigid preparation) or a finished preparation, writes
# data/cantor2020/checkpoints/<size>_mu<mu>.tar.xz with the files of the list below that the run
# has (temporary name, then renamed). Snapshots are not carried, except crops of the two
# that the frictionless run's Fig. 1 draws (fig1/, about 0.4 MB each; cantor2020_report.py --fig1-crop).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
size="${1:-full}"
case "$size" in reduced|mid|full) ;; *) echo "usage: $0 [reduced|mid|full]" >&2; exit 2 ;; esac
cd "$here"
mkdir -p data/cantor2020/checkpoints
packed=0
for run in results/cantor2020/"${size}"_mu*/; do
  run="${run%/}"
  [ -d "$run" ] || continue
  if [ -f "$run/summary.json" ] && grep -q '"complete": true' "$run/summary.json"; then continue; fi
  files=()
  for f in checkpoint preparation preparation.checkpoint log provenance.txt; do
    [ -f "$run/$f" ] && files+=("$f")
  done
  # A run with only its finished preparation is worth carrying too (--resume reads it).
  if [[ ! " ${files[*]} " =~ " checkpoint " && ! " ${files[*]} " =~ " preparation" ]]; then
    echo "pack: $run has no checkpoint or preparation yet, nothing to carry" >&2
    continue
  fi
  # The frictionless run draws the report's Fig. 1 (run_cantor2020.sh): carry crops of the
  # snapshots it would draw, so that a resume on another machine still has its low-pressure state.
  if [ "$(basename "$run")" = "${size}_mu0" ] && compgen -G "$run/snapshots/snapshot_*.h5" > /dev/null; then
    if crops="$(/usr/bin/python3 scripts/cantor2020_report.py --fig1-crop "$run")"; then
      for f in $crops; do files+=("$f"); done
    else
      echo "pack: $run: no Fig. 1 crops (${crops:-no message}); the pack carries none" >&2
    fi
  fi
  pack="data/cantor2020/checkpoints/$(basename "$run").tar.xz"
  tar -cJf "$pack.tmp" -C "$run" "${files[@]}"
  mv "$pack.tmp" "$pack"
  echo "pack: $pack ($(du -h "$pack" | cut -f1): ${files[*]})"
  packed=$((packed + 1))
done
echo "pack: $packed run(s) packed; commit data/cantor2020/checkpoints"
