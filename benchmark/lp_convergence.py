#!/usr/bin/env python3
"""Summary of benchmark/lp_convergence.sh: table, fitted slopes, log-log SVG.

    python3 benchmark/lp_convergence.py DIR

Reads DIR/lp-<N>.json and DIR/uniform-<N>.json, writes DIR/summary.json,
DIR/table.md and DIR/convergence.svg. The slope is the least-squares fit of
log(L2 error of the last cycle) against log(vertex count of the last mesh).
"""
import glob
import json
import math
import os
import sys


def fit_slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    sxy = sum((a - mx) * (b - my) for a, b in zip(lx, ly))
    slope = sxy / sxx
    return slope, my - slope * mx


def load(directory, kind):
    rows = []
    for path in glob.glob(os.path.join(directory, f"{kind}-*.json")):
        r = json.load(open(path))
        last = r["loop"]["cycles"][-1]
        st = last["statistics"]
        rows.append({
            "N": last["target_complexity"],
            "vertices": last["vertices"],
            "tets": last["tets"],
            "l2_error": last["l2_error"],
            "adapted_complexity": last["adapted_complexity"],
            "metric_complexity": last["metric_complexity"],
            "unit_share": st["edge_length"]["unit_share"],
            "quality_min": st["quality"]["min"],
            "quality_mean": st["quality"]["mean"],
            "inverted": st["inverted_tetrahedra"],
            "wall_seconds": r["wall_seconds"],
            "peak_rss_mb": r["peak_rss_mb"],
            "errors_per_cycle": [c["l2_error"] for c in r["loop"]["cycles"]],
        })
    rows.sort(key=lambda x: x["N"])
    return rows


def svg_plot(series, path):
    """series: list of (label, colour, [(x, y)], slope) on log-log axes."""
    width, height, left, right, top, bottom = 780, 480, 80, 270, 40, 60
    xs = [x for _, _, pts, _ in series for x, _ in pts]
    ys = [y for _, _, pts, _ in series for _, y in pts]
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    pw, ph = width - left - right, height - top - bottom

    def sx(x):
        return left + (math.log10(x) - x0) / (x1 - x0) * pw

    def sy(y):
        return top + ph - (math.log10(y) - y0) / (y1 - y0) * ph

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{left + pw / 2}" y="22" text-anchor="middle" font-size="15" font-weight="bold">'
           'L2 interpolation error of tanh(40 (x+y+z-1.5)) + 0.1|x|², p = 2</text>',
           f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="#f8f8f8" stroke="#999"/>']
    for e in range(x0, x1 + 1):
        for m in range(1, 10):
            v = m * 10 ** e
            if v < 10 ** x0 or v > 10 ** x1:
                continue
            X = sx(v)
            out.append(f'<line x1="{X:.1f}" y1="{top}" x2="{X:.1f}" y2="{top + ph}" '
                       f'stroke="{"#cccccc" if m == 1 else "#eeeeee"}"/>')
        out.append(f'<text x="{sx(10 ** e):.1f}" y="{top + ph + 18}" text-anchor="middle" font-size="12">1e{e}</text>')
    for e in range(y0, y1 + 1):
        for m in range(1, 10):
            v = m * 10 ** e
            if v < 10 ** y0 or v > 10 ** y1:
                continue
            Y = sy(v)
            out.append(f'<line x1="{left}" y1="{Y:.1f}" x2="{left + pw}" y2="{Y:.1f}" '
                       f'stroke="{"#cccccc" if m == 1 else "#eeeeee"}"/>')
        out.append(f'<text x="{left - 8}" y="{sy(10 ** e) + 4:.1f}" text-anchor="end" font-size="12">1e{e}</text>')
    out.append(f'<text x="{left + pw / 2}" y="{height - 18}" text-anchor="middle" font-size="13">vertices</text>')
    out.append(f'<text x="20" y="{top + ph / 2}" text-anchor="middle" font-size="13" '
               f'transform="rotate(-90 20 {top + ph / 2})">L2 error</text>')
    ly = top + 20
    for label, colour, pts, slope in series:
        if slope == "points":  # reference points, crosses without a line
            for x, y in pts:
                X, Y = sx(x), sy(y)
                out.append(f'<path d="M{X - 5:.1f},{Y - 5:.1f}L{X + 5:.1f},{Y + 5:.1f}M{X - 5:.1f},{Y + 5:.1f}'
                           f'L{X + 5:.1f},{Y - 5:.1f}" stroke="{colour}" stroke-width="2"/>')
            X = left + pw + 27
            out.append(f'<path d="M{X - 5},{ly - 9}L{X + 5},{ly + 1}M{X - 5},{ly + 1}L{X + 5},{ly - 9}" '
                       f'stroke="{colour}" stroke-width="2"/>')
            out.append(f'<text x="{left + pw + 46}" y="{ly}" font-size="12">{label}</text>')
            ly += 20
            continue
        d = " ".join(f'{"M" if i == 0 else "L"}{sx(x):.1f},{sy(y):.1f}' for i, (x, y) in enumerate(pts))
        dash = ' stroke-dasharray="6,4"' if slope is None else ""
        out.append(f'<path d="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>')
        for x, y in pts:
            if slope is not None:
                out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3.5" fill="{colour}"/>')
        out.append(f'<line x1="{left + pw + 15}" y1="{ly - 4}" x2="{left + pw + 40}" y2="{ly - 4}" '
                   f'stroke="{colour}" stroke-width="2"{dash}/>')
        text = label if slope is None else f"{label} (slope {slope:.3f})"
        out.append(f'<text x="{left + pw + 46}" y="{ly}" font-size="12">{text}</text>')
        ly += 20
    out.append("</svg>")
    open(path, "w").write("\n".join(out) + "\n")


