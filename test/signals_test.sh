#!/usr/bin/env bash
# ar3 interrupted by a signal (issue 8, "Robustness"): SIGINT (Ctrl-C) or
# SIGTERM while it adapts or while it writes must end it with a non-zero
# status and leave no output under the requested name, no temporary file,
# the input and the files written before untouched. Run by CTest as
#   bash test/signals_test.sh <path-to-ar3> <source-dir> <work-dir>
#
# The temporary files are removed by the handler of io/atomic_file.h, which
# ar3 installs with one line at the start of main():
#   Anisotropic_remeshing_3::io::install_signal_cleanup("ar3");
# The handler also prints "ar3: error: interrupted by SIGINT; ..." on
# standard error; the test asks for that line, so it fails, saying so, while
# ar3 does not install the handler.
set -euo pipefail

ar3=${1:?usage: signals_test.sh AR3 SOURCE_DIR WORK_DIR}
source_dir=$(cd "${2:?}" && pwd)
work=${3:?}
[[ -x "$ar3" ]] || { echo "signals_test: ar3 not built ($ar3)" >&2; exit 1; }
ar3=$(cd "$(dirname "$ar3")" && pwd)/$(basename "$ar3")
rm -rf "$work"
mkdir -p "$work"
cd "$work"

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
no_temporaries() {
  local left
  left=$(find . -name '*.tmp.*' | tr '\n' ' ')
  [[ -z "$left" ]] || fail "$1: temporary files left: $left"
  find . -name '*.tmp.*' -delete  # so the next check starts clean
}
handler_hint="tools/ar3.cpp main() must call Anisotropic_remeshing_3::io::install_signal_cleanup(\"ar3\") (io/atomic_file.h)"

cp "$source_dir/data/cube-linear-00.mesh" in.mesh
input_sum=$(sha256sum in.mesh)
echo "the result of an earlier run" > out.mesh
earlier_sum=$(sha256sum out.mesh)

# Job control on: without it bash starts background jobs with SIGINT ignored.
set -m

# ---- 1. SIGINT after ~1 s of a long adaptation ------------------------------------
"$ar3" adapt in.mesh --ugawg linear --cycles 6 -o out.mesh --json report.json > adapt.out 2> adapt.err &
pid=$!
sleep 1
if ! kill -0 "$pid" 2> /dev/null; then
  fail "ar3 adapt ended within 1 s, before the signal (see adapt.err); the test needs a longer run"
fi
kill -INT "$pid" 2> /dev/null || true
status=0
wait "$pid" || status=$?
echo "adapt interrupted by SIGINT: exit status $status"
[[ $status -ne 0 ]] || fail "SIGINT: exit status 0"
[[ $status -eq 130 ]] || fail "SIGINT: exit status $status, expected 130 (128 + SIGINT: ended by the signal)"
[[ "$(sha256sum in.mesh)" == "$input_sum" ]] || fail "SIGINT: the input changed"
[[ "$(sha256sum out.mesh)" == "$earlier_sum" ]] || fail "SIGINT: the earlier out.mesh was replaced"
[[ ! -e report.json ]] || fail "SIGINT: report.json was written"
no_temporaries "SIGINT"
grep -q 'interrupted by SIGINT' adapt.err ||
  fail "SIGINT: ar3 did not report the interruption on standard error: $handler_hint"

# ---- 2. SIGTERM at spread moments of a conversion, many while it writes -------------
# A mesh big enough that writing takes a while: two UGAWG cycles.
"$ar3" adapt in.mesh --ugawg linear --cycles 2 --max-passes 4 -q -o big.meshb > /dev/null
start=$(date +%s%N)
"$ar3" convert big.meshb whole.vtu --vtu-ascii > /dev/null
duration_ms=$((($(date +%s%N) - start) / 1000000))
# A signal that arrives before main() (while the shared libraries, OpenCASCADE's
# among them, are loaded) meets no handler yet: each signal is timed from the
# moment this ar3 has opened big.meshb, which main() does after installing it.
start=$(date +%s%N)
"$ar3" --help > /dev/null
startup_ms=$((($(date +%s%N) - start) / 1000000))
work_ms=$((duration_ms > startup_ms + 10 ? duration_ms - startup_ms : 10))
echo "convert big.meshb -> .vtu takes $duration_ms ms (start-up $startup_ms ms); sending SIGTERM at 10 moments of the $work_ms ms after start-up"
started() {  # $1: pid; true once it holds big.meshb or a temporary open, false once it ended
  local k
  for ((k = 0; k < 4000; ++k)); do
    kill -0 "$1" 2> /dev/null || return 1
    if ls -l "/proc/$1/fd" 2> /dev/null | grep -q -e 'big\.meshb' -e '\.tmp\.'; then return 0; fi
    sleep 0.0005
  done
  return 0
}
interrupted=0
for k in 1 2 3 4 5 6 7 8 9 10; do
  delay_ms=$((work_ms * (k - 1) / 10))
  "$ar3" convert big.meshb out.vtu --vtu-ascii > convert.out 2> convert.err &
  pid=$!
  started "$pid" || true
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  kill -TERM "$pid" 2> /dev/null || true
  status=0
  wait "$pid" || status=$?
  if [[ $status -eq 0 ]]; then
    [[ -s out.vtu ]] || fail "SIGTERM after $delay_ms ms: exit 0 but no out.vtu"
  else
    interrupted=$((interrupted + 1))
    [[ $status -eq 143 ]] || fail "SIGTERM after $delay_ms ms: exit status $status, expected 143 (128 + SIGTERM)"
    # A signal after the rename (the file complete, the process on its way
    # out) may still end it with 143: out.vtu is then the whole conversion.
    if [[ -e out.vtu ]]; then
      cmp -s out.vtu whole.vtu || fail "SIGTERM after $delay_ms ms: a partial out.vtu under the requested name"
    fi
    grep -q 'interrupted by SIGTERM' convert.err ||
      fail "SIGTERM after $delay_ms ms: no message on standard error: $handler_hint"
  fi
  no_temporaries "SIGTERM after $delay_ms ms"
  cat convert.err >> convert-all.err
  rm -f out.vtu
done
echo "$interrupted of 10 conversions were interrupted"
[[ $interrupted -gt 0 ]] || fail "no conversion was interrupted: the signals all came after the end"
# In the sanitizer build a finding exits 1 like an error: look for the report.
! grep -Eq 'Sanitizer|runtime error:' adapt.err convert-all.err || fail "a sanitizer report: $(grep -Eh -m 3 'Sanitizer|runtime error:' adapt.err convert-all.err)"
[[ "$(sha256sum in.mesh)" == "$input_sum" ]] || fail "the input changed"
set +m

if [[ $failures -ne 0 ]]; then
  echo "signals_test: $failures failure(s)" >&2
  exit 1
fi
echo "signals_test: passed"
