// Tests of metric_fields/any_metric_field.h: Any_metric_field_3 answers as the
// field it holds, a copy holds its own copy of the field (never shared
// state), std::cref holds a reference, and adapt() and the partitioned driver
// make the same mesh with it as with the field itself.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/any_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace any_metric_field_test {

using namespace Anisotropic_remeshing_3;
using namespace ar3_test;

/// Answers the isotropic metric of size 1 + (its number of calls so far): state
/// that a shared copy would show.
struct Counting_field {
  mutable int calls = 0;
  Metric_3 metric(const Vector_3&, Location_hint&) const { return Metric_3::isotropic(1.0 + calls++); }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const {
    return metric_at(*this, p);
  }
};

double size_of(const Metric_3& m) { return 1.0 / std::sqrt(m.matrix()(0, 0)); }

std::vector<Metric_3> metrics_of(const Mesh_data& m) {
  std::vector<Metric_3> out;
  for (const auto& p : m.points) out.push_back(Metric_3(0.5 * varying_metric(vec(p)).tensor()));
  return out;
}

/// Four size passes and one optimisation pass; `parts` parts on as many threads.
Adapt_parameters few_passes(int parts) {
  Adapt_parameters p;
  p.max_passes = 4;
  p.optimization_passes = 1;
  p.parts = parts;
  p.threads = parts;
  return p;
}

TEST(Any_metric_field_3, AnswersAsTheFieldItHolds) {
  const Mesh_data m = make_grid({.n = 3, .jitter = 0.3});
  const Background_metric_field background(m, metrics_of(m));
  const Any_metric_field_3 any(background);
  const Metric_3 corners[1] = {Metric_3()};
  const double w[1] = {1.0};
  for (Index v = 0; v < m.points.size(); v += 5) {
    const Vector_3 p = vec(m.points[v]);
    EXPECT_EQ(metric_at_vertex(any, v, p).matrix(), metric_at_vertex(background, v, p).matrix()) << v;
    const Vector_3 q = p + Vector_3(0.01, -0.02, 0.015);
    EXPECT_EQ(any.interpolate(q, corners, w).matrix(), background.interpolate(q, corners, w).matrix()) << v;
  }
}

TEST(Any_metric_field_3, ACopyHoldsItsOwnFieldAndCrefARefersToOne) {
  Any_metric_field_3 a{Counting_field{}};
  const Vector_3 p = Vector_3::Zero();
  EXPECT_DOUBLE_EQ(size_of(metric_at(a, p)), 1.0);
  EXPECT_DOUBLE_EQ(size_of(metric_at(a, p)), 2.0);
  const Any_metric_field_3 b = a;  // a copy of the field after two calls
  EXPECT_DOUBLE_EQ(size_of(metric_at(b, p)), 3.0);
  EXPECT_DOUBLE_EQ(size_of(metric_at(b, p)), 4.0);
  EXPECT_DOUBLE_EQ(size_of(metric_at(a, p)), 3.0);  // untouched by b's calls
  a = b;
  EXPECT_DOUBLE_EQ(size_of(metric_at(a, p)), 5.0);
  EXPECT_DOUBLE_EQ(size_of(metric_at(b, p)), 5.0);

  const Counting_field shared;
  const Any_metric_field_3 r(std::cref(shared));
  const Any_metric_field_3 r2 = r;  // copies the reference
  metric_at(r, p);
  r2.interpolate(p, {}, {});
  EXPECT_EQ(shared.calls, 2);
}

TEST(Any_metric_field_3, AVertexFieldWithoutAVertexHintThrows) {
  // Vertex_metric_field knows its metrics at vertices only: the vertex hint
  // gives metrics[v], held directly or through Any_metric_field_3; no vertex
  // (or one past the metrics) is an Error that says what is missing.
  const Vertex_metric_field field({Metric_3::isotropic(1.0), Metric_3::isotropic(0.5)});
  const Any_metric_field_3 any(field);
  const Vector_3 p(0.3, 0.2, 0.1);
  EXPECT_DOUBLE_EQ(size_of(metric_at_vertex(field, 1, p)), 0.5);
  EXPECT_DOUBLE_EQ(size_of(metric_at_vertex(any, 0, p)), 1.0);
  auto message = [](auto&& evaluate) -> std::string {
    try {
      evaluate();
    } catch (const Error& e) {
      return e.what();
    }
    return "no throw";
  };
  Location_hint none;
  EXPECT_NE(message([&] { field.metric(p, none); }).find("no vertex in the hint"), std::string::npos);
  EXPECT_NE(message([&] { any.metric(p, none); }).find("no vertex in the hint"), std::string::npos);
  EXPECT_THROW(metric_at_vertex(any, 2, p), Error);
}

TEST(Any_metric_field_3, AdaptMakesTheSameMeshAsWithTheFieldItself) {
  const Mesh_data input = make_grid({.n = 3, .jitter = 0.2, .seed = 5});
  const Background_metric_field background(input, metrics_of(input));
  const Adapt_parameters p = few_passes(1);
  Tet_mesh_3 a(input), b(input);
  adapt(a, background, p);
  adapt(b, Any_metric_field_3(background), p);
  EXPECT_TRUE(same_mesh(a.to_mesh_data(), b.to_mesh_data()));
  EXPECT_GT(a.number_of_tets(), 2 * input.tetrahedra.size());
}

TEST(Any_metric_field_3, ThePartitionedDriverMakesTheSameMeshAsWithTheFieldItself) {
  const Mesh_data input = make_grid({.n = 4, .jitter = 0.2, .seed = 9});
  const Background_metric_field background(input, metrics_of(input));
  const Adapt_parameters p = few_passes(2);
  Tet_mesh_3 a(input), b(input);
  adapt_partitioned(a, background, p);
  adapt_partitioned(b, Any_metric_field_3(background), p);
  EXPECT_TRUE(same_mesh(a.to_mesh_data(), b.to_mesh_data()));
  EXPECT_TRUE(valid_by_oracle(b.to_mesh_data()));
}

}  // namespace any_metric_field_test
