// libFuzzer target: the Gmsh MSH 4.1 ASCII mesh (.msh) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ar3_fuzz::fuzz_mesh(data, size, "fuzz.msh");
  return 0;
}
