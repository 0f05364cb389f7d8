#!/usr/bin/env bash
# The demo: adapts the UGAWG cube to the "linear" analytic metric (6 cycles, the
# UGAWG protocol), prints the
# adapted mesh's statistics in that metric and writes a ParaView file.
# Installs the dependencies first (scripts/install-deps.sh), builds only ar3.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

section() { printf '\n==== %s ====\n' "$*"; }

input=data/cube-linear-00.mesh
adapted=out/cube-linear-adapted.mesh
paraview_file=out/cube-linear-adapted.vtu
ar3=build/tools/ar3

section "dependencies"
bash scripts/install-deps.sh

section "build ar3 (Release, build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --target ar3 -j "${JOBS:-$(nproc)}"

mkdir -p out

section "adapt $input to the UGAWG linear metric: 6 cycles, the UGAWG protocol"
"$ar3" adapt "$input" --ugawg linear --cycles 6 -o "$adapted"

section "statistics of $adapted in the UGAWG linear metric"
"$ar3" stats "$adapted" --ugawg linear

section "convert to VTK, with the quality and the metric for ParaView"
"$ar3" convert "$adapted" "$paraview_file" --ugawg linear

[[ -s "$paraview_file" ]] || { echo "demo: $paraview_file was not written" >&2; exit 1; }

section "done"
echo "Adapted mesh:  $PWD/$adapted"
echo "ParaView file: $PWD/$paraview_file   (open it with: paraview $paraview_file)"
