// Anisotropic_remeshing_3 — Medit mesh and solution files.
//
//   .mesh  / .meshb : ASCII / binary mesh     (read_medit_mesh, write_medit_mesh)
//   .sol   / .solb  : ASCII / binary solution (read_medit_solution, write_medit_solution)
//
// What a Medit file carries, all of it round-trips through Mesh_data:
// vertices with a reference, edges, triangles, tetrahedra and prisms
// (Prisms, code 9) each with a reference, Corners and RequiredVertices (vertex lists), Ridges and
// RequiredEdges (edge lists), RequiredTriangles (a triangle list). Sections we
// do not model (Normals, Quadrilaterals, Hexahedra, VerticesOnGeometric...)
// are skipped on reading; the binary reader skips them through the position
// of the next keyword that every binary record carries.
//
// Binary layout (facts of the format as libMeshb writes it): int32 code 1
// (tells the byte order), int32 version, then records "int32 keyword code,
// position of the next record, content". Version 1: float32 reals, int32
// integers and positions; 2: float64 reals; 3: float64 reals and int64
// positions; 4: float64 reals, int64 integers (counts, indices, references)
// and positions. The Dimension record holds one int32 in every version; the
// solution header (number of fields, their types) is int32 in every version.
//
// Readers reject bad input with an Error naming the file, the line (ASCII) or
// byte offset (binary) and what was expected. They do not judge topology nor
// metric positivity: validity.h and the metric fields do that.
//
// This header also holds the scanners that the Gmsh reader shares
// (detail::Text_scanner, detail::Binary_scanner, detail::read_file_bytes).
#ifndef ANISOTROPIC_REMESHING_3_IO_MEDIT_H
#define ANISOTROPIC_REMESHING_3_IO_MEDIT_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <algorithm>
#include <array>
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
#include <span>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3::io {

// ============================================================================
// Shared reading machinery
// ============================================================================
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

/// What an index list refers to, for range checks and messages.
struct Entry_kind {
  const char* keyword;  // section name in the file, "Tetrahedra"
  const char* entity;   // one entry, "tetrahedron"
  const char* target;   // what its indices name, "vertex"
  const char* targets;  // the section those live in, "Vertices"
};

inline std::string range_message(const Entry_kind& kind, std::int64_t entry, std::int64_t value,
                                 std::size_t bound) {
  std::string m = std::string(kind.entity) + " " + number(entry) + ": " + kind.target + " index " +
                  number(value) + " is out of range: ";
  if (bound == 0) return m + "the file has no " + kind.targets;
  return m + "expected 1 to " + number(static_cast<std::int64_t>(bound)) +
         " (indices start at 1)";
}

/// Checks the indices of a section read before the section they point into
/// (rare, but the format allows any order). `where` locates the section.
template <std::size_t N>
void check_indices_late(const std::vector<std::array<Index, N>>& items, std::size_t bound,
                        const Entry_kind& kind, const std::string& where) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (Index v : items[i])
      if (v >= bound)
        throw Error(where + ": in the " + kind.keyword + " section starting here: " +
                    range_message(kind, static_cast<std::int64_t>(i) + 1,
                                  v == invalid_index ? 0 : std::int64_t(v) + 1, bound));
}
inline void check_indices_late(const std::vector<Index>& items, std::size_t bound,
                               const Entry_kind& kind, const std::string& where) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i] >= bound)
      throw Error(where + ": in the " + kind.keyword + " section starting here: " +
                  range_message(kind, static_cast<std::int64_t>(i) + 1,
                                items[i] == invalid_index ? 0 : std::int64_t(items[i]) + 1,
                                bound));
}

/// Checks that a Mesh_data can be written: as many refs as entities (or no
/// refs at all, meaning 0) and every index in range. A writer must never
/// produce a file its reader would reject.
inline void check_writable(const Mesh_data& m, const std::string& path) {
  auto fail = [&](const std::string& what) { throw Error(path + ": cannot write the mesh: " + what); };
  auto check_refs = [&](std::size_t refs, std::size_t items, const char* name) {
    if (refs != 0 && refs != items)
      fail(number(std::int64_t(refs)) + " references for " + number(std::int64_t(items)) + " " + name +
           " (expected one per entry, or none)");
  };
  check_refs(m.point_refs.size(), m.points.size(), "points");
  check_refs(m.tetrahedron_refs.size(), m.tetrahedra.size(), "tetrahedra");
  check_refs(m.triangle_refs.size(), m.triangles.size(), "triangles");
  check_refs(m.edge_refs.size(), m.edges.size(), "edges");
  check_refs(m.prism_refs.size(), m.prisms.size(), "prisms");
  if (m.points.size() >= invalid_index) fail("too many points for 32-bit indices");
  for (std::size_t i = 0; i < m.points.size(); ++i)
    for (double x : m.points[i])
      if (!std::isfinite(x)) fail("point " + number(std::int64_t(i) + 1) + " has a non-finite coordinate");
  auto check = [&](const auto& items, std::size_t bound, const char* entity, const char* target) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      auto check_one = [&](Index v) {
        if (v >= bound)
          fail(std::string(entity) + " " + number(std::int64_t(i) + 1) + " refers to " + target + " " +
               number(std::int64_t(v) + 1) + " of " + number(std::int64_t(bound)) + " (0-based " +
               number(std::int64_t(v)) + ")");
      };
      if constexpr (std::is_same_v<std::decay_t<decltype(items[i])>, Index>)
        check_one(items[i]);
      else
        for (Index v : items[i]) check_one(v);
    }
  };
  check(m.tetrahedra, m.points.size(), "tetrahedron", "point");
  check(m.prisms, m.points.size(), "prism", "point");
  check(m.triangles, m.points.size(), "triangle", "point");
  check(m.edges, m.points.size(), "edge", "point");
  check(m.corners, m.points.size(), "corner", "point");
  check(m.required_vertices, m.points.size(), "required vertex", "point");
  check(m.ridges, m.edges.size(), "ridge", "edge");
  check(m.required_edges, m.edges.size(), "required edge", "edge");
  check(m.required_triangles, m.triangles.size(), "required triangle", "triangle");
}

inline int ref_or_zero(const std::vector<int>& refs, std::size_t i) {
  return refs.empty() ? 0 : refs[i];
}

}  // namespace detail

// ============================================================================
// Medit keyword codes (libMeshb numbering, checked against real files)
// ============================================================================
namespace medit_code {
inline constexpr int version_formatted = 1;
inline constexpr int dimension = 3;
inline constexpr int vertices = 4;
inline constexpr int edges = 5;
inline constexpr int triangles = 6;
inline constexpr int quadrilaterals = 7;
inline constexpr int tetrahedra = 8;
inline constexpr int prisms = 9;
inline constexpr int corners = 13;
inline constexpr int ridges = 14;
inline constexpr int required_vertices = 15;
inline constexpr int required_edges = 16;
inline constexpr int required_triangles = 17;
inline constexpr int end = 54;
inline constexpr int sol_at_vertices = 62;
/// libMeshb 7 defines about 230 keywords; codes beyond this bound are not
/// Medit keywords but garbage (a corrupt file or not a Medit file).
inline constexpr int largest_known = 511;
}  // namespace medit_code

