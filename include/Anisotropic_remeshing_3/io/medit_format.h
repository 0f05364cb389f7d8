// Anisotropic_remeshing_3 — what Medit mesh (.mesh/.meshb) and solution
// (.sol/.solb) files share: the keyword codes, the ASCII header keywords and
// skipping of sections not modelled, the binary header and records (reading
// and writing), the choice of the binary version, and the output-name checks.
// medit_mesh.h and medit_solution.h build on it; io/medit.h includes both.
//
// Binary layout (facts of the format as libMeshb writes it): int32 code 1
// (tells the byte order), int32 version, then records "int32 keyword code,
// position of the next record, content". Version 1: float32 reals, int32
// integers and positions; 2: float64 reals; 3: float64 reals and int64
// positions; 4: float64 reals, int64 integers (counts, indices, references)
// and positions. The Dimension record holds one int32 in every version; the
// solution header (number of fields, their types) is int32 in every version.
#ifndef ANISOTROPIC_REMESHING_3_IO_MEDIT_FORMAT_H
#define ANISOTROPIC_REMESHING_3_IO_MEDIT_FORMAT_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>
#include <Anisotropic_remeshing_3/io/scanners.h>

#include <cctype>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace Anisotropic_remeshing_3::io {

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

inline void read_binary_dimension(Binary_scanner& in) {
  std::size_t at = in.offset();
  in.require(4, "the dimension (an int32) after the Dimension keyword");
  std::int32_t dim = in.read<std::int32_t>();
  if (dim != 3)
    in.fail_at(at, "Dimension " + number(dim) +
                       " is not supported: expected 3 (this library adapts 3D tetrahedral meshes)");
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

}  // namespace Anisotropic_remeshing_3::io

#endif
