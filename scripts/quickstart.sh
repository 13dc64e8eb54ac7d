#!/usr/bin/env bash
# Sets up, builds and runs the default case cases/quickstart.prm (about a minute).
# Results: results/quickstart/ (compaction.csv, summary.json, phi_P.png, Z_phi.png,
# snapshots.pvd for ParaView, log).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here"
"$here/build/softgrains" "${1:-cases/quickstart.prm}"
