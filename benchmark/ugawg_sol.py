#!/usr/bin/env python3
"""ugawg_sol.py MESH SOL [SCALE]: the UGAWG cube/linear metric (times SCALE) at
the vertices of an ASCII Medit mesh, as a Medit .sol of symmetric tensors
(order xx, xy, yy, xz, yz, zz): M = diag(hx^-2, hy^-2, hz^-2), hx = hy = 0.1,
hz = h0 + 2 (0.1 - h0) |z - 0.5|, h0 = 0.001 (as metric_fields/analytic_metric_field.h)."""
import sys

mesh, sol = sys.argv[1], sys.argv[2]
scale = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
tokens = open(mesh).read().split()
i = tokens.index("Vertices")
n = int(tokens[i + 1])
h0 = 0.001
with open(sol, "w") as f:
    f.write(f"MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n{n}\n1 3\n")
    for k in range(n):
        z = float(tokens[i + 2 + 4 * k + 2])
        hz = h0 + 2.0 * (0.1 - h0) * abs(z - 0.5)
        f.write(f"{scale / 0.01!r} 0 {scale / 0.01!r} 0 0 {scale / (hz * hz)!r}\n")
    f.write("End\n")
