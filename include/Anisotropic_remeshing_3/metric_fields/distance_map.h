// Anisotropic_remeshing_3 — the distance map Φ to a body (paper Section 3.4,
// step 1; doc/design.md "Metric fields — Boundary layer").
//
// The body is a set of boundary patches of the mesh, named by the user. Its
// triangles go into a CGAL AABB tree; Φ(x) is the exact distance from x to
// the nearest body triangle, found with that triangle (its index and the
// barycentric coordinates of the nearest point are kept, for the surface
// metric there). N queries cost O(N log n) for n body triangles.
//
// A band limits the work: Φ is computed by a front that starts at the body
// vertices and walks along mesh edges, querying the tree at each vertex it
// reaches and continuing from a vertex only while Φ ≤ band. Vertices the front
// never reaches are "far" (Φ = +∞, no nearest triangle). Every vertex with
// Φ ≤ band joined to the body by a chain of edges whose vertices are within the
// band is found; band = +∞ computes Φ everywhere.
//
// ∇Φ at the vertices is the L2 projection of the gradient of the P1
// interpolant of Φ, lumped (Σ_K |K| ∇Φ_K / Σ_K |K| over the vertex's ball,
// tets with a far vertex left out). ‖∇Φ‖ ≈ 1 away from the medial axis of the
// body; where two fronts meet the projected gradients of both sides cancel and
// ‖∇Φ‖ drops, which is how the layer generator sees that layers would collide.
//
// Reference_surface_3 (geometry/) holds the same kind of tree but answers
// only the closest point and normal of one patch; the boundary-layer metric
// needs the nearest triangle's identity across several patches, so this
// header keeps its own tree over the body triangles with index primitives.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_DISTANCE_MAP_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_DISTANCE_MAP_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The nearest body point of a query point.
struct Body_closest_point {
  double distance = std::numeric_limits<double>::infinity();
  Vector_3 point = Vector_3::Zero();
  Index triangle = invalid_index;          ///< index into Body_surface::triangles()
  std::array<double, 3> barycentric{};     ///< of `point` in that triangle
};

/// The triangles of the body patches of a mesh, behind an AABB tree.
class Body_surface {
 public:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

