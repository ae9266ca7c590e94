#!/usr/bin/env bash
# Builds thicken and its whole test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (THICKEN_SANITIZE=ON, g++) into ${BUILD_DIR:-build-asan} and runs ctest there; the CLI tests
# run the sanitized `thicken`. A finding aborts its test, so any exits non-zero
# (docs/reliability.md). Debug at -O1 with line tables only (-g1): assert() stays on, the stacks
# name lines, and it builds in under half the time of -O2 -g with the tests no slower. Portable
# code (THICKEN_NATIVE=OFF): the suite then runs on both instruction sets (scripts/test.sh builds
# native), and g++'s uninitialised-variable warnings, off in native builds (CMakeLists.txt), stay
# on and fatal here.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir=${BUILD_DIR:-build-asan}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
start=$SECONDS
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DTHICKEN_SANITIZE=ON -DTHICKEN_BUILD_BENCH=OFF \
    -DTHICKEN_NATIVE=OFF ${CMAKE_ARGS:-}
fi
nice -n 10 cmake --build "$build_dir" -j "$(nproc)"
built=$SECONDS
# Leaks count as findings; UB prints its stack before the abort.
asan=detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1
export ASAN_OPTIONS=${ASAN_OPTIONS:-$asan}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
nice -n 10 ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" --timeout 300 \
  ${CTEST_ARGS:-}
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
