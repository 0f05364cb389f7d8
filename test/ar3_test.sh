#!/usr/bin/env bash
# End-to-end test of the ar3 program on data/cube-linear-00.mesh: every
# command, its --help, and the refusals users rely on (output over input,
# .sol of the wrong size, a metric that is not positive definite, an
# inverted tetrahedron). Stops at the first failure with a clear message.
#
# Usage: bash ar3_test.sh <path-to-ar3> <source-dir> <work-dir> [PART]
# PART is one of core (help, stats, check, convert, plot, adapt, fields,
# metric, loop), surfaces, cad, layers, or all (the default). The parts are
# independent, so ctest runs them as four tests side by side
# (ar3_test.core, ...; test/CMakeLists.txt).
set -uo pipefail

if [[ $# -ne 3 && $# -ne 4 ]]; then
  echo "usage: $0 <path-to-ar3> <source-dir> <work-dir> [core|surfaces|cad|layers|all]" >&2
  exit 2
fi
part=${4:-all}
case "$part" in
  core | surfaces | cad | layers | all) ;;
  *) echo "ar3_test: unknown part '$part' (expected core, surfaces, cad, layers or all)" >&2; exit 2 ;;
esac
# in_part NAME: whether this run includes part NAME.
in_part() { [[ $part == all || $part == "$1" ]]; }
ar3=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
source_dir=$(cd "$2" && pwd)
work_dir=$3
[[ -x "$ar3" ]] || { echo "ar3_test: FAILED: $1 is not an executable" >&2; exit 1; }
[[ -n "$work_dir" && "$work_dir" != / ]] || { echo "ar3_test: refusing work dir '$work_dir'" >&2; exit 2; }
rm -rf "$work_dir"
mkdir -p "$work_dir"
work_dir=$(cd "$work_dir" && pwd)
cd "$work_dir" || exit 1
cp "$source_dir/data/cube-linear-00.mesh" cube.mesh

fail() {
  echo "ar3_test: FAILED: $*" >&2
  exit 1
}
section() { printf '\n---- %s ----\n' "$*"; }

# run NAME EXPECTED_STATUS COMMAND...: runs, keeps stdout+stderr in NAME.log,
# and fails unless the exit status is the expected one ("nonzero" for any but 0).
run() {
  local name=$1 expected=$2
  shift 2
  "$@" >"$name.log" 2>&1
  local status=$?
  if [[ $expected == nonzero ]]; then
    [[ $status -ne 0 ]] || { cat "$name.log"; fail "$name: expected a non-zero exit status, got 0: $*"; }
  elif [[ $status -ne $expected ]]; then
    cat "$name.log"
    fail "$name: expected exit status $expected, got $status: $*"
  fi
}

# expect_in NAME TEXT: the log of NAME contains TEXT.
expect_in() {
  grep -qF -- "$2" "$1.log" || { cat "$1.log"; fail "$1: the output does not contain '$2'"; }
}

