#!/usr/bin/env bash
# Regenerates the gmsh-made test meshes of data/ from the .geo scripts here:
#   data/sphere-in-box.mesh   (sphere-in-box.geo)
#   data/torus-in-box.mesh    (torus-in-box.geo)
#   data/naca-wing-in-box.mesh (naca-wing-in-box.geo)
#   data/wing-in-box.mesh and its CAD model data/wing-in-box.step (wing-in-box.geo)
# The results are committed: gmsh is not needed to build or test (nor in CI).
#
#   data/gmsh/make.sh [AR3]     AR3: the ar3 program (default: $AR3, else build/tools/ar3)
#
# gmsh writes MSH 4.1 (physical surfaces -> triangle refs, physical volume ->
# tetrahedron refs); `ar3 convert` writes Medit ASCII; `ar3 check` must say valid.
# Made with gmsh 4.8.4 (OpenCASCADE kernel).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
data=$(dirname "$here")
ar3=${1:-${AR3:-$data/../build/tools/ar3}}
command -v gmsh >/dev/null || { echo "make.sh: gmsh is not installed" >&2; exit 1; }
[[ -x $ar3 ]] || { echo "make.sh: $ar3 is not an executable ar3 (pass it as the argument)" >&2; exit 1; }
echo "gmsh $(gmsh --version 2>&1)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for name in sphere-in-box torus-in-box naca-wing-in-box wing-in-box; do
  gmsh -3 "$here/$name.geo" -format msh41 -o "$work/$name.msh" >"$work/$name.log" 2>&1 ||
    { cat "$work/$name.log" >&2; exit 1; }
  "$ar3" convert "$work/$name.msh" "$data/$name.mesh"
  "$ar3" check "$data/$name.mesh"
done
# The wing's model as STEP (OpenCASCADE's writer through gmsh): 9 faces.
gmsh -0 "$here/wing-in-box.geo" -o "$data/wing-in-box.step" >"$work/wing-step.log" 2>&1 ||
  { cat "$work/wing-step.log" >&2; exit 1; }
