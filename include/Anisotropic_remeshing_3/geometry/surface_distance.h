// Anisotropic_remeshing_3 — how far a mesh's boundary is from its true
// geometry: for every boundary patch the geometry has a surface for, the
// distance to that surface of the patch's vertices, of its triangles'
// centroids and of its edges' midpoints (`ar3 distance`, the Hausdorff
// benchmark benchmark/surface_hausd.sh).
//
// The distance of a point p to patch k's surface is |p − g.project(k, p).point|.
// Vertices of the mesh lie on the surface when the remesher projects them; the
// centroids and mid-edge points measure the chordal deviation the Hausdorff
// tolerance bounds (a chord of length h on a circle of radius R has sagitta
// h²/(8R) at its midpoint).
//
// Each patch counts its own vertices and edges: a vertex or an edge on a ridge
// between patches i and j is measured once against each of the two surfaces.
// An edge shared by two triangles of the same patch is measured once.
// The totals sum the counts over the reported patches, take the largest of
// their maxima and the count-weighted mean of their means.
//
// Any Surface_geometry_3 works: Analytic_geometry_3 (a --geometry file) or
// Reference_surface_3 (geometry/reference_surface_3.h, include it yourself).
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_SURFACE_DISTANCE_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_SURFACE_DISTANCE_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>  // Surface_geometry_3, Surface_projection
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The largest and the mean of a set of distances, and their count.
struct Distance_summary {
  std::size_t count = 0;
  double max = 0.0;   ///< 0 when count is 0
  double mean = 0.0;  ///< 0 when count is 0
};

/// The distances of one boundary patch to its surface.
struct Patch_surface_distance {
  int patch = 0;                ///< the patch id (triangle ref); 0 in the totals
  std::size_t triangles = 0;    ///< boundary triangles of the patch
  Distance_summary vertices;    ///< the distinct vertices of the patch's triangles
  Distance_summary centroids;   ///< one per triangle: (a + b + c)/3
  Distance_summary midpoints;   ///< one per distinct edge of the patch: (a + b)/2
  std::size_t ambiguous = 0;    ///< points whose closest point is not unique (on an axis, at a centre)
  Index worst_triangle = invalid_index;  ///< index in Mesh_data::triangles of the largest centroid distance
};

/// surface_distance(): the patches in increasing id order, then their totals.
struct Surface_distance_report {
  std::size_t mesh_vertices = 0;
  std::size_t mesh_tetrahedra = 0;
  std::size_t mesh_triangles = 0;       ///< all boundary triangles, reported patches or not
  std::vector<Patch_surface_distance> patches;  ///< only the patches the geometry has
  Patch_surface_distance total;         ///< over `patches` (patch = 0, worst_triangle: the worst overall)
  /// The report of patch `id`, or nullptr when it is not reported.
  const Patch_surface_distance* find(int id) const {
    for (const Patch_surface_distance& p : patches)
      if (p.patch == id) return &p;
    return nullptr;
  }
};

namespace surface_distance_detail {

/// Accumulates a max and a mean.
struct Accumulator {
  std::size_t count = 0;
  double max = 0.0, sum = 0.0;
  void add(double d) {
    ++count;
    max = std::max(max, d);
    sum += d;
  }
  Distance_summary summary() const { return {count, max, count ? sum / double(count) : 0.0}; }
};

/// Count-weighted merge of summaries.
inline void merge(Distance_summary& into, const Distance_summary& s) {
  const std::size_t n = into.count + s.count;
  if (n == 0) return;
  into.mean = (into.mean * double(into.count) + s.mean * double(s.count)) / double(n);
  into.max = std::max(into.max, s.max);
  into.count = n;
}


/// x in %.3e, for the text report.
inline std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", x);
  return text;
}

/// A summary as a JSON object.
inline nlohmann::ordered_json summary_json(const Distance_summary& s) {
  return {{"count", s.count}, {"max", s.max}, {"mean", s.mean}};
}

