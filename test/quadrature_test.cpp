// Tests of quadrature.h: the Grundmann–Möller rules (exact on every monomial
// up to their degree, and not beyond), and the integral of exp of a linear
// function over a tet against its closed form.
#include <Anisotropic_remeshing_3/quadrature.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace {

double factorial(int k) { return k <= 1 ? 1.0 : k * factorial(k - 1); }

// ∫_K λ0^a λ1^b λ2^c λ3^d / |K| = 3! a! b! c! d! / (a + b + c + d + 3)!
double exact_monomial(const std::array<int, 4>& e) {
  return 6.0 * factorial(e[0]) * factorial(e[1]) * factorial(e[2]) * factorial(e[3]) /
         factorial(e[0] + e[1] + e[2] + e[3] + 3);
}

double rule_monomial(const std::vector<Tet_quadrature_point>& rule, const std::array<int, 4>& e) {
  double sum = 0.0;
  for (const auto& q : rule) {
    double f = q.weight;
    for (int c = 0; c < 4; ++c) f *= std::pow(q.barycentric[c], e[c]);
    sum += f;
  }
  return sum;
}

}  // namespace

TEST(GrundmannMoller, PointCountsAndWeights) {
  // Σ_{i=0..s} C(s − i + 3, 3) points.
  EXPECT_EQ(grundmann_moller_rule(0).size(), 1u);
  EXPECT_EQ(grundmann_moller_rule(1).size(), 5u);
  EXPECT_EQ(grundmann_moller_rule(2).size(), 15u);
  EXPECT_EQ(grundmann_moller_rule(3).size(), 35u);
  for (int s = 0; s <= 5; ++s) {
    double sum = 0.0;
    for (const auto& q : grundmann_moller_rule(s)) {
      sum += q.weight;
      EXPECT_NEAR(q.barycentric[0] + q.barycentric[1] + q.barycentric[2] + q.barycentric[3], 1.0, 1e-15);
      for (double b : q.barycentric) EXPECT_GT(b, 0.0);  // interior points
    }
    EXPECT_NEAR(sum, 1.0, 1e-13) << "s = " << s;
  }
  // Index 0 is the centroid rule.
  EXPECT_DOUBLE_EQ(grundmann_moller_rule(0)[0].barycentric[2], 0.25);
}

TEST(GrundmannMoller, ExactOnEveryMonomialUpToItsDegree) {
  for (int s = 0; s <= 4; ++s) {
    const auto rule = grundmann_moller_rule(s);
    const int degree = 2 * s + 1;
    bool some_higher_monomial_is_off = false;
    for (int a = 0; a <= degree + 1; ++a)
      for (int b = 0; a + b <= degree + 1; ++b)
        for (int c = 0; a + b + c <= degree + 1; ++c)
          for (int d = 0; a + b + c + d <= degree + 1; ++d) {
            const std::array<int, 4> e{a, b, c, d};
            const double exact = exact_monomial(e), got = rule_monomial(rule, e);
            if (a + b + c + d <= degree)
              EXPECT_NEAR(got, exact, 1e-13 * exact) << "s " << s << " monomial " << a << b << c << d;
            else if (std::abs(got - exact) > 1e-10 * exact)
              some_higher_monomial_is_off = true;
          }
    // The degree is exactly 2s + 1: some monomial of degree 2s + 2 is not integrated exactly.
    EXPECT_TRUE(some_higher_monomial_is_off) << "s = " << s;
  }
}

TEST(GrundmannMoller, BadIndexIsAnError) {
  EXPECT_THROW(grundmann_moller_rule(-1), Error);
  EXPECT_THROW(grundmann_moller_rule(9), Error);
}

TEST(ExpLinear, ClosedFormAlongOneBarycentric) {
  // a = (0, t, 0, 0): ∫_K e^(t λ1) = |K| · 3 (2e^t − 2 − 2t − t²)/t³ (λ1 has density 3(1 − s)²).
  for (double t : {0.3, 0.9, 3.0, 10.0, 40.0}) {
    const double exact = 3 * (2 * std::exp(t) - 2 - 2 * t - t * t) / (t * t * t);
    const double got = integrate_exp_linear(1.0, {0.0, t, 0.0, 0.0});
    EXPECT_NEAR(got / exact, 1.0, 1e-6) << "t = " << t;
  }
  // Constant: the volume times e^a, exactly.
  EXPECT_NEAR(integrate_exp_linear(0.25, {2.0, 2.0, 2.0, 2.0}), 0.25 * std::exp(2.0), 1e-14);
  // Symmetric in the corners, to the accuracy of the rule (the subdivision's
  // diagonal depends on the corner order).
  const double a = integrate_exp_linear(1.0, {0.0, 1.0, 5.0, -3.0});
  EXPECT_NEAR(integrate_exp_linear(1.0, {5.0, -3.0, 1.0, 0.0}) / a, 1.0, 1e-6);
}

TEST(ExpLinear, GeometricMeanIsBelowTheLumpedMean) {
  // ∫ of the geometric interpolation ≤ the arithmetic (lumped) mean of the corners (Jensen).
  const std::array<double, 4> a = {0.0, 2.0, 4.0, -1.0};
  double lumped = 0.0;
  for (double x : a) lumped += 0.25 * std::exp(x);
  EXPECT_LT(integrate_exp_linear(1.0, a), lumped);
  EXPECT_GT(integrate_exp_linear(1.0, a), std::exp(0.25 * (0.0 + 2.0 + 4.0 - 1.0)));  // ≥ e^(mean a)
}
