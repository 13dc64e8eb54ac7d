# Sourced by the study scripts (run_friction_mixtures.sh, run_roughness_packing.sh, run_goncu_spheres.sh):
# one run of a study with its provenance, skipped when complete, archived in data/.
# study_setup (or $sg, the softgrains executable, and the working directory at the checkout) first.

# study_setup CHECKOUT: builds (scripts/setup.sh, its log in results/setup.log), enters the checkout,
# sets sg to $SOFTGRAINS or build/softgrains.
study_setup() {
  mkdir -p "$1/results"
  "$1/scripts/setup.sh" > "$1/results/setup.log" 2>&1 || { cat "$1/results/setup.log"; exit 1; }
  cd "$1"
  sg="${SOFTGRAINS:-build/softgrains}"
  export sg
}

# Whether the run folder $1 holds a summary.json of a complete run.
complete() { [ -f "$1/summary.json" ] && grep -q '"complete": true' "$1/summary.json"; }

# stale FOLDER [softgrains arguments...]: true (and a message) when FOLDER's summary.json lists a
# parameter that one of the --set arguments now gives another value (the study script changed
# since that run: reusing it would report the old settings as the new ones).
stale() {
  local folder="$1"
  shift
  /usr/bin/python3 - "$folder/summary.json" "$@" <<'PY'
import json, sys
settings = {}
for line in json.load(open(sys.argv[1])).get("settings", []):
    k, _, v = line.partition(" = ")
    settings[k.strip()] = v.strip()
args, bad = sys.argv[2:], []
for k in range(len(args) - 1):
    if args[k] == "--set":
        key, _, value = args[k + 1].partition("=")
        if key in settings and settings[key] != value.strip():
            bad.append("%s = %s (now %s)" % (key, settings[key], value.strip()))
if bad:
    print("%s was run with %s" % (sys.argv[1], "; ".join(bad)))
sys.exit(0 if bad else 1)
PY
}

# study_run TAG NAME PRM "FILES" [softgrains arguments...]: runs PRM with the arguments into
# results/TAG/NAME/ (unless data/TAG/NAME/ or that folder is complete), then copies FILES,
# provenance.txt and summary.json (last: it marks the copy complete) to data/TAG/NAME/.
study_run() {
  local tag="$1" name="$2" prm="$3" files="$4" out to rc=0 t0 f
  shift 4
  out="results/$tag/$name"
  to="data/$tag/$name"
  for f in "$to" "$out"; do
    if complete "$f" && stale "$f" "$@"; then
      echo "$tag: $name: the study's settings changed since; delete $to and $out to rerun it"
      return 1
    fi
  done
  if complete "$to"; then echo "$tag: $to is complete, skipped"; return 0; fi
  if ! complete "$out"; then
    echo "$tag: running $name"
    mkdir -p "$out"
    echo "$(date -u +%FT%TZ) $("$sg" --version | cut -d' ' -f2-), $(nproc) cores" >> "$out/provenance.txt"
    t0="$(date +%s)"
    "$sg" "$prm" "$@" --set "Output/Directory=$out" --set "Output/Plots=false" > /dev/null || rc=$?
    if [ "$rc" -ne 0 ]; then echo "$tag: $name FAILED (exit code $rc; see $out/log)"; return 1; fi
    echo "$tag: $name done in $(( $(date +%s) - t0 )) s"
  fi
  mkdir -p "$to"
  for f in $files provenance.txt summary.json; do
    cp "$out/$f" "$to/.$f.tmp" && mv "$to/.$f.tmp" "$to/$f"
  done
}
export -f complete stale study_run
