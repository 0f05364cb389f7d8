#!/usr/bin/env bash
# ar3-mpi (doc/parallel.md, "Distributed (MPI)") on the 64-vertex UGAWG cube,
# linear metric: mpirun -np 2 and -np 4 --oversubscribe. Run by CTest as
#   bash test/mpi_test.sh <path-to-ar3> <source-dir> <work-dir>
# with AR3_MPI (the ar3-mpi program) and AR3_MPIEXEC (mpirun) in the
# environment (test/CMakeLists.txt; it also sets OMPI_ALLOW_RUN_AS_ROOT for CI).
# Checks, on each run:
#   - the mesh is valid by the exact check (ar3 check),
#   - the same boundary patches as the input, the cube's volume to 1e-12,
#   - the same mesh, byte for byte, as the threads driver with the same parts
#     (ar3 adapt --parts 2 --threads 1), and the 4 parts on 2 ranks give the
#     4-rank mesh (--per-rank pieces against it): the parts do not depend on P,
#   - unit share within 0.5 points and min quality within 0.05 of the serial
#     engine (ar3 adapt --parts 1),
#   - --per-rank: one file per rank; together the pieces are the gathered
#     mesh (the same tets and boundary triangles by global vertex number, the
#     vertices at the gathered file's positions, every number once, every
#     interface face in two pieces): after rank 0's rounds (3 cycles, 2 ranks,
#     against the 4-rank mesh) and without a gather (one cycle, rounds on the
#     ranks, 2 ranks, against the gathered 4-rank mesh: not P's),
#   - the input as .meshb, read by the ranks by offset: the shares laid end to
#     end are the serial read's mesh (the byte comparison above),
#   - round 1 built on the ranks (a finer cube, two subdomains, as .meshb, 4 parts): no rank
#     holds the whole input (its parts' vertices below the input's), valid,
#     volume 1 to 1e-12, the same mesh on 2 and 4 ranks, quality within the
#     goals of the threads driver's with the same 4 parts; with one cycle
#     round 2 on the ranks too (the band to rank 0, the rests streamed to the
#     output); with 2 cycles both cycles on the ranks (cycle 2 from the pieces
#     they hold), valid, volume 1, the same mesh on 2 and 3 ranks,
#   - a rank that fails (AR3_MPI_FAIL_RANK, a bad input on rank 0, a truncated
#     .meshb) ends the run with a non-zero status, its message, and no output file.
set -uo pipefail

ar3=${1:?usage: mpi_test.sh AR3 SOURCE_DIR WORK_DIR}
source_dir=$(cd "${2:?}" && pwd)
work=${3:?}
mpi=${AR3_MPI:?AR3_MPI: the path of ar3-mpi}
mpiexec=${AR3_MPIEXEC:-mpirun}
[[ -x "$ar3" ]] || { echo "mpi_test: ar3 not built ($ar3)" >&2; exit 1; }
[[ -x "$mpi" ]] || { echo "mpi_test: ar3-mpi not built ($mpi)" >&2; exit 1; }
ar3=$(cd "$(dirname "$ar3")" && pwd)/$(basename "$ar3")
mpi=$(cd "$(dirname "$mpi")" && pwd)/$(basename "$mpi")
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
cp "$source_dir/data/cube-linear-00.mesh" cube.mesh

