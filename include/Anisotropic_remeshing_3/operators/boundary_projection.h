// Anisotropic_remeshing_3 — where new and moved boundary points go.
//
// A point created on a boundary edge, or a boundary vertex moved by
// smoothing, is put on the surface the boundary stands for:
//   - on the true geometry of its patch when one is given (a model of
//     Surface_geometry_3: analytic surfaces, a reference triangulation);
//   - else, for a surface edge, on the cubic Hermite curve of eq. 9 between
//     the end points with the end normals (the quadratic surface recovery),
//     and, for a moved vertex, on the initial discrete surface (the input's
//     boundary triangles) when the caller gives it;
//   - for a ridge edge, on the intersection of its two patches' surfaces
//     (alternating projections) when both are known — a true geometry, or a
//     patch that is planar around the edge — else on the cubic Hermite curve
//     whose end tangents are those of the parabola through three consecutive
//     ridge vertices.
// Planar patches and straight ridges keep the straight point, so the exactness
// of axis-aligned planes and lines is kept. The operator that uses the point
// checks every tet; when the curved point would invert one, it falls back
// towards the straight point (the paper's projection step) and counts it.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_BOUNDARY_PROJECTION_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_BOUNDARY_PROJECTION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A Surface_geometry_3 that also knows its ridges: `g.project_ridge(a, b,
/// p)` -> std::optional<Vector_3>, the closest point to p on the curve where
/// patches a and b meet (a CAD model's shared edges; nullopt when unknown).
template <class G>
concept Ridge_projecting_geometry_3 = Surface_geometry_3<G> && requires(const G& g, int a, const Vector_3& p) {
  { g.project_ridge(a, a, p) } -> std::convertible_to<std::optional<Vector_3>>;
};

/// Any model of Surface_geometry_3 behind one type (the engine is not a
/// template over the geometry). Holds a reference: the geometry must outlive it.
class Boundary_projector {
 public:
  Boundary_projector() = default;
  /// A geometry may also know its ridges: `g.project_ridge(patch_a, patch_b,
  /// p)` -> std::optional<Vector_3>, the closest point on the curve where the
  /// two patches meet (a CAD model's shared edges). Ridge points then go
  /// there directly instead of by alternating projections onto both patches.
  template <Surface_geometry_3 G>
  explicit Boundary_projector(const G& g)
      : has_([&g](int patch) { return bool(g.has_patch(patch)); }),
        project_([&g](int patch, const Vector_3& p) { return Surface_projection(g.project(patch, p)); }) {
    if constexpr (Ridge_projecting_geometry_3<G>)
      ridge_ = [&g](int a, int b, const Vector_3& p) { return std::optional<Vector_3>(g.project_ridge(a, b, p)); };
  }
  bool has_patch(int patch) const { return has_ && has_(patch); }
  Surface_projection project(int patch, const Vector_3& p) const { return project_(patch, p); }
  bool knows_ridges() const { return bool(ridge_); }
  /// The closest point on the ridge between patches a and b; nullopt when
  /// the geometry does not know it.
  std::optional<Vector_3> project_ridge(int a, int b, const Vector_3& p) const {
    return ridge_ ? ridge_(a, b, p) : std::nullopt;
  }

 private:
  std::function<bool(int)> has_;
  std::function<Surface_projection(int, const Vector_3&)> project_;
  std::function<std::optional<Vector_3>(int, int, const Vector_3&)> ridge_;
};
static_assert(Surface_geometry_3<Boundary_projector>);

namespace projection_detail {

/// Unit normals within this of each other are "the same plane".
inline constexpr double planar_tolerance = 1e-12;

inline bool parallel(const Vector_3& a, const Vector_3& b, double tol = planar_tolerance) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) return false;
  return std::abs(a.dot(b)) >= (1.0 - tol) * na * nb;
}

/// Value at s of the cubic Hermite curve from x0 (tangent t0) to x1 (tangent t1).
inline Vector_3 hermite(const Vector_3& x0, const Vector_3& t0, const Vector_3& x1, const Vector_3& t1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * t0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * t1;
}

}  // namespace projection_detail

/// The faces of patch `patch` around vertex v (in v's ball; with `also`, only
/// the faces through the edge v–also): the vertex normal (Max's weighting),
/// and whether they are all in one plane.
struct Patch_star {
  Vector_3 normal = Vector_3::Zero();
  bool planar = true;
  int faces = 0;
};

