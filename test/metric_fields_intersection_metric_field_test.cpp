// Tests of metric_fields/intersection_metric_field.h.
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/bounded_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/intersection_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;

namespace {

/// Bounded ∩ of a background field and an analytic one, each a temporary
/// made here: returned, it holds them (it referred to them before).
auto returned_composition() {
  ar3::Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tetrahedra = {{0, 1, 2, 3}};
  return ar3::Bounded_metric_field(
      ar3::Intersection_metric_field(
          ar3::Background_metric_field(m, std::vector<ar3::Metric_3>(4, ar3::Metric_3::isotropic(0.2))),
          ar3::Analytic_metric_field([](const ar3::Vector_3& p) { return ar3::Metric_3::isotropic(0.1 + p[0]); })),
      0.15, 1.0, 0.0);
}

// Smallest eigenvalue of a − b: ≥ 0 when a's ellipsoid is inside b's.
double loewner_margin(const ar3::Metric_3& a, const ar3::Metric_3& b) {
  Eigen::SelfAdjointEigenSolver<ar3::Matrix_3> s(a.matrix() - b.matrix());
  return s.eigenvalues()[0];
}

}  // namespace

TEST(Intersection_metric_field, IsInsideBothFields) {
  auto f1 = ar3::Analytic_metric_field(ar3::ugawg::linear);
  auto f2 = ar3::Analytic_metric_field(ar3::ugawg::polar_1);
  ar3::Intersection_metric_field both(f1, f2);
  static_assert(ar3::Metric_field_3<decltype(both)>);
  for (double z : {0.0, 0.3, 0.5, 0.9}) {
    const ar3::Vector_3 p(0.4, 0.3, z);
    const ar3::Metric_3 m = ar3::metric_at(both, p);
    const double scale = m.matrix().norm();
    EXPECT_GE(loewner_margin(m, f1(p)), -1e-10 * scale);
    EXPECT_GE(loewner_margin(m, f2(p)), -1e-10 * scale);
    // At new points too (analytic fields evaluate there).
    const ar3::Metric_3 n = both.interpolate(p, {}, {});
    EXPECT_NEAR((n.matrix() - m.matrix()).norm(), 0.0, 1e-12 * scale);
  }
}

TEST(Intersection_metric_field, DiagonalFieldsGiveTheLargestEigenvalues) {
  ar3::Vertex_metric_field a({ar3::Metric_3::diagonal(1.0, 0.1, 0.5)});
  ar3::Vertex_metric_field b({ar3::Metric_3::diagonal(0.2, 1.0, 0.5)});
  ar3::Intersection_metric_field both(a, b);
  const ar3::Metric_3 m = ar3::metric_at_vertex(both, 0, ar3::Vector_3::Zero());
  const ar3::Vector_3 expected(1.0 / (0.2 * 0.2), 1.0 / (0.1 * 0.1), 1.0 / (0.5 * 0.5));
  EXPECT_NEAR(m.tensor().xx(), expected[0], 1e-10 * expected[0]);
  EXPECT_NEAR(m.tensor().yy(), expected[1], 1e-10 * expected[1]);
  EXPECT_NEAR(m.tensor().zz(), expected[2], 1e-10 * expected[2]);
  EXPECT_NEAR(m.tensor().xy(), 0.0, 1e-9);
}

TEST(Intersection_metric_field, WithItselfIsItself) {
  const ar3::Metric_3 m = ar3::Metric_3::from_sizes(
      Eigen::AngleAxisd(0.7, ar3::Vector_3(1, 2, 3).normalized()).toRotationMatrix(), ar3::Vector_3(1.0, 0.01, 0.1));
  ar3::Vertex_metric_field a({m});
  ar3::Intersection_metric_field both(a, a);
  const ar3::Metric_3 r = ar3::metric_at_vertex(both, 0, ar3::Vector_3::Zero());
  EXPECT_NEAR((r.matrix() - m.matrix()).norm(), 0.0, 1e-9 * m.matrix().norm());
}

TEST(Intersection_metric_field, AReturnedCompositionOfTemporariesHoldsThem) {
  // size(p) = max(hmin, min(0.2, 0.1 + x)), hmin = 0.15: by hand 0.15 at
  // x = 0.02, 0.18 at x = 0.08, 0.2 at x = 0.5 (inside the background tet).
  const auto field = returned_composition();
  for (const auto& [x, size] : {std::pair{0.02, 0.15}, std::pair{0.08, 0.18}, std::pair{0.5, 0.2}}) {
    const ar3::Vector_3 p(x, 0.1, 0.1);
    const ar3::Matrix_3 expected = ar3::Metric_3::isotropic(size).matrix();
    EXPECT_NEAR((ar3::metric_at(field, p).matrix() - expected).norm(), 0.0, 1e-9 * expected.norm()) << x;
    EXPECT_NEAR((field.interpolate(p, {}, {}).matrix() - expected).norm(), 0.0, 1e-9 * expected.norm()) << x;
  }
}
