// Anisotropic_remeshing_3 — the Lp interpolation-error metric of a solution
// field (eq. 6 of the paper; doc/design.md "Metric fields — Lp"):
//
//   M = D · det(|H|)^(−1/(2p+3)) · |H|,
//
// H the recovered Hessian (hessian_recovery.h), |H| = R diag(max(|λ_i|, λ_floor)) Rᵀ.
//
// Normalization. With I = ∫ det|H|^(p/(2p+3)) (vertex-lumped: each tet gives a
// quarter of its volume to each corner), the complexity of M is
//   C = ∫ √det M = D^(3/2) · I,
// so a target complexity N gives D = N^(2/3) · I^(−2/3).
//
// A target error ε (eq. 7). In the continuous-mesh model the linear
// interpolation error at x of a unit mesh of M is
//   e(x) = c · trace(M^(−1/2) |H| M^(−1/2)),   c = 1/20,
// c being the mean of |u − Πu| over the regular unit tet for a quadratic u
// with Hessian H (u − Πu = ½ Σ_{i<j} λ_iλ_j e_ijᵀ H e_ij, E[λ_iλ_j] = 1/20 over
// a tet, and Σ e eᵀ = 2 I over the regular unit tet's edges). For M of eq. 6,
// trace(...) = 3 det|H|^(1/(2p+3)) / D, hence
//   ‖e‖_Lp = (3/20) · I^(1/p) / D   and   D = (3 / (20 ε)) · I^(1/p),
// and, eliminating D, ε(N) = (3/20) N^(−2/3) I^((2p+3)/(3p)) — the right-hand
// side of eq. 7 (the paper's OCR prints the exponent as (2p+3)/p; dimensional
// consistency with N^(−2/3) needs (2p+3)/(3p)). The constant is a model
// constant: like the paper's ε0/ε rescaling, it fixes how D moves with ε
// (D ∝ 1/ε) and gives the right order of magnitude.
// p = ∞: M = D·|H|, I = ∫ √det|H|, D = N^(2/3) I^(−2/3) or D = 3/(20 ε).
//
// The eigenvalue floor. |λ| is clamped to λ_floor = floor_ratio · λ_max, λ_max the
// largest |λ| over the mesh (default ratio 1e-6): scale free (H has the units
// of u / length², the metric does not, so an absolute floor such as 1/hmax²
// would depend on u's units), and small enough that nearly flat directions
// barely take complexity (their sizes end at hmax through the bounds). A field
// whose Hessian vanishes everywhere (|λ_max| ≤ 1e-10 · max|u| / L², L the
// bounding-box diagonal: a constant or linear u) has no Lp metric; it gets
// M = hmax⁻² I, the coarsest mesh allowed, rather than a division by zero.
//
// Then the sizes are bounded (Metric_3::bounded: hmin, hmax, max anisotropy),
// with a target complexity rescaled so that the bounded metric still has
// complexity N (bound_and_grade), and optionally graded (gradation.h). Several fields: one metric each,
// intersected (Metric_3.h `intersection`); with a target complexity the
// intersection is rescaled to complexity N again before the bounds.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LP_METRIC_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LP_METRIC_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/hessian_recovery.h>
#include <Anisotropic_remeshing_3/quadrature.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// How ∫ √det M (and the normalization integral) is computed on a mesh:
/// `lumped`, each tet's volume shared among its corners (Σ_v |ω_v| √det M_v);
/// `log_euclidean`, exactly for the field the engine adapts to, the
/// Log-Euclidean interpolation of the vertex metrics (√det M(x) is then the
/// geometric interpolation of the corners' √det: quadrature.h). They agree
/// on smooth fields and differ where the metric varies much across a tet.
enum class Complexity_quadrature { lumped, log_euclidean };

struct Lp_parameters {
  double p = 2;           ///< the norm, ≥ 1, or std::numeric_limits<double>::infinity()
  double complexity = 0;  ///< target complexity N > 0 ...
  double error = 0;       ///< ... or target error ε > 0 (exactly one of the two)
  double hmin = 0;        ///< smallest size; 0: no lower bound
  double hmax = 0;        ///< largest size; 0: the diagonal of the mesh's bounding box
  double max_anisotropy = 0;  ///< largest ratio of sizes at a vertex; 0: unbounded
  double hgrad = 0;           ///< gradation β > 1; 0 (or ≤ 1): no gradation
  Gradation_law gradation_law = Gradation_law::anisotropic;
  Hessian_method method = Hessian_method::least_squares;
  double eigenvalue_floor_ratio = 1e-6;  ///< λ_floor / λ_max, see the file comment
  Complexity_quadrature quadrature = Complexity_quadrature::lumped;  ///< of the normalization and the bounds
};

