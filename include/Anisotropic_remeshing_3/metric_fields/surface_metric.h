// Anisotropic_remeshing_3 — the discrete surface geometry of the boundary
// (vertex normals per patch, the mesh's own deviation) and the surface metric
// of eqs. 8–10 (doc/design.md "Metric fields — Surface").
//
// At a boundary vertex x_i of patch P with unit normal n_i (the area-weighted
// mean of the normals of P's triangles at x_i), every neighbour x_j across a
// triangle of P gives two points of the local height field: x_j itself and the
// mid-edge point of the cubic Hermite curve of eq. 9 at t = ½,
//   m = ½ (x_i + x_j) + (r_i − r_j) / 8,
//   r_k = ‖e‖ · t_k,  t_k the edge e = x_j − x_i projected into the tangent plane
//                     at x_k and normalized,
// both in the frame (u_i, v_i, n_i) at x_i: (u, v, σ). The least-squares fit
// σ = a u² + b v² + c uv (normal equations, Eigen's LDLT) gives
// S = [[a, c/2], [c/2, b]], σ ≈ ½ κ (direction)² so S's eigenvalues are half the
// principal curvatures. With a deviation ε, the tangential eigenvalues are
// |s_k| / (γ ε), γ = surface_deviation_factor = 3/2: an edge of metric length L
// then has Euclidean length h with s h² = γ ε L², its chord's sagitta is
// s h²/4 = γ ε L²/4 and an equilateral triangle's centroid lies s h²/3 =
// γ ε L²/3 off the surface (to leading order in h × curvature). γ = 3/2 is the
// largest factor that keeps the centroid of a triangle whose edges are all at
// the unit bound L = √2 within ε (its chords then within 3ε/4); eq. 10's γ = 1 (doc/design.md) left unit triangles
// at ε/3 and made about 1.5 × the surface vertices (torus in a box,
// doc/surfaces.md). The tangential eigenvalues are at least hmax⁻² (flat
// directions end at hmax); the normal eigenvalue is hmax⁻². A vertex on several patches (a ridge or a corner)
// gets the intersection of its patches' metrics; interior vertices hmax⁻² I.
//
// ε is the user's tolerance (`hausd`) or, when 0, the input mesh's own
// deviation: the largest distance between a Hermite mid-edge point and its
// chord's midpoint over the boundary edges inside patches (so adapting to it
// keeps the surface no worse than it is).
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_SURFACE_METRIC_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_SURFACE_METRIC_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/geometry/hermite_curve.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <optional>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

struct Surface_metric_parameters {
  double hausdorff = 0.0;  ///< ε > 0; 0: the input mesh's own deviation
  double hmin = 0.0;       ///< smallest size (0: none)
  double hmax = 0.0;       ///< largest size, and the normal size (> 0 required)
  /// Ridges inside a patch: an edge whose two triangles' normals are more than
  /// this apart (degrees; the engine's --angle), or a ridge edge of the mesh
  /// file, or an edge with other than two triangles of the patch. The fit at
  /// a vertex never uses points across a ridge: a vertex on one gets one star
  /// per side (a sector), each fitted alone, and their metrics intersected,
  /// as for a vertex on two patches. ≥ 180: no ridge inside patches.
  double ridge_angle_degrees = 45.0;
  /// ε of some patches (patch id -> ε > 0), in place of `hausdorff` there
  /// (local parameters: a patch's hausd). A vertex on several patches gets
  /// the intersection of its patches' metrics, each with its own ε.
  std::map<int, double> patch_hausdorff{};
};

/// The boundary as the surface metric sees it: per vertex and patch, a
/// normal and the neighbours across that patch's triangles; a vertex on a
/// ridge inside a patch has one star per side of it (sector).
struct Boundary_geometry {
  struct Patch_star {
    int patch = 0;
    Vector_3 normal = Vector_3::Zero();  ///< unit, area-weighted mean of the star's triangle normals
    std::vector<Index> neighbours;       ///< sorted, distinct
    std::vector<std::size_t> triangles;  ///< the star's boundary triangles (indices into Mesh_data::triangles), sorted
  };
  std::vector<std::vector<Patch_star>> stars;  ///< per vertex; empty for interior vertices
  std::size_t ridge_edges = 0;                 ///< edges inside patches taken as ridges