namespace detail {

// ---- the sections Mesh_data models, shared by the ASCII and binary readers
enum class Medit_section {
  vertices,
  edges,
  triangles,
  tetrahedra,
  prisms,
  corners,
  ridges,
  required_vertices,
  required_edges,
  required_triangles,
  none
};
inline constexpr int medit_section_count = 10;

struct Medit_section_info {
  Medit_section section;
  const char* keyword;
  int code;
  int arity;      // indices per entry (0 for Vertices)
  bool has_ref;   // entry ends with a reference
  Entry_kind kind;
};

inline const Medit_section_info& medit_section_info(Medit_section s) {
  static const Medit_section_info table[medit_section_count] = {
      {Medit_section::vertices, "Vertices", medit_code::vertices, 0, true,
       {"Vertices", "vertex", "", ""}},
      {Medit_section::edges, "Edges", medit_code::edges, 2, true,
       {"Edges", "edge", "vertex", "Vertices"}},
      {Medit_section::triangles, "Triangles", medit_code::triangles, 3, true,
       {"Triangles", "triangle", "vertex", "Vertices"}},
      {Medit_section::tetrahedra, "Tetrahedra", medit_code::tetrahedra, 4, true,
       {"Tetrahedra", "tetrahedron", "vertex", "Vertices"}},
      {Medit_section::prisms, "Prisms", medit_code::prisms, 6, true,
       {"Prisms", "prism", "vertex", "Vertices"}},
      {Medit_section::corners, "Corners", medit_code::corners, 1, false,
       {"Corners", "corner", "vertex", "Vertices"}},
      {Medit_section::ridges, "Ridges", medit_code::ridges, 1, false,
       {"Ridges", "ridge", "edge", "Edges"}},
      {Medit_section::required_vertices, "RequiredVertices", medit_code::required_vertices, 1, false,
       {"RequiredVertices", "required vertex", "vertex", "Vertices"}},
      {Medit_section::required_edges, "RequiredEdges", medit_code::required_edges, 1, false,
       {"RequiredEdges", "required edge", "edge", "Edges"}},
      {Medit_section::required_triangles, "RequiredTriangles", medit_code::required_triangles, 1,
       false, {"RequiredTriangles", "required triangle", "triangle", "Triangles"}},
  };
  return table[static_cast<int>(s)];
}

inline Medit_section medit_section_by_keyword(std::string_view keyword) {
  for (int i = 0; i < medit_section_count; ++i)
    if (keyword == medit_section_info(Medit_section(i)).keyword) return Medit_section(i);
  return Medit_section::none;
}
inline Medit_section medit_section_by_code(int code) {
  for (int i = 0; i < medit_section_count; ++i)
    if (code == medit_section_info(Medit_section(i)).code) return Medit_section(i);
  return Medit_section::none;
}

/// The section an index list points into (its size bounds the indices).
inline Medit_section medit_target_section(Medit_section s) {
  switch (s) {
    case Medit_section::ridges:
    case Medit_section::required_edges:
      return Medit_section::edges;
    case Medit_section::required_triangles:
      return Medit_section::triangles;
    default:
      return Medit_section::vertices;
  }
}

inline std::size_t medit_section_size(const Mesh_data& m, Medit_section s) {
  switch (s) {
    case Medit_section::vertices: return m.points.size();
    case Medit_section::edges: return m.edges.size();
    case Medit_section::triangles: return m.triangles.size();
    case Medit_section::tetrahedra: return m.tetrahedra.size();
    case Medit_section::prisms: return m.prisms.size();
    case Medit_section::corners: return m.corners.size();
    case Medit_section::ridges: return m.ridges.size();
    case Medit_section::required_vertices: return m.required_vertices.size();
    case Medit_section::required_edges: return m.required_edges.size();
    case Medit_section::required_triangles: return m.required_triangles.size();
    default: return 0;
  }
}

/// Bookkeeping common to both readers: which sections were seen where, and
/// which ones need their indices checked once all sections are read.
struct Medit_sections_seen {
  bool seen[medit_section_count] = {};
  bool check_later[medit_section_count] = {};
  std::string where[medit_section_count];

  /// Index bound for section s now, or 0 with check_later set if unknown.
  bool bound_known(Medit_section s) const {
    return seen[static_cast<int>(medit_target_section(s))];
  }

  void run_late_checks(const Mesh_data& m) const {
    for (int i = 0; i < medit_section_count; ++i) {
      if (!check_later[i]) continue;
      Medit_section s = Medit_section(i);
      const Medit_section_info& info = medit_section_info(s);
      std::size_t bound = medit_section_size(m, medit_target_section(s));
      switch (s) {
        case Medit_section::edges: check_indices_late(m.edges, bound, info.kind, where[i]); break;
        case Medit_section::triangles: check_indices_late(m.triangles, bound, info.kind, where[i]); break;
        case Medit_section::tetrahedra: check_indices_late(m.tetrahedra, bound, info.kind, where[i]); break;
        case Medit_section::prisms: check_indices_late(m.prisms, bound, info.kind, where[i]); break;
        case Medit_section::corners: check_indices_late(m.corners, bound, info.kind, where[i]); break;
        case Medit_section::ridges: check_indices_late(m.ridges, bound, info.kind, where[i]); break;
        case Medit_section::required_vertices: check_indices_late(m.required_vertices, bound, info.kind, where[i]); break;
        case Medit_section::required_edges: check_indices_late(m.required_edges, bound, info.kind, where[i]); break;
        case Medit_section::required_triangles: check_indices_late(m.required_triangles, bound, info.kind, where[i]); break;
        default: break;
      }
    }
  }
};

/// Reserve for a declared count, but never more than the rest of the file
/// could hold: a corrupt count must give a clear error, not bad_alloc.
template <class Vector>
void reserve_bounded(Vector& v, std::int64_t count, std::size_t bytes_left, std::size_t min_bytes_per_entry) {
  std::size_t cap = bytes_left / std::max<std::size_t>(min_bytes_per_entry, 1);
  v.reserve(std::min<std::size_t>(static_cast<std::size_t>(count), cap));
}

/// Converts a 1-based file index to 0-based after checking it; `bound` 0
/// with `bound_known` false means "check later" (only >= 1 is checked now).
inline bool medit_index_ok(std::int64_t value, std::size_t bound, bool bound_known) {
  if (value < 1) return false;
  if (bound_known) return static_cast<std::uint64_t>(value) <= bound;
  return static_cast<std::uint64_t>(value) < invalid_index;
}

inline std::vector<Index>& medit_index_list(Mesh_data& m, Medit_section s) {
  switch (s) {
    case Medit_section::corners: return m.corners;
    case Medit_section::ridges: return m.ridges;
    case Medit_section::required_vertices: return m.required_vertices;
    case Medit_section::required_edges: return m.required_edges;
    default: return m.required_triangles;
  }
}

// ---------------------------------------------------------------- ASCII ----

inline std::int64_t read_ascii_count(Text_scanner& in, const char* keyword, const char* entity) {
  std::int64_t count = 0;
  if (!in.try_integer(count))
    in.fail_expected(std::string("the number of ") + entity + " entries after " + keyword);
  if (count < 0)
    in.fail_at_last_token(std::string("expected a non-negative number of entries after ") + keyword +
                          ", found " + number(count));
  return count;
}

inline int checked_ref(std::int64_t value, auto&& fail) {
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail("reference " + number(value) + " does not fit in a 32-bit integer");
  return static_cast<int>(value);
}

template <std::size_t N>
void read_ascii_elements(Text_scanner& in, std::int64_t count, const Medit_section_info& info,
                         std::size_t bound, bool bound_known,
                         std::vector<std::array<Index, N>>& items, std::vector<int>& refs) {
  std::size_t left = static_cast<std::size_t>(in.end() - in.position());
  reserve_bounded(items, count, left, 2 * (N + 1));
  reserve_bounded(refs, count, left, 2 * (N + 1));
  for (std::int64_t e = 1; e <= count; ++e) {
    std::array<Index, N> item;
    for (std::size_t k = 0; k < N; ++k) {
      std::int64_t v;
      if (!in.try_integer(v))
        in.fail_expected(std::string(info.kind.entity) + " " + number(e) + " of " + number(count),
                         number(N) + " vertex indices and a reference (integers)");
      if (!medit_index_ok(v, bound, bound_known))
        in.fail_at_last_token(range_message(info.kind, e, v, bound_known ? bound : 0));
      item[k] = static_cast<Index>(v - 1);
    }
    std::int64_t ref;
    if (!in.try_integer(ref))
      in.fail_expected(std::string(info.kind.entity) + " " + number(e) + " of " + number(count),
                       "the reference (an integer) after its " + number(N) + " vertex indices");
    refs.push_back(checked_ref(ref, [&](const std::string& m) {
      in.fail_at_last_token(std::string(info.kind.entity) + " " + number(e) + ": " + m);
    }));
    items.push_back(item);
  }
}

inline void read_ascii_index_list(Text_scanner& in, std::int64_t count, const Medit_section_info& info,
                                  std::size_t bound, bool bound_known, std::vector<Index>& items) {
  std::size_t left = static_cast<std::size_t>(in.end() - in.position());
  reserve_bounded(items, count, left, 2);
  for (std::int64_t e = 1; e <= count; ++e) {
    std::int64_t v;
    if (!in.try_integer(v))
      in.fail_expected(std::string(info.kind.entity) + " " + number(e) + " of " + number(count),
                       std::string("a ") + info.kind.target + " index (an integer)");
    if (!medit_index_ok(v, bound, bound_known))
      in.fail_at_last_token(range_message(info.kind, e, v, bound_known ? bound : 0));
    items.push_back(static_cast<Index>(v - 1));
  }
}

inline void read_ascii_vertices(Text_scanner& in, std::int64_t count, Mesh_data& m) {
  if (static_cast<std::uint64_t>(count) >= invalid_index)
    in.fail_at_last_token("expected fewer than 2^32 - 1 vertices (32-bit indices), found " + number(count));
  std::size_t left = static_cast<std::size_t>(in.end() - in.position());
  reserve_bounded(m.points, count, left, 8);
  reserve_bounded(m.point_refs, count, left, 8);
  static const char* axis[3] = {"x", "y", "z"};
  for (std::int64_t v = 1; v <= count; ++v) {
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) {
      if (!in.try_real(p[k]))
        in.fail_expected("vertex " + number(v) + " of " + number(count),
                         std::string("its ") + axis[k] + " coordinate (a real number)");
      if (!std::isfinite(p[k]))
        in.fail_at_last_token("vertex " + number(v) + ": the " + axis[k] +
                              " coordinate is not a finite number (expected a finite real)");
    }
    std::int64_t ref;
    if (!in.try_integer(ref))
      in.fail_expected("vertex " + number(v) + " of " + number(count),
                       "the reference (an integer) after its 3 coordinates");
    m.point_refs.push_back(checked_ref(ref, [&](const std::string& msg) {
      in.fail_at_last_token("vertex " + number(v) + ": " + msg);
    }));
    m.points.push_back(p);
  }
}

