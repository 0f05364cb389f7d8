// Anisotropic_remeshing_3 — a CAD model bound to a mesh's boundary: the
// association of patches, ridges and corners with CAD faces, edges and
// vertices, part of geometry/cad_geometry_3.h (issue "CAD geometry").
//
// Cad_geometry_3 binds a Cad_model_3 (geometry/cad_model_3.h) to a mesh: every
// boundary patch (triangle ref) is associated with the CAD face its vertices
// lie on, by distance (whatever numbering the tessellation used): a face is a
// candidate when all the patch's vertices are within the matching tolerance
// of it, and among candidates the one nearest the triangles' centroids wins;
// a patch no single face holds may be held by several faces (chosen
// greedily); a patch with no candidate, or with two candidates the centroids
// cannot tell apart, is refused (Error listing every such patch and the
// nearest faces). A few vertices of a patch may be off its face (what a run
// writes when a projection was refused; Cad_match_parameters). Ridges
// (boundary edges between two patches) are associated with the CAD edges the
// two faces share, corners (vertices on three or more patches, or ending a
// ridge) with CAD vertices, both checked by distance. It models
// Surface_geometry_3: project(patch, p) is the trimmed face projection of the
// patch's face, and project_ridge(a, b, p) the closest point of the CAD edges
// faces a and b share: the engine starts ridge points there and refines them
// onto both faces, so boundary vertices end on their face.
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_ASSOCIATION_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_ASSOCIATION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/geometry/cad_model_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// How a mesh's boundary was matched to the CAD model.
struct Cad_association {
  /// A patch and its CAD faces.
  struct Patch {
    int patch = 0, face = 0;    ///< face: the first (or only) face of `faces`
    std::vector<int> faces;     ///< the CAD faces the patch lies on (several: a patch over several faces)
    std::size_t vertices = 0;
    double max_distance = 0.0;  ///< of the patch's vertices within the tolerance, to the nearest of its faces
    std::size_t off = 0;        ///< vertices farther than the tolerance (within the off tolerance)
    double off_distance = 0.0;  ///< the largest of their distances
    Index worst_vertex = 0;     ///< 0-based mesh vertex at off_distance (when off > 0)
  };
  /// A ridge (the boundary edges between two patches) and its CAD edges.
  struct Ridge {
    int patch_a = 0, patch_b = 0;  ///< the two patches
    std::vector<int> edges;     ///< the CAD edges the two faces share
    std::size_t vertices = 0;
    double max_distance = 0.0;  ///< of the ridge's vertices within the tolerance, to the nearest of those edges
    std::size_t off = 0;        ///< vertices farther than the tolerance (within the off tolerance)
    double off_distance = 0.0;
  };
  /// A corner and its CAD vertex.
  struct Corner {
    Index vertex = 0;  ///< 0-based mesh vertex
    int cad_vertex = 0;      ///< the nearest CAD vertex
    double distance = 0.0;   ///< from it
  };
  double tolerance = 0.0;      ///< the matching tolerance used
  double off_tolerance = 0.0;  ///< how far a vertex off its face may be
  std::size_t free_corners = 0;  ///< corners of the mesh file on no CAD vertex (inside a face or an edge)
  std::vector<Patch> patches;    ///< one per boundary patch
  std::vector<Ridge> ridges;     ///< one per patch pair with a ridge
  std::vector<Corner> corners;   ///< the corners on CAD vertices
};

/// The tolerances of the association (Cad_geometry_3).
struct Cad_match_parameters {
  /// Largest distance of a patch's vertices to its face; ≤ 0: 1e-6 × the
  /// model's diagonal, at least 10 × the model's tolerance.
  double tolerance = 0.0;
  /// A few vertices of a patch (at most `off_share` of them, at least one)
  /// may be farther than `tolerance` from the patch's faces, up to this: a
  /// mesh written by a run whose projection was refused at a vertex (the
  /// projection puts them back). ≤ 0: 1e-2 × the model's diagonal.
  double off_tolerance = 0.0;
  double off_share = 0.05;  ///< the largest share of a patch's vertices that may be off
};

