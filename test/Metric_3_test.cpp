// Tests of Metric_3.h: every equation against a hand computation or an
// invariant, for isotropic metrics and for anisotropy ratios up to 1e6.
//
// About tolerances. A metric with size ratio r (eigenvalue ratio r²) stored
// in a rotated frame has components of magnitude λmax, each carrying an
// absolute rounding error of about eps·λmax. Any backward-stable computation
// therefore gets the weak direction (eigenvalue λmin = λmax/r²) only to a
// relative accuracy of eps·r². Tests compare whole tensors in the Frobenius
// norm (relative error eps·small constant) and check weak-direction
// quantities (determinants, qualities of very stretched tets) with a
// tolerance that grows like eps·r².
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Matrix_3;
using ar3::Metric_3;
using ar3::Symmetric_3;
using ar3::Vector_3;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

/// Size ratios hmax/hmin the anisotropic tests run over.
const std::vector<double> anisotropy_ratios = {1.0, 10.0, 1e3, 1e6};

/// Tolerance on quantities that depend on the weak direction (see the head
/// of this file): a safety factor times eps·r², never below `floor`.
double weak_direction_tolerance(double ratio, double floor = 1e-13) {
  return std::max(floor, 64.0 * eps * ratio * ratio);
}

std::mt19937_64& random_engine() {
  static std::mt19937_64 engine(20090101);
  return engine;
}

double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random_engine()); }

/// A uniformly distributed rotation (normalized Gaussian quaternion).
Matrix_3 random_rotation() {
  std::normal_distribution<double> gauss;
  Eigen::Quaterniond q(gauss(random_engine()), gauss(random_engine()), gauss(random_engine()),
                       gauss(random_engine()));
  q.normalize();
  return q.toRotationMatrix();
}

/// A metric of size ratio exactly `ratio` (largest/smallest size) in a random
/// frame, with sizes in [h, h·ratio] and a random middle size.
Metric_3 random_metric(double ratio) {
  const double h = std::pow(10.0, uniform(-3.0, 0.0));
  const double middle = h * std::pow(ratio, uniform(0.0, 1.0));
  return Metric_3::from_sizes(random_rotation(), Vector_3(h * ratio, middle, h));
}

double frobenius(const Matrix_3& m) { return m.norm(); }

double relative_difference(const Metric_3& a, const Metric_3& b) {
  return frobenius(a.matrix() - b.matrix()) / std::max(frobenius(a.matrix()), frobenius(b.matrix()));
}

double smallest_eigenvalue(const Matrix_3& m) {
  return ar3::eigen_decomposition(Symmetric_3::from_matrix(m)).values[0];
}

/// The regular tetrahedron of edge 1, positively oriented.
std::array<Vector_3, 4> regular_unit_tet() {
  return {Vector_3(0, 0, 0), Vector_3(1, 0, 0), Vector_3(0.5, std::sqrt(3.0) / 2.0, 0),
          Vector_3(0.5, std::sqrt(3.0) / 6.0, std::sqrt(2.0 / 3.0))};
}

std::array<Metric_3, 4> same_metric(const Metric_3& m) { return {m, m, m, m}; }

/// M^(-1/2), so that p ↦ M^(-1/2) p maps a unit tet onto a tet unit in M.
Matrix_3 inverse_square_root(const Metric_3& m) {
  const ar3::Symmetric_eigen_3 e = m.eigen();
  const Vector_3 d(1.0 / std::sqrt(e.values[0]), 1.0 / std::sqrt(e.values[1]), 1.0 / std::sqrt(e.values[2]));
  return e.vectors * d.asDiagonal() * e.vectors.transpose();
}

/// ∫₀¹ f(t) dt by composite Gauss–Legendre with 5 points on n panels
/// (degree 9 exact on each panel: far below 1e-13 for the smooth integrands here).
template <class F>
double integrate(F f, int panels = 200) {
  static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                 0.9061798459386640};
  static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  double sum = 0.0;
  const double h = 1.0 / panels;
  for (int k = 0; k < panels; ++k) {
    const double mid = (k + 0.5) * h;
    double panel = 0.0;
    for (int i = 0; i < 5; ++i) panel += weight[i] * f(mid + 0.5 * h * node[i]);
    sum += 0.5 * h * panel;
  }
  return sum;
}

/// The length of an edge whose end lengths are la and lb when the size
/// varies geometrically along it: ∫₀¹ la^(1−t) lb^t dt, by quadrature.
double geometric_length_by_quadrature(double la, double lb) {
  return integrate([&](double t) { return std::pow(la, 1.0 - t) * std::pow(lb, t); });
}

}  // namespace

// ---- Symmetric_3 ---------------------------------------------------------------

TEST(Symmetric_3, MeditComponentOrder) {
  // xx xy yy xz yz zz, the order of .sol files.
  const double c[6] = {1, 2, 3, 4, 5, 6};
  const Matrix_3 m = Metric_3::from_components(c).matrix();
  EXPECT_EQ(m(0, 0), 1);
  EXPECT_EQ(m(0, 1), 2);
  EXPECT_EQ(m(1, 0), 2);
  EXPECT_EQ(m(1, 1), 3);
  EXPECT_EQ(m(0, 2), 4);
  EXPECT_EQ(m(2, 0), 4);
  EXPECT_EQ(m(1, 2), 5);
  EXPECT_EQ(m(2, 1), 5);
  EXPECT_EQ(m(2, 2), 6);
  EXPECT_EQ(Symmetric_3::from_matrix(m).c, (std::array<double, 6>{1, 2, 3, 4, 5, 6}));
}

