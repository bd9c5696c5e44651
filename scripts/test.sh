#!/usr/bin/env bash
# README command (2): install what is missing, build (Release) and pass the test suite.
# Usage: scripts/test.sh [build-dir] [extra cmake args...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}
shift || true
"$here/scripts/install-deps.sh"
jobs=$(nproc)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVDEM_WERROR=ON "$@"
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900
