// Anisotropic_remeshing_3 — the surface metric of `--hausd` evaluated at any
// point from the geometry alone (issue 17: "adapting again with the same
// --hausd and model is nearly a fixed point").
//
// The surface metric of surface_metric.h is known at the vertices of the mesh
// it was computed on; a run stores it there (a background field over its
// input), interior vertices at hmax, and the engine grades it along the
// current mesh's edges. Each cycle of a solver loop therefore adapts to
// another field: the next input has other vertices and other edges. Here the
// field is a function of the point and the model only:
//
//   M(x) = hmax⁻² I ∩ ⋂_P G(K_P(y_P), ‖x − y_P‖),
//
// over the curved patches P of the geometry, y_P the closest point of P's
// surface to x (the geometry's own projection: analytic surfaces, CAD faces,
// trimmed), K_P(y) the metric of eq. 10 from P's exact principal curvatures at
// y (quadric_metric of curvature_quadric: the sizes of surface_metric(), γ,
// hmin and hmax included), and G the gradation law of metric_fields/gradation.h
// applied over the distance (the anisotropic law: each size h grows to
// h + d ln β; the isotropic law: the metric scaled by (1 + √(dᵀK d) ln β)⁻²).
// On the surface (d = 0) this is the metric a vertex there gets from
// geometry_surface_metric() in its tangent plane; its normal size is not hmax
// but what the engine's gradation made of it along a curved surface: graded
// from a neighbour whose frame is turned by κ s, a tangential size h bounds
// the normal one by (h + s ln β) / sin(κ s), least over s at
// tan(κ s) − κ s = h κ / ln β (turned_size(); on the hemisphere-cylinder's
// body, radius 0.5 at ε = 0.05, 0.46 instead of hmax = 24.5: without it the
// field asks for tets 90 times longer across the body than along it, and the
// first run ended at min quality 0.04). Off the surface, the sizes grow with the distance to the
// surface at the rate the engine's edge-by-edge gradation allows, but along the
// straight line to the surface instead of along the mesh's edges. So the
// engine needs no gradation of its own over this field (the job turns it off).
//
// Patches are skipped where they cannot matter: a patch whose curvature is
// zero at every input vertex (planes: K = hmax⁻² I everywhere), and a patch
// whose smallest size h_P (over its input vertices, with a margin of 2) grown
// over the distance from x to its bounding box (widened by a tenth of its
// diagonal) is already hmax. A patch the geometry does not describe makes the
// field refuse (use the vertex-based surface metric there).
//
// Copies share the geometry (std::shared_ptr). Not thread safe with a CAD model
// (OpenCASCADE's evaluators keep caches), like the CAD projection itself.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_GEOMETRIC_SURFACE_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_GEOMETRIC_SURFACE_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// What the point-evaluated surface metric needs besides the geometry.
struct Geometric_surface_metric_parameters {
  /// ε (> 0: 0 is not allowed here; the caller resolves --hausd input first),
  /// hmin, hmax, the patches' own ε; ridge_angle_degrees is not used.
  Surface_metric_parameters surface{};
  double hgrad = 1.3;                              ///< the gradation β > 1 over the distance to the surface
  Gradation_law law = Gradation_law::anisotropic;  ///< as the engine's default (Adapt_parameters::gradation_law)
};

/// The size across a surface that turns: a tangential size h along a
/// direction of curvature κ, graded at ln β along the surface, bounds the
/// size along the normal at s's start by min over the arc s of
/// (h + s ln β) / sin(κ s) (the direction at arc s is turned by κ s), reached
/// where tan u − u = h κ / ln β (u = κ s in (0, π/2), by bisection).
inline double turned_size(double h, double kappa, double log_beta) {
  if (!(kappa > 0.0) || !(log_beta > 0.0)) return std::numeric_limits<double>::infinity();
  const double target = h * kappa / log_beta;
  double lo = 0.0, hi = 0.5 * std::numbers::pi;
  for (int i = 0; i < 60; ++i) {
    const double u = 0.5 * (lo + hi);
    (std::tan(u) - u < target ? lo : hi) = u;
  }
  const double u = 0.5 * (lo + hi);
  return (h + u / kappa * log_beta) / std::sin(u);
}

/// The surface metric at any point from the geometry `G` (a model of
/// Surface_geometry_3 that also gives `curvature(patch, p)`:
/// Analytic_geometry_3, Cad_geometry_3), graded over the distance to the
/// surface (the file's head). A model of Metric_field_3.
template <class G>
  requires requires(const G& g, int patch, const Vector_3& p) {
    { g.has_patch(patch) } -> std::convertible_to<bool>;
    { g.project(patch, p) } -> std::convertible_to<Surface_projection>;
    { g.curvature(patch, p) } -> std::convertible_to<Surface_curvature>;
  }
