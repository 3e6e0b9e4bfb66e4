#!/usr/bin/env bash
# Fresh machine -> whole test suite: installs what is missing, builds everything,
# runs ctest and prints its summary. Exits non-zero on any failure.
# Extra arguments go to ctest (e.g. -L unit, -R conformance).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
scripts/build.sh
ctest --preset default -j "$(nproc)" "$@"
echo "test.sh: build + tests took $(( $(date +%s) - start )) s"