def main():
    directory = sys.argv[1] if len(sys.argv) > 1 else "benchmark/results/lp-convergence"
    lp, uniform = load(directory, "lp"), load(directory, "uniform")
    summary = {"lp": lp, "uniform": uniform}
    series = []
    for name, rows, colour in (("Lp, p = 2", lp, "#c0392b"), ("uniform", uniform, "#2471a3")):
        if len(rows) >= 2:
            slope, _ = fit_slope([r["vertices"] for r in rows], [r["l2_error"] for r in rows])
            summary["slope_" + ("lp" if rows is lp else "uniform")] = slope
            series.append((name, colour, [(r["vertices"], r["l2_error"]) for r in rows], slope))
    if lp:
        # The theoretical rate through the first Lp point.
        v0, e0 = lp[0]["vertices"], lp[0]["l2_error"]
        v1 = max(r["vertices"] for r in lp + uniform)
        series.append(("N^(-2/3) (theory)", "#7f8c8d", [(v0, e0), (v1, e0 * (v1 / v0) ** (-2 / 3))], None))
    # mmg3d fed the exact Hessian's L2 metric, on this field (the figures).
    series.append(("mmg3d, exact Hessian (quoted)", "#000000", [(4500, 7.1e-4), (13200, 2.8e-4)], "points"))
    json.dump(summary, open(os.path.join(directory, "summary.json"), "w"), indent=1)

    lines = ["| N | kind | vertices | tets | C(adapted)/N | L2 error | unit % | min q | mean q | wall s | peak MB |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(lp + uniform, key=lambda x: (x["N"], x in uniform)):
        kind = "uniform" if r in uniform else "Lp"
        lines.append(f'| {r["N"]:.0f} | {kind} | {r["vertices"]} | {r["tets"]} | {r["adapted_complexity"] / r["N"]:.3f} '
                     f'| {r["l2_error"]:.3e} | {100 * r["unit_share"]:.2f} | {r["quality_min"]:.3f} '
                     f'| {r["quality_mean"]:.3f} | {r["wall_seconds"]:.1f} | {r["peak_rss_mb"]:.0f} |')
    for key in ("slope_lp", "slope_uniform"):
        if key in summary:
            lines.append(f"\n{key.replace('_', ' ')}: {summary[key]:.3f} (least squares, log L2 error vs log vertices)")
    table = "\n".join(lines) + "\n"
    open(os.path.join(directory, "table.md"), "w").write(table)
    print(table)
    if series:
        svg_plot(series, os.path.join(directory, "convergence.svg"))


if __name__ == "__main__":
    main()
