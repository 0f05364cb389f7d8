// Anisotropic_remeshing_3 — UGRID meshes (AFLR3, FUN3D, the UGAWG test cases)
// and their .mapbc patch names.
//
//   NAME.ugrid      ASCII
//   NAME.b8.ugrid   binary, big-endian,    int32 integers, float64 reals
//   NAME.lb8.ugrid  binary, little-endian, int32 integers, float64 reals
//   NAME.b4.ugrid / NAME.lb4.ugrid: the same with float32 reals
//   NAME.mapbc      beside it: "count", then one line per patch "id bc_code name"
//
// Layout (the same values in every encoding): the 7 counts (vertices,
// triangles, quadrilaterals, tetrahedra, pyramids, prisms, hexahedra), the
// coordinates (x y z per vertex), the triangles (3 vertex numbers, from 1),
// the quadrilaterals (4), one patch id per triangle then per quadrilateral,
// the tetrahedra (4), pyramids (5), prisms (6) and hexahedra (8). Anything
// after the hexahedra (AFLR3's optional boundary-layer records) is ignored.
//
// What Mesh_data takes from it: vertices, triangles with their patch ids,
// tetrahedra (subdomain 0: UGRID has no volume ids). Vertex numbering and
// orientation are as in the file (tetrahedra positive, det[b-a, c-a, d-a] > 0,
// as in the UGAWG pairs of .meshb and .ugrid files). A file with
// quadrilaterals, pyramids, prisms or hexahedra is refused with a message:
// Mesh_data holds none of them. The .mapbc (Fortran-record ".r8" files are
// not read) fills Mesh_data::patch_names and patch_bc_codes; writing puts one
// beside the output, a line per patch id of the triangles, bc code 0 for a
// patch without one, the patch number as the name of a patch without one.
//
// No Debian package has a UGRID library (AFLR's ug_io is not free
// software), so this is written here, on the scanners of io/scanners.h.
#ifndef ANISOTROPIC_REMESHING_3_IO_UGRID_H
#define ANISOTROPIC_REMESHING_3_IO_UGRID_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/io/patch_names.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::io {

/// How a UGRID file stores its values, from its name.
struct Ugrid_format {
  bool binary = false;
  bool big_endian = false;
  int real_bytes = 8;  // binary only: 8 (".b8", ".lb8") or 4 (".b4", ".lb4")
};

namespace detail {

inline std::string lower_name(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

/// The encoding tag before ".ugrid" ("b8", "lb8", ...), "" when there is none.
inline std::string ugrid_tag(const std::string& path) {
  std::string name = lower_name(path);
  if (name.size() < 6 || name.compare(name.size() - 6, 6, ".ugrid") != 0) return "";
  name.resize(name.size() - 6);
  std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? "" : name.substr(dot + 1);
}

}  // namespace detail

/// The encoding a UGRID file name asks for; Error for Fortran-record files.
inline Ugrid_format ugrid_format(const std::string& path) {
  const std::string tag = detail::ugrid_tag(path);
  if (tag == "b8") return {true, true, 8};
  if (tag == "lb8") return {true, false, 8};
  if (tag == "b4") return {true, true, 4};
  if (tag == "lb4") return {true, false, 4};
  if (tag == "r8" || tag == "lr8" || tag == "r4" || tag == "lr4")
    throw Error(path + ": Fortran-record UGRID (." + tag +
                ".ugrid) is not supported: expected .ugrid (ASCII), .b8.ugrid, .lb8.ugrid, .b4.ugrid or .lb4.ugrid");
  return {};
}

/// The .mapbc file that goes with a UGRID file: NAME.mapbc for NAME.lb8.ugrid.
inline std::string ugrid_mapbc_path(const std::string& path) {
  std::filesystem::path p(path);
  std::string name = p.filename().string();
  const std::string lower = detail::lower_name(path);
  if (lower.size() >= 6 && lower.compare(lower.size() - 6, 6, ".ugrid") == 0) name.resize(name.size() - 6);
  const std::string tag = detail::ugrid_tag(path);
  for (const char* known : {"b8", "lb8", "b4", "lb4", "r8", "lr8", "r4", "lr4"})
    if (tag == known) name.resize(name.size() - tag.size() - 1);
  return (p.parent_path() / (name + ".mapbc")).string();
}

namespace detail {

/// The values of a UGRID file, ASCII or binary, with the place of each for
/// messages (a line in ASCII, a byte offset in binary).
class Ugrid_input {
 public:
  Ugrid_input(const std::string& path, std::span<const char> bytes, const Ugrid_format& f)
      : format_(f), text_(path, bytes.data(), bytes.data() + bytes.size()), binary_(path, bytes.data(), bytes.size()) {
    binary_.set_swap(f.big_endian != (std::endian::native == std::endian::big));
  }
  const Ugrid_format& format() const { return format_; }
  const std::string& path() const { return text_.path(); }
  std::size_t size() const { return binary_.size(); }

