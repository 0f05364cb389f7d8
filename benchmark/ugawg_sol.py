#!/usr/bin/env python3
"""The UGAWG linear metric at the vertices of an ASCII Medit mesh, as a .sol
(what a solver would hand to `ar3 adapt --metric` in a one-process-per-cycle loop).

    python3 benchmark/ugawg_sol.py MESH.mesh OUT.sol
"""
import sys


def vertices(path):
    words = open(path).read().split()
    i = 0
    while i < len(words):
        if words[i] == "Vertices":
            n = int(words[i + 1])
            j = i + 2
            return [tuple(float(w) for w in words[j + 4 * k:j + 4 * k + 3]) for k in range(n)]
        i += 1
    raise SystemExit(f"{path}: no Vertices section (an ASCII .mesh was expected)")


def linear(p):
    h0 = 0.001
    hz = h0 + 2.0 * (0.1 - h0) * abs(p[2] - 0.5)
    return (1 / 0.01, 0.0, 1 / 0.01, 0.0, 0.0, 1 / (hz * hz))  # xx xy yy xz yz zz


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    pts = vertices(sys.argv[1])
    with open(sys.argv[2], "w") as f:
        f.write(f"MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n{len(pts)}\n1 3\n")
        for p in pts:
            f.write(" ".join(repr(x) for x in linear(p)) + "\n")
        f.write("End\n")


main()
