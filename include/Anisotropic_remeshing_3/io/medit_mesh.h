// Anisotropic_remeshing_3 — Medit mesh files, .mesh (ASCII) and .meshb
// (binary, versions 1 to 4): read_medit_mesh, read_medit_mesh_from_memory,
// write_medit_mesh.
//
// What a Medit file carries, all of it round-trips through Mesh_data:
// vertices with a reference, edges, triangles, tetrahedra and prisms
// (Prisms, code 9) each with a reference, Corners and RequiredVertices (vertex lists), Ridges and
// RequiredEdges (edge lists), RequiredTriangles (a triangle list). Sections we
// do not model (Normals, Quadrilaterals, Hexahedra, VerticesOnGeometric...)
// are skipped on reading; the binary reader skips them through the position
// of the next keyword that every binary record carries.
//
//
// Readers reject bad input with an Error naming the file, the line (ASCII) or
// byte offset (binary) and what was expected. They do not judge topology nor
// metric positivity: validity.h and the metric fields do that.
#ifndef ANISOTROPIC_REMESHING_3_IO_MEDIT_MESH_H
#define ANISOTROPIC_REMESHING_3_IO_MEDIT_MESH_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/medit_format.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>
#include <Anisotropic_remeshing_3/io/scanners.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace Anisotropic_remeshing_3::io {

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

// --------------------------------------------------------------- writing ----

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

}  // namespace detail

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

}  // namespace Anisotropic_remeshing_3::io

#endif