fail() {
  echo "mpi_test: FAILED: $*" >&2
  exit 1
}
run() {  # run NAME EXPECTED(0|nonzero) COMMAND...
  local name=$1 expected=$2 t0=$SECONDS
  shift 2
  "$@" >"$name.log" 2>&1
  local status=$?
  echo "$name: $((SECONDS - t0)) s"
  if [[ $expected == nonzero ]]; then
    [[ $status -ne 0 ]] || { cat "$name.log"; fail "$name: expected a non-zero exit status: $*"; }
  elif [[ $status -ne 0 ]]; then
    cat "$name.log"
    fail "$name: exit status $status: $*"
  fi
}
# compare NAME REFERENCE [below [INPUT]]: stats of NAME.mesh beside REFERENCE.mesh (ar3 stats --json);
# the unit share within 0.5 points (with `below`: not more than 0.5 points below); the patches of INPUT.mesh (cube).
compare() {
  export AR3_UNIT_SIDES=${3:-both} AR3_INPUT=${4:-cube}
  [[ -f "$2.stats.json" ]] || run "stats-$2" 0 "$ar3" stats "$2.mesh" "${metric[@]}" --json "$2.stats.json"
  run "stats-$1" 0 "$ar3" stats "$1.mesh" "${metric[@]}" --json "$1.stats.json"
  python3 - "$1" "$2" <<'PY' || fail "$1 against $2"
import json, sys
name, ref = sys.argv[1], sys.argv[2]
def stats(n): return json.load(open(n + ".stats.json"))
def patches(n):
    refs, lines = set(), open(n + ".mesh").read().split()
    i = lines.index("Triangles")
    count = int(lines[i + 1])
    for k in range(count): refs.add(int(lines[i + 2 + 4 * k + 3]))
    return refs
a, b = stats(name), stats(ref)
ua, ub = a["edge_length"]["unit_share"], b["edge_length"]["unit_share"]
qa, qb = a["quality"]["min"], b["quality"]["min"]
print(f"{name}: {a['tetrahedra']} tets, unit {100*ua:.2f} %, min Q {qa:.3f}, volume {a['volume']!r}; "
      f"{ref}: {b['tetrahedra']} tets, unit {100*ub:.2f} %, min Q {qb:.3f}")
ok = True
if abs(a["volume"] - 1.0) > 1e-12: print("volume", a["volume"], "is not 1 to 1e-12"); ok = False
if a["inverted_tetrahedra"] != 0: print("inverted tets"); ok = False
import os
given = os.environ["AR3_INPUT"]
if patches(name) != patches(given): print("patches", sorted(patches(name)), "against", sorted(patches(given))); ok = False
import os
if ua < ub - 0.005 or (os.environ["AR3_UNIT_SIDES"] == "both" and ua > ub + 0.005):
    print("unit share differs by more than 0.5 points"); ok = False
if qa < qb - 0.05: print("min quality more than 0.05 below"); ok = False
sys.exit(0 if ok else 1)
PY
}

# The serial engine and the threads driver (2 and 4 parts, 1 thread).
cycles=3  # 2 cycles with 2 parts: min Q 0.553 against the serial 0.605 (the threads driver gives the same mesh)
metric=(--ugawg linear --metric-scale 0.2)  # about 4 500 tets: seconds per run
run serial 0 "$ar3" adapt cube.mesh "${metric[@]}" --cycles $cycles --parts 1 -o serial.mesh
run threads2 0 "$ar3" adapt cube.mesh "${metric[@]}" --cycles $cycles --parts 2 --threads 1 -o threads2.mesh

# -np 2, 2 parts; -np 4 --oversubscribe, 4 parts. The input as .meshb: each
# rank reads its share of the tets and vertices by offset (parallel/mpi_input.h),
# so the byte comparison with the threads driver (which read cube.mesh whole)
# checks that the shares laid end to end are the serial read's mesh.
run meshb 0 "$ar3" convert cube.mesh cube.meshb
run mpi2 0 "$mpiexec" -np 2 "$mpi" adapt cube.meshb "${metric[@]}" --cycles $cycles --parts 2 -o mpi2.mesh --json mpi2.json
run mpi4 0 "$mpiexec" -np 4 --oversubscribe "$mpi" adapt cube.meshb "${metric[@]}" --cycles $cycles --parts 4 -o mpi4.mesh --json mpi4.json
for m in mpi2 mpi4; do
  run "check-$m" 0 "$ar3" check "$m.mesh"
  compare "$m" serial
