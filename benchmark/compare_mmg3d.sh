#!/usr/bin/env bash
# ar3 beside mmg3d (and, optionally, another ar3 build) on the same inputs, in one run.
#
#   MMG3D=/path/to/mmg3d [AR3=build/tools/ar3] [AR3_BASE=/path/to/other/ar3] \
#     benchmark/compare_mmg3d.sh [--repeat N] [--out DIR] [--skip-scale-4] [--skip-cad] [--cad-only]
#
# Runs (each timed by /usr/bin/time -v, N repetitions, medians):
#  - cube/linear: six cycles from data/cube-linear-00.mesh, one process per
#    cycle; each cycle's input metric is the UGAWG linear metric at the
#    vertices of its input, written to a .sol (benchmark/ugawg_sol.py), read by
#    `ar3 adapt --metric` and by `mmg3d -sol ... -hgrad -1` (neither grades);
#    each code goes on from its own previous cycle;
#  - the x4 step: the cycle-6 cube of ar3's chain, the linear metric times 4
#    (complexity x8) as a .sol, one adaptation by each code;
#  - CAD rows (--skip-cad: not run): hemisphere-cylinder (HSC=folder with
#    hsc-gmsh-26.msh and hemisph-cyl.stp, default ../shared/data/ugawg/hemisphere-cylinder;
#    skipped when missing) `ar3 adapt --geometry hemisph-cyl.stp --hausd 0.05`
#    against `mmg3d -hausd 0.05`, and the torus in a box `ar3 adapt
#    data/torus-in-box.mesh --geometry data/torus-in-box.geometry --hausd 1e-3`
#    against `mmg3d -hausd 1e-3 -A`; both codes grade at their default 1.3;
#    the quality by `ar3 stats` (Euclidean), the distance of each result to the
#    true surfaces by `ar3 distance` (per patch, centroids; null when ar3
#    cannot match the result to the model), the curved patch's vertex count.
# The quality of every result is `ar3 stats --ugawg linear` (UGAWG measures,
# the analytic metric), for both codes alike; every ar3 result is checked by
# `ar3 check`. One JSON per run in DIR, DIR/summary.json with the medians and
# the ratios ar3 / mmg3d (and ar3 / AR3_BASE) measured in this run.
# Without MMG3D the mmg3d runs are skipped, and the script says so.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

repeat=3
out=benchmark/results/compare-mmg3d
skip4=0
skipcad=0
cadonly=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --skip-cad) skipcad=1; shift ;;
    --cad-only) cadonly=1; shift ;;
    --repeat) repeat=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --skip-scale-4) skip4=1; shift ;;
    *) echo "usage: $0 [--repeat N] [--out DIR] [--skip-scale-4] [--skip-cad] [--cad-only]" >&2; exit 2 ;;
  esac
done

source benchmark/common.sh
ar3_binary
mkdir -p "$out"
make_work_dir
codes=(ar3)
declare -A binary=([ar3]=$ar3)
if [[ -n ${AR3_BASE:-} ]]; then codes+=(base); binary[base]=$AR3_BASE; fi
if [[ -n ${MMG3D:-} ]]; then
  codes+=(mmg3d); binary[mmg3d]=$MMG3D
else
  echo "MMG3D is not set: the mmg3d runs and the ratios to mmg3d are skipped"
fi

# adapt CODE IN.mesh IN.sol OUT.mesh TIMEFILE
adapt() {
  local code=$1 in=$2 sol=$3 o=$4 t=$5
  case $code in
    mmg3d) /usr/bin/time -v -o "$t" "${binary[mmg3d]}" -in "$in" -sol "$sol" -out "$o" -hgrad -1 -v 0 >/dev/null ;;
    *) /usr/bin/time -v -o "$t" "${binary[$code]}" adapt "$in" --metric "$sol" -o "$o" --quiet --overwrite >/dev/null ;;
  esac
}

# run NAME CODE IN.mesh SCALE OUT.mesh: N repetitions, one JSON.
run() {
  local name=$1 code=$2 in=$3 scale=$4 o=$5 k
  python3 benchmark/ugawg_sol.py "$in" "$work/$name-$code.in.sol" "$scale"
  for ((k = 1; k <= repeat; ++k)); do adapt "$code" "$in" "$work/$name-$code.in.sol" "$o" "$work/$name-$code.time.$k"; done
  "$ar3" stats "$o" --ugawg linear --metric-scale "$scale" --json "$work/$name-$code.stats.json" >/dev/null
  local valid=true
  "$ar3" check "$o" >/dev/null 2>&1 || valid=false
  python3 - "$name" "$code" "$work" "$repeat" "$in" "$scale" "$valid" "$out/$name-$code.json" <<'PY'
import json, re, statistics, sys
name, code, work, repeat, input_mesh, scale, valid, dest = sys.argv[1:]
walls, rss = [], []
for k in range(1, int(repeat) + 1):
    text = open(f"{work}/{name}-{code}.time.{k}").read()
    h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
    walls.append(float(h) * 3600 + float(m) * 60 + float(s))
    rss.append(int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)))