  template <class What>
  std::int64_t integer(What&& what) {
    if (!format_.binary) {
      std::int64_t v;
      if (!text_.try_integer(v)) text_.fail_expected(what(), "an integer");
      return v;
    }
    if (binary_.remaining() < 4) binary_.require(4, what() + " (a 4-byte integer)");
    last_ = binary_.offset();
    return binary_.read<std::int32_t>();
  }
  template <class What>
  double real(What&& what) {
    if (!format_.binary) {
      double v;
      if (!text_.try_real(v)) text_.fail_expected(what(), "a real number");
      return v;
    }
    const std::size_t n = static_cast<std::size_t>(format_.real_bytes);
    if (binary_.remaining() < n) binary_.require(n, what() + " (a " + std::to_string(n) + "-byte real)");
    last_ = binary_.offset();
    return binary_.read_real(format_.real_bytes);
  }
  /// Fails at the value read last.
  [[noreturn]] void fail_last(const std::string& message) {
    if (!format_.binary) text_.fail_at_last_token(message);
    binary_.fail_at(last_, message);
  }
  [[noreturn]] void fail_at_start(const std::string& message) {
    if (!format_.binary) throw Error(path() + ":1: " + message);
    binary_.fail_at(0, message);
  }

 private:
  Ugrid_format format_;
  Text_scanner text_;
  Binary_scanner binary_;
  std::size_t last_ = 0;
};

inline constexpr const char* ugrid_count_names[7] = {"vertices",  "triangles", "quadrilaterals", "tetrahedra",
                                                     "pyramids",  "prisms",    "hexahedra"};

/// Reads `count` entities of N vertex numbers (from 1) into `items`.
template <std::size_t N>
void read_ugrid_cells(Ugrid_input& in, std::int64_t count, std::int64_t vertices, const char* entity,
                      std::vector<std::array<Index, N>>& items) {
  reserve_bounded(items, count, in.size(), in.format().binary ? 4 * N : 2 * N);
  for (std::int64_t e = 1; e <= count; ++e) {
    std::array<Index, N> item;
    for (std::size_t k = 0; k < N; ++k) {
      std::int64_t v = in.integer([&] {
        return std::string(entity) + " " + number(e) + " of " + number(count) + ": vertex " + number(std::int64_t(k) + 1) +
               " of " + number(std::int64_t(N));
      });
      if (v < 1 || v > vertices)
        in.fail_last(std::string(entity) + " " + number(e) + ": vertex number " + number(v) +
                     " is out of range: expected 1 to " + number(vertices) + " (the number of vertices)");
      item[k] = static_cast<Index>(v - 1);
    }
    items.push_back(item);
  }
}

inline Mesh_data read_ugrid_buffer(const std::string& path, std::span<const char> bytes, const Ugrid_format& format) {
  Ugrid_input in(path, bytes, format);
  if (bytes.empty()) in.fail_at_start("the file is empty: expected the 7 counts of a UGRID header");
  if (!format.binary) {
    const std::size_t head = std::min<std::size_t>(bytes.size(), 28);
    if (std::find(bytes.begin(), bytes.begin() + head, '\0') != bytes.begin() + head)
      in.fail_at_start("this looks like a binary file: expected an ASCII UGRID file (name a binary one "
                       "NAME.b8.ugrid if big-endian, NAME.lb8.ugrid if little-endian)");
  }
  std::int64_t counts[7];
  for (int i = 0; i < 7; ++i) {
    counts[i] = in.integer([&] { return std::string("header: the number of ") + ugrid_count_names[i]; });
    if (counts[i] < 0)
      in.fail_last(std::string("header: the number of ") + ugrid_count_names[i] + " is " + number(counts[i]) +
                   ": expected a non-negative integer");
  }
  if (counts[0] >= std::int64_t(invalid_index))
    in.fail_last("header: " + number(counts[0]) + " vertices: expected fewer than 2^32 - 1 (32-bit indices)");
  if (format.binary) {
    // The exact size the counts need, so that a file of the other byte order
    // or a truncated one is told as such before anything is read.
    static constexpr int per_entity[7] = {0, 16, 20, 16, 20, 24, 32};  // indices + tags, 4 bytes each
    std::uint64_t need = 28 + std::uint64_t(counts[0]) * 3 * std::uint64_t(format.real_bytes);
    for (int i = 1; i < 7; ++i) need += std::uint64_t(counts[i]) * per_entity[i];
    if (need > bytes.size())
      in.fail_at_start("the header's counts (" + number(counts[0]) + " vertices, " + number(counts[1]) +
                       " triangles, " + number(counts[3]) + " tetrahedra, ...) need " + unsigned_number(need) +
                       " bytes but the file has " + unsigned_number(bytes.size()) + ": truncated, or not " +
                       (format.big_endian ? "big" : "little") + "-endian (expected " +
                       (format.big_endian ? ".b8.ugrid: big-endian" : ".lb8.ugrid: little-endian") +
                       " int32 counts)?");
  }
  for (int i : {2, 4, 5, 6})
    if (counts[i] != 0)
      in.fail_at_start("the header declares " + number(counts[i]) + " " + ugrid_count_names[i] +
                       ": expected 0 (this reader takes tetrahedra and boundary triangles only; Mesh_data "
                       "holds no quadrilaterals, pyramids, prisms or hexahedra)");
  Mesh_data m;
  const std::int64_t nv = counts[0], ntri = counts[1], ntet = counts[3];
  reserve_bounded(m.points, nv, bytes.size(), format.binary ? 3 * std::size_t(format.real_bytes) : 6);
  static const char* axis[3] = {"x", "y", "z"};
  for (std::int64_t v = 1; v <= nv; ++v) {
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) {
      p[k] = in.real([&] { return "vertex " + number(v) + " of " + number(nv) + ": the " + axis[k] + " coordinate"; });
      if (!std::isfinite(p[k]))
        in.fail_last("vertex " + number(v) + ": the " + axis[k] +
                     " coordinate is not a finite number (expected a finite real)");
    }
    m.points.push_back(p);
  }
  read_ugrid_cells(in, ntri, nv, "triangle", m.triangles);
  m.triangle_refs.reserve(m.triangles.size());
  for (std::int64_t t = 1; t <= ntri; ++t) {
    std::int64_t id = in.integer([&] { return "the patch id of triangle " + number(t) + " of " + number(ntri); });
    if (id < std::numeric_limits<int>::min() || id > std::numeric_limits<int>::max())
      in.fail_last("triangle " + number(t) + ": patch id " + number(id) + " is out of range: expected a 32-bit integer");
    m.triangle_refs.push_back(static_cast<int>(id));
  }
  read_ugrid_cells(in, ntet, nv, "tetrahedron", m.tetrahedra);
  m.point_refs.assign(m.points.size(), 0);
  m.tetrahedron_refs.assign(m.tetrahedra.size(), 0);
  return m;
}

inline void read_mapbc_buffer(const std::string& path, std::span<const char> bytes, Mesh_data& m) {
  Text_scanner in(path, bytes.data(), bytes.data() + bytes.size(), '#');
  std::int64_t count;
  if (!in.try_integer(count) || count < 0) in.fail_expected("the number of patches (a non-negative integer)");
  std::set<std::int64_t> seen;
  for (std::int64_t i = 1; i <= count; ++i) {
    const std::string what = "patch " + number(i) + " of " + number(count);
    std::int64_t id, code;
    if (!in.try_integer(id)) in.fail_expected(what, "its patch id (an integer)");
    if (id < std::numeric_limits<int>::min() || id > std::numeric_limits<int>::max())
      in.fail_at_last_token(what + ": patch id " + number(id) + " is out of range: expected a 32-bit integer");
    if (!seen.insert(id).second) in.fail_at_last_token(what + ": patch id " + number(id) + " is given twice");
    if (!in.try_integer(code)) in.fail_expected(what, "its boundary condition code (an integer)");
    if (code < std::numeric_limits<int>::min() || code > std::numeric_limits<int>::max())
      in.fail_at_last_token(what + ": boundary condition code " + number(code) + " is out of range");
    m.patch_bc_codes[int(id)] = int(code);
    // The name: the rest of the line, blanks around it removed (may be absent).
    const char* p = in.position();
    const char* end = p;
    while (end != in.end() && *end != '\n' && *end != '#') ++end;
    const char* first = p;
    while (first != end && is_blank(*first)) ++first;
    const char* last = end;
    while (last != first && is_blank(last[-1])) --last;
    if (last != first) m.patch_names[int(id)] = std::string(first, last);
    in.jump_to(end);
  }
  if (!in.at_end()) in.fail_expected("end of file after the " + number(count) + " patches");
}

// ---------------------------------------------------------------- writing ----

class Ugrid_output {
 public:
  Ugrid_output(Atomic_output_file& out, const Ugrid_format& f)
      : out_(out), format_(f), swap_(f.big_endian != (std::endian::native == std::endian::big)) {}
  void integer(std::int64_t v) {
    if (!format_.binary) {
      out_.put_integer(v);
      out_.put(' ');
      return;
    }
    raw(static_cast<std::int32_t>(v));
  }
  void real(double v) {
    if (!format_.binary) {
      out_.put_real(v);
      out_.put(' ');
      return;
    }
    if (format_.real_bytes == 4) raw(static_cast<float>(v));
    else raw(v);
  }
  void end_line() {
    if (!format_.binary) out_.put('\n');
  }

