// Anisotropic_remeshing_3 — what the tests of file readers and writers share:
// a temporary folder per test, reading a file back, and the message of the
// ar3::Error an expression throws.
#ifndef AR3_TEST_TEST_FILES_H
#define AR3_TEST_TEST_FILES_H

#include <Anisotropic_remeshing_3/error.h>

#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#ifndef _WIN32
#include <unistd.h>
#endif

namespace ar3_test {

/// A fixture with a folder of its own for each test,
/// <tmp>/ar3_<suite>_<test>_<pid>, created empty and removed afterwards.
class Temp_dir_test : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("ar3_" + std::string(info->test_suite_name()) + "_" +
                                                     std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// The path of `name` in the test's folder.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// Writes `content` (bytes as they are) to `name` in the folder; its path.
  std::string write_file(const std::string& name, const std::string& content) const {
    std::string p = path(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  /// The names of the files in the folder.
  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  std::filesystem::path dir_;
};

/// The whole content of a file ("" if it cannot be opened).
inline std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The message of the ar3::Error that `f` throws; a test failure (and "")
/// if it throws nothing or another exception.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Anisotropic_remeshing_3::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an ar3 Error, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an ar3 Error, none was thrown";
  return "";
}

}  // namespace ar3_test

/// Expects `message` (a std::string) to contain `part`.
#define EXPECT_HAS(message, part) EXPECT_NE((message).find(part), std::string::npos) << "message: " << (message)

#endif
