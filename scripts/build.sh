#!/usr/bin/env bash
# Installs what is missing, then configures and builds the project (preset "default").
# Usage: scripts/build.sh [extra cmake --build args]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)
if [ ! -f build/default/build.ninja ]; then
  cmake --preset default
fi
cmake --build --preset default -j "$jobs" "$@"