TEST(Symmetric_3, DeterminantAndQuadraticFormMatchEigen) {
  for (int trial = 0; trial < 50; ++trial) {
    Matrix_3 a = Matrix_3::Random();
    const Matrix_3 s = a + a.transpose();
    const Symmetric_3 sym = Symmetric_3::from_matrix(s);
    EXPECT_NEAR(sym.determinant(), s.determinant(), 1e-14 * std::max(1.0, std::abs(s.determinant())));
    const Vector_3 e = Vector_3::Random();
    EXPECT_NEAR(sym.quadratic_form(e), e.dot(s * e), 1e-14 * 10.0);
  }
}

// ---- Construction, sizes, eigen-decomposition -----------------------------------

TEST(Metric_3, SizesOfDiagonalAndRotatedMetrics) {
  const Metric_3 d = Metric_3::diagonal(0.5, 2.0, 0.1);
  const Vector_3 h = d.sizes();  // descending
  EXPECT_NEAR(h[0], 2.0, 1e-15);
  EXPECT_NEAR(h[1], 0.5, 1e-15);
  EXPECT_NEAR(h[2], 0.1, 1e-15);
  EXPECT_NEAR(d.length(Vector_3(0.5, 0, 0)), 1.0, 1e-15);
  EXPECT_NEAR(d.length(Vector_3(0, 0, 0.1)), 1.0, 1e-15);

  for (double ratio : anisotropy_ratios) {
    const Matrix_3 R = random_rotation();
    const Vector_3 sizes(ratio * 1e-3, std::sqrt(ratio) * 1e-3, 1e-3);
    const Metric_3 m = Metric_3::from_sizes(R, sizes);
    for (int i = 0; i < 3; ++i) {
      // The unit length along each eigenvector is its size.
      EXPECT_NEAR(m.length(sizes[i] * R.col(i)), 1.0, weak_direction_tolerance(ratio)) << "ratio " << ratio;
    }
    const Vector_3 computed = m.sizes();
    EXPECT_NEAR(computed[2] / sizes[2], 1.0, 1e-14);  // strong direction: full accuracy
    EXPECT_NEAR(computed[0] / sizes[0], 1.0, weak_direction_tolerance(ratio)) << "ratio " << ratio;
  }
}

TEST(Metric_3, IsotropicAndIdentity) {
  EXPECT_EQ(Metric_3().matrix(), Matrix_3::Identity());
  EXPECT_EQ(Metric_3::isotropic(1.0), Metric_3());
  const Metric_3 m = Metric_3::isotropic(0.25);
  EXPECT_DOUBLE_EQ(m.determinant(), std::pow(16.0, 3));
  EXPECT_DOUBLE_EQ(m.scaled(0.5).squared_length(Vector_3(1, 0, 0)), 8.0);
}

// ---- log / exp ------------------------------------------------------------------

TEST(Metric_3, LogExpRoundTrip) {
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 20; ++trial) {
      const Metric_3 m = random_metric(ratio);
      const Metric_3 back = Metric_3::exp(m.log());
      // Backward stable both ways: the whole tensor comes back to a few eps.
      EXPECT_LT(relative_difference(back, m), 1e-13) << "ratio " << ratio;
      EXPECT_TRUE(back.is_spd());
    }
  }
}

TEST(Metric_3, LogOfDiagonalIsLogOfEigenvalues) {
  const Symmetric_3 l = Metric_3::diagonal(0.5, 2.0, 1e-3).log();
  EXPECT_NEAR(l.xx(), std::log(4.0), 1e-15);
  EXPECT_NEAR(l.yy(), std::log(0.25), 1e-15);
  EXPECT_NEAR(l.zz(), std::log(1e6), 1e-13);
  EXPECT_NEAR(l.xy(), 0.0, 1e-15);
  EXPECT_NEAR(l.xz(), 0.0, 1e-15);
  EXPECT_NEAR(l.yz(), 0.0, 1e-15);
}

TEST(Metric_3, ExpOfSymmetricThenLogRoundTrip) {
  for (int trial = 0; trial < 20; ++trial) {
    // A symmetric (not necessarily definite) matrix with eigenvalues in [-14, 14],
    // i.e. a metric of anisotropy up to e^14 ≈ 1.2e6 in sizes.
    const Matrix_3 R = random_rotation();
    const Vector_3 v(uniform(-14, 14), uniform(-14, 14), uniform(-14, 14));
    const Symmetric_3 s = Symmetric_3::from_matrix(R * v.asDiagonal() * R.transpose());
    const Metric_3 m = Metric_3::exp(s);
    ASSERT_TRUE(m.is_spd());
    const Symmetric_3 back = m.log();
    // ln of the weak eigenvalue is known to eps·(λmax/λmin) ≈ eps·e^28 relative... in
    // absolute terms: δ(ln λ) = δλ/λ ≤ eps·λmax/λmin.
    const double spread = std::exp(v.maxCoeff() - v.minCoeff());
    const double tolerance = std::max(1e-13, 16.0 * eps * spread);
    EXPECT_LT((back.matrix() - s.matrix()).norm(), tolerance * std::max(1.0, s.matrix().norm()));
  }
}

// ---- bounded --------------------------------------------------------------------

