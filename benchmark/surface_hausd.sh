#!/usr/bin/env bash
# Distance of adapted boundaries to the true curved surface against the
# Hausdorff tolerance (--hausd), on the gmsh-made cases of data/.
#
#   benchmark/surface_hausd.sh [--meshes "sphere-in-box torus-in-box"] [--eps "1e-2 1e-3 1e-4"]
#                              [--out DIR] [--patch ID] [--adapt-options "..."]   (more options of ar3 adapt)
#
# For every MESH and EPS: `ar3 adapt data/MESH.mesh --geometry data/MESH.geometry
# --hausd EPS -o OUT.mesh --json OUT-report.json --quiet`, timed by
# /usr/bin/time -v (wall time, peak RSS), then `ar3 distance OUT.mesh
# --geometry data/MESH.geometry --json OUT-distance.json` (distances of the
# boundary vertices, triangle centroids and edge midpoints to each patch's
# surface, geometry/surface_distance.h). Each run leaves DIR/MESH-EPS.json
# (adapt report + distance report + time and memory) and DIR/MESH-EPS-distance.txt.
# Then benchmark/surface_hausd.py writes DIR/summary.json and DIR/table.md:
# per run the vertices and largest centroid distance of the curved patch
# (ID, default 7: the sphere, the torus), its ratio to EPS, tets, time, memory.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

meshes="sphere-in-box torus-in-box"
epsilons="1e-2 1e-3 1e-4"
out=benchmark/results/surface-hausd
patch=7
adapt_options=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --meshes) meshes=$2; shift 2 ;;
    --eps) epsilons=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --patch) patch=$2; shift 2 ;;
    --adapt-options) adapt_options=$2; shift 2 ;;
    *) echo "usage: $0 [--meshes \"M1 M2 ...\"] [--eps \"E1 E2 ...\"] [--out DIR] [--patch ID] [--adapt-options \"...\"]" >&2
       exit 2 ;;
  esac
done

source benchmark/common.sh
ar3_binary
mkdir -p "$out"
make_work_dir

for mesh in $meshes; do
  for eps in $epsilons; do
    name=$mesh-$eps
    /usr/bin/time -v -o "$work/$name.time" \
      "$ar3" adapt "data/$mesh.mesh" --geometry "data/$mesh.geometry" --hausd "$eps" $adapt_options \
      -o "$work/$name.mesh" --json "$work/$name-report.json" --quiet >/dev/null
    "$ar3" distance "$work/$name.mesh" --geometry "data/$mesh.geometry" --json "$work/$name-distance.json" \
      >"$out/$name-distance.txt"
    python3 - "$name" "$mesh" "$eps" "$patch" "$work" "$out/$name.json" <<'PY'
import json, re, sys
name, mesh, eps, patch, work, dest = sys.argv[1:]
text = open(f"{work}/{name}.time").read()
h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
wall = float(h) * 3600 + float(m) * 60 + float(s)
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024.0
report = json.load(open(f"{work}/{name}-report.json"))
distance = json.load(open(f"{work}/{name}-distance.json"))
result = {"run": name, "mesh": mesh, "eps": float(eps), "patch": int(patch),
          "wall_seconds": wall, "peak_rss_mb": rss, "adapt": report, "distance": distance}
json.dump(result, open(dest, "w"), indent=1)
curved = next((p for p in distance["patches"] if p["patch"] == int(patch)), None)
if curved is None:
    print(f"{name:>22}: no patch {patch} in the distance report", flush=True)
else:
    c = curved["centroids"]["max"]
    print(f'{name:>22}: {curved["vertices"]["count"]:>7} vertices on patch {patch}  '
          f'{distance["mesh"]["tetrahedra"]:>8} tets  centroid max {c:.3e} = {c / float(eps):.2f} eps  '
          f'{wall:.1f} s  {rss:.0f} MB', flush=True)
PY
  done
done
python3 benchmark/surface_hausd.py "$out" --patch "$patch"
