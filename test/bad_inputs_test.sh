#!/usr/bin/env bash
# The table of bad inputs (issue 8, "Robustness"): every way a user can hand
# ar3 a broken file or a bad command line, each run through the ar3 command
# that meets it. Run by CTest as
#   bash test/bad_inputs_test.sh <path-to-ar3> <source-dir> <work-dir>
# For every case it asserts that ar3
#   - exits with a non-zero status below 128 (an error, not a crash or signal),
#   - writes a non-empty message on standard error that matches the case's
#     pattern: the file named and, where there is one, the line, byte or entity,
#   - leaves every input byte for byte as it was (sha256 of every file in in/),
#   - leaves no output and no temporary file (*.tmp.*) behind.
# It writes the table (input, command, exit status, first line of the
# message) to <work-dir>/bad_inputs.md; doc/robustness.md holds a copy.
# The inputs are made here (in <work-dir>/in/), from a one-tetrahedron mesh
# written below and the 64-vertex data/cube-linear-00.mesh.
set -euo pipefail

ar3=${1:?usage: bad_inputs_test.sh AR3 SOURCE_DIR WORK_DIR}
source_dir=$(cd "${2:?}" && pwd)
work=${3:?}
[[ -x "$ar3" ]] || { echo "bad_inputs_test: ar3 not built ($ar3)" >&2; exit 1; }
ar3=$(cd "$(dirname "$ar3")" && pwd)/$(basename "$ar3")

rm -rf "$work"
mkdir -p "$work/in" "$work/out" "$work/log"
cd "$work"

# ---- inputs ----------------------------------------------------------------------

# One positive tetrahedron with its 4 boundary triangles: valid.
tet_head='MeshVersionFormatted 2

Dimension 3

Vertices
4
0 0 0 0
1 0 0 0
0 1 0 0
0 0 1 0
'
tet_triangles='
Triangles
4
1 3 2 1
1 2 4 2
1 4 3 3
2 3 4 4
'
tet_tets='
Tetrahedra
1
1 2 3 4 1
'
printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" > in/tet.mesh
cp "$source_dir/data/cube-linear-00.mesh" in/cube.mesh
"$ar3" convert in/tet.mesh in/tet.meshb > /dev/null
"$ar3" convert in/tet.mesh in/tet.msh > /dev/null
"$ar3" convert in/tet.mesh in/tet-binary.msh --gmsh-binary > /dev/null

mesh() { printf '%s\n' "$@" > "in/$name"; }  # the lines of in/$name

