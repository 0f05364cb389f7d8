#!/usr/bin/env bash
# Installs the Debian 12 packages that building, testing and running the demo
# need. The list lives here only (.ci/run and scripts/demo.sh call this).
# Idempotent and quick: when every package is already installed, apt is not
# touched at all (no `apt-get update`, no network).
set -euo pipefail

packages=(
  cmake g++ make ninja-build clang  # build tools; clang builds the sanitizer pass (scripts/test.sh)
  clang-format                  # the C++ style (.clang-format; scripts/format.sh --check in CI)
  libclang-rt-14-dev            # clang's libFuzzer and sanitizer runtimes (scripts/fuzz.sh; only recommended by clang)
  llvm-14                       # llvm-symbolizer: file:line in the fuzzers' sanitizer reports
  libcgal-dev                   # exact predicates, Triangulation_3 adapter, AABB trees
  libeigen3-dev                 # 3x3 metric algebra
  libboost-dev libgmp-dev libmpfr-dev  # CGAL's own dependencies (exact number types)
  libtbb-dev                    # parallel passes
  googletest libgtest-dev       # unit tests
  libcli11-dev nlohmann-json3-dev  # ar3's option parsing (CLI11) and JSON reports (nlohmann-json); header-only
  time                          # /usr/bin/time -v: peak memory in benchmark/
  libbenchmark-dev              # benchmark/
  libocct-modeling-algorithms-dev libocct-data-exchange-dev  # OpenCASCADE 7.6: STEP/IGES/BRep CAD geometry (optional, AR3_WITH_OCCT)
  librsvg2-bin                  # rsvg-convert: SVG plots to PNG in the docs and benchmarks
  doxygen                       # the reference manual (scripts/doc.sh, doc/Doxyfile; CI builds it)
  zlib1g-dev                    # zlib-compressed .vtu input (optional, AR3_WITH_ZLIB; io/vtu_reader.h)
  libcgns-dev                   # CGNS meshes (optional, AR3_WITH_CGNS; io/cgns.h)
  libopenmpi-dev openmpi-bin    # ar3-mpi: the partitioned driver on MPI ranks (optional, AR3_WITH_MPI; doc/parallel.md)
  python3-meshio python3-h5py   # the independent check of the format tests (meshio; h5py for its CGNS); skipped when absent
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)
  [[ "$status" == installed ]] || missing+=("$package")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
as_root=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and no sudo: install ${missing[*]} by hand" >&2; exit 1; }
  as_root=(sudo)
fi
"${as_root[@]}" apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
