// Anisotropic_remeshing_3 — a binary Medit mesh (.meshb, versions 1 to 4)
// read by section and by range, without reading the whole file: what a rank
// of ar3-mpi needs to read its share of a mesh (doc/parallel.md,
// "Distributed input").
//
//   const io::Meshb_layout f = io::read_meshb_layout("big.meshb");  // the record headers only
//   io::Meshb_range tets = io::read_meshb_tetrahedra(f, first, count);
//   io::Meshb_points pts = io::read_meshb_vertex_range(f, first, count);
//   io::Meshb_points used = io::read_meshb_vertices(f, sorted_ids);  // coalesced runs
//   Mesh_data rest = io::read_meshb_surface(f);  // every section but Vertices and Tetrahedra
//
// The layout walks the records through their next-record positions and
// checks that every section's entries fit in the file; a truncated or
// corrupt file fails with an Error naming the file, the section and the byte
// offsets. The header and the values are decoded by the Medit readers' own
// code (read_medit_binary_header, io/scanners.h's Binary_scanner, as
// read_medit_binary_mesh); the walk goes by file offsets, reading only the
// record headers. The entries read are checked as read_medit_mesh checks them
// (indices in range, finite coordinates, references in 32 bits), so
// assembling the ranges in order gives read_medit_mesh's Mesh_data (test:
// mpi_test). Prisms are not read here (read_meshb_surface refuses a file
// with prisms: read it whole).
#ifndef ANISOTROPIC_REMESHING_3_IO_MESHB_SECTIONS_H
#define ANISOTROPIC_REMESHING_3_IO_MESHB_SECTIONS_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/medit_mesh.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::io {

/// One section of a .meshb file: where its entries are.
struct Meshb_section {
  int code = 0;                   ///< Medit keyword code (medit_code)
  std::string name;               ///< its keyword ("Tetrahedra"), for messages
  std::uint64_t record = 0;       ///< byte offset of the keyword code
  std::int64_t count = 0;         ///< number of entries
  std::uint64_t first = 0;        ///< byte offset of entry 1
  std::uint64_t entry_bytes = 0;  ///< bytes per entry
};

/// The record headers of a .meshb file (read_meshb_layout).
struct Meshb_layout {
  std::string path;
  int version = 0;
  bool swap = false;  ///< written on a machine of the other byte order
  int integer_bytes = 4, real_bytes = 8, position_bytes = 4;
  std::uint64_t size = 0;                 ///< the file's size in bytes
  std::vector<Meshb_section> sections;    ///< the sections Mesh_data models, in file order
  /// The section with this code, or null.
  const Meshb_section* find(int code) const {
    for (const Meshb_section& s : sections)
      if (s.code == code) return &s;
    return nullptr;
  }
  /// Entries of the section with this code (0 when absent).
  std::int64_t count(int code) const {
    const Meshb_section* s = find(code);
    return s ? s->count : 0;
  }
};

/// Entries [first, first + count) of an element section: 0-based vertex ids
/// (64-bit: a rank's share may come from a mesh beyond 32-bit ids) and refs.
template <std::size_t N>
struct Meshb_elements {
  std::uint64_t first = 0;
  std::vector<std::array<std::uint64_t, N>> vertices;
  std::vector<int> refs;
};
/// A range of tetrahedra.
using Meshb_range = Meshb_elements<4>;

/// Vertices of a .meshb file: their 0-based ids, coordinates and refs.
struct Meshb_points {
  std::vector<std::uint64_t> ids;
  std::vector<std::array<double, 3>> points;
  std::vector<int> refs;
};

