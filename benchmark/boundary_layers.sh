#!/usr/bin/env bash
# Boundary layers (doc/boundary_layers.md), both routes, on the sphere in a box
# first adapted isotropically (h = 0.1 on the analytic sphere) and on the
# NACA 0012 wing in a box (data/naca-wing-in-box.mesh, as made by gmsh):
#   - layer by layer (`ar3 layers`, --method prisms and paper): sphere h0 = 1e-5
#     and 1e-3, wing h0 = 1e-4, q = 1.2, 10 layers;
#   - the metric route (`ar3 adapt --boundary-layer`: M_bl of eq. 11 at every
#     point, then the unit mesh), sphere h0 = 1e-3, q = 1.2, 10 layers, hmax 0.1;
#   - for every result: `ar3 columns` (the wall-aligned cells, the same measure
#     for both routes), `ar3 check`, the UGAWG statistics in M_bl (`ar3 metric
#     --boundary-layer` on the result, then `ar3 stats`), wall time and peak
#     memory (/usr/bin/time -v);
#   - zoomed cuts of both sphere results and of the wing (doc/images/bl-*.png).
#
# `benchmark/boundary_layers.sh BUILD_DIR prisms` runs the layer route only,
# written as prisms (`--prisms`): the wing at h0 = 1e-4 (without and with
# `--taper`), the hemisphere-cylinder at h0 = 1e-4 and the sphere at
# h0 = 1e-3 (q = 1.2, 10 layers); meshio reads each hybrid file back (the
# wedges' count and smallest volume: prisms-*-meshio.json), then `ar3 adapt
# --prisms` above the wing's layers (size 0.1) keeps every prism.
#
# `benchmark/boundary_layers.sh BUILD_DIR remesh` runs the layer route with
# prisms on the wing (h0 = 1e-4, q = 1.2, 10 layers; h0 = 1e-6, q = 1.15,
# 35 layers), the hemisphere-cylinder (h0 = 1e-4) and the sphere (h0 =
# 1e-3), each four ways: `--swap-every-layer --no-remesh-above` (the
# behaviour before: swaps after every layer, columns stop where pushing does
# not help), `--swap-every-layer` (the mesh above re-meshed there),
# `--no-remesh-above` (the swaps after the last layer only) and the default
# (both) (remesh-*.json).
# Usage: benchmark/boundary_layers.sh BUILD_DIR [all|prisms|remesh]  -> benchmark/results/boundary-layers/*.json
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [all|prisms]}
mode=${2:-all}
src=$(cd "$(dirname "$0")/.." && pwd)
ar3=${AR3:-$build/tools/ar3}
out=$src/benchmark/results/boundary-layers
images=$src/doc/images
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out" "$images"

# timed NAME CMD...: runs CMD under /usr/bin/time -v; NAME.time holds wall time and peak memory.
timed() {
  local name=$1
  shift
  /usr/bin/time -v "$@" > "$work/$name.log" 2> "$work/$name.time"
  cat "$work/$name.log"
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$work/$name.time")
  rss=$(awk -F': ' '/Maximum resident set size/{print $2}' "$work/$name.time")
  printf '{"run": "%s", "wall_clock": "%s", "peak_rss_kib": %s}\n' "$name" "$wall" "$rss" > "$out/$name-time.json"
  echo "$name: wall $wall, peak RSS $rss KiB"
}

# measure NAME MESH BODY H0 [GROWTH LAYERS]: columns, validity and statistics in M_bl of a result.
measure() {
  local name=$1 mesh=$2 body=$3 h0=$4 q=${5:-1.2} k=${6:-10}
  "$ar3" columns "$mesh" --body "$body" --h0 "$h0" --growth $q --layers $k --json "$out/$name-columns.json"
  "$ar3" check "$mesh"
  "$ar3" metric "$mesh" --boundary-layer --body "$body" --h0 "$h0" --growth $q --layers $k --hmax 0.1 \
    -o "$work/$name-bl.sol" > /dev/null
  "$ar3" stats "$mesh" --metric "$work/$name-bl.sol" --json "$out/$name-stats-in-Mbl.json" > /dev/null
}

# meshio_prisms NAME MESH: the wedges meshio reads in MESH, their smallest volume (Medit order).
meshio_prisms() {
  /usr/bin/python3 - "$2" > "$out/$1-meshio.json" <<'PY'
import json, sys
import meshio
import numpy as np
m = meshio.read(sys.argv[1])
w = np.concatenate([c.data for c in m.cells if c.type == "wedge"])
p = [m.points[w[:, i]] for i in range(6)]
vol = lambda a, b, c, d: np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0
v = vol(p[0], p[1], p[2], p[3]) + vol(p[1], p[2], p[3], p[4]) + vol(p[2], p[3], p[4], p[5])
tets = sum(len(c.data) for c in m.cells if c.type == "tetra")
print(json.dumps({"wedges": int(len(w)), "tetra": int(tets), "smallest_wedge_volume": float(v.min()),
                  "non_positive_wedges": int((v <= 0).sum())}))
PY
  cat "$out/$1-meshio.json"
}