namespace cad_detail {

/// Per boundary vertex, its sorted distinct patches; and the ridge edges by patch pair.
struct Boundary_topology {
  std::vector<std::vector<int>> patches;  // per mesh vertex
  std::map<std::pair<int, int>, std::set<Index>> ridge_vertices;
  std::vector<Index> corners;  // sorted
  std::set<Index> given_only;  // corners of the mesh file that the patches and ridges do not make corners
};

inline Boundary_topology boundary_topology(const Mesh_data& mesh) {
  Boundary_topology t;
  t.patches.resize(mesh.points.size());
  std::map<std::pair<Index, Index>, std::set<int>> edge_patches;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const int ref = i < mesh.triangle_refs.size() ? mesh.triangle_refs[i] : 0;
    const auto& tr = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (tr[k] >= mesh.points.size()) throw Error("boundary triangle " + std::to_string(i + 1) + ": vertex out of range");
      t.patches[tr[k]].push_back(ref);
      const Index a = std::min(tr[k], tr[(k + 1) % 3]), b = std::max(tr[k], tr[(k + 1) % 3]);
      edge_patches[{a, b}].insert(ref);
    }
  }
  for (auto& p : t.patches) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
  }
  std::vector<int> ridge_degree(mesh.points.size(), 0);
  for (const auto& [e, ps] : edge_patches) {
    if (ps.size() < 2) continue;
    ++ridge_degree[e.first], ++ridge_degree[e.second];
    if (ps.size() != 2) continue;
    const std::pair<int, int> key(*ps.begin(), *ps.rbegin());
    t.ridge_vertices[key].insert(e.first);
    t.ridge_vertices[key].insert(e.second);
  }
  std::set<Index> corners;
  for (Index v = 0; v < mesh.points.size(); ++v)
    if (t.patches[v].size() >= 3 || (ridge_degree[v] > 0 && ridge_degree[v] != 2)) corners.insert(v);
  for (Index v : mesh.corners)
    if (v < mesh.points.size() && corners.insert(v).second) t.given_only.insert(v);
  t.corners.assign(corners.begin(), corners.end());
  return t;
}

inline Vector_3 point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

}  // namespace cad_detail

/// A CAD model bound to a mesh's boundary patches: a model of Surface_geometry_3.
class Cad_geometry_3 {
 public:
  /// Associates every boundary patch of `mesh` with a face of `model`
  /// (throws Error naming the unmatched or ambiguous patches).
  Cad_geometry_3(std::shared_ptr<const Cad_model_3> model, const Mesh_data& mesh, const Cad_match_parameters& p = {})
      : model_(std::move(model)) {
    if (!model_) throw Error("Cad_geometry_3: no model");
    associate(mesh, p);
  }
  Cad_geometry_3(const std::string& path, const Mesh_data& mesh, const Cad_match_parameters& p = {})
      : Cad_geometry_3(std::make_shared<const Cad_model_3>(Cad_model_3::read(path)), mesh, p) {}