namespace meshb_detail {

/// Reads bytes at offsets of one file; a short read names the section.
class Reader {
 public:
  explicit Reader(const Meshb_layout& f) : f_(f), in_(f.path, std::ios::binary) {
    if (!in_) throw Error(f.path + ": cannot open the file for reading");
  }
  void read(std::uint64_t offset, std::uint64_t bytes, std::vector<char>& out, const std::string& what) {
    out.resize(static_cast<std::size_t>(bytes));
    if (offset + bytes > f_.size)
      throw Error(f_.path + ": " + what + ": expected " + std::to_string(bytes) + " bytes from byte " +
                  std::to_string(offset) + ", the file ends at byte " + std::to_string(f_.size) + " (truncated)");
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(out.data(), static_cast<std::streamsize>(bytes));
    if (std::uint64_t(in_.gcount()) != bytes)
      throw Error(f_.path + ": " + what + ": read " + std::to_string(in_.gcount()) + " of " + std::to_string(bytes) +
                  " bytes from byte " + std::to_string(offset) + " (the file changed or is truncated)");
  }

 private:
  const Meshb_layout& f_;
  std::ifstream in_;
};

/// The bytes read at an offset, decoded by the Medit readers' own scanner
/// (io/scanners.h, as read_medit_binary_mesh): the file's byte order.
inline detail::Binary_scanner scanner(const Meshb_layout& f, const std::vector<char>& bytes) {
  detail::Binary_scanner s(f.path, bytes.data(), bytes.size());
  s.set_swap(f.swap);
  return s;
}

/// Bytes per entry of the sections Mesh_data models (0: not one of them).
inline std::uint64_t entry_bytes(int code, int ib, int rb) {
  switch (code) {
    case medit_code::vertices: return 3 * std::uint64_t(rb) + ib;
    case medit_code::edges: return 3 * std::uint64_t(ib);
    case medit_code::triangles: return 4 * std::uint64_t(ib);
    case medit_code::tetrahedra: return 5 * std::uint64_t(ib);
    case medit_code::prisms: return 7 * std::uint64_t(ib);
    case medit_code::corners:
    case medit_code::ridges:
    case medit_code::required_vertices:
    case medit_code::required_edges:
    case medit_code::required_triangles: return std::uint64_t(ib);
    default: return 0;
  }
}

inline const Meshb_section& section(const Meshb_layout& f, int code, const char* name) {
  const Meshb_section* s = f.find(code);
  if (!s) throw Error(f.path + ": no " + std::string(name) + " section");
  return *s;
}

inline std::string entry_range(const Meshb_section& s, std::uint64_t first, std::uint64_t count) {
  return "section " + s.name + " (keyword at byte " + std::to_string(s.record) + "), entries " +
         std::to_string(first + 1) + " to " + std::to_string(first + count) + " of " + std::to_string(s.count);
}

/// Elements [first, first + count) of `s`, indices checked against `bound` entries of the target section.
template <std::size_t N>
Meshb_elements<N> read_elements(const Meshb_layout& f, const Meshb_section& s, std::uint64_t first, std::uint64_t count,
                                std::uint64_t bound, const char* target) {
  if (first + count > std::uint64_t(s.count))
    throw Error(f.path + ": " + entry_range(s, first, count) + ": beyond the section");
  Reader in(f);
  std::vector<char> bytes;
  in.read(s.first + first * s.entry_bytes, count * s.entry_bytes, bytes, entry_range(s, first, count));
  Meshb_elements<N> e;
  e.first = first;
  e.vertices.resize(static_cast<std::size_t>(count));
  e.refs.resize(static_cast<std::size_t>(count));
  detail::Binary_scanner p = scanner(f, bytes);
  for (std::uint64_t i = 0; i < count; ++i) {
    for (std::size_t k = 0; k < N; ++k) {
      const std::int64_t v = p.read_integer(f.integer_bytes);
      if (v < 1 || std::uint64_t(v) > bound)
        throw Error(f.path + ": section " + s.name + ", entry " + std::to_string(first + i + 1) + ": index " +
                    std::to_string(v) + " is outside 1.." + std::to_string(bound) + " (" + target + ")");
      e.vertices[i][k] = std::uint64_t(v - 1);
    }
    const std::int64_t ref = p.read_integer(f.integer_bytes);
    e.refs[i] = detail::checked_ref(ref, [&](const std::string& m) {
      throw Error(f.path + ": section " + s.name + ", entry " + std::to_string(first + i + 1) + ": " + m);
    });
  }
  return e;
}

/// Vertices [first, first + count), appended to `out`.
inline void read_vertex_run(const Meshb_layout& f, Reader& in, const Meshb_section& s, std::uint64_t first,
                            std::uint64_t count, Meshb_points& out, std::vector<char>& bytes) {
  in.read(s.first + first * s.entry_bytes, count * s.entry_bytes, bytes, entry_range(s, first, count));
  detail::Binary_scanner p = scanner(f, bytes);
  for (std::uint64_t i = 0; i < count; ++i) {
    std::array<double, 3> x;
    for (int k = 0; k < 3; ++k) {
      x[k] = p.read_real(f.real_bytes);
      if (!std::isfinite(x[k]))
        throw Error(f.path + ": section Vertices, vertex " + std::to_string(first + i + 1) +
                    ": a coordinate is not a finite number");
    }
    const std::int64_t ref = p.read_integer(f.integer_bytes);
    out.refs.push_back(detail::checked_ref(ref, [&](const std::string& m) {
      throw Error(f.path + ": section Vertices, vertex " + std::to_string(first + i + 1) + ": " + m);
    }));
    out.ids.push_back(first + i);
    out.points.push_back(x);
  }
}

}  // namespace meshb_detail