/// Skips the content of a section this library does not model: every token
/// up to the next keyword (a token starting with a letter). Quoted strings
/// (Geometry "file", Identifier "name") are skipped as a whole.
inline void skip_ascii_section(Text_scanner& in) {
  while (!in.at_end()) {
    std::string_view next = in.peek_word();
    unsigned char c = static_cast<unsigned char>(next[0]);
    if (std::isalpha(c)) return;
    if (c == '"') {
      // A quoted string may hold blanks: skip words until the closing quote.
      const Text_scanner::Mark opening = in.mark();
      std::string_view w = in.read_word();
      bool closed = w.size() >= 2 && w.back() == '"';
      while (!closed && !in.at_end()) {
        w = in.read_word();
        closed = w.back() == '"';
      }
      if (!closed)
        throw Error(in.location_of(opening) +
                    ": the quoted string that starts here has no closing quote (\"), found end of file");
      continue;
    }
    in.read_word();
  }
}

/// Header keywords common to .mesh and .sol: MeshVersionFormatted, Dimension.
/// Returns true when `keyword` was one of them (and consumed its value).
inline bool read_ascii_header_keyword(Text_scanner& in, std::string_view keyword, bool& have_dimension) {
  if (keyword == "MeshVersionFormatted") {
    std::int64_t version;
    if (!in.try_integer(version)) in.fail_expected("the version number after MeshVersionFormatted");
    if (version < 1 || version > 4)
      in.fail_at_last_token("unsupported MeshVersionFormatted " + number(version) +
                            ": expected 1, 2, 3 or 4");
    return true;
  }
  if (keyword == "Dimension") {
    std::int64_t dim;
    if (!in.try_integer(dim)) in.fail_expected("the dimension (3) after Dimension");
    if (dim != 3)
      in.fail_at_last_token("Dimension " + number(dim) +
                            " is not supported: expected 3 (this library adapts 3D tetrahedral meshes)");
    have_dimension = true;
    return true;
  }
  return false;
}

/// Checks that `keyword` looks like a keyword and that Dimension came first.
inline void check_ascii_keyword(Text_scanner& in, std::string_view keyword, bool have_dimension,
                                bool is_data_section) {
  if (!std::isalpha(static_cast<unsigned char>(keyword[0])))
    in.fail_at_last_token("expected a keyword (such as Vertices, Tetrahedra or End), found " +
                          quote_token(keyword.data(), keyword.data() + keyword.size()));
  if (is_data_section && !have_dimension)
    in.fail_at_last_token("expected 'Dimension 3' before " + std::string(keyword));
}

inline void reject_binary_content(std::span<const char> bytes, const std::string& path,
                                  const char* binary_extension) {
  if (bytes.size() >= 4 && (bytes[0] == 1 || bytes[3] == 1) && (bytes[1] == 0 && bytes[2] == 0))
    throw Error(path + ":1: this looks like a binary Medit file: expected ASCII text "
                "(rename the file to " + binary_extension + ")");
}

/// The end of a file in which no Medit keyword was found: say that it is not
/// a Medit file (naming its first word) rather than that it misses End.
[[noreturn]] inline void fail_not_medit_text(const std::string& path, std::span<const char> bytes,
                                             const char* what, const char* keywords) {
  Text_scanner first(path, bytes.data(), bytes.data() + bytes.size(), '#');
  std::string found = first.found();
  first.fail(std::string("not a Medit ") + what + ": the file holds no Medit keyword (" + keywords +
             "); it starts with " + found);
}

inline Mesh_data read_medit_ascii_mesh(const std::string& path, std::span<const char> bytes) {
  reject_binary_content(bytes, path, ".meshb");
  Text_scanner in(path, bytes.data(), bytes.data() + bytes.size(), '#');
  Mesh_data m;
  Medit_sections_seen seen;
  bool have_dimension = false, have_keyword = false;
  for (;;) {
    if (in.at_end()) {
      if (!have_keyword && !bytes.empty())
        fail_not_medit_text(path, bytes, "mesh", "MeshVersionFormatted, Dimension, Vertices, Tetrahedra, End");
      if (bytes.empty()) in.fail("the file is empty: expected a Medit mesh (MeshVersionFormatted, Dimension, ..., End)");
      in.fail("expected a keyword or End, found end of file (the file is truncated or misses End)");
    }
    std::string_view keyword = in.read_word();
    if (keyword == "End") break;
    if (read_ascii_header_keyword(in, keyword, have_dimension)) {
      have_keyword = true;
      continue;
    }
    Medit_section s = medit_section_by_keyword(keyword);
    check_ascii_keyword(in, keyword, have_dimension, s != Medit_section::none);
    if (s == Medit_section::none) {
      skip_ascii_section(in);
      continue;
    }
    have_keyword = true;
    int si = static_cast<int>(s);
    const Medit_section_info& info = medit_section_info(s);
    std::string here = in.location_of(Text_scanner::Mark{in.line(), in.position()});
    if (seen.seen[si])
      in.fail_at_last_token(std::string("a second ") + info.keyword + " section: expected each section once (the first is at " + seen.where[si] + ")");
    std::int64_t count = read_ascii_count(in, info.keyword, info.kind.entity);
    bool known = seen.bound_known(s);
    std::size_t bound = medit_section_size(m, medit_target_section(s));
    switch (s) {
      case Medit_section::vertices: read_ascii_vertices(in, count, m); break;
      case Medit_section::edges: read_ascii_elements(in, count, info, bound, known, m.edges, m.edge_refs); break;
      case Medit_section::triangles: read_ascii_elements(in, count, info, bound, known, m.triangles, m.triangle_refs); break;
      case Medit_section::tetrahedra: read_ascii_elements(in, count, info, bound, known, m.tetrahedra, m.tetrahedron_refs); break;
      case Medit_section::prisms: read_ascii_elements(in, count, info, bound, known, m.prisms, m.prism_refs); break;
      default: read_ascii_index_list(in, count, info, bound, known, medit_index_list(m, s)); break;
    }
    seen.seen[si] = true;
    seen.where[si] = here;
    if (s != Medit_section::vertices && !known) seen.check_later[si] = true;
  }
  seen.run_late_checks(m);
  return m;
}

