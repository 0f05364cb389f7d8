// Anisotropic_remeshing_3 — SU2 native meshes (.su2), ASCII.
//
//   NDIME= 3
//   NELEM= n        then n lines "10 a b c d [index]" (VTK type, vertex indices from 0)
//   NPOIN= n [m]    then n lines "x y z [index]"
//   NMARK= k        then k markers:
//   MARKER_TAG= name
//   MARKER_ELEMS= n then n lines "5 a b c"
//
// '%' starts a comment. "KEY= value", "KEY=value" and "KEY = value" are all
// read; NELEM and NPOIN may come in either order. The optional trailing index
// of a line is skipped (it must be on the same line).
//
// What Mesh_data takes from it: the points, the tetrahedra (VTK type 10;
// subdomain 0, SU2 has no volume ids), the triangles of the markers (type 5)
// with the marker's patch id, and the marker tags as Mesh_data::patch_names
// (ids from names by the rule of patch_names.h: a tag "3" is patch 3, other
// tags get the free ids 1, 2, ... in file order). Other element kinds
// (prisms, pyramids, hexahedra, quadrilateral or line markers) are refused
// with a message: Mesh_data holds none of them. Multi-zone files (NZONE > 1)
// are refused; FFD box definitions (FFD_NBOX and what follows) are ignored.
// Orientation is VTK's, the library's: det[b-a, c-a, d-a] > 0.
//
// Writing: the same layout, one marker per patch id of the triangles in
// increasing order, tagged with the patch name or else its number.
//
// SU2 ships its reader inside the solver, not as a library, and Debian has
// none: this is written here, on the scanner of io/scanners.h.
#ifndef ANISOTROPIC_REMESHING_3_IO_SU2_H
#define ANISOTROPIC_REMESHING_3_IO_SU2_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/io/patch_names.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace Anisotropic_remeshing_3::io {
namespace detail {

/// VTK type -> vertices of a cell, and its name for messages.
inline int su2_vertices_of(std::int64_t type) {
  switch (type) {
    case 3: return 2;    // line
    case 5: return 3;    // triangle
    case 9: return 4;    // quadrilateral
    case 10: return 4;   // tetrahedron
    case 12: return 8;   // hexahedron
    case 13: return 6;   // prism
    case 14: return 5;   // pyramid
    default: return -1;
  }
}
inline const char* su2_type_name(std::int64_t type) {
  switch (type) {
    case 3: return "line";
    case 5: return "triangle";
    case 9: return "quadrilateral";
    case 10: return "tetrahedron";
    case 12: return "hexahedron";
    case 13: return "prism";
    case 14: return "pyramid";
    default: return "unknown";
  }
}

class Su2_reader {
 public:
  Su2_reader(const std::string& path, std::span<const char> bytes)
      : in_(path, bytes.data(), bytes.data() + bytes.size(), '%') {}

