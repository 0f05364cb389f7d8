"""ugawg_polar_edges.py MESH [polar-1|polar-2]: where the non-unit edges of a
cube-cylinder mesh are in a UGAWG polar metric (issue 17, the one-process-per-
cycle protocol without a model). Edges of an ASCII Medit mesh, their length in
the metric at the edge's midpoint (a one-point rule: ar3 stats integrates along
the edge, so the shares differ from its unit share), grouped as: boundary edges
on the cylinder (patch 5), other boundary edges, interior edges with an end on
the cylinder, interior edges within 0.05 of r = 0.5, and the others.
polar-1 (metric_fields/analytic_metric_field.h): hr = h0 + 2 (0.1 - h0) |r - 0.5|,
h0 = 0.001, ht = hz = 0.1 (only polar-1 is written here)."""
import math
import sys

tok = open(sys.argv[1]).read().split()
case = sys.argv[2] if len(sys.argv) > 2 else "polar-1"
if case != "polar-1":
    sys.exit("ugawg_polar_edges.py: only polar-1 is written")


def section(name):
    i = tok.index(name)
    return i + 2, int(tok[i + 1])


i, n = section("Vertices")
P = [(float(tok[i + 4 * k]), float(tok[i + 4 * k + 1]), float(tok[i + 4 * k + 2])) for k in range(n)]
i, nt = section("Tetrahedra")
T = [tuple(int(tok[i + 5 * k + j]) - 1 for j in range(4)) for k in range(nt)]
i, nf = section("Triangles")
F = [(tuple(int(tok[i + 4 * k + j]) - 1 for j in range(3)), int(tok[i + 4 * k + 3])) for k in range(nf)]
h0 = 0.001


def length(a, b):
    m = [(a[j] + b[j]) / 2 for j in range(3)]
    e = [b[j] - a[j] for j in range(3)]
    r = math.hypot(m[0], m[1])
    ur = (m[0] / r, m[1] / r)
    hr = h0 + 2 * (0.1 - h0) * abs(r - 0.5)
    er = e[0] * ur[0] + e[1] * ur[1]
    et = -e[0] * ur[1] + e[1] * ur[0]
    return math.sqrt((er / hr) ** 2 + (et / 0.1) ** 2 + (e[2] / 0.1) ** 2)


edges = set()
for t in T:
    for x in range(4):
        for y in range(x + 1, 4):
            edges.add((min(t[x], t[y]), max(t[x], t[y])))
boundary = {}
for f, ref in F:
    for x in range(3):
        a, b = f[x], f[(x + 1) % 3]
        boundary.setdefault((min(a, b), max(a, b)), set()).add(ref)
cylinder = set(v for f, r in F if r == 5 for v in f)
groups = {}
for a, b in edges:
    l = length(P[a], P[b])
    if (a, b) in boundary:
        g = "boundary edge, cylinder" if 5 in boundary[(a, b)] else "boundary edge, other"
    elif a in cylinder or b in cylinder:
        g = "interior edge touching the cylinder"
    else:
        r = math.hypot((P[a][0] + P[b][0]) / 2, (P[a][1] + P[b][1]) / 2)
        g = "interior, |r - 0.5| < 0.05" if abs(r - 0.5) < 0.05 else "interior, farther"
    s = groups.setdefault(g, [0, 0, 0])
    s[0] += 1
    s[1] += l < 1 / math.sqrt(2)
    s[2] += l > math.sqrt(2)
total = sum(s[0] for s in groups.values())
off = sum(s[1] + s[2] for s in groups.values())
for g, s in sorted(groups.items()):
    print("%-38s edges %6d  short %5.1f %%  long %5.1f %%  of all non-unit %5.1f %%"
          % (g, s[0], 100 * s[1] / s[0], 100 * s[2] / s[0], 100 * (s[1] + s[2]) / max(off, 1)))
print("all %d edges, unit (midpoint rule) %.2f %%" % (total, 100 - 100 * off / total))
