#!/usr/bin/env bash
# Builds the reference manual (doc/Doxyfile) into OUT (default build-doc/):
# the user manual pages and the reference of the public headers. Fails on any
# Doxygen warning. Needs `doxygen` (scripts/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-build-doc}
command -v doxygen >/dev/null || { echo "doc.sh: doxygen not found (apt-get install doxygen)" >&2; exit 1; }
mkdir -p "$out"
start=$SECONDS
AR3_DOC_OUTPUT="$out" doxygen doc/Doxyfile
pages=$(find "$out/html" -name '*.html' | wc -l)
echo "doc.sh: reference manual in $out/html/index.html ($pages pages, 0 warnings, $((SECONDS - start)) s)"