  /// The boundary faces of `mesh` whose patch is in `patches` (each face once).
  /// Throws when `patches` is empty or names a patch no face of the mesh has
  /// (the message lists the patches the mesh has).
  template <Remeshable_mesh_3 Mesh>
  Body_surface(const Mesh& mesh, std::span<const int> patches) {
    if (patches.empty()) throw Error("boundary layer: no body patch given");
    std::set<int> wanted(patches.begin(), patches.end()), present;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const int patch = mesh.face_patch(t, i);
        if (patch == no_patch) continue;
        present.insert(patch);
        const Index n = mesh.neighbor(t, i);
        if (!wanted.count(patch) || (n != invalid_index && n < t)) continue;  // interface faces once
        const auto& f = tet_face_vertices[i];
        // Outer boundary faces in this order have their normal out of the tet,
        // into the body: reverse them so the normal points into the domain.
        triangles_.push_back({tv[f[0]], tv[f[2]], tv[f[1]]});
        patch_.push_back(patch);
      }
    }
    for (int p : wanted)
      if (!present.count(p)) {
        std::string list;
        for (int q : present) {
          if (!list.empty()) list += ' ';
          list += std::to_string(q);
        }
        throw Error("boundary layer: body patch " + std::to_string(p) + " is not a boundary patch of the mesh (patches: " +
                    list + ")");
      }
    std::set<Index> vs;
    for (const auto& tr : triangles_) vs.insert(tr.begin(), tr.end());
    vertices_.assign(vs.begin(), vs.end());
    points_.resize(mesh.vertex_capacity(), Vector_3::Zero());
    for (Index v : vertices_) points_[v] = mesh.point(v);
    for (std::size_t k = 0; k < triangles_.size(); ++k) {
      const auto& t = triangles_[k];
      const Vector_3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
      const Kernel::Triangle_3 tri(Kernel::Point_3(a[0], a[1], a[2]), Kernel::Point_3(b[0], b[1], b[2]),
                                   Kernel::Point_3(c[0], c[1], c[2]));
      if (tri.is_degenerate())
        throw Error("boundary layer: body triangle " + std::to_string(k + 1) + " (patch " + std::to_string(patch_[k]) +
                    ") is degenerate");
      cgal_triangles_.push_back(tri);
    }
    tree_ = std::make_unique<Tree>(cgal_triangles_.begin(), cgal_triangles_.end());
    tree_->accelerate_distance_queries();
  }

  std::size_t size() const { return triangles_.size(); }
  /// Mesh vertex indices of each triangle, its normal pointing into the domain.
  const std::vector<std::array<Index, 3>>& triangles() const { return triangles_; }
  int patch(Index k) const { return patch_[k]; }
  /// The mesh vertices on the body, sorted.
  const std::vector<Index>& vertices() const { return vertices_; }
  bool is_body_vertex(Index v) const { return std::binary_search(vertices_.begin(), vertices_.end(), v); }
  /// Position of a body vertex when the body was built.
  const Vector_3& point(Index v) const { return points_[v]; }
  /// Area-weighted normal (length 2 × area), into the domain.
  Vector_3 area_normal(Index k) const {
    const auto& t = triangles_[k];
    return (points_[t[1]] - points_[t[0]]).cross(points_[t[2]] - points_[t[0]]);
  }

  /// The exact nearest point of the body (AABB tree).
  Body_closest_point closest(const Vector_3& x) const {
    const auto [p, id] = tree_->closest_point_and_primitive(Kernel::Point_3(x[0], x[1], x[2]));
    Body_closest_point c;
    c.point = Vector_3(p.x(), p.y(), p.z());
    c.distance = (x - c.point).norm();
    c.triangle = Index(id - cgal_triangles_.begin());
    c.barycentric = barycentric(c.triangle, c.point);
    return c;
  }

  /// Barycentric coordinates of a point of triangle k (clamped to [0, 1], summing to 1).
  std::array<double, 3> barycentric(Index k, const Vector_3& p) const {
    const auto& t = triangles_[k];
    const Vector_3 a = points_[t[0]], e1 = points_[t[1]] - a, e2 = points_[t[2]] - a, d = p - a;
    const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), d1 = d.dot(e1), d2 = d.dot(e2);
    const double den = d11 * d22 - d12 * d12;
    double v = (d22 * d1 - d12 * d2) / den, w = (d11 * d2 - d12 * d1) / den;
    v = std::clamp(v, 0.0, 1.0), w = std::clamp(w, 0.0, 1.0);
    double u = 1.0 - v - w;
    if (u < 0.0) v /= (v + w), w = 1.0 - v, u = 0.0;
    return {u, v, w};
  }

 private:
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  std::vector<std::array<Index, 3>> triangles_;
  std::vector<int> patch_;
  std::vector<Index> vertices_;
  std::vector<Vector_3> points_;
  Triangles cgal_triangles_;
  std::unique_ptr<Tree> tree_;
};

/// Φ, the nearest body triangle and ∇Φ at every vertex of a mesh.
struct Distance_map {
  std::vector<double> phi;              ///< +∞ for far vertices (outside the band) and dead ones
  std::vector<Body_closest_point> nearest;
  std::vector<Vector_3> gradient;       ///< L2-projected ∇Φ (zero where no tet has all its Φ)
  std::vector<Vector_3> points;         ///< the vertex positions Φ was computed at
  std::size_t queries = 0;              ///< AABB queries made
  bool is_near(Index v) const { return v < phi.size() && std::isfinite(phi[v]); }
};

