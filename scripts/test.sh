#!/usr/bin/env bash
# Configures, builds and runs the tests (GoogleTest through CTest).
#   scripts/test.sh              Release build (GCC) in build/: every test
#   scripts/test.sh --sanitize   AddressSanitizer and UndefinedBehaviorSanitizer
#                                build (clang, assertions on, -O1) in build-asan/:
#                                every unit test and every script test of ar3
#   scripts/test.sh --quick      the inner loop: the Release build in build/
#                                (incremental), then the unit tests only, no
#                                script tests (a few minutes once built)
# JOBS=<n> overrides the parallelism (default: number of cores).
# Dependencies: scripts/install-deps.sh (run here; quick when all is installed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

section() { printf '\n==== %s (%ds) ====\n' "$*" "$SECONDS"; }

ctest_options=()
case "${1:-}" in
  "" | --quick)
    build_dir=build
    cmake_options=(-DCMAKE_BUILD_TYPE=Release)
    [[ "${1:-}" == --quick ]] && ctest_options=(-L unit)
    ;;
  --sanitize)
    build_dir=build-asan
    # clang builds this configuration in about half GCC's time (doc/building.md);
    # -O1 (AR3_SANITIZE) runs the tests several times faster than -O0 and is what
    # the sanitizers' documentation advises. Assertions stay on (Debug).
    compiler=g++
    command -v clang++ >/dev/null && compiler=clang++
    # Line tables only (GCC: -g1): the sanitizers' reports still name file and
    # line of every frame; full debug info made the objects twice as large and
    # the compiles about 12 % longer (doc/building.md). For a debugger, build
    # with -DCMAKE_CXX_FLAGS_DEBUG=-g.
    debug_flags=-g1
    [[ "$compiler" == clang++ ]] && debug_flags=-gline-tables-only
    cmake_options=(-DCMAKE_BUILD_TYPE=Debug -DAR3_SANITIZE=ON -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_CXX_FLAGS_DEBUG="$debug_flags"
                   -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE
                   # The examples, ar3-mpi (mpi_test) and the two tests that
                   # build programs with the compiler (concepts_compile_fail,
                   # package_config_test) run in the Release pass only; the
                   # sanitizer pass runs every other unit and script test.
                   -DAR3_BUILD_EXAMPLES=OFF -DAR3_WITH_MPI=OFF)
    # Report every sanitizer finding with a stack and fail the test on it.
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    ;;
  *)
    echo "usage: $0 [--quick | --sanitize]" >&2
    exit 2
    ;;
esac
jobs=${JOBS:-$(nproc)}
generator=()
# Ninja when it is there (scripts/install-deps.sh installs it), unless the
# build folder was already configured with another generator.
if command -v ninja >/dev/null && [[ ! -f "$build_dir/Makefile" ]]; then
  generator=(-G Ninja)
fi

# Quick when everything is installed (apt is not touched then).
bash scripts/install-deps.sh

section "configure ${cmake_options[*]} in $build_dir/"
cmake -S . -B "$build_dir" "${generator[@]}" "${cmake_options[@]}"

section "build ($build_dir/, -j$jobs)"
cmake --build "$build_dir" -j "$jobs"

section "test ($build_dir/${ctest_options[*]:+, ${ctest_options[*]}})"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${ctest_options[@]}"
section "done ($build_dir/)"