  /// The first star of v on `patch` (its only one away from ridges).
  const Patch_star* star(Index v, int patch) const {
    for (const Patch_star& s : stars[v])
      if (s.patch == patch) return &s;
    return nullptr;
  }
  /// The star of v on `patch` that holds boundary triangle t (the side of a
  /// ridge a neighbour sees v from); else star(v, patch).
  const Patch_star* star(Index v, int patch, std::size_t t) const {
    for (const Patch_star& s : stars[v])
      if (s.patch == patch && std::binary_search(s.triangles.begin(), s.triangles.end(), t)) return &s;
    return star(v, patch);
  }
};

namespace surface_detail {

inline Vector_3 point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

}  // namespace surface_detail

/// Vertex normals per patch (per side of a ridge) and patch neighbours, from
/// the boundary triangles. Throws on a triangle index out of range or a
/// degenerate (zero-area) triangle.
inline Boundary_geometry boundary_geometry(const Mesh_data& mesh, double ridge_angle_degrees = 45.0) {
  using surface_detail::point;
  Boundary_geometry g;
  g.stars.resize(mesh.points.size());
  const std::size_t nt = mesh.triangles.size();
  std::vector<Vector_3> area_normals(nt);
  auto patch_of = [&](std::size_t k) { return k < mesh.triangle_refs.size() ? mesh.triangle_refs[k] : 0; };
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& t = mesh.triangles[k];
    for (Index v : t)
      if (v >= mesh.points.size())
        throw Error("boundary triangle " + std::to_string(k + 1) + " has vertex " + std::to_string(v + 1) + " of " +
                    std::to_string(mesh.points.size()));
    area_normals[k] = 0.5 * (point(mesh, t[1]) - point(mesh, t[0])).cross(point(mesh, t[2]) - point(mesh, t[0]));
    if (!(area_normals[k].norm() > 0.0)) throw Error("boundary triangle " + std::to_string(k + 1) + " has no area");
  }
  // Ridge edges inside patches: (edge key, patch).
  auto key_of = [](Index a, Index b) { return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b)); };
  std::set<std::pair<std::uint64_t, int>> ridges;
  {
    struct Side {
      std::uint64_t key;
      int patch;
      std::size_t triangle;
      bool forward;  // the triangle runs the edge from its smaller vertex
    };
    std::vector<Side> sides;
    sides.reserve(3 * nt);
    for (std::size_t k = 0; k < nt; ++k)
      for (int c = 0; c < 3; ++c) {
        const Index a = mesh.triangles[k][c], b = mesh.triangles[k][(c + 1) % 3];
        sides.push_back({key_of(a, b), patch_of(k), k, a < b});
      }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
      return x.key != y.key ? x.key < y.key : x.patch < y.patch;
    });
    const bool by_angle = ridge_angle_degrees < 180.0;
    const double cos_limit = std::cos(ridge_angle_degrees * 3.14159265358979323846 / 180.0);
    for (std::size_t i = 0; i < sides.size();) {
      std::size_t j = i + 1;
      while (j < sides.size() && sides[j].key == sides[i].key && sides[j].patch == sides[i].patch) ++j;
      bool ridge = j - i != 2;
      if (!ridge && by_angle) {
        Vector_3 na = area_normals[sides[i].triangle].normalized(), nb = area_normals[sides[i + 1].triangle].normalized();
        if (sides[i].forward == sides[i + 1].forward) nb = -nb;  // one of them oriented the other way
        ridge = na.dot(nb) < cos_limit;
      }
      if (ridge) ridges.insert({sides[i].key, sides[i].patch});
      i = j;
    }
    for (Index r : mesh.ridges)
      if (r < mesh.edges.size()) {
        const auto& e = mesh.edges[r];
        auto lo = std::lower_bound(sides.begin(), sides.end(), key_of(e[0], e[1]),
                                   [](const Side& x, std::uint64_t k) { return x.key < k; });
        for (; lo != sides.end() && lo->key == key_of(e[0], e[1]); ++lo) ridges.insert({lo->key, lo->patch});
      }
  }
  g.ridge_edges = ridges.size();
  // Per vertex: its triangles, grouped by patch, then into sectors joined
  // across the edges through the vertex that are not ridges.
  std::vector<std::vector<std::size_t>> incident(mesh.points.size());
  for (std::size_t k = 0; k < nt; ++k)
    for (Index v : mesh.triangles[k]) incident[v].push_back(k);
  std::vector<std::size_t> parent;
  for (Index v = 0; v < mesh.points.size(); ++v) {
    const std::vector<std::size_t>& ts = incident[v];
    if (ts.empty()) continue;
    parent.resize(ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i) parent[i] = i;
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::size_t i = 0; i < ts.size(); ++i)
      for (std::size_t j = i + 1; j < ts.size(); ++j) {
        if (patch_of(ts[i]) != patch_of(ts[j])) continue;
        for (Index w : mesh.triangles[ts[i]]) {
          if (w == v) continue;
          const auto& tj = mesh.triangles[ts[j]];
          if (tj[0] != w && tj[1] != w && tj[2] != w) continue;
          if (!ridges.count({key_of(v, w), patch_of(ts[i])})) parent[find(i)] = find(j);
        }
      }
    std::vector<std::size_t> root_star(ts.size(), std::size_t(-1));
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const std::size_t r = find(i);
      if (root_star[r] == std::size_t(-1)) {
        root_star[r] = g.stars[v].size();
        g.stars[v].push_back({patch_of(ts[i]), Vector_3::Zero(), {}, {}});
      }
      Boundary_geometry::Patch_star& s = g.stars[v][root_star[r]];
      const auto& t = mesh.triangles[ts[i]];
      s.normal += area_normals[ts[i]];
      s.triangles.push_back(ts[i]);
      for (Index w : t)
        if (w != v) s.neighbours.push_back(w);
    }
  }
  for (auto& stars : g.stars)
    for (auto& s : stars) {
      const double n = s.normal.norm();
      // Opposite triangles of one patch at a vertex (a fold): no normal; keep 0.
      s.normal = n > 0.0 ? Vector_3(s.normal / n) : Vector_3::Zero();
      std::sort(s.neighbours.begin(), s.neighbours.end());
      s.neighbours.erase(std::unique(s.neighbours.begin(), s.neighbours.end()), s.neighbours.end());
      std::sort(s.triangles.begin(), s.triangles.end());
    }
  return g;
}