  bool has_patch(int patch) const { return faces_of_.count(patch) != 0; }
  /// The closest point of the patch's CAD faces to p (trimmed), and its normal.
  Surface_projection project(int patch, const Vector_3& p) const {
    const Cad_location r = project_on_patch(patch, p);
    return {r.point, r.normal, r.ambiguous};
  }
  /// The closest point of the patch's faces to p: its face's projection, or
  /// for a patch over several faces the nearest of theirs (face by face).
  Cad_location project_on_patch(int patch, const Vector_3& p) const {
    const std::vector<int>& faces = faces_of(patch);
    if (faces.size() == 1) return model_->project_on_face(faces[0], p);
    Cad_location best;
    best.distance = std::numeric_limits<double>::infinity();
    for (int f : faces) {
      if (std::isfinite(best.distance) && model_->face_box_distance(f, p) >= best.distance) continue;
      const Cad_location r = model_->project_on_face(f, p);
      if (r.distance < best.distance) best = r;
    }
    return best;
  }
  /// The principal curvatures of the patch's face at its closest point to p;
  /// for a patch over several faces, at a point on two of them (within the
  /// matching tolerance: an edge between them, e.g. a wing's tip edge), the
  /// most curved of those faces.
  Surface_curvature curvature(int patch, const Vector_3& p) const {
    const std::vector<int>& faces = faces_of(patch);
    const Cad_location l = project_on_patch(patch, p);
    Surface_curvature best = model_->curvature(l.id, l.u, l.v);
    if (faces.size() == 1) return best;
    auto size = [](const Surface_curvature& c) { return c.defined ? std::max(std::abs(c.k_max), std::abs(c.k_min)) : -1.0; };
    for (int f : faces) {
      if (f == l.id || model_->face_box_distance(f, p) > l.distance + association_.tolerance) continue;
      const Cad_location o = model_->project_on_face(f, p);
      if (!(o.distance <= l.distance + association_.tolerance)) continue;
      const Surface_curvature c = model_->curvature(f, o.u, o.v);
      if (size(c) > size(best)) best = c;
    }
    return best;
  }
  /// The closest point to p on the CAD edges the faces of patches a and b
  /// share (the ridge between them); nullopt when they share none.
  std::optional<Vector_3> project_ridge(int patch_a, int patch_b, const Vector_3& p) const {
    const std::pair<int, int> key = std::minmax(patch_a, patch_b);
    for (const auto& r : association_.ridges) {
      if (std::pair<int, int>(std::minmax(r.patch_a, r.patch_b)) != key || r.edges.empty()) continue;
      Cad_location best;
      best.distance = std::numeric_limits<double>::infinity();
      for (int e : r.edges) {
        const Cad_location l = model_->project_on_edge(e, p);
        if (l.distance < best.distance) best = l;
      }
      return best.point;
    }
    return std::nullopt;
  }
  /// The (first) CAD face of the patch.
  int face_of(int patch) const { return faces_of(patch).front(); }
  /// Every CAD face of the patch.
  const std::vector<int>& faces_of(int patch) const {
    auto it = faces_of_.find(patch);
    if (it == faces_of_.end()) throw Error(model_->source() + ": patch " + std::to_string(patch) + " has no CAD face");
    return it->second;
  }
  const Cad_model_3& model() const { return *model_; }
  const Cad_association& association() const { return association_; }

  /// Where boundary vertex v of `mesh` (with its patches `patches`) is on the
  /// CAD: a CAD vertex when it is one (within the matching tolerance), else
  /// an edge when it is on two or more patches, else its face with (u, v).
  Cad_location locate(const Vector_3& x, const std::vector<int>& patches) const {
    const double tol = association_.tolerance;
    std::set<int> faces;
    Cad_location on_face;
    for (int patch : patches)
      if (has_patch(patch)) {
        on_face = project_on_patch(patch, x);
        faces.insert(on_face.id);
      }
    if (faces.empty()) throw Error("locate: no CAD face for the vertex's patches");
    if (faces.size() >= 2) {
      // The edges all its faces share, or bounding any two of them.
      Cad_location best;
      best.distance = std::numeric_limits<double>::infinity();
      for (int f : faces)
        for (int e : model_->face_edges(f)) {
          int shared = 0;
          for (int g : model_->edge_faces(e)) shared += faces.count(g) ? 1 : 0;
          if (shared < 2) continue;
          const Cad_location r = model_->project_on_edge(e, x);
          if (r.distance < best.distance) best = r;
        }
      if (std::isfinite(best.distance)) {
        const Cad_location vtx = nearest_vertex_of_edge(best.id, x);
        if (vtx.distance <= tol) return vtx;
        return best;
      }
    }
    return on_face;
  }

