// libFuzzer target: the UGRID binary mesh (.lb8.ugrid, little-endian; the big-endian path is the same code with byte swaps) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ar3_fuzz::fuzz_mesh(data, size, "fuzz.lb8.ugrid");
  return 0;
}