/// The record headers of the .meshb file `path` (its content is not read):
/// each modelled section's count and offsets, checked to fit in the file.
inline Meshb_layout read_meshb_layout(const std::string& path) {
  using namespace meshb_detail;
  Meshb_layout f;
  f.path = path;
  {
    std::ifstream probe(path, std::ios::binary | std::ios::ate);
    if (!probe) throw Error(path + ": cannot open the file for reading");
    f.size = std::uint64_t(probe.tellg());
  }
  Reader in(f);
  std::vector<char> b;
  in.read(0, 8, b, "the binary header (the endianness code and the version)");
  {  // the Medit readers' header (the bytes from offset 0: its byte numbers are the file's)
    detail::Binary_scanner h(path, b.data(), b.size());
    const detail::Medit_binary_format m = detail::read_medit_binary_header(h);
    f.swap = h.swapped(), f.version = m.version;
    f.integer_bytes = m.integer_bytes, f.real_bytes = m.real_bytes, f.position_bytes = m.position_bytes;
  }
  std::uint64_t at = 8;
  bool dimension = false;
  for (;;) {
    in.read(at, 4, b, "a keyword code or End at byte " + std::to_string(at));
    const int kw = scanner(f, b).read<std::int32_t>();
    if (kw == medit_code::end) break;
    if (kw < 1 || kw > medit_code::largest_known)
      throw Error(path + ": byte " + std::to_string(at) + ": unknown keyword code " + std::to_string(kw) +
                  " (the file is corrupt or not a Medit file)");
    const std::string name = kw == medit_code::dimension ? std::string("Dimension")
                             : detail::medit_section_by_code(kw) != detail::Medit_section::none
                                 ? std::string(detail::medit_section_info(detail::medit_section_by_code(kw)).keyword)
                                 : "keyword " + std::to_string(kw);
    in.read(at + 4, std::uint64_t(f.position_bytes), b, "section " + name + " (keyword at byte " + std::to_string(at) + "): the next position");
    const std::int64_t next = scanner(f, b).read_integer(f.position_bytes);
    const std::uint64_t content = at + 4 + std::uint64_t(f.position_bytes);
    std::uint64_t end = 0;
    if (kw == medit_code::dimension) {
      in.read(content, 4, b, "section Dimension (keyword at byte " + std::to_string(at) + ")");
      const std::int32_t d = scanner(f, b).read<std::int32_t>();
      if (d != 3) throw Error(path + ": Dimension " + std::to_string(d) + " is not supported: expected 3");
      dimension = true;
      end = content + 4;
    } else if (const std::uint64_t eb = entry_bytes(kw, f.integer_bytes, f.real_bytes); eb > 0) {
      if (!dimension) throw Error(path + ": byte " + std::to_string(at) + ": expected the Dimension keyword before " + name);
      if (f.find(kw)) throw Error(path + ": byte " + std::to_string(at) + ": a second " + name + " section");
      in.read(content, std::uint64_t(f.integer_bytes), b, "section " + name + " (keyword at byte " + std::to_string(at) + "): its count");
      Meshb_section s;
      s.code = kw, s.name = name, s.record = at, s.entry_bytes = eb;
      s.count = scanner(f, b).read_integer(f.integer_bytes);
      s.first = content + std::uint64_t(f.integer_bytes);
      if (s.count < 0) throw Error(path + ": section " + name + ": a negative count " + std::to_string(s.count));
      const std::uint64_t fit = f.size > s.first ? (f.size - s.first) / eb : 0;
      if (std::uint64_t(s.count) > fit)
        throw Error(path + ": section " + name + " (keyword at byte " + std::to_string(at) + "): expected " +
                    std::to_string(s.count) + " entries of " + std::to_string(eb) + " bytes from byte " +
                    std::to_string(s.first) + ", the file (" + std::to_string(f.size) + " bytes) ends after " +
                    std::to_string(fit) + " of them (truncated)");
      end = s.first + std::uint64_t(s.count) * eb;
      f.sections.push_back(s);
    } else if (next == 0) {
      throw Error(path + ": " + name + " at byte " + std::to_string(at) +
                  " (not read by this library) has no position of the next record: cannot skip it");
    }
    if (next != 0) {
      if (std::uint64_t(next) < std::max(end, content) || std::uint64_t(next) > f.size)
        throw Error(path + ": section " + name + " (keyword at byte " + std::to_string(at) + "): the next record position " +
                    std::to_string(next) + " is outside " + std::to_string(std::max(end, content)) + ".." +
                    std::to_string(f.size) + " (truncated or corrupt)");
      at = std::uint64_t(next);
    } else {
      at = end;
    }
  }
  if (!dimension) throw Error(path + ": no Dimension keyword");
  return f;
}

