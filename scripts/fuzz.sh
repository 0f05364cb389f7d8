#!/usr/bin/env bash
# Fuzzes every file reader with libFuzzer (clang, AddressSanitizer, UBSan).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]     default 25
# Configures build-fuzz/ with clang++ and -DAR3_BUILD_FUZZERS=ON, builds the
# targets of fuzz/ (JOBS=<n>, default 2), then runs them JOBS at a time, each for the given
# time on its committed seeds (fuzz/corpus/<target>/, read only) plus a
# working corpus in build-fuzz/corpus/<target>/ that grows from run to run.
# Prints the executions of each target. Fails on any crash, sanitizer report,
# leak, timeout or out-of-memory: the input is then in
# build-fuzz/artifacts/<target>/ (reproduce: build-fuzz/fuzz/fuzz_<target> FILE).
# TARGETS="medit_mesh gmsh_ascii" limits the run to some targets.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=${1:-25}
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -gt 0 ]] || { echo "usage: $0 [SECONDS_PER_TARGET]" >&2; exit 2; }
jobs=${JOBS:-2}
build_dir=build-fuzz
targets=(${TARGETS:-medit_mesh medit_meshb medit_sol medit_solb gmsh_ascii gmsh_binary geometry ugrid_ascii ugrid_binary mapbc su2 vtu local_parameters})

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/install-deps.sh installs clang)" >&2; exit 1; }

# Ninja when it is there and the folder is not a Makefile build already (the
# same build either way now that all targets are one program, fuzz_all).
generator=()
if command -v ninja >/dev/null && [[ ! -f "$build_dir/Makefile" ]]; then
  generator=(-G Ninja)
fi
echo "==== configure $build_dir/ (clang++, libFuzzer + ASan + UBSan) ===="
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DAR3_BUILD_FUZZERS=ON \
  -DAR3_BUILD_TESTS=OFF -DAR3_BUILD_TOOLS=OFF -DAR3_BUILD_EXAMPLES=OFF >/dev/null
echo "==== build ($build_dir/, -j$jobs) ===="
# fuzz_all: one program for every target (fuzz_<target> links to it).
cmake --build "$build_dir" -j "$jobs" --target fuzz_all

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# fuzz_one TARGET: fuzzes one target; its report goes to $build_dir/fuzz-TARGET.report
# (the summary line, then the failure's details) and its status to .status.
fuzz_one() {
  local t=$1
  local corpus="$build_dir/corpus/$t" artifacts="$build_dir/artifacts/$t" log="$build_dir/fuzz-$t.log"
  local report="$build_dir/fuzz-$t.report" status=0
  mkdir -p "$corpus" "$artifacts"
  "$build_dir/fuzz/fuzz_$t" "$corpus" "fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || status=$?
  local execs units crashes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  units=$(find "$corpus" -type f | wc -l)
  crashes=$(find "$artifacts" -type f | wc -l)
  {
    printf '%-12s %12s executions  %5s corpus files  %d crash(es)  exit %d\n' "$t" "${execs:-?}" "$units" "$crashes" "$status"
    if [[ $status -ne 0 || $crashes -ne 0 ]]; then
      echo "fuzz_$t FAILED (exit $status): see $log and $artifacts/"
      grep -m 5 -E 'ERROR|SUMMARY|runtime error|unexpected|does not start|abort' "$log" || true
      # The failing inputs themselves, so that a CI log alone reproduces them
      # (base64 -d > FILE; build-fuzz/fuzz/fuzz_<target> FILE).
      for a in $(find "$artifacts" -type f | head -n 3); do
        echo "---- $(basename "$a") ($(stat -c %s "$a") bytes), base64:"
        head -c 4096 "$a" | base64
      done
    fi
  } >"$report"
  [[ $status -eq 0 && $crashes -eq 0 ]] && echo 0 >"$build_dir/fuzz-$t.status" || echo 1 >"$build_dir/fuzz-$t.status"
}

# The targets run $jobs at a time (one per core): each still gets its full
# time, the whole run takes 1/$jobs of it.
echo "==== fuzzing ${#targets[@]} targets, ${seconds} s each, $jobs at a time ===="
running=0
for t in "${targets[@]}"; do
  rm -f "$build_dir/fuzz-$t.status" "$build_dir/fuzz-$t.report"
  fuzz_one "$t" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

summary=()
failed=0
for t in "${targets[@]}"; do
  report="$build_dir/fuzz-$t.report"
  [[ -f $report ]] || { echo "fuzz_$t: no report" >&2; failed=1; continue; }
  summary+=("$(head -n 1 "$report")")
  if [[ "$(cat "$build_dir/fuzz-$t.status" 2>/dev/null)" != 0 ]]; then
    failed=1
    tail -n +2 "$report" >&2
  fi
done

echo
echo "==== fuzz summary (${seconds} s per target) ===="
printf '%s\n' "${summary[@]}"
if [[ $failed -ne 0 ]]; then
  echo "fuzz: FAILED" >&2
  exit 1
fi
echo "fuzz: no crash"