  /// The association, one line per patch, ridge group and corner.
  std::string association_text() const {
    std::ostringstream o;
    const Cad_model_3& m = *model_;
    o << "CAD model " << m.source() << ": " << m.face_count() << " faces, " << m.edge_count() << " edges, "
      << m.vertex_count() << " vertices; matched within " << cad_detail::format_number(association_.tolerance) << "\n";
    auto off_text = [&](std::size_t off, double distance) {
      if (off == 0) return std::string();
      return "; " + std::to_string(off) + (off == 1 ? " vertex" : " vertices") + " off by up to " +
             cad_detail::format_number(distance) + " (within " + cad_detail::format_number(association_.off_tolerance) +
             ": put back on the CAD by the projection)";
    };
    for (const auto& p : association_.patches) {
      o << "  patch " << p.patch << " -> face" << (p.faces.size() > 1 ? "s " : " ");
      for (std::size_t k = 0; k < p.faces.size(); ++k) o << (k ? "+" : "") << p.faces[k];
      o << " (";
      for (std::size_t k = 0; k < p.faces.size(); ++k) o << (k ? ", " : "") << m.face_kind(p.faces[k]);
      o << "), " << p.vertices << " vertices within " << cad_detail::format_number(p.max_distance)
        << off_text(p.off, p.off_distance) << "\n";
    }
    for (const auto& r : association_.ridges) {
      o << "  ridge " << r.patch_a << "|" << r.patch_b << " -> edge";
      for (int e : r.edges) o << " " << e << " (" << m.edge_kind(e) << ")";
      o << ", " << r.vertices << " vertices within " << cad_detail::format_number(r.max_distance)
        << off_text(r.off, r.off_distance) << "\n";
    }
    double worst = 0.0;
    for (const auto& c : association_.corners) worst = std::max(worst, c.distance);
    o << "  " << association_.corners.size() << " corners -> CAD vertices";
    for (const auto& c : association_.corners) o << " " << c.cad_vertex;
    o << ", within " << cad_detail::format_number(worst) << "\n";
    if (association_.free_corners)
      o << "  " << association_.free_corners
        << " corners of the mesh file on no CAD vertex (inside a face or on an edge; kept where they are)\n";
    return o.str();
  }

 private:
  Cad_location nearest_vertex_of_edge(int e, const Vector_3& x) const {
    Cad_location r;
    r.entity = Cad_location::Entity::vertex;
    r.distance = std::numeric_limits<double>::infinity();
    for (int v : model_->edge_vertices(e)) {
      if (v <= 0) continue;
      const double d = (model_->vertex_point(v) - x).norm();
      if (d < r.distance) r.distance = d, r.id = v, r.point = model_->vertex_point(v);
    }
    return r;
  }

  void associate(const Mesh_data& mesh, const Cad_match_parameters& params) {
    using cad_detail::format_number;
    const Cad_model_3& m = *model_;
    const double tol = params.tolerance > 0.0 ? params.tolerance : std::max(1e-6 * m.diagonal(), 10.0 * m.tolerance());
    association_.tolerance = tol;
    const cad_detail::Boundary_topology topo = cad_detail::boundary_topology(mesh);
    std::map<int, std::vector<Index>> patch_vertices;
    std::map<int, std::vector<std::size_t>> patch_triangles;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) patch_triangles[mesh.triangle_refs[i]].push_back(i);
    for (Index v = 0; v < topo.patches.size(); ++v)
      for (int patch : topo.patches[v]) patch_vertices[patch].push_back(v);
    if (patch_triangles.empty()) throw Error(m.source() + ": the mesh has no boundary triangles to match with the CAD faces");