TEST(Metric_3, BoundedClampsSizes) {
  const Matrix_3 R = random_rotation();
  const Metric_3 m = Metric_3::from_sizes(R, Vector_3(10.0, 1.0, 1e-3));
  const Metric_3 b = m.bounded(0.01, 5.0);
  const Vector_3 h = b.sizes();
  // The result has size ratio 500: its coarse size is known to ~eps·500².
  const double tolerance = weak_direction_tolerance(500.0);
  EXPECT_NEAR(h[0] / 5.0, 1.0, tolerance);
  EXPECT_NEAR(h[1], 1.0, tolerance);
  EXPECT_NEAR(h[2] / 0.01, 1.0, 1e-14);
  // The directions are kept: the clamped sizes are along the same eigenvectors.
  EXPECT_NEAR(b.length(5.0 * R.col(0)), 1.0, tolerance);
  EXPECT_NEAR(b.length(1.0 * R.col(1)), 1.0, tolerance);
  EXPECT_NEAR(b.length(0.01 * R.col(2)), 1.0, 1e-14);
  // Sizes already inside the bounds are untouched.
  EXPECT_LT(relative_difference(m.bounded(1e-4, 100.0), m), 1e-14);
}

TEST(Metric_3, BoundedLimitsAnisotropyRatio) {
  const Matrix_3 R = random_rotation();
  const Metric_3 m = Metric_3::from_sizes(R, Vector_3(100.0, 1.0, 0.01));
  const Metric_3 b = m.bounded(1e-3, 1e3, 10.0);
  const Vector_3 h = b.sizes();
  // The finest size is kept; the coarser ones are lowered to 10× the finest.
  EXPECT_NEAR(h[2], 0.01, 1e-14);
  EXPECT_NEAR(h[1], 0.1, 1e-13);
  EXPECT_NEAR(h[0], 0.1, 1e-13);
  EXPECT_LE(h[0] / h[2], 10.0 * (1.0 + 1e-12));
  EXPECT_NEAR(b.length(0.01 * R.col(2)), 1.0, 1e-12);
  // A ratio bound that is already met changes nothing.
  EXPECT_LT(relative_difference(m.bounded(1e-3, 1e3, 1e4 + 1.0), m), 1e-14);
}

// ---- SPD checks -----------------------------------------------------------------

TEST(Metric_3, IsSpd) {
  EXPECT_TRUE(Metric_3().is_spd());
  EXPECT_TRUE(random_metric(1e6).is_spd());
  EXPECT_FALSE(Metric_3(Symmetric_3{{1, 0, -1, 0, 0, 1}}).is_spd());      // negative eigenvalue
  EXPECT_FALSE(Metric_3(Symmetric_3{{1, 0, 0, 0, 0, 1}}).is_spd());       // zero eigenvalue
  EXPECT_FALSE(Metric_3(Symmetric_3{{0, 0, 0, 0, 0, 0}}).is_spd());       // zero matrix
  EXPECT_FALSE(Metric_3(Symmetric_3{{1, 2, 1, 0, 0, 1}}).is_spd());       // positive diagonal, indefinite
  EXPECT_FALSE(Metric_3(Symmetric_3{{-1, 0, -1, 0, 0, -1}}).is_spd());    // negative definite
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Metric_3(Symmetric_3{{nan, 0, 1, 0, 0, 1}}).is_spd());
  EXPECT_FALSE(Metric_3(Symmetric_3{{1, nan, 1, 0, 0, 1}}).is_spd());
  EXPECT_FALSE(Metric_3(Symmetric_3{{inf, 0, 1, 0, 0, 1}}).is_spd());
  EXPECT_FALSE(Metric_3(Symmetric_3{{1, 0, 1, 0, 0, -inf}}).is_spd());
}

TEST(Metric_3, RequireSpdNamesTheMetric) {
  EXPECT_NO_THROW(ar3::require_spd(Metric_3::isotropic(0.1), "vertex 3 of field.sol"));
  try {
    ar3::require_spd(Metric_3(Symmetric_3{{1, 0, -2, 0, 0, 1}}), "vertex 12 of field.sol");
    FAIL() << "no exception";
  } catch (const ar3::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vertex 12 of field.sol"), std::string::npos) << what;
    EXPECT_NE(what.find("-2"), std::string::npos) << what;  // the offending components are shown
  }
  EXPECT_THROW(ar3::require_spd(Metric_3(Symmetric_3{{std::nan(""), 0, 1, 0, 0, 1}}), "x"), ar3::Error);
}

// ---- Log-Euclidean interpolation (eq. 5) ----------------------------------------

TEST(LogEuclideanInterpolation, WeightOneGivesThatMetric) {
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 10; ++trial) {
      const std::vector<Metric_3> metrics = {random_metric(ratio), random_metric(ratio), random_metric(ratio),
                                             random_metric(ratio)};
      for (std::size_t i = 0; i < metrics.size(); ++i) {
        std::vector<double> w(metrics.size(), 0.0);
        w[i] = 1.0;
        const Metric_3 m = ar3::log_euclidean_interpolation(metrics, w);
        EXPECT_LT(relative_difference(m, metrics[i]), 1e-12) << "ratio " << ratio;
      }
      EXPECT_LT(relative_difference(ar3::log_euclidean_interpolation(metrics[0], metrics[1], 0.0), metrics[0]),
                1e-12);
      EXPECT_LT(relative_difference(ar3::log_euclidean_interpolation(metrics[0], metrics[1], 1.0), metrics[1]),
                1e-12);
    }
  }
}

