// Tests of io/atomic_file.h: outputs appear only when complete, never
// replace a file half written, and never overwrite the input.
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/medit.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#ifndef _WIN32
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>
#endif

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Atomic_file : public ar3_test::Temp_dir_test {};

using ar3_test::slurp;

using ar3_test::error_of;

}  // namespace

TEST_F(Atomic_file, CommitRenamesOntoTheTarget) {
  std::string target = path("out.txt");
  {
    io::Atomic_output_file out(target);
    EXPECT_NE(out.temporary_path(), target);
    EXPECT_EQ(fs::path(out.temporary_path()).parent_path(), fs::path(target).parent_path());
    EXPECT_EQ(out.temporary_path().rfind(target + ".tmp.", 0), 0u);
    out.put("hello ");
    out.put_integer(42);
    out.put(' ');
    out.put_real(0.1);
    EXPECT_FALSE(fs::exists(target));  // nothing under the final name before commit
    out.commit();
  }
  EXPECT_EQ(slurp(target), "hello 42 0.1");
  EXPECT_EQ(files(), (std::set<std::string>{"out.txt"}));
}

TEST_F(Atomic_file, WithoutCommitTheTargetIsUntouched) {
  std::string target = write_file("out.txt", "the old content");
  {
    io::Atomic_output_file out(target);
    out.put("half written");
  }
  EXPECT_EQ(slurp(target), "the old content");
  EXPECT_EQ(files(), (std::set<std::string>{"out.txt"}));  // temporary removed
}

TEST_F(Atomic_file, FailedWriterLeavesTheOldFile) {
  std::string target = write_file("mesh.mesh", "old mesh");
  Mesh_data bad;
  bad.points = {{0, 0, 0}};
  bad.tetrahedra = {{0, 0, 0, 7}};
  EXPECT_THROW(io::write_medit_mesh(target, bad), Error);
  EXPECT_EQ(slurp(target), "old mesh");
  EXPECT_EQ(files(), (std::set<std::string>{"mesh.mesh"}));
}

TEST_F(Atomic_file, ReplacesAnExistingFileOnCommit) {
  std::string target = write_file("out.txt", "old");
  io::Atomic_output_file out(target);
  out.put("new");
  out.commit();
  out.commit();  // a second commit does nothing
  EXPECT_EQ(slurp(target), "new");
}

TEST_F(Atomic_file, TemporaryNamesAreUnique) {
  std::string target = path("out.txt");
  io::Atomic_output_file a(target), b(target);
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  a.put("a");
  b.put("b");
  a.commit();
  b.commit();
  EXPECT_EQ(slurp(target), "b");
  EXPECT_EQ(files(), (std::set<std::string>{"out.txt"}));
}

TEST_F(Atomic_file, LargeOutputAndSize) {
  std::string target = path("big.bin");
  std::string chunk(3000, 'x');
  io::Atomic_output_file out(target);
  std::uint64_t expected = 0;
  for (int i = 0; i < 1000; ++i) {  // 3 MB: several buffer flushes
    out.put(chunk);
    out.put_binary<std::int32_t>(i);
    expected += chunk.size() + 4;
    ASSERT_EQ(out.size(), expected);
  }
  std::string huge(3 << 20, 'y');  // one write larger than the buffer
  out.write(huge.data(), huge.size());
  expected += huge.size();
  EXPECT_EQ(out.size(), expected);
  out.commit();
  EXPECT_EQ(fs::file_size(target), expected);
  std::string back = slurp(target);
  std::int32_t last;
  std::memcpy(&last, back.data() + 999 * 3004 + 3000, 4);
  EXPECT_EQ(last, 999);
}

TEST_F(Atomic_file, MissingFolderIsAnError) {
  std::string target = path("no/such/folder/out.mesh");
  std::string e = error_of([&] { io::Atomic_output_file out(target); });
  EXPECT_HAS(e, target);
  EXPECT_HAS(e, "cannot create a temporary file beside the output");
}

TEST_F(Atomic_file, SameFileIsRefused) {
  std::string input = write_file("in.mesh", "x");
  std::string e = error_of([&] { io::check_not_same_file(input, input); });
  EXPECT_HAS(e, "in.mesh: the output file is the same file as the input");
  EXPECT_HAS(e, "refusing to overwrite the input");
  // Another spelling of the same path.
  std::string other = (dir_ / "." / "in.mesh").string();
  EXPECT_THROW(io::check_not_same_file(input, other), Error);
}

TEST_F(Atomic_file, LinksToTheInputAreRefused) {
  std::string input = write_file("in.mesh", "x");
  fs::create_symlink(input, path("link.mesh"));
  EXPECT_THROW(io::check_not_same_file(input, path("link.mesh")), Error);
  fs::create_hard_link(input, path("hard.mesh"));
  EXPECT_THROW(io::check_not_same_file(path("hard.mesh"), input), Error);
}

