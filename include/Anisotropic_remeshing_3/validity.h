// Anisotropic_remeshing_3 — full validity check of a tetrahedral mesh.
//
// check_validity() takes a Mesh_data as the readers produce it and checks
// what the remesher relies on, and must hand back at the end (doc/design.md,
// "Non-negotiables"):
//   1. well-formed records: indices in range, no tetrahedron (triangle, edge)
//      with a repeated vertex, finite coordinates, reference arrays of the
//      right size;
//   2. every tetrahedron (a, b, c, d) strictly positive by the exact
//      predicate of predicates.h: CGAL::orientation(a, b, c, d) == POSITIVE,
//      i.e. det[b - a, c - a, d - a] > 0, the convention of Medit files;
//   3. no duplicate tetrahedra, no duplicate boundary triangles (same vertex
//      set in any order);
//   4. conformity: a face lies in at most two tetrahedra; a face of one
//      tetrahedron (outer boundary) and a face between two subdomains
//      (interface) are boundary triangles; every boundary triangle is a face
//      of a tetrahedron; two tetrahedra sharing a face lie on opposite sides
//      of it;
//   5. manifold outer boundary: every edge of the outer boundary surface is in
//      exactly two outer faces, and around every vertex the outer faces form a
//      single fan (the vertex link is one cycle);
//   6. the volume of each subdomain and of the whole mesh;
//   7. warnings (not errors): vertices used by no tetrahedron, distinct
//      vertices with the same coordinates.
//
// Messages name entities by their 1-based number, as mesh files count them
// (tetrahedron 1 is mesh.tetrahedra[0]); the summary says so.
//
// Cost: O(n log n) time and O(n) memory for n tetrahedra — faces are sorted
// as flat arrays of (3 sorted vertex indices, tetrahedron) keys, with no
// allocation per face — so millions of tetrahedra take seconds.
//
// Not checked: overlaps between tetrahedra that share no face (e.g. a mesh
// folded over itself, or a self-intersecting boundary). Those need geometric
// intersection tests; every local operation of the remesher keeps them out by
// checking orientations of the new tetrahedra.
#ifndef ANISOTROPIC_REMESHING_3_VALIDITY_H
#define ANISOTROPIC_REMESHING_3_VALIDITY_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/predicates.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The kinds of issues check_validity() reports (Validity_issue::kind).
namespace validity_kind {
// errors
inline constexpr std::string_view no_tetrahedra = "no_tetrahedra";
inline constexpr std::string_view size_mismatch = "size_mismatch";
inline constexpr std::string_view index_out_of_range = "index_out_of_range";
inline constexpr std::string_view repeated_vertex = "repeated_vertex";
inline constexpr std::string_view non_finite_coordinate = "non_finite_coordinate";
inline constexpr std::string_view inverted_tetrahedron = "inverted_tetrahedron";  // NEGATIVE
inline constexpr std::string_view flat_tetrahedron = "flat_tetrahedron";          // ZERO
inline constexpr std::string_view duplicate_tetrahedron = "duplicate_tetrahedron";
inline constexpr std::string_view duplicate_triangle = "duplicate_triangle";
inline constexpr std::string_view non_conforming_face = "non_conforming_face";  // in > 2 tets
inline constexpr std::string_view overlapping_tetrahedra = "overlapping_tetrahedra";
inline constexpr std::string_view missing_boundary_triangle = "missing_boundary_triangle";
inline constexpr std::string_view missing_interface_triangle = "missing_interface_triangle";
inline constexpr std::string_view orphan_triangle = "orphan_triangle";
inline constexpr std::string_view non_manifold_edge = "non_manifold_edge";
inline constexpr std::string_view non_manifold_vertex = "non_manifold_vertex";
// warnings
inline constexpr std::string_view unused_vertex = "unused_vertex";
inline constexpr std::string_view coincident_vertices = "coincident_vertices";
}  // namespace validity_kind

/// One problem found in a mesh.
struct Validity_issue {
  std::string kind;     // one of validity_kind
  std::string message;  // names the entities by 1-based number, says what is wrong
  Index entity = invalid_index;  // 0-based index of the main entity (tet, triangle, vertex...), if any
};