name=empty.mesh; : > in/$name
name=garbage.mesh; mesh 'hello world'
name=truncated.mesh; head -c 60 in/tet.mesh > in/$name
name=no-end.mesh; printf '%s%s%s' "$tet_head" "$tet_triangles" "$tet_tets" > in/$name
name=short-vertices.mesh; printf '%s' "$tet_head" | sed 's/^4$/5/' > in/$name; printf '%s%s\nEnd\n' "$tet_triangles" "$tet_tets" >> in/$name
name=negative-count.mesh; printf '%s%s\nTetrahedra\n-1\nEnd\n' "$tet_head" "$tet_triangles" > in/$name
name=nan.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^1 0 0 0$/1 nan 0 0/' > in/$name
name=inf.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^0 0 1 0$/0 0 inf 0/' > in/$name
name=index-out-of-range.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^1 2 3 4 1$/1 2 3 5 1/' > in/$name
name=index-zero.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^2 3 4 4$/0 3 4 4/' > in/$name
name=dimension-2.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^Dimension 3$/Dimension 2/' > in/$name
name=version-9.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^MeshVersionFormatted 2$/MeshVersionFormatted 9/' > in/$name
name=two-vertices-sections.mesh; printf '%s%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" "$(printf '%s' "$tet_head" | sed -n '/^Vertices/,$p')" > in/$name
name=ref-overflow.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^1 2 3 4 1$/1 2 3 4 99999999999/' > in/$name
name=inverted.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^1 2 3 4 1$/1 3 2 4 1/' > in/$name
name=flat.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^0 0 1 0$/1 1 0 0/' > in/$name
name=repeated-vertex.mesh; printf '%s%s%s\nEnd\n' "$tet_head" "$tet_triangles" "$tet_tets" | sed 's/^1 2 3 4 1$/1 2 3 3 1/' > in/$name
name=duplicate-tets.mesh; printf '%s%s\nTetrahedra\n2\n1 2 3 4 1\n2 3 1 4 1\n\nEnd\n' "$tet_head" "$tet_triangles" > in/$name
name=missing-triangle.mesh; printf '%s\nTriangles\n3\n1 3 2 1\n1 2 4 2\n1 4 3 3\n%s\nEnd\n' "$tet_head" "$tet_tets" > in/$name
name=orphan-triangle.mesh
printf '%s' "$tet_head" | sed 's/^4$/5/' > in/$name
printf '2 2 2 0\n\nTriangles\n5\n1 3 2 1\n1 2 4 2\n1 4 3 3\n2 3 4 4\n1 2 5 5\n%s\nEnd\n' "$tet_tets" >> in/$name
# Two tetrahedra that share only vertex 1: the boundary is pinched there.
name=non-manifold.mesh; mesh 'MeshVersionFormatted 2' 'Dimension 3' 'Vertices' 7 '0 0 0 0' '1 0 0 0' '0 1 0 0' '0 0 1 0' \
  '-1 0 0 0' '0 -1 0 0' '0 0 -1 0' 'Triangles' 8 '1 3 2 1' '1 2 4 1' '1 4 3 1' '2 3 4 1' '1 6 5 1' '1 5 7 1' '1 7 6 1' \
  '6 5 7 1' 'Tetrahedra' 2 '1 2 3 4 1' '1 6 5 7 1' 'End'
