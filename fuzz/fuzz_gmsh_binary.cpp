// libFuzzer target: the Gmsh MSH 4.1 binary mesh (.msh) reader. See fuzz_common.h.
//
// The same reader as fuzz_gmsh_ascii, aimed at its binary branch: an input
// that does not start with '$' gets the binary format header
// "$MeshFormat\n4.1 1 8\n<int32 1>\n$EndMeshFormat\n" put in front, so the
// mutations land in the binary sections instead of breaking the header
// (the corpus holds whole files, which are read as they are).
#include "fuzz_common.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && data[0] == '$') {
    ar3_fuzz::fuzz_mesh(data, size, "fuzz.msh");
    return 0;
  }
  static const char header[] = "$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat\n";
  const std::size_t header_size = sizeof header - 1;
  // An exact-size heap buffer, so AddressSanitizer sees any read past the end.
  std::uint8_t* bytes = new std::uint8_t[header_size + size];
  std::memcpy(bytes, header, header_size);
  if (size > 0) std::memcpy(bytes + header_size, data, size);
  ar3_fuzz::fuzz_mesh(bytes, header_size + size, "fuzz.msh");
  delete[] bytes;
  return 0;
}
