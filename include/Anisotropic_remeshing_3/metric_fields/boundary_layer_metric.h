// Anisotropic_remeshing_3 — the boundary-layer metric (paper Section 3.4,
// eq. 11; doc/design.md "Metric fields — Boundary layer").
//
// Step 2, the surface metric at body vertices. For a body triangle K with
// edges e1, e2, e3 written in an orthonormal frame (u, v) of its plane, the
// 2D metric M2D_K = [[a, b], [b, c]] that makes K unit solves the 3×3 system
//     a eₓ² + 2 b eₓ e_y + c e_y² = 1   for e = e1, e2, e3
// (one solution when |K| > 0). It is lifted to 3D with the mean size of K,
// h̄ = det(M2D_K)^(−1/4), along the normal n: M_K = M2D_K ⊕ h̄⁻² n nᵀ. At a body
// vertex P: M_P = exp(Σ_{K∋P} |K| ln M_K / Σ |K|). At a body point inside a
// triangle, the vertex metrics are interpolated in the Log-Euclidean sense
// with the barycentric coordinates.
//
// Step 3, at a point x with distance Φ(x), nearest body point P, unit normal
// direction n = ∇Φ/‖∇Φ‖: the tangential part of M_P (its restriction to the
// plane ⊥ n) is diagonalised in that plane, giving the frame (u, v) and the
// sizes h_u = (uᵀ M_P u)^(−1/2), h_v = (vᵀ M_P v)^(−1/2); the normal size is
// the growth law's h_n(Φ); M_bl = [u v n] diag(h_u⁻², h_v⁻², h_n⁻²) [u v n]ᵀ.
// (The OCR of the paper prints the tangential exponent as −2; −1/2 is meant.)
// Sizes are capped by hmax. Beyond the layer thickness the field is "off":
// hmax⁻² I, the neutral element of the intersection with any metric whose
// sizes are ≤ hmax.
//
// Growth laws: the paper's continuous h_n(Φ) = h0 exp(α Φ) and the discrete
// geometric law h0 q^k as a continuous one: layer k spans [y_k, y_{k+1}] with
// y_{k+1} = y_k + h_n(y_k), y_0 = 0; for h_n(Φ) = h0 + (q − 1) Φ this gives
// y_k = h0 (q^k − 1)/(q − 1) and h_n(y_k) = h0 q^k exactly, so a unit mesh of
// the geometric law has the layers h0, h0 q, h0 q², ...
//
// Details of the body smaller than the layer thickness switch the layer off
// by themselves (the paper's point): the level sets of Φ at heights larger
// than a detail are smooth offsets that no longer see it, and ∇Φ (so the
// layer's normal) follows those offsets, not the detail's own normals.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BOUNDARY_LAYER_METRIC_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BOUNDARY_LAYER_METRIC_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The normal size as a function of the distance to the body.
struct Boundary_layer_law {
  enum class Kind { geometric, exponential };
  Kind kind = Kind::geometric;
  double h0 = 0.0;      ///< the first layer's height, > 0
  double growth = 1.2;  ///< geometric: the ratio q ≥ 1; exponential: α ≥ 0
  int layers = 0;       ///< the number of layers (0: no thickness limit)

  /// Throws on h0 ≤ 0, q < 1, α < 0, a non-finite number or a negative layer count.
  void check() const {
    if (!(h0 > 0.0) || !std::isfinite(h0))
      throw Error("boundary layer: h0 must be a positive number, got " + std::to_string(h0));
    if (kind == Kind::geometric && (!(growth >= 1.0) || !std::isfinite(growth)))
      throw Error("boundary layer: the growth ratio q must be >= 1, got " + std::to_string(growth));
    if (kind == Kind::exponential && (!(growth >= 0.0) || !std::isfinite(growth)))
      throw Error("boundary layer: the growth factor alpha must be >= 0, got " + std::to_string(growth));
    if (layers < 0) throw Error("boundary layer: the layer count must be >= 0, got " + std::to_string(layers));
  }
  /// h_n(Φ).
  double normal_size(double phi) const {
    return kind == Kind::geometric ? h0 + (growth - 1.0) * phi : h0 * std::exp(growth * phi);
  }
  /// y_k, the height of the top of layer k (y_0 = 0).
  double layer_height(int k) const {
    double y = 0.0;
    for (int i = 0; i < k; ++i) y += normal_size(y);
    return y;
  }
  /// y_layers, or +∞ without a layer count.
  double thickness() const {
    return layers > 0 ? layer_height(layers) : std::numeric_limits<double>::infinity();
  }
};

namespace boundary_layer_detail {
/// An orthonormal pair spanning the plane ⊥ n (n unit).
inline std::pair<Vector_3, Vector_3> plane_frame(const Vector_3& n) {
  const Vector_3 a = std::abs(n[0]) < 0.9 ? Vector_3(1, 0, 0) : Vector_3(0, 1, 0);
  const Vector_3 u = n.cross(a).normalized();
  return {u, n.cross(u)};
}
}  // namespace boundary_layer_detail