/// Each tet's volume shared equally among its 4 corners (the lumped mass).
inline std::vector<double> lumped_volumes(const Mesh_data& mesh) {
  std::vector<double> w(mesh.points.size(), 0.0);
  for (const auto& t : mesh.tetrahedra) {
    const double v = std::abs(tet_volume(detail::point_of(mesh, t[0]), detail::point_of(mesh, t[1]),
                                         detail::point_of(mesh, t[2]), detail::point_of(mesh, t[3])));
    for (Index c : t) w[c] += 0.25 * v;
  }
  return w;
}

/// ∫ w over the mesh, w > 0 given at the vertices: lumped, or of the geometric
/// interpolation of w inside each tet (see Complexity_quadrature).
inline double vertex_integral(const Mesh_data& mesh, std::span<const double> w, Complexity_quadrature quadrature) {
  double c = 0.0;
  if (quadrature == Complexity_quadrature::lumped) {
    const std::vector<double> lumped = lumped_volumes(mesh);
    for (std::size_t v = 0; v < lumped.size(); ++v) c += lumped[v] * w[v];
    return c;
  }
  for (const auto& t : mesh.tetrahedra) {
    const double volume = std::abs(tet_volume(detail::point_of(mesh, t[0]), detail::point_of(mesh, t[1]),
                                              detail::point_of(mesh, t[2]), detail::point_of(mesh, t[3])));
    std::array<double, 4> a;
    bool zero = false;
    for (int i = 0; i < 4; ++i) {
      zero = zero || !(w[t[i]] > 0.0);
      a[i] = zero ? 0.0 : std::log(w[t[i]]);
    }
    if (!zero) c += integrate_exp_linear(volume, a);
  }
  return c;
}

/// ∫ √det M, vertex-lumped by default (the quadrature the normalization uses by default).
inline double metric_complexity(const Mesh_data& mesh, std::span<const Metric_3> metrics,
                                Complexity_quadrature quadrature = Complexity_quadrature::lumped) {
  std::vector<double> w(metrics.size());
  for (std::size_t v = 0; v < w.size(); ++v) w[v] = std::sqrt(std::max(0.0, metrics[v].determinant()));
  return vertex_integral(mesh, w, quadrature);
}

/// The model error ε(N) of eq. 7 for a unit mesh of the Lp metric of complexity N.
inline double lp_error_for_complexity(double lp_integral, double complexity, double p) {
  const double exponent = std::isinf(p) ? 2.0 / 3.0 : (2 * p + 3) / (3 * p);
  return 0.15 * std::pow(complexity, -2.0 / 3.0) * std::pow(lp_integral, exponent);
}

namespace detail {

inline void check_lp_parameters(const Lp_parameters& q) {
  if (!(q.p >= 1.0)) throw Error("Lp metric: p must be >= 1 (or infinity), got " + std::to_string(q.p));
  const bool by_complexity = q.complexity != 0.0, by_error = q.error != 0.0;
  if (by_complexity == by_error)
    throw Error("Lp metric: give exactly one of a target complexity or a target error");
  if (by_complexity && !(q.complexity > 0.0 && std::isfinite(q.complexity)))
    throw Error("Lp metric: the target complexity must be a positive number, got " + std::to_string(q.complexity));
  if (by_error && !(q.error > 0.0 && std::isfinite(q.error)))
    throw Error("Lp metric: the target error must be a positive number, got " + std::to_string(q.error));
  if (!(q.hmin >= 0.0) || !(q.hmax >= 0.0) || (q.hmax > 0.0 && q.hmin > q.hmax))
    throw Error("Lp metric: need 0 <= hmin <= hmax, got hmin " + std::to_string(q.hmin) + ", hmax " +
                std::to_string(q.hmax));
  if (!(q.max_anisotropy == 0.0 || q.max_anisotropy >= 1.0))
    throw Error("Lp metric: the maximum anisotropy must be >= 1 (or 0: none), got " +
                std::to_string(q.max_anisotropy));
  if (!(q.eigenvalue_floor_ratio > 0.0 && q.eigenvalue_floor_ratio <= 1.0))
    throw Error("Lp metric: the eigenvalue floor ratio must be in (0, 1]");
}

inline double bounding_box_diagonal(const Mesh_data& mesh) {
  if (mesh.points.empty()) return 0.0;
  Vector_3 lo = point_of(mesh, 0), hi = lo;
  for (Index v = 0; v < mesh.points.size(); ++v) lo = lo.cwiseMin(point_of(mesh, v)), hi = hi.cwiseMax(point_of(mesh, v));
  return (hi - lo).norm();
}

inline double effective_hmax(const Mesh_data& mesh, const Lp_parameters& q) {
  if (q.hmax > 0.0) return q.hmax;
  const double d = bounding_box_diagonal(mesh);
  return d > 0.0 ? d : 1.0;
}

}  // namespace detail