TEST(LogEuclideanInterpolation, OrderIndependent) {
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 10; ++trial) {
      std::vector<Metric_3> metrics = {random_metric(ratio), random_metric(ratio), random_metric(ratio),
                                       random_metric(ratio)};
      std::vector<double> w = {uniform(0, 1), uniform(0, 1), uniform(0, 1), uniform(0, 1)};
      const double total = std::accumulate(w.begin(), w.end(), 0.0);
      for (double& x : w) x /= total;
      const Metric_3 reference = ar3::log_euclidean_interpolation(metrics, w);
      std::vector<int> order = {0, 1, 2, 3};
      while (std::next_permutation(order.begin(), order.end())) {
        std::vector<Metric_3> pm;
        std::vector<double> pw;
        for (int i : order) pm.push_back(metrics[i]), pw.push_back(w[i]);
        EXPECT_LT(relative_difference(ar3::log_euclidean_interpolation(pm, pw), reference), 1e-12)
            << "ratio " << ratio;
      }
    }
  }
}

TEST(LogEuclideanInterpolation, CommutingMetricsGiveGeometricMeanOfEigenvalues) {
  for (int trial = 0; trial < 20; ++trial) {
    const Vector_3 a(std::pow(10.0, uniform(-6, 6)), std::pow(10.0, uniform(-6, 6)), std::pow(10.0, uniform(-6, 6)));
    const Vector_3 b(std::pow(10.0, uniform(-6, 6)), std::pow(10.0, uniform(-6, 6)), std::pow(10.0, uniform(-6, 6)));
    const double t = uniform(0, 1);
    const Metric_3 ma = Metric_3::from_matrix(a.asDiagonal().toDenseMatrix());
    const Metric_3 mb = Metric_3::from_matrix(b.asDiagonal().toDenseMatrix());
    const Matrix_3 m = ar3::log_euclidean_interpolation(ma, mb, t).matrix();
    for (int i = 0; i < 3; ++i) {
      const double expected = std::pow(a[i], 1.0 - t) * std::pow(b[i], t);
      EXPECT_NEAR(m(i, i) / expected, 1.0, 1e-13);
    }
    EXPECT_EQ(m(0, 1), 0.0);
    EXPECT_EQ(m(0, 2), 0.0);
    EXPECT_EQ(m(1, 2), 0.0);

    // The same in a common rotated frame: the eigenvalues are the geometric means.
    const Matrix_3 R = random_rotation();
    const Metric_3 ra = Metric_3::from_matrix(R * a.asDiagonal() * R.transpose());
    const Metric_3 rb = Metric_3::from_matrix(R * b.asDiagonal() * R.transpose());
    const Matrix_3 rm = ar3::log_euclidean_interpolation(ra, rb, t).matrix();
    Vector_3 g;
    for (int i = 0; i < 3; ++i) g[i] = std::pow(a[i], 1.0 - t) * std::pow(b[i], t);
    const Matrix_3 expected = R * g.asDiagonal() * R.transpose();
    // In a rotated frame the logarithm of each input's weak eigenvalue is only
    // known to eps·λmax/λmin (absolute), and the interpolant may turn that
    // direction into its strongest one: the tolerance follows the worse input.
    const double spread = std::max(a.maxCoeff() / a.minCoeff(), b.maxCoeff() / b.minCoeff());
    EXPECT_LT((rm - expected).norm() / expected.norm(), weak_direction_tolerance(std::sqrt(spread), 1e-13));
  }
}

TEST(LogEuclideanInterpolation, DeterminantIsWeightedGeometricMean) {
  // det exp(Σ wᵢ ln Mᵢ) = exp(tr Σ wᵢ ln Mᵢ) = Π det(Mᵢ)^wᵢ.
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Metric_3> metrics = {random_metric(ratio), random_metric(ratio), random_metric(ratio)};
      std::vector<double> w = {uniform(0, 1), uniform(0, 1), uniform(0, 1)};
      const double total = w[0] + w[1] + w[2];
      for (double& x : w) x /= total;
      double expected_log_det = 0.0;
      for (int i = 0; i < 3; ++i) expected_log_det += w[i] * std::log(metrics[i].determinant());
      const Metric_3 m = ar3::log_euclidean_interpolation(metrics, w);
      // The determinant is a weak-direction quantity: error ~eps·ratio² relative.
      EXPECT_NEAR(std::log(m.determinant()), expected_log_det, weak_direction_tolerance(ratio, 1e-12))
          << "ratio " << ratio;
    }
  }
}

TEST(LogEuclideanInterpolation, FromLogsMatches) {
  const std::vector<Metric_3> metrics = {random_metric(100), random_metric(100), random_metric(100)};
  const std::vector<Symmetric_3> logs = {metrics[0].log(), metrics[1].log(), metrics[2].log()};
  const std::vector<double> w = {0.2, 0.3, 0.5};
  EXPECT_LT(relative_difference(ar3::log_euclidean_from_logs(logs, w), ar3::log_euclidean_interpolation(metrics, w)),
            1e-14);
}

TEST(LogEuclideanInterpolation, MismatchedSizesThrow) {
  const std::vector<Metric_3> metrics(3);
  const std::vector<double> w = {0.5, 0.5};
  EXPECT_THROW(ar3::log_euclidean_interpolation(metrics, w), ar3::Error);
}

// ---- Intersection ---------------------------------------------------------------

TEST(Intersection, ContainedInBoth) {
  // M ≥ M1 and M ≥ M2 in the Loewner order: the unit ball of M lies inside both.
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 50; ++trial) {
      const Metric_3 m1 = random_metric(ratio), m2 = random_metric(ratio);
      const Matrix_3 m = ar3::intersection(m1, m2).matrix();
      const double norm = m.norm();
      EXPECT_GE(smallest_eigenvalue(m - m1.matrix()), -1e-10 * norm) << "ratio " << ratio;
      EXPECT_GE(smallest_eigenvalue(m - m2.matrix()), -1e-10 * norm) << "ratio " << ratio;
      EXPECT_TRUE(Metric_3::from_matrix(m).is_spd());
    }
  }
}

