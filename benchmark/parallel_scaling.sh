#!/usr/bin/env bash
# The partitioned driver on 1 and 2 threads (and the serial engine, --parts 1),
# on the x4 step of compare_mmg3d.sh: the cycle-6 cube of ar3's chain
# (cube-linear-00.mesh, six cycles of the UGAWG linear metric), the linear
# metric x 4 as a .sol (benchmark/ugawg_sol.py), one adaptation.
#
#   [AR3=build/tools/ar3] benchmark/parallel_scaling.sh [--repeat N] [--out DIR] [--scale-16] [--threads "1 2"]
#
# Each run: /usr/bin/time -v (wall, peak memory), `ar3 stats --ugawg linear
# --metric-scale S` (UGAWG measures: unit share, min/mean quality, volume),
# `ar3 check` (the exact validity check), the rounds of the driver from
# `--json`. The runs of one repetition go back to back (1 thread, 2 threads,
# serial) and `uptime` is recorded before each: the machine may be shared.
# One JSON per run in DIR, DIR/summary.json with the medians and speed-ups.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

repeat=3
out=benchmark/results/parallel-scaling
scale16=0
threads_list="1 2"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeat) repeat=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --scale-16) scale16=1; shift ;;
    --threads) threads_list=$2; shift 2 ;;
    *) echo "usage: $0 [--repeat N] [--out DIR] [--scale-16] [--threads \"1 2\"]" >&2; exit 2 ;;
  esac
done

source benchmark/common.sh
ar3_binary
mkdir -p "$out"
make_work_dir

# The cycle-6 cube (the analytic metric, six cycles in one process).
"$ar3" adapt data/cube-linear-00.mesh --ugawg linear --cycles 6 -o "$work/cycle-6.mesh" --quiet --threads 1 --parts 1 >/dev/null

# run NAME IN.mesh SCALE THREADS PARTS K
run() {
  local name=$1 in=$2 scale=$3 threads=$4 parts=$5 k=$6
  local tag="$name-t$threads-p$parts-$k"
  [[ -f $work/$name.sol ]] || python3 benchmark/ugawg_sol.py "$in" "$work/$name.sol" "$scale"
  local load
  load=$(uptime)
  /usr/bin/time -v -o "$work/$tag.time" "$ar3" adapt "$in" --metric "$work/$name.sol" -o "$work/$tag.mesh" --quiet \
    --threads "$threads" --parts "$parts" --json "$work/$tag.report.json" >"$work/$tag.log"
  "$ar3" stats "$work/$tag.mesh" --ugawg linear --metric-scale "$scale" --json "$work/$tag.stats.json" >/dev/null
  local valid=true
  "$ar3" check "$work/$tag.mesh" >/dev/null 2>&1 || valid=false
  python3 - "$name" "$threads" "$parts" "$k" "$work/$tag" "$valid" "$load" "$out/$tag.json" <<'PY'
import json, re, sys
name, threads, parts, k, base, valid, load, dest = sys.argv[1:]
text = open(base + ".time").read()
h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
wall = float(h) * 3600 + float(m) * 60 + float(s)
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1))
cpu = float(re.search(r"User time \(seconds\): ([\d.]+)", text).group(1)) + float(re.search(r"System time \(seconds\): ([\d.]+)", text).group(1))
st = json.load(open(base + ".stats.json"))
rep = json.load(open(base + ".report.json"))
tets = st.get("tets") or st.get("tetrahedra")
cycle = rep["cycles"][0]
r = {"run": name, "threads": int(threads), "parts": int(parts), "repetition": int(k), "wall_seconds": wall,
     "cpu_seconds": cpu, "peak_rss_mb": rss / 1024.0, "tets": tets, "tets_per_second": tets / wall,
     "valid_by_ar3_check": valid == "true", "unit_share": st["edge_length"]["unit_share"],
     "quality_min": st["quality"]["min"], "quality_mean": st["quality"]["mean"], "uptime_before": load.strip(),
     "rounds": cycle.get("rounds", []), "statistics": st}
# The critical-path model: the run's wall time with each round's parts replaced
# by its longest part (what free cores would give; the machine may be shared).
rounds = r["rounds"]
if rounds:
    r["parts_cpu_seconds"] = sum(x["part_seconds_sum"] for x in rounds)
    r["critical_path_seconds"] = wall - sum(x["adapt_seconds"] for x in rounds) + sum(x["part_seconds_max"] for x in rounds)
    r["serial_seconds_outside_parts"] = wall - sum(x["adapt_seconds"] for x in rounds)