namespace surface_detail {

/// The star of neighbour w seen from star s of v: the one that holds a
/// triangle of s through the edge v–w (the same side of any ridge).
inline const Boundary_geometry::Patch_star* neighbour_star(const Mesh_data& mesh, const Boundary_geometry& g,
                                                           const Boundary_geometry::Patch_star& s, Index w) {
  for (std::size_t t : s.triangles) {
    const auto& tr = mesh.triangles[t];
    if (tr[0] == w || tr[1] == w || tr[2] == w) return g.star(w, s.patch, t);
  }
  return g.star(w, s.patch);
}

}  // namespace surface_detail

/// The input surface's own deviation: the largest distance between a Hermite
/// mid-edge point and its chord's midpoint, over the edges inside patches.
inline double surface_deviation(const Mesh_data& mesh, const Boundary_geometry& g) {
  double worst = 0.0;
  for (Index v = 0; v < g.stars.size(); ++v)
    for (const auto& s : g.stars[v])
      for (Index w : s.neighbours) {
        if (w < v) continue;
        const auto* sw = surface_detail::neighbour_star(mesh, g, s, w);
        if (!sw || s.normal.isZero() || sw->normal.isZero()) continue;
        const Vector_3 a = surface_detail::point(mesh, v), b = surface_detail::point(mesh, w);
        worst = std::max(worst, (surface_detail::hermite_midpoint(a, s.normal, b, sw->normal) - 0.5 * (a + b)).norm());
      }
  return worst;
}

/// The fitted height field at a vertex: S = [[a, c/2], [c/2, b]] in the frame (u, v, n).
struct Local_quadric {
  Vector_3 u, v, n;
  double a = 0, b = 0, c = 0;
  bool fitted = false;  ///< fewer than 3 independent points: no fit (flat assumed)
};

