# Sourced by the benchmark scripts (from the repository root):
#   ar3_binary        sets $ar3 to $AR3 or build/tools/ar3, building it
#                     (Release, in build/) when it is missing;
#   make_work_dir     sets $work to a fresh temporary folder, removed on exit;
#   named_hemisphere_cylinder DATA OUT.msh
#                     writes DATA/hsc-gmsh-26.msh with its physical surfaces named.
ar3_binary() {
  ar3=${AR3:-build/tools/ar3}
  if [[ ! -x $ar3 ]]; then
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build --target ar3 -j "$(nproc)"
  fi
}
make_work_dir() {
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}
# The UGAWG hemisphere-cylinder's physical surfaces 1-5 have no names: name
# them after their CAD faces (found from the triangles' positions: r = 100,
# y = 0, x = 10, cylinder r = 0.5, nose sphere) in a $PhysicalNames section of
# a copy.
named_hemisphere_cylinder() {
  sed '/^\$EndMeshFormat/a $PhysicalNames\n5\n2 1 "farfield"\n2 2 "symmetry"\n2 3 "outflow"\n2 4 "body_cylinder"\n2 5 "body_nose"\n$EndPhysicalNames' \
    "$1/hsc-gmsh-26.msh" > "$2"
}
