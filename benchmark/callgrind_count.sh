#!/usr/bin/env bash
# The instruction count of one fixed small case under valgrind's callgrind: a
# figure that does not depend on the machine's load, so a slowdown shows.
#
#   [AR3=build/tools/ar3] benchmark/callgrind_count.sh
#
# Case: data/cube-linear-00.mesh adapted to the analytic UGAWG linear metric
# times 0.05 (`ar3 adapt --ugawg linear --metric-scale 0.05`, ~650 tets, the
# default parameters). Prints the total (whole process, start-up and reading
# included); compare with benchmark/callgrind_count.txt.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source benchmark/common.sh
ar3_binary
make_work_dir
valgrind --tool=callgrind --callgrind-out-file="$work/callgrind.out" \
  "$ar3" adapt data/cube-linear-00.mesh --ugawg linear --metric-scale 0.05 -o "$work/out.mesh" --quiet \
  2>"$work/valgrind.log" >/dev/null
grep -o "Collected : [0-9]*" "$work/valgrind.log" | sed 's/Collected : /instructions: /'
"$ar3" stats "$work/out.mesh" --ugawg linear --metric-scale 0.05 | grep -E "tetrahedra|UGAWG mean|unit:"
