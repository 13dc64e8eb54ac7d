#!/usr/bin/env bash
# Sets up, builds and runs the default test suite (all tests but the 'benchmark' and 'study'
# labels).
#   scripts/test.sh               default suite
#   scripts/test.sh -L benchmark  the benchmarks (they write docs tables, minutes; with LAMMPS, -L benchmark_lammps)
#   scripts/test.sh -L study      the reduced Cantor 2020 study (about 10 minutes)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
if [ $# -eq 0 ]; then
  # The default suite: its tests are single-threaded (OMP_NUM_THREADS=1), so they run side by
  # side, one per core. Benchmarks and studies (given by label) run one at a time: they time.
  set -- -LE "benchmark|study" -j "$(nproc 2>/dev/null || echo 2)"
fi
ctest --output-on-failure "$@"
