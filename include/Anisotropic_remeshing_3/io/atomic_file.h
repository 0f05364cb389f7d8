// Anisotropic_remeshing_3 — safe output files.
//
// A writer that dies half way (disk full, bad input found late, Ctrl-C) must
// never leave a truncated mesh under the name the user asked for, and must
// never overwrite the file it is reading. So every writer of this library
// writes into a temporary file in the same folder as the target (same file
// system, so the final rename is atomic) and renames it onto the target only
// once everything was written and flushed. If the writer throws, the
// destructor removes the temporary file and the target is left untouched.
//
// Signals: a process killed by SIGINT, SIGTERM or SIGHUP runs no
// destructor, so its temporary files would stay. install_signal_cleanup()
// installs a handler that removes every temporary file still being written
// (each Atomic_output_file registers its temporary name while it exists),
// then lets the signal end the process as it would have (status 128 + the
// signal number): the target files, the inputs and the outputs committed
// before are untouched. A program calls it once at the start of main().
//
// The class also buffers output and formats numbers with std::to_chars, which
// the text writers (Medit, Gmsh, VTU) share: no iostreams, no locale, and
// doubles printed in their shortest form that reads back to the same bits.
#ifndef ANISOTROPIC_REMESHING_3_IO_ATOMIC_FILE_H
#define ANISOTROPIC_REMESHING_3_IO_ATOMIC_FILE_H

#include <Anisotropic_remeshing_3/error.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#if defined(_WIN32)
#include <process.h>
#else
#include <csignal>
#include <signal.h>
#include <unistd.h>
#endif

namespace Anisotropic_remeshing_3::io {

namespace detail {

/// The temporary files being written, for the signal handler. A fixed table
/// of fixed buffers: the handler may only use async-signal-safe calls, so it
/// cannot walk a container that another thread might be reallocating, nor
/// follow a pointer into a string being freed. A slot is free (0), being
/// filled (1) or holds a temporary path (2); a path longer than the buffer,
/// or a 65th file written at the same time, is simply not registered (it is
/// still removed by the destructor on every other path out of the program).
struct Temporary_file_registry {
  static constexpr int slots = 64;
  static constexpr std::size_t path_capacity = 4096;
  std::atomic<int> state[slots] = {};
  char path[slots][path_capacity] = {};
  char message[256] = {};  // written by the handler before it re-raises ("" = none)

  static Temporary_file_registry& instance() {
    static Temporary_file_registry registry;
    return registry;
  }