/// Tetrahedra [first, first + count) (0-based entries), indices checked.
inline Meshb_range read_meshb_tetrahedra(const Meshb_layout& f, std::uint64_t first, std::uint64_t count) {
  const Meshb_section& s = meshb_detail::section(f, medit_code::tetrahedra, "Tetrahedra");
  return meshb_detail::read_elements<4>(f, s, first, count, std::uint64_t(f.count(medit_code::vertices)), "Vertices");
}

/// Vertices [first, first + count).
inline Meshb_points read_meshb_vertex_range(const Meshb_layout& f, std::uint64_t first, std::uint64_t count) {
  const Meshb_section& s = meshb_detail::section(f, medit_code::vertices, "Vertices");
  if (first + count > std::uint64_t(s.count))
    throw Error(f.path + ": " + meshb_detail::entry_range(s, first, count) + ": beyond the section");
  meshb_detail::Reader in(f);
  Meshb_points out;
  std::vector<char> bytes;
  meshb_detail::read_vertex_run(f, in, s, first, count, out, bytes);
  return out;
}

/// The vertices `ids` (0-based, sorted, unique), read in runs: ids closer
/// than `gap` entries are read in one run (the entries between are skipped).
inline Meshb_points read_meshb_vertices(const Meshb_layout& f, std::span<const std::uint64_t> ids, std::uint64_t gap = 64) {
  const Meshb_section& s = meshb_detail::section(f, medit_code::vertices, "Vertices");
  meshb_detail::Reader in(f);
  Meshb_points out, run;
  std::vector<char> bytes;
  for (std::size_t i = 0; i < ids.size();) {
    if (ids[i] >= std::uint64_t(s.count) || (i > 0 && ids[i] <= ids[i - 1]))
      throw Error(f.path + ": vertex " + std::to_string(ids[i] + 1) + " asked for: outside the section or not sorted");
    std::size_t j = i + 1;
    while (j < ids.size() && ids[j] > ids[j - 1] && ids[j] - ids[j - 1] <= gap && ids[j] < std::uint64_t(s.count)) ++j;
    run = Meshb_points();
    meshb_detail::read_vertex_run(f, in, s, ids[i], ids[j - 1] - ids[i] + 1, run, bytes);
    for (std::size_t k = i; k < j; ++k) {
      const std::size_t r = std::size_t(ids[k] - ids[i]);
      out.ids.push_back(ids[k]), out.points.push_back(run.points[r]), out.refs.push_back(run.refs[r]);
    }
    i = j;
  }
  return out;
}

