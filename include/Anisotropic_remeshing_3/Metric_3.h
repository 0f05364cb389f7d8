// Anisotropic_remeshing_3 — the metric tensor and its algebra.
//
// A metric M is a 3x3 symmetric positive definite matrix, M = R diag(λ) Rᵀ;
// the sizes it prescribes are h_i = λ_i^(-1/2) along the eigenvectors.
// See doc/design.md "Metric algebra". Components are stored in Medit order
// (xx, xy, yy, xz, yz, zz), the order of .sol files.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_3_H
#define ANISOTROPIC_REMESHING_3_METRIC_3_H

#include <Anisotropic_remeshing_3/error.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <sstream>
#include <string>

namespace Anisotropic_remeshing_3 {

using Vector_3 = Eigen::Vector3d;
using Matrix_3 = Eigen::Matrix3d;

/// A symmetric 3x3 matrix stored as 6 numbers (Medit order xx xy yy xz yz zz).
/// Used for metrics and for their logarithms (which need not be definite).
struct Symmetric_3 {
  std::array<double, 6> c{0, 0, 0, 0, 0, 0};

  static Symmetric_3 from_matrix(const Matrix_3& m) {
    return {{m(0, 0), 0.5 * (m(0, 1) + m(1, 0)), m(1, 1), 0.5 * (m(0, 2) + m(2, 0)),
             0.5 * (m(1, 2) + m(2, 1)), m(2, 2)}};
  }
  Matrix_3 matrix() const {
    Matrix_3 m;
    m << c[0], c[1], c[3], c[1], c[2], c[4], c[3], c[4], c[5];
    return m;
  }
  double xx() const { return c[0]; }
  double xy() const { return c[1]; }
  double yy() const { return c[2]; }
  double xz() const { return c[3]; }
  double yz() const { return c[4]; }
  double zz() const { return c[5]; }

  /// eᵀ S e, the squared length of e when S is a metric.
  double quadratic_form(const Vector_3& e) const {
    return c[0] * e[0] * e[0] + c[2] * e[1] * e[1] + c[5] * e[2] * e[2] +
           2.0 * (c[1] * e[0] * e[1] + c[3] * e[0] * e[2] + c[4] * e[1] * e[2]);
  }
  double determinant() const {
    return c[0] * (c[2] * c[5] - c[4] * c[4]) - c[1] * (c[1] * c[5] - c[4] * c[3]) +
           c[3] * (c[1] * c[4] - c[2] * c[3]);
  }
  Symmetric_3& operator+=(const Symmetric_3& o) {
    for (int i = 0; i < 6; ++i) c[i] += o.c[i];
    return *this;
  }
  friend Symmetric_3 operator+(Symmetric_3 a, const Symmetric_3& b) { return a += b; }
  friend Symmetric_3 operator*(double s, Symmetric_3 a) {
    for (double& x : a.c) x *= s;
    return a;
  }
  friend bool operator==(const Symmetric_3&, const Symmetric_3&) = default;
};

/// Eigen-decomposition of a symmetric matrix: S = R diag(values) Rᵀ, the
/// columns of R orthonormal, values ascending.
struct Symmetric_eigen_3 {
  Vector_3 values;
  Matrix_3 vectors;
};

inline Symmetric_eigen_3 eigen_decomposition(const Symmetric_3& s) {
  // The iterative solver (not computeDirect): its eigenvalues keep an absolute
  // accuracy of eps·|λ|max, which the closed form loses for anisotropy > 1e4.
  Eigen::SelfAdjointEigenSolver<Matrix_3> solver(s.matrix());
  return {solver.eigenvalues(), solver.eigenvectors()};
}

/// R diag(f(λ)) Rᵀ, the spectral function the log and exp are made of.
template <class F>
Symmetric_3 spectral_map(const Symmetric_eigen_3& e, F f) {
  const Vector_3 v(f(e.values[0]), f(e.values[1]), f(e.values[2]));
  return Symmetric_3::from_matrix(e.vectors * v.asDiagonal() * e.vectors.transpose());
}

/// An SPD metric tensor.
class Metric_3 {
 public:
  /// The identity: unit sizes in every direction.
  Metric_3() : s_{{1, 0, 1, 0, 0, 1}} {}
  explicit Metric_3(const Symmetric_3& s) : s_(s) {}
  /// From Medit-ordered components xx xy yy xz yz zz (no check: see is_spd).
  static Metric_3 from_components(std::span<const double> c) {
    Symmetric_3 s;
    for (int i = 0; i < 6; ++i) s.c[i] = c[i];
    return Metric_3(s);
  }
  static Metric_3 from_matrix(const Matrix_3& m) { return Metric_3(Symmetric_3::from_matrix(m)); }
  /// Isotropic metric of size h.
  static Metric_3 isotropic(double h) { return diagonal(h, h, h); }
  /// Axis-aligned sizes hx, hy, hz.
  static Metric_3 diagonal(double hx, double hy, double hz) {
    return Metric_3(Symmetric_3{{1.0 / (hx * hx), 0, 1.0 / (hy * hy), 0, 0, 1.0 / (hz * hz)}});
  }
  /// Sizes h[i] along the orthonormal columns of R.
  static Metric_3 from_sizes(const Matrix_3& R, const Vector_3& h) {
    const Vector_3 lambda(1.0 / (h[0] * h[0]), 1.0 / (h[1] * h[1]), 1.0 / (h[2] * h[2]));
    return from_matrix(R * lambda.asDiagonal() * R.transpose());
  }

