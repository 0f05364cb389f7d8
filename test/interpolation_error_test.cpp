// Tests of interpolation_error.h: the L2 error against hand computations and
// its O(h²) convergence, the analytic fields, and bad input.
#include <Anisotropic_remeshing_3/interpolation_error.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace Anisotropic_remeshing_3;
using namespace ar3_test;

namespace {

Mesh_data single_tet(const std::array<std::array<double, 3>, 4>& p) {
  Mesh_data m;
  for (const auto& x : p) m.points.push_back(x), m.point_refs.push_back(0);
  m.tetrahedra.push_back({0, 1, 2, 3});
  m.tetrahedron_refs.push_back(1);
  return m;
}

}  // namespace

TEST(InterpolationError, LinearFieldsHaveNoError) {
  const Mesh_data m = make_grid({.n = 3, .jitter = 0.3});
  const Scalar_field_3 u{"linear", "", [](const Vector_3& p) { return 2.0 - p[0] + 3.0 * p[1] + 0.5 * p[2]; }};
  const Interpolation_error e = interpolation_error(m, evaluate_at_vertices(m, u), u);
  EXPECT_LT(e.l2, 1e-14);
  EXPECT_LT(e.linf, 1e-14);
  EXPECT_NEAR(e.volume, 1.0, 1e-13);
}

TEST(InterpolationError, QuadraticOnTheUnitTetByHand) {
  // u = x² on (0, e1, e2, e3): Πu = x, u − Πu = x² − x and
  // ∫ (x² − x)² = ∫ x⁴ − 2x³ + x² = 4!/7! − 2·3!/6! + 2!/5! = 1/210 − 1/60 + 1/60 = 1/210.
  const Mesh_data m = single_tet({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
  const Scalar_field_3 u{"x2", "", [](const Vector_3& p) { return p[0] * p[0]; }};
  const std::vector<double> values = evaluate_at_vertices(m, u);
  for (int s = 2; s <= 4; ++s) {
    const Interpolation_error e = interpolation_error(m, values, u, s);
    EXPECT_NEAR(e.l2, std::sqrt(1.0 / 210.0), 1e-14) << "s = " << s;
    EXPECT_NEAR(e.volume, 1.0 / 6.0, 1e-15);
  }
  // The degree-1 rule cannot integrate the quartic (u − Πu)² exactly.
  EXPECT_GT(std::abs(interpolation_error(m, values, u, 1).l2 - std::sqrt(1.0 / 210.0)), 1e-4);
  // Largest |x² − x| at the quadrature points: at most 1/4 (at x = 1/2).
  EXPECT_LE(interpolation_error(m, values, u).linf, 0.25);
}

TEST(InterpolationError, OtherVertexValuesAreComparedWithTheField) {
  // Vertex values u + 1: the error is the constant 1, its L2 norm √|K|.
  const Mesh_data m = make_grid({.n = 2});
  const Scalar_field_3 u = analytic_fields::quadratic();
  std::vector<double> values = evaluate_at_vertices(m, u);
  const double exact_l2 = interpolation_error(m, values, u).l2;
  for (double& v : values) v += 1.0;
  const Interpolation_error e = interpolation_error(m, values, u);
  EXPECT_GT(e.l2, 0.5);
  EXPECT_LT(std::abs(e.l2 - 1.0), exact_l2 + 1e-12);  // triangle inequality around ‖1‖ = 1
}

TEST(InterpolationError, ConvergesAtSecondOrderOnUniformGrids) {
  // ‖u − Πu‖_L2 = O(h²) for smooth u: halving h divides it by about 4.
  const Scalar_field_3 u{"smooth", "", [](const Vector_3& p) {
                           return std::sin(2.0 * p[0]) * std::cos(1.5 * p[1]) + std::exp(p[2]);
                         }};
  double previous = 0.0;
  for (int n : {4, 8, 16}) {
    const Mesh_data m = make_grid({.n = n});
    const double e = interpolation_error(m, evaluate_at_vertices(m, u), u).l2;
    if (previous > 0.0) {
      const double rate = std::log2(previous / e);
      EXPECT_GT(rate, 1.9) << "n = " << n;
      EXPECT_LT(rate, 2.1) << "n = " << n;
    }
    previous = e;
  }
}

TEST(AnalyticFields, ValuesByHandAndNames) {
  const Vector_3 centre(0.5, 0.5, 0.5);
  // On the plane x + y + z = 1.5 the tanh vanishes: u = 0.1 · 0.75.
  EXPECT_NEAR(analytic_fields::tanh_plane()(centre), 0.075, 1e-15);
  EXPECT_NEAR(analytic_fields::tanh_plane()(Vector_3(1, 1, 1)), std::tanh(60.0) + 0.3, 1e-15);
  // At the centre of the sphere: tanh(30 · (−0.35)).
  EXPECT_NEAR(analytic_fields::spherical_shock()(centre), std::tanh(-10.5) + 0.075, 1e-15);
  // On the layer's mid surface (x = 0: z = 0.5).
  EXPECT_NEAR(analytic_fields::shear_layer()(Vector_3(0, 0, 0.5)), 0.025, 1e-15);
  EXPECT_NEAR(analytic_fields::quadratic()(Vector_3(1, 1, 1)), 14.0, 1e-15);
  for (const std::string& name : analytic_fields::names()) {
    EXPECT_EQ(analytic_fields::by_name(name).name, name);
    EXPECT_FALSE(analytic_fields::by_name(name).formula.empty());
  }
  try {
    analytic_fields::by_name("tanh");
    FAIL() << "an unknown field was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown analytic field 'tanh'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tanh-plane"), std::string::npos) << e.what();
  }
}

TEST(InterpolationError, BadInputIsAnError) {
  const Mesh_data m = make_grid({.n = 1});
  const Scalar_field_3 u = analytic_fields::quadratic();
  EXPECT_THROW(interpolation_error(m, std::vector<double>(m.points.size() - 1, 0.0), u), Error);
  Mesh_data bad = m;
  bad.tetrahedra[0][2] = Index(bad.points.size());
  EXPECT_THROW(interpolation_error(bad, evaluate_at_vertices(m, u), u), Error);
  const Scalar_field_3 nan{"nan", "", [](const Vector_3& p) {
                             return p[0] > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
                           }};
  try {
    evaluate_at_vertices(m, nan);
    FAIL() << "a NaN field value was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a finite number at vertex"), std::string::npos) << e.what();
  }
}
