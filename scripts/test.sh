#!/usr/bin/env bash
# Configures, builds and runs every test.
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   Debug build with AddressSanitizer and
#                                UndefinedBehaviorSanitizer in build-asan/
# JOBS=<n> overrides the parallelism (default: number of cores).
# Dependencies: scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

section() { printf '\n==== %s ====\n' "$*"; }

case "${1:-}" in
  "")
    build_dir=build
    cmake_options=(-DCMAKE_BUILD_TYPE=Release)
    ;;
  --sanitize)
    build_dir=build-asan
    cmake_options=(-DCMAKE_BUILD_TYPE=Debug -DAR3_SANITIZE=ON -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE)
    # Report every sanitizer finding with a stack and fail the test on it.
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    ;;
  *)
    echo "usage: $0 [--sanitize]" >&2
    exit 2
    ;;
esac
jobs=${JOBS:-$(nproc)}

# Quick when everything is installed (apt is not touched then).
bash scripts/install-deps.sh

section "configure ${cmake_options[*]} in $build_dir/"
cmake -S . -B "$build_dir" "${cmake_options[@]}"

section "build ($build_dir/, -j$jobs)"
cmake --build "$build_dir" -j "$jobs"

section "test ($build_dir/)"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
