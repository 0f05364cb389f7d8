#!/usr/bin/env bash
# A per-patch hausd on the hemisphere-cylinder (issue 22, "Must show"): fine
# on the body, coarse on the farfield, through `ar3 adapt --local-parameters`.
#
#   1. hsc-gmsh-26.msh with its 5 physical surfaces named after their CAD
#      faces ($PhysicalNames: farfield symmetry outflow body_cylinder body_nose),
#      converted to CGNS (ZoneBC/Family names) as cgns_hemisphere_cylinder.sh does;
#   2. uniform: ar3 adapt in.cgns --geometry hemisph-cyl.stp --hausd D --hmin H -o uniform.cgns
#      (H = 0.01: the default hmin, diagonal / 1000 = 0.24, is about half
#      the body's radius 0.5 and would bound the body's sizes in both runs)
#   3. local:   the same with --local-parameters local.par:
#        patch body_nose     hausd=D/10
#        patch body_cylinder hausd=D/10
#        patch farfield      hausd=D*10
#      (the other patches, symmetry and outflow, keep D);
#   4. the vertices of each patch in the input and in both results.
#
#   benchmark/local_hausd_hemisphere_cylinder.sh [--out DIR] [--hausd D] [--hmin H]
# Leaves DIR/local_hausd_hemisphere_cylinder.json and DIR/*.log. Needs ar3
# built with CGNS and OpenCASCADE. AR3=path/to/ar3.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source benchmark/common.sh

out=benchmark/results/local_parameters
hausd=0.05
hmin=0.01
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --hausd) hausd=$2; shift 2 ;;
    --hmin) hmin=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR] [--hausd D] [--hmin H]" >&2; exit 2 ;;
  esac
done
data=${AR3_DATA:-/work/shared/data}/ugawg/hemisphere-cylinder
ar3_binary
ar3=$(realpath "$ar3")
mkdir -p "$out"
out=$(realpath "$out")
make_work_dir
cd "$work"

named_hemisphere_cylinder "$data" named.msh
"$ar3" convert named.msh in.cgns >/dev/null
fine=$(awk -v d="$hausd" 'BEGIN { printf "%g", d / 10 }')
coarse=$(awk -v d="$hausd" 'BEGIN { printf "%g", d * 10 }')
cat > local.par <<EOF
# fine on the body, coarse on the farfield; symmetry and outflow keep --hausd $hausd
patch body_nose     hausd=$fine
patch body_cylinder hausd=$fine
patch farfield      hausd=$coarse
EOF
cp local.par "$out/local.par"

run() {  # run NAME [extra options]: adapt, time, per-patch counts from a Medit copy
  local name=$1
  shift
  local start end
  start=$(date +%s.%N)
  "$ar3" adapt in.cgns --geometry "$data/hemisph-cyl.stp" --hausd "$hausd" --hmin "$hmin" "$@" -o "$name.cgns" \
    --json "$name.json" > "$out/$name.log"
  end=$(date +%s.%N)
  echo "$end - $start" | bc > "$name.seconds"
  "$ar3" convert "$name.cgns" "$name.mesh" >/dev/null
}
"$ar3" convert in.cgns in.mesh >/dev/null
run uniform
run local --local-parameters local.par

/usr/bin/python3 - "$out/local_hausd_hemisphere_cylinder.json" "$hausd" "$hmin" <<'PY'
import json, sys
names = {1: "farfield", 2: "symmetry", 3: "outflow", 4: "body_cylinder", 5: "body_nose"}
def counts(path):
    lines = open(path).read().split("\n")
    def section(key):
        i = next(k for k, l in enumerate(lines) if l.strip() == key)
        n = int(lines[i + 1])
        return [l.split() for l in lines[i + 2:i + 2 + n]]
    verts = section("Vertices")
    tris = section("Triangles")
    per = {}
    for t in tris:
        per.setdefault(int(t[3]), set()).update(int(x) for x in t[:3])
    tets = section("Tetrahedra")
    return {"vertices": len(verts), "tetrahedra": len(tets),
            "patch_vertices": {names.get(k, str(k)): len(v) for k, v in sorted(per.items())}}
r = {"case": "hemisphere-cylinder hsc-gmsh-26.msh (named) -> CGNS", "hausd": float(sys.argv[2]), "hmin": float(sys.argv[3]),
     "local_parameters": open("local.par").read(), "input": counts("in.mesh")}
for name in ("uniform", "local"):
    c = counts(name + ".mesh")
    c["adapt_seconds"] = round(float(open(name + ".seconds").read()), 2)
    st = json.load(open(name + ".json"))["statistics"]
    for k in ("quality_min", "min_quality", "unit_edges", "unit_edge_share"):
        if k in st: c[k] = st[k]
    r[name] = c
json.dump(r, open(sys.argv[1], "w"), indent=2)
print(json.dumps(r, indent=2))
PY