  Mesh_data read() {
    if (in_.at_end()) in_.fail("the file is empty: expected NDIME= 3 and the sections of an SU2 mesh");
    bool have_dimension = false, have_elements = false, have_points = false, have_markers = false;
    while (!in_.at_end()) {
      std::string_view word = in_.read_word();
      std::size_t eq = word.find('=');
      std::string key(word.substr(0, eq));
      inline_value_ = eq == std::string_view::npos ? std::string_view() : word.substr(eq + 1);
      if (eq == std::string_view::npos) {  // "KEY = value" or "KEY =value"
        std::string_view next = in_.peek_word();
        if (next.empty() || next[0] != '=') in_.fail_at_last_token("expected '=' after " + quoted(word));
        in_.read_word();
        inline_value_ = next.substr(1);
      }
      if (key == "NDIME") {
        std::int64_t d = count("NDIME");
        if (d != 3) in_.fail_at_last_token("NDIME= " + number(d) + " is not supported: expected NDIME= 3 (a 3D mesh)");
        have_dimension = true;
      } else if (!have_dimension) {
        in_.fail_at_last_token("expected NDIME= 3 before " + key + "=");
      } else if (key == "NELEM") {
        if (have_elements) in_.fail_at_last_token("a second NELEM section: expected one");
        read_elements();
        have_elements = true;
      } else if (key == "NPOIN") {
        if (have_points) in_.fail_at_last_token("a second NPOIN section: expected one");
        read_points();
        have_points = true;
      } else if (key == "NMARK") {
        if (have_markers) in_.fail_at_last_token("a second NMARK section: expected one");
        read_markers();
        have_markers = true;
      } else if (key == "NZONE") {
        std::int64_t z = count("NZONE");
        if (z != 1) in_.fail_at_last_token("NZONE= " + number(z) + ": expected one zone (multi-zone meshes are not read)");
      } else if (key == "IZONE") {
        count("IZONE");
      } else if (key.rfind("FFD_", 0) == 0) {
        break;  // free-form deformation boxes: not part of the mesh
      } else {
        in_.fail_at_last_token("unknown keyword " + quoted(key) + ": expected NDIME, NELEM, NPOIN or NMARK");
      }
    }
    if (!have_elements) in_.fail("expected an NELEM section, found end of file");
    if (!have_points) in_.fail("expected an NPOIN section, found end of file");
    if (!elements_checked_) check_late(m_.tetrahedra, elements_where_, "element");
    for (const Late_marker& l : late_markers_) check_late(l.triangles, l.where, "marker element");
    std::map<int, std::string> names;
    std::vector<int> ids = ids_of_patch_names(tags_, names);
    m_.patch_names = std::move(names);
    m_.triangle_refs.reserve(m_.triangles.size());
    for (std::size_t t = 0; t < m_.triangles.size(); ++t) m_.triangle_refs.push_back(ids[marker_of_[t]]);
    m_.point_refs.assign(m_.points.size(), 0);
    m_.tetrahedron_refs.assign(m_.tetrahedra.size(), 0);
    return std::move(m_);
  }

 private:
  static std::string quoted(std::string_view w) { return quote_token(w.data(), w.data() + w.size()); }

  /// The non-negative integer value of "KEY= value".
  std::int64_t count(const std::string& key) {
    std::int64_t v;
    if (!inline_value_.empty()) {
      auto [end, ec] = std::from_chars(inline_value_.data(), inline_value_.data() + inline_value_.size(), v);
      if (ec != std::errc() || end != inline_value_.data() + inline_value_.size() || v < 0)
        in_.fail_at_last_token(key + "=: expected a non-negative integer, found " + quoted(inline_value_));
      return v;
    }
    if (!in_.try_integer(v)) in_.fail_expected(key + "=", "a non-negative integer");
    if (v < 0) in_.fail_at_last_token(key + "=: expected a non-negative integer, found " + number(v));
    return v;
  }

  /// The text value of "KEY= value" (MARKER_TAG).
  std::string text_value(const std::string& key) {
    if (!inline_value_.empty()) return std::string(inline_value_);
    const std::size_t line = in_.line();
    if (in_.mark().line != line || in_.at_end()) in_.fail_at_last_token(key + "=: expected a name on the same line");
    return std::string(in_.read_word());
  }

  /// Expects "KEY=" next (MARKER_TAG, MARKER_ELEMS inside NMARK).
  void expect_key(const std::string& key, const std::string& context) {
    std::string_view word = in_.peek_word();
    std::size_t eq = word.find('=');
    if (word.substr(0, eq) != key) in_.fail_expected(context, key + "=");
    in_.read_word();
    if (eq == std::string_view::npos) {
      std::string_view next = in_.peek_word();
      if (next.empty() || next[0] != '=') in_.fail_at_last_token("expected '=' after " + key);
      in_.read_word();
      inline_value_ = next.substr(1);
    } else {
      inline_value_ = word.substr(eq + 1);
    }
  }

  /// Skips the optional integer that ends a line (an index).
  void skip_trailing_index(const std::string& what) {
    const std::size_t line = in_.line();
    if (in_.at_end() || in_.mark().line != line) return;
    std::int64_t index;
    if (!in_.try_integer(index)) in_.fail_expected(what, "the end of the line (or an index)");
    if (!in_.at_end() && in_.mark().line == line) in_.fail_expected(what, "the end of the line");
  }

