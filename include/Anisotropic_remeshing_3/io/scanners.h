// Anisotropic_remeshing_3 — the text and binary scanners every reader shares
// (Medit, Gmsh, SU2, UGRID, VTU): the whole file in memory
// (detail::read_file_bytes), whitespace-separated tokens with line tracking
// (detail::Text_scanner), fixed-size binary values with optional byte swapping
// (detail::Binary_scanner), and the helpers of their error messages
// (detail::quote_token, detail::number). Errors name the file, the line or
// byte offset, and what was expected.
#ifndef ANISOTROPIC_REMESHING_3_IO_SCANNERS_H
#define ANISOTROPIC_REMESHING_3_IO_SCANNERS_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3::io {

namespace detail {

/// The whole file in memory: one read, then parsing runs on a buffer without
/// per-token allocation (the fastest portable way for million-tet meshes).
inline std::vector<char> read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path + ": cannot read: this is a folder, expected a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw Error(path + ": cannot open: " + std::strerror(errno));
  // Read straight into a buffer of the file's size, then on to EOF in case
  // the size was unknown or the file grew (pipes, files being written).
  std::vector<char> bytes;
  auto size = std::filesystem::file_size(path, ec);
  std::size_t used = 0;
  bytes.resize(ec ? std::size_t(1) << 16 : static_cast<std::size_t>(size) + 1);
  for (;;) {
    used += std::fread(bytes.data() + used, 1, bytes.size() - used, f);
    if (used < bytes.size()) break;  // EOF or error
    bytes.resize(bytes.size() * 2);
  }
  bytes.resize(used);
  bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw Error(path + ": cannot read: " + std::strerror(errno));
  return bytes;
}

