#!/usr/bin/env python3
# Edge lengths of the torus patch (7) of an adapted data/torus-in-box.mesh along
# its two principal directions (around the axis, around the tube), in three
# bands: outer equator, top/bottom, inner equator. Usage:
#   python3 benchmark/torus_anisotropy.py OUT.mesh   (ASCII .mesh)
import sys, math
path = sys.argv[1]
tok = open(path).read().split()
i = 0; pts = []; tris = []
while i < len(tok):
    t = tok[i]
    if t == 'Vertices':
        n = int(tok[i+1]); i += 2
        for k in range(n):
            pts.append(tuple(float(x) for x in tok[i:i+3])); i += 4
    elif t == 'Triangles':
        n = int(tok[i+1]); i += 2
        for k in range(n):
            a, b, c, r = (int(x) for x in tok[i:i+4]); i += 4
            if r == 7: tris.append((a-1, b-1, c-1))
    else:
        i += 1
edges = set()
for a, b, c in tris:
    for u, v in ((a, b), (b, c), (c, a)):
        edges.add((min(u, v), max(u, v)))
R = 1.0
bins = {'outer equator (cos>0.9)': lambda ct, st: ct > 0.9, 'top/bottom (|sin|>0.9)': lambda ct, st: abs(st) > 0.9, 'inner equator (cos<-0.9)': lambda ct, st: ct < -0.9}
res = {k: [[], []] for k in bins}
for u, v in edges:
    p = [(pts[u][k] + pts[v][k]) / 2 for k in range(3)]
    e = [pts[v][k] - pts[u][k] for k in range(3)]
    L = math.sqrt(sum(x*x for x in e))
    rho = math.hypot(p[0], p[1]); phi_dir = (-p[1]/rho, p[0]/rho, 0.0)
    ct = (rho - R) / math.hypot(rho - R, p[2]); st = p[2] / math.hypot(rho - R, p[2])
    along_phi = abs(sum(e[k]*phi_dir[k] for k in range(3))) / L
    for k, f in bins.items():
        if f(ct, st):
            if along_phi > 0.9: res[k][0].append(L)
            elif along_phi < 0.45: res[k][1].append(L)
for k, (a, b) in res.items():
    ma = sum(a)/len(a) if a else float('nan'); mb = sum(b)/len(b) if b else float('nan')
    print(f"{k}: edges along the axis circle {len(a)} mean {ma:.4f}; along the tube circle {len(b)} mean {mb:.4f}; ratio {ma/mb:.2f}")