/// The least-squares quadric of eqs. 8–10 at vertex `vertex` of the star `s`.
inline Local_quadric fit_local_quadric(const Mesh_data& mesh, const Boundary_geometry& g, Index vertex,
                                       const Boundary_geometry::Patch_star& s) {
  using surface_detail::point;
  Local_quadric q;
  q.n = s.normal;
  if (q.n.isZero()) return q;
  const Vector_3 a = std::abs(q.n[0]) < 0.9 ? Vector_3(1, 0, 0) : Vector_3(0, 1, 0);
  q.u = q.n.cross(a).normalized();
  q.v = q.n.cross(q.u);
  const Vector_3 x0 = point(mesh, vertex);
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  auto add = [&](const Vector_3& x) {
    const Vector_3 d = x - x0;
    const double u = d.dot(q.u), v = d.dot(q.v), sigma = d.dot(q.n);
    const Eigen::Vector3d row(u * u, v * v, u * v);
    ata += row * row.transpose();
    atb += row * sigma;
  };
  for (Index w : s.neighbours) {
    const Vector_3 xw = point(mesh, w);
    add(xw);
    const auto* sw = surface_detail::neighbour_star(mesh, g, s, w);
    if (sw && !sw->normal.isZero()) add(surface_detail::hermite_midpoint(x0, q.n, xw, sw->normal));
  }
  // Well posed when the rows span all three unknowns (relative to their size).
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  const double scale = ata.diagonal().maxCoeff();
  if (!(scale > 0.0) || ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * scale))
    return q;
  const Eigen::Vector3d x = ldlt.solve(atb);
  q.a = x[0], q.b = x[1], q.c = x[2];
  q.fitted = true;
  return q;
}

/// What surface_metric() found.
struct Surface_metric_report {
  double hausdorff = 0.0;           ///< the ε used
  double input_deviation = 0.0;     ///< the input surface's own deviation
  std::size_t surface_vertices = 0;
  std::size_t unfitted = 0;         ///< stars with too few points for a fit (taken flat)
};

/// The factor γ of the tangential eigenvalues |s_k| / (γ ε) (the file's head):
/// the worst unit triangle (edges of metric length √2) has its centroid at ε.
inline constexpr double surface_deviation_factor = 1.5;

/// The metric of eq. 10 from a quadric, with the sizes above:
/// tangential eigenvalues max(|s_k| / (γ ε), hmax⁻²) (s_k the eigenvalues of
/// [[a, c/2], [c/2, b]], γ = surface_deviation_factor), normal hmax⁻², bounded
/// by hmin when hmin > 0.
inline Metric_3 quadric_metric(const Local_quadric& q, double epsilon, double hmin, double hmax) {
  const double floor = 1.0 / (hmax * hmax);
  if (!q.fitted || !(epsilon > 0.0)) return Metric_3::isotropic(hmax);
  Eigen::Matrix2d shape;
  shape << q.a, 0.5 * q.c, 0.5 * q.c, q.b;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
  Matrix_3 frame;
  Vector_3 lambda;
  for (int k = 0; k < 2; ++k) {
    frame.col(k) = eig.eigenvectors()(0, k) * q.u + eig.eigenvectors()(1, k) * q.v;
    lambda[k] = std::max(std::abs(eig.eigenvalues()[k]) / (surface_deviation_factor * epsilon), floor);
  }
  frame.col(2) = q.n;
  lambda[2] = floor;
  Metric_3 m = Metric_3::from_matrix(frame * lambda.asDiagonal() * frame.transpose());
  if (hmin > 0.0) m = m.bounded(hmin, hmax);
  return m;
}

/// The quadric of eqs. 8–10 that exact principal curvatures give (a = κ1/2,
/// b = κ2/2, c = 0 in the principal frame); not `fitted` where undefined.
inline Local_quadric curvature_quadric(const Surface_curvature& c) {
  Local_quadric q;
  if (!c.defined) return q;
  q.u = c.d_max, q.v = c.d_min, q.n = c.normal;
  q.a = 0.5 * c.k_max, q.b = 0.5 * c.k_min, q.c = 0.0;
  q.fitted = true;
  return q;
}

