// Anisotropic_remeshing_3 — what every libFuzzer target of fuzz/ shares.
//
// A reader is fed the fuzzer's bytes from memory (the *_from_memory entry
// points of io/), under a file name whose extension picks the format. The
// only allowed outcomes are a Mesh_data / Solution_data or an ar3 Error; any
// other exception, a crash, a sanitizer report, a leak or a timeout is a bug.
// A mesh that reads is also given to check_validity(), the exact check that
// `ar3 check` and `ar3 adapt` run on every input, so that it is fuzzed on
// well-formed but arbitrary records too.
#ifndef AR3_FUZZ_FUZZ_COMMON_H
#define AR3_FUZZ_FUZZ_COMMON_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace ar3_fuzz {

namespace ar3 = Anisotropic_remeshing_3;

/// Aborts (so libFuzzer records the input) on anything but ar3::Error.
template <class F>
void expect_data_or_error(F&& read) {
  try {
    read();
  } catch (const ar3::Error& e) {
    // The contract of every reader: the message names the file.
    if (std::string(e.what()).rfind("fuzz.", 0) != 0) {
      std::fprintf(stderr, "error message does not start with the file name: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception (not ar3::Error): %s\n", e.what());
    std::abort();
  }
}

inline void check_mesh(const ar3::Mesh_data& mesh) {
  const ar3::Validity_report report = ar3::check_validity(mesh);
  (void)report.summary();
}

inline void fuzz_mesh(const std::uint8_t* data, std::size_t size, const char* name) {
  std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  expect_data_or_error([&] { check_mesh(ar3::io::read_mesh_from_memory(bytes, name)); });
}

inline void fuzz_solution(const std::uint8_t* data, std::size_t size, const char* name) {
  std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  expect_data_or_error([&] {
    const ar3::Solution_data sol = ar3::io::read_solution_from_memory(bytes, name);
    // What the tools do next with a metric file: check it against a mesh size.
    ar3::io::check_solution_size(sol, sol.vertex_count, name);
  });
}

}  // namespace ar3_fuzz

#endif