// --------------------------------------------------------------- binary ----

struct Medit_binary_format {
  int version = 0;
  int real_bytes = 8;      // float32 in version 1
  int integer_bytes = 4;   // int64 in version 4
  int position_bytes = 4;  // int64 from version 3
};

/// Reads the endianness code and the version (the first 8 bytes).
inline Medit_binary_format read_medit_binary_header(Binary_scanner& in) {
  in.require(8, "the endianness code 1 and the version (8 bytes)");
  std::int32_t code = in.read<std::int32_t>();
  if (code == 0x01000000) {
    in.set_swap(true);  // written on a machine of the other byte order
  } else if (code != 1) {
    in.fail_at(0, "expected the endianness code 1 (binary Medit file), found " + number(code));
  }
  Medit_binary_format f;
  f.version = in.read<std::int32_t>();
  if (f.version < 1 || f.version > 4)
    in.fail_at(4, "unsupported binary Medit version " + number(f.version) + ": expected 1, 2, 3 or 4");
  f.real_bytes = f.version == 1 ? 4 : 8;
  f.integer_bytes = f.version == 4 ? 8 : 4;
  f.position_bytes = f.version >= 3 ? 8 : 4;
  return f;
}

/// One record header: keyword code and position of the next record.
struct Medit_binary_record {
  int code = 0;
  std::size_t start = 0;        // offset of the code
  std::uint64_t next = 0;       // 0 when absent (End) or not filled in
  std::size_t next_offset = 0;  // where the position itself is stored
};

inline Medit_binary_record read_medit_binary_record(Binary_scanner& in, const Medit_binary_format& f) {
  Medit_binary_record r;
  r.start = in.offset();
  in.require(4, "a keyword code (or End)");
  r.code = in.read<std::int32_t>();
  if (r.code == medit_code::end) return r;  // End's position field is not needed
  if (r.code < 1 || r.code > medit_code::largest_known)
    in.fail_at(r.start, "unknown keyword code " + number(r.code) + ": expected a Medit keyword code (1 to " +
                            number(medit_code::largest_known) + ", End = 54); the file is corrupt or not a Medit file");
  r.next_offset = in.offset();
  in.require(f.position_bytes, "the position of the record after keyword " + number(r.code));
  std::int64_t next = in.read_integer(f.position_bytes);
  if (next < 0)
    in.fail_at(r.next_offset, "keyword " + number(r.code) + ": expected the non-negative position of the next record, found " + number(next));
  r.next = static_cast<std::uint64_t>(next);
  return r;
}

/// Moves to the record after `r`, whose content ended at the current offset.
inline void go_to_next_medit_record(Binary_scanner& in, const Medit_binary_record& r, const char* name) {
  if (r.next == 0) return;  // not filled in: the next record follows the content
  if (r.next < in.offset())
    in.fail_at(r.next_offset, std::string(name) + ": the position of the next record (" +
                                  number(std::int64_t(r.next)) + ") lies inside this record, which ends at byte " +
                                  number(std::int64_t(in.offset())) + "; expected a position after its content");
  if (r.next > in.size())
    in.fail_at(r.next_offset, std::string(name) + ": the next record position " + number(std::int64_t(r.next)) +
                                  " is beyond the end of the file (" + number(std::int64_t(in.size())) +
                                  " bytes): expected a position inside the file (truncated?)");
  in.seek(static_cast<std::size_t>(r.next));
}

/// Skips a record this library does not model, using its next position.
inline void skip_medit_binary_record(Binary_scanner& in, const Medit_binary_record& r) {
  if (r.next == 0)
    in.fail_at(r.next_offset, "keyword " + number(r.code) +
                                  " (not read by this library) has no position of the next record: "
                                  "expected one to skip it (the file was not closed properly?)");
  if (r.next <= r.next_offset || r.next > in.size())
    in.fail_at(r.next_offset, "keyword " + number(r.code) + ": the next record position " +
                                  number(std::int64_t(r.next)) + " is outside the file (" +
                                  number(std::int64_t(in.size())) + " bytes): expected a position after byte " +
                                  number(std::int64_t(r.next_offset)) + " (truncated?)");
  in.seek(static_cast<std::size_t>(r.next));
}

inline std::int64_t read_binary_count(Binary_scanner& in, const Medit_binary_format& f, const char* keyword) {
  std::size_t at = in.offset();
  in.require(f.integer_bytes, std::string("the number of entries of ") + keyword);
  std::int64_t count = in.read_integer(f.integer_bytes);
  if (count < 0)
    in.fail_at(at, std::string("expected a non-negative number of entries for ") + keyword + ", found " + number(count));
  return count;
}

/// Checks that `count` entries of `entry_bytes` bytes fit in the file.
inline void require_binary_entries(Binary_scanner& in, std::int64_t count, std::size_t entry_bytes,
                                   const Entry_kind& kind) {
  std::uint64_t fit = in.remaining() / entry_bytes;
  if (static_cast<std::uint64_t>(count) > fit)
    in.fail_at(in.size(), std::string(kind.keyword) + ": expected " + number(count) + " entries of " +
                              number(std::int64_t(entry_bytes)) + " bytes from byte " +
                              number(std::int64_t(in.offset())) + ", found end of file after " +
                              number(std::int64_t(fit)) + " complete " + kind.entity +
                              " entries (the file is truncated)");
}

template <std::size_t N>
void read_binary_elements(Binary_scanner& in, const Medit_binary_format& f, std::int64_t count,
                          const Medit_section_info& info, std::size_t bound, bool bound_known,
                          std::vector<std::array<Index, N>>& items, std::vector<int>& refs) {
  const int ib = f.integer_bytes;
  require_binary_entries(in, count, (N + 1) * ib, info.kind);
  items.reserve(static_cast<std::size_t>(count));
  refs.reserve(static_cast<std::size_t>(count));
  for (std::int64_t e = 1; e <= count; ++e) {
    std::array<Index, N> item;
    for (std::size_t k = 0; k < N; ++k) {
      std::size_t at = in.offset();
      std::int64_t v = in.read_integer(ib);
      if (!medit_index_ok(v, bound, bound_known))
        in.fail_at(at, range_message(info.kind, e, v, bound_known ? bound : 0));
      item[k] = static_cast<Index>(v - 1);
    }
    std::size_t at = in.offset();
    std::int64_t ref = in.read_integer(ib);
    refs.push_back(checked_ref(ref, [&](const std::string& m) {
      in.fail_at(at, std::string(info.kind.entity) + " " + number(e) + ": " + m);
    }));
    items.push_back(item);
  }
}

