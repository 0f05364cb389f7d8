// Tests of metric_fields/background_metric_field.h: the metric of the
// background mesh at its vertices, Log-Euclidean with the barycentric
// weights inside, the closest boundary value outside, in use by adapt()
// (every vertex of the result carries the field's value at its point), and
// bad input.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace Anisotropic_remeshing_3;
using namespace ar3_test;

namespace {

Metric_3 sample_metric(const Vector_3& p) {
  // Anisotropic, varying by a factor 100 across the cube.
  const double hx = 0.02 + 0.2 * p[0], hy = 0.1, hz = 0.05 + 0.1 * p[2] * p[1];
  return Metric_3::from_matrix(Vector_3(1 / (hx * hx), 1 / (hy * hy), 1 / (hz * hz)).asDiagonal().toDenseMatrix());
}

std::vector<Metric_3> metrics_at(const Mesh_data& m, Metric_3 (*f)(const Vector_3&)) {
  std::vector<Metric_3> out;
  for (const auto& p : m.points) out.push_back(f(vec(p)));
  return out;
}

}  // namespace

TEST(BackgroundMetricField, VerticesInsideAndOutside) {
  const Mesh_data m = make_grid({.n = 3, .jitter = 0.3});
  const std::vector<Metric_3> metrics = metrics_at(m, sample_metric);
  const Background_metric_field field(m, metrics);
  const Metric_3 unused[1] = {Metric_3()};
  const double w[1] = {1.0};
  for (Index v = 0; v < m.points.size(); ++v) {
    EXPECT_LT((metric_at_vertex(field, v, vec(m.points[v])).matrix() - metrics[v].matrix()).norm(), 1e-12);
    const Metric_3 at_vertex = field.interpolate(vec(m.points[v]), unused, w);
    EXPECT_LT((at_vertex.matrix() - metrics[v].matrix()).norm(), 1e-9 * metrics[v].matrix().norm()) << v;
  }
  // Inside tet 7: the Log-Euclidean interpolation with the barycentric weights.
  const auto& t = m.tetrahedra[7];
  const double lambda[4] = {0.1, 0.2, 0.3, 0.4};
  Vector_3 p = Vector_3::Zero();
  for (int c = 0; c < 4; ++c) p += lambda[c] * vec(m.points[t[c]]);
  const Metric_3 corners[4] = {metrics[t[0]], metrics[t[1]], metrics[t[2]], metrics[t[3]]};
  const Metric_3 expected = log_euclidean_interpolation(corners, lambda);
  EXPECT_LT((field.interpolate(p, unused, w).matrix() - expected.matrix()).norm(), 1e-9 * expected.matrix().norm());
  // Outside (beyond the face x = 1): the value at the closest boundary point.
  const Vector_3 outside(1.5, 0.5, 0.5), closest(1.0, 0.5, 0.5);
  const Background_metric_field fresh(m, metrics);
  EXPECT_LT((fresh.interpolate(outside, unused, w).matrix() - fresh.interpolate(closest, unused, w).matrix()).norm(),
            1e-9 * fresh.interpolate(closest, unused, w).matrix().norm());
  Interpolation_stats stats;
  Location_hint hint;
  EXPECT_FALSE(fresh.locate(outside, hint, stats).inside);
  EXPECT_GE(stats.outside, 1u);
}