/// M_K, the metric for which triangle (a, b, c) is unit (the 3×3 system (S)),
/// lifted to 3D with the triangle's mean size along its normal. Throws on a
/// triangle without area.
inline Metric_3 triangle_unit_metric(const Vector_3& a, const Vector_3& b, const Vector_3& c) {
  const Vector_3 cross = (b - a).cross(c - a);
  if (!(cross.norm() > 0.0)) throw Error("boundary layer: a body triangle has no area");
  const Vector_3 n = cross.normalized();
  const Vector_3 u = (b - a).normalized(), v = n.cross(u);
  Eigen::Matrix3d A;
  const Vector_3 edges[3] = {b - a, c - b, a - c};
  for (int i = 0; i < 3; ++i) {
    const double x = edges[i].dot(u), y = edges[i].dot(v);
    A.row(i) << x * x, 2 * x * y, y * y;
  }
  const Eigen::Vector3d s = A.fullPivLu().solve(Eigen::Vector3d::Ones());
  const double det2 = s[0] * s[2] - s[1] * s[1];
  if (!(det2 > 0.0) || !(s[0] > 0.0)) throw Error("boundary layer: a body triangle's unit metric is not definite");
  const double mean_size = std::pow(det2, -0.25);
  const Matrix_3 m = s[0] * u * u.transpose() + s[1] * (u * v.transpose() + v * u.transpose()) +
                     s[2] * v * v.transpose() + (n * n.transpose()) / (mean_size * mean_size);
  return Metric_3::from_matrix(m);
}

/// ln M_P at every body vertex (indexed by mesh vertex; zero elsewhere):
/// the area-weighted Log-Euclidean mean of the unit metrics of its triangles.
inline std::vector<Symmetric_3> body_vertex_log_metrics(const Body_surface& body) {
  std::vector<Symmetric_3> sum(body.vertices().empty() ? 0 : body.vertices().back() + 1, Symmetric_3{{0, 0, 0, 0, 0, 0}});
  std::vector<double> area(sum.size(), 0.0);
  for (Index k = 0; k < body.size(); ++k) {
    const auto& t = body.triangles()[k];
    const Metric_3 mk = triangle_unit_metric(body.point(t[0]), body.point(t[1]), body.point(t[2]));
    const Symmetric_3 lk = mk.log();
    const double a = 0.5 * body.area_normal(k).norm();
    for (Index v : t) sum[v] += a * lk, area[v] += a;
  }
  for (Index v = 0; v < sum.size(); ++v)
    if (area[v] > 0.0) sum[v] = (1.0 / area[v]) * sum[v];
  return sum;
}

/// Eq. 11 from its ingredients: the distance Φ, the unit normal direction n,
/// the surface metric M_P at the nearest body point, the law and hmax.
inline Metric_3 boundary_layer_metric(double phi, const Vector_3& n, const Metric_3& mp, const Boundary_layer_law& law,
                                      double hmax) {
  if (phi > law.thickness()) return Metric_3::isotropic(hmax);
  const auto [u0, v0] = boundary_layer_detail::plane_frame(n);
  const Matrix_3 mpm = mp.matrix();
  Eigen::Matrix2d s;
  s << u0.dot(mpm * u0), u0.dot(mpm * v0), v0.dot(mpm * u0), v0.dot(mpm * v0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s);
  Matrix_3 frame;
  Vector_3 h;
  for (int k = 0; k < 2; ++k) {
    frame.col(k) = eig.eigenvectors()(0, k) * u0 + eig.eigenvectors()(1, k) * v0;
    h[k] = std::min(hmax, 1.0 / std::sqrt(std::max(eig.eigenvalues()[k], 1e-300)));
  }
  frame.col(2) = n;
  h[2] = std::min(hmax, law.normal_size(phi));
  return Metric_3::from_sizes(frame, h);
}

/// The boundary-layer metric as a metric field (a model of Metric_field_3):
/// at the mesh's vertices from the distance map (Φ, nearest triangle and the
/// L2-projected ∇Φ); at any other point by an exact AABB query (Φ, nearest
/// triangle, and n = (x − P)/Φ, the exact gradient of the distance there).
/// Intersect it with an inviscid metric (Intersection_metric_field) and grade
/// the vertex metrics (gradation.h) as with any field.
class Boundary_layer_metric_field {
 public:
  /// The body and its distance map are shared (held by the field and its
  /// copies; not null). hmax > 0 caps every size and is the size beyond the layer.
  Boundary_layer_metric_field(std::shared_ptr<const Body_surface> body, std::shared_ptr<const Distance_map> map,
                              const Boundary_layer_law& law, double hmax)
      : body_(std::move(body)), map_(std::move(map)), law_(law), hmax_(hmax), log_mp_(body_vertex_log_metrics(*body_)) {
    law.check();
    if (!(hmax > 0.0) || !std::isfinite(hmax))
      throw Error("boundary layer: hmax must be a positive number, got " + std::to_string(hmax));
  }