done
cmp -s mpi2.mesh threads2.mesh || fail "mpirun -np 2 --parts 2 did not give the threads driver's mesh (--parts 2)"
python3 - <<'PY' || fail "mpi2.json"
import json
j = json.load(open("mpi2.json"))
assert j["ranks"] == 2 and len(j["peak_memory_mb_per_rank"]) == 2, j
assert all(m > 0 for m in j["peak_memory_mb_per_rank"]), j
# Rounds of 2 parts send one to rank 1 (a round of one part, a band, stays on rank 0).
assert j["rounds"] and all(r["parts_sent"] >= 1 and r["bytes_out"] > 1000 for r in j["rounds"] if r["parts"] >= 2), j["rounds"]
assert any(r["parts"] >= 2 for r in j["rounds"]), j["rounds"]
# Read by offset: the tets in shares of 162 * r / P, the per-phase peaks.
for name, P in (("mpi2.json", 2), ("mpi4.json", 4)):
    j = json.load(open(name))
    rd = j["read"]
    assert rd["by_offset"] is True and rd["tets_per_rank"] == [162 * (r + 1) // P - 162 * r // P for r in range(P)], rd
    assert all(0 < v < 64 for v in rd["used_vertices_per_rank"]) and rd["bytes_to_rank0_per_rank"][0] == 0, rd
    assert all(b > 0 for b in rd["bytes_to_rank0_per_rank"][1:]), rd
    ph = j["peak_memory_mb_per_rank_after"]
    assert all(len(ph[k]) == P for k in ("read", "adapt", "write")), ph
    assert all(a <= b <= c for a, b, c in zip(ph["read"], ph["adapt"], ph["write"])), ph
    # 2 parts, or 4 lowered on this 162-tet input: rank 0 lays the shares end to end.
    assert j["distributed_round1"] is None, j["distributed_round1"]
PY

# Round 1 built on the ranks: a finer cube (one serial cycle) as .meshb, 4
# parts on 4 and on 2 ranks, against the threads driver's 4 parts (which
# refine the cut first: not the same mesh) and the serial engine. Two
# subdomains (x < 0.5 by tet centroid) with their interface as triangles of
# ref 7: real patch faces on and across the cuts. The metric x 0.3 (8 637
# tets; x 0.2 gave 4 883, where round 2's band of 4 layers was the whole
# mesh but 6 tets, so rank 0's --per-rank piece was empty).
metric=(--ugawg linear --metric-scale 0.3)
run c1 0 "$ar3" adapt cube.mesh "${metric[@]}" --cycles 1 --parts 1 -o c1.mesh
python3 - <<'PY' || fail "two subdomains in c1.mesh"
w = open("c1.mesh").read().split()
def section(name, width):
    i = w.index(name); n = int(w[i + 1])
    return [w[i + 2 + width * k: i + 2 + width * (k + 1)] for k in range(n)]
V, T, F = section("Vertices", 4), section("Tetrahedra", 5), section("Triangles", 4)
x = [float(v[0]) for v in V]
sides = {}
for t in T:
    t[4] = "1" if sum(x[int(v) - 1] for v in t[:4]) < 2.0 else "2"
    for skip in range(4):
        sides.setdefault(tuple(sorted(int(v) for k, v in enumerate(t[:4]) if k != skip)), set()).add(t[4])
inside = [f for f, s in sides.items() if len(s) == 2]
assert len(inside) > 100, len(inside)
out = ["MeshVersionFormatted 2", "Dimension 3", "Vertices", str(len(V))] + [" ".join(v) for v in V]
out += ["Tetrahedra", str(len(T))] + [" ".join(t) for t in T]
out += ["Triangles", str(len(F) + len(inside))] + [" ".join(f) for f in F] + ["%d %d %d 7" % f for f in inside] + ["End"]
open("c1.mesh", "w").write("\n".join(out) + "\n")
PY
run c1-meshb 0 "$ar3" convert c1.mesh c1.meshb
run c1-threads4 0 "$ar3" adapt c1.mesh "${metric[@]}" --cycles 1 --parts 4 --threads 1 -o c1threads4.mesh
run d4 0 "$mpiexec" -np 4 --oversubscribe "$mpi" adapt c1.meshb "${metric[@]}" --cycles 1 --parts 4 -o d4.mesh --json d4.json
# --per-rank on 2 ranks: each rank writes its piece, no gather (checked below
# against d4.mesh: the pieces together are the 4-rank mesh).
run d2 0 "$mpiexec" -np 2 "$mpi" adapt c1.meshb "${metric[@]}" --cycles 1 --parts 4 -o d2.mesh --per-rank --json d2.json
[[ ! -e d2.mesh ]] || fail "--per-rank wrote the gathered file too"
# Two cycles on the ranks (parallel/mpi_cycles.h): cycle 2's round 1 from
# the pieces the ranks hold, on 2 and on 3 ranks.
run d2c2 0 "$mpiexec" -np 2 "$mpi" adapt c1.meshb "${metric[@]}" --cycles 2 --parts 4 -o d2c2.mesh --json d2c2.json
run d3c2 0 "$mpiexec" -np 3 --oversubscribe "$mpi" adapt c1.meshb "${metric[@]}" --cycles 2 --parts 4 -o d3c2.mesh --json d3c2.json
run check-d4 0 "$ar3" check d4.mesh
run check-d2c2 0 "$ar3" check d2c2.mesh
run check-d3c2 0 "$ar3" check d3c2.mesh
for m in d4 d2c2; do  # the interface between the subdomains kept
  grep -q " [1-9][0-9]* interface faces" "check-$m.log" || { cat "check-$m.log"; fail "$m: no interface faces"; }
done
run c1-threads4c2 0 "$ar3" adapt c1.mesh "${metric[@]}" --cycles 2 --parts 4 --threads 1 -o c1threads4c2.mesh
compare d2c2 c1threads4c2 below c1
compare d4 c1threads4 below c1
python3 - <<'PY' || fail "d4.json, d2.json"
import json
w = open("c1.mesh").read().split()
nv, nt = int(w[w.index("Vertices") + 1]), int(w[w.index("Tetrahedra") + 1])
for name, P in (("d4.json", 4), ("d2.json", 2)):
    d = json.load(open(name))["distributed_round1"]
    assert d is not None and d["parts"] == 4 and d["input_vertices"] == nv and d["input_tets"] == nt, d
    assert sum(d["tets_held_per_rank"]) == nt and all(0 < t < nt for t in d["tets_held_per_rank"]), d
    # No rank holds the whole input: its parts' vertices are fewer than the input's.
    assert all(0 < v < nv for v in d["vertices_held_per_rank"]), d
    # Every cut face is in two parts; with 4 parts on 4 ranks each rank has cut faces.
    assert sum(d["cut_faces_per_rank"]) % 2 == 0 and all(c > 0 for c in d["cut_faces_per_rank"]), d
    r = json.load(open(name))["rounds"]
    assert r[0]["cycle"] == 1 and r[0]["round"] == 1 and r[0]["parts"] == 4 and r[0]["adapted_tets"] == nt, r[0]
    assert len(json.load(open(name))["peak_memory_mb_per_rank_after"]["round1_on_ranks"]) == P
    # One cycle: round 2's band went to rank 0, the rest of each part stayed on its rank.
    d2 = json.load(open(name))["distributed_round2"]
    assert d2 is not None and len(d2["band_tets_per_rank"]) == P and sum(d2["band_tets_per_rank"]) > 0, d2
    assert r[1]["round"] == 2 and r[1]["parts"] == 1 and r[1]["adapted_tets"] >= sum(d2["band_tets_per_rank"]), r[1]
assert json.load(open("d2.json"))["distributed_round2"]["per_rank_without_gather"] is True
assert json.load(open("d4.json"))["distributed_round2"]["per_rank_without_gather"] is False
for name in ("d2c2.json", "d3c2.json"):  # both cycles on the ranks: rounds 1 and 2 of each
    d = json.load(open(name))
    assert d["distributed_round1"] is not None and d["distributed_round2"] is not None, d
    assert [(r["cycle"], r["round"]) for r in d["rounds"]] == [(1, 1), (1, 2), (2, 1), (2, 2)], d["rounds"]
# The same mesh on 2 and 3 ranks (tets and boundary triangles by their
# vertices' coordinates; the files' vertex and tet order differ).
def canonical(path):
    w = open(path).read().split()
    def section(name, width):
        i = w.index(name); n = int(w[i + 1])
        return [w[i + 2 + width * k: i + 2 + width * (k + 1)] for k in range(n)]
    p = [tuple(v[:3]) for v in section("Vertices", 4)]
    return (sorted((tuple(sorted(p[int(x) - 1] for x in t[:4])), t[4]) for t in section("Tetrahedra", 5)),
            sorted((tuple(sorted(p[int(x) - 1] for x in f[:3])), f[3]) for f in section("Triangles", 4)))
assert canonical("d2c2.mesh") == canonical("d3c2.mesh"), "2 cycles: the 2-rank and 3-rank meshes differ"
PY

# --per-rank: pieces with global vertex numbers, on 2 ranks with the 4 parts of
# mpi4: the pieces must be the -np 4 run's mesh (the parts do not depend on P).
metric=(--ugawg linear --metric-scale 0.2)  # mpi4's
run per-rank 0 "$mpiexec" -np 2 "$mpi" adapt cube.mesh "${metric[@]}" --cycles $cycles --parts 4 -o pr.mesh --per-rank --quiet
[[ ! -e pr.mesh ]] || fail "--per-rank wrote the gathered file too"
# pieces GATHERED STEM P: the files STEM.<r>.mesh and .gid together are the mesh GATHERED.
pieces() {
  python3 - "$@" <<'PY' || fail "--per-rank pieces $2 against $1"
import sys
def read(path):
    w = open(path).read().split()
    def section(name, width):
        if name not in w: return []
        i = w.index(name); n = int(w[i + 1])
        return [w[i + 2 + width * k: i + 2 + width * (k + 1)] for k in range(n)]
    return section("Vertices", 4), section("Tetrahedra", 5), section("Triangles", 4)
gathered, stem, P = sys.argv[1], sys.argv[2], int(sys.argv[3])
gv, gt, gf = read(gathered)
interface = "2147483646"
seen, tets, faces, shared, real = set(), [], [], {}, {}
for r in range(P):
    v, t, f = read(f"{stem}.{r}.mesh")
    lines = open(f"{stem}.{r}.gid").read().split("\n")
    assert lines[0] == "ar3-mpi global vertex numbers 1" and lines[1] == f"rank {r} of {P}", lines[:2]
    assert lines[2] == f"global_vertices {len(gv)}" and lines[3] == f"vertices {len(v)}", lines[2:4]
    ids = [int(x) for x in lines[4:4 + len(v)]]
    assert len(set(ids)) == len(ids), "a number twice in one piece"
    for local, g in enumerate(ids):
        assert 1 <= g <= len(gv) and v[local][:3] == gv[g - 1][:3], (r, local, g)
    seen |= set(ids)
    tets += [tuple(ids[int(x) - 1] for x in e[:4]) + (e[4],) for e in t]
    for e in f:
        key = tuple(sorted(ids[int(x) - 1] for x in e[:3]))
        if e[3] == interface: shared.setdefault(key, []).append(r)
        else: faces.append(key + (e[3],)); real.setdefault(key, set()).add(r)
assert seen == set(range(1, len(gv) + 1)), "the global numbers do not cover the gathered mesh"
assert sorted(tets) == sorted(tuple(int(x) for x in e[:4]) + (e[4],) for e in gt), "the pieces' tets are not the gathered mesh's"
assert sorted(faces) == sorted(tuple(sorted(int(x) for x in e[:3])) + (e[3],) for e in gf), "boundary triangles differ"
# A face between two pieces is an interface triangle in both, or a real
# triangle (kept once, as in the gathered file) in one and an interface one in the other.
bad = [k for k, s in shared.items() if not (len(s) == 2 and s[0] != s[1] or len(s) == 1 and real.get(k, {s[0]}) - {s[0]})]
assert not bad, "an interface face not in two pieces"
assert P == 1 or shared, "no interface faces"
print(f"{stem}: {len(tets)} tets, {len(gv)} vertices, {len(shared)} interface faces in {P} pieces: the gathered mesh")
PY
}
pieces mpi4.mesh pr 2
pieces d4.mesh d2 2  # the rounds on the ranks, no gather: the -np 4 gathered mesh (not P's)

# Errors: a rank failing ends the whole run, with its message, and no output
# (rank 1 fails on its first part: in the round 1 built on the ranks).
AR3_MPI_FAIL_RANK=1 run fail-rank1 nonzero "$mpiexec" -np 2 -x AR3_MPI_FAIL_RANK "$mpi" adapt c1.meshb "${metric[@]}" --cycles 1 --parts 4 -o failed.mesh
grep -q "rank 1 of 2: error: a failure asked for by the test hook" fail-rank1.log || { cat fail-rank1.log; fail "no message from rank 1"; }
# The pieces' exact check (--per-rank without a gather): rank 1's piece made
# invalid by the test hook AR3_MPI_BREAK_PIECE (one tet inverted before the
# check; no honest input makes one piece alone invalid); the verdicts combined
# by MPI_Allreduce: every rank stops, rank 1 named, no piece written.
AR3_MPI_BREAK_PIECE=1 run broken-piece nonzero "$mpiexec" -np 2 -x AR3_MPI_BREAK_PIECE "$mpi" adapt c1.meshb "${metric[@]}" --cycles 1 --parts 4 --per-rank -o failedpiece.mesh
grep -q "error: --per-rank: the piece of rank 1 of 2 is invalid (1 rank failed the check; nothing was written): invalid tetrahedral mesh: .* 1 inverted" broken-piece.log ||
  { cat broken-piece.log; fail "no message naming rank 1's invalid piece"; }
printf 'MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n' > bad.mesh
run bad-input nonzero "$mpiexec" -np 2 "$mpi" adapt bad.mesh "${metric[@]}" -o failed.mesh
# The rank's line and mpirun's MPI_Abort banner come through different pipes: look for each part.
grep -q "rank 0 of 2: error: " bad-input.log && grep -q "bad.mesh:6: vertex 2 of 2: expected its x coordinate" bad-input.log ||
  { cat bad-input.log; fail "no message naming bad.mesh"; }
# A truncated .meshb (cut inside its Tetrahedra section): the ranks that read
# its headers fail with the file and the section named; no output.
python3 - <<'PY' || fail "cutting cube.meshb"
import struct
b = open("cube.meshb", "rb").read()
at = 8  # version 2: int32 codes, counts and positions
while True:
    code, nxt = struct.unpack_from("<ii", b, at)
    if code == 8: break  # Tetrahedra: keep its header and half of its entries
    at = nxt
open("trunc.meshb", "wb").write(b[:at + 12 + 81 * 20 + 7])
PY
run truncated nonzero "$mpiexec" -np 2 "$mpi" adapt trunc.meshb "${metric[@]}" -o failed.mesh
grep -q "error: trunc.meshb: section Tetrahedra (keyword at byte [0-9]*): expected 162 entries .* (truncated)" truncated.log ||
  { cat truncated.log; fail "no message naming trunc.meshb and its Tetrahedra section"; }
run usage nonzero "$mpiexec" -np 2 "$mpi" adapt cube.mesh -o failed.mesh
grep -q "give a metric" usage.log || { cat usage.log; fail "no usage message"; }
ls failed* *.tmp.* 2>/dev/null && fail "a failed run left an output file"
echo "mpi_test: all passed"
