#!/usr/bin/env bash
# Fresh machine -> main job: installs what is missing, builds, runs `cooperrisk demo`.
# Extra arguments go to `cooperrisk demo` (e.g. --output DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target cooperrisk
exec build/default/tools/cooperrisk demo "$@"
