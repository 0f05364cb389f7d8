#!/usr/bin/env bash
# Proves that an installed Anisotropic_remeshing_3 can be used the way its
# users will: `cmake --install` of the source tree into a prefix, then a
# separate project that only knows that prefix does
#   find_package(Anisotropic_remeshing_3 REQUIRED)
#   target_link_libraries(... Anisotropic_remeshing_3::Anisotropic_remeshing_3)
# builds a one-tet mesh and prints what it sees, which is checked here.
#
# Usage: bash package_config_test.sh <path-to-ar3 (unused)> <source-dir> <work-dir>
set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 <path-to-ar3> <source-dir> <work-dir>" >&2
  exit 2
fi
source_dir=$(cd "$2" && pwd)
work_dir=$3
[[ -n "$work_dir" && "$work_dir" != / ]] || { echo "refusing work dir '$work_dir'" >&2; exit 2; }
rm -rf "$work_dir"
mkdir -p "$work_dir"
work_dir=$(cd "$work_dir" && pwd)
prefix=$work_dir/prefix
jobs=${JOBS:-2}

fail() {
  echo "package_config_test: FAILED: $*" >&2
  exit 1
}
section() { printf '\n---- %s ----\n' "$*"; }

section "install the library into $prefix"
cmake -S "$source_dir" -B "$work_dir/library-build" \
  -DCMAKE_BUILD_TYPE=Release \
  -DAR3_BUILD_TESTS=OFF -DAR3_BUILD_TOOLS=OFF -DAR3_BUILD_EXAMPLES=OFF -DAR3_BUILD_BENCHMARKS=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix"
cmake --build "$work_dir/library-build"
cmake --install "$work_dir/library-build"

for header in Metric_3.h Tet_mesh_3.h mesh_data.h concepts.h; do
  [[ -f "$prefix/include/Anisotropic_remeshing_3/$header" ]] || fail "$header was not installed"
done
config=$(find "$prefix" -name Anisotropic_remeshing_3Config.cmake -print -quit)
[[ -n "$config" ]] || fail "Anisotropic_remeshing_3Config.cmake was not installed"
for file in Anisotropic_remeshing_3ConfigVersion.cmake Anisotropic_remeshing_3Targets.cmake; do
  [[ -f "$(dirname "$config")/$file" ]] || fail "$file was not installed beside $config"
done

section "write a consumer project in $work_dir/consumer"
mkdir -p "$work_dir/consumer"
cat > "$work_dir/consumer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(ar3_consumer LANGUAGES CXX)
find_package(Anisotropic_remeshing_3 REQUIRED)
# Printed for the script, which checks they come from the install prefix.
message(STATUS "ar3 package dir: ${Anisotropic_remeshing_3_DIR}")
get_target_property(ar3_includes Anisotropic_remeshing_3::Anisotropic_remeshing_3 INTERFACE_INCLUDE_DIRECTORIES)
message(STATUS "ar3 include dirs: ${ar3_includes}")
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3)
CMAKE
cat > "$work_dir/consumer/main.cpp" <<'CPP'
// A user's program: one tetrahedron, no boundary triangles given.
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/statistics.h>

#include <iostream>

int main() {
  using namespace Anisotropic_remeshing_3;
  Mesh_data data;
  data.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  data.tetrahedra = {{0, 1, 2, 3}};
  data.tetrahedron_refs = {1};
  const Tet_mesh_3 mesh(data);

  int boundary_faces = 0, corners = 0;
  for (int i = 0; i < 4; ++i) boundary_faces += mesh.is_boundary_face(0, i) ? 1 : 0;
  for (Index v = 0; v < 4; ++v) corners += mesh.vertex_class(v) == Vertex_class::corner ? 1 : 0;
  const double length = Metric_3::isotropic(0.5).length(mesh.point(1) - mesh.point(0));
  std::cout << "vertices " << mesh.number_of_vertices() << ", tets " << mesh.number_of_tets()
            << ", boundary faces " << boundary_faces << ", corners " << corners << ", feature edges "
            << mesh.feature_edges().size() << ", edge length " << length << "\n";
  // The reports are nlohmann-json values: the package brings that dependency.
  const nlohmann::ordered_json stats = compute_statistics(data, std::vector<Metric_3>(4, Metric_3()));
  std::cout << "statistics: tetrahedra " << stats["tetrahedra"] << ", edges " << stats["edges"] << "\n";
}
CPP

section "configure and build the consumer with CMAKE_PREFIX_PATH=$prefix"
configure_log=$work_dir/consumer-configure.log
if ! cmake -S "$work_dir/consumer" -B "$work_dir/consumer-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$configure_log" 2>&1; then
  cat "$configure_log"
  fail "find_package(Anisotropic_remeshing_3) failed"
fi
cat "$configure_log"
grep -q -- "-- ar3 package dir: $prefix/" "$configure_log" || fail "the package was not found in $prefix"
grep -q -- "-- ar3 include dirs: $prefix/include" "$configure_log" ||
  fail "the imported target does not point at $prefix/include"
cmake --build "$work_dir/consumer-build" -j "$jobs"

section "run the consumer"
output=$("$work_dir/consumer-build/consumer")
echo "$output"
expected="vertices 4, tets 1, boundary faces 4, corners 4, feature edges 6, edge length 2
statistics: tetrahedra 1, edges 6"
[[ "$output" == "$expected" ]] || fail "consumer printed '$output', expected '$expected'"
echo "package_config_test: OK"
