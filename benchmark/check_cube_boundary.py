#!/usr/bin/env python3
"""Checks that an adapted unit-cube mesh (ASCII Medit) kept its boundary:
the 6 patch ids, every boundary triangle on its cube face exactly (the
coordinate of the face is exactly 0 or 1), the area of each face exactly 1
(to 1e-12), and ridges covering the 12 cube edges (total length 12, every
ridge edge on a cube edge exactly).

    benchmark/check_cube_boundary.py MESH
"""
import sys
from collections import defaultdict


def read_medit(path):
    tokens = open(path).read().split()
    sections, i = {}, 0
    sizes = {"Vertices": 4, "Triangles": 4, "Edges": 3, "Tetrahedra": 5, "Ridges": 1, "Corners": 1}
    while i < len(tokens):
        key = tokens[i]
        if key in sizes:
            n = int(tokens[i + 1])
            width = sizes[key]
            sections[key] = [tokens[i + 2 + k * width: i + 2 + (k + 1) * width] for k in range(n)]
            i += 2 + n * width
        elif key in ("MeshVersionFormatted", "Dimension"):
            i += 2
        else:
            i += 1
    return sections


def main(path):
    s = read_medit(path)
    pts = [tuple(float(x) for x in v[:3]) for v in s["Vertices"]]
    tris = [(int(t[0]) - 1, int(t[1]) - 1, int(t[2]) - 1, int(t[3])) for t in s["Triangles"]]
    area = defaultdict(float)
    problems = 0
    for a, b, c, ref in tris:
        p, q, r = pts[a], pts[b], pts[c]
        # The axis and value of the face: a coordinate shared exactly by the three points, at 0 or 1.
        axes = [k for k in range(3) if p[k] == q[k] == r[k] and p[k] in (0.0, 1.0)]
        if len(axes) != 1:
            problems += 1
            continue
        u = [q[k] - p[k] for k in range(3)]
        w = [r[k] - p[k] for k in range(3)]
        n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        area[ref] += 0.5 * sum(x * x for x in n) ** 0.5
    ridge_length, ridge_problems = 0.0, 0
    edges = s.get("Edges", [])
    for r in s.get("Ridges", []):
        e = edges[int(r[0]) - 1]
        p, q = pts[int(e[0]) - 1], pts[int(e[1]) - 1]
        on = sum(1 for k in range(3) if p[k] == q[k] and p[k] in (0.0, 1.0))
        if on != 2:
            ridge_problems += 1
        ridge_length += sum((p[k] - q[k]) ** 2 for k in range(3)) ** 0.5
    print(f"{path}: {len(tris)} boundary triangles, patches {sorted(area)}")
    for ref in sorted(area):
        print(f"  patch {ref}: area {area[ref]:.15f}")
    print(f"  triangles off their cube face: {problems}")
    print(f"  ridges: {len(s.get('Ridges', []))} edges, total length {ridge_length:.15f}, off a cube edge: {ridge_problems}")
    ok = (problems == 0 and ridge_problems == 0 and len(area) == 6
          and all(abs(a - 1.0) < 1e-12 for a in area.values()) and abs(ridge_length - 12.0) < 1e-12)
    print("  boundary kept" if ok else "  BOUNDARY NOT KEPT")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