json.dump(r, open(dest, "w"), indent=1)
cp = f' critical path {r["critical_path_seconds"]:.2f} s' if rounds else ''
print(f'{name} threads {threads} parts {parts} #{k}: {tets} tets {wall:7.2f} s (cpu {cpu:7.2f} s{cp}) {rss / 1024:7.1f} MB '
      f'unit {100 * r["unit_share"]:6.2f} % qmin {r["quality_min"]:.3f} qmean {r["quality_mean"]:.3f} valid {valid} | {load.strip()}')
PY
}

cases=("scale-4 $work/cycle-6.mesh 4")
[[ $scale16 == 1 ]] && cases+=("scale-16 $work/cycle-6.mesh 16")
for c in "${cases[@]}"; do
  read -r name in scale <<<"$c"
  for ((k = 1; k <= repeat; ++k)); do
    for t in $threads_list; do run "$name" "$in" "$scale" "$t" 0 "$k"; done
    run "$name" "$in" "$scale" 1 1 "$k"  # the serial engine (no parts), for the cost of the parts
  done
done

python3 - "$out" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
runs = [json.load(open(f)) for f in glob.glob(os.path.join(out, "*.json")) if not f.endswith("summary.json")]
groups = {}
for r in runs: groups.setdefault((r["run"], r["threads"], r["parts"]), []).append(r)
rows = []
for (name, threads, parts), rs in sorted(groups.items()):
    rows.append({"run": name, "threads": threads, "parts": parts, "repetitions": len(rs),
                 "wall_seconds_median": statistics.median(r["wall_seconds"] for r in rs),
                 "wall_seconds": [r["wall_seconds"] for r in rs],
                 "peak_rss_mb": max(r["peak_rss_mb"] for r in rs), "tets": rs[0]["tets"],
                 "unit_share": rs[0]["unit_share"], "quality_min": rs[0]["quality_min"], "quality_mean": rs[0]["quality_mean"],
                 "valid": all(r["valid_by_ar3_check"] for r in rs),
                 "cpu_seconds_median": statistics.median(r["cpu_seconds"] for r in rs),
                 "critical_path_seconds_median": statistics.median(r.get("critical_path_seconds", r["wall_seconds"]) for r in rs),
                 "same_mesh_every_repetition": len({(r["tets"], r["quality_min"]) for r in rs}) == 1})
summary = {"rows": rows}
for name in {r["run"] for r in rows}:
    by = {(r["threads"], r["parts"]): r for r in rows if r["run"] == name}
    if (1, 0) in by and (2, 0) in by:
        summary[f"{name}_speedup_2_over_1_threads"] = by[(1, 0)]["wall_seconds_median"] / by[(2, 0)]["wall_seconds_median"]
    if (1, 1) in by and (2, 0) in by:
        summary[f"{name}_speedup_2_threads_over_serial_engine"] = by[(1, 1)]["wall_seconds_median"] / by[(2, 0)]["wall_seconds_median"]
    if (1, 0) in by:  # the model: 1-thread wall over its critical path (free cores)
        summary[f"{name}_model_speedup_over_1_thread"] = by[(1, 0)]["wall_seconds_median"] / by[(1, 0)]["critical_path_seconds_median"]
    if (1, 0) in by and (1, 1) in by:  # in CPU seconds: the runs' loads differ
        t1 = by[(1, 0)]
        modelled = t1["cpu_seconds_median"] * t1["critical_path_seconds_median"] / t1["wall_seconds_median"]
        summary[f"{name}_model_speedup_over_serial_engine_cpu"] = by[(1, 1)]["cpu_seconds_median"] / modelled
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print("| case | threads | parts | median wall s | CPU s | critical path s | tets | unit % | min Q | mean Q | peak MB | valid |")
for r in rows:
    print(f'| {r["run"]} | {r["threads"]} | {"auto" if r["parts"] == 0 else r["parts"]} | {r["wall_seconds_median"]:.2f} | '
          f'{r["cpu_seconds_median"]:.2f} | {r["critical_path_seconds_median"]:.2f} | {r["tets"]} | '
          f'{100 * r["unit_share"]:.2f} | {r["quality_min"]:.3f} | {r["quality_mean"]:.3f} | {r["peak_rss_mb"]:.0f} | {r["valid"]} |')
for k, v in summary.items():
    if k != "rows": print(f"{k}: {v:.3f}")
PY