class Geometric_surface_metric_field {
 public:
  /// The patches are those of `mesh`'s boundary triangles (each must be one
  /// the geometry describes, else Error); their curvature bounds and boxes are
  /// taken at its boundary vertices. `mesh` is not kept.
  Geometric_surface_metric_field(std::shared_ptr<const G> geometry, const Mesh_data& mesh,
                                 const Geometric_surface_metric_parameters& p)
      : geometry_(std::move(geometry)), p_(p) {
    const Surface_metric_parameters& s = p.surface;
    if (!geometry_) throw Error("geometric surface metric: no geometry");
    if (!(s.hmax > 0.0) || !std::isfinite(s.hmax)) throw Error("geometric surface metric: hmax must be a positive number");
    if (!(s.hmin >= 0.0 && s.hmin <= s.hmax)) throw Error("geometric surface metric: need 0 <= hmin <= hmax");
    if (!(s.hausdorff > 0.0) || !std::isfinite(s.hausdorff))
      throw Error("geometric surface metric: the Hausdorff tolerance must be a positive number");
    if (!(p.hgrad > 1.0) || !std::isfinite(p.hgrad))
      throw Error("geometric surface metric: the gradation must be > 1, got " + std::to_string(p.hgrad));
    log_beta_ = std::log(p.hgrad);
    std::map<int, std::vector<Index>> vertices;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (Index v : mesh.triangles[t]) vertices[mesh.triangle_refs[t]].push_back(v);
    for (auto& [patch, list] : vertices) {
      if (!geometry_->has_patch(patch))
        throw Error("geometric surface metric: patch " + std::to_string(patch) + " is not in the geometry");
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      Patch q;
      q.id = patch;
      const auto local = s.patch_hausdorff.find(patch);
      q.epsilon = local != s.patch_hausdorff.end() ? local->second : s.hausdorff;
      q.lo = Vector_3::Constant(std::numeric_limits<double>::infinity()), q.hi = -q.lo;
      double largest = 0.0;
      bool curved = false;
      for (Index v : list) {
        const Vector_3 x(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
        q.lo = q.lo.cwiseMin(x), q.hi = q.hi.cwiseMax(x);
        const Surface_curvature c = geometry_->curvature(patch, x);
        if (!c.defined) continue;
        curved = curved || std::max(std::abs(c.k_max), std::abs(c.k_min)) > 0.0;
        largest = std::max(largest, patch_metric(q, c).eigen().values.maxCoeff());
      }
      if (!curved) continue;  // flat at every vertex: K = hmax⁻² I, no constraint
      const Vector_3 margin = Vector_3::Constant(0.1 * (q.hi - q.lo).norm());
      q.lo -= margin, q.hi += margin;
      q.smallest_size = 0.5 / std::sqrt(std::max(largest, 1.0 / (s.hmax * s.hmax)));  // a margin of 2
      patches_.push_back(q);
    }
  }

  /// The metric at p (the hint is not used: the field needs no location).
  Metric_3 metric(const Vector_3& p, Location_hint&) const { return at(p); }
  /// interpolate() ignores the corners and weights (the field is known everywhere).
  static constexpr bool ignores_corners = true;
  /// The metric at p (the corners and weights are not used).
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const { return at(p); }

  /// The metric at p: hmax⁻² I intersected with every curved patch's graded metric.
  Metric_3 at(const Vector_3& p) const {
    const double hmax = p_.surface.hmax;
    Metric_3 m = Metric_3::isotropic(hmax);
    for (const Patch& q : patches_) {
      const double box = (q.lo - p).cwiseMax(p - q.hi).cwiseMax(0.0).norm();
      if (q.smallest_size + box * log_beta_ >= hmax) continue;
      const Surface_projection y = geometry_->project(q.id, p);
      const Vector_3 e = p - y.point;
      if (q.smallest_size + e.norm() * log_beta_ >= hmax) continue;
      const Surface_curvature c = geometry_->curvature(q.id, y.point);
      if (!c.defined) continue;
      Metric_3 k = patch_metric(q, c);
      if (e.squaredNorm() > 0.0) k = grow_metric(k, e, log_beta_, p_.law);
      m = intersection(m, k);
    }
    return m;
  }

  /// The patches that can constrain the metric (curved somewhere), by id.
  std::vector<int> curved_patches() const {
    std::vector<int> ids;
    for (const Patch& q : patches_) ids.push_back(q.id);
    return ids;
  }
  const Geometric_surface_metric_parameters& parameters() const { return p_; }

 private:
  struct Patch {
    int id = 0;
    double epsilon = 0.0;
    double smallest_size = 0.0;  ///< half the smallest size seen at the input's vertices
    Vector_3 lo = Vector_3::Zero(), hi = Vector_3::Zero();
  };
  /// K_P at a point of curvature c: eq. 10's metric, its normal size bounded
  /// by the turn of the surface (the file's head).
  Metric_3 patch_metric(const Patch& q, const Surface_curvature& c) const {
    const double hmax = p_.surface.hmax;
    const Metric_3 k = quadric_metric(curvature_quadric(c), q.epsilon, p_.surface.hmin, hmax);
    double normal_size = hmax;
    for (const auto& [kappa, d] : {std::pair{c.k_max, c.d_max}, std::pair{c.k_min, c.d_min}})
      if (std::abs(kappa) > 0.0)
        normal_size = std::min(normal_size, turned_size(1.0 / std::sqrt(d.dot(k.matrix() * d)), std::abs(kappa), log_beta_));
    if (!(normal_size < hmax)) return k;
    const Matrix_3 nn = c.normal * c.normal.transpose();
    return Metric_3::from_matrix(k.matrix() + (1.0 / (normal_size * normal_size) - 1.0 / (hmax * hmax)) * nn);
  }

  std::shared_ptr<const G> geometry_;
  Geometric_surface_metric_parameters p_;
  double log_beta_ = 0.0;
  std::vector<Patch> patches_;
};

}  // namespace Anisotropic_remeshing_3

#endif