  const Boundary_layer_law& law() const { return law_; }
  double hmax() const { return hmax_; }
  const Body_surface& body() const { return *body_; }
  const Distance_map& distance_map() const { return *map_; }

  /// M_P at body vertex v.
  Metric_3 body_vertex_metric(Index v) const { return Metric_3::exp(log_mp_.at(v)); }
  /// M_P at a body point: Log-Euclidean interpolation of its triangle's vertex metrics.
  Metric_3 body_point_metric(const Body_closest_point& c) const {
    const auto& t = body_->triangles()[c.triangle];
    Symmetric_3 s{{0, 0, 0, 0, 0, 0}};
    for (int i = 0; i < 3; ++i) s += c.barycentric[i] * log_mp_[t[i]];
    return Metric_3::exp(s);
  }

  /// The unit direction of ∇Φ at vertex v (the L2 projection; where it
  /// vanishes, the exact direction, or the nearest triangle's normal).
  Vector_3 vertex_normal(Index v) const {
    const Vector_3 g = map_->gradient[v];
    if (g.norm() > 1e-12) return g.normalized();
    return exact_normal(map_->points[v], map_->nearest[v]);
  }

  /// At vertex `hint.vertex` of the distance map's mesh, when p is its point,
  /// from the map; elsewhere at(p).
  Metric_3 metric(const Vector_3& p, Location_hint& hint) const {
    const Index v = hint.vertex;
    if (v < map_->points.size() && map_->is_near(v) && map_->points[v] == p)
      return boundary_layer_metric(map_->phi[v], vertex_normal(v), body_point_metric(map_->nearest[v]), law_, hmax_);
    return at(p);
  }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const { return at(p); }

  /// M_bl at any point, by an exact query.
  Metric_3 at(const Vector_3& p) const {
    const Body_closest_point c = body_->closest(p);
    if (c.distance > law_.thickness()) return Metric_3::isotropic(hmax_);
    return boundary_layer_metric(c.distance, exact_normal(p, c), body_point_metric(c), law_, hmax_);
  }

 private:
  Vector_3 exact_normal(const Vector_3& p, const Body_closest_point& c) const {
    const Vector_3 d = p - c.point;
    if (d.norm() > 1e-14 * (1.0 + p.norm())) return d.normalized();
    return body_->area_normal(c.triangle).normalized();
  }

  std::shared_ptr<const Body_surface> body_;
  std::shared_ptr<const Distance_map> map_;
  Boundary_layer_law law_;
  double hmax_;
  std::vector<Symmetric_3> log_mp_;
};

static_assert(Metric_field_3<Boundary_layer_metric_field>);

/// Patch ids from "7" or "1,2,7"; throws on anything else (names the bad item).
inline std::vector<int> parse_patch_ids(const std::string& text) {
  std::vector<int> ids;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    std::size_t used = 0;
    int id = 0;
    try {
      id = std::stoi(item, &used);
    } catch (...) {
      used = 0;
    }
    if (item.empty() || used != item.size())
      throw Error("boundary layer: '" + item + "' in '" + text + "' is not a patch id (expected e.g. 7 or 1,2,7)");
    ids.push_back(id);
    start = end + 1;
  }
  return ids;
}

/// The boundary-layer metric at every vertex of `mesh`, for the body patches
/// `body` (the metric route: write it, then adapt to it).
template <Remeshable_mesh_3 Mesh>
std::vector<Metric_3> boundary_layer_metric_at_vertices(const Mesh& mesh, std::span<const int> body_ids,
                                                        const Boundary_layer_law& law, double hmax) {
  auto body = std::make_shared<const Body_surface>(mesh, body_ids);
  auto map = std::make_shared<const Distance_map>(distance_map(mesh, *body));
  const Boundary_layer_metric_field field(std::move(body), std::move(map), law, hmax);
  std::vector<Metric_3> m(mesh.vertex_capacity(), Metric_3::isotropic(hmax));
  for (Index v = 0; v < m.size(); ++v)
    if (mesh.is_vertex_alive(v)) m[v] = metric_at_vertex(field, v, mesh.point(v));
  return m;
}

/// The field's metric at every vertex of `mesh` (dead vertices: hmax⁻² I).
template <Remeshable_mesh_3 Mesh>
std::vector<Metric_3> boundary_layer_vertex_metrics(const Mesh& mesh, const Boundary_layer_metric_field& field) {
  std::vector<Metric_3> m(mesh.vertex_capacity(), Metric_3::isotropic(field.hmax()));
  for (Index v = 0; v < m.size(); ++v)
    if (mesh.is_vertex_alive(v)) m[v] = metric_at_vertex(field, v, mesh.point(v));
  return m;
}

}  // namespace Anisotropic_remeshing_3

#endif
