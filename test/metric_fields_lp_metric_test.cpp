// Tests of metric_fields/lp_metric.h: eq. 6 by hand, normalization to a
// complexity or an error, isotropy, p = ∞, bounds, several fields, bad input.
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>

#include "jittered_cube_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace {

using ar3_test::cube_mesh;


Vector_3 lp_point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

template <class F>
std::vector<double> sample(const Mesh_data& m, F f) {
  std::vector<double> u;
  for (Index v = 0; v < m.points.size(); ++v) u.push_back(f(lp_point(m, v)));
  return u;
}

double lp_smooth_field(const Vector_3& x) { return std::sin(2 * x[0]) * std::cos(3 * x[1]) * std::exp(x[2]); }

Lp_parameters by_complexity(double n, double p = 2) {
  Lp_parameters q;
  q.p = p;
  q.complexity = n;
  return q;
}

// Smallest eigenvalue of a − b relative to the size of a (≥ 0: b's unit ball contains a's).
double min_relative_eigenvalue(const Metric_3& a, const Metric_3& b) {
  const Eigen::SelfAdjointEigenSolver<Matrix_3> s(a.matrix() - b.matrix());
  return s.eigenvalues()[0] / a.matrix().norm();
}

constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace

TEST(LpMetric, Equation6ByHand) {
  // Same Hessian everywhere, eigenvalues 1, 3, −3: |H| = [[2,1,0],[1,2,0],[0,0,3]],
  // det|H| = 9. p = 2: I = 9^(2/7) (unit volume), D = N^(2/3) 9^(−4/21),
  // M = D 9^(−1/7) |H| = N^(2/3) 9^(−1/3) |H|.
  const Mesh_data m = cube_mesh(2, 0.2);
  Matrix_3 h;
  h << 2, 1, 0, 1, 2, 0, 0, 0, -3;
  const std::vector<Symmetric_3> hs(m.points.size(), Symmetric_3::from_matrix(h));
  const std::vector<double> u(m.points.size(), 1.0);
  const double n = 1000;
  const std::vector<Metric_3> metric = normalized_lp_metric(m, u, hs, by_complexity(n));
  Matrix_3 abs_h;
  abs_h << 2, 1, 0, 1, 2, 0, 0, 0, 3;
  const Matrix_3 expected = std::pow(n, 2.0 / 3.0) * std::pow(9.0, -1.0 / 3.0) * abs_h;
  EXPECT_LT((metric[5].matrix() - expected).norm(), 1e-10 * expected.norm());
  EXPECT_NEAR(std::sqrt(metric[5].determinant()), n, 1e-9 * n);
}

TEST(LpMetric, ComplexityEqualsTheTargetBeforeBounds) {
  const Mesh_data m = cube_mesh(8, 0.2);
  const std::vector<double> u = sample(m, lp_smooth_field);
  for (Hessian_method method : {Hessian_method::least_squares, Hessian_method::double_l2_projection})
    for (double p : {1.0, 2.0, 4.0, infinity}) {
      const std::vector<Symmetric_3> h = recover_hessian(m, u, method);
      const std::vector<Metric_3> metric = normalized_lp_metric(m, u, h, by_complexity(5000, p));
      EXPECT_NEAR(metric_complexity(m, metric), 5000, 5000 * 1e-6) << "p = " << p;
      for (const Metric_3& mv : metric) EXPECT_TRUE(mv.is_spd());
    }
}

TEST(LpMetric, IsotropicQuadraticGivesIsotropicMetric) {
  const Mesh_data m = cube_mesh(5, 0.2);
  const std::vector<double> u = sample(m, [](const Vector_3& x) { return x.squaredNorm(); });
  const std::vector<Metric_3> metric = lp_metric(m, u, by_complexity(2000));
  // H = 2 I, det = 8, complexity N on the unit cube: M = N^(2/3) I.
  for (const Metric_3& mv : metric) {
    const Vector_3 l = mv.eigen().values;
    EXPECT_NEAR(l[0] / l[2], 1.0, 1e-7);
    EXPECT_NEAR(l[1], std::pow(2000.0, 2.0 / 3.0), 1e-6 * l[1]);
  }
}

TEST(LpMetric, InfinityNormIsTheScaledAbsoluteHessian) {
  const Mesh_data m = cube_mesh(4, 0.2);
  // H = diag(2, −8, 18): |H| = diag(2, 8, 18), det = 288; p = ∞: M = D |H|,
  // D = N^(2/3) (∫ √288)^(−2/3).
  const std::vector<double> u =
      sample(m, [](const Vector_3& x) { return x[0] * x[0] - 4 * x[1] * x[1] + 9 * x[2] * x[2]; });
  const double n = 3000;
  const std::vector<Metric_3> metric = lp_metric(m, u, by_complexity(n, infinity));
  const double d = std::pow(n / std::sqrt(288.0), 2.0 / 3.0);
  const Matrix_3 expected = d * Vector_3(2, 8, 18).asDiagonal().toDenseMatrix();
  for (const Metric_3& mv : metric) EXPECT_LT((mv.matrix() - expected).norm(), 1e-7 * expected.norm());
}