struct Validity_options {
  /// Every issue is counted, but at most this many messages are kept per kind.
  std::size_t max_reported_per_kind = 20;
  /// Whether every outer boundary face (and every interface face, see below)
  /// must be one of mesh.triangles. Unset: required iff the mesh has
  /// triangles — a file without a Triangles section has, as its boundary, the
  /// faces of one tetrahedron plus the interfaces, and is not reported for it.
  std::optional<bool> require_boundary_triangles;
  /// With boundary triangles required, also require them on faces between
  /// tetrahedra of different subdomain references.
  bool require_interface_triangles = true;
  /// Checks 5 (manifold outer boundary).
  bool check_manifold_boundary = true;
  /// Warnings.
  bool warn_unused_vertices = true;
  bool warn_coincident_vertices = true;
};

/// What check_validity() found. valid() is false iff some error was counted.
struct Validity_report {
  std::vector<Validity_issue> errors;    // at most max_reported_per_kind of each kind
  std::vector<Validity_issue> warnings;  // idem
  std::map<std::string, std::size_t> error_counts;    // kind -> number found (all of them)
  std::map<std::string, std::size_t> warning_counts;  // idem

  std::size_t vertex_count = 0, tetrahedron_count = 0, triangle_count = 0;
  std::size_t positive_tets = 0;   // exact orientation POSITIVE
  std::size_t negative_tets = 0;   // NEGATIVE
  std::size_t flat_tets = 0;       // ZERO
  std::size_t unchecked_tets = 0;  // bad indices or non-finite vertices: no orientation
  std::size_t outer_boundary_faces = 0;  // faces of exactly one tetrahedron
  std::size_t interface_faces = 0;       // faces of two tetrahedra of different subdomains
  std::size_t interior_faces = 0;        // faces of two tetrahedra of the same subdomain

  /// Sum of the signed volumes of the tetrahedra of each subdomain reference
  /// (double precision, compensated summation), and of all of them.
  std::map<int, double> volume_by_subdomain;
  double total_volume = 0.0;

  bool valid() const { return error_counts.empty(); }
  std::size_t error_count() const { return total(error_counts); }
  std::size_t warning_count() const { return total(warning_counts); }
  /// Number of errors (or warnings) of this kind found, reported or not.
  std::size_t count(std::string_view kind) const {
    for (const auto* counts : {&error_counts, &warning_counts}) {
      auto it = counts->find(std::string(kind));
      if (it != counts->end()) return it->second;
    }
    return 0;
  }

  /// Several lines: a verdict with the counts, then the kept messages.
  std::string summary() const;

 private:
  static std::size_t total(const std::map<std::string, std::size_t>& counts) {
    std::size_t n = 0;
    for (const auto& [kind, c] : counts) n += c;
    return n;
  }
};

namespace internal {
namespace validity {

/// Collects issues, counting all of them but keeping at most `cap` per kind.
class Issue_sink {
 public:
  Issue_sink(Validity_report& report, std::size_t cap) : report_(report), cap_(cap) {}

  void error(std::string_view kind, Index entity, const std::string& message) {
    add(report_.errors, report_.error_counts, kind, entity, message);
  }
  void warning(std::string_view kind, Index entity, const std::string& message) {
    add(report_.warnings, report_.warning_counts, kind, entity, message);
  }
  /// Whether the next issue of this kind would be kept: lets callers skip
  /// formatting messages that would be thrown away (millions of them, maybe).
  bool wants_error(std::string_view kind) const { return wants(report_.error_counts, kind); }
  bool wants_warning(std::string_view kind) const { return wants(report_.warning_counts, kind); }
  /// Counts one issue without a message (the cap was reached).
  void count_error(std::string_view kind) { ++report_.error_counts[std::string(kind)]; }
  void count_warning(std::string_view kind) { ++report_.warning_counts[std::string(kind)]; }

 private:
  bool wants(const std::map<std::string, std::size_t>& counts, std::string_view kind) const {
    auto it = counts.find(std::string(kind));
    return it == counts.end() || it->second < cap_;
  }
  void add(std::vector<Validity_issue>& list, std::map<std::string, std::size_t>& counts,
           std::string_view kind, Index entity, const std::string& message) {
    std::size_t& n = counts[std::string(kind)];
    if (n < cap_) list.push_back(Validity_issue{std::string(kind), message, entity});
    ++n;
  }