/// A patch's figures as a JSON object (with its id when `with_id`).
inline nlohmann::ordered_json patch_json(const Patch_surface_distance& p, bool with_id) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (with_id) j["patch"] = p.patch;
  j["triangles"] = p.triangles;
  j["vertices"] = summary_json(p.vertices);
  j["centroids"] = summary_json(p.centroids);
  j["midpoints"] = summary_json(p.midpoints);
  j["ambiguous"] = p.ambiguous;
  if (p.worst_triangle == invalid_index) j["worst_triangle"] = nullptr;
  else j["worst_triangle"] = p.worst_triangle;
  return j;
}

inline std::string patch_text(const std::string& name, const Patch_surface_distance& p) {
  std::string s = name + ": " + std::to_string(p.triangles) + " triangles, " + std::to_string(p.vertices.count) +
                  " vertices, " + std::to_string(p.midpoints.count) + " edges; distance to the surface, max / mean:" +
                  " vertices " + short_number(p.vertices.max) + " / " + short_number(p.vertices.mean) +
                  ", centroids " + short_number(p.centroids.max) + " / " + short_number(p.centroids.mean) +
                  ", edge midpoints " + short_number(p.midpoints.max) + " / " + short_number(p.midpoints.mean);
  if (p.ambiguous) s += " (" + std::to_string(p.ambiguous) + " ambiguous projections)";
  return s;
}

}  // namespace surface_distance_detail

/// The distance of `mesh`'s boundary to `geometry`, for every boundary patch
/// (triangle ref; a triangle without a ref is patch 0) the geometry has.
/// Patches the geometry lacks are not reported; a geometry patch the mesh
/// lacks is not reported either. Throws Error on a triangle with a vertex
/// index out of range.
template <Surface_geometry_3 G>
Surface_distance_report surface_distance(const Mesh_data& mesh, const G& geometry) {
  using surface_distance_detail::Accumulator;
  Surface_distance_report report;
  report.mesh_vertices = mesh.points.size();
  report.mesh_tetrahedra = mesh.tetrahedra.size();
  report.mesh_triangles = mesh.triangles.size();

  // The triangles of every patch the geometry has.
  std::map<int, std::vector<Index>> by_patch;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int patch = t < mesh.triangle_refs.size() ? mesh.triangle_refs[t] : 0;
    for (Index v : mesh.triangles[t])
      if (v >= mesh.points.size())
        throw Error("surface_distance: triangle " + std::to_string(t + 1) + " has vertex " + std::to_string(v + 1) +
                    " of " + std::to_string(mesh.points.size()));
    auto it = by_patch.find(patch);
    if (it == by_patch.end()) {
      if (!geometry.has_patch(patch)) continue;
      it = by_patch.emplace(patch, std::vector<Index>{}).first;
    }
    it->second.push_back(static_cast<Index>(t));
  }

  const auto point = [&](Index v) {
    const auto& p = mesh.points[v];
    return Vector_3(p[0], p[1], p[2]);
  };
  double worst = -1.0;
  for (const auto& [patch, triangles] : by_patch) {
    Patch_surface_distance r;
    r.patch = patch;
    r.triangles = triangles.size();
    std::size_t ambiguous = 0;
    const auto distance = [&, patch = patch](const Vector_3& p) {  // a structured binding: clang 14 captures it by name only
      const Surface_projection q = geometry.project(patch, p);
      if (q.ambiguous) ++ambiguous;
      return (p - q.point).norm();
    };
    Accumulator vertices, centroids, midpoints;
    std::set<Index> seen_vertices;
    std::set<std::pair<Index, Index>> seen_edges;
    double patch_worst = -1.0;
    for (Index t : triangles) {
      const auto& tri = mesh.triangles[t];
      for (int i = 0; i < 3; ++i) {
        const Index a = tri[i], b = tri[(i + 1) % 3];
        if (seen_vertices.insert(a).second) vertices.add(distance(point(a)));
        if (seen_edges.insert(std::minmax(a, b)).second) midpoints.add(distance(0.5 * (point(a) + point(b))));
      }
      const double d = distance((point(tri[0]) + point(tri[1]) + point(tri[2])) / 3.0);
      centroids.add(d);
      if (d > patch_worst) {
        patch_worst = d;
        r.worst_triangle = t;
      }
    }
    r.vertices = vertices.summary();
    r.centroids = centroids.summary();
    r.midpoints = midpoints.summary();
    r.ambiguous = ambiguous;

    using surface_distance_detail::merge;
    report.total.triangles += r.triangles;
    merge(report.total.vertices, r.vertices);
    merge(report.total.centroids, r.centroids);
    merge(report.total.midpoints, r.midpoints);
    report.total.ambiguous += r.ambiguous;
    if (patch_worst > worst) {
      worst = patch_worst;
      report.total.worst_triangle = r.worst_triangle;
    }
    report.patches.push_back(r);
  }
  return report;
}

