#!/usr/bin/env bash
# The hemisphere-cylinder through CGNS (issue 22, "Must show"): the UGAWG
# gmsh mesh with physical groups -> CGNS with named ZoneBC -> ar3 adapt ->
# CGNS with the same names and a vertex field carried by ar3 interpolate.
#
#   1. ar3 convert named.msh in.cgns               (physical names -> ZoneBC/Family names; the
#      unnamed physical surfaces of hsc-gmsh-26.msh are named first, see below)
#   2. a linear field f = x + 2y + 3z at its vertices (.sol), put into the
#      CGNS file as FlowSolution: ar3 interpolate in.cgns f.sol in.cgns -o in-f.cgns
#   3. ar3 adapt in-f.cgns --geometry hemisph-cyl.stp --hausd D -o out.cgns
#      (the surface metric of the CAD faces, tolerance D = 0.05; ~45 s)
#   4. ar3 interpolate in-f.cgns in-f.cgns out.cgns -o out-f.cgns
#   5. h5py reads both files: ZoneBC names, vertex counts, the field, and its
#      error against x + 2y + 3z at the new vertices (linear: exact inside).
#
#   benchmark/cgns_hemisphere_cylinder.sh [--out DIR] [--hausd D]
# Leaves DIR/cgns_hemisphere_cylinder.json and DIR/*.log. Needs ar3 built with
# CGNS and OpenCASCADE, and /usr/bin/python3 with h5py and numpy. AR3=path/to/ar3.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source benchmark/common.sh

out=benchmark/results/cgns
hausd=0.05
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --hausd) hausd=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR] [--hausd D]" >&2; exit 2 ;;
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
"$ar3" convert named.msh in.cgns | tee "$out/convert.log"
"$ar3" convert in.cgns in.mesh >/dev/null
# f = x + 2y + 3z at the vertices of in.mesh, as a Medit .sol
/usr/bin/python3 - <<'PY'
lines = open("in.mesh").read().split("\n")
i = next(k for k, l in enumerate(lines) if l.strip() == "Vertices")
n = int(lines[i + 1])
f = []
for l in lines[i + 2:i + 2 + n]:
    x, y, z = map(float, l.split()[:3])
    f.append(x + 2 * y + 3 * z)
open("f.sol", "w").write("MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n%d\n1 1\n%s\n\nEnd\n"
                         % (n, "\n".join("%.17g" % v for v in f)))
PY
"$ar3" interpolate in.cgns f.sol in.cgns -o in-f.cgns | tee "$out/interpolate-in.log"
start=$(date +%s.%N)
"$ar3" adapt in-f.cgns --geometry "$data/hemisph-cyl.stp" --hausd "$hausd" -o out.cgns --json adapt.json | tee "$out/adapt.log"
end=$(date +%s.%N)
"$ar3" interpolate in-f.cgns in-f.cgns out.cgns -o out-f.cgns | tee "$out/interpolate-out.log"

/usr/bin/python3 - "$out/cgns_hemisphere_cylinder.json" "$hausd" "$(echo "$end - $start" | bc)" <<'PY'
import h5py, json, sys, numpy as np
def summary(path):
    f = h5py.File(path, "r")
    zone = f["Base"]["Zone1"]
    size = zone[" data"][()].ravel()
    c = zone["GridCoordinates"]
    x, y, z = (c[n][" data"][()] for n in ("CoordinateX", "CoordinateY", "CoordinateZ"))
    bcs = sorted(k for k in zone["ZoneBC"].keys() if not k.startswith(" ")) if "ZoneBC" in zone else []
    families = [str(zone["ZoneBC"][k]["FamilyName"][" data"][()].tobytes(), "ascii") for k in bcs
                if "FamilyName" in zone["ZoneBC"][k]]
    sol = zone["FlowSolution"]
    fields = sorted(k for k in sol.keys() if not k.startswith(" "))
    v = sol[fields[0]][" data"][()]
    err = np.abs(v - (x + 2 * y + 3 * z))
    return {"file": path, "vertices": int(size[0]), "cells": int(size[1]), "zone_bc": bcs, "families": families,
            "fields": fields, "field_min": float(v.min()), "field_max": float(v.max()),
            "field_max_error": float(err.max()), "field_vertices_error_over_1e-9": int((err > 1e-9).sum())}
adapt = json.load(open("adapt.json"))
r = {"case": "hemisphere-cylinder hsc-gmsh-26.msh", "hausd": float(sys.argv[2]), "adapt_seconds": round(float(sys.argv[3]), 2),
     "input": summary("in-f.cgns"), "output": summary("out-f.cgns")}
for k in ("min_quality", "quality_min", "unit_edges", "tets", "vertices"):
    if k in adapt: r["adapt_" + k] = adapt[k]
r["same_names"] = r["input"]["zone_bc"] == r["output"]["zone_bc"]
json.dump(r, open(sys.argv[1], "w"), indent=2)
print(json.dumps(r, indent=2))
PY