  Validity_report& report_;
  std::size_t cap_;
};

/// 1-based number of a 0-based index, wide enough for invalid_index + 1.
inline unsigned long long number(std::size_t i) { return static_cast<unsigned long long>(i) + 1; }

template <std::size_t N>
std::string vertex_list(const std::array<Index, N>& v) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ' ';
    s += std::to_string(number(v[i]));
  }
  return s;
}

inline std::string orientation_name(CGAL::Orientation o) {
  return o == CGAL::POSITIVE ? "POSITIVE" : (o == CGAL::NEGATIVE ? "NEGATIVE" : "ZERO");
}

/// Sorts three indices in place; returns +1 if that took an even number of
/// swaps, -1 if odd (the parity of the permutation undone).
inline int sort3_parity(std::array<Index, 3>& v) {
  int parity = 1;
  if (v[0] > v[1]) std::swap(v[0], v[1]), parity = -parity;
  if (v[1] > v[2]) std::swap(v[1], v[2]), parity = -parity;
  if (v[0] > v[1]) std::swap(v[0], v[1]), parity = -parity;
  return parity;
}

/// Neumaier's compensated sum: volumes of millions of small tetrahedra add
/// up without losing the digits that tell whether a subdomain kept its volume.
struct Compensated_sum {
  double sum = 0.0, compensation = 0.0;
  void add(double x) {
    const double t = sum + x;
    compensation += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

/// A face of a tetrahedron, keyed by its sorted vertices.
struct Face_record {
  std::array<Index, 3> v;  // sorted
  Index tet;
  // Exact orientation of (v[0], v[1], v[2], opposite vertex): which side of
  // the face the tetrahedron lies on (0 if the tetrahedron is flat or was
  // not oriented). Derived from the tetrahedron's orientation and the parity
  // of the vertex permutation, so it costs no extra predicate.
  std::int8_t side;
};

/// Union-find with path halving, over corners (face, vertex) of outer faces.
class Disjoint_sets {
 public:
  explicit Disjoint_sets(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<Index>(i);
  }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace validity
}  // namespace internal

/// Checks a tetrahedral mesh; see the top of this file for what is checked.
inline Validity_report check_validity(const Mesh_data& mesh, const Validity_options& options = {}) {
  using namespace internal::validity;
  namespace kind = validity_kind;
  using Point = std::array<double, 3>;

  Validity_report report;
  Issue_sink sink(report, options.max_reported_per_kind);

  const std::size_t nv = mesh.points.size();
  const std::size_t nt = mesh.tetrahedra.size();
  const std::size_t nf = mesh.triangles.size();
  const std::size_t ne = mesh.edges.size();
  report.vertex_count = nv;
  report.tetrahedron_count = nt;
  report.triangle_count = nf;
  const bool require_triangles = options.require_boundary_triangles.value_or(nf > 0);

  if (nt == 0) sink.error(kind::no_tetrahedra, invalid_index, "the mesh has no tetrahedra");

  // ---- 1. well-formed records ----------------------------------------------
  // Reference arrays may be empty (all references 0) or have one entry each.
  auto check_size = [&](const char* name, std::size_t size, std::size_t expected,
                        const char* entities) {
    if (size != 0 && size != expected)
      sink.error(kind::size_mismatch, invalid_index,
                 std::string(name) + " has " + std::to_string(size) + " entries for " +
                     std::to_string(expected) + " " + entities);
  };
  check_size("point_refs", mesh.point_refs.size(), nv, "vertices");
  check_size("tetrahedron_refs", mesh.tetrahedron_refs.size(), nt, "tetrahedra");
  check_size("triangle_refs", mesh.triangle_refs.size(), nf, "triangles");
  check_size("edge_refs", mesh.edge_refs.size(), ne, "edges");
  auto subdomain = [&](std::size_t t) {
    return t < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[t] : 0;
  };

  std::vector<std::uint8_t> finite(nv, 1);
  for (std::size_t i = 0; i < nv; ++i) {
    const Point& p = mesh.points[i];
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
    finite[i] = 0;
    if (sink.wants_error(kind::non_finite_coordinate)) {
      std::ostringstream s;
      s << "vertex " << number(i) << ": non-finite coordinate (" << p[0] << ", " << p[1] << ", "
        << p[2] << ")";
      sink.error(kind::non_finite_coordinate, static_cast<Index>(i), s.str());
    } else {
      sink.count_error(kind::non_finite_coordinate);
    }
  }

  // Checks indices of one record against `limit` and for repeats; returns
  // whether it is well formed.
  auto check_record = [&](const auto& v, std::size_t i, const char* what, std::size_t limit,
                          const char* limit_name) {
    bool ok = true;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (v[k] < limit) continue;
      ok = false;
      if (sink.wants_error(kind::index_out_of_range))
        sink.error(kind::index_out_of_range, static_cast<Index>(i),
                   std::string(what) + " " + std::to_string(number(i)) + " (vertices " +
                       vertex_list(v) + "): vertex " + std::to_string(number(v[k])) +
                       " out of range (the mesh has " + std::to_string(limit) + " " + limit_name +
                       ")");
      else
        sink.count_error(kind::index_out_of_range);
    }
    for (std::size_t a = 0; a < v.size(); ++a)
      for (std::size_t b = a + 1; b < v.size(); ++b)
        if (v[a] == v[b]) {
          if (ok) {  // one message per record
            if (sink.wants_error(kind::repeated_vertex))
              sink.error(kind::repeated_vertex, static_cast<Index>(i),
                         std::string(what) + " " + std::to_string(number(i)) + " (vertices " +
                             vertex_list(v) + "): vertex " + std::to_string(number(v[a])) +
                             " appears twice");
            else
              sink.count_error(kind::repeated_vertex);
          }
          ok = false;
        }
    return ok;
  };

  std::vector<std::uint8_t> tet_ok(nt);
  std::vector<std::uint8_t> used(nv, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    tet_ok[t] = check_record(mesh.tetrahedra[t], t, "tetrahedron", nv, "vertices");
    for (Index v : mesh.tetrahedra[t])
      if (v < nv) used[v] = 1;
  }
  std::vector<std::uint8_t> tri_ok(nf);
  for (std::size_t f = 0; f < nf; ++f)
    tri_ok[f] = check_record(mesh.triangles[f], f, "triangle", nv, "vertices");
  for (std::size_t e = 0; e < ne; ++e) check_record(mesh.edges[e], e, "edge", nv, "vertices");

  // Lists of indices into points, edges or triangles.
  auto check_list = [&](const std::vector<Index>& list, const char* list_name,
                        std::size_t limit, const char* limit_name) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] < limit) continue;
      if (sink.wants_error(kind::index_out_of_range))
        sink.error(kind::index_out_of_range, static_cast<Index>(i),
                   std::string(list_name) + " entry " + std::to_string(number(i)) + ": " +
                       std::to_string(number(list[i])) + " out of range (the mesh has " +
                       std::to_string(limit) + " " + limit_name + ")");
      else
        sink.count_error(kind::index_out_of_range);
    }
  };
  check_list(mesh.corners, "corners", nv, "vertices");
  check_list(mesh.required_vertices, "required_vertices", nv, "vertices");
  check_list(mesh.ridges, "ridges", ne, "edges");
  check_list(mesh.required_edges, "required_edges", ne, "edges");
  check_list(mesh.required_triangles, "required_triangles", nf, "triangles");

  // ---- 2. exact orientation, and 6. volumes ----------------------------------
  std::vector<std::int8_t> tet_sign(nt, 0);
  {
    std::map<int, Compensated_sum> six_volume;  // sums of determinants: divide by 6 once
    Compensated_sum six_total;
    auto cached = six_volume.end();
    for (std::size_t t = 0; t < nt; ++t) {
      if (!tet_ok[t]) {
        ++report.unchecked_tets;
        continue;
      }
      const auto& v = mesh.tetrahedra[t];
      if (!(finite[v[0]] && finite[v[1]] && finite[v[2]] && finite[v[3]])) {
        ++report.unchecked_tets;
        continue;
      }
      const Point &a = mesh.points[v[0]], &b = mesh.points[v[1]], &c = mesh.points[v[2]],
                  &d = mesh.points[v[3]];
      const CGAL::Orientation o = orientation(a, b, c, d);
      tet_sign[t] = static_cast<std::int8_t>(o);
      if (o == CGAL::POSITIVE) {
        ++report.positive_tets;
      } else {
        const bool flat = (o == CGAL::ZERO);
        ++(flat ? report.flat_tets : report.negative_tets);
        const std::string_view k = flat ? kind::flat_tetrahedron : kind::inverted_tetrahedron;
        if (sink.wants_error(k))
          sink.error(k, static_cast<Index>(t),
                     "tetrahedron " + std::to_string(number(t)) + " (vertices " + vertex_list(v) +
                         "): not positively oriented (orientation " + orientation_name(o) + ")");
        else
          sink.count_error(k);
      }
      const int ref = subdomain(t);
      if (cached == six_volume.end() || cached->first != ref)
        cached = six_volume.try_emplace(ref).first;
      const double det = orientation_determinant(a, b, c, d);
      cached->second.add(det);
      six_total.add(det);
    }
    for (const auto& [ref, sum] : six_volume) report.volume_by_subdomain[ref] = sum.value() / 6.0;
    report.total_volume = six_total.value() / 6.0;
  }

  // ---- 3. duplicates --------------------------------------------------------
  // A later copy of a tetrahedron is reported once and left out of the face
  // analysis, so it does not also show up as four non-conforming faces.
  std::vector<std::uint8_t> in_faces = tet_ok;
  {
    struct Tet_key {
      std::array<Index, 4> v;
      Index tet;
    };
    std::vector<Tet_key> keys;
    keys.reserve(nt);
    for (std::size_t t = 0; t < nt; ++t) {
      if (!tet_ok[t]) continue;
      Tet_key k{mesh.tetrahedra[t], static_cast<Index>(t)};
      std::sort(k.v.begin(), k.v.end());
      keys.push_back(k);
    }
    std::sort(keys.begin(), keys.end(), [](const Tet_key& a, const Tet_key& b) {
      // Element by element (std::array's != and < went through memcmp and
      // lexicographical_compare: most of this check's time). Same order.
      return std::tie(a.v[0], a.v[1], a.v[2], a.v[3], a.tet) < std::tie(b.v[0], b.v[1], b.v[2], b.v[3], b.tet);
    });
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].v != keys[i - 1].v) continue;
      std::size_t first = i - 1;
      while (first > 0 && keys[first - 1].v == keys[i].v) --first;
      const Index t = keys[i].tet, original = keys[first].tet;
      in_faces[t] = 0;
      if (sink.wants_error(kind::duplicate_tetrahedron))
        sink.error(kind::duplicate_tetrahedron, t,
                   "tetrahedron " + std::to_string(number(t)) + " (vertices " +
                       vertex_list(mesh.tetrahedra[t]) + "): same vertices as tetrahedron " +
                       std::to_string(number(original)) + " (vertices " +
                       vertex_list(mesh.tetrahedra[original]) + ")");
      else
        sink.count_error(kind::duplicate_tetrahedron);
    }
  }

  // Triangle keys, sorted; later copies are duplicates and are not matched.
  struct Triangle_key {
    std::array<Index, 3> v;
    Index tri;
  };
  std::vector<Triangle_key> triangle_keys;
  std::vector<std::uint8_t> triangle_first(nf, 0);  // well formed and not a later copy
  {
    triangle_keys.reserve(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      if (!tri_ok[f]) continue;
      Triangle_key k{mesh.triangles[f], static_cast<Index>(f)};
      sort3_parity(k.v);
      triangle_keys.push_back(k);
    }
    std::sort(triangle_keys.begin(), triangle_keys.end(),
              [](const Triangle_key& a, const Triangle_key& b) {
                return std::tie(a.v[0], a.v[1], a.v[2], a.tri) < std::tie(b.v[0], b.v[1], b.v[2], b.tri);
              });
    std::size_t kept = 0;
    for (std::size_t i = 0; i < triangle_keys.size(); ++i) {
      if (i > 0 && triangle_keys[i].v == triangle_keys[kept - 1].v) {
        const Index f = triangle_keys[i].tri, original = triangle_keys[kept - 1].tri;
        if (sink.wants_error(kind::duplicate_triangle))
          sink.error(kind::duplicate_triangle, f,
                     "triangle " + std::to_string(number(f)) + " (vertices " +
                         vertex_list(mesh.triangles[f]) + "): same vertices as triangle " +
                         std::to_string(number(original)) + " (vertices " +
                         vertex_list(mesh.triangles[original]) + ")");
        else
          sink.count_error(kind::duplicate_triangle);
        continue;
      }
      triangle_first[triangle_keys[i].tri] = 1;
      triangle_keys[kept++] = triangle_keys[i];
    }
    triangle_keys.resize(kept);
  }

  // ---- 4. conformity --------------------------------------------------------
  std::vector<std::array<Index, 3>> outer_faces;  // faces of exactly one tetrahedron
  {
    std::vector<Face_record> faces;
    faces.reserve(4 * nt);
    for (std::size_t t = 0; t < nt; ++t) {
      if (!in_faces[t]) continue;
      const auto& v = mesh.tetrahedra[t];
      for (int i = 0; i < 4; ++i) {
        // The face opposite local vertex i, in increasing local order, then
        // vertex i: (v0..v3) -> (others, v_i) takes 3 - i transpositions.
        std::array<Index, 3> f;
        for (int j = 0, k = 0; j < 4; ++j)
          if (j != i) f[k++] = v[j];
        const int parity = sort3_parity(f) * ((3 - i) % 2 == 0 ? 1 : -1);
        faces.push_back(Face_record{f, static_cast<Index>(t),
                                    static_cast<std::int8_t>(parity * tet_sign[t])});
      }
    }
    std::sort(faces.begin(), faces.end(), [](const Face_record& a, const Face_record& b) {
      return std::tie(a.v[0], a.v[1], a.v[2], a.tet) < std::tie(b.v[0], b.v[1], b.v[2], b.tet);
    });

    std::vector<std::uint8_t> matched(nf, 0);
    std::size_t next_triangle = 0;  // merge cursor into triangle_keys (both sorted)
    auto face_name = [](const std::array<Index, 3>& f) {
      return "face (vertices " + vertex_list(f) + ")";
    };
    auto tet_name = [&](Index t) {
      return "tetrahedron " + std::to_string(number(t)) + " (subdomain " +
             std::to_string(subdomain(t)) + ")";
    };

    for (std::size_t begin = 0, end = 0; begin < faces.size(); begin = end) {
      const std::array<Index, 3>& key = faces[begin].v;
      end = begin + 1;
      while (end < faces.size() && faces[end].v == key) ++end;
      const std::size_t shared_by = end - begin;

      while (next_triangle < triangle_keys.size() && triangle_keys[next_triangle].v < key)
        ++next_triangle;
      const bool is_triangle =
          next_triangle < triangle_keys.size() && triangle_keys[next_triangle].v == key;
      if (is_triangle) matched[triangle_keys[next_triangle].tri] = 1;

      if (shared_by == 1) {
        ++report.outer_boundary_faces;
        outer_faces.push_back(key);
        if (require_triangles && !is_triangle) {
          if (sink.wants_error(kind::missing_boundary_triangle))
            sink.error(kind::missing_boundary_triangle, faces[begin].tet,
                       face_name(key) + " of " + tet_name(faces[begin].tet) +
                           ": on the boundary (a face of one tetrahedron) but not a boundary "
                           "triangle");
          else
            sink.count_error(kind::missing_boundary_triangle);
        }
      } else if (shared_by == 2) {
        const Face_record &f1 = faces[begin], &f2 = faces[begin + 1];
        if (f1.side != 0 && f1.side == f2.side) {
          if (sink.wants_error(kind::overlapping_tetrahedra))
            sink.error(kind::overlapping_tetrahedra, f2.tet,
                       "tetrahedra " + std::to_string(number(f1.tet)) + " and " +
                           std::to_string(number(f2.tet)) + " share " + face_name(key) +
                           " but lie on the same side of it (they overlap)");
          else
            sink.count_error(kind::overlapping_tetrahedra);
        }
        if (subdomain(f1.tet) != subdomain(f2.tet)) {
          ++report.interface_faces;
          if (require_triangles && options.require_interface_triangles && !is_triangle) {
            if (sink.wants_error(kind::missing_interface_triangle))
              sink.error(kind::missing_interface_triangle, f1.tet,
                         face_name(key) + " between " + tet_name(f1.tet) + " and " +
                             tet_name(f2.tet) +
                             ": an interface between subdomains but not a boundary triangle");
            else
              sink.count_error(kind::missing_interface_triangle);
          }
        } else {
          ++report.interior_faces;
        }
      } else {
        if (sink.wants_error(kind::non_conforming_face)) {
          std::string tets;
          for (std::size_t i = begin; i < end && i < begin + 8; ++i) {
            if (i > begin) tets += ' ';
            tets += std::to_string(number(faces[i].tet));
          }
          if (shared_by > 8) tets += " ...";
          sink.error(kind::non_conforming_face, faces[begin].tet,
                     face_name(key) + ": shared by " + std::to_string(shared_by) +
                         " tetrahedra (" + tets + "), at most 2 allowed");
        } else {
          sink.count_error(kind::non_conforming_face);
        }
      }
    }

    // In index order, so messages read in the order of the file.
    for (std::size_t f = 0; f < nf; ++f) {
      if (!triangle_first[f] || matched[f]) continue;
      if (sink.wants_error(kind::orphan_triangle))
        sink.error(kind::orphan_triangle, static_cast<Index>(f),
                   "triangle " + std::to_string(number(f)) + " (vertices " +
                       vertex_list(mesh.triangles[f]) + "): not a face of any tetrahedron");
      else
        sink.count_error(kind::orphan_triangle);
    }
  }

  // ---- 5. manifold outer boundary -------------------------------------------
  if (options.check_manifold_boundary && !outer_faces.empty()) {
    struct Edge_record {
      Index a, b;  // a < b
      Index face;  // index into outer_faces
    };
    std::vector<Edge_record> edges;
    edges.reserve(3 * outer_faces.size());
    for (std::size_t f = 0; f < outer_faces.size(); ++f) {
      const auto& v = outer_faces[f];  // sorted
      edges.push_back({v[0], v[1], static_cast<Index>(f)});
      edges.push_back({v[0], v[2], static_cast<Index>(f)});
      edges.push_back({v[1], v[2], static_cast<Index>(f)});
    }
    std::sort(edges.begin(), edges.end(), [](const Edge_record& x, const Edge_record& y) {
      if (x.a != y.a) return x.a < y.a;
      if (x.b != y.b) return x.b < y.b;
      return x.face < y.face;
    });

    // A corner is (outer face, one of its vertices): 3 f + local index. Two
    // faces sharing a manifold edge (a, b) are adjacent in the link of a and
    // in the link of b; the link of a vertex is one cycle iff its corners end
    // up in one set.
    Disjoint_sets corners(3 * outer_faces.size());
    auto corner = [&](Index f, Index vertex) {
      const auto& v = outer_faces[f];
      return 3 * f + (v[0] == vertex ? 0 : (v[1] == vertex ? 1 : 2));
    };
    std::vector<std::uint8_t> on_bad_edge(nv, 0);
    for (std::size_t begin = 0, end = 0; begin < edges.size(); begin = end) {
      end = begin + 1;
      while (end < edges.size() && edges[end].a == edges[begin].a &&
             edges[end].b == edges[begin].b)
        ++end;
      const Index a = edges[begin].a, b = edges[begin].b;
      if (end - begin == 2) {
        const Index f1 = edges[begin].face, f2 = edges[begin + 1].face;
        corners.unite(corner(f1, a), corner(f2, a));
        corners.unite(corner(f1, b), corner(f2, b));
        continue;
      }
      // The vertices of a bad edge are not reported again as bad vertices.
      on_bad_edge[a] = on_bad_edge[b] = 1;
      if (sink.wants_error(kind::non_manifold_edge))
        sink.error(kind::non_manifold_edge, a,
                   "edge (vertices " + std::to_string(number(a)) + " " +
                       std::to_string(number(b)) + "): in " + std::to_string(end - begin) +
                       " outer boundary faces, a manifold boundary has exactly 2");
      else
        sink.count_error(kind::non_manifold_edge);
    }

    std::vector<Index> fans(nv, 0);  // connected fans of outer faces around each vertex
    for (std::size_t c = 0; c < 3 * outer_faces.size(); ++c)
      if (corners.find(static_cast<Index>(c)) == c) ++fans[outer_faces[c / 3][c % 3]];
    for (std::size_t v = 0; v < nv; ++v) {
      if (fans[v] <= 1 || on_bad_edge[v]) continue;
      if (sink.wants_error(kind::non_manifold_vertex))
        sink.error(kind::non_manifold_vertex, static_cast<Index>(v),
                   "vertex " + std::to_string(number(v)) + ": the outer boundary faces around it "
                       "form " + std::to_string(fans[v]) +
                       " separate fans (its link is not a single cycle), a manifold boundary "
                       "has 1");
      else
        sink.count_error(kind::non_manifold_vertex);
    }
  }

  // ---- 7. warnings ------------------------------------------------------------
  if (options.warn_unused_vertices) {
    for (std::size_t v = 0; v < nv; ++v) {
      if (used[v]) continue;
      if (sink.wants_warning(kind::unused_vertex))
        sink.warning(kind::unused_vertex, static_cast<Index>(v),
                     "vertex " + std::to_string(number(v)) + ": used by no tetrahedron");
      else
        sink.count_warning(kind::unused_vertex);
    }
  }
  if (options.warn_coincident_vertices && nv > 1) {
    std::vector<Index> order;
    order.reserve(nv);
    for (std::size_t v = 0; v < nv; ++v)
      if (finite[v]) order.push_back(static_cast<Index>(v));
    std::sort(order.begin(), order.end(), [&](Index x, Index y) {
      return mesh.points[x] != mesh.points[y] ? mesh.points[x] < mesh.points[y] : x < y;
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (mesh.points[order[i]] != mesh.points[order[i - 1]]) continue;
      std::size_t first = i - 1;
      while (first > 0 && mesh.points[order[first - 1]] == mesh.points[order[i]]) --first;
      if (sink.wants_warning(kind::coincident_vertices)) {
        const Point& p = mesh.points[order[i]];
        std::ostringstream s;
        s.precision(17);
        s << "vertex " << number(order[i]) << ": same coordinates as vertex "
          << number(order[first]) << " (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
        sink.warning(kind::coincident_vertices, order[i], s.str());
      } else {
        sink.count_warning(kind::coincident_vertices);
      }
    }
  }

  return report;
}