# json_value FILE KEY: the number after "KEY": in FILE; KEY may be SECTION.KEY
# (e.g. quality.mean: the first "mean" after "quality":). The JSON files of
# ar3 hold one such key per line.
json_value() {
  local section="" key=$2
  if [[ $key == *.* ]]; then section=${key%%.*}; key=${key#*.}; fi
  awk -v section="\"$section\":" -v key="\"$key\":" '
    BEGIN { on = (section == "\"\":") }
    !on && index($0, section) { on = 1; next }
    on && index($0, key) {
      s = substr($0, index($0, key) + length(key))
      if (match(s, /^ *[-+0-9.eE]+/)) { s = substr(s, RSTART, RLENGTH); gsub(/ /, "", s); print s; exit }
    }' "$1"
}

# expect_json FILE KEY VALUE: the value of KEY in FILE, rounded as VALUE is written, is VALUE.
expect_json() {
  local got decimals=0
  got=$(json_value "$1" "$2")
  [[ -n "$got" ]] || fail "$1: no \"$2\" in the JSON"
  [[ $3 == *.* ]] && decimals=${3#*.} && decimals=${#decimals}
  got=$(printf "%.${decimals}f" "$got")
  [[ "$got" == "$3" ]] || fail "$1: \"$2\" is $got, expected $3"
}

# write_sol FILE COUNT [BAD_VERTEX]: an ASCII Medit metric file of COUNT
# isotropic metrics (size 0.25), vertex BAD_VERTEX (1-based) given a negative eigenvalue.
write_sol() {
  awk -v n="$2" -v bad="${3:-0}" 'BEGIN {
    print "MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n" n "\n1 3"
    for (i = 1; i <= n; ++i) print (i == bad ? "16 0 -16 0 0 16" : "16 0 16 0 0 16")
    print "\nEnd"
  }' >"$1"
}

start=$SECONDS

# largest_vertex_distance LOG: the largest vertex distance on the "total" line of ar3 distance.
largest_vertex_distance() { sed -n 's/^total.*max \/ mean: vertices \([^ ]*\) .*/\1/p' "$1"; }

# The surface and CAD parts start from the UGAWG cube-cylinder and its quarter cylinder.
cp "$source_dir/data/cube-cylinder.mesh" cc.mesh
printf '# the quarter cylinder of the UGAWG case\npatch 5 cylinder 0 0 0  0 0 1  0.5\n' > cc.geometry

if in_part core; then
section "help"
run help 0 "$ar3" --help
for cmd in stats check convert plot adapt metric interpolate loop error; do
  expect_in help "$cmd"
  run "help-$cmd" 0 "$ar3" "$cmd" --help
  expect_in "help-$cmd" "usage: ar3 $cmd"
done
run no-command 2 "$ar3"
run unknown-command 2 "$ar3" frobnicate
expect_in unknown-command "unknown command 'frobnicate'"
run unknown-option 2 "$ar3" stats cube.mesh --frobnicate
expect_in unknown-option "unknown option '--frobnicate'"
expect_in unknown-option "ar3 stats --help"
run missing-argument 2 "$ar3" convert cube.mesh
expect_in missing-argument "missing OUT"
run bad-number 2 "$ar3" adapt cube.mesh --ugawg linear -o x.mesh --hmin abc
expect_in bad-number "'abc' is not a number"
run bad-case 2 "$ar3" stats cube.mesh --ugawg nonlinear
expect_in bad-case "nonlinear"
run missing-file 1 "$ar3" stats no-such-file.mesh
expect_in missing-file "ar3: error: "
expect_in missing-file "no-such-file.mesh"

section "stats"
run stats 0 "$ar3" stats cube.mesh --ugawg linear
cat stats.log
run stats-json 0 "$ar3" stats cube.mesh --ugawg linear --json
cp stats-json.log stats.json
expect_json stats.json vertices 64
expect_json stats.json tetrahedra 162
expect_json stats.json edges 279
expect_json stats.json edge_length.unit 0
expect_json stats.json quality.mean 0.443
run stats-json-file 0 "$ar3" stats cube.mesh --ugawg linear --json stats-file.json
expect_json stats-file.json edges 279
run stats-identity 0 "$ar3" stats cube.mesh --json identity.json
expect_json identity.json volume 1.000000

section "check"
run check-valid 0 "$ar3" check cube.mesh
expect_in check-valid "valid"
# Tetrahedron 1 with its first two vertices swapped: inverted.
awk 'state == 2 { t = $1; $1 = $2; $2 = t; state = 3 }
     state == 1 { state = 2 }
     /^[ \t]*Tetrahedra[ \t]*$/ && state == 0 { state = 1 }
     { print }' cube.mesh >inverted.mesh
cmp -s cube.mesh inverted.mesh && fail "could not make inverted.mesh"
run check-inverted 1 "$ar3" check inverted.mesh
expect_in check-inverted "invalid"
expect_in check-inverted "tetrahedron 1 "
cat check-inverted.log | head -n 5

section "convert"
run convert-vtu 0 "$ar3" convert cube.mesh cube.vtu --ugawg linear
for array in quality subdomain metric; do
  grep -aq "Name=\"$array\"" cube.vtu || fail "cube.vtu has no $array array"
done
run convert-vtu-plain 0 "$ar3" convert cube.mesh plain.vtu
grep -aq 'Name="quality"' plain.vtu || fail "plain.vtu has no quality array"
run convert-metric-not-vtu 2 "$ar3" convert cube.mesh x.msh --ugawg linear
run convert-0 0 "$ar3" convert cube.mesh a.mesh
run convert-1 0 "$ar3" convert a.mesh b.meshb
run convert-2 0 "$ar3" convert b.meshb c.msh
run convert-3 0 "$ar3" convert c.msh d.mesh
# Points and tetrahedra come back exactly, in the same order.
sections() { awk '/^[ \t]*(Vertices|Tetrahedra)[ \t]*$/ { on = 1; print; next }
                  /^[ \t]*[A-Za-z]/ { on = 0 } on' "$1"; }
sections a.mesh >a.dump
sections d.mesh >d.dump
[[ -s a.dump ]] || fail "no Vertices/Tetrahedra in a.mesh"
cmp -s a.dump d.dump || fail "a.mesh and d.mesh (after .meshb and .msh) differ in vertices or tetrahedra"
run stats-a 0 "$ar3" stats a.mesh --json a.json
run stats-d 0 "$ar3" stats d.mesh --json d.json
for key in vertices tetrahedra edges volume; do
  [[ "$(json_value a.json $key)" == "$(json_value d.json $key)" ]] ||
    fail "$key changed through .mesh -> .meshb -> .msh -> .mesh: $(json_value a.json $key) vs $(json_value d.json $key)"
done
run check-d 0 "$ar3" check d.mesh
run convert-same 1 "$ar3" convert cube.mesh ./cube.mesh
expect_in convert-same "same file"

section "plot"
run plot 0 "$ar3" plot cube.mesh --ugawg linear --cut x=0.5 -o cube
for f in cube-quality.svg cube-length.svg cube-cut.svg; do
  grep -q "<svg" "$f" || fail "$f is not an SVG file"
done
run plot-bad-cut 2 "$ar3" plot cube.mesh --cut w=1 -o cube

section "adapt"
sum_before=$(cksum <cube.mesh)
run adapt 0 "$ar3" adapt cube.mesh --ugawg linear --cycles 1 --max-passes 3 -o adapted.mesh --json report.json
cat adapt.log
expect_in adapt "worst_q"
expect_in adapt "wrote adapted.mesh"
[[ -s adapted.mesh ]] || fail "adapt wrote no adapted.mesh"
ls adapted.mesh.tmp.* >/dev/null 2>&1 && fail "adapt left a temporary file"
run check-adapted 0 "$ar3" check adapted.mesh
grep -q '"passes"' report.json || fail "report.json has no passes"
grep -q '"statistics"' report.json || fail "report.json has no statistics"
run adapt-quiet 0 "$ar3" adapt cube.mesh --ugawg linear --max-passes 1 --quiet -o quiet.meshb
grep -q "worst_q" adapt-quiet.log && fail "--quiet printed progress lines"
run adapt-cycles 0 "$ar3" adapt cube.mesh --ugawg linear --cycles 2 --max-passes 2 --validate-each-pass -o cycles.msh
expect_in adapt-cycles "cycle"
run check-cycles 0 "$ar3" check cycles.msh

# mmg3d spellings, a metric from a .sol, and the metric written beside the output.
write_sol good.sol 64
run adapt-mmg 0 "$ar3" adapt -in cube.mesh -sol good.sol -out mmg.mesh -hmin 0.01 -hmax 2 -hgrad 1.5 --max-passes 2
[[ -s mmg.sol ]] || fail "adapt -sol good.sol -out mmg.mesh wrote no mmg.sol"
run stats-mmg 0 "$ar3" stats mmg.mesh --metric mmg.sol
run adapt-sol-cycles 2 "$ar3" adapt cube.mesh --metric good.sol --cycles 2 -o x.mesh
expect_in adapt-sol-cycles "single cycle"

# Without a metric: the identity, bounded by --hmax: a uniform mesh.
run adapt-uniform 0 "$ar3" adapt cube.mesh --hmax 0.5 --max-passes 2 -q -o uniform.mesh
run check-uniform 0 "$ar3" check uniform.mesh
# Local parameters: patch 1 with hmax 0.15 ends up finer than the opposite patch 2.
printf '# finer on patch 1\npatch 1 hmax=0.15\n' > local.par
run adapt-local 0 "$ar3" adapt cube.mesh --hmax 0.5 --max-passes 4 --local-parameters local.par -o local.mesh
expect_in adapt-local "local parameters (local.par): patch 1 hmax 0.15"
run check-local 0 "$ar3" check local.mesh
patch_vertices() {  # patch_vertices MESH REF: the vertices of the triangles of patch REF
  awk -v ref="$2" '/^Triangles/ { getline n; for (i = 0; i < n; i++) { getline; if ($4 == ref) { v[$1]; v[$2]; v[$3] } } }
                   END { print length(v) }' "$1"
}
(( $(patch_vertices local.mesh 1) > 2 * $(patch_vertices local.mesh 2) )) ||
  fail "adapt-local: patch 1 has $(patch_vertices local.mesh 1) vertices, not more than twice patch 2's $(patch_vertices local.mesh 2)"

# Refusals.
run adapt-same 1 "$ar3" adapt cube.mesh --ugawg linear -o cube.mesh
expect_in adapt-same "same file"
run adapt-same-link 1 "$ar3" adapt cube.mesh --ugawg linear -o "$work_dir/./cube.mesh"
[[ "$(cksum <cube.mesh)" == "$sum_before" ]] || fail "the input mesh was modified"
cp good.sol cube.sol
run adapt-sol-over-input 1 "$ar3" adapt cube.mesh --metric cube.sol -o cube.meshb
expect_in adapt-sol-over-input "same file"
[[ -e cube.meshb ]] && fail "adapt wrote cube.meshb although it refused to write cube.sol over the input metric"
write_sol wrong.sol 63
run adapt-wrong-count 1 "$ar3" adapt cube.mesh --metric wrong.sol -o w.mesh
expect_in adapt-wrong-count "63"
expect_in adapt-wrong-count "64"
write_sol negative.sol 64 5
run adapt-negative 1 "$ar3" adapt cube.mesh --metric negative.sol -o n.mesh
expect_in adapt-negative "vertex 5"
run stats-negative 1 "$ar3" stats cube.mesh --metric negative.sol
expect_in stats-negative "vertex 5"
run stats-json-over-input 1 "$ar3" stats cube.mesh --json=cube.mesh
run adapt-json-over-output 2 "$ar3" adapt cube.mesh --ugawg linear -o r.mesh --json r.mesh
[[ "$(cksum <cube.mesh)" == "$sum_before" ]] || fail "the input mesh was modified"
run adapt-inverted 1 "$ar3" adapt inverted.mesh --ugawg linear -o i.mesh
expect_in adapt-inverted "inverted"
run adapt-bad-extension 2 "$ar3" adapt cube.mesh --ugawg linear -o out.stl
run adapt-no-folder 1 "$ar3" adapt cube.mesh --ugawg linear -o no-such-folder/out.mesh
for f in w.mesh n.mesh i.mesh x.mesh r.mesh out.stl; do
  [[ -e $f ]] && fail "$f was written by a refused run"
done

section "adapt carries solution fields (--field)"
# u = x + 2y + 3z at the input vertices: linear, so carried exactly.
awk '/^[ \t]*Vertices[ \t]*$/ { getline n; for (i = 0; i < n; ++i) { getline; printf "%.17g\n", $1 + 2 * $2 + 3 * $3 } exit }' \
  cube.mesh >u.values
{ printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%s\n1 1\n' "$(wc -l <u.values)"; cat u.values; printf 'End\n'; } >u.sol
run adapt-field 0 "$ar3" adapt cube.mesh --ugawg linear --max-passes 3 -o carried.mesh --field u.sol --field-output carried-u.sol
awk 'FNR == 1 { file++ }
  file == 1 && /^[ \t]*Vertices[ \t]*$/ { getline n; for (i = 1; i <= n; ++i) { getline; x[i] = $1 + 2 * $2 + 3 * $3 } }
  file == 2 && /^[ \t]*SolAtVertices[ \t]*$/ { getline m; getline; for (i = 1; i <= m; ++i) { getline; d = $1 - x[i]; if (d < 0) d = -d; if (d > worst) worst = d } count = m }
  END { if (count != n || worst > 1e-12) { print "count " count " of " n ", worst error " worst; exit 1 } }' \
  carried.mesh carried-u.sol || fail "adapt --field: the carried linear field is not exact"
run adapt-field-alone 2 "$ar3" adapt cube.mesh --ugawg linear -o carried2.mesh --field u.sol

section "metric and interpolate"
run metric-lp 0 "$ar3" metric cube.mesh u.sol --lp 2 --complexity 500 --hmax 0.5 -o u-metric.sol
expect_in metric-lp "complexity"
run metric-neither 2 "$ar3" metric cube.mesh u.sol --lp 2 -o u-metric2.sol
run metric-both 2 "$ar3" metric cube.mesh u.sol --lp 2 --complexity 500 --error 0.1 -o u-metric2.sol
run metric-over-input 1 "$ar3" metric cube.mesh u.sol --lp 2 --complexity 500 -o u.sol
[[ -e u-metric2.sol ]] && fail "u-metric2.sol was written by a refused run"
run adapt-lp 0 "$ar3" adapt cube.mesh --metric u-metric.sol -o lp.mesh --max-passes 3
run interpolate 0 "$ar3" interpolate cube.mesh u.sol carried.mesh -o interpolated-u.sol
expect_in interpolate "0 outside the old mesh"
# u is linear: interpolation on the adapted mesh is exact.
awk 'FNR == 1 { file++ }
  file == 1 && /^[ \t]*Vertices[ \t]*$/ { getline n; for (i = 1; i <= n; ++i) { getline; x[i] = $1 + 2 * $2 + 3 * $3 } }
  file == 2 && /^[ \t]*SolAtVertices[ \t]*$/ { getline m; getline; for (i = 1; i <= m; ++i) { getline; d = $1 - x[i]; if (d < 0) d = -d; if (d > worst) worst = d } count = m }
  END { if (count != n || worst > 1e-12) { print "count " count " of " n ", worst error " worst; exit 1 } }' \
  carried.mesh interpolated-u.sol || fail "interpolate: the linear field is not reproduced"

section "loop and error"
run loop 0 "$ar3" loop cube.mesh --field tanh-plane --lp 2 --complexity 300 --cycles 2 -o loop.mesh --json loop.json \
  --metric-output loop-metric.sol
expect_in loop "L2_error"
expect_in loop "wrote loop.mesh and loop.sol (field tanh-plane)"
[[ -s loop.mesh && -s loop.sol && -s loop-metric.sol && -s loop.json ]] || fail "loop: an output is missing"
grep -q '"l2_error"' loop.json || fail "loop: no l2_error in loop.json"
[[ $(grep -c '"cycle":' loop.json) -eq 2 ]] || fail "loop: loop.json does not hold 2 cycles"
run check-loop 0 "$ar3" check loop.mesh
# The field written beside the mesh is the field at its vertices (to the
# 17 digits of the file).
run error-solution 0 "$ar3" error loop.mesh --field tanh-plane --solution loop.sol --json error.json
expect_in error-solution "interpolation error of the mesh: L2"
difference=$(sed -n 's/.*"solution_vertex_difference": \([^,}]*\).*/\1/p' error.json)
awk -v d="$difference" 'BEGIN { exit !(d != "" && d + 0 <= 1e-12) }' ||
  fail "loop: the field in loop.sol differs from the exact field by $difference"
# The L2 error ar3 error measures is the one the loop reported for its last cycle.
l2_loop=$(grep -o '"l2_error": [^,]*' loop.json | tail -n 1 | cut -d' ' -f2)
l2_error=$(sed -n 's/.*"l2_error": \([^,}]*\).*/\1/p' error.json)
awk -v a="$l2_loop" -v b="$l2_error" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0 && d <= 1e-9 * a) }' ||
  fail "loop reported L2 error $l2_loop, ar3 error measures $l2_error"
run loop-vtu 0 "$ar3" loop cube.mesh --field spherical-shock --complexity 200 --cycles 1 --uniform -o loop.vtu --quiet
grep -aq 'Name="spherical-shock"' loop.vtu || fail "loop: loop.vtu has no point data spherical-shock (the field)"
run loop-p-below-1 1 "$ar3" loop cube.mesh --field quadratic --lp 0.5 --complexity 100 -o bad.mesh
expect_in loop-p-below-1 "p must be >= 1"
run loop-negative-complexity 1 "$ar3" loop cube.mesh --field quadratic --complexity -3 -o bad.mesh
expect_in loop-negative-complexity "complexity must be a positive number"
run loop-uniform-error 1 "$ar3" loop cube.mesh --field quadratic --error 0.01 --uniform -o bad.mesh
expect_in loop-uniform-error "uniform mesh needs a target complexity"
run loop-unknown-field 2 "$ar3" loop cube.mesh --field vortex --complexity 100 -o bad.mesh
expect_in loop-unknown-field "unknown analytic field 'vortex'"
run loop-no-field 2 "$ar3" loop cube.mesh --complexity 100 -o bad.mesh
expect_in loop-no-field "missing --field NAME"
run loop-both 2 "$ar3" loop cube.mesh --field quadratic --complexity 100 --error 0.1 -o bad.mesh
run loop-bad-interpolation 2 "$ar3" loop cube.mesh --field quadratic --complexity 100 --metric-interpolation nearest -o bad.mesh
expect_in loop-bad-interpolation "expected background or neighbours"
run loop-over-input 1 "$ar3" loop cube.mesh --field quadratic --complexity 100 -o cube.mesh
[[ -e bad.mesh || -e bad.sol ]] && fail "a refused loop run wrote bad.mesh or bad.sol"
cmp -s cube.mesh "$source_dir/data/cube-linear-00.mesh" || fail "loop changed its input"
run error-wrong-size 1 "$ar3" error loop.mesh --field tanh-plane --solution u.sol
expect_in error-wrong-size "u.sol"

section "sizes that cannot fit: refused before any work"
run too-many-elements 1 "$ar3" adapt cube.mesh --hmax 1e-4 -o bad.mesh
expect_in too-many-elements "more than --max-elements"
[[ -e bad.mesh ]] && fail "a refused run wrote bad.mesh"

fi  # core

if in_part surfaces; then
section "surfaces: --geometry, --hausd, --nosurf, ar3 distance"
run cc-geometry 0 "$ar3" adapt cc.mesh --hmax 0.12 --max-passes 4 --geometry cc.geometry -o cc-geo.mesh
expect_in cc-geometry "geometry: cc.geometry (patch 5 cylinder)"
expect_in cc-geometry "vertices moved onto it"
run cc-geometry-check 0 "$ar3" check cc-geo.mesh
run cc-geometry-distance 0 "$ar3" distance cc-geo.mesh --geometry cc.geometry --json cc-geo-distance.json
d=$(largest_vertex_distance cc-geometry-distance.log)
awk -v d="$d" 'BEGIN { exit !(d != "" && d + 0 <= 1e-12) }' || fail "--geometry: a patch-5 vertex is $d from the cylinder"
grep -q '"patch": 5' cc-geo-distance.json || fail "ar3 distance --json: no patch 5 in cc-geo-distance.json"
# All seven patch ids are still there (Medit triangle refs are the last column).
ids=$(awk '/^Triangles/ { n = -1; next } n == -1 { n = $1; next } n > 0 { print $4; if (--n == 0) exit }' cc-geo.mesh | sort -un | tr '\n' ' ')
[[ "$ids" == "1 2 3 4 5 6 7 " ]] || fail "--geometry: patch ids after adapt are '$ids', expected 1 to 7"
# Without a geometry the points go on the discrete surface: vertices stay close to the cylinder.
run cc-discrete 0 "$ar3" adapt cc.mesh --hmax 0.12 --max-passes 4 -o cc-disc.mesh --quiet
run cc-discrete-check 0 "$ar3" check cc-disc.mesh
run cc-discrete-distance 0 "$ar3" distance cc-disc.mesh --geometry cc.geometry
d=$(largest_vertex_distance cc-discrete-distance.log)
awk -v d="$d" 'BEGIN { exit !(d != "" && d + 0 <= 2e-2) }' || fail "discrete surface: a patch-5 vertex is $d from the cylinder"
# The surface metric alone (as mmg3d -hausd): the deviation falls below the input's.
run cc-hausd 0 "$ar3" adapt cc.mesh --hausd 0.002 --max-passes 4 --geometry cc.geometry --quadric-fit -o cc-hausd.mesh
expect_in cc-hausd "surface metric: Hausdorff tolerance 0.002"
run cc-hausd-distance 0 "$ar3" distance cc-hausd.mesh --geometry cc.geometry
c_in=$(sed -n 's/^total.*centroids \([^ ]*\) .*/\1/p' cc-geometry-distance.log)
c=$(sed -n 's/^total.*centroids \([^ ]*\) .*/\1/p' cc-hausd-distance.log)
awk -v c="$c" 'BEGIN { exit !(c != "" && c + 0 <= 0.002) }' || fail "--hausd 0.002: a centroid is $c from the cylinder"
run cc-hausd-input 0 "$ar3" adapt cc.mesh --hausd input --max-passes 3 -o cc-hausd-input.mesh --quiet
# The exact curvature of the analytic cylinder instead of the quadric fit: within ε too.
run cc-hausd-exact 0 "$ar3" adapt cc.mesh --hausd 0.002 --max-passes 4 --geometry cc.geometry --exact-curvature -o cc-hausd-exact.mesh
expect_in cc-hausd-exact "surface metric: principal curvatures of the geometry"
run cc-hausd-exact-distance 0 "$ar3" distance cc-hausd-exact.mesh --geometry cc.geometry
c=$(sed -n 's/^total.*centroids \([^ ]*\) .*/\1/p' cc-hausd-exact-distance.log)
awk -v c="$c" 'BEGIN { exit !(c != "" && c + 0 <= 0.002) }' || fail "--hausd 0.002 --exact-curvature: a centroid is $c from the cylinder"
run exact-needs-hausd 2 "$ar3" adapt cc.mesh --geometry cc.geometry --exact-curvature -o bad.mesh
expect_in exact-needs-hausd "--exact-curvature is the curvature of the surface metric: it needs --hausd"
run exact-needs-geometry 2 "$ar3" adapt cc.mesh --hausd 0.01 --exact-curvature -o bad.mesh
expect_in exact-needs-geometry "--exact-curvature needs a --geometry"
# --nosurf: the boundary triangles are those of the input.
run cc-nosurf 0 "$ar3" adapt cc.mesh --hmax 0.12 --max-passes 3 --nosurf -o cc-nosurf.mesh
expect_in cc-nosurf "boundary kept as it is (--nosurf)"
run cc-nosurf-in 0 "$ar3" distance cc.mesh --geometry cc.geometry
run cc-nosurf-out 0 "$ar3" distance cc-nosurf.mesh --geometry cc.geometry
[[ "$(grep '^total' cc-nosurf-in.log)" == "$(grep '^total' cc-nosurf-out.log)" ]] ||
  fail "--nosurf changed the boundary: $(grep '^total' cc-nosurf-out.log)"
# Errors: with the file and line.
printf 'patch 5 cylinder 0 0 0  0 0 1  0.5\npatch 9 sphere 0 0 0 1\n' > missing.geometry
run geometry-missing-patch 1 "$ar3" adapt cc.mesh --hmax 0.2 --geometry missing.geometry -o bad.mesh
expect_in geometry-missing-patch "missing.geometry:2: patch 9 (sphere) is not a boundary patch of the mesh"
printf '\npatch 5 ellipsoid 0 0 0 1 2 3\n' > unknown.geometry
run geometry-unknown-type 1 "$ar3" adapt cc.mesh --hmax 0.2 --geometry unknown.geometry -o bad.mesh
expect_in geometry-unknown-type "unknown.geometry:2: unknown surface type 'ellipsoid'"
run hausd-negative 2 "$ar3" adapt cc.mesh --hausd -1 -o bad.mesh
expect_in hausd-negative "--hausd: expected a positive number or 'input'"
run angle-bad 2 "$ar3" adapt cc.mesh --angle 200 -o bad.mesh
expect_in angle-bad "--angle: expected a dihedral angle in degrees in (0, 180)"
run nosurf-geometry 2 "$ar3" adapt cc.mesh --nosurf --geometry cc.geometry -o bad.mesh
run distance-no-geometry 2 "$ar3" distance cc.mesh
expect_in distance-no-geometry "missing --geometry FILE"
[[ -e bad.mesh ]] && fail "a refused adapt run wrote bad.mesh"
cmp -s cc.mesh "$source_dir/data/cube-cylinder.mesh" || fail "adapt changed its input cc.mesh"

fi  # surfaces

if in_part cad; then
section "CAD models: --geometry MODEL.step (OpenCASCADE, doc/cad.md)"
cp "$source_dir/data/cube-cylinder.step" "$source_dir/data/cone-cone.step" "$source_dir/data/cone-cone.meshb" .
"$ar3" distance cc.mesh --geometry cube-cylinder.step >cad-probe.log 2>&1
if grep -qF "built without OpenCASCADE" cad-probe.log; then
  echo "ar3 was built without OpenCASCADE (AR3_WITH_OCCT=OFF): CAD cases skipped, only the refusal checked"
  run cad-without-occt 1 "$ar3" adapt cc.mesh --hmax 0.2 --geometry cube-cylinder.step -o bad.mesh
  expect_in cad-without-occt "cube-cylinder.step: a CAD model (.step), but this program was built without OpenCASCADE"
else
  # The association, by distance: patch k -> face k, ridges -> edges, corners -> vertices.
  run cad-distance-input 0 "$ar3" distance cc.mesh --geometry cube-cylinder.step
  expect_in cad-distance-input "patch 5 -> face 5 (cylinder), 112 vertices"
  expect_in cad-distance-input "ridge 2|5 -> edge 5 (circle)"
  expect_in cad-distance-input "10 corners -> CAD vertices"
  # Cone-cone from its 17-vertex tessellation, uniform h = 0.2, one cycle:
  # valid, every boundary vertex on its face, the association side file.
  run cad-cone 0 "$ar3" adapt cone-cone.meshb --hmax 0.2 --geometry cone-cone.step -o cone.mesh --cad-association cone.cad
  expect_in cad-cone "patch 3 -> face 3 (cone)"
  run cad-cone-check 0 "$ar3" check cone.mesh
  run cad-cone-distance 0 "$ar3" distance cone.mesh --geometry cone-cone.step
  d=$(largest_vertex_distance cad-cone-distance.log)
  awk -v d="$d" 'BEGIN { exit !(d != "" && d + 0 <= 1e-9) }' || fail "cone-cone: a boundary vertex is $d from its CAD face"
  head -n 2 cone.cad | grep -qx "ar3-cad-association 1" || fail "cone.cad: no 'ar3-cad-association 1' header"
  [[ $(grep -cE '^[0-9]+ vertex ' cone.cad) -eq 6 ]] || fail "cone.cad: expected the 6 CAD vertices, got $(grep -cE '^[0-9]+ vertex ' cone.cad)"
  # The CAD curvature for the surface metric.
  run cad-curvature 0 "$ar3" adapt cc.mesh --hmax 0.25 --hausd 0.01 --max-passes 4 --geometry cube-cylinder.step --cad-curvature -o cc-cadk.mesh
  expect_in cad-curvature "principal curvatures of the geometry"
  # Refusals: a model of another shape names the patches that found no face;
  # an unreadable file gets OpenCASCADE's reason; options need a CAD model.
  run cad-mismatch 1 "$ar3" adapt cc.mesh --hmax 0.2 --geometry cone-cone.step -o bad.mesh
  expect_in cad-mismatch "cone-cone.step: the CAD model does not match the mesh's boundary"
  expect_in cad-mismatch "patch 5 (112 vertices) found no CAD face within"
  printf 'ISO-10303-21;\nHEADER;\nthis is not STEP\n' > broken.step
  run cad-unreadable 1 "$ar3" adapt cc.mesh --hmax 0.2 --geometry broken.step -o bad.mesh
  expect_in cad-unreadable "broken.step: OpenCASCADE could not read it as STEP"
  expect_in cad-unreadable "StepFile"
  run cad-curvature-needs-hausd 2 "$ar3" adapt cc.mesh --hmax 0.2 --geometry cube-cylinder.step --cad-curvature -o bad.mesh
  run cad-association-needs-cad 2 "$ar3" adapt cc.mesh --hmax 0.2 --geometry cc.geometry --cad-association x.cad -o bad.mesh
  [[ -e bad.mesh ]] && fail "a refused CAD run wrote bad.mesh"
  # A patch over several CAD faces (the six planar sides as patch 9): accepted.
  awk 'BEGIN { t = 0 } /^Triangles/ { t = 1; print; next } t == 1 { print; t = 2; next }
       t == 2 && NF == 4 { if ($4 != 5) $4 = 9; print; next } { t = 0; print }' cc.mesh > cc-merged.mesh
  run cad-multi-face 0 "$ar3" distance cc-merged.mesh --geometry cube-cylinder.step
  expect_in cad-multi-face "patch 9 -> faces 1+2+3+4+6+7"
fi

fi  # cad

if in_part layers; then
section "boundary layers: ar3 layers, ar3 metric --boundary-layer"
cp "$source_dir/data/sphere-in-box.mesh" sib.mesh
# 10 layers, h0 = 1e-5, q = 1.2 on the sphere (patch 7): valid, every layer at every body vertex.
run bl-layers 0 "$ar3" layers sib.mesh --body 7 --h0 1e-5 --growth 1.2 --layers 10 -o sib-layers.mesh --json bl.json
expect_in bl-layers "10 of 10 layers complete at 159 body vertices, 1590 vertices"
expect_in bl-layers "heights within 20 % of h0 q^k: 159 of 159 full columns"
run bl-layers-check 0 "$ar3" check sib-layers.mesh
expect_in bl-layers-check "valid tetrahedral mesh: 2556 vertices"
grep -q '"layers_complete": 10' bl.json || fail "bl.json: no layers_complete 10"
# Every column point is inserted on grad phi; the report-free measure finds the columns.
expect_in bl-layers "column edges within 15 deg of grad phi: 1590 of 1590"
run bl-columns 0 "$ar3" columns sib-layers.mesh --body 7 --h0 1e-5 --growth 1.2 --layers 10 --json columns.json
expect_in bl-columns "159 of 159 body vertices off ridges (0 on ridges left out) with >= 10 cells"
grep -q '"full_columns": 159' columns.json || fail "columns.json: no full_columns 159"
run bl-columns-input 0 "$ar3" columns sib.mesh --body 7 --h0 1e-5 --growth 1.2 --layers 10
expect_in bl-columns-input "0 of 159 body vertices off ridges"
# A box face as the body: at its rim grad phi lies in the side walls; those columns stop and say where.
run bl-rim 0 "$ar3" layers sib.mesh --body 1 --h0 1e-3 --growth 1.2 --layers 3 --method paper -o sib-rim.mesh
expect_in bl-rim "stopped: layer 1 at body vertex"
expect_in bl-rim "cannot be inserted without an invalid tet"
run bl-rim-check 0 "$ar3" check sib-rim.mesh
run bl-rim-prisms 0 "$ar3" layers sib.mesh --body 1 --h0 1e-3 --growth 1.2 --layers 3 -o sib-rim-prisms.mesh
# The prisms method slides the rim columns along the side walls: every column is full.
expect_in bl-rim-prisms "3 of 3 layers complete at 97 body vertices"
expect_in bl-rim-prisms "layer 1: height 0.001, 97 points on the column lines"
expect_in bl-rim-prisms "full columns: 97 of 97"
run bl-rim-prisms-check 0 "$ar3" check sib-rim-prisms.mesh
# The layers written as prisms (a hybrid mesh): Medit Prisms, and through ar3 convert (the prisms read
# back as tets, written as prisms again) Gmsh and VTU wedges. meshio reads the same wedges from each,
# every one of positive volume in Gmsh's order (meshio turns VTK's wedges, whose first triangle is turned
# the other way, to it on reading: the .vtu's VTK order is checked too).
run bl-prisms 0 "$ar3" layers sib.mesh --body 7 --h0 1e-3 --growth 1.2 --layers 3 --prisms -o sib-prisms.mesh
expect_in bl-prisms "3 of 3 layers complete at 159 body vertices"
prisms_in_file() { awk '$1 == "Prisms" { getline; print $1; exit }' "$1"; }
n_prisms=$(prisms_in_file sib-prisms.mesh)
[[ -n $n_prisms && $n_prisms -gt 0 ]] || fail "sib-prisms.mesh: no Prisms section"
expect_in bl-prisms "prisms: $n_prisms,"
run bl-prisms-msh 0 "$ar3" convert sib-prisms.mesh sib-prisms.msh --prisms
run bl-prisms-vtu 0 "$ar3" convert sib-prisms.mesh sib-prisms.vtu --prisms
run bl-prisms-back 0 "$ar3" convert sib-prisms.msh sib-prisms-back.mesh --prisms
[[ $(prisms_in_file sib-prisms-back.mesh) == "$n_prisms" ]] || fail "sib-prisms-back.mesh: not $n_prisms prisms"
run bl-prisms-check 0 "$ar3" check sib-prisms.mesh
if /usr/bin/python3 -c 'import meshio' >/dev/null 2>&1; then
  /usr/bin/python3 - sib-prisms.mesh sib-prisms.msh sib-prisms.vtu >meshio-prisms.log 2>&1 <<'PY' || { cat meshio-prisms.log; fail "meshio: the prisms"; }
import sys
import meshio
import numpy as np
def volume(a, b, c, d):
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0
for path in sys.argv[1:]:
    m = meshio.read(path)
    w = np.concatenate([c.data for c in m.cells if c.type == "wedge"])
    # meshio turns VTK's wedges (first triangle turned away from the second) to Gmsh's order on reading
    p = [m.points[w[:, i]] for i in range(6)]
    v = volume(p[0], p[1], p[2], p[3]) + volume(p[1], p[2], p[3], p[4]) + volume(p[2], p[3], p[4], p[5])
    print(path, len(w), "wedges, smallest volume", v.min())
    assert v.min() > 0.0, path + ": a wedge of non-positive volume"
PY
  for f in sib-prisms.mesh sib-prisms.msh sib-prisms.vtu; do
    grep -qF "$f $n_prisms wedges" meshio-prisms.log || { cat meshio-prisms.log; fail "meshio: not $n_prisms wedges in $f"; }
  done
fi
# ar3 adapt on the hybrid mesh: the prisms read as tets, frozen above, written as prisms again: all kept.
run bl-prisms-adapt 0 "$ar3" adapt sib-prisms.mesh --hmax 0.3 --max-passes 1 --prisms -o sib-prisms-adapted.mesh
expect_in bl-prisms-adapt "cycle 1: $((3 * n_prisms)) boundary-layer tets kept"
[[ $(prisms_in_file sib-prisms-adapted.mesh) == "$n_prisms" ]] || fail "sib-prisms-adapted.mesh: not $n_prisms prisms"
run bl-prisms-adapt-check 0 "$ar3" check sib-prisms-adapted.mesh
run bl-prisms-ugrid 1 "$ar3" layers sib.mesh --body 7 --h0 1e-3 --growth 1.2 --layers 1 --prisms -o bad-bl.ugrid
expect_in bl-prisms-ugrid "bad-bl.ugrid: cannot write prisms to a '.ugrid' file"
run bl-bad-method 2 "$ar3" layers sib.mesh --body 7 --h0 1e-5 --growth 1.2 --method extrude -o bad-bl.mesh
expect_in bl-bad-method "--method: prisms or paper, got 'extrude'"
# The metric route with M_bl evaluated at every point (ar3 adapt --boundary-layer).
run bl-adapt-exact 0 "$ar3" adapt sib.mesh --boundary-layer --body 7 --h0 0.05 --growth 1.3 --layers 2 --hmax 0.3 \
  --max-passes 1 -o sib-blx.mesh
expect_in bl-adapt-exact "boundary-layer metric (eq. 11) on patches 7: h0 0.05, growth 1.3, 2 layers"
run bl-adapt-exact-check 0 "$ar3" check sib-blx.mesh
run bl-adapt-no-bl 2 "$ar3" adapt sib.mesh --body 7 --h0 0.02 --growth 1.3 -o bad-bl.mesh
expect_in bl-adapt-no-bl "--body is an option of --boundary-layer"
run bl-adapt-ugawg 2 "$ar3" adapt sib.mesh --boundary-layer --body 7 --h0 0.02 --growth 1.3 --ugawg linear -o bad-bl.mesh
expect_in bl-adapt-ugawg "--boundary-layer goes with --metric SOL, not --ugawg"
run bl-adapt-bad-id 1 "$ar3" adapt sib.mesh --boundary-layer --body 8 --h0 0.02 --growth 1.3 -o bad-bl.mesh
expect_in bl-adapt-bad-id "body patch 8 is not a boundary patch of the mesh"
# A zoomed cut (ar3 plot --window) of the layers.
run bl-plot-window 0 "$ar3" plot sib-layers.mesh --cut z=0.001 --window 0.4,0.6,-0.1,0.1 -o bl-zoom
grep -q 'clip-path="url(#window)"' bl-zoom-cut.svg || fail "bl-zoom-cut.svg: no clip to the window"
run bl-plot-bad-window 2 "$ar3" plot sib.mesh --window 0.6,0.4,0,1 -o bad-zoom
expect_in bl-plot-bad-window "--window: need U0 < U1 and V0 < V1"
run bl-plot-short-window 2 "$ar3" plot sib.mesh --window 0.4,0.6,0 -o bad-zoom
expect_in bl-plot-short-window "--window: expected U0,U1,V0,V1 (four numbers)"
# Layers thicker than the room above the sphere: the columns stop and say where.
run bl-collide 0 "$ar3" layers sib.mesh --body 7 --h0 0.05 --growth 1.5 --layers 6 -o sib-thick.mesh
expect_in bl-collide "stopped: layer"
expect_in bl-collide "would collide"
# The metric route: eq. 11 at the vertices, then adapt to it.
run bl-metric 0 "$ar3" metric sib.mesh --boundary-layer --body 7 --h0 0.01 --growth 1.3 --layers 5 --hmax 0.3 --hgrad 1.5 -o bl.sol
expect_in bl-metric "boundary-layer metric at 966 vertices"
run bl-adapt 0 "$ar3" adapt sib.mesh --metric bl.sol -o sib-bl.mesh --max-passes 2 -q
run bl-adapt-check 0 "$ar3" check sib-bl.mesh
# Bad input: an unknown body id, h0 <= 0, q < 1, a bad id list, a missing option; nothing written.
run bl-unknown-id 1 "$ar3" layers sib.mesh --body 9 --h0 1e-5 --growth 1.2 -o bad-bl.mesh
expect_in bl-unknown-id "body patch 9 is not a boundary patch of the mesh (patches: 1 2 3 4 5 6 7)"
run bl-h0 1 "$ar3" layers sib.mesh --body 7 --h0 0 --growth 1.2 -o bad-bl.mesh
expect_in bl-h0 "h0 must be a positive number"
run bl-h0-negative 1 "$ar3" metric sib.mesh --boundary-layer --body 7 --h0 -1e-5 --growth 1.2 -o bad-bl.sol
expect_in bl-h0-negative "h0 must be a positive number"
run bl-q 1 "$ar3" layers sib.mesh --body 7 --h0 1e-5 --growth 0.9 -o bad-bl.mesh
expect_in bl-q "the growth ratio q must be >= 1"
run bl-q-metric 1 "$ar3" metric sib.mesh --boundary-layer --body 7 --h0 1e-5 --growth 0.5 -o bad-bl.sol
expect_in bl-q-metric "the growth ratio q must be >= 1"
run bl-ids 1 "$ar3" layers sib.mesh --body 7,x --h0 1e-5 --growth 1.2 -o bad-bl.mesh
expect_in bl-ids "'x' in '7,x' is not a patch id"
run bl-missing 2 "$ar3" layers sib.mesh --body 7 --growth 1.2 -o bad-bl.mesh
expect_in bl-missing "missing --h0"
run bl-metric-no-field 2 "$ar3" metric sib.mesh --lp 2 --complexity 100 -o bad-bl.sol
expect_in bl-metric-no-field "missing FIELD"
[[ -e bad-bl.mesh || -e bad-bl.sol ]] && fail "a refused boundary-layer run wrote its output"
fi  # layers

echo
echo "ar3_test ($part): all passed in $((SECONDS - start)) s"