inline void read_binary_index_list(Binary_scanner& in, const Medit_binary_format& f, std::int64_t count,
                                   const Medit_section_info& info, std::size_t bound, bool bound_known,
                                   std::vector<Index>& items) {
  require_binary_entries(in, count, f.integer_bytes, info.kind);
  items.reserve(static_cast<std::size_t>(count));
  for (std::int64_t e = 1; e <= count; ++e) {
    std::size_t at = in.offset();
    std::int64_t v = in.read_integer(f.integer_bytes);
    if (!medit_index_ok(v, bound, bound_known)) in.fail_at(at, range_message(info.kind, e, v, bound_known ? bound : 0));
    items.push_back(static_cast<Index>(v - 1));
  }
}

inline void read_binary_vertices(Binary_scanner& in, const Medit_binary_format& f, std::int64_t count,
                                 std::size_t count_offset, Mesh_data& m) {
  if (static_cast<std::uint64_t>(count) >= invalid_index)
    in.fail_at(count_offset, "expected fewer than 2^32 - 1 vertices (32-bit indices), found " + number(count));
  require_binary_entries(in, count, 3 * f.real_bytes + f.integer_bytes,
                         medit_section_info(Medit_section::vertices).kind);
  m.points.reserve(static_cast<std::size_t>(count));
  m.point_refs.reserve(static_cast<std::size_t>(count));
  static const char* axis[3] = {"x", "y", "z"};
  for (std::int64_t v = 1; v <= count; ++v) {
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) {
      std::size_t at = in.offset();
      p[k] = in.read_real(f.real_bytes);
      if (!std::isfinite(p[k]))
        in.fail_at(at, "vertex " + number(v) + ": the " + axis[k] +
                           " coordinate is not a finite number (expected a finite real)");
    }
    std::size_t at = in.offset();
    std::int64_t ref = in.read_integer(f.integer_bytes);
    m.point_refs.push_back(checked_ref(ref, [&](const std::string& msg) {
      in.fail_at(at, "vertex " + number(v) + ": " + msg);
    }));
    m.points.push_back(p);
  }
}

inline void read_binary_dimension(Binary_scanner& in) {
  std::size_t at = in.offset();
  in.require(4, "the dimension (an int32) after the Dimension keyword");
  std::int32_t dim = in.read<std::int32_t>();
  if (dim != 3)
    in.fail_at(at, "Dimension " + number(dim) +
                       " is not supported: expected 3 (this library adapts 3D tetrahedral meshes)");
}

inline Mesh_data read_medit_binary_mesh(const std::string& path, std::span<const char> bytes) {
  Binary_scanner in(path, bytes.data(), bytes.size());
  Medit_binary_format f = read_medit_binary_header(in);
  Mesh_data m;
  Medit_sections_seen seen;
  bool have_dimension = false;
  for (;;) {
    Medit_binary_record r = read_medit_binary_record(in, f);
    if (r.code == medit_code::end) break;
    if (r.code == medit_code::dimension) {
      read_binary_dimension(in);
      have_dimension = true;
      go_to_next_medit_record(in, r, "Dimension");
      continue;
    }
    Medit_section s = medit_section_by_code(r.code);
    if (s == Medit_section::none) {
      skip_medit_binary_record(in, r);
      continue;
    }
    int si = static_cast<int>(s);
    const Medit_section_info& info = medit_section_info(s);
    if (!have_dimension) in.fail_at(r.start, std::string("expected the Dimension keyword before ") + info.keyword);
    if (seen.seen[si])
      in.fail_at(r.start, std::string("a second ") + info.keyword + " section: expected each section once (the first is at " + seen.where[si] + ")");
    std::string here = path + ": byte " + number(std::int64_t(r.start));
    std::size_t count_offset = in.offset();
    std::int64_t count = read_binary_count(in, f, info.keyword);
    bool known = seen.bound_known(s);
    std::size_t bound = medit_section_size(m, medit_target_section(s));
    switch (s) {
      case Medit_section::vertices: read_binary_vertices(in, f, count, count_offset, m); break;
      case Medit_section::edges: read_binary_elements(in, f, count, info, bound, known, m.edges, m.edge_refs); break;
      case Medit_section::triangles: read_binary_elements(in, f, count, info, bound, known, m.triangles, m.triangle_refs); break;
      case Medit_section::tetrahedra: read_binary_elements(in, f, count, info, bound, known, m.tetrahedra, m.tetrahedron_refs); break;
      case Medit_section::prisms: read_binary_elements(in, f, count, info, bound, known, m.prisms, m.prism_refs); break;
      default: read_binary_index_list(in, f, count, info, bound, known, medit_index_list(m, s)); break;
    }
    seen.seen[si] = true;
    seen.where[si] = here;
    if (s != Medit_section::vertices && !known) seen.check_later[si] = true;
    go_to_next_medit_record(in, r, info.keyword);
  }
  seen.run_late_checks(m);
  return m;
}

// ------------------------------------------------------------- solutions ----

inline const char* field_kind_name(Field_kind k) {
  switch (k) {
    case Field_kind::scalar: return "scalar";
    case Field_kind::vector: return "vector";
    default: return "symmetric tensor";
  }
}

inline std::string unknown_field_type_message(int field, std::int64_t type) {
  return "SolAtVertices field " + number(field) + ": unknown field type " + number(type) +
         ": expected 1 (scalar), 2 (vector) or 3 (symmetric tensor)";
}

/// Splits the interleaved per-vertex values of a solution into its fields.
struct Solution_layout {
  std::vector<Field_kind> kinds;
  int values_per_vertex = 0;
  void add(Field_kind k) {
    kinds.push_back(k);
    values_per_vertex += field_size(k);
  }
};

inline void prepare_fields(Solution_data& sol, const Solution_layout& layout, std::int64_t count,
                           std::size_t max_values) {
  sol.vertex_count = static_cast<std::size_t>(count);
  for (Field_kind k : layout.kinds) {
    Field_data f;
    f.kind = k;
    std::size_t want = static_cast<std::size_t>(count) * field_size(k);
    f.values.reserve(std::min(want, max_values));
    sol.fields.push_back(std::move(f));
  }
}

constexpr int max_solution_fields = 1000;  // libMeshb's limit on types per keyword

