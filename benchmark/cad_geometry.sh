#!/usr/bin/env bash
# The CAD geometry's must-show runs (issue "CAD geometry", doc/cad.md), each
# leaving DIR/NAME.json (the adapt report, the distance report of the result
# to the CAD faces, wall time and peak memory) and DIR/NAME.log:
#
#   cc-linear          cube-cylinder, UGAWG linear, 6 cycles, --geometry cube-cylinder.step
#   cc-linear-hausd    the same with --hausd 0.001 (quadric-fit surface metric)
#   cc-linear-hausd-k  the same with --hausd 0.001 --cad-curvature (CAD curvature metric)
#   cc-linear-hausd-a  the same with the analytic --geometry cube-cylinder.geometry (reference)
#   cone-uniform       cone-cone from its 17-vertex tessellation, h = 0.1 (--hmax 0.1), 6 cycles
#
# then DIR/summary.json (over every NAME.json in DIR): per run tets, min quality, unit edges, volume (and
# its error against 1 − π/16 for the cube-cylinder), the largest vertex and
# centroid distance to the CAD faces, seconds.
#
#   benchmark/cad_geometry.sh [--out DIR] [--runs "cc-linear cone-uniform ..."]
# AR3=path/to/ar3 (default build/tools/ar3, built with OpenCASCADE).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=benchmark/results/cad
runs="cc-linear cc-linear-hausd cc-linear-hausd-k cc-linear-hausd-a cone-uniform"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR] [--runs \"NAME ...\"]" >&2; exit 2 ;;
  esac
done
ar3=${AR3:-build/tools/ar3}
[[ -x $ar3 ]] || { echo "cad_geometry: $ar3 is not built (cmake --build build --target ar3)" >&2; exit 1; }
mkdir -p "$out"

for name in $runs; do
  case $name in
    cc-linear) args=(data/cube-cylinder.mesh --ugawg linear --cycles 6 --geometry data/cube-cylinder.step); geo=data/cube-cylinder.step ;;
    cc-linear-hausd) args=(data/cube-cylinder.mesh --ugawg linear --cycles 6 --geometry data/cube-cylinder.step --hausd 0.001 --quadric-fit); geo=data/cube-cylinder.step ;;
    cc-linear-hausd-k) args=(data/cube-cylinder.mesh --ugawg linear --cycles 6 --geometry data/cube-cylinder.step --hausd 0.001 --cad-curvature); geo=data/cube-cylinder.step ;;
    cc-linear-hausd-a) args=(data/cube-cylinder.mesh --ugawg linear --cycles 6 --geometry data/cube-cylinder.geometry --hausd 0.001 --quadric-fit); geo=data/cube-cylinder.step ;;
    cone-uniform) args=(data/cone-cone.meshb --hmax 0.1 --cycles 6 --geometry data/cone-cone.step); geo=data/cone-cone.step ;;
    *) echo "cad_geometry: unknown run '$name'" >&2; exit 2 ;;
  esac
  echo "== $name: ar3 adapt ${args[*]}"
  side=()
  [[ $name == cc-linear-hausd-a ]] || side=(--cad-association "$out/$name.cad")  # needs a CAD --geometry
  /usr/bin/time -f '%e %M' -o "$out/$name.time" "$ar3" adapt "${args[@]}" -o "$out/$name.mesh" \
    --json "$out/$name-report.json" "${side[@]}" --quiet --overwrite >"$out/$name.log" 2>&1 ||
    { cat "$out/$name.log"; exit 1; }
  "$ar3" distance "$out/$name.mesh" --geometry "$geo" --json "$out/$name-distance.json" >"$out/$name-distance.txt"
  "$ar3" check "$out/$name.mesh" >>"$out/$name.log"
  read -r seconds rss <"$out/$name.time"
  python3 - "$out" "$name" "$seconds" "$rss" <<'EOF'
import json, math, sys
out, name, seconds, rss = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
report = json.load(open(f"{out}/{name}-report.json"))
distance = json.load(open(f"{out}/{name}-distance.json"))
run = {"run": name, "seconds": seconds, "peak_rss_kb": rss, "adapt": report, "distance": distance}
try:  # the association side file: how many boundary vertices on a face, an edge, a CAD vertex
    counts = {"face": 0, "edge": 0, "vertex": 0}
    for line in open(f"{out}/{name}.cad"):
        w = line.split("#")[0].split()
        if len(w) >= 3 and w[0].isdigit() and w[1] in counts:
            counts[w[1]] += 1
    run["side_file_records"] = counts
except FileNotFoundError:
    pass
json.dump(run, open(f"{out}/{name}.json", "w"), indent=1)
EOF
  rm -f "$out/$name-report.json" "$out/$name-distance.json" "$out/$name.time" "$out/$name.mesh" "$out/$name.cad"
done

# The summary: every run of DIR (also those of earlier invocations).
python3 - "$out" <<'EOF'
import glob, json, math, os, sys
out = sys.argv[1]
names = sorted(os.path.basename(p)[:-5] for p in glob.glob(f"{out}/*.json") if not p.endswith("summary.json"))
exact = 1 - math.pi / 16
rows = []
for name in names:
    r = json.load(open(f"{out}/{name}.json"))
    s = r["adapt"]["statistics"]
    d = r["distance"]
    def find(obj, *keys):
        for k in keys:
            obj = obj.get(k, {}) if isinstance(obj, dict) else {}
        return obj if obj != {} else None
    row = {"run": name, "seconds": r["seconds"], "side_file_records": r.get("side_file_records"), "tets": find(s, "tetrahedra"),
           "min_quality": find(s, "quality", "min"), "unit_edges_share": find(s, "edge_length", "unit_share"),
           "volume": find(s, "volume"),
           "max_vertex_distance": find(d, "total", "vertices", "max"),
           "max_centroid_distance": find(d, "total", "centroids", "max")}
    if name.startswith("cc-") and row["volume"] is not None:
        row["volume_error"] = row["volume"] - exact
    rows.append(row)
json.dump({"exact_cube_cylinder_volume": exact, "runs": rows}, open(f"{out}/summary.json", "w"), indent=1)
for row in rows:
    print(json.dumps(row))
EOF