namespace detail {
/// normalized_lp_metric; `*degenerate` tells whether the Hessian vanished (M = hmax⁻² I).
inline std::vector<Metric_3> normalized_lp_metric(const Mesh_data& mesh, std::span<const double> u,
                                                  std::span<const Symmetric_3> hessians, const Lp_parameters& q,
                                                  bool* degenerate) {
  *degenerate = false;
  detail::check_lp_parameters(q);
  detail::require_field(mesh, u, "Lp metric");
  const std::size_t n = mesh.points.size();
  if (hessians.size() != n) throw Error("Lp metric: one Hessian per vertex expected");
  std::vector<Symmetric_eigen_3> eig(n);
  double lambda_max = 0.0, u_max = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    for (double c : hessians[v].c)
      if (!std::isfinite(c)) throw Error("Lp metric: vertex " + std::to_string(v + 1) + ": non-finite Hessian");
    eig[v] = eigen_decomposition(hessians[v]);
    lambda_max = std::max(lambda_max, eig[v].values.cwiseAbs().maxCoeff());
    u_max = std::max(u_max, std::abs(u[v]));
  }
  const double hmax = detail::effective_hmax(mesh, q);
  const double diagonal = detail::bounding_box_diagonal(mesh);
  if (!(lambda_max > 1e-10 * u_max / (diagonal * diagonal)) || lambda_max == 0.0) {
    *degenerate = true;
    return std::vector<Metric_3>(n, Metric_3::isotropic(hmax));  // zero Hessian: coarsest allowed
  }

  const bool infinite = std::isinf(q.p);
  const double det_exponent = infinite ? 0.0 : -1.0 / (2 * q.p + 3);
  const double integrand_exponent = infinite ? 0.5 : q.p / (2 * q.p + 3);
  const double floor = q.eigenvalue_floor_ratio * lambda_max;
  std::vector<Metric_3> m(n);
  std::vector<double> det(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Vector_3 l = eig[v].values.cwiseAbs().cwiseMax(floor);
    det[v] = l.prod();
    const Vector_3 scaled = std::pow(det[v], det_exponent) * l;
    m[v] = Metric_3::from_matrix(eig[v].vectors * scaled.asDiagonal() * eig[v].vectors.transpose());
  }
  std::vector<double> integrand(n);
  for (std::size_t v = 0; v < n; ++v) integrand[v] = std::pow(det[v], integrand_exponent);
  const double integral = vertex_integral(mesh, integrand, q.quadrature);
  if (!(integral > 0.0)) throw Error("Lp metric: the mesh has no volume");
  const double scale = q.complexity > 0.0 ? std::pow(q.complexity / integral, 2.0 / 3.0)
                                          : 0.15 / q.error * (infinite ? 1.0 : std::pow(integral, 1.0 / q.p));
  for (Metric_3& mv : m) mv = mv.scaled(scale);
  return m;
}
}  // namespace detail

/// Eq. 6, normalized (complexity or error), before bounds and gradation.
/// `u` only serves the zero-Hessian test (its magnitude); `hessians` are H_R(u).
inline std::vector<Metric_3> normalized_lp_metric(const Mesh_data& mesh, std::span<const double> u,
                                                  std::span<const Symmetric_3> hessians, const Lp_parameters& q) {
  bool degenerate = false;
  return detail::normalized_lp_metric(mesh, u, hessians, q, &degenerate);
}

