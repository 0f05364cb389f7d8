#!/usr/bin/env bash
# ar3-mpi (doc/parallel.md, "Distributed (MPI)") on P = 1, 2, 4 ranks
# (--oversubscribe: this machine has 2 cores), beside the serial engine and the
# threads driver on 1 thread with the same parts:
#   cube-cylinder   data/cube-cylinder.mesh, the UGAWG linear metric, CYCLES cycles
#   x4              (--x4) the x4 step of parallel_scaling.sh: the cycle-6 cube,
#                   the linear metric x 4 as a .sol, one adaptation
#                   (--analytic: the analytic metric x 4, --ugawg linear
#                   --metric-scale 4, which the rounds on the ranks need)
#   cube-cylinder   (--cc-cycle1) its serial cycle-1 output as the input, one
#                   cycle (the 952-tet input is too coarse for 4 parts)
#
#   [AR3=build/tools/ar3] [AR3_MPI=build/tools/ar3-mpi] benchmark/mpi_scaling.sh
#       [--cycles N] [--parts K] [--ranks "1 2 4"] [--x4 | --x4-only] [--analytic] [--cc-cycle1] [--meshb]
#       [--mpi-only] [--out DIR]
#
#   --meshb     the input converted to .meshb first, so that the ranks read it
#               by offset (parallel/mpi_input.h); the serial and threads runs
#               read the same .meshb
#   --mpi-only  no serial or threads run (nor the byte comparison with them)
#   --per-rank  the ar3-mpi runs write one file per rank (no gather on the
#               rounds-on-the-ranks path); their figures are ar3-mpi's own
#               (its JSON: summed over the pieces), not ar3 stats/check of a
#               gathered file (mpi_test checks that the pieces are that mesh)
#
# Each run: wall time (the program's own), peak memory per rank (getrusage in
# ar3-mpi; also after the read and after the cycles), its rounds with the
# migration per round (parts and bytes sent and back, pack+send and wait
# times, adapt time per rank), `ar3 stats` (UGAWG measures), `ar3 check`
# (the exact validity check), `uptime` before. One JSON per run in DIR
# (default benchmark/results/mpi-scaling).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

