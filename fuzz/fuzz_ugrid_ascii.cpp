// libFuzzer target: the UGRID ASCII mesh (.ugrid) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ar3_fuzz::fuzz_mesh(data, size, "fuzz.ugrid");
  return 0;
}
