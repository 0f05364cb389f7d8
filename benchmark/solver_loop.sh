#!/usr/bin/env bash
# The one-process-per-cycle protocol of a solver loop (issue 17): one `ar3
# adapt` per cycle, the output of a cycle the input of the next, with the
# metric handed over as a file or recomputed from the geometry each time.
#
#   cc-metric   cube-cylinder (data/cube-cylinder.mesh), UGAWG linear metric
#               written at the current vertices (benchmark/ugawg_sol.py) and
#               `ar3 adapt mI.mesh --metric mI.sol --geometry data/cube-cylinder.step -o mJ.mesh`
#   hsc-hausd   hemisphere-cylinder (HSC=folder with hsc-gmsh-26.msh and hemisph-cyl.stp,
#               default ../shared/data/ugawg/hemisphere-cylinder; skipped when missing):
#               `ar3 adapt mI --geometry hemisph-cyl.stp --hausd 0.05 -o mJ.mesh`
#   wing-hausd  the sharp-trailing-edge wing (data/wing-in-box.mesh, its 9-face model
#               data/wing-in-box.step, the wing one patch over 3 faces):
#               `ar3 adapt mI --geometry data/wing-in-box.step --hausd 0.0025 -o mJ.mesh` (0.25 % of the chord)
#
#   torus-hausd the torus in a box (data/torus-in-box.mesh, its analytic surfaces
#               data/torus-in-box.geometry): `ar3 adapt mI --geometry ... --hausd 0.01`
#               (TORUS_HAUSD=EPS for another tolerance); not in the default --runs
#
#   cc-linear, cc-polar-1, cc-polar-2
#               cube-cylinder without a model (the discrete surface), the UGAWG
#               metric evaluated at the current vertices by each process:
#               `ar3 adapt mI.mesh --ugawg CASE -o mJ.mesh` (the distance to
#               data/cube-cylinder.geometry measured after each cycle);
#               not in the default --runs (6 cycles each: --cycles 6)
#
#   benchmark/solver_loop.sh [--out DIR] [--runs "cc-metric hsc-hausd wing-hausd"] [--cycles N] [--extra "ARGS"]
#
# --extra "ARGS": more options for every `ar3 adapt` (e.g. --surface-field).
#
# Per cycle DIR/NAME-cI.json: the adapt report (--json), wall time and peak
# memory, the distance of the result to the model (`ar3 distance`), and the
# vertex count change; the log of each cycle in DIR/NAME-cI.log; a cycle that
# fails is recorded (exit status, last lines of its log) and ends that run.
# AR3=path/to/ar3 (default build/tools/ar3, built with OpenCASCADE).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=benchmark/results/solver-loop
runs="cc-metric hsc-hausd wing-hausd"
cycles=3
extra=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cycles) cycles=$2; shift 2 ;;
    --extra) extra=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR] [--runs \"NAME ...\"] [--cycles N] [--extra \"ARGS\"]" >&2; exit 2 ;;
  esac
done
source benchmark/common.sh
ar3_binary
hsc=${HSC:-../shared/data/ugawg/hemisphere-cylinder}
mkdir -p "$out"
make_work_dir

for name in $runs; do
  case $name in
    cc-metric) input=data/cube-cylinder.mesh; model=data/cube-cylinder.step ;;
    hsc-hausd) input=$hsc/hsc-gmsh-26.msh; model=$hsc/hemisph-cyl.stp
               [[ -f $input ]] || { echo "solver_loop: $input is missing: hsc-hausd skipped" >&2; continue; } ;;
    wing-hausd) input=data/wing-in-box.mesh; model=data/wing-in-box.step ;;
    torus-hausd) input=data/torus-in-box.mesh; model=data/torus-in-box.geometry ;;
    cc-linear|cc-polar-1|cc-polar-2) input=data/cube-cylinder.mesh; model= ;;
    *) echo "solver_loop: unknown run '$name'" >&2; exit 2 ;;
  esac
  current=$input
  for ((c = 1; c <= cycles; ++c)); do
    next=$work/$name-$c.mesh
    args=("$current" -o "$next" --json "$work/$name-$c-report.json" --overwrite)
    [[ -n $model ]] && args+=(--geometry "$model")
    case $name in
      cc-metric) python3 benchmark/ugawg_sol.py "$current" "$work/$name-$((c - 1)).sol" &&
                   args+=(--metric "$work/$name-$((c - 1)).sol") ;;
      hsc-hausd) args+=(--hausd 0.05) ;;
      wing-hausd) args+=(--hausd 0.0025) ;;
      torus-hausd) args+=(--hausd "${TORUS_HAUSD:-0.01}") ;;
      cc-*) args+=(--ugawg "${name#cc-}") ;;
    esac
    # shellcheck disable=SC2206  # ARGS split into words on purpose
    [[ -n $extra ]] && args+=($extra)
    /usr/bin/time -f '%e %M' -o "$work/$name-$c.time" "$ar3" adapt "${args[@]}" >"$out/$name-c$c.log" 2>&1
    status=$?
    read -r seconds rss < <(tail -n 1 "$work/$name-$c.time") || true
    if [[ $status == 0 ]]; then
      "$ar3" distance "$next" --geometry "${model:-data/cube-cylinder.geometry}" --json "$work/$name-$c-distance.json" >/dev/null 2>&1 || true
    fi
    SOLVER_LOOP_EXTRA=$extra python3 - "$out/$name-c$c.json" "$name" "$c" "$status" "${seconds:-0}" "${rss:-0}" "$work/$name-$c-report.json" \
      "$work/$name-$c-distance.json" "$out/$name-c$c.log" <<'PY'
import json, os, sys
dest, name, cycle, status, seconds, rss, report, distance, log = sys.argv[1:]
run = {"run": name, "cycle": int(cycle), "extra": os.environ.get("SOLVER_LOOP_EXTRA", ""), "exit_status": int(status), "seconds": float(seconds), "peak_rss_kb": int(rss)}
if os.path.exists(report):
    r = json.load(open(report))
    s = r["statistics"]
    total = {}
    for c in r["cycles"]:
        for k, v in c.get("total", {}).items():
            if isinstance(v, (int, float)):
                total[k] = total.get(k, 0) + v
    run.update({"tets": s.get("tetrahedra"), "vertices": s.get("vertices"), "min_quality": s["quality"]["min"],
                "unit_edges_share": s["edge_length"]["unit_share"], "operations": total})
    if s.get("vertices"):
        run["inserted_plus_removed_share"] = (total.get("splits", 0) + total.get("collapses", 0)) / s["vertices"]
if os.path.exists(distance):
    d = json.load(open(distance))
    run["distance_total"] = d.get("total")
    run["distance_patches"] = d.get("patches")
lines = open(log).read().splitlines()
run["log_tail"] = [l for l in lines if "refused" in l or "off the geometry" in l or "guard" in l or "error" in l][-6:]
json.dump(run, open(dest, "w"), indent=1)
print(json.dumps({k: run.get(k) for k in ("run", "cycle", "exit_status", "seconds", "tets", "vertices", "min_quality",
                                          "unit_edges_share", "inserted_plus_removed_share")}))
for l in run["log_tail"]:
    print("   ", l)
PY
    [[ $status == 0 ]] || break
    rm -f "$work/$name-$c-report.json" "$work/$name-$c-distance.json"
    current=$next
  done
done