/// Bounds (hmin, hmax, anisotropy) then, when hgrad > 1, gradation, in place.
///
/// With a target complexity N and `keep_complexity`, the bounds are applied to
/// s·M with s found so that the bounded metric has complexity N again (to
/// 1e-3, at most 30 steps s ← s·(N/C)^(2/3); C grows monotonically with s):
/// without this, hmax raises the complexity of fields with flat regions and hmin
/// lowers that of sharp ones, so the vertex count would drift from N. A
/// bound that makes N unreachable (hmax everywhere still above N, say) ends at
/// the nearest reachable complexity. Gradation, applied last, only refines.
inline void bound_and_grade(const Mesh_data& mesh, std::vector<Metric_3>& metrics, const Lp_parameters& q,
                            bool keep_complexity = false) {
  const double hmax = detail::effective_hmax(mesh, q);
  const std::vector<Metric_3> unbounded = metrics;
  double s = 1.0;
  for (int step = 0; step < 30; ++step) {
    for (std::size_t v = 0; v < metrics.size(); ++v)
      metrics[v] = (s == 1.0 ? unbounded[v] : unbounded[v].scaled(s)).bounded(q.hmin, hmax, q.max_anisotropy);
    if (!keep_complexity || !(q.complexity > 0.0)) break;
    const double c = metric_complexity(mesh, metrics, q.quadrature);
    if (!(c > 0.0) || std::abs(c / q.complexity - 1.0) < 1e-3) break;
    s *= std::pow(q.complexity / c, 2.0 / 3.0);
  }
  if (q.hgrad > 1.0) {
    std::vector<Vector_3> points(mesh.points.size());
    for (Index v = 0; v < points.size(); ++v) points[v] = detail::point_of(mesh, v);
    Gradation_parameters g;
    g.beta = q.hgrad;
    g.law = q.gradation_law;
    gradate(metrics, points, unique_edges(mesh.tetrahedra), g);
  }
}

/// The Lp metric of the scalar vertex field u: recovery, eq. 6, normalization, bounds, gradation.
/// Throws Error on bad parameters (p < 1, neither or both of N and ε, ...) and on a
/// field of the wrong size or with a non-finite value (naming the 1-based vertex).
inline std::vector<Metric_3> lp_metric(const Mesh_data& mesh, std::span<const double> u, const Lp_parameters& q) {
  detail::check_lp_parameters(q);
  const std::vector<Symmetric_3> h = recover_hessian(mesh, u, q.method);
  bool degenerate = false;
  std::vector<Metric_3> m = detail::normalized_lp_metric(mesh, u, h, q, &degenerate);
  bound_and_grade(mesh, m, q, !degenerate);
  return m;
}

/// Several fields: one normalized metric each, intersected; with a target
/// complexity the intersection is rescaled to that complexity; then bounds and gradation.
inline std::vector<Metric_3> lp_metric(const Mesh_data& mesh, std::span<const std::span<const double>> fields,
                                       const Lp_parameters& q) {
  detail::check_lp_parameters(q);
  if (fields.empty()) throw Error("Lp metric: no field given");
  std::vector<Metric_3> m;
  bool all_degenerate = true;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    std::vector<Metric_3> mf;
    try {
      bool degenerate = false;
      mf = detail::normalized_lp_metric(mesh, fields[f], recover_hessian(mesh, fields[f], q.method), q, &degenerate);
      all_degenerate = all_degenerate && degenerate;
    } catch (const Error& e) {
      throw Error("field " + std::to_string(f + 1) + ": " + e.what());
    }
    if (m.empty()) {
      m = std::move(mf);
    } else {
      for (std::size_t v = 0; v < m.size(); ++v) m[v] = intersection(m[v], mf[v]);
    }
  }
  if (q.complexity > 0.0 && fields.size() > 1 && !all_degenerate) {
    // Scaling M by s scales its complexity by s^(3/2).
    const double s = std::pow(q.complexity / metric_complexity(mesh, m, q.quadrature), 2.0 / 3.0);
    for (Metric_3& mv : m) mv = mv.scaled(s);
  }
  bound_and_grade(mesh, m, q, !all_degenerate);
  return m;
}

/// The Lp metric of every scalar field of a solution (intersected), for `ar3 metric`.
inline std::vector<Metric_3> lp_metric(const Mesh_data& mesh, const Solution_data& solution, const Lp_parameters& q) {
  if (solution.vertex_count != mesh.points.size())
    throw Error("Lp metric: the solution has " + std::to_string(solution.vertex_count) + " vertices, the mesh " +
                std::to_string(mesh.points.size()));
  std::vector<std::span<const double>> fields;
  for (const Field_data& f : solution.fields)
    if (f.kind == Field_kind::scalar) fields.emplace_back(f.values);
  if (fields.empty()) throw Error("Lp metric: the solution has no scalar field");
  return lp_metric(mesh, std::span<const std::span<const double>>(fields), q);
}

}  // namespace Anisotropic_remeshing_3

#endif