/// Lumped L2 projection of the gradient of the P1 interpolant of `phi` to the
/// vertices (tets with a non-finite value are left out).
template <Remeshable_mesh_3 Mesh>
std::vector<Vector_3> l2_projected_gradient(const Mesh& mesh, std::span<const double> phi) {
  std::vector<Vector_3> g(mesh.vertex_capacity(), Vector_3::Zero());
  std::vector<double> weight(mesh.vertex_capacity(), 0.0);
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    bool finite = true;
    for (Index v : tv) finite = finite && v < phi.size() && std::isfinite(phi[v]);
    if (!finite) continue;
    const Vector_3 x0 = mesh.point(tv[0]);
    Matrix_3 j;
    for (int k = 0; k < 3; ++k) j.row(k) = (mesh.point(tv[k + 1]) - x0).transpose();
    const double det = j.determinant();
    if (!(std::abs(det) > 0.0)) continue;
    const Vector_3 dphi(phi[tv[1]] - phi[tv[0]], phi[tv[2]] - phi[tv[0]], phi[tv[3]] - phi[tv[0]]);
    const Vector_3 grad = j.inverse() * dphi;  // J grad = dphi
    const double vol = std::abs(det) / 6.0;
    for (Index v : tv) g[v] += vol * grad, weight[v] += vol;
  }
  for (Index v = 0; v < g.size(); ++v)
    if (weight[v] > 0.0) g[v] /= weight[v];
  return g;
}

/// Φ to `body` at the vertices of `mesh`, within `band` (see the file comment).
template <Remeshable_mesh_3 Mesh>
Distance_map distance_map(const Mesh& mesh, const Body_surface& body,
                          double band = std::numeric_limits<double>::infinity()) {
  if (!(band > 0.0)) throw Error("distance map: the band must be > 0, got " + std::to_string(band));
  Distance_map d;
  const std::size_t n = mesh.vertex_capacity();
  d.phi.assign(n, std::numeric_limits<double>::infinity());
  d.nearest.assign(n, Body_closest_point{});
  d.points.assign(n, Vector_3::Zero());
  for (Index v = 0; v < n; ++v)
    if (mesh.is_vertex_alive(v)) d.points[v] = mesh.point(v);
  if (std::isinf(band)) {
    for (Index v = 0; v < n; ++v)
      if (mesh.is_vertex_alive(v)) {
        d.nearest[v] = body.closest(mesh.point(v));
        d.phi[v] = d.nearest[v].distance;
        ++d.queries;
      }
  } else {
    // Front from the body vertices along the edges (vertex links from the balls).
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<Index> front(body.vertices().begin(), body.vertices().end()), next, ball;
    for (Index v : front) seen[v] = 1;
    while (!front.empty()) {
      next.clear();
      for (Index v : front) {
        d.nearest[v] = body.closest(mesh.point(v));
        d.phi[v] = d.nearest[v].distance;
        ++d.queries;
        if (d.phi[v] > band) continue;
        mesh.ball(v, ball);
        for (Index t : ball)
          for (Index w : mesh.tet_vertices(t))
            if (!seen[w]) seen[w] = 1, next.push_back(w);
      }
      front.swap(next);
    }
    // Vertices queried but beyond the band keep their value (they bound the band).
  }
  // Body vertices are at distance 0 exactly, on their own triangles.
  for (Index k = 0; k < body.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const Index v = body.triangles()[k][c];
      d.phi[v] = 0.0;
      d.nearest[v].distance = 0.0;
      d.nearest[v].point = body.point(v);
      const Index found = d.nearest[v].triangle;
      const bool on_found = found != invalid_index && (body.triangles()[found][0] == v ||
                                                       body.triangles()[found][1] == v || body.triangles()[found][2] == v);
      if (!on_found) {
        d.nearest[v].triangle = k;
        d.nearest[v].barycentric = {c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0};
      }
    }
  d.gradient = l2_projected_gradient(mesh, d.phi);
  return d;
}

}  // namespace Anisotropic_remeshing_3

#endif