inline std::string Validity_report::summary() const {
  std::ostringstream s;
  s.precision(15);
  s << (valid() ? "valid" : "invalid") << " tetrahedral mesh: " << vertex_count << " vertices, "
    << tetrahedron_count << " tetrahedra (" << positive_tets << " positive";
  if (negative_tets) s << ", " << negative_tets << " inverted";
  if (flat_tets) s << ", " << flat_tets << " flat";
  if (unchecked_tets) s << ", " << unchecked_tets << " not oriented";
  s << "), " << triangle_count << " boundary triangles; " << outer_boundary_faces
    << " outer boundary faces, " << interface_faces << " interface faces; volume " << total_volume;
  if (!volume_by_subdomain.empty()) {
    s << " (";
    bool first = true;
    for (const auto& [ref, volume] : volume_by_subdomain) {
      s << (first ? "" : ", ") << "subdomain " << ref << ": " << volume;
      first = false;
    }
    s << ")";
  }
  s << "\n";
  auto list = [&](const char* label, const std::map<std::string, std::size_t>& counts,
                  const std::vector<Validity_issue>& issues) {
    if (counts.empty()) return;
    std::size_t n = 0;
    for (const auto& [kind, c] : counts) n += c;
    s << n << " " << label << (n == 1 ? "" : "s") << " (";
    bool first = true;
    for (const auto& [kind, c] : counts) {
      s << (first ? "" : ", ") << kind << ": " << c;
      first = false;
    }
    s << "); entities are numbered from 1, as in mesh files\n";
    for (const auto& issue : issues) s << "  " << label << ": " << issue.message << "\n";
    for (const auto& [kind, c] : counts) {
      std::size_t shown = 0;
      for (const auto& issue : issues) shown += (issue.kind == kind);
      if (shown < c)
        s << "  (" << c - shown << " more " << kind << " " << label << (c - shown == 1 ? "" : "s")
          << " not listed)\n";
    }
  };
  list("error", error_counts, errors);
  list("warning", warning_counts, warnings);
  return s.str();
}

/// Checks `mesh` and throws Error if it is invalid, with `what` (e.g. the file
/// name) and the summary as message. Readers' callers use it to refuse
/// inverted or duplicate tetrahedra and non-manifold boundaries up front.
inline void throw_if_invalid(const Mesh_data& mesh, const std::string& what,
                             const Validity_options& options = {}) {
  const Validity_report report = check_validity(mesh, options);
  if (!report.valid()) throw Error(what + ": " + report.summary());
}

}  // namespace Anisotropic_remeshing_3

#endif