  /// The slot now holding `p`, or -1 if none could be taken.
  int add(const std::string& p) {
    if (p.size() >= path_capacity) return -1;
    for (int i = 0; i < slots; ++i) {
      int expected = 0;
      if (state[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(path[i], p.c_str(), p.size() + 1);
        state[i].store(2);
        return i;
      }
    }
    return -1;
  }
  void remove(int slot) {
    if (slot >= 0) state[slot].store(0);
  }
  /// Async-signal-safe: unlinks every registered temporary file.
  void unlink_all() {
#if !defined(_WIN32)
    for (int i = 0; i < slots; ++i)
      if (state[i].load() == 2) ::unlink(path[i]);
#endif
  }
};

#if !defined(_WIN32)
inline void cleanup_signal_handler(int signal_number) {
  Temporary_file_registry& r = Temporary_file_registry::instance();
  r.unlink_all();
  if (r.message[0] != '\0') {
    const char* name = signal_number == SIGINT ? "SIGINT" : signal_number == SIGTERM ? "SIGTERM" : "SIGHUP";
    auto put = [](const char* text) {
      std::size_t n = 0;
      while (text[n] != '\0') ++n;
      ssize_t ignored = ::write(2, text, n);
      (void)ignored;
    };
    put(r.message);
    put(name);
    put("; the output files being written were removed\n");
  }
  // End the process by the signal itself, so the parent (a shell, a batch
  // system) sees how it ended.
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  ::sigaction(signal_number, &action, nullptr);
  ::raise(signal_number);
}
#endif

}  // namespace detail

/// Installs the handler of SIGINT, SIGTERM and SIGHUP that removes the
/// temporary files of every Atomic_output_file still being written, then
/// ends the process by the same signal (exit status 128 + signal number).
/// `program`, when given, makes the handler print
/// "<program>: error: interrupted by SIGINT; the output files being written
/// were removed" on standard error. A signal the process ignores (SIG_IGN,
/// e.g. SIGHUP under nohup) stays ignored. Returns false where signals are
/// not supported (Windows). Call it once, early in main().
inline bool install_signal_cleanup(const char* program = nullptr) {
#if defined(_WIN32)
  (void)program;
  return false;
#else
  detail::Temporary_file_registry& r = detail::Temporary_file_registry::instance();
  if (program != nullptr) {
    std::string m = std::string(program) + ": error: interrupted by ";
    if (m.size() < sizeof r.message) std::memcpy(r.message, m.c_str(), m.size() + 1);
  }
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(signal_number, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = detail::cleanup_signal_handler;
    sigemptyset(&action.sa_mask);
    // While one of them is handled, the others wait (the handler ends the process).
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    sigaddset(&action.sa_mask, SIGHUP);
    action.sa_flags = 0;
    if (::sigaction(signal_number, &action, nullptr) != 0) return false;
  }
  return true;
#endif
}

/// The temporary paths registered for the signal handler now (for tests).
inline std::vector<std::string> registered_temporary_files() {
  detail::Temporary_file_registry& r = detail::Temporary_file_registry::instance();
  std::vector<std::string> paths;
  for (int i = 0; i < detail::Temporary_file_registry::slots; ++i)
    if (r.state[i].load() == 2) paths.emplace_back(r.path[i]);
  return paths;
}

/// Throws Error when `output` names the same file as `input` (through a
/// different spelling, a symbolic link or a hard link), so a tool never
/// writes over the mesh it is reading. Paths that do not exist yet cannot be
/// the same file as an existing one; two identical spellings always are.
inline void check_not_same_file(const std::string& input, const std::string& output) {
  namespace fs = std::filesystem;
  bool same = false;
  std::error_code ec;
  if (fs::exists(input, ec) && fs::exists(output, ec)) {
    same = fs::equivalent(input, output, ec);
    if (ec) same = false;
  } else {
    // Not both present: compare spellings, so "a.mesh" and "./a.mesh" match
    // even when the input is missing (its reader will report that).
    std::error_code ec_in, ec_out;
    fs::path in = fs::weakly_canonical(input, ec_in);
    fs::path out = fs::weakly_canonical(output, ec_out);
    same = !ec_in && !ec_out && in == out;
  }
  if (same)
    throw Error(output + ": the output file is the same file as the input " + input +
                "; refusing to overwrite the input (choose another output name)");
}

/// A file written under a temporary name and renamed onto its target by
/// commit(). Not copyable: one object owns one temporary file.
class Atomic_output_file {
 public:
  explicit Atomic_output_file(std::string target) : target_(std::move(target)) {
    buffer_.reserve(buffer_capacity);
    open_temporary();
  }

  Atomic_output_file(const Atomic_output_file&) = delete;
  Atomic_output_file& operator=(const Atomic_output_file&) = delete;

  /// Removes the temporary file unless commit() succeeded.
  ~Atomic_output_file() {
    if (file_ != nullptr) std::fclose(file_);
    if (!committed_ && !temporary_.empty()) {
      std::error_code ec;
      std::filesystem::remove(temporary_, ec);
    }
    // After the removal: a signal in between only unlinks a missing file.
    detail::Temporary_file_registry::instance().remove(slot_);
  }

  const std::string& target_path() const { return target_; }
  const std::string& temporary_path() const { return temporary_; }

  /// Bytes written so far (binary formats use it for their offsets).
  std::uint64_t size() const { return written_ + buffer_.size(); }