inline Solution_data read_medit_ascii_solution(const std::string& path, std::span<const char> bytes) {
  reject_binary_content(bytes, path, ".solb");
  Text_scanner in(path, bytes.data(), bytes.data() + bytes.size(), '#');
  Solution_data sol;
  bool have_dimension = false, have_solution = false, have_keyword = false;
  std::string first_solution;
  for (;;) {
    if (in.at_end()) {
      if (!have_keyword && !have_solution && !bytes.empty())
        fail_not_medit_text(path, bytes, "solution", "MeshVersionFormatted, Dimension, SolAtVertices, End");
      if (bytes.empty()) in.fail("the file is empty: expected a Medit solution (MeshVersionFormatted, Dimension, ..., End)");
      in.fail("expected a keyword or End, found end of file (the file is truncated or misses End)");
    }
    std::string_view keyword = in.read_word();
    if (keyword == "End") break;
    if (read_ascii_header_keyword(in, keyword, have_dimension)) {
      have_keyword = true;
      continue;
    }
    bool is_solution = keyword == "SolAtVertices";
    check_ascii_keyword(in, keyword, have_dimension, is_solution);
    if (!is_solution) {
      skip_ascii_section(in);
      continue;
    }
    if (have_solution)
      in.fail_at_last_token("a second SolAtVertices section: expected one (the first is at " + first_solution + ")");
    first_solution = in.location_of(Text_scanner::Mark{in.line(), in.position()});
    have_solution = true;
    std::int64_t count = read_ascii_count(in, "SolAtVertices", "vertex");
    std::int64_t field_count;
    if (!in.try_integer(field_count)) in.fail_expected("the number of fields of SolAtVertices");
    if (field_count < 1 || field_count > max_solution_fields)
      in.fail_at_last_token("expected a number of fields from 1 to " + number(max_solution_fields) +
                            " in SolAtVertices, found " + number(field_count));
    Solution_layout layout;
    for (int i = 1; i <= field_count; ++i) {
      std::int64_t type;
      if (!in.try_integer(type))
        in.fail_expected("the type of SolAtVertices field " + number(i) + " of " + number(field_count) +
                         " (1 scalar, 2 vector, 3 symmetric tensor)");
      if (type < 1 || type > 3) in.fail_at_last_token(unknown_field_type_message(i, type));
      layout.add(static_cast<Field_kind>(type));
    }
    std::size_t left = static_cast<std::size_t>(in.end() - in.position());
    prepare_fields(sol, layout, count, left / 2);
    for (std::int64_t v = 1; v <= count; ++v) {
      for (std::size_t fi = 0; fi < layout.kinds.size(); ++fi) {
        int n = field_size(layout.kinds[fi]);
        for (int c = 0; c < n; ++c) {
          double x;
          if (!in.try_real(x))
            in.fail_expected("vertex " + number(v) + " of " + number(count) + ", field " + number(fi + 1) + " (" +
                                 field_kind_name(layout.kinds[fi]) + ")",
                             number(n) + (n == 1 ? " real value" : " real values"));
          if (!std::isfinite(x))
            in.fail_at_last_token("vertex " + number(v) + ", field " + number(fi + 1) +
                                  ": value is not a finite number (expected a finite real)");
          sol.fields[fi].values.push_back(x);
        }
      }
    }
  }
  if (!have_solution) in.fail_at_last_token("expected a SolAtVertices section before End, found none");
  return sol;
}

inline Solution_data read_medit_binary_solution(const std::string& path, std::span<const char> bytes) {
  Binary_scanner in(path, bytes.data(), bytes.size());
  Medit_binary_format f = read_medit_binary_header(in);
  Solution_data sol;
  bool have_dimension = false, have_solution = false;
  std::size_t first_solution = 0;
  for (;;) {
    Medit_binary_record r = read_medit_binary_record(in, f);
    if (r.code == medit_code::end) break;
    if (r.code == medit_code::dimension) {
      read_binary_dimension(in);
      have_dimension = true;
      go_to_next_medit_record(in, r, "Dimension");
      continue;
    }
    if (r.code != medit_code::sol_at_vertices) {
      skip_medit_binary_record(in, r);
      continue;
    }
    if (!have_dimension) in.fail_at(r.start, "expected the Dimension keyword before SolAtVertices");
    if (have_solution)
      in.fail_at(r.start, "a second SolAtVertices section: expected one (the first is at byte " +
                              number(std::int64_t(first_solution)) + ")");
    have_solution = true;
    first_solution = r.start;
    std::int64_t count = read_binary_count(in, f, "SolAtVertices");
    std::size_t at = in.offset();
    in.require(4, "the number of fields of SolAtVertices (an int32)");
    std::int32_t field_count = in.read<std::int32_t>();
    if (field_count < 1 || field_count > max_solution_fields)
      in.fail_at(at, "expected a number of fields from 1 to " + number(max_solution_fields) +
                         " in SolAtVertices, found " + number(field_count));
    in.require(4 * std::size_t(field_count), "the types of the " + number(field_count) + " fields of SolAtVertices");
    Solution_layout layout;
    for (int i = 1; i <= field_count; ++i) {
      at = in.offset();
      std::int32_t type = in.read<std::int32_t>();
      if (type < 1 || type > 3) in.fail_at(at, unknown_field_type_message(i, type));
      layout.add(static_cast<Field_kind>(type));
    }
    std::size_t entry_bytes = std::size_t(layout.values_per_vertex) * f.real_bytes;
    Entry_kind kind{"SolAtVertices", "vertex", "", ""};
    require_binary_entries(in, count, entry_bytes, kind);
    prepare_fields(sol, layout, count, in.remaining());
    for (std::int64_t v = 1; v <= count; ++v) {
      for (std::size_t fi = 0; fi < layout.kinds.size(); ++fi) {
        int n = field_size(layout.kinds[fi]);
        for (int c = 0; c < n; ++c) {
          at = in.offset();
          double x = in.read_real(f.real_bytes);
          if (!std::isfinite(x))
            in.fail_at(at, "vertex " + number(v) + ", field " + number(fi + 1) +
                               ": value is not a finite number (expected a finite real)");
          sol.fields[fi].values.push_back(x);
        }
      }
    }
    go_to_next_medit_record(in, r, "SolAtVertices");
  }
  if (!have_solution) in.fail_at(in.offset(), "expected a SolAtVertices record before End, found none");
  return sol;
}

// --------------------------------------------------------------- writing ----

/// Writes Medit binary records and keeps their next-record positions right:
/// the size of every record is known before it is written.
class Medit_binary_writer {
 public:
  Medit_binary_writer(Atomic_output_file& out, int version) : out_(out), version_(version) {
    out_.put_binary<std::int32_t>(1);  // endianness code, in this machine's order
    out_.put_binary<std::int32_t>(version);
    begin_record(medit_code::dimension, 4);
    out_.put_binary<std::int32_t>(3);
  }

  int integer_bytes() const { return version_ == 4 ? 8 : 4; }
  int real_bytes() const { return version_ == 1 ? 4 : 8; }
  int position_bytes() const { return version_ >= 3 ? 8 : 4; }

  /// Writes the keyword code and the position of the next record, computed
  /// from the number of content bytes that will follow.
  void begin_record(int code, std::uint64_t content_bytes) {
    out_.put_binary<std::int32_t>(code);
    std::uint64_t next = out_.size() + position_bytes() + content_bytes;
    put_position(next);
  }

  void put_position(std::uint64_t pos) {
    if (position_bytes() == 8)
      out_.put_binary<std::int64_t>(static_cast<std::int64_t>(pos));
    else
      out_.put_binary<std::int32_t>(static_cast<std::int32_t>(pos));
  }
  void put_integer(std::int64_t v) {
    if (version_ == 4)
      out_.put_binary<std::int64_t>(v);
    else
      out_.put_binary<std::int32_t>(static_cast<std::int32_t>(v));
  }
  void put_real(double x) {
    if (version_ == 1)
      out_.put_binary<float>(static_cast<float>(x));
    else
      out_.put_binary<double>(x);
  }

  void end() {
    out_.put_binary<std::int32_t>(medit_code::end);
    put_position(0);
  }

 private:
  Atomic_output_file& out_;
  int version_;
};

/// Exact size of a binary Medit mesh file of the given version.
inline std::uint64_t medit_binary_mesh_size(const Mesh_data& m, int version) {
  std::uint64_t ib = version == 4 ? 8 : 4, rb = version == 1 ? 4 : 8, pb = version >= 3 ? 8 : 4;
  std::uint64_t size = 8 + (4 + pb + 4) + (4 + pb);  // header, Dimension, End
  auto section = [&](std::size_t count, std::uint64_t entry_bytes) {
    if (count != 0) size += 4 + pb + ib + count * entry_bytes;
  };
  section(m.points.size(), 3 * rb + ib);
  section(m.edges.size(), 3 * ib);
  section(m.triangles.size(), 4 * ib);
  section(m.tetrahedra.size(), 5 * ib);
  section(m.prisms.size(), 7 * ib);
  section(m.corners.size(), ib);
  section(m.ridges.size(), ib);
  section(m.required_vertices.size(), ib);
  section(m.required_edges.size(), ib);
  section(m.required_triangles.size(), ib);
  return size;
}

