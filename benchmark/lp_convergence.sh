#!/usr/bin/env bash
# Convergence of the L2 interpolation error with the Lp metric (eq. 7), against
# quasi-uniform meshes of the same complexity.
#
#   benchmark/lp_convergence.sh [--sizes "1000 2000 ..."] [--cycles K] [--out DIR] [--field NAME]
#                               [--loop-options "..."]   (more options of ar3 loop, for every run)
#
# For every N (default 1k, 2k, ..., 64k): `ar3 loop data/cube-linear-00.mesh
# --field tanh-plane --lp 2 --complexity N --cycles 5`, and the same with
# --uniform (isotropic metric of complexity N: h = N^(-1/3) on the unit cube).
# Each run is timed by /usr/bin/time -v (wall time, peak RSS) and leaves
# DIR/<kind>-<N>.json (the loop's report of every cycle + time and memory).
# Then benchmark/lp_convergence.py writes DIR/summary.json, DIR/table.md
# (L2 error of the last cycle against the vertex count, fitted log-log slopes)
# and DIR/convergence.svg.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

sizes="1000 2000 4000 8000 16000 32000 64000"
cycles=5
field=tanh-plane
out=benchmark/results/lp-convergence
loop_options=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sizes) sizes=$2; shift 2 ;;
    --cycles) cycles=$2; shift 2 ;;
    --field) field=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --loop-options) loop_options=$2; shift 2 ;;
    *) echo "usage: $0 [--sizes \"N1 N2 ...\"] [--cycles K] [--field NAME] [--out DIR] [--loop-options \"...\"]" >&2; exit 2 ;;
  esac
done

source benchmark/common.sh
ar3_binary
mkdir -p "$out"
make_work_dir

for n in $sizes; do
  for kind in lp uniform; do
    extra=()
    [[ $kind == uniform ]] && extra=(--uniform)
    name=$kind-$n
    /usr/bin/time -v -o "$work/$name.time" \
      "$ar3" loop data/cube-linear-00.mesh --field "$field" --lp 2 --complexity "$n" --cycles "$cycles" \
      "${extra[@]}" $loop_options -o "$work/$name.mesh" --json "$work/$name.report.json" --quiet >/dev/null
    python3 - "$name" "$work" "$out/$name.json" <<'PY'
import json, re, sys
name, work, dest = sys.argv[1:]
text = open(f"{work}/{name}.time").read()
h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
wall = float(h) * 3600 + float(m) * 60 + float(s)
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024.0
report = json.load(open(f"{work}/{name}.report.json"))
last = report["cycles"][-1]
tets = sum(c["tets"] for c in report["cycles"])
result = {"run": name, "wall_seconds": wall, "peak_rss_mb": rss,
          "tets_per_second": tets / wall if wall > 0 else None, "loop": report}
json.dump(result, open(dest, "w"), indent=1)
print(f'{name:>14}: {last["vertices"]:>8} vertices {last["tets"]:>8} tets  L2 {last["l2_error"]:.3e}  '
      f'C {last["adapted_complexity"]:.0f}  unit {100*last["statistics"]["edge_length"]["unit_share"]:.2f} %  '
      f'qmin {last["statistics"]["quality"]["min"]:.3f}  {wall:.1f} s  {rss:.0f} MB', flush=True)
PY
  done
done
python3 benchmark/lp_convergence.py "$out"