cycles=2
parts=4
ranks_list="1 2 4"
x4=0
cc=1
meshb=0
per_rank=0
mpi_only=0
analytic=0
cc_cycle1=0
out=benchmark/results/mpi-scaling
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cycles) cycles=$2; shift 2 ;;
    --parts) parts=$2; shift 2 ;;
    --ranks) ranks_list=$2; shift 2 ;;
    --x4) x4=1; shift ;;
    --x4-only) x4=1; cc=0; shift ;;
    --meshb) meshb=1; shift ;;
    --mpi-only) mpi_only=1; shift ;;
    --per-rank) per_rank=1; mpi_only=1; shift ;;
    --analytic) analytic=1; shift ;;
    --cc-cycle1) cc_cycle1=1; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--cycles N] [--parts K] [--ranks \"1 2 4\"] [--x4 | --x4-only] [--analytic] [--cc-cycle1] [--meshb] [--mpi-only] [--per-rank] [--out DIR]" >&2; exit 2 ;;
  esac
done
source benchmark/common.sh
ar3_binary
mpi=${AR3_MPI:-build/tools/ar3-mpi}
[[ -x $mpi ]] || { echo "mpi_scaling: $mpi not built (ninja -C build ar3-mpi)" >&2; exit 1; }
mkdir -p "$out"
make_work_dir
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# record NAME KIND RANKS STATS_ARGS...: one JSON from the run's files in $work/NAME.*
record() {
  local name=$1 kind=$2 ranks=$3
  shift 3
  if [[ $per_rank == 1 ]]; then  # ar3-mpi's own figures of its pieces
    python3 - "$work/$name.report.json" "$out/$name.json" "$ranks" "$load" <<'PY'
import json, sys
rep = json.load(open(sys.argv[1]))
r = {k: rep[k] for k in ("ranks", "tets", "vertices", "unit_share", "quality_min", "quality_mean", "volume", "wall_seconds",
                         "adapt_seconds", "write_seconds", "peak_memory_mb_per_rank", "peak_memory_mb_per_rank_after",
                         "distributed_round2", "rounds")}
r["uptime_before"] = sys.argv[4].strip()
json.dump(r, open(sys.argv[2], "w"), indent=1)
ph = r["peak_memory_mb_per_rank_after"]
f = lambda xs: " ".join(f"{x:.0f}" for x in xs)
print(f'per-rank -np {r["ranks"]}: {r["tets"]} tets {r["wall_seconds"]:.1f} s, MB per rank [{f(r["peak_memory_mb_per_rank"])}] '
      f'(after round 1 {f(ph.get("round1_on_ranks", []))}, after the band {f(ph.get("round2_band_on_rank0", []))}, '
      f'after the cycles {f(ph["adapt"])}), unit {100 * r["unit_share"]:.2f} % qmin {r["quality_min"]:.3f} '
      f'qmean {r["quality_mean"]:.3f} volume {r["volume"]!r}; no gather: {(r["distributed_round2"] or {}).get("per_rank_without_gather")}')
PY
    return
  fi
  "$ar3" stats "$work/$name.mesh" "$@" --json "$work/$name.stats.json" >/dev/null
  local valid=true
  "$ar3" check "$work/$name.mesh" >/dev/null 2>&1 || valid=false
  python3 - "$name" "$kind" "$ranks" "$work/$name" "$valid" "$load" "$out/$name.json" "$input" <<'PY'
import json, re, sys
name, kind, ranks, base, valid, load, dest, input_mesh = sys.argv[1:]
st = json.load(open(base + ".stats.json"))
def refs(path):  # the patch refs of the triangles, the refs and count of the edges (ridges) of a Medit ASCII mesh
    w = open(path).read().split()
    def section(key, width):
        if key not in w: return []
        i = w.index(key); n = int(w[i + 1])
        return [w[i + 2 + width * k + width - 1] for k in range(n)]
    return sorted(set(section("Triangles", 4))), sorted(set(section("Edges", 3)))
pin, rin = refs(input_mesh)
pout, rout = refs(base + ".mesh")
r = {"run": name, "kind": kind, "ranks": int(ranks), "valid_by_ar3_check": valid == "true",
     "tets": st["tetrahedra"], "unit_share": st["edge_length"]["unit_share"], "quality_min": st["quality"]["min"],
     "quality_mean": st["quality"]["mean"], "volume": st["volume"], "uptime_before": load.strip(),
     "patches_kept": pin == pout, "ridge_refs": rout}
if rin: r["ridge_refs_kept"] = rin == rout  # else: ridges found by angle, compare ridge_refs with the serial run's
if kind == "mpi":
    rep = json.load(open(base + ".report.json"))
    r.update({k: rep[k] for k in ("wall_seconds", "read_seconds", "adapt_seconds", "write_seconds",
                                  "peak_memory_mb_per_rank", "rounds")})
    r.update({k: rep[k] for k in ("peak_memory_mb_per_rank_after", "read") if k in rep})
else:
    text = open(base + ".time").read()
    h, m, s = (["0"] + re.search(r"Elapsed \(wall clock\) time.*?: ([\d:.]+)", text).group(1).split(":"))[-3:]
    r["wall_seconds"] = float(h) * 3600 + float(m) * 60 + float(s)
    r["peak_memory_mb_per_rank"] = [int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024.0]
json.dump(r, open(dest, "w"), indent=1)
mem = " ".join(f"{x:.0f}" for x in r["peak_memory_mb_per_rank"])
mig = ""
if "peak_memory_mb_per_rank_after" in r:
    ph = r["peak_memory_mb_per_rank_after"]
    mem += " (after the read " + " ".join(f"{x:.0f}" for x in ph["read"]) + ", after the cycles " + \
        " ".join(f"{x:.0f}" for x in ph["adapt"]) + f'; read by offset: {r["read"]["by_offset"]}'
    for k in ("round1_on_ranks", "round2_band_on_rank0"):  # the rounds on the ranks (parallel/mpi_round*.h)
        if k in ph: mem += f", after {k} " + " ".join(f"{x:.0f}" for x in ph[k])
    mem += ")"
if kind == "mpi":  # rounds on the ranks have no migration record (rank 0 sent no parts)
    mig = " | rounds: " + "; ".join(f'c{x["cycle"]}r{x["round"]} {x["parts"]}p ' + (
        f'{(x["bytes_out"] + x["bytes_back"]) / 1e6:.1f} MB send {x["pack_send_seconds"]:.2f} s wait {x["wait_receive_seconds"]:.2f} s'
        if "bytes_out" in x else f'{x["adapted_tets"]} tets {x["seconds"]:.2f} s') for x in r["rounds"])
print(f'{name}: {r["tets"]} tets {r["wall_seconds"]:7.2f} s, MB per rank [{mem}], unit {100 * r["unit_share"]:6.2f} % '
      f'qmin {r["quality_min"]:.3f} qmean {r["quality_mean"]:.3f} volume {r["volume"]!r} valid {valid} patches kept {r["patches_kept"]} ridge refs {len(rout)}{mig}')
PY
}

# case NAME INPUT METRIC_ARGS... (stats with the same metric)
bench() {
  local case=$1 in=$2
  shift 2
  input=$in
  if [[ $meshb == 1 ]]; then
    "$ar3" convert "$in" "$work/$case-input.meshb" >/dev/null
    in=$work/$case-input.meshb
  fi
  if [[ $mpi_only == 0 ]]; then
  load=$(uptime)
  /usr/bin/time -v -o "$work/$case-serial.time" "$ar3" adapt "$in" "$@" --parts 1 -o "$work/$case-serial.mesh" --quiet >/dev/null
  record "$case-serial" serial 1 "${stats_args[@]}"
  load=$(uptime)
  /usr/bin/time -v -o "$work/$case-threads1-p$parts.time" "$ar3" adapt "$in" "$@" --parts "$parts" --threads 1 \
    -o "$work/$case-threads1-p$parts.mesh" --quiet >/dev/null
  record "$case-threads1-p$parts" threads 1 "${stats_args[@]}"
  fi
  for np in $ranks_list; do
    load=$(uptime)
    local pr=()
    [[ $per_rank == 1 ]] && pr=(--per-rank)
    mpirun -np "$np" --oversubscribe "$mpi" adapt "$in" "$@" --parts "$parts" -o "$work/$case-mpi$np-p$parts.mesh" \
      --quiet --json "$work/$case-mpi$np-p$parts.report.json" "${pr[@]}"
    record "$case-mpi$np-p$parts" mpi "$np" "${stats_args[@]}"
    if [[ $mpi_only == 0 ]]; then
      cmp -s "$work/$case-mpi$np-p$parts.mesh" "$work/$case-threads1-p$parts.mesh" &&
        echo "  same mesh as the threads driver (--parts $parts)" || echo "  NOT the threads driver's mesh"
    fi
    if [[ $per_rank == 0 ]]; then
      cmp -s "$work/$case-mpi$np-p$parts.mesh" "$work/$case-mpi1-p$parts.mesh" &&
        echo "  same mesh as mpirun -np 1" || echo "  NOT the mesh of mpirun -np 1 (or no -np 1 run)"
    fi
  done
}

stats_args=(--ugawg linear)
if [[ $cc == 1 && $cc_cycle1 == 1 ]]; then
  "$ar3" adapt data/cube-cylinder.mesh --ugawg linear --cycles 1 -o "$work/cc-cycle-1.mesh" --quiet --threads 1 --parts 1 >/dev/null
  bench cube-cylinder-c1 "$work/cc-cycle-1.mesh" --ugawg linear --cycles 1
elif [[ $cc == 1 ]]; then
  bench cube-cylinder data/cube-cylinder.mesh --ugawg linear --cycles "$cycles"
fi
if [[ $x4 == 1 ]]; then
  "$ar3" adapt data/cube-linear-00.mesh --ugawg linear --cycles 6 -o "$work/cycle-6.mesh" --quiet --threads 1 --parts 1 >/dev/null
  python3 benchmark/ugawg_sol.py "$work/cycle-6.mesh" "$work/x4.sol" 4
  stats_args=(--ugawg linear --metric-scale 4)
  if [[ $analytic == 1 ]]; then
    bench x4-analytic "$work/cycle-6.mesh" --ugawg linear --metric-scale 4
  else
    bench x4 "$work/cycle-6.mesh" --metric "$work/x4.sol"
  fi
fi