template <class Mesh>
Patch_star patch_star(const Mesh& mesh, Index v, const std::vector<Index>& ball, int patch, Index also = invalid_index) {
  Patch_star s;
  Vector_3 first = Vector_3::Zero();
  for (Index t : ball) {
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == v || tv[i] == also || mesh.face_patch(t, i) != patch) continue;
      if (also != invalid_index && tv[0] != also && tv[1] != also && tv[2] != also && tv[3] != also) continue;
      const auto& f = tet_face_vertices[i];
      int k = 0;
      while (k < 3 && tv[f[k]] != v) ++k;
      if (k == 3) continue;
      // Max's weights (the cross product over |e1|² |e2|²): exact on a sphere,
      // and not fooled by the long thin faces of anisotropic meshes.
      const Vector_3 p0 = mesh.point(v);
      const Vector_3 e1 = mesh.point(tv[f[(k + 1) % 3]]) - p0, e2 = mesh.point(tv[f[(k + 2) % 3]]) - p0;
      Vector_3 n = e1.cross(e2);
      if (!(n.squaredNorm() > 0.0)) continue;
      n /= e1.squaredNorm() * e2.squaredNorm();
      // An interface face is seen from both sides: orient all like the first.
      if (s.faces == 0) first = n;
      else if (n.dot(first) < 0.0) n = -n;
      if (s.faces > 0 && !projection_detail::parallel(n, first)) s.planar = false;
      s.normal += n;
      ++s.faces;
    }
  }
  const double l = s.normal.norm();
  if (l > 0.0) s.normal /= l;
  else s.planar = false;
  return s;
}

/// The vertices w of `link` with (v, w) a ridge edge.
template <class Mesh>
void ridge_neighbours(const Mesh& mesh, Index v, const std::vector<Index>& link, std::vector<Index>& out) {
  out.clear();
  for (Index w : link)
    if (w != v && mesh.is_feature_edge(v, w)) out.push_back(w);
}

/// Sorted distinct vertices of the tets in `ball` other than v.
template <class Mesh>
void link_of(const Mesh& mesh, Index v, const std::vector<Index>& ball, std::vector<Index>& out) {
  out.clear();
  for (Index t : ball)
    for (Index w : mesh.tet_vertices(t))
      if (w != v) out.push_back(w);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

/// The patches of the boundary faces through edge (a, b), from its shell
/// (at most two distinct ids are kept; `count` says how many were found).
template <class Mesh>
int edge_patches(const Mesh& mesh, const std::vector<Index>& shell, Index a, Index b, std::array<int, 2>& out) {
  int count = 0;
  for (Index t : shell) {
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a || tv[i] == b) continue;
      const int p = mesh.face_patch(t, i);
      if (p == no_patch) continue;
      bool seen = false;
      for (int k = 0; k < std::min(count, 2); ++k) seen = seen || out[k] == p;
      if (seen) continue;
      if (count < 2) out[count] = p;
      ++count;
    }
  }
  return count;
}

/// One patch's surface near a point, as the projection step can use it.
struct Local_surface {
  enum class Kind { none, geometry, plane } kind = Kind::none;
  int patch = no_patch;
  Vector_3 origin = Vector_3::Zero(), normal = Vector_3::Zero();  // plane
  const Boundary_projector* projector = nullptr;  // geometry: this one instead of the caller's
};

inline std::optional<Vector_3> project_on(const Local_surface& s, const Boundary_projector* g, const Vector_3& p) {
  switch (s.kind) {
    case Local_surface::Kind::geometry: {
      const Surface_projection q = (s.projector ? s.projector : g)->project(s.patch, p);
      if (q.ambiguous || !q.point.allFinite()) return std::nullopt;
      return q.point;
    }
    case Local_surface::Kind::plane: {
      Vector_3 r = p - (p - s.origin).dot(s.normal) * s.normal;
      for (int k = 0; k < 3; ++k)  // axis-aligned planes: that coordinate exactly
        if (std::abs(s.normal[k]) == 1.0) r[k] = s.origin[k];
      return r;
    }
    case Local_surface::Kind::none:
      break;
  }
  return std::nullopt;
}

/// The point of the intersection of two surfaces nearest p, by alternating
/// projections (they converge linearly for surfaces crossing at an angle).
/// The last projection is on the first surface given, so a point ends exactly
/// on a true geometry when the other is a plane.
inline std::optional<Vector_3> project_on_both(const Local_surface& s1, const Local_surface& s2,
                                               const Boundary_projector* g, Vector_3 p, double scale) {
  // Both on the true geometry, which knows the curve where they meet: start
  // from its closest point there (the alternation below then only removes
  // the curve's own tolerance against the surfaces, and keeps it if it fails).
  std::optional<Vector_3> on_ridge;
  if (g && g->knows_ridges() && s1.kind == Local_surface::Kind::geometry && s2.kind == Local_surface::Kind::geometry &&
      !s1.projector && !s2.projector)
    if (const auto q = g->project_ridge(s1.patch, s2.patch, p); q && q->allFinite()) on_ridge = *q, p = *q;
  const auto alternate = [&]() -> std::optional<Vector_3> {
    const double tol = 1e-14 * std::max(scale, 1e-300);
    for (int it = 0; it < 100; ++it) {
      const auto q2 = project_on(s2, g, p);
      if (!q2) return std::nullopt;
      const auto q1 = project_on(s1, g, *q2);
      if (!q1) return std::nullopt;
      const double step = (*q1 - p).norm();
      p = *q1;
      if (step <= tol) {
        const auto check = project_on(s2, g, p);
        if (check && (*check - p).norm() <= 1e3 * tol) return p;
      }
    }
    return std::nullopt;
  };
  const auto q = alternate();
  return q ? q : on_ridge;
}