TEST(LpMetric, TargetErrorScalesInverselyAndMatchesEquation7) {
  const Mesh_data m = cube_mesh(4, 0.2);
  // Constant non-degenerate Hessian [[2,1,0],[1,4,0],[0,0,-6]] on the unit cube: I = det|H|^(p/(2p+3)).
  const std::vector<double> u =
      sample(m, [](const Vector_3& x) { return x[0] * x[0] + x[0] * x[1] + 2 * x[1] * x[1] - 3 * x[2] * x[2]; });
  const double det_abs_h = (2 * 4 - 1) * 6.0;
  for (double p : {1.0, 2.0, infinity}) {
    Lp_parameters q;
    q.p = p;
    q.error = 1e-3;
    const std::vector<Metric_3> m1 = lp_metric(m, u, q);
    q.error = 0.5e-3;
    const std::vector<Metric_3> m2 = lp_metric(m, u, q);
    for (std::size_t v = 0; v < m1.size(); ++v)
      EXPECT_LT((m2[v].matrix() - 2 * m1[v].matrix()).norm(), 1e-7 * m2[v].matrix().norm());
    // The complexity reached for ε is the N of ε(N) = (3/20) N^(−2/3) I^((2p+3)/(3p)).
    const double integral = std::pow(det_abs_h, std::isinf(p) ? 0.5 : p / (2 * p + 3));
    const double n = metric_complexity(m, m1);
    EXPECT_NEAR(lp_error_for_complexity(integral, n, p), 1e-3, 1e-9) << "p = " << p;
  }
}

TEST(LpMetric, BoundsAreRespected) {
  const Mesh_data m = cube_mesh(6, 0.2);
  const std::vector<double> u = sample(m, [](const Vector_3& x) {
    return std::tanh(20 * (x[0] + x[1] + x[2] - 1.5)) + 0.01 * x.squaredNorm();
  });
  Lp_parameters q = by_complexity(20000);
  q.hmin = 0.02, q.hmax = 0.3, q.max_anisotropy = 10;
  const std::vector<Metric_3> metric = lp_metric(m, u, q);
  for (const Metric_3& mv : metric) {
    const Vector_3 h = mv.sizes();
    EXPECT_GE(h.minCoeff(), 0.02 * (1 - 1e-9));
    EXPECT_LE(h.maxCoeff(), 0.3 * (1 + 1e-9));
    EXPECT_LE(h.maxCoeff() / h.minCoeff(), 10 * (1 + 1e-9));
  }
}

TEST(LpMetric, BoundsKeepTheTargetComplexity) {
  // hmax raises the metric of the flat regions: without compensation the
  // complexity would exceed N; lp_metric rescales before bounding.
  const Mesh_data m = cube_mesh(6, 0.2);
  const std::vector<double> u = sample(m, [](const Vector_3& x) {
    return std::tanh(20 * (x[0] + x[1] + x[2] - 1.5)) + 0.01 * x.squaredNorm();
  });
  Lp_parameters q = by_complexity(3000);
  q.hmax = 0.1;
  const std::vector<Metric_3> metric = lp_metric(m, u, q);
  EXPECT_NEAR(metric_complexity(m, metric) / 3000.0, 1.0, 1e-3);
  for (const Metric_3& mv : metric) EXPECT_LE(mv.sizes().maxCoeff(), 0.1 * (1 + 1e-9));
  // The same bounds without the compensation: visibly above N.
  std::vector<Metric_3> plain = normalized_lp_metric(m, u, recover_hessian(m, u), q);
  bound_and_grade(m, plain, q, /*keep_complexity=*/false);
  EXPECT_GT(metric_complexity(m, plain), 1.05 * 3000.0);
  // A target the bounds make unreachable (hmin = hmax): the bounds win.
  q.hmin = q.hmax = 0.2;
  for (const Metric_3& mv : lp_metric(m, u, q)) {
    EXPECT_NEAR(mv.sizes().maxCoeff(), 0.2, 1e-9);
    EXPECT_NEAR(mv.sizes().minCoeff(), 0.2, 1e-9);
  }
}