  const Symmetric_3& tensor() const { return s_; }
  const std::array<double, 6>& components() const { return s_.c; }
  Matrix_3 matrix() const { return s_.matrix(); }
  /// det M, as the product of the pivots of a Cholesky factorization with
  /// diagonal pivoting. That is backward stable (relative error ~eps·λmax/λmin,
  /// what the stored components allow), where the cofactor expansion of
  /// Symmetric_3::determinant cancels down to eps·(λmax/λmin)²·λmax/λmid:
  /// 4 % off at size ratio 1e4 and meaningless (even negative) beyond.
  /// Not positive definite: the cofactor expansion.
  double determinant() const {
    Matrix_3 a = s_.matrix();
    int order[3] = {0, 1, 2};
    double det = 1.0;
    for (int k = 0; k < 3; ++k) {
      int p = k;
      for (int i = k + 1; i < 3; ++i)
        if (a(order[i], order[i]) > a(order[p], order[p])) p = i;
      std::swap(order[k], order[p]);
      const int r = order[k];
      const double pivot = a(r, r);
      if (!(pivot > 0.0)) return s_.determinant();
      det *= pivot;
      for (int i = k + 1; i < 3; ++i)
        for (int j = k + 1; j < 3; ++j) a(order[i], order[j]) -= a(order[i], r) * a(r, order[j]) / pivot;
    }
    return det;
  }

  /// Squared length eᵀ M e of e in this metric.
  double squared_length(const Vector_3& e) const { return s_.quadratic_form(e); }
  double length(const Vector_3& e) const { return std::sqrt(std::max(0.0, squared_length(e))); }

  Symmetric_eigen_3 eigen() const { return eigen_decomposition(s_); }
  /// Sizes h_i = λ_i^(-1/2), descending (largest size first), with eigen() order reversed.
  Vector_3 sizes() const {
    const Vector_3 l = eigen().values;
    return {1.0 / std::sqrt(l[0]), 1.0 / std::sqrt(l[1]), 1.0 / std::sqrt(l[2])};
  }

  /// True when the 6 numbers are finite and the matrix is positive definite.
  bool is_spd() const {
    for (double x : s_.c)
      if (!std::isfinite(x)) return false;
    const Vector_3 l = eigen().values;
    return l[0] > 0.0 && std::isfinite(l[2]);
  }

  /// ln M = R ln(Λ) Rᵀ.
  Symmetric_3 log() const {
    return spectral_map(eigen(), [](double x) { return std::log(x); });
  }
  /// exp S = R exp(Λ) Rᵀ, always SPD.
  static Metric_3 exp(const Symmetric_3& s) {
    return Metric_3(spectral_map(eigen_decomposition(s), [](double x) { return std::exp(x); }));
  }

  /// M with its sizes clamped to [hmin, hmax] and its anisotropy ratio
  /// hmax_local/hmin_local to at most max_ratio (the finest size is kept and
  /// the coarser ones are lowered to max_ratio times it).
  Metric_3 bounded(double hmin, double hmax, double max_ratio = 0.0) const {
    const Symmetric_eigen_3 e = eigen();
    const double lmax = 1.0 / (hmin * hmin), lmin = 1.0 / (hmax * hmax);
    Vector_3 l;
    for (int i = 0; i < 3; ++i) l[i] = std::clamp(e.values[i], lmin, lmax);
    if (max_ratio > 0.0) {
      const double floor = l.maxCoeff() / (max_ratio * max_ratio);
      for (int i = 0; i < 3; ++i) l[i] = std::max(l[i], floor);
    }
    return from_matrix(e.vectors * l.asDiagonal() * e.vectors.transpose());
  }