/// Every modelled section but Vertices and Tetrahedra, whole (the surface:
/// edges, triangles, corners, ridges, required entities), indices checked
/// against the file's counts. `points` stays empty. Refuses prisms.
inline Mesh_data read_meshb_surface(const Meshb_layout& f) {
  using namespace meshb_detail;
  Mesh_data m;
  const std::uint64_t nv = std::uint64_t(f.count(medit_code::vertices));
  if (f.count(medit_code::prisms) > 0)
    throw Error(f.path + ": " + std::to_string(f.count(medit_code::prisms)) +
                " prisms: a mesh with prisms is read whole (read_mesh), not by section");
  auto to_index = [](const auto& e, auto& items) {
    items.reserve(e.vertices.size());
    for (const auto& a : e.vertices) {
      typename std::decay_t<decltype(items)>::value_type t;
      for (std::size_t k = 0; k < a.size(); ++k) t[k] = Index(a[k]);
      items.push_back(t);
    }
  };
  if (const Meshb_section* s = f.find(medit_code::edges)) {
    const auto e = read_elements<2>(f, *s, 0, std::uint64_t(s->count), nv, "Vertices");
    to_index(e, m.edges), m.edge_refs = e.refs;
  }
  if (const Meshb_section* s = f.find(medit_code::triangles)) {
    const auto e = read_elements<3>(f, *s, 0, std::uint64_t(s->count), nv, "Vertices");
    to_index(e, m.triangles), m.triangle_refs = e.refs;
  }
  Reader in(f);
  std::vector<char> bytes;
  auto list = [&](int code, std::uint64_t bound, const char* target, std::vector<Index>& items) {
    const Meshb_section* s = f.find(code);
    if (!s) return;
    in.read(s->first, std::uint64_t(s->count) * s->entry_bytes, bytes, entry_range(*s, 0, std::uint64_t(s->count)));
    detail::Binary_scanner p = scanner(f, bytes);
    for (std::int64_t i = 0; i < s->count; ++i) {
      const std::int64_t v = p.read_integer(f.integer_bytes);
      if (v < 1 || std::uint64_t(v) > bound)
        throw Error(f.path + ": section " + s->name + ", entry " + std::to_string(i + 1) + ": index " +
                    std::to_string(v) + " is outside 1.." + std::to_string(bound) + " (" + target + ")");
      items.push_back(Index(v - 1));
    }
  };
  list(medit_code::corners, nv, "Vertices", m.corners);
  list(medit_code::ridges, m.edges.size(), "Edges", m.ridges);
  list(medit_code::required_vertices, nv, "Vertices", m.required_vertices);
  list(medit_code::required_edges, m.edges.size(), "Edges", m.required_edges);
  list(medit_code::required_triangles, m.triangles.size(), "Triangles", m.required_triangles);
  return m;
}

}  // namespace Anisotropic_remeshing_3::io

#endif