name=no-tetrahedra.mesh; printf '%s\nEnd\n' "$tet_head" > in/$name
name=binary-as-ascii.mesh; cp in/tet.meshb in/$name
name=empty.meshb; : > in/$name
name=truncated.meshb; head -c 100 in/tet.meshb > in/$name
name=version-5.meshb; cp in/tet.meshb in/$name; printf '\005' | dd of=in/$name bs=1 seek=4 conv=notrunc status=none
name=bad-endianness.meshb; cp in/tet.meshb in/$name; printf '\007' | dd of=in/$name bs=1 seek=0 conv=notrunc status=none
name=huge-count.meshb; cp in/tet.meshb in/$name
# the vertex count (int32 after the Vertices code and its next position, at byte 20 + 8)
printf '\377\377\377\177' | dd of=in/$name bs=1 seek=28 conv=notrunc status=none
name=version-2.2.msh; mesh '$MeshFormat' '2.2 0 8' '$EndMeshFormat'
name=truncated.msh; head -c 200 in/tet.msh > in/$name
name=undefined-node.msh; sed '/^\$Elements/,/^\$EndElements/s/^5 1 2 3 4 *$/5 1 2 3 44/' in/tet.msh > in/$name
name=truncated-binary.msh; head -c 300 in/tet-binary.msh > in/$name
name=dir.mesh; mkdir in/$name
# UGRID, SU2, VTU (issue 22): written by ar3 from in/tet.mesh, then broken.
"$ar3" convert in/tet.mesh in/tet.ugrid > /dev/null
"$ar3" convert in/tet.mesh in/tet.lb8.ugrid > /dev/null
"$ar3" convert in/tet.mesh in/tet.su2 > /dev/null
"$ar3" convert in/tet.mesh in/tet-raw.vtu --vtu-tets-only > /dev/null
"$ar3" convert in/tet.mesh in/tet-ascii.vtu --vtu-ascii > /dev/null
name=truncated.ugrid; head -c 60 in/tet.ugrid > in/$name
name=prisms.ugrid; sed '1s/.*/4 4 0 1 0 1 0/' in/tet.ugrid > in/$name
name=index.ugrid; sed '$s/.*/1 2 3 5/' in/tet.ugrid > in/$name
name=swapped.b8.ugrid; cp in/tet.lb8.ugrid in/$name
name=truncated.lb8.ugrid; head -c 100 in/tet.lb8.ugrid > in/$name
name=named.ugrid; cp in/tet.ugrid in/$name; printf '2\n1 4000 wall\n' > in/named.mapbc
name=nan.su2; sed 's/^1 0 0 1$/1 nan 0 1/' in/tet.su2 > in/$name
name=index.su2; sed 's/^10 0 1 2 3 0$/10 0 1 2 4 0/' in/tet.su2 > in/$name
name=prism.su2; sed 's/^10 0 1 2 3 0$/13 0 1 2 3 0 1/' in/tet.su2 > in/$name
name=no-points.su2; sed '/^NPOIN/,$d' in/tet.su2 > in/$name
name=compressed.vtu; sed 's/<VTKFile /<VTKFile compressor="vtkLZ4DataCompressor" /' in/tet-ascii.vtu > in/$name
name=truncated.vtu; head -c -60 in/tet-raw.vtu > in/$name
name=hexahedron.vtu; sed '/Name="types"/,/DataArray>/s/^10 /12 /' in/tet-ascii.vtu > in/$name
# CGNS (when ar3 is built with it), local parameter files for in/tet.mesh (patches 1-4, no names).
have_cgns=0
if "$ar3" convert in/tet.mesh out/probe.cgns > /dev/null 2>&1; then have_cgns=1; fi
rm -f out/probe.cgns
printf 'hello\n' > in/garbage.cgns
printf '# per patch\nface 1 hmax=0.1\n' > in/keyword.par
printf 'patch 1 hmax=-0.1\n' > in/value.par
printf 'patch wall hmax=0.1\n' > in/unknown-patch.par
printf 'patch 1 hmax=0.5\npatch 1 hmin=0.1\n' > in/twice.par
printf 'patch 2 hausd=0.01\n' > in/hausd.par
printf 'patch 1 hmax=0.5\n' > in/good.par

# Solutions at the 64 vertices of in/cube.mesh.
sol() {  # sol NAME TYPE COUNT VALUE...: COUNT lines of the given values
  local file=$1 type=$2 count=$3; shift 3
  { printf 'MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n%s\n1 %s\n' "$count" "$type"
    for ((i = 0; i < count; ++i)); do echo "$*"; done
    printf '\nEnd\n'; } > "in/$file"
}
sol good.sol 3 64 100 0 100 0 0 100
sol wrong-count.sol 3 63 100 0 100 0 0 100
sol negative-size.sol 1 64 -0.1
sol zero-size.sol 1 64 0
sol not-spd.sol 3 64 100 0 -100 0 0 100
sol nan.sol 3 64 100 0 nan 0 0 100
sol bad-type.sol 7 64 1
sol truncated.sol 3 64 100 0 100 0 0 100; head -c 300 in/truncated.sol > in/truncated.tmp_ && mv in/truncated.tmp_ in/truncated.sol
# A binary solution of 4 scalar sizes, version 2 (80 bytes), then cut.
printf '\001\000\000\000\002\000\000\000\003\000\000\000\024\000\000\000\003\000\000\000\076\000\000\000\110\000\000\000\004\000\000\000\001\000\000\000\001\000\000\000' > in/truncated.solb
printf '\000\000\000\000\000\000\360\077' >> in/truncated.solb
head -c 50 in/truncated.solb > in/truncated.solb_ && mv in/truncated.solb_ in/truncated.solb
: > in/field.sol

# ---- the cases -------------------------------------------------------------------

checksums() { (cd in && find . -print | LC_ALL=C sort && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum); }