TEST(Intersection, IsTheLargestContainedEllipsoid) {
  // In the simultaneous-reduction frame P (Pᵀ M1 P = I, Pᵀ M2 P = diag ν) the
  // intersection is diag(max(1, νᵢ)): along each column of P the squared
  // length is the larger of the two, and M is diagonal in that frame. P comes
  // from an independent long double generalized eigen-solve, so its own
  // error does not enter; the quadratic forms in double cancel to ~eps·r².
  using Matrix_3l = Eigen::Matrix<long double, 3, 3>;
  for (double ratio : anisotropy_ratios) {
    // Two metrics' roundings and the cancellation in eᵀMe: 4× the one-metric bound.
    const double tolerance = 4.0 * weak_direction_tolerance(ratio, 2.5e-12);
    for (int trial = 0; trial < 20; ++trial) {
      const Metric_3 m1 = random_metric(ratio), m2 = random_metric(ratio);
      Eigen::GeneralizedSelfAdjointEigenSolver<Matrix_3l> reduction(m2.matrix().cast<long double>(),
                                                                   m1.matrix().cast<long double>());
      const Matrix_3 P = reduction.eigenvectors().cast<double>();
      const Metric_3 m = ar3::intersection(m1, m2);
      for (int i = 0; i < 3; ++i) {
        const Vector_3 p = P.col(i);
        const double expected = std::max(m1.squared_length(p), m2.squared_length(p));
        EXPECT_NEAR(m.squared_length(p) / expected, 1.0, tolerance) << "ratio " << ratio;
        for (int j = 0; j < i; ++j) {
          const Vector_3 q = P.col(j);
          const double off = p.dot(m.matrix() * q) / std::sqrt(m.squared_length(p) * m.squared_length(q));
          EXPECT_NEAR(off, 0.0, tolerance) << "ratio " << ratio;
        }
      }
    }
  }
}

TEST(Intersection, InnerEllipsoidWins) {
  // M1 ≥ M2 (M1's unit ball inside M2's, e.g. M2 = M1/4): M1 ∩ M2 = M1.
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 20; ++trial) {
      const Metric_3 m1 = random_metric(ratio);
      const Metric_3 m2 = m1.scaled(0.25);
      // Whole tensors: to a few eps when one ellipsoid is strictly inside the
      // other (measured ≤ 4.3e-15 over 3e5 pairs, any ratio). M ∩ M is a tie
      // (all reduced eigenvalues ≈ 1, eigenvectors undetermined): measured
      // ≤ 1e-12 at ratio 1e4 and 2.7e-11 at 1e6, so 1e-15·ratio (≥ 1e-13).
      EXPECT_LT(relative_difference(ar3::intersection(m1, m2), m1), 1e-14) << "ratio " << ratio;
      EXPECT_LT(relative_difference(ar3::intersection(m2, m1), m1), 1e-14) << "ratio " << ratio;
      EXPECT_LT(relative_difference(ar3::intersection(m1, m1), m1), std::max(1e-13, 1e-15 * ratio))
          << "ratio " << ratio;
      // The weak direction too, to the accuracy the input has there.
      const ar3::Symmetric_eigen_3 e = m1.eigen();
      for (const Metric_3& m : {ar3::intersection(m1, m2), ar3::intersection(m2, m1), ar3::intersection(m1, m1)}) {
        for (int i = 0; i < 3; ++i) {
          const Vector_3 v = e.vectors.col(i);
          EXPECT_NEAR(m.squared_length(v) / m1.squared_length(v), 1.0, weak_direction_tolerance(ratio))
              << "ratio " << ratio;
        }
      }
    }
  }
}

TEST(Intersection, Commutes) {
  // M1 ∩ M2 works in M1's frame, M2 ∩ M1 in M2's: the two roundings differ.
  // The eigen-solve in the reduced frame errs by eps·‖N‖, which going back
  // through M1^(1/2) can become eps·r² relative in the worst case; measured
  // over 1e5 random pairs the largest difference was 3e-14 (r = 10), 5e-12
  // (1e3), 2e-10 (1e4), 1.4e-9 (1e5), 4e-8 to 1.1e-7 (1e6, heavy tail).
  // Tolerance: 1e-10 up to r = 1e2, then 1e-12·r (1e-6 at r = 1e6, where
  // the former world-frame reduction differed by up to 7e-5).
  for (double ratio : anisotropy_ratios) {
    const double tolerance = std::max(1e-10, 1e-12 * ratio);
    for (int trial = 0; trial < 50; ++trial) {
      const Metric_3 m1 = random_metric(ratio), m2 = random_metric(ratio);
      EXPECT_LT(relative_difference(ar3::intersection(m1, m2), ar3::intersection(m2, m1)), tolerance)
          << "ratio " << ratio;
    }
  }
}

TEST(Intersection, IsotropicKeepsTheLargestEigenvalue) {
  const Metric_3 m = ar3::intersection(Metric_3::isotropic(0.5), Metric_3::isotropic(0.2));
  EXPECT_LT(relative_difference(m, Metric_3::isotropic(0.2)), 1e-15);
  // An isotropic metric against an anisotropic one: each eigenvalue is max(λᵢ, 1/h²).
  const Matrix_3 R = random_rotation();
  const Metric_3 a = Metric_3::from_sizes(R, Vector_3(1.0, 0.3, 0.01));
  const Metric_3 b = ar3::intersection(a, Metric_3::isotropic(0.1));
  const Metric_3 expected = Metric_3::from_sizes(R, Vector_3(0.1, 0.1, 0.01));
  EXPECT_LT(relative_difference(b, expected), 1e-13);
}