 private:
  template <class T>
  void raw(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    out_.write(b, sizeof(T));
  }
  Atomic_output_file& out_;
  Ugrid_format format_;
  bool swap_;
};

inline void write_ugrid_file(Atomic_output_file& file, const Mesh_data& m, const Ugrid_format& f) {
  Ugrid_output out(file, f);
  for (std::int64_t c : {std::int64_t(m.points.size()), std::int64_t(m.triangles.size()), std::int64_t(0),
                         std::int64_t(m.tetrahedra.size()), std::int64_t(0), std::int64_t(0), std::int64_t(0)})
    out.integer(c);
  out.end_line();
  for (const auto& p : m.points) {
    for (double x : p) out.real(x);
    out.end_line();
  }
  for (const auto& t : m.triangles) {
    for (Index v : t) out.integer(std::int64_t(v) + 1);
    out.end_line();
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    out.integer(ref_or_zero(m.triangle_refs, t));
    out.end_line();
  }
  for (const auto& t : m.tetrahedra) {
    for (Index v : t) out.integer(std::int64_t(v) + 1);
    out.end_line();
  }
}

inline void write_mapbc_file(Atomic_output_file& out, const Mesh_data& m) {
  std::set<int> ids;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) ids.insert(ref_or_zero(m.triangle_refs, t));
  out.put_integer(ids.size());
  out.put('\n');
  for (int id : ids) {
    auto code = m.patch_bc_codes.find(id);
    out.put_integer(id);
    out.put(' ');
    out.put_integer(code == m.patch_bc_codes.end() ? 0 : code->second);
    out.put(' ');
    out.put(patch_label(m.patch_names, id));
    out.put('\n');
  }
}

}  // namespace detail

