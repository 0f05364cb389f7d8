// Anisotropic_remeshing_3 — the independent check of the format tests: Debian's
// python3-meshio reads what ar3 writes and writes what ar3 reads. The tests
// run one short Python script each (importing meshio takes most of a second)
// and GTEST_SKIP, saying why, where meshio is absent.
#ifndef AR3_TEST_MESHIO_HELPER_H
#define AR3_TEST_MESHIO_HELPER_H

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ar3_test {

/// Debian's Python, which sees python3-meshio (the default python3 of a
/// machine may be another one, e.g. pyenv's).
inline const char* debian_python = "/usr/bin/python3";

/// Whether `import meshio` works under debian_python (asked once).
inline bool meshio_available() {
  static const bool available = [] {
    if (!std::filesystem::exists(debian_python)) return false;
    std::string command = std::string(debian_python) + " -c 'import meshio' > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
  }();
  return available;
}

#define AR3_SKIP_WITHOUT_MESHIO()                                                                        \
  do {                                                                                                   \
    if (!ar3_test::meshio_available())                                                                   \
      GTEST_SKIP() << "meshio cannot be imported by /usr/bin/python3 (apt-get install python3-meshio; "    \
                      "scripts/install-deps.sh): the independent round-trip check is skipped";          \
  } while (0)

/// Runs `script` under debian_python in `dir`; its standard output (and
/// error, appended), and `status` its exit status.
inline std::string run_python(const std::filesystem::path& dir, const std::string& script, int& status) {
  const std::filesystem::path py = dir / "check.py", out = dir / "check.out";
  std::ofstream(py) << script;
  std::string command = "cd '" + dir.string() + "' && " + debian_python + " check.py > check.out 2>&1";
  status = std::system(command.c_str());
  std::ifstream in(out);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace ar3_test

#endif