TEST(Intersection, DiagonalMetricsTakeComponentwiseMax) {
  const Metric_3 a = Metric_3::diagonal(1.0, 0.01, 0.5);
  const Metric_3 b = Metric_3::diagonal(0.1, 1.0, 0.6);
  EXPECT_LT(relative_difference(ar3::intersection(a, b), Metric_3::diagonal(0.1, 0.01, 0.5)), 1e-14);
}

// ---- Edge length (eq. 1) --------------------------------------------------------

TEST(EdgeLength, ClosedFormEqualsIntegralOfGeometricSize) {
  const std::pair<double, double> ends[] = {{1.0, 2.0},   {2.0, 1.0},     {0.5, 3.0},     {1.0, 100.0},
                                            {1e-3, 1e3},  {0.7, 0.70001}, {1.0, 1.00001}, {5.0, 4.999}};
  for (auto [la, lb] : ends) {
    const double exact = geometric_length_by_quadrature(la, lb);
    // Tolerance 0: always the closed form (la − lb)/ln(la/lb).
    EXPECT_NEAR(ar3::edge_length_from_ends(la, lb, 0.0) / exact, 1.0, 1e-10) << la << " " << lb;
    // Symmetric in its ends.
    EXPECT_NEAR(ar3::edge_length_from_ends(lb, la, 0.0) / exact, 1.0, 1e-10) << la << " " << lb;
  }
  // Equal ends: the constant size, with any tolerance.
  EXPECT_EQ(ar3::edge_length_from_ends(0.8, 0.8, 0.0), 0.8);
}

TEST(EdgeLength, NearEqualBranchIsTheMean) {
  // |la − lb| ≤ 1e-3·la: the arithmetic mean, whose error is la·δ²/12 for
  // lb = la(1 + δ) (logarithmic vs arithmetic mean): below 1e-7 relative.
  for (double delta : {1e-4, 5e-4, 9.9e-4, -9.9e-4}) {
    const double la = 1.3, lb = la * (1.0 + delta);
    const double l = ar3::edge_length_from_ends(la, lb);
    EXPECT_EQ(l, 0.5 * (la + lb));
    const double exact = geometric_length_by_quadrature(la, lb);
    EXPECT_NEAR(l / exact, 1.0, delta * delta / 12.0 * 1.01 + 1e-15);
  }
  // Independent of the edge's orientation, also right at the switch.
  for (double delta : {0.999e-3, 1e-3, 1.001e-3}) {
    EXPECT_EQ(ar3::edge_length_from_ends(1.0, 1.0 + delta), ar3::edge_length_from_ends(1.0 + delta, 1.0));
    EXPECT_EQ(ar3::edge_length_from_ends(2.0, 2.0 * (1.0 + delta)), ar3::edge_length_from_ends(2.0 * (1.0 + delta), 2.0));
  }
  // Continuous across the branch switch.
  const double below = ar3::edge_length_from_ends(1.0, 1.0 + 0.999e-3);
  const double above = ar3::edge_length_from_ends(1.0, 1.0 + 1.001e-3);
  EXPECT_NEAR(above - below, 0.5 * 0.002e-3, 1e-7);
}

TEST(EdgeLength, OfAnEdgeInTwoMetrics) {
  const Vector_3 a(0, 0, 0), b(0.3, 0, 0);
  const Metric_3 ma = Metric_3::isotropic(0.1), mb = Metric_3::isotropic(0.3);
  // la = 3, lb = 1 → 2/ln 3.
  EXPECT_NEAR(ar3::edge_length(a, b, ma, mb), 2.0 / std::log(3.0), 1e-15);
  EXPECT_NEAR(ar3::edge_length(b, a, mb, ma), 2.0 / std::log(3.0), 1e-15);
  // Constant metric: the length is √(eᵀMe).
  EXPECT_NEAR(ar3::edge_length(a, b, ma, ma), 3.0, 1e-15);
  // Along an eigenvector of diagonal metrics, eq. 1 is the exact integral of
  // √(eᵀ M(t) e) with Log-Euclidean M(t).
  const Metric_3 da = Metric_3::diagonal(0.05, 1.0, 2.0), db = Metric_3::diagonal(0.4, 0.5, 0.1);
  const double integral = integrate(
      [&](double t) { return ar3::log_euclidean_interpolation(da, db, t).length(b - a); }, 50);
  EXPECT_NEAR(ar3::edge_length(a, b, da, db, 0.0), integral, 1e-10 * integral);
}

// ---- Volumes and qualities ------------------------------------------------------

TEST(Volume, MetricVolumeOfIdentityIsEuclidean) {
  const auto p = regular_unit_tet();
  const double v = ar3::tet_volume(p[0], p[1], p[2], p[3]);
  EXPECT_NEAR(v, 1.0 / (6.0 * std::sqrt(2.0)), 1e-16);
  EXPECT_NEAR(ar3::metric_volume(p, same_metric(Metric_3())), v, 1e-16);
  // √det(M) scaling: diag(4, 9, 16) → 24·V.
  const Metric_3 m = Metric_3::from_matrix(Vector_3(4, 9, 16).asDiagonal().toDenseMatrix());
  EXPECT_NEAR(ar3::metric_volume(p, same_metric(m)), 24.0 * v, 1e-15);
  // The corner metrics are averaged before the determinant.
  const std::array<Metric_3, 4> corners = {Metric_3::isotropic(1.0), Metric_3::isotropic(1.0),
                                           Metric_3::isotropic(0.5), Metric_3::isotropic(0.5)};
  EXPECT_NEAR(ar3::metric_volume(p, corners), std::pow(2.5, 1.5) * v, 1e-15);
  // The unit cube corner tet (0, e1, e2, e3) has volume 1/6.
  EXPECT_NEAR(ar3::tet_volume(Vector_3(0, 0, 0), Vector_3(1, 0, 0), Vector_3(0, 1, 0), Vector_3(0, 0, 1)),
              1.0 / 6.0, 1e-16);
}