  template <std::size_t N>
  void read_cells(std::int64_t n, std::int64_t expected_type, const std::string& entity,
                  std::vector<std::array<Index, N>>& items, bool points_known) {
    reserve_bounded(items, n, static_cast<std::size_t>(in_.end() - in_.position()), 2 * (N + 1));
    for (std::int64_t e = 1; e <= n; ++e) {
      auto what = [&] { return entity + " " + number(e) + " of " + number(n); };
      std::int64_t type;
      if (!in_.try_integer(type)) in_.fail_expected(what(), "its VTK type (an integer)");
      if (type != expected_type) {
        const int nv = su2_vertices_of(type);
        in_.fail_at_last_token(what() + ": VTK type " + number(type) + " (" + su2_type_name(type) + ")" +
                               (nv < 0 ? "" : " is not supported") + ": expected " + number(expected_type) + " (" +
                               su2_type_name(expected_type) + "; Mesh_data holds tetrahedra and boundary triangles only)");
      }
      std::array<Index, N> item;
      for (std::size_t k = 0; k < N; ++k) {
        std::int64_t v;
        if (!in_.try_integer(v)) in_.fail_expected(what(), "vertex index " + number(std::int64_t(k) + 1) + " of " + number(N));
        const bool ok = v >= 0 && (points_known ? v < std::int64_t(m_.points.size()) : v < std::int64_t(invalid_index));
        if (!ok)
          in_.fail_at_last_token(entity + " " + number(e) + ": vertex index " + number(v) + " is out of range: " +
                                 (points_known ? "expected 0 to " + number(std::int64_t(m_.points.size()) - 1) +
                                                     " (indices start at 0)"
                                               : std::string("expected a non-negative index")));
        item[k] = static_cast<Index>(v);
      }
      skip_trailing_index(what());
      items.push_back(item);
    }
  }

  template <std::size_t N>
  void check_late(const std::vector<std::array<Index, N>>& items, const std::string& where, const char* entity) {
    for (std::size_t i = 0; i < items.size(); ++i)
      for (Index v : items[i])
        if (v >= m_.points.size())
          throw Error(where + ": in the section starting here: " + entity + " " + number(std::int64_t(i) + 1) +
                      ": vertex index " + number(v) + " is out of range: " +
                      (m_.points.empty() ? std::string("the file has no points")
                                         : "expected 0 to " + number(std::int64_t(m_.points.size()) - 1) +
                                               " (indices start at 0)"));
  }

  void read_elements() {
    const std::int64_t n = count("NELEM");
    elements_where_ = in_.location();
    read_cells(n, 10, "element", m_.tetrahedra, have_points_);
    elements_checked_ = have_points_;
  }

  void read_points() {
    const std::int64_t n = count("NPOIN");
    if (n >= std::int64_t(invalid_index))
      in_.fail_at_last_token("NPOIN= " + number(n) + ": expected fewer than 2^32 - 1 points (32-bit indices)");
    // "NPOIN= n m": m, the points of this domain, may follow on the line.
    const std::size_t line = in_.line();
    if (inline_value_.empty() && !in_.at_end() && in_.mark().line == line) {
      std::int64_t domain;
      if (!in_.try_integer(domain)) in_.fail_expected("NPOIN=", "the end of the line (or the number of domain points)");
    }
    reserve_bounded(m_.points, n, static_cast<std::size_t>(in_.end() - in_.position()), 6);
    static const char* axis[3] = {"x", "y", "z"};
    for (std::int64_t v = 1; v <= n; ++v) {
      std::array<double, 3> p;
      for (int k = 0; k < 3; ++k) {
        if (!in_.try_real(p[k]))
          in_.fail_expected("point " + number(v - 1) + " (" + number(v) + " of " + number(n) + ")",
                            std::string("its ") + axis[k] + " coordinate (a real number)");
        if (!std::isfinite(p[k]))
          in_.fail_at_last_token("point " + number(v - 1) + ": the " + axis[k] +
                                 " coordinate is not a finite number (expected a finite real)");
      }
      skip_trailing_index("point " + number(v - 1));
      m_.points.push_back(p);
    }
    have_points_ = true;
  }