/// The report as text, one line per patch then a line of totals, e.g.
///   patch 7: 314 triangles, 159 vertices, 471 edges; distance to the surface, max / mean: vertices
///   1.110e-16 / 2.1e-17, centroids 1.861e-02 / 7.888e-03, edge midpoints ...
inline std::string surface_distance_text(const Surface_distance_report& r) {
  using surface_distance_detail::patch_text;
  if (r.patches.empty()) return "no boundary patch of the mesh has a surface in the geometry\n";
  std::string s;
  for (const Patch_surface_distance& p : r.patches) s += patch_text("patch " + std::to_string(p.patch), p) + "\n";
  s += patch_text("total (" + std::to_string(r.patches.size()) + (r.patches.size() == 1 ? " patch)" : " patches)"),
                  r.total) +
       "\n";
  return s;
}

/// The report as one JSON object (nlohmann-json: `nlohmann::ordered_json j = report;`):
///   {"mesh": {"vertices": N, "tetrahedra": N, "triangles": N},
///    "patches": [{"patch": ID, "triangles": N,
///                 "vertices":  {"count": N, "max": D, "mean": D},
///                 "centroids": {...}, "midpoints": {...},
///                 "ambiguous": N, "worst_triangle": I | null}, ...],
///    "total": {the same keys without "patch"}}
/// Reals in their shortest round-trip form; worst_triangle is 0-based.
inline void to_json(nlohmann::ordered_json& j, const Surface_distance_report& r) {
  using surface_distance_detail::patch_json;
  j = nlohmann::ordered_json::object();
  j["mesh"] = {{"vertices", r.mesh_vertices}, {"tetrahedra", r.mesh_tetrahedra}, {"triangles", r.mesh_triangles}};
  nlohmann::ordered_json patches = nlohmann::ordered_json::array();
  for (const Patch_surface_distance& p : r.patches) patches.push_back(patch_json(p, true));
  j["patches"] = std::move(patches);
  j["total"] = patch_json(r.total, false);
}

/// The text of to_json(r) (text_format::json_text: indented by 2).
inline std::string surface_distance_json(const Surface_distance_report& r) {
  return text_format::json_text(nlohmann::ordered_json(r));
}

/// A boundary vertex off its patch's geometry (vertices_off_geometry()).
struct Vertex_off_geometry {
  Index vertex = 0;  ///< 0-based
  int patch = 0;
  double distance = 0.0;
};

/// The boundary vertices of `mesh` farther than `tolerance` from the geometry
/// of one of their patches, farthest first (a vertex once, at its largest
/// distance): what a run could not put back on the geometry.
template <Surface_geometry_3 G>
std::vector<Vertex_off_geometry> vertices_off_geometry(const Mesh_data& mesh, const G& g, double tolerance) {
  std::vector<Vertex_off_geometry> off;
  std::set<std::pair<Index, int>> seen;
  std::map<Index, std::size_t> slot;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const int patch = k < mesh.triangle_refs.size() ? mesh.triangle_refs[k] : 0;
    if (!g.has_patch(patch)) continue;
    for (Index v : mesh.triangles[k]) {
      if (v >= mesh.points.size() || !seen.insert({v, patch}).second) continue;
      const Vector_3 x(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
      const Surface_projection q = g.project(patch, x);
      const double d = (q.point - x).norm();
      if (!(d > tolerance)) continue;
      auto it = slot.find(v);
      if (it == slot.end()) slot[v] = off.size(), off.push_back({v, patch, d});
      else if (d > off[it->second].distance) off[it->second] = {v, patch, d};
    }
  }
  std::sort(off.begin(), off.end(), [](const auto& x, const auto& y) { return x.distance > y.distance; });
  return off;
}

}  // namespace Anisotropic_remeshing_3

#endif
