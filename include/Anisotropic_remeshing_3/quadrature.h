// Anisotropic_remeshing_3 — quadrature on tetrahedra.
//
// The Grundmann–Möller rules (A. Grundmann, H. M. Möller, "Invariant
// integration formulas for the n-simplex by combinatorial methods", SIAM J.
// Numer. Anal. 15, 1978). For index s the rule has degree 2s + 1:
//   ∫_K f ≈ |K| · n! · Σ_{i=0..s} (−1)^i 2^(−2s) (d+n−2i)^d / (i! (d+n−i)!)
//                       · Σ_{|β| = s−i} f(x_β),
// d = 2s + 1, n = 3, β ∈ ℕ⁴, x_β the point of barycentric coordinates
// (2β_j + 1)/(d + n − 2i). Written here (20 lines) rather than taken from a
// library: no Debian package ships simplex cubature; the test checks it is
// exact on every monomial up to its degree.
//
// And the integral over a tet of exp(Σ λ_i a_i), the geometric interpolation
// of positive corner values e^(a_i) (what √det of a Log-Euclidean
// interpolated metric is): the degree-5 rule where the a_i differ by at most
// 1, else the tet is cut in 8 children of equal
// volume (corners and the octahedron's 4 tets, the a's linear in between) —
// the closed form by divided differences is unstable for close a_i. Relative
// error about 1e-7 (test/quadrature_test.cpp: against the closed form for
// spreads of 0.3 to 40).
#ifndef ANISOTROPIC_REMESHING_3_QUADRATURE_H
#define ANISOTROPIC_REMESHING_3_QUADRATURE_H

#include <Anisotropic_remeshing_3/error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// One point of a tet quadrature rule: barycentric coordinates and a weight
/// (the weights sum to 1: multiply by the tet's volume).
struct Tet_quadrature_point {
  std::array<double, 4> barycentric;
  double weight;
};

/// The Grundmann–Möller rule of index s ≥ 0 (degree 2s + 1) on a tetrahedron.
inline std::vector<Tet_quadrature_point> grundmann_moller_rule(int s) {
  if (s < 0 || s > 8) throw Error("grundmann_moller_rule: index must be in [0, 8], got " + std::to_string(s));
  constexpr int n = 3;
  const int d = 2 * s + 1;
  auto factorial = [](int k) {
    double f = 1;
    for (int j = 2; j <= k; ++j) f *= j;
    return f;
  };
  std::vector<Tet_quadrature_point> rule;
  for (int i = 0; i <= s; ++i) {
    const double denominator = d + n - 2 * i;
    const double w = (i % 2 ? -1.0 : 1.0) * std::pow(2.0, -2 * s) * std::pow(denominator, d) /
                     (factorial(i) * factorial(d + n - i)) * factorial(n);
    const int m = s - i;  // all β ∈ ℕ⁴ with |β| = m
    for (int b0 = 0; b0 <= m; ++b0)
      for (int b1 = 0; b0 + b1 <= m; ++b1)
        for (int b2 = 0; b0 + b1 + b2 <= m; ++b2) {
          const int b3 = m - b0 - b1 - b2;
          rule.push_back({{(2 * b0 + 1) / denominator, (2 * b1 + 1) / denominator, (2 * b2 + 1) / denominator,
                           (2 * b3 + 1) / denominator},
                          w});
        }
  }
  return rule;
}

/// ∫ over a tet of volume `volume` of exp(Σ λ_i a_i) (λ the barycentric coordinates).
inline double integrate_exp_linear(double volume, const std::array<double, 4>& a, int depth = 0) {
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  if (*hi - *lo <= 1.0 || depth >= 6) {
    static const std::vector<Tet_quadrature_point> rule = grundmann_moller_rule(2);
    double sum = 0.0;
    for (const Tet_quadrature_point& q : rule)
      sum += q.weight * std::exp(q.barycentric[0] * a[0] + q.barycentric[1] * a[1] + q.barycentric[2] * a[2] +
                                 q.barycentric[3] * a[3]);
    return volume * sum;
  }
  auto mid = [&](int i, int j) { return 0.5 * (a[i] + a[j]); };
  const double m01 = mid(0, 1), m02 = mid(0, 2), m03 = mid(0, 3), m12 = mid(1, 2), m13 = mid(1, 3), m23 = mid(2, 3);
  const std::array<std::array<double, 4>, 8> children = {{{a[0], m01, m02, m03},
                                                          {m01, a[1], m12, m13},
                                                          {m02, m12, a[2], m23},
                                                          {m03, m13, m23, a[3]},
                                                          // The octahedron around the diagonal m02–m13.
                                                          {m02, m13, m01, m12},
                                                          {m02, m13, m12, m23},
                                                          {m02, m13, m23, m03},
                                                          {m02, m13, m03, m01}}};
  double sum = 0.0;
  for (const auto& c : children) sum += integrate_exp_linear(volume / 8.0, c, depth + 1);
  return sum;
}

}  // namespace Anisotropic_remeshing_3

#endif