  void read_markers() {
    const std::int64_t n = count("NMARK");
    for (std::int64_t k = 1; k <= n; ++k) {
      const std::string what = "marker " + number(k) + " of " + number(n);
      expect_key("MARKER_TAG", what);
      tags_.push_back(text_value("MARKER_TAG"));
      expect_key("MARKER_ELEMS", what + " (" + quoted(tags_.back()) + ")");
      const std::int64_t count_k = count("MARKER_ELEMS");
      const std::size_t before = m_.triangles.size();
      const std::string where = in_.location();
      read_cells(count_k, 5, "marker " + quoted(tags_.back()) + " element", m_.triangles, have_points_);
      if (!have_points_) {
        std::vector<std::array<Index, 3>> part(m_.triangles.begin() + std::ptrdiff_t(before), m_.triangles.end());
        late_markers_.push_back({std::move(part), where});
      }
      marker_of_.resize(m_.triangles.size(), tags_.size() - 1);
    }
  }

  /// Triangles of a marker read before NPOIN, checked at the end.
  struct Late_marker {
    std::vector<std::array<Index, 3>> triangles;
    std::string where;
  };

  Text_scanner in_;
  Mesh_data m_;
  std::string_view inline_value_;
  std::vector<std::string> tags_;
  std::vector<std::size_t> marker_of_;  // per triangle, index into tags_
  std::string elements_where_;
  bool elements_checked_ = false;
  bool have_points_ = false;
  std::vector<Late_marker> late_markers_;
};

inline void check_su2_name(const std::string& path, int id, const std::string& name) {
  for (char c : name)
    if (is_blank(c) || c == '%' || c == '=')
      throw Error(path + ": cannot write the mesh: the name of patch " + std::to_string(id) + " (" +
                  quote_token(name.data(), name.data() + name.size()) +
                  ") holds a blank, '%' or '=': an SU2 marker tag is one word");
}

}  // namespace detail

/// Reads an SU2 mesh. Throws Error naming the file, the line and what was expected.
inline Mesh_data read_su2_from_memory(std::span<const char> bytes, const std::string& name) {
  return detail::Su2_reader(name, bytes).read();
}

inline Mesh_data read_su2(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return read_su2_from_memory(bytes, path);
}

/// Writes an SU2 mesh through a temporary file renamed on success.
inline void write_su2(const std::string& path, const Mesh_data& m) {
  using detail::ref_or_zero;
  detail::check_writable(m, path);
  std::map<int, std::vector<std::size_t>> by_patch;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) by_patch[ref_or_zero(m.triangle_refs, t)].push_back(t);
  for (const auto& [id, list] : by_patch) detail::check_su2_name(path, id, detail::patch_label(m.patch_names, id));
  Atomic_output_file out(path);
  out.put("% SU2 mesh written by Anisotropic_remeshing_3\nNDIME= 3\nNELEM= ");
  out.put_integer(m.tetrahedra.size());
  out.put('\n');
  for (std::size_t e = 0; e < m.tetrahedra.size(); ++e) {
    out.put("10");
    for (Index v : m.tetrahedra[e]) {
      out.put(' ');
      out.put_integer(v);
    }
    out.put(' ');
    out.put_integer(e);
    out.put('\n');
  }
  out.put("NPOIN= ");
  out.put_integer(m.points.size());
  out.put('\n');
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    for (double x : m.points[v]) {
      out.put_real(x);
      out.put(' ');
    }
    out.put_integer(v);
    out.put('\n');
  }
  out.put("NMARK= ");
  out.put_integer(by_patch.size());
  out.put('\n');
  for (const auto& [id, list] : by_patch) {
    out.put("MARKER_TAG= ");
    out.put(detail::patch_label(m.patch_names, id));
    out.put("\nMARKER_ELEMS= ");
    out.put_integer(list.size());
    out.put('\n');
    for (std::size_t t : list) {
      out.put("5");
      for (Index v : m.triangles[t]) {
        out.put(' ');
        out.put_integer(v);
      }
      out.put('\n');
    }
  }
  out.commit();
}

}  // namespace Anisotropic_remeshing_3::io

#endif