/// Largest count in the mesh (decides whether 32-bit integers suffice).
inline std::uint64_t medit_largest_count(const Mesh_data& m) {
  return std::max({m.points.size(), m.edges.size(), m.triangles.size(), m.tetrahedra.size(), m.prisms.size(), m.corners.size(),
                   m.ridges.size(), m.required_vertices.size(), m.required_edges.size(),
                   m.required_triangles.size()});
}

/// Picks or checks the binary version: 2 while positions fit 32 bits, 3 for
/// larger files, 4 when counts or indices need 64 bits.
inline int choose_medit_version(int requested, std::uint64_t size_v2,
                                std::uint64_t largest_count, const std::string& path) {
  constexpr std::uint64_t int32_limit = 0x7fffffffu;
  bool counts_fit_32 = largest_count <= int32_limit;
  if (requested == 0) {
    if (size_v2 <= int32_limit && counts_fit_32) return 2;
    return counts_fit_32 ? 3 : 4;
  }
  if (requested < 1 || requested > 4)
    throw Error(path + ": cannot write binary Medit version " + number(requested) + ": expected 1, 2, 3 or 4");
  if (requested < 4 && !counts_fit_32)
    throw Error(path + ": cannot write binary Medit version " + number(requested) +
                ": counts above 2^31 - 1 need version 4");
  if (requested < 3 && size_v2 > int32_limit)
    throw Error(path + ": cannot write binary Medit version " + number(requested) + ": the file would be " +
                number(std::int64_t(size_v2)) + " bytes, beyond 32-bit positions; use version 3 or 4");
  return requested;
}

inline void write_medit_ascii_mesh(Atomic_output_file& out, const Mesh_data& m) {
  out.put("MeshVersionFormatted 2\n\nDimension 3\n");
  if (!m.points.empty()) {
    out.put("\nVertices\n");
    out.put_integer(m.points.size());
    out.put('\n');
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      for (double x : m.points[i]) {
        out.put_real(x);
        out.put(' ');
      }
      out.put_integer(ref_or_zero(m.point_refs, i));
      out.put('\n');
    }
  }
  auto elements = [&](const char* keyword, const auto& items, const std::vector<int>& refs) {
    if (items.empty()) return;
    out.put('\n');
    out.put(keyword);
    out.put('\n');
    out.put_integer(items.size());
    out.put('\n');
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (Index v : items[i]) {
        out.put_integer(std::uint64_t(v) + 1);
        out.put(' ');
      }
      out.put_integer(ref_or_zero(refs, i));
      out.put('\n');
    }
  };
  auto list = [&](const char* keyword, const std::vector<Index>& items) {
    if (items.empty()) return;
    out.put('\n');
    out.put(keyword);
    out.put('\n');
    out.put_integer(items.size());
    out.put('\n');
    for (Index v : items) {
      out.put_integer(std::uint64_t(v) + 1);
      out.put('\n');
    }
  };
  elements("Edges", m.edges, m.edge_refs);
  elements("Triangles", m.triangles, m.triangle_refs);
  elements("Tetrahedra", m.tetrahedra, m.tetrahedron_refs);
  elements("Prisms", m.prisms, m.prism_refs);
  list("Corners", m.corners);
  list("Ridges", m.ridges);
  list("RequiredVertices", m.required_vertices);
  list("RequiredEdges", m.required_edges);
  list("RequiredTriangles", m.required_triangles);
  out.put("\nEnd\n");
}

inline void write_medit_binary_mesh(Atomic_output_file& out, const Mesh_data& m, int version) {
  Medit_binary_writer w(out, version);
  const std::uint64_t ib = w.integer_bytes(), rb = w.real_bytes();
  if (!m.points.empty()) {
    w.begin_record(medit_code::vertices, ib + m.points.size() * (3 * rb + ib));
    w.put_integer(static_cast<std::int64_t>(m.points.size()));
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      for (double x : m.points[i]) w.put_real(x);
      w.put_integer(ref_or_zero(m.point_refs, i));
    }
  }
  auto elements = [&](int code, const auto& items, const std::vector<int>& refs) {
    if (items.empty()) return;
    constexpr std::size_t arity = std::tuple_size_v<std::decay_t<decltype(items[0])>>;
    w.begin_record(code, ib + items.size() * (arity + 1) * ib);
    w.put_integer(static_cast<std::int64_t>(items.size()));
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (Index v : items[i]) w.put_integer(std::int64_t(v) + 1);
      w.put_integer(ref_or_zero(refs, i));
    }
  };
  auto list = [&](int code, const std::vector<Index>& items) {
    if (items.empty()) return;
    w.begin_record(code, ib + items.size() * ib);
    w.put_integer(static_cast<std::int64_t>(items.size()));
    for (Index v : items) w.put_integer(std::int64_t(v) + 1);
  };
  elements(medit_code::edges, m.edges, m.edge_refs);
  elements(medit_code::triangles, m.triangles, m.triangle_refs);
  elements(medit_code::tetrahedra, m.tetrahedra, m.tetrahedron_refs);
  elements(medit_code::prisms, m.prisms, m.prism_refs);
  list(medit_code::corners, m.corners);
  list(medit_code::ridges, m.ridges);
  list(medit_code::required_vertices, m.required_vertices);
  list(medit_code::required_edges, m.required_edges);
  list(medit_code::required_triangles, m.required_triangles);
  w.end();
}

/// Version 1 stores float32 reals: refuse values that would become infinite.
inline void check_fits_float32(const std::vector<std::array<double, 3>>& points, const std::string& path) {
  for (std::size_t i = 0; i < points.size(); ++i)
    for (double x : points[i])
      if (std::fabs(x) > std::numeric_limits<float>::max())
        throw Error(path + ": cannot write binary Medit version 1: point " + number(std::int64_t(i) + 1) +
                    " has a coordinate beyond the float32 range (use version 2, 3 or 4)");
}

inline void check_writable_solution(const Solution_data& sol, const std::string& path) {
  if (sol.fields.empty()) throw Error(path + ": cannot write the solution: it has no field (expected at least one)");
  if (sol.fields.size() > std::size_t(max_solution_fields))
    throw Error(path + ": cannot write the solution: " + number(std::int64_t(sol.fields.size())) +
                " fields, expected at most " + number(max_solution_fields));
  for (std::size_t i = 0; i < sol.fields.size(); ++i) {
    const Field_data& f = sol.fields[i];
    int k = static_cast<int>(f.kind);
    if (k < 1 || k > 3)
      throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) +
                  " has unknown kind " + number(k) + " (expected scalar, vector or symmetric tensor)");
    std::size_t want = sol.vertex_count * std::size_t(field_size(f.kind));
    if (f.values.size() != want)
      throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) + " has " +
                  number(std::int64_t(f.values.size())) + " values, expected " + number(std::int64_t(want)) +
                  " (" + number(std::int64_t(sol.vertex_count)) + " vertices of " + field_kind_name(f.kind) + ")");
    for (std::size_t j = 0; j < f.values.size(); ++j)
      if (!std::isfinite(f.values[j]))
        throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) + ", vertex " +
                    number(std::int64_t(j / field_size(f.kind)) + 1) + ": value is not finite");
  }
}

/// True when `bytes` are to be read as binary: the name ends in the binary
/// extension, or in neither and the first 4 bytes are a Medit binary code
/// (1 as a 32-bit integer in either byte order).
inline bool is_medit_binary(std::span<const char> bytes, const std::string& ext, const char* ascii_ext,
                            const char* binary_ext) {
  return ext == binary_ext || (ext != ascii_ext && bytes.size() >= 4 && bytes[1] == 0 && bytes[2] == 0 &&
                               (bytes[0] == 1 || bytes[3] == 1));
}

