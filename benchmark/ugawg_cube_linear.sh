#!/usr/bin/env bash
# The UGAWG cube/linear protocol and the scaling run, measured.
#
#   benchmark/ugawg_cube_linear.sh [--repeat N] [--out DIR]
#
# 1. Six cycles from data/cube-linear-00.mesh: the linear metric is evaluated
#    at the vertices of the current mesh, `ar3 adapt` adapts, the result is the
#    next cycle's input (the published protocol).
# 2. Scaling: from the cycle-6 mesh, the linear metric multiplied by 4 and by
#    16 (complexity ×8 and ×64), one adaptation each.
# Each run is timed by /usr/bin/time -v (wall time, peak RSS); `ar3 stats
# --json` gives the UGAWG statistics. One JSON per run in DIR, and DIR/summary.json
# with the median wall time of N repeats (the machines are shared and noisy).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

repeat=1
out=benchmark/results
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeat) repeat=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--repeat N] [--out DIR]" >&2; exit 2 ;;
  esac
done

source benchmark/common.sh
ar3_binary
mkdir -p "$out"
make_work_dir

# run NAME INPUT OUTPUT SCALE: adapt once, repeat times, keep the last result.
run() {
  local name=$1 input=$2 output=$3 scale=$4
  local k
  for ((k = 1; k <= repeat; ++k)); do
    /usr/bin/time -v -o "$work/$name.time.$k" \
      "$ar3" adapt "$input" --ugawg linear --metric-scale "$scale" -o "$output" --quiet --overwrite \
      --json "$work/$name.report.$k.json" >/dev/null
  done
  "$ar3" stats "$output" --ugawg linear --metric-scale "$scale" --json "$work/$name.stats.json" >/dev/null
  python3 - "$name" "$work" "$repeat" "$input" "$scale" "$out/$name.json" <<'PY'
import json, re, statistics, sys
name, work, repeat, input_mesh, scale, dest = sys.argv[1:]
walls, rss = [], []
for k in range(1, int(repeat) + 1):
    text = open(f"{work}/{name}.time.{k}").read()
    h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
    walls.append(float(h) * 3600 + float(m) * 60 + float(s))
    rss.append(int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)))
stats = json.load(open(f"{work}/{name}.stats.json"))
report = json.load(open(f"{work}/{name}.report.{repeat}.json"))
tets = stats.get("tets") or stats.get("tetrahedra")
wall = statistics.median(walls)
result = {"run": name, "input": input_mesh, "metric": "ugawg linear", "metric_scale": float(scale),
          "repeats": int(repeat), "wall_seconds_median": wall, "wall_seconds": walls,
          "peak_rss_mb": max(rss) / 1024.0, "tets": tets, "tets_per_second": tets / wall if wall > 0 else None,
          "statistics": stats, "adapt_report": report}
json.dump(result, open(dest, "w"), indent=1)
PY
  python3 - "$out/$name.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); s = r["statistics"]
print(f'{r["run"]:>10}: {r["tets"]:>8} tets  {r["wall_seconds_median"]:7.2f} s  {r["peak_rss_mb"]:7.1f} MB  '
      f'{r["tets_per_second"]:9.0f} tets/s  unit {100*s["edge_length"]["unit_share"]:6.2f} %  '
      f'qmin {s["quality"]["min"]:.3f}  qmean {s["quality"]["mean"]:.3f}  volume {s["volume"]:.15f}  inverted {s["inverted_tetrahedra"]}')
PY
}

cp data/cube-linear-00.mesh "$work/cycle-0.mesh"
for c in 1 2 3 4 5 6; do
  run "cycle-$c" "$work/cycle-$((c - 1)).mesh" "$work/cycle-$c.mesh" 1
done
cp "$work/cycle-6.mesh" "$out/cube-linear-06.mesh"
python3 benchmark/check_cube_boundary.py "$out/cube-linear-06.mesh" | tee "$out/cycle-6-boundary.txt"
run "scale-4" "$work/cycle-6.mesh" "$work/scale-4.mesh" 4
[[ ${SKIP_SCALE_16:-0} == 1 ]] || run "scale-16" "$work/cycle-6.mesh" "$work/scale-16.meshb" 16
python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(out, "*.json"))) if not f.endswith("summary.json")]
json.dump({"runs": [{k: r[k] for k in ("run", "tets", "wall_seconds_median", "peak_rss_mb", "tets_per_second")} for r in runs]},
          open(os.path.join(out, "summary.json"), "w"), indent=1)
PY
echo "results in $out/"