TEST(BackgroundMetricField, AGoodAWrongAndNoCellHintGiveTheSameMetric) {
  // p inside tet 7 with barycentric coordinates (0.1, 0.2, 0.3, 0.4): by hand,
  // M(p) = exp(sum_c lambda_c log M_c) over the tet's corners, whatever the
  // hint's cell; the hint then names tet 7, and a walk from it is one step.
  const Mesh_data m = make_grid({.n = 3, .jitter = 0.3});
  const std::vector<Metric_3> metrics = metrics_at(m, sample_metric);
  const Background_metric_field field(m, metrics);
  const auto& t = m.tetrahedra[7];
  const double lambda[4] = {0.1, 0.2, 0.3, 0.4};
  Vector_3 p = Vector_3::Zero();
  Symmetric_3 log_sum;
  for (int c = 0; c < 4; ++c) p += lambda[c] * vec(m.points[t[c]]), log_sum += lambda[c] * metrics[t[c]].log();
  const Matrix_3 expected = Metric_3::exp(log_sum).matrix();
  const double tolerance = 1e-9 * expected.norm();
  const Index far_tet = Index(m.tetrahedra.size() - 1);
  ASSERT_NE(far_tet, 7u);

  Location_hint empty;  // no cell, no vertex
  EXPECT_LT((field.metric(p, empty).matrix() - expected).norm(), tolerance);
  EXPECT_EQ(empty.cell, 7u);  // updated: where p was found
  EXPECT_NE(empty.cell_owner, nullptr);

  Location_hint good = empty;
  EXPECT_LT((field.metric(p, good).matrix() - expected).norm(), tolerance);
  EXPECT_EQ(good.cell, 7u);
  Interpolation_stats stats;
  field.locate(p, good, stats);
  EXPECT_EQ(stats.walk_steps, 1u);  // the good cell is used: found at once

  Location_hint wrong = empty;
  wrong.cell = far_tet;  // this field's numbering, the wrong tet
  EXPECT_LT((field.metric(p, wrong).matrix() - expected).norm(), tolerance);
  EXPECT_EQ(wrong.cell, 7u);

  Location_hint foreign;  // a cell another field set: ignored
  foreign.cell = 7, foreign.cell_owner = &foreign;
  EXPECT_LT((field.metric(p, foreign).matrix() - expected).norm(), tolerance);
  EXPECT_NE(foreign.cell_owner, static_cast<const void*>(&foreign));
  Location_hint past_the_end = empty;
  past_the_end.cell = Index(m.tetrahedra.size() + 100);
  EXPECT_LT((field.metric(p, past_the_end).matrix() - expected).norm(), tolerance);
  EXPECT_EQ(past_the_end.cell, 7u);

  // A vertex hint is used where p is that vertex's point (the exact metric),
  // not elsewhere (p is then located).
  Location_hint at_vertex = Location_hint::at_vertex(t[0]);
  EXPECT_EQ(field.metric(vec(m.points[t[0]]), at_vertex).matrix(), metrics[t[0]].matrix());
  EXPECT_LT((field.metric(p, at_vertex).matrix() - expected).norm(), tolerance);
  // interpolate() (no hint) answers the same.
  EXPECT_LT((field.interpolate(p, {}, {}).matrix() - expected).norm(), tolerance);
}

TEST(BackgroundMetricField, AdaptSeesOneUnchangingField) {
  // A metric with a thin refined layer at x = 0.5 (sizes 0.01 across, 0.2
  // along) at the vertices of a 6³ grid. After adapt(), the metric at every
  // vertex of the result is the background field at its point (new and moved
  // vertices included: the field does not drift with the mesh), and the
  // adapted mesh has the field's complexity to 10 %.
  const Mesh_data m = make_grid({.n = 6});
  std::vector<Metric_3> metrics;
  for (const auto& x : m.points) {
    const double d = std::abs(x[0] - 0.5);
    const double h = std::min(0.2, 0.01 + 2.0 * d);
    metrics.push_back(Metric_3::from_matrix(Vector_3(1 / (h * h), 25.0, 25.0).asDiagonal().toDenseMatrix()));
  }
  const double complexity = metric_complexity(m, metrics, Complexity_quadrature::log_euclidean);
  const Background_metric_field field(m, metrics);
  Tet_mesh_3 mesh(m);
  Adapt_parameters p;
  p.max_passes = 8;
  p.keep_metrics = true;
  const std::vector<Metric_3> final_metrics = adapt(mesh, field, p).metrics;
  std::vector<Index> old_to_new;
  const Mesh_data d = mesh.to_mesh_data(&old_to_new);
  EXPECT_TRUE(valid_by_oracle(d));
  std::vector<Metric_3> at(d.points.size());
  for (std::size_t v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] != invalid_index) at[old_to_new[v]] = final_metrics[v];
  const Background_metric_field probe(m, metrics);
  const Metric_3 unused[1] = {Metric_3()};
  const double w[1] = {1.0};
  for (Index v = 0; v < d.points.size(); ++v) {
    const Metric_3 expected = probe.interpolate(vec(d.points[v]), unused, w);
    ASSERT_LT((at[v].matrix() - expected.matrix()).norm(), 1e-8 * expected.matrix().norm()) << v;
  }
  EXPECT_GT(d.points.size(), 2 * m.points.size());  // the layer was refined
  EXPECT_NEAR(metric_complexity(d, at, Complexity_quadrature::log_euclidean) / complexity, 1.0, 0.1);
}

TEST(BackgroundMetricField, BadInputIsAnError) {
  const Mesh_data m = make_grid({.n = 1});
  std::vector<Metric_3> metrics(m.points.size());
  EXPECT_THROW(Background_metric_field(m, std::vector<Metric_3>(m.points.size() - 1)), Error);
  metrics[3] = Metric_3::from_matrix(-Matrix_3::Identity());
  try {
    Background_metric_field f(m, metrics);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 4"), std::string::npos) << e.what();
  }
}
