// libFuzzer target: the Medit ASCII solution (.sol) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ar3_fuzz::fuzz_solution(data, size, "fuzz.sol");
  return 0;
}
