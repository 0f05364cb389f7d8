// All the libFuzzer targets in one program: CI compiled 13 programs of one
// source each, every one parsing the readers' headers again (about 160 s of
// the fuzz section at -j2); one source compiles them once.
//
// The target is chosen by the program's name: fuzz/CMakeLists.txt makes
// fuzz_<name> a symbolic link to fuzz_all, so `build-fuzz/fuzz/fuzz_medit_mesh
// CORPUS` fuzzes the .mesh reader as before. AR3_FUZZ_TARGET=<name> chooses
// it for fuzz_all itself. Each target's source (fuzz_<name>.cpp) is unchanged
// and still builds alone (it defines LLVMFuzzerTestOneInput); here each is
// included under its own name.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#define LLVMFuzzerTestOneInput ar3_fuzz_target_medit_mesh
#include "fuzz_medit_mesh.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_medit_meshb
#include "fuzz_medit_meshb.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_medit_sol
#include "fuzz_medit_sol.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_medit_solb
#include "fuzz_medit_solb.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_gmsh_ascii
#include "fuzz_gmsh_ascii.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_gmsh_binary
#include "fuzz_gmsh_binary.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_geometry
#include "fuzz_geometry.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_ugrid_ascii
#include "fuzz_ugrid_ascii.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_ugrid_binary
#include "fuzz_ugrid_binary.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_mapbc
#include "fuzz_mapbc.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_su2
#include "fuzz_su2.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_vtu
#include "fuzz_vtu.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput ar3_fuzz_target_local_parameters
#include "fuzz_local_parameters.cpp"
#undef LLVMFuzzerTestOneInput

namespace {

using Fuzz_target = int (*)(const std::uint8_t*, std::size_t);

struct Named_target {
  const char* name;
  Fuzz_target run;
};

// The same names as AR3_FUZZ_TARGETS in fuzz/CMakeLists.txt.
constexpr Named_target fuzz_targets[] = {
    {"medit_mesh", ar3_fuzz_target_medit_mesh},   {"medit_meshb", ar3_fuzz_target_medit_meshb},
    {"medit_sol", ar3_fuzz_target_medit_sol},     {"medit_solb", ar3_fuzz_target_medit_solb},
    {"gmsh_ascii", ar3_fuzz_target_gmsh_ascii},   {"gmsh_binary", ar3_fuzz_target_gmsh_binary},
    {"geometry", ar3_fuzz_target_geometry},       {"ugrid_ascii", ar3_fuzz_target_ugrid_ascii},
    {"ugrid_binary", ar3_fuzz_target_ugrid_binary}, {"mapbc", ar3_fuzz_target_mapbc},
    {"su2", ar3_fuzz_target_su2},                 {"vtu", ar3_fuzz_target_vtu},
    {"local_parameters", ar3_fuzz_target_local_parameters},
};

Fuzz_target chosen_target = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  std::string name;
  if (const char* env = std::getenv("AR3_FUZZ_TARGET")) name = env;
  if (name.empty() && argc && *argc > 0) {
    std::string program = (*argv)[0];
    program = program.substr(program.find_last_of('/') + 1);  // npos + 1 == 0
    if (program.rfind("fuzz_", 0) == 0) name = program.substr(5);
  }
  for (const Named_target& t : fuzz_targets)
    if (name == t.name) chosen_target = t.run;
  if (!chosen_target) {
    std::fprintf(stderr, "fuzz_all: no fuzz target named '%s': run it as fuzz_<target> (a link to fuzz_all) or set "
                 "AR3_FUZZ_TARGET to one of:", name.c_str());
    for (const Named_target& t : fuzz_targets) std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return chosen_target(data, size); }