  /// Scales every eigenvalue by s (sizes by s^(-1/2)).
  Metric_3 scaled(double s) const { return Metric_3(s * s_); }

  friend bool operator==(const Metric_3&, const Metric_3&) = default;

 private:
  Symmetric_3 s_;
};

/// Throws an Error naming `what` (e.g. "vertex 12 of field.sol") when m is not SPD.
inline void require_spd(const Metric_3& m, const std::string& what) {
  if (m.is_spd()) return;
  std::ostringstream out;
  out.precision(17);
  out << what << ": metric is not symmetric positive definite (components xx xy yy xz yz zz =";
  for (double x : m.components()) out << ' ' << x;
  out << ")";
  throw Error(out.str());
}

// ---- Log-Euclidean interpolation (eq. 5) --------------------------------------

/// exp(Σ w_i ln M_i) from metrics given by their logarithms, Σ w_i = 1.
inline Metric_3 log_euclidean_from_logs(std::span<const Symmetric_3> logs, std::span<const double> weights) {
  Symmetric_3 sum;
  for (std::size_t i = 0; i < logs.size(); ++i) sum += weights[i] * logs[i];
  return Metric_3::exp(sum);
}

/// M(x) = exp(Σ w_i ln M_i): unique, independent of the order, keeps anisotropy.
inline Metric_3 log_euclidean_interpolation(std::span<const Metric_3> metrics, std::span<const double> weights) {
  if (metrics.size() != weights.size()) throw Error("log_euclidean_interpolation: as many weights as metrics expected");
  Symmetric_3 sum;
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    if (weights[i] == 0.0) continue;
    sum += weights[i] * metrics[i].log();
  }
  return Metric_3::exp(sum);
}

/// Interpolation along an edge: exp((1-t) ln Ma + t ln Mb).
inline Metric_3 log_euclidean_interpolation(const Metric_3& a, const Metric_3& b, double t) {
  const Metric_3 m[2] = {a, b};
  const double w[2] = {1.0 - t, t};
  return log_euclidean_interpolation(m, w);
}

// ---- Intersection by simultaneous reduction -----------------------------------

/// M1 ∩ M2: the largest ellipsoid contained in both unit balls.
/// With P the M1-orthonormal eigenvectors of M1⁻¹M2 (Pᵀ M1 P = I, Pᵀ M2 P = diag(ν)),
/// M = P⁻ᵀ diag(max(1, ν)) P⁻¹ = M1 P diag(max(1, ν)) Pᵀ M1.
inline Metric_3 intersection(const Metric_3& m1, const Metric_3& m2) {
  // Work in the frame where M1 is the identity: rotate M2 into M1's
  // eigenframe (M1 = R diag(λ) Rᵀ) and scale entry (i, j) by (λi λj)^(-1/2).
  // Scaling in the eigenframe keeps each entry's error relative to its own
  // scale; multiplying by M1^(-1/2) in the world frame instead spreads
  // errors of eps·λmax/λmin over every entry, which made the result ~100×
  // less accurate at size ratio 1e6 (1e-5 relative, the weak direction 1 % off).
  const Symmetric_eigen_3 e1 = m1.eigen();
  const Vector_3 root(std::sqrt(e1.values[0]), std::sqrt(e1.values[1]), std::sqrt(e1.values[2]));
  Matrix_3 n = e1.vectors.transpose() * m2.matrix() * e1.vectors;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) n(i, j) /= root[i] * root[j];
  const Symmetric_eigen_3 en = eigen_decomposition(Symmetric_3::from_matrix(n));
  const Vector_3 mu = en.values.cwiseMax(1.0);
  const Matrix_3 q = e1.vectors * root.asDiagonal() * en.vectors;
  return Metric_3::from_matrix(q * mu.asDiagonal() * q.transpose());
}

// ---- Lengths, volumes, qualities ----------------------------------------------

/// Eq. 1 from the two end lengths l_a = √(eᵀM_a e), l_b = √(eᵀM_b e):
/// the length under geometric interpolation of the size, (l_a − l_b)/ln(l_a/l_b),
/// and (l_a + l_b)/2 when |l_a − l_b| ≤ tolerance·max(l_a, l_b) (relative;
/// the UGAWG reports use an absolute 1e-3, see ugawg_edge_length in
/// statistics.h). The max keeps the length independent of the edge's
/// orientation: with l_a alone, a→b and b→a took different branches near the
/// switch and differed by up to ~1e-7 relative.
inline double edge_length_from_ends(double la, double lb, double tolerance = 1e-3) {
  if (std::abs(la - lb) <= tolerance * std::max(la, lb) || la <= 0.0 || lb <= 0.0) return 0.5 * (la + lb);
  return (la - lb) / std::log(la / lb);
}