failures=0
cases=0
table="| input | command | exit | first line of the message (standard error) |
| --- | --- | --- | --- |"

# bad FILE PATTERN -- ARGS...: runs `ar3 ARGS` in the work folder. Standard
# error must name FILE (the file at fault, when it is a path: in/..., out/...)
# and match PATTERN (an extended regular expression, on one of its lines:
# the line, byte or entity).
bad() {
  local input=$1 pattern=$2
  shift 3
  cases=$((cases + 1))
  local id=case$cases
  local before after status=0
  before=$(checksums)
  "$ar3" "$@" > "log/$id.out" 2> "log/$id.err" || status=$?
  after=$(checksums)
  local problems=()
  [[ $status -ne 0 ]] || problems+=("exit status 0")
  [[ $status -lt 128 ]] || problems+=("exit status $status: killed by a signal (crash?)")
  [[ -s "log/$id.err" ]] || problems+=("nothing on standard error")
  # In the sanitizer build a finding exits 1 like an error: look for the report.
  ! grep -Eq 'Sanitizer|runtime error:' "log/$id.err" || problems+=("a sanitizer report")
  grep -Eq -- "$pattern" "log/$id.err" || problems+=("standard error does not match /$pattern/")
  if [[ "$input" == */* ]]; then
    grep -Fq -- "$input" "log/$id.err" || problems+=("standard error does not name $input")
  fi
  [[ "$before" == "$after" ]] || problems+=("the inputs in in/ changed")
  local left
  left=$(find out -mindepth 1 | head -n 5)
  [[ -z "$left" ]] || problems+=("left in out/: $left")
  left=$(find . -name '*.tmp.*' | head -n 5)
  [[ -z "$left" ]] || problems+=("temporary files left: $left")
  local first where
  first=$(head -n 1 "log/$id.err" | sed 's/|/\\|/g')
  # The line that names the place (line, byte, entity), when it is not the first.
  where=$(grep -Em 1 -- "$pattern" "log/$id.err" | sed 's/^ *//; s/|/\\|/g' || true)
  [[ "$where" != "$(head -n 1 "log/$id.err" | sed 's/^ *//; s/|/\\|/g')" ]] || where=""
  table+=$'\n'"| \`$input\` | \`ar3 $*\` | $status | $first${where:+ … $where} |"
  if [[ ${#problems[@]} -ne 0 ]]; then
    failures=$((failures + 1))
    echo "FAIL $id: ar3 $*" >&2
    printf '  %s\n' "${problems[@]}" >&2
    sed 's/^/  stderr: /' "log/$id.err" | head -n 5 >&2
  else
    echo "ok   $id: ar3 $* -> $status: $first"
  fi
  rm -rf out && mkdir out
}

# Malformed Medit ASCII meshes: the reader names the file and the line.
bad in/empty.mesh           'in/empty\.mesh:1: the file is empty'             -- check in/empty.mesh
bad in/garbage.mesh         'in/garbage\.mesh:1: .*not a Medit .*hello'                      -- check in/garbage.mesh
bad in/truncated.mesh       'in/truncated\.mesh:[0-9]+: .*vertex 2 of 4'       -- check in/truncated.mesh
bad in/no-end.mesh          'in/no-end\.mesh:[0-9]+: .*misses End'             -- stats in/no-end.mesh
bad in/short-vertices.mesh  'in/short-vertices\.mesh:[0-9]+: vertex 5 of 5'    -- check in/short-vertices.mesh
bad in/negative-count.mesh  'in/negative-count\.mesh:[0-9]+: .*non-negative'   -- check in/negative-count.mesh
bad in/nan.mesh             'in/nan\.mesh:8: vertex 2: the y coordinate is not a finite' -- adapt in/nan.mesh -o out/x.mesh
bad in/inf.mesh             'in/inf\.mesh:10: vertex 4: the z coordinate'       -- stats in/inf.mesh
bad in/index-out-of-range.mesh 'in/index-out-of-range\.mesh:[0-9]+: tetrahedron 1: vertex index 5 is out of range' -- check in/index-out-of-range.mesh
bad in/index-zero.mesh      'in/index-zero\.mesh:[0-9]+: triangle 4: vertex index 0' -- check in/index-zero.mesh
bad in/dimension-2.mesh     'in/dimension-2\.mesh:3: Dimension 2 is not supported' -- check in/dimension-2.mesh
bad in/version-9.mesh       'in/version-9\.mesh:1: unsupported MeshVersionFormatted 9' -- check in/version-9.mesh
bad in/two-vertices-sections.mesh 'in/two-vertices-sections\.mesh:[0-9]+: a second Vertices section' -- check in/two-vertices-sections.mesh
bad in/ref-overflow.mesh    'in/ref-overflow\.mesh:[0-9]+: tetrahedron 1: reference 99999999999' -- check in/ref-overflow.mesh
bad in/binary-as-ascii.mesh 'in/binary-as-ascii\.mesh:1: this looks like a binary Medit file' -- check in/binary-as-ascii.mesh
# Well-formed files of invalid meshes: refused by the validation of adapt, entity by entity.
bad in/inverted.mesh        'tetrahedron 1 \(vertices 1 3 2 4\): not positively oriented' -- adapt in/inverted.mesh -o out/x.mesh
bad in/flat.mesh            'tetrahedron 1 .*orientation ZERO'                        -- adapt in/flat.mesh --ugawg linear -o out/x.meshb
bad in/repeated-vertex.mesh 'tetrahedron 1 .*vertex 3 appears twice'               -- adapt in/repeated-vertex.mesh -o out/x.mesh
bad in/duplicate-tets.mesh  'tetrahedron 2 .*same vertices as tetrahedron 1'                -- adapt in/duplicate-tets.mesh -o out/x.mesh
bad in/missing-triangle.mesh 'face \(vertices 2 3 4\) of tetrahedron 1 .*not a boundary triangle'             -- adapt in/missing-triangle.mesh -o out/x.mesh
bad in/orphan-triangle.mesh 'triangle 5 .*not a face of any tetrahedron'               -- adapt in/orphan-triangle.mesh -o out/x.mesh
bad in/non-manifold.mesh    'vertex 1: the outer boundary faces around it form 2 separate fans'                  -- adapt in/non-manifold.mesh -o out/x.mesh
bad in/no-tetrahedra.mesh   'the mesh has no tetrahedra'                         -- adapt in/no-tetrahedra.mesh -o out/x.mesh
# Binary Medit meshes: the byte offset.
bad in/empty.meshb          'in/empty\.meshb: byte 0: expected the endianness code' -- check in/empty.meshb
bad in/truncated.meshb      'in/truncated\.meshb: byte [0-9]+: .*truncated'    -- check in/truncated.meshb
bad in/version-5.meshb      'in/version-5\.meshb: byte 4: unsupported binary Medit version 5' -- check in/version-5.meshb
bad in/bad-endianness.meshb 'in/bad-endianness\.meshb: byte 0: expected the endianness code 1' -- stats in/bad-endianness.meshb
bad in/huge-count.meshb     'in/huge-count\.meshb: byte [0-9]+: Vertices: expected 2147483647 entries' -- check in/huge-count.meshb
# Gmsh.
bad in/version-2.2.msh      'in/version-2\.2\.msh:2: unsupported MSH format version' -- check in/version-2.2.msh
bad in/truncated.msh        'in/truncated\.msh:[0-9]+: '                       -- check in/truncated.msh
bad in/undefined-node.msh   'in/undefined-node\.msh:[0-9]+: element 5: node tag 44 is not defined' -- check in/undefined-node.msh
bad in/truncated-binary.msh 'in/truncated-binary\.msh: byte [0-9]+: '          -- adapt in/truncated-binary.msh -o out/x.mesh
# UGRID (with its .mapbc), SU2, VTU.
bad in/truncated.ugrid      'in/truncated\.ugrid:[0-9]+: .*expected'             -- check in/truncated.ugrid
bad in/prisms.ugrid         'in/prisms\.ugrid:1: the header declares 1 prisms: expected 0' -- check in/prisms.ugrid
bad in/index.ugrid          'in/index\.ugrid:[0-9]+: tetrahedron 1: vertex number 5 is out of range' -- adapt in/index.ugrid -o out/x.ugrid
bad in/swapped.b8.ugrid     'in/swapped\.b8\.ugrid: byte 0: .*not big-endian'   -- check in/swapped.b8.ugrid
bad in/truncated.lb8.ugrid  'in/truncated\.lb8\.ugrid: byte 0: .*truncated'      -- stats in/truncated.lb8.ugrid
bad in/named.mapbc          'in/named\.mapbc:[0-9]+: patch 2 of 2: expected its patch id' -- check in/named.ugrid
bad in/x.r8.ugrid           'in/x\.r8\.ugrid: Fortran-record UGRID'              -- check in/x.r8.ugrid
bad in/nan.su2              'in/nan\.su2:[0-9]+: point 1: the y coordinate is not a finite' -- check in/nan.su2
bad in/index.su2            'in/index\.su2:[0-9]+: in the section starting here: element 1: vertex index 4 is out of range' -- check in/index.su2
bad in/prism.su2            'in/prism\.su2:[0-9]+: element 1 of 1: VTK type 13 \(prism\) is not supported' -- convert in/prism.su2 out/x.mesh
bad in/no-points.su2        'in/no-points\.su2:[0-9]+: expected an NPOIN section' -- check in/no-points.su2
bad in/compressed.vtu       'in/compressed\.vtu:[0-9]+: compressed data'          -- check in/compressed.vtu
bad in/truncated.vtu        'in/truncated\.vtu:[0-9]+: .*offset [0-9]+ is past the end of the file .*truncated' -- check in/truncated.vtu
bad in/hexahedron.vtu       'in/hexahedron\.vtu:[0-9]+: cell 1: VTK type 12 is not supported' -- check in/hexahedron.vtu
if [[ $have_cgns == 1 ]]; then
bad in/garbage.cgns         'in/garbage\.cgns: cannot read as CGNS: not a CGNS file' -- check in/garbage.cgns
fi
# Local parameter files (ar3 adapt --local-parameters).
bad in/keyword.par          "in/keyword\.par: line 2: expected 'patch' or 'subdomain'" -- adapt in/tet.mesh --local-parameters in/keyword.par -o out/x.mesh
bad in/value.par            'in/value\.par: line 1: hmax: expected a positive number, got .-0\.1.' -- adapt in/tet.mesh --local-parameters in/value.par -o out/x.mesh
bad in/unknown-patch.par    "in/unknown-patch\.par: line 1: no patch named 'wall' in in/tet\.mesh; its patches: 1, 2, 3, 4" -- adapt in/tet.mesh --local-parameters in/unknown-patch.par -o out/x.mesh
bad in/twice.par            "in/twice\.par: line 2: patch '1' is already given on line 1" -- adapt in/tet.mesh --local-parameters in/twice.par -o out/x.mesh
bad --parts                 '--local-parameters and --parts 2: the local sizes are looked up on the input mesh' -- adapt in/tet.mesh --local-parameters in/good.par --parts 2 -o out/x.mesh
bad in/hausd.par            'in/hausd\.par: hausd is given for some patches: it needs --hausd' -- adapt in/tet.mesh --local-parameters in/hausd.par -o out/x.mesh
bad in/missing.par          'in/missing\.par: cannot open the local parameter file' -- adapt in/tet.mesh --local-parameters in/missing.par -o out/x.mesh
# Solutions (metrics) for in/cube.mesh.
bad in/wrong-count.sol      'in/wrong-count\.sol: the solution has values at 63 vertices but the mesh has 64' -- stats in/cube.mesh --metric in/wrong-count.sol
bad in/negative-size.sol    'in/negative-size\.sol.*vertex 1'                 -- adapt in/cube.mesh --metric in/negative-size.sol -o out/x.mesh
bad in/zero-size.sol        'in/zero-size\.sol.*vertex 1'                     -- stats in/cube.mesh --metric in/zero-size.sol
bad in/not-spd.sol          'in/not-spd\.sol.*vertex 1'                       -- adapt in/cube.mesh --metric in/not-spd.sol -o out/x.mesh
bad in/nan.sol              'in/nan\.sol:[0-9]+: vertex 1, field 1: value is not a finite' -- adapt in/cube.mesh -sol in/nan.sol -out out/x.mesh
bad in/bad-type.sol         'in/bad-type\.sol:[0-9]+: SolAtVertices field 1: unknown field type 7' -- stats in/cube.mesh --metric in/bad-type.sol
bad in/truncated.sol        'in/truncated\.sol:[0-9]+: .*vertex [0-9]+ of 64'  -- adapt in/cube.mesh --metric in/truncated.sol -o out/x.mesh
bad in/truncated.solb       'in/truncated\.solb: byte [0-9]+: .*truncated'    -- stats in/cube.mesh --metric in/truncated.solb
bad in/field.sol            'in/field\.sol:1: the file is empty'             -- metric in/cube.mesh in/field.sol --lp 2 --complexity 100 -o out/m.sol
bad in/cube.mesh            'in/cube\.mesh: .*unknown file extension'          -- stats in/cube.mesh --metric in/cube.mesh
# Command lines and files.
bad frobnicate              "unknown command 'frobnicate'"                   -- frobnicate in/tet.mesh
bad --frobnicate            "unknown option '--frobnicate'"                  -- adapt in/tet.mesh --frobnicate -o out/x.mesh
bad --hgrad                 "option --hgrad: 'abc' is not a number"          -- adapt in/tet.mesh --hgrad abc -o out/x.mesh
bad --hmin                  'hmin = 2.*hmax = 1'                                        -- adapt in/tet.mesh --hmin 2 --hmax 1 -o out/x.mesh
bad --cycles                '--cycles 2 needs'                                        -- adapt in/tet.mesh --metric in/good.sol --cycles 2 -o out/x.mesh
bad in/missing.mesh         'in/missing\.mesh: cannot open: No such file'    -- check in/missing.mesh
bad in/dir.mesh             'in/dir\.mesh: cannot read: this is a folder'    -- adapt in/dir.mesh -o out/x.mesh
bad in/tet.mesh             'in/tet\.mesh.*same file as the input'           -- adapt in/tet.mesh -o in/tet.mesh
bad in/../in/tet.mesh       'same file as the input in/tet\.mesh'            -- adapt in/tet.mesh -o in/../in/tet.mesh
bad ./in/tet.mesh           'same file as the input in/tet\.mesh'            -- convert in/tet.mesh ./in/tet.mesh
bad out/no/such/folder/x.mesh 'cannot write'      -- adapt in/tet.mesh -o out/no/such/folder/x.mesh
bad in/tet.mesh/x.mesh      'cannot write'             -- adapt in/tet.mesh -o in/tet.mesh/x.mesh
bad out/x.stl               'unknown extension'                  -- convert in/tet.mesh out/x.stl
if [[ $(id -u) -ne 0 ]]; then  # root writes into read-only folders anyway
  mkdir -p read-only && chmod 555 read-only
  bad read-only/x.mesh      'cannot'                     -- adapt in/tet.mesh -o read-only/x.mesh
  chmod 755 read-only
fi

printf '%s\n' "$table" > bad_inputs.md
echo
echo "bad_inputs_test: $cases cases, $failures failed; table in $work/bad_inputs.md"
[[ $failures -eq 0 ]]