  void write(const void* data, std::size_t count) {
    const char* bytes = static_cast<const char*>(data);
    if (buffer_.size() + count > buffer_capacity) flush_buffer();
    if (count >= buffer_capacity) {
      write_to_file(bytes, count);
      return;
    }
    buffer_.insert(buffer_.end(), bytes, bytes + count);
  }

  void put(std::string_view text) { write(text.data(), text.size()); }
  void put(char c) {
    if (buffer_.size() + 1 > buffer_capacity) flush_buffer();
    buffer_.push_back(c);
  }

  /// Writes the bytes of a trivially copyable value in the machine's order.
  template <class T>
  void put_binary(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    write(&value, sizeof(T));
  }

  template <class Integer>
  void put_integer(Integer value) {
    static_assert(std::is_integral_v<Integer>);
    char text[24];
    auto result = std::to_chars(text, text + sizeof text, value);
    write(text, static_cast<std::size_t>(result.ptr - text));
  }

  /// Shortest text that reads back to exactly `value` (at most 17
  /// significant digits, i.e. max_digits10), so ASCII files round-trip.
  void put_real(double value) {
    char text[32];
    auto result = std::to_chars(text, text + sizeof text, value);
    write(text, static_cast<std::size_t>(result.ptr - text));
  }

  /// Flushes, closes and renames the temporary file onto the target.
  void commit() {
    if (committed_) return;
    flush_buffer();
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) fail_system("cannot finish writing");
    std::error_code ec;
    std::filesystem::rename(temporary_, target_, ec);
    if (ec)
      throw Error(target_ + ": cannot rename the temporary file " + temporary_ +
                  " onto the output: " + ec.message());
    committed_ = true;
    // After the rename: a signal in between finds no temporary file to remove.
    detail::Temporary_file_registry::instance().remove(slot_);
    slot_ = -1;
  }

 private:
  static constexpr std::size_t buffer_capacity = std::size_t(1) << 20;

  static unsigned long process_id() {
#if defined(_WIN32)
    return static_cast<unsigned long>(_getpid());
#else
    return static_cast<unsigned long>(getpid());
#endif
  }

  void open_temporary() {
    // The counter makes names unique between threads of one process, the pid
    // between processes; "x" (exclusive create) guards against anything else.
    static std::atomic<unsigned> counter{0};
    for (int attempt = 0; attempt < 100; ++attempt) {
      temporary_ = target_ + ".tmp." + std::to_string(process_id()) + "." +
                   std::to_string(counter.fetch_add(1));
      // Registered before it exists, so no signal finds it unregistered; a
      // signal before fopen() unlinks a name that is not there (it holds
      // our pid, so it is no one else's file).
      // Absolute, so a chdir() before the signal cannot make it miss.
      std::error_code absolute_error;
      const std::string absolute = std::filesystem::absolute(temporary_, absolute_error).string();
      slot_ = detail::Temporary_file_registry::instance().add(absolute_error ? temporary_ : absolute);
      file_ = std::fopen(temporary_.c_str(), "wbx");
      if (file_ != nullptr) return;
      int error = errno;
      detail::Temporary_file_registry::instance().remove(slot_);
      slot_ = -1;
      errno = error;
      if (errno != EEXIST) break;
    }
    std::string reason = std::strerror(errno);
    temporary_.clear();
    throw Error(target_ + ": cannot create a temporary file beside the output: " + reason);
  }

  void write_to_file(const char* data, std::size_t count) {
    if (count == 0) return;
    if (std::fwrite(data, 1, count, file_) != count) fail_system("cannot write");
    written_ += count;
  }

  void flush_buffer() {
    write_to_file(buffer_.data(), buffer_.size());
    buffer_.clear();
  }

  [[noreturn]] void fail_system(const char* what) {
    std::string reason = std::strerror(errno);
    throw Error(target_ + ": " + what + " the temporary file " + temporary_ + ": " + reason);
  }

  std::string target_;
  std::string temporary_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::uint64_t written_ = 0;
  bool committed_ = false;
  int slot_ = -1;  // in detail::Temporary_file_registry, -1 when not registered
};

}  // namespace Anisotropic_remeshing_3::io

#endif