st = json.load(open(f"{work}/{name}-{code}.stats.json"))
tets = st.get("tets") or st.get("tetrahedra")
wall = statistics.median(walls)
json.dump({"run": name, "code": code, "input": input_mesh, "metric": "ugawg linear (.sol)", "metric_scale": float(scale),
           "repeats": int(repeat), "wall_seconds_median": wall, "wall_seconds": walls, "peak_rss_mb": max(rss) / 1024.0,
           "tets": tets, "tets_per_second": tets / wall if wall > 0 else None, "valid_by_ar3_check": valid == "true",
           "unit_share": st["edge_length"]["unit_share"], "quality_min": st["quality"]["min"],
           "quality_mean": st["quality"]["mean"], "statistics": st}, open(dest, "w"), indent=1)
r = json.load(open(dest))
print(f'{name:>8} {code:>6}: {r["tets"]:>8} tets {wall:8.2f} s {r["peak_rss_mb"]:7.1f} MB '
      f'unit {100 * r["unit_share"]:6.2f} % qmin {r["quality_min"]:.3f} qmean {r["quality_mean"]:.3f} valid {valid}')
PY
}

if [[ $cadonly == 0 ]]; then
for code in "${codes[@]}"; do cp data/cube-linear-00.mesh "$work/$code-cycle-0.mesh"; done
for c in 1 2 3 4 5 6; do
  for code in "${codes[@]}"; do run "cycle-$c" "$code" "$work/$code-cycle-$((c - 1)).mesh" 1 "$work/$code-cycle-$c.mesh"; done
done
# A seventh cycle of ar3 on its own adapted mesh: re-adapting must be nearly free.
for code in "${codes[@]}"; do
  [[ $code == mmg3d ]] || run "cycle-7" "$code" "$work/$code-cycle-6.mesh" 1 "$work/$code-cycle-7.mesh"
done
if [[ $skip4 == 0 ]]; then
  for code in "${codes[@]}"; do run "scale-4" "$code" "$work/ar3-cycle-6.mesh" 4 "$work/$code-scale-4.mesh"; done
fi
fi  # cadonly

# cad_run NAME CODE IN.mesh MODEL HAUSD PATCH: N repetitions of the hausd
# adaptation, one JSON (quality, distance to the model, curved patch's vertices).
cad_run() {
  local name=$1 code=$2 in=$3 model=$4 hausd=$5 patch=$6 o=$work/$1-$2.mesh k
  for ((k = 1; k <= repeat; ++k)); do
    case $code in
      mmg3d) local extra=(); [[ $name == torus ]] && extra=(-A)
             /usr/bin/time -v -o "$work/$name-$code.time.$k" "${binary[mmg3d]}" -in "$in" -out "$o" -hausd "$hausd" \
               "${extra[@]}" -v 0 >/dev/null ;;
      *) /usr/bin/time -v -o "$work/$name-$code.time.$k" "${binary[$code]}" adapt "$in" --geometry "$model" \
           --hausd "$hausd" -o "$o" --quiet --overwrite >/dev/null ;;
    esac
  done
  "$ar3" stats "$o" --json "$work/$name-$code.stats.json" >/dev/null
  rm -f "$work/$name-$code.distance.json"
  "$ar3" distance "$o" --geometry "$model" --json "$work/$name-$code.distance.json" >/dev/null 2>&1 || true
  local valid=true
  "$ar3" check "$o" >/dev/null 2>&1 || valid=false
  python3 - "$name" "$code" "$work" "$repeat" "$in" "$model" "$hausd" "$patch" "$valid" "$out/$name-$code.json" <<'PY'
import json, os, re, statistics, sys
name, code, work, repeat, input_mesh, model, hausd, patch, valid, dest = sys.argv[1:]
walls, users, rss = [], [], []
for k in range(1, int(repeat) + 1):
    text = open(f"{work}/{name}-{code}.time.{k}").read()
    h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
    walls.append(float(h) * 3600 + float(m) * 60 + float(s))
    users.append(float(re.search(r"User time \(seconds\): ([\d.]+)", text).group(1)))
    rss.append(int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)))
st = json.load(open(f"{work}/{name}-{code}.stats.json"))
dist = None
df = f"{work}/{name}-{code}.distance.json"
if os.path.exists(df):
    dist = json.load(open(df))
curved = None
if dist:
    for p in dist.get("patches", []):
        if str(p.get("patch")) == patch: curved = p
