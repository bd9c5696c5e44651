#!/usr/bin/env bash
# README command (1): install what is missing, build (Release) and run the paper's punch study on
# the default scene: the shared deposition (cached), the seven Table-2 cases in parallel on the
# available cores, then Figures 1, 2, 4 and results/report.md.
# Usage: scripts/punch.sh [extra 'vdem study' options, e.g. --out other-folder --overwrite]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/install-deps.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$here/build" -j "$(nproc)" --target vdem_cli
cd "$here"
exec ./build/vdem study --scenes scenes/paper --out results "$@"