    std::vector<std::string> problems;
    const double off_tol = params.off_tolerance > 0.0 ? params.off_tolerance : 1e-2 * m.diagonal();
    association_.off_tolerance = std::max(off_tol, tol);
    for (const auto& [patch, vertices] : patch_vertices) {
      const std::size_t n = vertices.size();
      const std::size_t allowed_off = std::max<std::size_t>(1, std::size_t(params.off_share * double(n)));
      // Distances of every vertex to every face (faces whose box is farther
      // than the off tolerance: infinite, not projected).
      std::vector<std::vector<double>> distance(m.face_count() + 1);
      std::vector<std::pair<double, int>> max_distance;  // (max vertex distance, face), for the message
      for (int f = 1; f <= m.face_count(); ++f) {
        distance[f].assign(n, std::numeric_limits<double>::infinity());
        double worst = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const Vector_3 x = cad_detail::point(mesh, vertices[i]);
          const double box = m.face_box_distance(f, x);
          if (box > association_.off_tolerance) {
            worst = std::max(worst, box);
            continue;
          }
          distance[f][i] = m.project_on_face(f, x).distance;
          worst = std::max(worst, distance[f][i]);
        }
        max_distance.push_back({worst, f});
      }
      std::sort(max_distance.begin(), max_distance.end());
      // A set of faces holds the patch when every vertex is within tol of one
      // of them, but for at most `allowed_off` within the off tolerance.
      struct Fit {
        std::size_t off = 0;
        double within = 0.0, off_distance = 0.0;
        Index worst_vertex = 0;
        bool holds = false;
      };
      auto fit = [&, &vertices = vertices](const std::vector<int>& faces) {  // a structured binding: clang 14 captures it by name only
        Fit r;
        for (std::size_t i = 0; i < n; ++i) {
          double d = std::numeric_limits<double>::infinity();
          for (int f : faces) d = std::min(d, distance[f][i]);
          if (d <= tol) {
            r.within = std::max(r.within, d);
          } else {
            ++r.off;
            if (!(d <= r.off_distance)) r.off_distance = d, r.worst_vertex = vertices[i];
          }
        }
        r.holds = r.off == 0 || (r.off <= allowed_off && r.off_distance <= association_.off_tolerance);
        return r;
      };
      // One face: those that hold it, fewest off vertices first, then the
      // nearest to the triangles' centroids.
      std::vector<std::tuple<std::size_t, double, int>> candidates;  // (off, mean centroid distance, face)
      for (int f = 1; f <= m.face_count(); ++f) {
        const Fit r = fit({f});
        if (!r.holds) continue;
        double sum = 0.0;
        for (std::size_t t : patch_triangles[patch]) {
          const auto& tr = mesh.triangles[t];
          const Vector_3 c = (cad_detail::point(mesh, tr[0]) + cad_detail::point(mesh, tr[1]) + cad_detail::point(mesh, tr[2])) / 3.0;
          sum += m.project_on_face(f, c).distance;
        }
        candidates.push_back({r.off, sum / double(patch_triangles[patch].size()), f});
      }
      std::sort(candidates.begin(), candidates.end());
      const std::string name = "patch " + std::to_string(patch) + " (" + std::to_string(n) + " vertices)";
      // Several faces (a patch over several CAD faces): greedily the face
      // holding most of the vertices no chosen face holds yet.
      std::vector<int> several;
      {
        std::vector<bool> held(n, false);
        while (true) {
          int best = 0;
          std::size_t best_count = 0;
          for (int f = 1; f <= m.face_count(); ++f) {
            if (std::find(several.begin(), several.end(), f) != several.end()) continue;
            std::size_t count = 0;
            for (std::size_t i = 0; i < n; ++i) count += !held[i] && distance[f][i] <= tol;
            if (count > best_count) best_count = count, best = f;
          }
          if (best_count == 0) break;
          several.push_back(best);
          for (std::size_t i = 0; i < n; ++i) held[i] = held[i] || distance[best][i] <= tol;
        }
        std::sort(several.begin(), several.end());
      }
      const Fit several_fit = fit(several);
      // In this order: one face holding every vertex; several faces holding
      // every vertex; one face with a few vertices off; several with a few off.
      std::vector<int> faces;
      const bool one_exact = !candidates.empty() && std::get<0>(candidates[0]) == 0;
      if (one_exact || (!candidates.empty() && !(several.size() >= 2 && several_fit.off == 0))) {
        if (candidates.size() >= 2 && std::get<0>(candidates[1]) == std::get<0>(candidates[0]) &&
            std::get<1>(candidates[1]) <= std::get<1>(candidates[0]) + tol) {
          problems.push_back(name + " is ambiguous: it lies on CAD faces " + std::to_string(std::get<2>(candidates[0])) +
                             " and " + std::to_string(std::get<2>(candidates[1])) + " alike");
          continue;
        }
        faces = {std::get<2>(candidates[0])};
      } else if (several.size() >= 2 && several_fit.holds) {
        faces = several;
      } else {
        std::string nearest;
        for (std::size_t k = 0; k < std::min<std::size_t>(2, max_distance.size()); ++k)
          nearest += (k ? ", face " : "face ") + std::to_string(max_distance[k].second) + " at " + format_number(max_distance[k].first);
        std::string together;
        if (several.size() >= 2) {
          together = "; faces ";
          for (std::size_t k = 0; k < several.size(); ++k) together += (k ? "+" : "") + std::to_string(several[k]);
          together += " together leave " + std::to_string(several_fit.off) + " vertices farther (vertex " +
                      std::to_string(several_fit.worst_vertex + 1) + " at " + format_number(several_fit.off_distance) + ")";
        }
        problems.push_back(name + " found no CAD face within " + format_number(tol) + " (nearest: " + nearest + together + ")");
        continue;
      }
      const Fit r = fit(faces);
      faces_of_[patch] = faces;
      association_.patches.push_back({patch, faces.front(), faces, n, r.within, r.off, r.off_distance, r.worst_vertex});
    }
    if (!problems.empty()) {
      std::string text = m.source() + ": the CAD model does not match the mesh's boundary:";
      for (const std::string& s : problems) text += "\n  " + s;
      throw Error(text);
    }

    // Ridges: the CAD edges the two faces share, every ridge vertex near one.
    for (const auto& [key, vertices] : topo.ridge_vertices) {
      Cad_association::Ridge r;
      r.patch_a = key.first, r.patch_b = key.second;
      r.vertices = vertices.size();
      const std::vector<int>& fa = faces_of(key.first);
      const std::vector<int>& fb = faces_of(key.second);
      for (int a : fa)
        for (int e : m.face_edges(a)) {
          const auto& ef = m.edge_faces(e);
          bool shared = false;
          for (int b : fb) shared = shared || (b != a && std::find(ef.begin(), ef.end(), b) != ef.end());
          if (shared && std::find(r.edges.begin(), r.edges.end(), e) == r.edges.end()) r.edges.push_back(e);
        }
      std::sort(r.edges.begin(), r.edges.end());
      const std::string name = "ridge between patches " + std::to_string(key.first) + " and " + std::to_string(key.second);
      if (r.edges.empty()) {
        problems.push_back(name + ": CAD faces " + std::to_string(fa.front()) + " and " + std::to_string(fb.front()) +
                           " share no edge");
        continue;
      }
      Index worst = 0;
      for (Index v : vertices) {
        double d = std::numeric_limits<double>::infinity();
        for (int e : r.edges) d = std::min(d, m.project_on_edge(e, cad_detail::point(mesh, v)).distance);
        if (d <= tol) {
          r.max_distance = std::max(r.max_distance, d);
        } else {
          ++r.off;
          if (!(d <= r.off_distance)) r.off_distance = d, worst = v;
        }
      }
      const std::size_t allowed_off = std::max<std::size_t>(1, std::size_t(params.off_share * double(vertices.size())));
      if (r.off > 0 && (r.off > allowed_off || r.off_distance > association_.off_tolerance))
        problems.push_back(name + ": " + std::to_string(r.off) + " vertices farther than " + format_number(tol) +
                           " from the CAD edges the faces share (vertex " + std::to_string(worst + 1) + " at " +
                           format_number(r.off_distance) + ")");
      association_.ridges.push_back(std::move(r));
    }
    // Corners: the nearest CAD vertex of the corner's faces.
    for (Index v : topo.corners) {
      const Vector_3 x = cad_detail::point(mesh, v);
      Cad_association::Corner c;
      c.vertex = v;
      c.distance = std::numeric_limits<double>::infinity();
      for (int k = 1; k <= m.vertex_count(); ++k)
        if (const double d = (m.vertex_point(k) - x).norm(); d < c.distance) c.distance = d, c.cad_vertex = k;
      if (!(c.distance <= tol) && topo.given_only.count(v)) {
        // A corner the file gives (e.g. where a run found a sharp angle
        // inside a face) but the patches do not make: not a CAD vertex; kept.
        ++association_.free_corners;
        continue;
      }
      if (!(c.distance <= tol))
        problems.push_back("corner at mesh vertex " + std::to_string(v + 1) + " is " + format_number(c.distance) +
                           " from the nearest CAD vertex (" + std::to_string(c.cad_vertex) + ")");
      association_.corners.push_back(c);
    }
    if (!problems.empty()) {
      std::string text = m.source() + ": the CAD model does not match the mesh's ridges and corners:";
      for (const std::string& s : problems) text += "\n  " + s;
      throw Error(text);
    }
  }

  std::shared_ptr<const Cad_model_3> model_;
  std::map<int, std::vector<int>> faces_of_;
  Cad_association association_;
};
static_assert(Surface_geometry_3<Cad_geometry_3>);

}  // namespace Anisotropic_remeshing_3

#endif