/// Refuses an output name without the ASCII or binary extension, or a binary
/// version asked for an ASCII name. `what`: "mesh" or "solution".
inline void check_medit_output_name(const std::string& path, const std::string& ext, const char* what,
                                    const char* ascii_ext, const char* binary_ext, int binary_version) {
  if (ext != ascii_ext && ext != binary_ext)
    throw Error(path + ": cannot write a Medit " + what + ": expected a file name ending in " + ascii_ext + " or " +
                binary_ext);
  if (ext == ascii_ext && binary_version != 0)
    throw Error(path + ": binary version " + number(binary_version) + " requested for an ASCII " + ascii_ext +
                " file: name it " + binary_ext + " or ask for version 0");
}

}  // namespace detail

// ============================================================================
// Public API
// ============================================================================

/// Reads a Medit mesh: ".meshb" binary (versions 1 to 4), ".mesh" ASCII; any
/// other name is recognized by its first bytes. Throws Error on bad input.
/// The same reader on the bytes of a file already in memory (a buffer, a
/// network message, a fuzzer's input). `name` stands for the file in error
/// messages and, by its extension, chooses the encoding as read_medit_mesh()
/// does. Throws Error on bad input; never reads outside `bytes`.
inline Mesh_data read_medit_mesh_from_memory(std::span<const char> bytes, const std::string& name) {
  const bool binary = detail::is_medit_binary(bytes, detail::lower_extension(name), ".mesh", ".meshb");
  return binary ? detail::read_medit_binary_mesh(name, bytes) : detail::read_medit_ascii_mesh(name, bytes);
}

inline Mesh_data read_medit_mesh(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return read_medit_mesh_from_memory(bytes, path);
}

/// Writes a Medit mesh through a temporary file. `binary_version` 0 picks by
/// the extension: ".mesh" ASCII (reals printed to round-trip exactly),
/// ".meshb" binary version 2, or 3/4 when the file or the counts need 64
/// bits. 1 (float32 reals: lossy), 2, 3 or 4 force a binary version.
inline void write_medit_mesh(const std::string& path, const Mesh_data& mesh, int binary_version = 0) {
  std::string ext = detail::lower_extension(path);
  detail::check_medit_output_name(path, ext, "mesh", ".mesh", ".meshb", binary_version);
  detail::check_writable(mesh, path);
  int version = 0;
  if (ext == ".meshb")
    version = detail::choose_medit_version(binary_version, detail::medit_binary_mesh_size(mesh, 2),
                                           detail::medit_largest_count(mesh), path);
  if (version == 1) detail::check_fits_float32(mesh.points, path);
  Atomic_output_file out(path);
  if (version == 0)
    detail::write_medit_ascii_mesh(out, mesh);
  else
    detail::write_medit_binary_mesh(out, mesh, version);
  out.commit();
}

/// Reads a Medit solution (".solb" binary, ".sol" ASCII): the SolAtVertices
/// section, with any number of scalar, vector and symmetric tensor fields
/// (tensors in Medit order xx xy yy xz yz zz). Other sections are skipped.
/// The same reader on bytes in memory; `name` as for read_medit_mesh_from_memory().
inline Solution_data read_medit_solution_from_memory(std::span<const char> bytes, const std::string& name) {
  const bool binary = detail::is_medit_binary(bytes, detail::lower_extension(name), ".sol", ".solb");
  return binary ? detail::read_medit_binary_solution(name, bytes)
                : detail::read_medit_ascii_solution(name, bytes);
}

inline Solution_data read_medit_solution(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return read_medit_solution_from_memory(bytes, path);
}

/// Writes a Medit solution through a temporary file: ".sol" ASCII, ".solb"
/// binary (`binary_version` 0: version 2, or 3/4 when sizes need 64 bits).
inline void write_medit_solution(const std::string& path, const Solution_data& sol, int binary_version = 0) {
  std::string ext = detail::lower_extension(path);
  detail::check_medit_output_name(path, ext, "solution", ".sol", ".solb", binary_version);
  detail::check_writable_solution(sol, path);
  int values_per_vertex = 0;
  for (const Field_data& f : sol.fields) values_per_vertex += field_size(f.kind);
  const std::size_t n = sol.vertex_count;
  Atomic_output_file out(path);
  if (ext == ".sol") {
    out.put("MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n");
    out.put_integer(n);
    out.put('\n');
    out.put_integer(sol.fields.size());
    for (const Field_data& f : sol.fields) {
      out.put(' ');
      out.put_integer(static_cast<int>(f.kind));
    }
    out.put('\n');
    for (std::size_t v = 0; v < n; ++v) {
      bool first = true;
      for (const Field_data& f : sol.fields) {
        int s = field_size(f.kind);
        for (int c = 0; c < s; ++c) {
          if (!first) out.put(' ');
          first = false;
          out.put_real(f.values[v * s + c]);
        }
      }
      out.put('\n');
    }
    out.put("\nEnd\n");
  } else {
    auto size_for = [&](int version) -> std::uint64_t {
      std::uint64_t ib = version == 4 ? 8 : 4, pb = version >= 3 ? 8 : 4;
      return 8 + (4 + pb + 4) + (4 + pb + ib + 4 + 4 * sol.fields.size() + n * values_per_vertex * 8ull) + (4 + pb);
    };
    int version = detail::choose_medit_version(binary_version, size_for(2), n, path);
    if (version == 1)
      for (const Field_data& f : sol.fields)
        for (double x : f.values)
          if (std::fabs(x) > std::numeric_limits<float>::max())
            throw Error(path + ": cannot write binary Medit version 1: a solution value is beyond the float32 "
                        "range (use version 2, 3 or 4)");
    detail::Medit_binary_writer w(out, version);
    std::uint64_t content = w.integer_bytes() + 4 + 4 * sol.fields.size() +
                            std::uint64_t(n) * values_per_vertex * w.real_bytes();
    w.begin_record(medit_code::sol_at_vertices, content);
    w.put_integer(static_cast<std::int64_t>(n));
    out.put_binary<std::int32_t>(static_cast<std::int32_t>(sol.fields.size()));
    for (const Field_data& f : sol.fields) out.put_binary<std::int32_t>(static_cast<std::int32_t>(f.kind));
    for (std::size_t v = 0; v < n; ++v)
      for (const Field_data& f : sol.fields) {
        int s = field_size(f.kind);
        for (int c = 0; c < s; ++c) w.put_real(f.values[v * s + c]);
      }
    w.end();
  }
  out.commit();
}

/// Throws Error unless the solution has one value set per mesh vertex
/// (`path` names the solution file in the message).
inline void check_solution_size(const Solution_data& sol, std::size_t vertex_count, const std::string& path) {
  if (sol.vertex_count != vertex_count)
    throw Error(path + ": the solution has values at " + detail::number(std::int64_t(sol.vertex_count)) +
                " vertices but the mesh has " + detail::number(std::int64_t(vertex_count)) +
                " vertices: expected one value set per mesh vertex (was it computed on another mesh?)");
  for (std::size_t i = 0; i < sol.fields.size(); ++i) {
    const Field_data& f = sol.fields[i];
    std::size_t want = vertex_count * std::size_t(field_size(f.kind));
    if (f.values.size() != want)
      throw Error(path + ": solution field " + detail::number(std::int64_t(i) + 1) + " has " +
                  detail::number(std::int64_t(f.values.size())) + " values: expected " +
                  detail::number(std::int64_t(want)) + " (" + detail::number(std::int64_t(vertex_count)) +
                  " vertices of " + detail::field_kind_name(f.kind) + ")");
  }
}

}  // namespace Anisotropic_remeshing_3::io

#endif
