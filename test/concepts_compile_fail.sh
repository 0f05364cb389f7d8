#!/usr/bin/env bash
# A call of adapt() with a mesh type that misses one requirement of
# Remeshable_mesh_3 must not compile, and the first line of the compiler's
# output that contains "error" must name the concept.
#
#   bash concepts_compile_fail.sh CXX SOURCE_DIR WORK_DIR [-I DIR]...
#
# Registered by test/CMakeLists.txt with the project's compiler and include
# directories (not by the *_test.sh loop, whose arguments are different).
set -u
cxx=$1 src=$2 work=$3
shift 3
mkdir -p "$work"
cat >"$work/broken_mesh.cpp" <<'CPP'
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
namespace ar3 = Anisotropic_remeshing_3;
// Everything of the default mesh but one requirement: remove_tet.
struct Broken_mesh : ar3::Tet_mesh_3 {
  void remove_tet(ar3::Index) = delete;
};
int main() {
  Broken_mesh mesh;
  ar3::adapt(mesh, ar3::Analytic_metric_field(ar3::ugawg::linear));
}
CPP
# The control: the same program with the real mesh type compiles.
sed 's/Broken_mesh mesh;/ar3::Tet_mesh_3 mesh;/' "$work/broken_mesh.cpp" >"$work/good_mesh.cpp"
if ! "$cxx" -std=c++20 -fsyntax-only -I"$src/include" "$@" "$work/good_mesh.cpp" >"$work/good.log" 2>&1; then
  echo "FAIL: the control program (Tet_mesh_3) does not compile:"; head -20 "$work/good.log"; exit 1
fi
if "$cxx" -std=c++20 -fsyntax-only -I"$src/include" "$@" "$work/broken_mesh.cpp" >"$work/broken.log" 2>&1; then
  echo "FAIL: a mesh type without remove_tet compiled"; exit 1
fi
first=$(grep -m1 'error' "$work/broken.log")
echo "first error line: $first"
if [[ $first != *Remeshable_mesh_3* ]]; then
  echo "FAIL: the first error line does not name Remeshable_mesh_3"; head -30 "$work/broken.log"; exit 1
fi
if ! grep -q 'remove_tet' "$work/broken.log"; then
  echo "FAIL: the diagnostics do not name the missing requirement (remove_tet)"; exit 1
fi
echo "ok: compilation fails, naming Remeshable_mesh_3 and the missing requirement"
