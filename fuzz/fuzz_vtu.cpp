// libFuzzer target: the VTK XML UnstructuredGrid (.vtu) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ar3_fuzz::fuzz_mesh(data, size, "fuzz.vtu");
  return 0;
}