/// The surface metric of eq. 10 from exact curvatures instead of the quadric
/// fit: `curvature(v, patch)` -> Surface_curvature at boundary vertex v of
/// `patch` (a patch it returns std::nullopt for keeps the quadric fit). The
/// sizes, ε (from the input's deviation when p.hausdorff is 0), the
/// intersection over a vertex's patches and the report are surface_metric()'s;
/// `report->unfitted` counts the pairs where the curvature is undefined.
template <class Curvature>
std::vector<Metric_3> exact_surface_metric(const Mesh_data& mesh, const Surface_metric_parameters& p,
                                           Curvature&& curvature, Surface_metric_report* report = nullptr) {
  if (!(p.hmax > 0.0) || !std::isfinite(p.hmax)) throw Error("surface metric: hmax must be a positive number");
  if (!(p.hmin >= 0.0 && p.hmin <= p.hmax)) throw Error("surface metric: need 0 <= hmin <= hmax");
  if (!(p.hausdorff >= 0.0) || !std::isfinite(p.hausdorff))
    throw Error("surface metric: the Hausdorff tolerance must be a positive number (or 0: the mesh's own deviation)");
  for (const auto& [patch, eps] : p.patch_hausdorff)
    if (!(eps > 0.0) || !std::isfinite(eps))
      throw Error("surface metric: patch " + std::to_string(patch) + ": the Hausdorff tolerance must be a positive number");
  const Boundary_geometry g = boundary_geometry(mesh, p.ridge_angle_degrees);
  Surface_metric_report r;
  r.input_deviation = surface_deviation(mesh, g);
  r.hausdorff = p.hausdorff > 0.0 ? p.hausdorff : r.input_deviation;
  std::vector<Metric_3> metrics(mesh.points.size(), Metric_3::isotropic(p.hmax));
  for (Index v = 0; v < mesh.points.size(); ++v) {
    if (g.stars[v].empty()) continue;
    ++r.surface_vertices;
    bool first = true;
    for (const auto& s : g.stars[v]) {
      const std::optional<Surface_curvature> c = curvature(v, s.patch);
      const Local_quadric q = c ? curvature_quadric(*c) : fit_local_quadric(mesh, g, v, s);
      if (!q.fitted) ++r.unfitted;
      const auto local = p.patch_hausdorff.find(s.patch);
      const double eps = local != p.patch_hausdorff.end() ? local->second : r.hausdorff;
      const Metric_3 m = quadric_metric(q, eps, p.hmin, p.hmax);
      metrics[v] = first ? m : intersection(metrics[v], m);
      first = false;
    }
  }
  if (report) *report = r;
  return metrics;
}

/// The surface metric at every vertex of `mesh` (interior vertices: hmax⁻² I).
inline std::vector<Metric_3> surface_metric(const Mesh_data& mesh, const Surface_metric_parameters& p,
                                            Surface_metric_report* report = nullptr) {
  return exact_surface_metric(
      mesh, p, [](Index, int) { return std::optional<Surface_curvature>(); }, report);
}

/// The surface metric from the exact curvatures of a geometry that gives
/// them, `g.curvature(patch, p)` -> Surface_curvature at the closest point
/// (Analytic_geometry_3, Cad_geometry_3), at the patches it describes; the
/// quadric fit on the others.
template <class G>
  requires requires(const G& g, int patch, const Vector_3& p) {
    { g.has_patch(patch) } -> std::convertible_to<bool>;
    { g.curvature(patch, p) } -> std::convertible_to<Surface_curvature>;
  }
std::vector<Metric_3> geometry_surface_metric(const Mesh_data& mesh, const G& g, const Surface_metric_parameters& p,
                                              Surface_metric_report* report = nullptr) {
  return exact_surface_metric(
      mesh, p,
      [&](Index v, int patch) -> std::optional<Surface_curvature> {
        if (!g.has_patch(patch)) return std::nullopt;
        return g.curvature(patch, Vector_3(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]));
      },
      report);
}

/// The surface metric from the analytic surfaces' exact curvatures.
inline std::vector<Metric_3> analytic_surface_metric(const Mesh_data& mesh, const Analytic_geometry_3& g,
                                                     const Surface_metric_parameters& p,
                                                     Surface_metric_report* report = nullptr) {
  return geometry_surface_metric(mesh, g, p, report);
}

}  // namespace Anisotropic_remeshing_3

#endif