/// Metric length of the edge a→b (eq. 1) with metrics M_a, M_b at its ends.
inline double edge_length(const Vector_3& a, const Vector_3& b, const Metric_3& ma, const Metric_3& mb,
                          double tolerance = 1e-3) {
  const Vector_3 e = b - a;
  return edge_length_from_ends(ma.length(e), mb.length(e), tolerance);
}

/// Signed Euclidean volume, positive when (a, b, c, d) is positively oriented
/// in the library's convention: det[b−a, c−a, d−a] / 6 > 0.
inline double tet_volume(const Vector_3& a, const Vector_3& b, const Vector_3& c, const Vector_3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

/// |K|_M = √det((M1+M2+M3+M4)/4)·|K|.
inline double metric_volume(const std::array<Vector_3, 4>& p, const std::array<Metric_3, 4>& m) {
  const Metric_3 avg(0.25 * (m[0].tensor() + m[1].tensor() + m[2].tensor() + m[3].tensor()));
  return std::sqrt(std::max(0.0, avg.determinant())) * tet_volume(p[0], p[1], p[2], p[3]);
}

/// The six edges of a tet as pairs of local vertex numbers.
inline constexpr int tet_edge_vertices[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/// Eq. 3: Q = (36/3^(1/3)) |K|_M^(2/3) / Σ l_M(e_i)², 1 for the regular unit
/// tet, ≤ 0 for a flat or inverted one (signed: negative volume gives −|Q|).
inline double quality_eq3(const std::array<Vector_3, 4>& p, const std::array<Metric_3, 4>& m) {
  double sum = 0.0;
  for (const auto& ev : tet_edge_vertices) {
    const double l = edge_length(p[ev[0]], p[ev[1]], m[ev[0]], m[ev[1]]);
    sum += l * l;
  }
  const double v = metric_volume(p, m);
  const double c = 36.0 / std::cbrt(3.0);
  return std::copysign(c * std::cbrt(v * v), v) / sum;
}

/// x^(2/3) for x ≥ 0, to full double precision, without libm's cbrt (which
/// was a sixth of the engine's time): a bit-level first guess, then Newton.
inline double pow_two_thirds(double x) {
  if (!(x > 0.0)) return 0.0;
  if (!std::isfinite(x)) return x;
  const double y2 = x * x;  // cbrt(x²)
  if (!(y2 > 1e-300) || !std::isfinite(y2)) return std::cbrt(y2);
  std::uint64_t bits;
  std::memcpy(&bits, &y2, sizeof bits);
  bits = bits / 3 + 0x2a9f7893782da1ceull;  // ≈ cbrt by halving the exponent's thirds
  double r;
  std::memcpy(&r, &bits, sizeof r);
  for (int i = 0; i < 4; ++i) r -= (r - y2 / (r * r)) / 3.0;
  return r;
}

/// Mean-ratio quality of a tet in one metric M (UGAWG form):
/// Q = (V_M / V_eq)^(2/3) / (Σ eᵀ M e / 6), V_M = V √det M, V_eq = 1/(6√2).
/// `sqrt_det` is √det M (cached per vertex by callers in hot loops).
inline double mean_ratio_quality(const std::array<Vector_3, 4>& p, const Symmetric_3& m, double sqrt_det) {
  const double v = tet_volume(p[0], p[1], p[2], p[3]) * sqrt_det;
  double sum = 0.0;
  for (const auto& ev : tet_edge_vertices) sum += m.quadratic_form(p[ev[1]] - p[ev[0]]);
  if (!(sum > 0.0)) return 0.0;
  constexpr double v_eq = 0.11785113019775792;  // 1/(6√2)
  const double r = v / v_eq;
  return std::copysign(pow_two_thirds(std::abs(r)), r) / (sum / 6.0);
}

/// UGAWG mean ratio: the metric is the corner metric of largest determinant.
inline double ugawg_quality(const std::array<Vector_3, 4>& p, const std::array<Metric_3, 4>& m) {
  int best = 0;
  double best_det = m[0].determinant();
  for (int i = 1; i < 4; ++i) {
    const double d = m[i].determinant();
    if (d > best_det) best = i, best_det = d;
  }
  return mean_ratio_quality(p, m[best].tensor(), std::sqrt(std::max(0.0, best_det)));
}

/// Sets the unit-mesh bounds of eq. 2.
inline constexpr double unit_length_min = 0.70710678118654752;  // 1/√2
inline constexpr double unit_length_max = 1.41421356237309505;  // √2

}  // namespace Anisotropic_remeshing_3

#endif