if [[ $mode == prisms ]]; then
  for taper in "" --taper; do
    name=prisms-wing-h0-1e-4${taper:+-taper}
    timed $name "$ar3" layers "$src/data/naca-wing-in-box.mesh" --body 7 --h0 1e-4 --growth 1.2 --layers 10 $taper \
      --prisms -o "$work/$name.mesh" --json "$out/$name.json"
    "$ar3" check "$work/$name.mesh"
    meshio_prisms $name "$work/$name.mesh"
  done
  hsc_data=${HSC_DATA:-/work/shared/data/ugawg/hemisphere-cylinder}
  if [[ -f $hsc_data/hsc-gmsh-26.msh ]]; then
    source "$src/benchmark/common.sh"
    named_hemisphere_cylinder "$hsc_data" "$work/hsc.msh"
    name=prisms-hsc-h0-1e-4
    timed $name "$ar3" layers "$work/hsc.msh" --body 4,5 --h0 1e-4 --growth 1.2 --layers 10 --prisms \
      -o "$work/$name.mesh" --json "$out/$name.json"
    "$ar3" check "$work/$name.mesh"
    meshio_prisms $name "$work/$name.mesh"
  fi
fi

n=$(awk '/^Vertices/{getline; print $1; exit}' "$src/data/sphere-in-box.mesh")
{ printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%s\n1 1\n' "$n"; for ((i = 0; i < n; ++i)); do echo 0.1; done; echo End; } > "$work/iso.sol"
"$ar3" adapt "$src/data/sphere-in-box.mesh" --metric "$work/iso.sol" --geometry "$src/data/sphere-in-box.geometry" \
  -o "$work/sphere-iso.mesh" -q --json "$out/sphere-isotropic-adapt.json" > /dev/null

if [[ $mode == remesh ]]; then
  hsc_data=${HSC_DATA:-/work/shared/data/ugawg/hemisphere-cylinder}
  source "$src/benchmark/common.sh"
  named_hemisphere_cylinder "$hsc_data" "$work/hsc.msh"
  for run in "wing-h0-1e-4:$src/data/naca-wing-in-box.mesh:7:1e-4:1.2:10" \
    "wing-h0-1e-6-35:$src/data/naca-wing-in-box.mesh:7:1e-6:1.15:35" "hsc-h0-1e-4:$work/hsc.msh:4,5:1e-4:1.2:10" \
    "sphere-h0-1e-3:$work/sphere-iso.mesh:7:1e-3:1.2:10"; do
    IFS=: read -r case input body h0 q k <<< "$run"
    for how in before remesh swap-last default; do
      flags=()
      [[ $how == before ]] && flags=(--swap-every-layer --no-remesh-above)
      [[ $how == remesh ]] && flags=(--swap-every-layer)
      [[ $how == swap-last ]] && flags=(--no-remesh-above)
      name=remesh-$case-$how
      timed $name "$ar3" layers "$input" --body $body --h0 $h0 --growth $q --layers $k --prisms "${flags[@]}" \
        -o "$work/$name.mesh" --json "$out/$name.json"
      "$ar3" check "$work/$name.mesh"
    done
  done
  exit 0
fi

if [[ $mode == prisms ]]; then
  name=prisms-sphere-h0-1e-3
  timed $name "$ar3" layers "$work/sphere-iso.mesh" --body 7 --h0 1e-3 --growth 1.2 --layers 10 --prisms \
    -o "$work/$name.mesh" --json "$out/$name.json"
  "$ar3" check "$work/$name.mesh"
  meshio_prisms $name "$work/$name.mesh"
  # ar3 adapt on the wing's hybrid file: the prisms read as tets, frozen, written as prisms again.
  name=prisms-wing-h0-1e-4-adapted-above-0.1
  timed $name "$ar3" adapt "$work/prisms-wing-h0-1e-4.mesh" --hmax 0.1 --prisms -o "$work/$name.mesh" --json "$out/$name.json"
  "$ar3" check "$work/$name.mesh"
  meshio_prisms $name "$work/$name.mesh"
  exit 0
fi

for method in prisms paper; do
  for h0 in 1e-5 1e-3; do
    name=sphere-layers-$method-h0-$h0
    timed "$name" "$ar3" layers "$work/sphere-iso.mesh" --body 7 --h0 $h0 --growth 1.2 --layers 10 --method $method \
      -o "$work/$name.mesh" --json "$out/$name.json"
    measure "$name" "$work/$name.mesh" 7 $h0
  done
done
timed sphere-metric-route-h0-1e-3 "$ar3" adapt "$work/sphere-iso.mesh" --boundary-layer --body 7 --h0 1e-3 --growth 1.2 \
  --layers 10 --hmax 0.1 --hgrad 1.5 --geometry "$src/data/sphere-in-box.geometry" -o "$work/sphere-direct.mesh" -q \
  --json "$out/sphere-metric-route-h0-1e-3.json"
measure sphere-metric-route-h0-1e-3 "$work/sphere-direct.mesh" 7 1e-3

for method in prisms paper; do
  name=wing-layers-$method-h0-1e-4
  timed $name "$ar3" layers "$src/data/naca-wing-in-box.mesh" --body 7 --h0 1e-4 --growth 1.2 --layers 10 \
    --method $method -o "$work/$name.mesh" --json "$out/$name.json"
  measure $name "$work/$name.mesh" 7 1e-4
done

# The hemisphere-cylinder (UGAWG; its physical surfaces named): body = the
# cylinder (4) and the nose (5); the rim on the symmetry plane y = 0 and on
# the outflow plane x = 10, where the columns slide.
hsc_data=${HSC_DATA:-/work/shared/data/ugawg/hemisphere-cylinder}
if [[ -f $hsc_data/hsc-gmsh-26.msh ]]; then
  source "$src/benchmark/common.sh"
  named_hemisphere_cylinder "$hsc_data" "$work/hsc.msh"
  name=hsc-layers-prisms-h0-1e-4
  timed $name "$ar3" layers "$work/hsc.msh" --body 4,5 --h0 1e-4 --growth 1.2 --layers 10 -o "$work/$name.mesh" \
    --json "$out/$name.json"
  measure $name "$work/$name.mesh" 4,5 1e-4
else
  echo "no $hsc_data/hsc-gmsh-26.msh (set HSC_DATA): the hemisphere-cylinder rows are skipped"
fi

# The wing with first cells near y+ = 1: h0 = 1e-6 chord, q = 1.15, 35 layers.
name=wing-layers-prisms-h0-1e-6-35
timed $name "$ar3" layers "$src/data/naca-wing-in-box.mesh" --body 7 --h0 1e-6 --growth 1.15 --layers 35 \
  -o "$work/$name.mesh" --json "$out/$name.json"
measure $name "$work/$name.mesh" 7 1e-6 1.15 35

# Then adapted above the frozen layers, twice across files (`ar3 adapt`
# recognizes the layers' vertex references): an isotropic size 0.08, twice
# (the second on the first's output); the wall columns measured after each.
prev="$work/$name.mesh"
for h in 0.08 0.08-cycle-2; do
  n=$(awk '/^Vertices/{getline; print $1; exit}' "$prev")
  { printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%s\n1 1\n' "$n"; for ((i = 0; i < n; ++i)); do echo ${h%%-*}; done; echo End; } > "$work/iso-$h.sol"
  next=wing-layers-h0-1e-6-35-adapted-above-$h
  timed $next "$ar3" adapt "$prev" --metric "$work/iso-$h.sol" -o "$work/$next.mesh" --json "$out/$next.json"
  "$ar3" columns "$work/$next.mesh" --body 7 --h0 1e-6 --growth 1.15 --layers 35 --json "$out/$next-columns.json"
  "$ar3" check "$work/$next.mesh"
  prev="$work/$next.mesh"
done

# Pictures: cuts coloured by the quality in M_bl, zoomed on the wall.
picture() {
  local name=$1 mesh=$2 cut=$3 window=$4
  "$ar3" plot "$mesh" --metric "$work/$name-bl.sol" --cut "$cut" --window "$window" -o "$work/$name" > /dev/null
  rsvg-convert -w 760 "$work/$name-cut.svg" -o "$images/bl-$name-cut.png"
}
for method in prisms paper; do
  picture sphere-layers-$method-h0-1e-3 "$work/sphere-layers-$method-h0-1e-3.mesh" z=0.001 0.44,0.56,-0.06,0.06
  picture wing-layers-$method-h0-1e-4 "$work/wing-layers-$method-h0-1e-4.mesh" z=0.5 0.9,0.91,0.008,0.018
done
picture sphere-metric-route-h0-1e-3 "$work/sphere-direct.mesh" z=0.001 0.44,0.56,-0.06,0.06
# The 35 layers at h0 = 1e-6: cuts through the trailing edge (z = 0.5) and
# through the tip cap's rim (x = 0.5, near y = 0.053, z = 1).
picture wing-layers-prisms-h0-1e-6-35 "$work/wing-layers-prisms-h0-1e-6-35.mesh" z=0.5 0.998,1.002,-0.002,0.002
mv "$images/bl-wing-layers-prisms-h0-1e-6-35-cut.png" "$images/bl-wing-35-layers-trailing-edge-cut.png"
picture wing-layers-prisms-h0-1e-6-35 "$work/wing-layers-prisms-h0-1e-6-35.mesh" x=0.5 0.0515,0.0545,0.9985,1.0015
mv "$images/bl-wing-layers-prisms-h0-1e-6-35-cut.png" "$images/bl-wing-35-layers-cap-rim-cut.png"