TEST_F(Atomic_file, DistinctFilesAreAccepted) {
  std::string input = write_file("in.mesh", "x");
  std::string output = write_file("out.mesh", "y");
  EXPECT_NO_THROW(io::check_not_same_file(input, output));
  EXPECT_NO_THROW(io::check_not_same_file(input, path("new.mesh")));  // output does not exist yet
  EXPECT_NO_THROW(io::check_not_same_file(path("missing.mesh"), output));
  EXPECT_THROW(io::check_not_same_file(path("missing.mesh"), path("./missing.mesh")), Error);
}

#ifndef _WIN32
// ---- signals: install_signal_cleanup() ------------------------------------------

TEST_F(Atomic_file, TemporaryIsRegisteredOnlyWhileBeingWritten) {
  std::string target = path("out.txt");
  auto registered = [](const std::string& p) {
    for (const std::string& r : io::registered_temporary_files())
      if (r == fs::absolute(p).string()) return true;
    return false;
  };
  std::string temporary;
  {
    io::Atomic_output_file out(target);
    temporary = out.temporary_path();
    EXPECT_TRUE(registered(temporary));
    out.put("x");
    out.commit();
    EXPECT_FALSE(registered(temporary));  // renamed: nothing left to clean up
  }
  {
    io::Atomic_output_file out(target);
    temporary = out.temporary_path();
    EXPECT_TRUE(registered(temporary));
  }
  EXPECT_FALSE(registered(temporary));  // removed by the destructor
  EXPECT_TRUE(io::registered_temporary_files().empty());
}

/// Runs `child` in a forked process and returns its wait status.
template <class F>
int status_of_child(F&& child) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    child();
    ::_exit(0);
  }
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  return status;
}

TEST_F(Atomic_file, SignalWhileWritingRemovesTheTemporaryAndKeepsTheOldTarget) {
  for (int signal_number : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE("signal " + std::to_string(signal_number));
    const std::string target = write_file("out.mesh", "the old content");
    const std::string earlier = path("earlier.mesh");
    const std::string input = write_file("in.mesh", "the input");
    const int status = status_of_child([&] {
      io::install_signal_cleanup("ar3_test");
      {
        io::Atomic_output_file done(earlier);  // an output finished before the signal
        done.put("complete");
        done.commit();
      }
      io::Atomic_output_file a(target), b(path("second.mesh"));
      std::string chunk(1 << 21, 'x');  // past the buffer: data really in the temporary files
      a.put(chunk);
      b.put(chunk);
      std::raise(signal_number);
      ::_exit(3);  // not reached: the handler ends the process by the signal
    });
    ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_EQ(slurp(target), "the old content");
    EXPECT_EQ(slurp(earlier), "complete");
    EXPECT_EQ(slurp(input), "the input");
    EXPECT_EQ(files(), (std::set<std::string>{"earlier.mesh", "in.mesh", "out.mesh"}));  // no .tmp. file
    fs::remove(earlier);
  }
}

TEST_F(Atomic_file, SignalDuringAMeshWriterLeavesNoTemporary) {
  // A real writer stopped half way by a signal from outside (SIGTERM sent by
  // the parent while the child writes a mesh again and again).
  Mesh_data m;
  for (int i = 0; i < 20000; ++i) m.points.push_back({double(i), 0.5 * i, 0.25 * i});
  for (Index i = 0; i + 3 < 20000; i += 4) m.tetrahedra.push_back({i, i + 1, i + 2, i + 3});
  const std::string target = write_file("out.mesh", "old");
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    io::install_signal_cleanup();
    for (;;) io::write_medit_mesh(path("other.mesh"), m);  // each write commits, then starts again
  }
  // Wait until the child has committed once and is writing again.
  for (int i = 0; i < 2000 && !fs::exists(path("other.mesh")); ++i) ::usleep(1000);
  ::usleep(20000);
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(files(), (std::set<std::string>{"other.mesh", "out.mesh"}));
  EXPECT_EQ(io::read_medit_mesh(path("other.mesh")).points.size(), m.points.size());  // a complete file
}

TEST_F(Atomic_file, IgnoredSignalsStayIgnored) {
  const int status = status_of_child([&] {
    std::signal(SIGHUP, SIG_IGN);
    io::install_signal_cleanup();
    io::Atomic_output_file out(path("out.txt"));
    out.put("x");
    std::raise(SIGHUP);  // ignored: the writer goes on
    out.commit();
    ::_exit(7);
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  EXPECT_EQ(slurp(path("out.txt")), "x");
}
#endif