TEST(LpMetric, LogEuclideanQuadratureNormalizesTheInterpolatedField) {
  // With the Log-Euclidean quadrature the target is the complexity of the
  // field the engine adapts to; for a sharp field it is below the lumped
  // figure of the same metric (the geometric mean is below the arithmetic one).
  const Mesh_data m = cube_mesh(6, 0.2);
  const std::vector<double> u = sample(m, [](const Vector_3& x) {
    return std::tanh(20 * (x[0] + x[1] + x[2] - 1.5)) + 0.01 * x.squaredNorm();
  });
  Lp_parameters q = by_complexity(3000);
  q.quadrature = Complexity_quadrature::log_euclidean;
  const std::vector<Metric_3> metric = lp_metric(m, u, q);
  EXPECT_NEAR(metric_complexity(m, metric, Complexity_quadrature::log_euclidean) / 3000.0, 1.0, 1e-3);
  EXPECT_GT(metric_complexity(m, metric), 1.01 * 3000.0);
  // A constant metric: both quadratures give |Ω| √det M.
  const std::vector<Metric_3> constant(m.points.size(), Metric_3::isotropic(0.1));
  EXPECT_NEAR(metric_complexity(m, constant, Complexity_quadrature::log_euclidean), 1000.0, 1e-9);
  EXPECT_NEAR(metric_complexity(m, constant), 1000.0, 1e-9);
}

TEST(LpMetric, GradationOnlyRefines) {
  const Mesh_data m = cube_mesh(6, 0.2);
  const std::vector<double> u =
      sample(m, [](const Vector_3& x) { return std::tanh(30 * (x[0] - 0.5)) + 0.01 * x.squaredNorm(); });
  Lp_parameters q = by_complexity(5000);
  const std::vector<Metric_3> plain = lp_metric(m, u, q);
  q.hgrad = 1.3;
  const std::vector<Metric_3> graded = lp_metric(m, u, q);
  int refined = 0;
  for (std::size_t v = 0; v < plain.size(); ++v) {
    EXPECT_GE(graded[v].determinant(), plain[v].determinant() * (1 - 1e-9));
    refined += graded[v].determinant() > 1.01 * plain[v].determinant();
  }
  EXPECT_GT(refined, 0);
}

TEST(LpMetric, IntersectionOfTwoFieldsContainsEach) {
  const Mesh_data m = cube_mesh(5, 0.2);
  const std::vector<double> a = sample(m, lp_smooth_field);
  const std::vector<double> b = sample(m, [](const Vector_3& x) { return std::exp(2 * x[0] - x[2]) + x[1] * x[1]; });
  Lp_parameters q;
  q.error = 1e-3;  // no rescaling of the intersection in error mode
  q.hmax = 1e6;     // bounds inactive: bounding does not commute with intersecting
  const std::vector<Metric_3> ma = lp_metric(m, a, q), mb = lp_metric(m, b, q);
  const std::span<const double> fields[2] = {a, b};
  const std::vector<Metric_3> both = lp_metric(m, std::span<const std::span<const double>>(fields), q);
  for (std::size_t v = 0; v < both.size(); ++v) {
    EXPECT_GT(min_relative_eigenvalue(both[v], ma[v]), -1e-9) << v;
    EXPECT_GT(min_relative_eigenvalue(both[v], mb[v]), -1e-9) << v;
  }
  // With a target complexity the intersection is rescaled to it.
  q.error = 0;
  q.complexity = 4000;
  const std::vector<Metric_3> scaled = lp_metric(m, std::span<const std::span<const double>>(fields), q);
  EXPECT_NEAR(metric_complexity(m, scaled), 4000, 4000 * 1e-6);
}

TEST(LpMetric, ConstantFieldGivesHmax) {
  const Mesh_data m = cube_mesh(3, 0.2);
  const std::vector<double> u(m.points.size(), 7.0);
  Lp_parameters q = by_complexity(1000);
  q.hmax = 0.25;
  for (const Metric_3& mv : lp_metric(m, u, q)) {
    const Vector_3 h = mv.sizes();
    EXPECT_NEAR(h.minCoeff(), 0.25, 1e-12);
    EXPECT_NEAR(h.maxCoeff(), 0.25, 1e-12);
  }
}

TEST(LpMetric, BadInputIsAnError) {
  const Mesh_data m = cube_mesh(2, 0.0);
  std::vector<double> u = sample(m, lp_smooth_field);
  auto message = [&](const Lp_parameters& q, std::span<const double> f) -> std::string {
    try {
      lp_metric(m, f, q);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(by_complexity(100, 0.5), u).find("p must be >= 1"), std::string::npos);
  EXPECT_NE(message(Lp_parameters{}, u).find("exactly one"), std::string::npos);
  Lp_parameters both = by_complexity(100);
  both.error = 1e-3;
  EXPECT_NE(message(both, u).find("exactly one"), std::string::npos);
  EXPECT_NE(message(by_complexity(-5), u).find("positive"), std::string::npos);
  std::vector<double> short_u(u.begin(), u.end() - 2);
  EXPECT_NE(message(by_complexity(100), short_u).find("vertices"), std::string::npos);
  u[4] = std::numeric_limits<double>::infinity();
  const std::string nonfinite = message(by_complexity(100), u);
  EXPECT_NE(nonfinite.find("vertex 5"), std::string::npos) << nonfinite;
}
