// libFuzzer target: the UGRID patch names file (.mapbc) reader. See fuzz_common.h.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  ar3_fuzz::expect_data_or_error([&] {
    Anisotropic_remeshing_3::Mesh_data mesh;
    Anisotropic_remeshing_3::io::read_mapbc_from_memory(bytes, "fuzz.mapbc", mesh);
  });
  return 0;
}