TEST(Quality, RegularUnitTetIsOneInIdentity) {
  const auto p = regular_unit_tet();
  const auto m = same_metric(Metric_3());
  EXPECT_NEAR(ar3::quality_eq3(p, m), 1.0, 1e-14);
  EXPECT_NEAR(ar3::ugawg_quality(p, m), 1.0, 1e-14);
  EXPECT_NEAR(ar3::mean_ratio_quality(p, Metric_3().tensor(), 1.0), 1.0, 1e-14);
  // Scaling the tet and the metric together changes nothing.
  std::array<Vector_3, 4> q;
  for (int i = 0; i < 4; ++i) q[i] = 0.01 * p[i] + Vector_3(5, -3, 2);
  EXPECT_NEAR(ar3::quality_eq3(q, same_metric(Metric_3::isotropic(0.01))), 1.0, 1e-13);
  EXPECT_NEAR(ar3::ugawg_quality(q, same_metric(Metric_3::isotropic(0.01))), 1.0, 1e-13);
}

TEST(Quality, RegularTetMappedByInverseSquareRootIsOne) {
  // p ↦ M^(-1/2) p maps the unit regular tet onto a tet that is regular and
  // unit in M; every quality is then 1 (up to eps·ratio², see the file head:
  // its edges are long in the weak directions and eᵀMe cancels).
  const auto p = regular_unit_tet();
  for (double ratio : anisotropy_ratios) {
    for (int trial = 0; trial < 10; ++trial) {
      const Metric_3 m = random_metric(ratio);
      const Matrix_3 map = inverse_square_root(m);
      std::array<Vector_3, 4> q;
      const Vector_3 offset(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      for (int i = 0; i < 4; ++i) q[i] = map * p[i] + offset;
      // Floor 1e-12: the offset puts coordinates of size 1 on tets as small as
      // 1e-3, so positions carry eps/1e-3 relative rounding.
      const double tolerance = weak_direction_tolerance(ratio, 1e-12);
      EXPECT_NEAR(ar3::quality_eq3(q, same_metric(m)), 1.0, tolerance) << "ratio " << ratio;
      EXPECT_NEAR(ar3::ugawg_quality(q, same_metric(m)), 1.0, tolerance) << "ratio " << ratio;
      EXPECT_NEAR(ar3::mean_ratio_quality(q, m.tensor(), std::sqrt(m.determinant())), 1.0, tolerance)
          << "ratio " << ratio;
      for (const auto& ev : ar3::tet_edge_vertices)
        EXPECT_NEAR(ar3::edge_length(q[ev[0]], q[ev[1]], m, m), 1.0, tolerance);
    }
  }
}

TEST(Quality, FlatIsZeroInvertedIsNegative) {
  const auto p = regular_unit_tet();
  const auto id = same_metric(Metric_3());
  // Flat: the fourth point in the plane of the first three.
  const std::array<Vector_3, 4> flat = {p[0], p[1], p[2], Vector_3(0.3, 0.2, 0.0)};
  EXPECT_EQ(ar3::quality_eq3(flat, id), 0.0);
  EXPECT_EQ(ar3::ugawg_quality(flat, id), 0.0);
  // Inverted (two vertices swapped): the same magnitude, negative.
  const std::array<Vector_3, 4> inverted = {p[1], p[0], p[2], p[3]};
  EXPECT_NEAR(ar3::quality_eq3(inverted, id), -1.0, 1e-14);
  EXPECT_NEAR(ar3::ugawg_quality(inverted, id), -1.0, 1e-14);
  const Metric_3 m = random_metric(100.0);
  const std::array<Vector_3, 4> skew = {Vector_3(0, 0, 0), Vector_3(0.01, 0, 0), Vector_3(0, 0.2, 0),
                                        Vector_3(0.3, 0.1, 0.05)};
  const std::array<Vector_3, 4> skew_inverted = {skew[0], skew[2], skew[1], skew[3]};
  EXPECT_GT(ar3::quality_eq3(skew, same_metric(m)), 0.0);
  EXPECT_NEAR(ar3::quality_eq3(skew_inverted, same_metric(m)), -ar3::quality_eq3(skew, same_metric(m)), 1e-14);
  EXPECT_NEAR(ar3::ugawg_quality(skew_inverted, same_metric(m)), -ar3::ugawg_quality(skew, same_metric(m)), 1e-14);
}

TEST(Quality, BoundedByOneAndInvariantUnderVertexOrder) {
  // Random positive tets: 0 < Q ≤ 1, and even permutations do not change Q.
  for (int trial = 0; trial < 200; ++trial) {
    std::array<Vector_3, 4> p;
    for (auto& x : p) x = Vector_3(uniform(0, 1), uniform(0, 1), uniform(0, 1));
    if (ar3::tet_volume(p[0], p[1], p[2], p[3]) < 0) std::swap(p[0], p[1]);
    const std::array<Metric_3, 4> m = {random_metric(5), random_metric(5), random_metric(5), random_metric(5)};
    const double q3 = ar3::quality_eq3(p, m), qu = ar3::ugawg_quality(p, m);
    // Eq. 3 with varying metrics is not bounded by 1 in general (its volume uses
    // the averaged metric, the lengths eq. 1), so only the UGAWG one, which uses a
    // single metric, is checked against 1.
    EXPECT_GT(q3, 0.0);
    EXPECT_GT(qu, 0.0);
    EXPECT_LE(qu, 1.0 + 1e-14);
    const std::array<Vector_3, 4> rotated = {p[1], p[2], p[0], p[3]};
    const std::array<Metric_3, 4> rotated_m = {m[1], m[2], m[0], m[3]};
    // Summation order and the reference vertex of the volume change: rounding
    // only (measured ≤ 1.4e-13 on these random, sometimes very flat, tets).
    EXPECT_NEAR(ar3::quality_eq3(rotated, rotated_m), q3, 1e-12);
    EXPECT_NEAR(ar3::ugawg_quality(rotated, rotated_m), qu, 1e-12);
  }
}

TEST(Quality, UgawgUsesTheCornerMetricOfLargestDeterminant) {
  const auto p = regular_unit_tet();
  // A fine isotropic metric at one corner: the tet is measured in that metric
  // only, where it is regular: quality 1 whatever the other corners say.
  const std::array<Metric_3, 4> m = {Metric_3::isotropic(1.0), Metric_3::isotropic(2.0), Metric_3::isotropic(1.0),
                                     Metric_3::diagonal(3.0, 1.5, 1.2)};
  EXPECT_NEAR(ar3::ugawg_quality(p, m), 1.0, 1e-14);
}

// ---- UGAWG analytic metrics -----------------------------------------------------

TEST(UgawgMetrics, Linear) {
  namespace ug = ar3::ugawg;
  auto sizes_along_axes = [](const Metric_3& m) {
    return Vector_3(1.0 / m.length(Vector_3(1, 0, 0)), 1.0 / m.length(Vector_3(0, 1, 0)),
                    1.0 / m.length(Vector_3(0, 0, 1)));
  };
  Vector_3 h = sizes_along_axes(ug::linear(Vector_3(0.3, 0.7, 0.5)));
  EXPECT_NEAR(h[0], 0.1, 1e-15);
  EXPECT_NEAR(h[1], 0.1, 1e-15);
  EXPECT_NEAR(h[2], ug::h0, 1e-15);
  h = sizes_along_axes(ug::linear(Vector_3(0.3, 0.7, 0.0)));
  EXPECT_NEAR(h[2], 0.1, 1e-15);
  h = sizes_along_axes(ug::linear(Vector_3(0.0, 0.0, 1.0)));
  EXPECT_NEAR(h[2], 0.1, 1e-15);
  h = sizes_along_axes(ug::linear(Vector_3(0.0, 0.0, 0.25)));
  EXPECT_NEAR(h[2], ug::h0 + 0.5 * (0.1 - ug::h0), 1e-15);
  const Matrix_3 m = ug::linear(Vector_3(0.5, 0.5, 0.75)).matrix();
  EXPECT_EQ(m(0, 1), 0.0);
  EXPECT_EQ(m(0, 2), 0.0);
  EXPECT_EQ(m(1, 2), 0.0);
}

TEST(UgawgMetrics, Polar) {
  namespace ug = ar3::ugawg;
  // On the cylinder r = 0.5 the radial size is h0; at θ = 0 radial is x.
  const Metric_3 m = ug::polar_1(Vector_3(0.5, 0.0, 0.3));
  EXPECT_NEAR(m.length(Vector_3(ug::h0, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(m.length(Vector_3(0, 0.1, 0)), 1.0, 1e-12);
  EXPECT_NEAR(m.length(Vector_3(0, 0, 0.1)), 1.0, 1e-12);
  // At θ = 90° the radial direction is y.
  const Metric_3 n = ug::polar_1(Vector_3(0.0, 0.5, 0.3));
  EXPECT_NEAR(n.length(Vector_3(0, ug::h0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(n.length(Vector_3(0.1, 0, 0)), 1.0, 1e-12);
  // At r = 1, θ = 45°: hr = 0.1 along (1,1)/√2.
  const Metric_3 far = ug::polar_1(Vector_3(std::sqrt(0.5), std::sqrt(0.5), 0.0));
  EXPECT_NEAR(far.length(0.1 * Vector_3(1, 1, 0).normalized()), 1.0, 1e-12);
  // polar-2 on the cylinder: ht = 0.025 (d0 = 0); at |r − 0.5| ≥ 0.1, ht = 0.1.
  EXPECT_NEAR(ug::polar_2(Vector_3(0.5, 0.0, 0.0)).length(Vector_3(0, 0.025, 0)), 1.0, 1e-12);
  EXPECT_NEAR(ug::polar_2(Vector_3(0.5, 0.0, 0.0)).length(Vector_3(ug::h0, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(ug::polar_2(Vector_3(0.8, 0.0, 0.0)).length(Vector_3(0, 0.1, 0)), 1.0, 1e-12);
  // Halfway: d0 = 0.5 → ht = 0.0625.
  EXPECT_NEAR(ug::polar_2(Vector_3(0.55, 0.0, 0.0)).length(Vector_3(0, 0.0625, 0)), 1.0, 1e-12);
}

TEST(UgawgMetrics, ByName) {
  namespace ug = ar3::ugawg;
  EXPECT_EQ(ug::by_name("linear"), &ug::linear);
  EXPECT_EQ(ug::by_name("polar-1"), &ug::polar_1);
  EXPECT_EQ(ug::by_name("polar-2"), &ug::polar_2);
  EXPECT_THROW(ug::by_name("polar-3"), ar3::Error);
}
