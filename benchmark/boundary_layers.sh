#!/usr/bin/env bash
# Boundary layers on the sphere in a box (doc/boundary_layers.md): adapt the
# mesh isotropically (h = 0.1, the analytic sphere), add 10 layers with
# h0 = 1e-5, q = 1.2 (`ar3 layers`), and, for comparison, the metric route
# (`ar3 metric --boundary-layer` then `ar3 adapt`) with h0 = 5e-3.
# Usage: benchmark/boundary_layers.sh BUILD_DIR  -> benchmark/results/boundary-layers/*.json
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR}
src=$(cd "$(dirname "$0")/.." && pwd)
ar3=$build/tools/ar3
out=$src/benchmark/results/boundary-layers
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
n=$(awk '/^Vertices/{getline; print $1; exit}' "$src/data/sphere-in-box.mesh")
{ printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%s\n1 1\n' "$n"; for ((i = 0; i < n; ++i)); do echo 0.1; done; echo End; } > "$work/iso.sol"
"$ar3" adapt "$src/data/sphere-in-box.mesh" --metric "$work/iso.sol" --geometry "$src/data/sphere-in-box.geometry" \
  -o "$work/sphere-iso.mesh" -q --json "$out/sphere-isotropic-adapt.json" > /dev/null
/usr/bin/time -f '%e s wall' "$ar3" layers "$work/sphere-iso.mesh" --body 7 --h0 1e-5 --growth 1.2 --layers 10 \
  -o "$work/sphere-layers.mesh" --json "$out/sphere-layers.json"
"$ar3" check "$work/sphere-layers.mesh"
"$ar3" metric "$work/sphere-iso.mesh" --boundary-layer --body 7 --h0 5e-3 --growth 1.2 --layers 10 --hmax 0.1 \
  --hgrad 1.5 -o "$work/bl.sol"
/usr/bin/time -f '%e s wall' timeout 900 "$ar3" adapt "$work/sphere-iso.mesh" --metric "$work/bl.sol" \
  --geometry "$src/data/sphere-in-box.geometry" -o "$work/sphere-direct.mesh" -q --json "$out/sphere-direct-adapt.json" \
  || echo "the metric route did not finish in 900 s"
