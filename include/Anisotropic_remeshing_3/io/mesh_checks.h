// Anisotropic_remeshing_3 — the checks every writer and reader shares: index
// ranges of a section read before the one it points into
// (detail::check_indices_late), whether a Mesh_data can be written
// (detail::check_writable: a writer must never produce a file its reader
// would reject), references defaulting to 0 (detail::ref_or_zero) and the
// names of solution field kinds in messages (detail::field_kind_name).
#ifndef ANISOTROPIC_REMESHING_3_IO_MESH_CHECKS_H
#define ANISOTROPIC_REMESHING_3_IO_MESH_CHECKS_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/scanners.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::io {

namespace detail {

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

inline const char* field_kind_name(Field_kind k) {
  switch (k) {
    case Field_kind::scalar: return "scalar";
    case Field_kind::vector: return "vector";
    default: return "symmetric tensor";
  }
}

}  // namespace detail

}  // namespace Anisotropic_remeshing_3::io

#endif