inline bool is_blank(char c) {
  return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

using Anisotropic_remeshing_3::text_format::lower_extension;

/// A token shown in an error message: quoted, cut after 40 characters,
/// unprintable bytes as \xNN (binary garbage must not wreck the terminal).
inline std::string quote_token(const char* begin, const char* end) {
  std::string out = "'";
  std::size_t shown = 0;
  for (const char* p = begin; p != end; ++p, ++shown) {
    if (shown == 40) {
      out += "...";
      break;
    }
    unsigned char c = static_cast<unsigned char>(*p);
    if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out + "'";
}

/// Reads whitespace-separated tokens from a buffer and tracks the line, so
/// every error can say "file:line: expected X, found Y".
class Text_scanner {
 public:
  /// `comment` starts a comment running to the end of the line ('\0': none).
  Text_scanner(std::string path, const char* begin, const char* end, char comment = '\0')
      : path_(std::move(path)), begin_(begin), cur_(begin), end_(end), comment_(comment) {}

  const std::string& path() const { return path_; }

  /// Report byte offsets instead of lines (for files that mix text and
  /// binary data, where line numbers mean nothing).
  void report_byte_offsets(bool on) { report_bytes_ = on; }

  void skip_space() {
    while (cur_ != end_) {
      char c = *cur_;
      if (c == '\n') {
        ++line_;
        ++cur_;
      } else if (is_blank(c)) {
        ++cur_;
      } else if (comment_ != '\0' && c == comment_) {
        while (cur_ != end_ && *cur_ != '\n') ++cur_;
      } else {
        break;
      }
    }
  }

  bool at_end() {
    skip_space();
    return cur_ == end_;
  }

  /// Next token (empty at end of file).
  std::string_view read_word() {
    skip_space();
    const char* start = cur_;
    remember_token_start();
    while (cur_ != end_ && !is_delimiter(cur_)) ++cur_;
    return {start, static_cast<std::size_t>(cur_ - start)};
  }

  std::string_view peek_word() {
    skip_space();
    const char* p = cur_;
    while (p != end_ && !is_delimiter(p)) ++p;
    return {cur_, static_cast<std::size_t>(p - cur_)};
  }

  /// Reads an integer token; leaves the position unchanged and returns false
  /// when the next token is not exactly an integer.
  bool try_integer(std::int64_t& value) {
    skip_space();
    const char* p = cur_;
    if (p != end_ && *p == '+' && p + 1 != end_ && p[1] != '-') ++p;
    auto [stop, ec] = std::from_chars(p, end_, value);
    if (ec != std::errc() || !is_delimiter(stop)) return false;
    remember_token_start();
    cur_ = stop;
    return true;
  }

  /// Reads an unsigned integer token (all of 0 .. 2^64 - 1, as Gmsh's
  /// size_t values); false, position unchanged, otherwise (also for "-1").
  bool try_unsigned(std::uint64_t& value) {
    skip_space();
    const char* p = cur_;
    if (p != end_ && *p == '+' && p + 1 != end_ && p[1] != '-') ++p;
    auto [stop, ec] = std::from_chars(p, end_, value);
    if (ec != std::errc() || !is_delimiter(stop)) return false;
    remember_token_start();
    cur_ = stop;
    return true;
  }

  /// Reads a real token (also "nan" and "inf": callers check finiteness so
  /// they can name the entity); false, position unchanged, otherwise.
  bool try_real(double& value) {
    skip_space();
    const char* p = cur_;
    if (p != end_ && *p == '+' && p + 1 != end_ && p[1] != '-') ++p;
    auto [stop, ec] = std::from_chars(p, end_, value);
    if (ec != std::errc() || !is_delimiter(stop)) return false;
    remember_token_start();
    cur_ = stop;
    return true;
  }

  /// The next token described for a message, or "end of file".
  std::string found() {
    skip_space();
    if (cur_ == end_) return "end of file";
    const char* p = cur_;
    while (p != end_ && !is_delimiter(p)) ++p;
    return quote_token(cur_, p);
  }

  /// "file:line" (or "file: byte N") of the next token.
  std::string location() {
    skip_space();
    return location_of(line_, cur_);
  }

  [[noreturn]] void fail(const std::string& message) {
    throw Error(location() + ": " + message);
  }
  /// Fails at the current position without skipping blanks first (inside
  /// binary data, bytes that look like blanks are data).
  [[noreturn]] void fail_here(const std::string& message) const {
    throw Error(location_of(line_, cur_) + ": " + message);
  }

  /// "file:line: expected <expected>, found <next token>".
  [[noreturn]] void fail_expected(const std::string& expected) {
    std::string what = found();
    fail("expected " + expected + ", found " + what);
  }
  /// "file:line: <context>: expected <expected>, found <next token>".
  [[noreturn]] void fail_expected(const std::string& context, const std::string& expected) {
    std::string what = found();
    fail(context + ": expected " + expected + ", found " + what);
  }

  /// Fails at the token read last (e.g. a count that parsed but is negative).
  [[noreturn]] void fail_at_last_token(const std::string& message) const {
    throw Error(location_of(last_line_, last_start_) + ": " + message);
  }

  struct Mark {
    std::size_t line;
    const char* at;
  };
  Mark mark() {
    skip_space();
    return {line_, cur_};
  }
  std::string location_of(const Mark& m) const { return location_of(m.line, m.at); }

  // Raw access for formats that embed binary data in text (Gmsh binary).
  const char* position() const { return cur_; }
  const char* end() const { return end_; }
  const char* begin() const { return begin_; }
  void jump_to(const char* p) { cur_ = p; }
  /// Moves over binary data from the current position to `to`, which then
  /// counts as the last token (for fail_at_last_token).
  void skip_binary_to(const char* to) {
    remember_token_start();
    cur_ = to;
  }
  std::size_t line() const { return line_; }

 private:
  bool is_delimiter(const char* p) const {
    return p == end_ || is_blank(*p) || (comment_ != '\0' && *p == comment_);
  }
  void remember_token_start() {
    last_start_ = cur_;
    last_line_ = line_;
  }
  std::string location_of(std::size_t line, const char* at) const {
    if (report_bytes_) return path_ + ": byte " + std::to_string(at - begin_);
    return path_ + ":" + std::to_string(line);
  }

  std::string path_;
  const char* begin_;
  const char* cur_;
  const char* end_;
  char comment_;
  std::size_t line_ = 1;
  const char* last_start_ = nullptr;
  std::size_t last_line_ = 1;
  bool report_bytes_ = false;
};

/// Reads fixed-size binary values from a buffer, optionally swapping bytes
/// (files written on a machine of the other endianness). Reads are
/// unchecked: callers check remaining() once per block, which keeps the hot
/// loops free of per-value tests.
class Binary_scanner {
 public:
  Binary_scanner(std::string path, const char* begin, std::size_t size)
      : path_(std::move(path)), begin_(reinterpret_cast<const unsigned char*>(begin)), size_(size) {}

  const std::string& path() const { return path_; }
  std::size_t offset() const { return offset_; }
  std::size_t size() const { return size_; }
  std::size_t remaining() const { return size_ - offset_; }
  void seek(std::size_t offset) { offset_ = offset; }
  void set_swap(bool swap) { swap_ = swap; }
  bool swapped() const { return swap_; }

  template <class T>
  T read() {
    T value = peek_at<T>(offset_);
    offset_ += sizeof(T);
    return value;
  }

  template <class T>
  T peek_at(std::size_t offset) const {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, begin_ + offset, sizeof(T));
    if (swap_) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  /// A signed integer stored in `bytes` (4 or 8) bytes.
  std::int64_t read_integer(int bytes) {
    return bytes == 8 ? read<std::int64_t>() : static_cast<std::int64_t>(read<std::int32_t>());
  }
  /// A real stored in `bytes` (4 or 8) bytes.
  double read_real(int bytes) {
    return bytes == 8 ? read<double>() : static_cast<double>(read<float>());
  }

  /// Fails with "file: byte N: message".
  [[noreturn]] void fail_at(std::size_t offset, const std::string& message) const {
    throw Error(path_ + ": byte " + std::to_string(offset) + ": " + message);
  }

  /// Fails unless `bytes` more bytes are available; `expected` says what.
  void require(std::size_t bytes, const std::string& expected) const {
    if (remaining() < bytes)
      fail_at(size_, "expected " + expected + ", found end of file (the file is " +
                         std::to_string(size_) + " bytes; truncated?)");
  }

 private:
  std::string path_;
  const unsigned char* begin_;
  std::size_t size_;
  std::size_t offset_ = 0;
  bool swap_ = false;
};

/// Numbers in messages. Entity numbers in messages are 1-based, as users
/// count them in the files.
inline std::string number(std::int64_t i) { return std::to_string(i); }
/// Unsigned values (Gmsh's size_t counts and tags may exceed 2^63).
inline std::string unsigned_number(std::uint64_t i) { return std::to_string(i); }

/// Reserve for a declared count, but never more than the rest of the file
/// could hold: a corrupt count must give a clear error, not bad_alloc.
template <class Vector>
void reserve_bounded(Vector& v, std::int64_t count, std::size_t bytes_left, std::size_t min_bytes_per_entry) {
  std::size_t cap = bytes_left / std::max<std::size_t>(min_bytes_per_entry, 1);
  v.reserve(std::min<std::size_t>(static_cast<std::size_t>(count), cap));
}

}  // namespace detail

}  // namespace Anisotropic_remeshing_3::io

#endif
