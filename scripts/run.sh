#!/usr/bin/env bash
# Installs the dependencies, builds, and runs `thicken run` on the embedded default scene
# (or on the scene file given as the first argument) into a new directory under runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out="runs/$(date +%Y%m%d-%H%M%S)"
"${BUILD_DIR:-build}/thicken" run "$@" --out "$out"
