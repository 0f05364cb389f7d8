// The inputs of test/data/fuzz-regressions/ (see its README.md): each one,
// read by the reader its extension picks, from the file and from memory,
// must give an ar3 Error whose message starts with the file's name, and
// nothing else (no crash, no other exception, no huge allocation).
#include <Anisotropic_remeshing_3/io/read_write.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

const fs::path regressions = fs::path(AR3_SOURCE_DIR) / "test" / "data" / "fuzz-regressions";

bool is_solution(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".sol" || ext == ".solb";
}

std::vector<fs::path> inputs() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(regressions))
    if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

using ar3_test::error_of;

}  // namespace

TEST(Io_fuzz_regressions, EveryInputGivesAnErrorNamingTheFile) {
  const std::vector<fs::path> files = inputs();
  ASSERT_GE(files.size(), 20u) << "in " << regressions;
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.filename().string());
    const std::string path = p.string();
    const std::string from_file =
        error_of([&] { is_solution(p) ? (void)io::read_solution(path) : (void)io::read_mesh(path); });
    EXPECT_EQ(from_file.rfind(path, 0), 0u) << from_file;

    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    const std::string name = p.filename().string();
    const std::string from_memory = error_of([&] {
      is_solution(p) ? (void)io::read_solution_from_memory(bytes, name) : (void)io::read_mesh_from_memory(bytes, name);
    });
    EXPECT_EQ(from_memory.rfind(name, 0), 0u) << from_memory;
    if (from_file.size() < path.size() || from_memory.size() < name.size()) continue;
    // The same error whichever way the bytes came.
    EXPECT_EQ(from_file.substr(path.size()), from_memory.substr(name.size()));
    std::cout << "  " << from_memory << "\n";
  }
}
