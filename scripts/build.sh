#!/usr/bin/env bash
# Configures and builds thicken into ${BUILD_DIR:-build} (RelWithDebInfo unless BUILD_TYPE is set).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" \
    ${CMAKE_ARGS:-}
fi
cmake --build "$build_dir" -j "$(nproc)"