/// Reads a UGRID file (encoding from its name, see ugrid_format()), and its
/// .mapbc when there is one. Throws Error naming the file, the line (ASCII)
/// or byte offset (binary) and what was expected.
inline Mesh_data read_ugrid(const std::string& path) {
  const Ugrid_format format = ugrid_format(path);
  std::vector<char> bytes = detail::read_file_bytes(path);
  Mesh_data m = detail::read_ugrid_buffer(path, bytes, format);
  const std::string mapbc = ugrid_mapbc_path(path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(mapbc, ec)) {
    std::vector<char> text = detail::read_file_bytes(mapbc);
    detail::read_mapbc_buffer(mapbc, text, m);
  }
  return m;
}

/// The same reader on the bytes of a file in memory (no .mapbc); `name`
/// stands for the file in messages and gives the encoding.
inline Mesh_data read_ugrid_from_memory(std::span<const char> bytes, const std::string& name) {
  return detail::read_ugrid_buffer(name, bytes, ugrid_format(name));
}

/// Reads the patch names and codes of a .mapbc file in memory into `mesh`.
inline void read_mapbc_from_memory(std::span<const char> bytes, const std::string& name, Mesh_data& mesh) {
  detail::read_mapbc_buffer(name, bytes, mesh);
}

/// Writes a UGRID file (encoding from its name) and its .mapbc beside it,
/// each through a temporary file renamed on success.
inline void write_ugrid(const std::string& path, const Mesh_data& mesh) {
  const Ugrid_format format = ugrid_format(path);
  detail::check_writable(mesh, path);
  if (format.binary && (mesh.points.size() > 0x7fffffffu || mesh.tetrahedra.size() > 0x7fffffffu ||
                        mesh.triangles.size() > 0x7fffffffu))
    throw Error(path + ": cannot write the mesh: more than 2^31 - 1 entities for the int32 values of binary UGRID");
  for (const auto& [id, name] : mesh.patch_names)
    if (name.find('\n') != std::string::npos)
      throw Error(path + ": cannot write the mesh: the name of patch " + std::to_string(id) + " holds a new line");
  Atomic_output_file out(path);
  detail::write_ugrid_file(out, mesh, format);
  Atomic_output_file mapbc(ugrid_mapbc_path(path));
  detail::write_mapbc_file(mapbc, mesh);
  out.commit();
  mapbc.commit();
}

}  // namespace Anisotropic_remeshing_3::io

#endif
