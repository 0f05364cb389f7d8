# Sourced by the benchmark scripts (from the repository root):
#   ar3_binary        sets $ar3 to $AR3 or build/tools/ar3, building it
#                     (Release, in build/) when it is missing;
#   make_work_dir     sets $work to a fresh temporary folder, removed on exit.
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