/// The local surface of `patch` near vertices ends[0..n): the true geometry if
/// given, else a plane when the patch is planar (and coplanar) at every end.
template <class Mesh>
Local_surface local_surface(const Mesh& mesh, const Boundary_projector* g, int patch,
                            std::initializer_list<std::pair<Index, const Patch_star*>> ends) {
  Local_surface s;
  s.patch = patch;
  if (g && g->has_patch(patch)) {
    s.kind = Local_surface::Kind::geometry;
    return s;
  }
  const Patch_star* first = nullptr;
  for (const auto& [v, star] : ends) {
    if (!star || star->faces == 0 || !star->planar) return s;
    if (!first) first = star, s.origin = mesh.point(v);
    else if (!projection_detail::parallel(star->normal, first->normal)) return s;
  }
  if (!first) return s;
  s.kind = Local_surface::Kind::plane;
  s.normal = first->normal;
  for (int k = 0; k < 3; ++k)
    if (std::abs(s.normal[k]) > 1.0 - 1e-15) s.normal = Vector_3::Zero(), s.normal[k] = first->normal[k] > 0 ? 1.0 : -1.0;
  return s;
}

/// Tangent at ridge vertex v of the ridge through v and w: the derivative at
/// v of the parabola through u (v's other ridge neighbour), v, w — or, when v
/// ends the ridge, through v, w and w's other ridge neighbour z. Returns zero
/// when neither exists.
inline Vector_3 ridge_tangent(const Vector_3& v, const Vector_3& w, const std::optional<Vector_3>& u,
                              const std::optional<Vector_3>& z) {
  if (u) {  // nodes u at −l0, v at 0, w at l1
    const double l0 = (v - *u).norm(), l1 = (w - v).norm();
    if (!(l0 > 0.0) || !(l1 > 0.0)) return Vector_3::Zero();
    return -l1 / (l0 * (l0 + l1)) * *u + (l1 - l0) / (l0 * l1) * v + l0 / (l1 * (l0 + l1)) * w;
  }
  if (z) {  // nodes v at 0, w at l1, z at l1 + l2
    const double l1 = (w - v).norm(), l2 = (*z - w).norm();
    const double t1 = l1, t2 = l1 + l2;
    if (!(l1 > 0.0) || !(l2 > 0.0)) return Vector_3::Zero();
    return -(t1 + t2) / (t1 * t2) * v + t2 / (t1 * l2) * w - t1 / (t2 * l2) * *z;
  }
  return Vector_3::Zero();
}

/// Distance from the midpoint of the segment (x, y) to the true geometry of
/// `patch` (0 when there is none, or the projection is ambiguous).
template <class Context>
double chord_deviation(const Context& ctx, int patch, const Vector_3& x, const Vector_3& y) {
  const Boundary_projector* g = ctx.geometry();
  if (!g || patch == no_patch || !g->has_patch(patch)) return 0.0;
  const Vector_3 m = 0.5 * (x + y);
  const Surface_projection q = g->project(patch, m);
  if (q.ambiguous || !q.point.allFinite()) return 0.0;
  return (q.point - m).norm();
}

/// The geometric split check (Adapt_parameters::hausd): the distance from the
/// midpoint of boundary edge (a, b) to its patch's true geometry, when the
/// edge lies on one patch that has one (else 0). ctx.shell must hold the
/// shell of (a, b). A curvature peak narrower than the edges is invisible to
/// a metric known at vertices; this sees it.
template <class Context>
double surface_edge_deviation(const Context& ctx, Index a, Index b) {
  const auto& mesh = ctx.mesh();
  std::array<int, 2> patches{no_patch, no_patch};
  if (edge_patches(mesh, ctx.shell, a, b, patches) != 1) return 0.0;
  return chord_deviation(ctx, patches[0], mesh.point(a), mesh.point(b));
}

}  // namespace Anisotropic_remeshing_3

#endif
