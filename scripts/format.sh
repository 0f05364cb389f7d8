#!/usr/bin/env bash
# The C++ style of .clang-format (clang-format 14, Debian's clang-format),
# applied to the files formatted so far:
#   scripts/format.sh           reformat them in place
#   scripts/format.sh --check   list the files whose format differs; exit 1 if any (CI)
# The list grows as files are brought to the style (a whole-tree reformat
# would have collided with the branches in flight); every new file goes in it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
files=(tools/*.cpp tools/*.h include/Anisotropic_remeshing_3/jobs/*.h test/jobs_*_test.cpp
  include/Anisotropic_remeshing_3/operators/adapt_visitor.h)
command -v clang-format > /dev/null || { echo "format.sh: clang-format is not installed (scripts/install-deps.sh)" >&2; exit 1; }
if [[ "${1:-}" == --check ]]; then
  bad=()
  for f in "${files[@]}"; do
    clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
  done
  if [[ ${#bad[@]} -gt 0 ]]; then
    echo "format.sh: not in the style of .clang-format (run scripts/format.sh): ${bad[*]}" >&2
    exit 1
  fi
  echo "format.sh: ${#files[@]} files in the style of .clang-format"
else
  clang-format -i "${files[@]}"
fi
