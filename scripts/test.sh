#!/usr/bin/env bash
# Sets up, builds and runs the default test suite (all tests but the 'benchmark' label).
#   scripts/test.sh               default suite
#   scripts/test.sh -L benchmark  the benchmarks (they write docs tables, minutes)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
if [ $# -eq 0 ]; then
  set -- -LE benchmark
fi
ctest --output-on-failure "$@"
