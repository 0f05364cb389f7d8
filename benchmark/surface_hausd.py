#!/usr/bin/env python3
"""Summary of benchmark/surface_hausd.sh: the table of the Hausdorff runs.

    python3 benchmark/surface_hausd.py DIR [--patch ID]

Reads DIR/<mesh>-<eps>.json (one run: "mesh", "eps", "wall_seconds",
"peak_rss_mb", "adapt" = the `ar3 adapt --json` report, "distance" = the
`ar3 distance --json` report, i.e. surface_distance_json() of
geometry/surface_distance.h), writes DIR/summary.json and DIR/table.md and
prints the table. Per run, for the curved patch ID (default 7): its vertex
count, the largest distance of its triangles' centroids to the true surface
and that over eps (the tolerance asks at most 1), the largest distances of its
edge midpoints and vertices, the tets of the adapted mesh, wall time and peak
memory of the adapt run.
"""
import glob
import json
import os
import sys


def load(directory, patch):
    rows = []
    for path in sorted(glob.glob(os.path.join(directory, "*.json"))):
        if os.path.basename(path) == "summary.json":
            continue
        r = json.load(open(path))
        if "distance" not in r or "eps" not in r:
            continue
        d = r["distance"]
        curved = next((p for p in d["patches"] if p["patch"] == patch), None)
        tets = d.get("mesh", {}).get("tetrahedra")
        if tets is None:
            tets = r.get("adapt", {}).get("statistics", {}).get("tetrahedra")
        row = {
            "run": r.get("run", os.path.splitext(os.path.basename(path))[0]),
            "mesh": r["mesh"],
            "eps": float(r["eps"]),
            "patch": patch,
            "tets": tets,
            "wall_seconds": r["wall_seconds"],
            "peak_rss_mb": r["peak_rss_mb"],
            "patch_found": curved is not None,
        }
        if curved is not None:
            row.update({
                "patch_vertices": curved["vertices"]["count"],
                "patch_triangles": curved["triangles"],
                "vertex_max": curved["vertices"]["max"],
                "centroid_max": curved["centroids"]["max"],
                "centroid_mean": curved["centroids"]["mean"],
                "midpoint_max": curved["midpoints"]["max"],
                "centroid_max_over_eps": curved["centroids"]["max"] / float(r["eps"]),
            })
        row["all_patches_centroid_max"] = d["total"]["centroids"]["max"]
        rows.append(row)
    rows.sort(key=lambda x: (x["mesh"], -x["eps"]))
    return rows


def table(rows, patch):
    lines = [f"| mesh | eps | vertices (patch {patch}) | tets | max centroid dist | max / eps "
             f"| max midpoint dist | max vertex dist | wall s | peak MB |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        tets = "?" if r["tets"] is None else str(r["tets"])
        if r["patch_found"]:
            lines.append(f'| {r["mesh"]} | {r["eps"]:.0e} | {r["patch_vertices"]} | {tets} '
                         f'| {r["centroid_max"]:.3e} | {r["centroid_max_over_eps"]:.2f} '
                         f'| {r["midpoint_max"]:.3e} | {r["vertex_max"]:.1e} '
                         f'| {r["wall_seconds"]:.1f} | {r["peak_rss_mb"]:.0f} |')
        else:
            lines.append(f'| {r["mesh"]} | {r["eps"]:.0e} | no patch {patch} | {tets} | | | | '
                         f'| {r["wall_seconds"]:.1f} | {r["peak_rss_mb"]:.0f} |')
    return "\n".join(lines) + "\n"


def main():
    args = sys.argv[1:]
    patch = 7
    if "--patch" in args:
        i = args.index("--patch")
        patch = int(args[i + 1])
        del args[i:i + 2]
    directory = args[0] if args else "benchmark/results/surface-hausd"
    rows = load(directory, patch)
    if not rows:
        sys.exit(f"surface_hausd.py: no run JSON in {directory}")
    json.dump({"patch": patch, "runs": rows}, open(os.path.join(directory, "summary.json"), "w"), indent=1)
    text = table(rows, patch)
    open(os.path.join(directory, "table.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