wall = statistics.median(walls)
r = {"run": name, "code": code, "input": input_mesh, "model": model, "hausd": float(hausd), "repeats": int(repeat),
     "wall_seconds_median": wall, "wall_seconds": walls, "user_seconds_median": statistics.median(users),
     "peak_rss_mb": max(rss) / 1024.0, "tets": st.get("tets") or st.get("tetrahedra"),
     "valid_by_ar3_check": valid == "true", "unit_share": st["edge_length"]["unit_share"],
     "quality_min": st["quality"]["min"], "quality_mean": st["quality"]["mean"],
     "curved_patch": int(patch), "curved_patch_distance": curved, "distance": dist}
json.dump(r, open(dest, "w"), indent=1)
cv = curved["vertices"]["count"] if curved else None
cent = (f'max {curved["centroids"]["max"]:.3g} mean {curved["centroids"]["mean"]:.3g}') if curved else "(not matched)"
r["curved_patch_vertices"] = cv
json.dump(r, open(dest, "w"), indent=1)
print(f'{name:>8} {code:>6}: {r["tets"]:>8} tets {wall:8.2f} s (user {r["user_seconds_median"]:.2f}) '
      f'qmin {r["quality_min"]:.3f} patch {patch}: {cv} vertices, centroids {cent}')
PY
}
if [[ $skipcad == 0 ]]; then
  hsc=${HSC:-../shared/data/ugawg/hemisphere-cylinder}
  if [[ -f $hsc/hsc-gmsh-26.msh ]]; then
    "$ar3" convert "$hsc/hsc-gmsh-26.msh" "$work/hsc.mesh" >/dev/null
    for code in "${codes[@]}"; do cad_run hsc "$code" "$work/hsc.mesh" "$hsc/hemisph-cyl.stp" 0.05 4; done
  else
    echo "compare_mmg3d: $hsc/hsc-gmsh-26.msh is missing: the hemisphere-cylinder row is skipped" >&2
  fi
  for code in "${codes[@]}"; do cad_run torus "$code" data/torus-in-box.mesh data/torus-in-box.geometry 1e-3 7; done
fi

python3 - "$out" "${codes[@]}" <<'PY'
import glob, json, os, sys
out, codes = sys.argv[1], sys.argv[2:]
runs = {}
for f in glob.glob(os.path.join(out, "*.json")):
    if f.endswith("summary.json"): continue
    r = json.load(open(f)); runs[(r["run"], r["code"])] = r
summary = {"codes": codes, "rows": []}
def row(label, names):
    d = {"case": label}
    for c in codes:
        rs = [runs.get((n, c)) for n in names]
        if any(r is None for r in rs): continue
        last = rs[-1]
        d[c] = {"wall_seconds": sum(r["wall_seconds_median"] for r in rs), "peak_rss_mb": max(r["peak_rss_mb"] for r in rs),
                "tets": last["tets"], "unit_share": last["unit_share"], "quality_min": last["quality_min"],
                "quality_mean": last["quality_mean"], "valid": all(r["valid_by_ar3_check"] for r in rs)}
    for c in codes[1:]:
        if c in d and "ar3" in d: d[f"ratio_ar3_to_{c}"] = d["ar3"]["wall_seconds"] / d[c]["wall_seconds"]
    if any(c in d for c in codes): summary["rows"].append(d)  # rows not run (--cad-only, --skip-cad) left out
row("cube/linear, 6 cycles", [f"cycle-{c}" for c in range(1, 7)])
row("cycle 1", ["cycle-1"])
row("cycle 7 (re-adapting the cycle-6 mesh)", ["cycle-7"])
row("x4 step (cycle-6 cube, metric x4)", ["scale-4"])
row("hemisphere-cylinder, STEP, --hausd 0.05", ["hsc"])
row("torus in a box, --hausd 1e-3 (mmg3d -A)", ["torus"])
if ("cycle-7", "ar3") in runs and ("cycle-1", "ar3") in runs:
    summary["ar3_cycle_7_over_cycle_1"] = runs[("cycle-7", "ar3")]["wall_seconds_median"] / runs[("cycle-1", "ar3")]["wall_seconds_median"]
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print("| case | " + " | ".join(f"{c} s | {c} unit % | {c} min Q / mean Q" for c in codes) + " | ratios |")
for d in summary["rows"]:
    cells = []
    for c in codes:
        x = d.get(c)
        cells.append(" | | " if x is None else f'{x["wall_seconds"]:.2f} | {100 * x["unit_share"]:.2f} | {x["quality_min"]:.3f} / {x["quality_mean"]:.3f}')
    ratios = ", ".join(f"ar3/{c} {d[f'ratio_ar3_to_{c}']:.2f}" for c in codes[1:] if f"ratio_ar3_to_{c}" in d)
    print(f'| {d["case"]} | ' + " | ".join(cells) + f" | {ratios} |")
if "ar3_cycle_7_over_cycle_1" in summary: print(f'ar3 cycle 7 / cycle 1: {summary["ar3_cycle_7_over_cycle_1"]:.3f}')
PY
