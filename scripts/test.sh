#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (ctest over GoogleTest).
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 300
