// Tests of metric_fields/gradation.h (eq. 4). The invariant a graded field
// satisfies, derived from eq. 4: for every edge (i, j), e = x_j − x_i,
//   M_j ⊇ N(e) M_i   (no direction at j asks for a larger size than i's grown),
// i.e. every generalized eigenvalue ν of (N(e) M_i, M_j) is ≤ 1. The
// implementation only rewrites a metric when its determinant grows by more
// than the tolerance (1e-3), and since det(M_j ∩ G)/det(M_j) = Π max(1, ν_k),
// a kept metric has every ν ≤ 1 + tolerance: that is the bound checked, for
// both laws. For isotropic metrics and the isotropic law it reads
// h_j ≤ (h_i + ‖e‖ ln β)·√(1 + tolerance): sizes grow at most linearly, with
// slope ln β. Also: gradation never increases a size (M_new − M_old is PSD),
// stops within max_sweeps, and leaves an already graded field unchanged.
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

/// Generalized eigenvalues of (A, B): the ν with A v = ν B v, ascending.
Vector_3 generalized_eigenvalues(const Metric_3& a, const Metric_3& b) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix_3> solver(a.matrix(), b.matrix(), Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}

/// Random metric: sizes log-uniform in [hmin, hmax], random orientation (or isotropic).
Metric_3 random_metric(std::mt19937& rng, double hmin, double hmax, bool isotropic) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto size = [&] { return hmin * std::pow(hmax / hmin, u(rng)); };
  if (isotropic) return Metric_3::isotropic(size());
  const double tau = 2.0 * std::numbers::pi;
  const Matrix_3 R =
      (Eigen::AngleAxisd(tau * u(rng), Vector_3::UnitZ()) * Eigen::AngleAxisd(tau * u(rng), Vector_3::UnitY()) *
       Eigen::AngleAxisd(tau * u(rng), Vector_3::UnitZ()))
          .toRotationMatrix();
  return Metric_3::from_sizes(R, Vector_3(size(), size(), size()));
}

struct Graph {
  std::vector<Vector_3> points;
  std::vector<std::array<Index, 2>> edges;
};

Graph grid_graph(const Grid_options& o) {
  const Mesh_data d = make_grid(o);
  Graph g;
  for (const auto& p : d.points) g.points.push_back(vec(p));
  g.edges = unique_edges(d.tetrahedra);
  return g;
}

/// Largest ν over every edge, both directions: ≤ 1 + tolerance when graded.
double worst_growth_violation(const std::vector<Metric_3>& m, const Graph& g, double beta, Gradation_law law) {
  double worst = 0.0;
  for (const auto& [i, j] : g.edges)
    for (const auto& [from, to] : {std::pair{i, j}, std::pair{j, i}}) {
      const Metric_3 grown = grow_metric(m[from], g.points[to] - g.points[from], std::log(beta), law);
      worst = std::max(worst, generalized_eigenvalues(grown, m[to]).maxCoeff());
    }
  return worst;
}

TEST(GrowMetric, IsotropicLawScalesTheWholeMetric) {
  const Metric_3 m = Metric_3::diagonal(0.1, 0.2, 0.4);
  const Vector_3 e(0.3, 0.0, 0.0);  // 3 unit lengths in m
  const double beta = 1.5, eta = std::pow(1.0 + 3.0 * std::log(beta), -2.0);
  const Metric_3 g = grow_metric(m, e, std::log(beta), Gradation_law::isotropic);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(g.components()[k], eta * m.components()[k], 1e-12 * 100);
}

TEST(GrowMetric, AnisotropicLawGrowsEachSizeByTheEdgeLengthTimesLnBeta) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Metric_3 m = random_metric(rng, 0.01, 1.0, false);
    const Vector_3 e(0.05 * trial, 0.02, -0.1);
    const double lb = std::log(2.0);
    const Metric_3 g = grow_metric(m, e, lb, Gradation_law::anisotropic);
    const Vector_3 h = m.sizes(), hg = g.sizes();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(hg[k], h[k] + e.norm() * lb, 1e-9 * hg[k]);
    // Same eigenvectors: the grown metric commutes with the old one.
    const Matrix_3 c = m.matrix() * g.matrix() - g.matrix() * m.matrix();
    EXPECT_LT(c.norm(), 1e-8 * m.matrix().norm() * g.matrix().norm());
  }
}

TEST(UniqueEdges, CountsTheEdgesOfTheKuhnCube) {
  const Mesh_data cube = make_grid({.n = 1});
  EXPECT_EQ(unique_edges(cube.tetrahedra).size(), 19u);  // 12 sides + 6 face diagonals + 1 main diagonal
  EXPECT_EQ(unique_edges({cube.tetrahedra[0]}).size(), 6u);
}

struct Law_case {
  std::string name;
  Gradation_law law;
  bool isotropic_metrics;
  double beta;
};

/// Test names and messages show the case by its name.
void PrintTo(const Law_case& c, std::ostream* os) { *os << c.name; }

class Gradation : public ::testing::TestWithParam<Law_case> {};

// A noisy field (sizes 0.01 .. 1 at random, random orientations) on a moved
// 5³ grid: after gradate() converges, every edge satisfies the eq. 4 bound,
// no size grew anywhere, and a second call changes nothing.
TEST_P(Gradation, BoundsTheGrowthAlongEveryEdgeAndOnlyShrinksSizes) {
  const Law_case c = GetParam();
  const Graph g = grid_graph({.n = 5, .jitter = 0.3, .seed = 12});
  std::mt19937 rng(77);
  std::vector<Metric_3> m0;
  for (std::size_t v = 0; v < g.points.size(); ++v) m0.push_back(random_metric(rng, 0.01, 1.0, c.isotropic_metrics));
  std::vector<Metric_3> m = m0;
  const Gradation_parameters p{.beta = c.beta, .law = c.law, .max_sweeps = 200};
  const double before = worst_growth_violation(m0, g, c.beta, c.law);
  EXPECT_GT(before, 2.0) << "the noisy field must violate the bound to begin with";
  const int sweeps = gradate(m, g.points, g.edges, p);
  ASSERT_LT(sweeps, p.max_sweeps) << "converged";
  EXPECT_GT(sweeps, 0);
  const double after = worst_growth_violation(m, g, c.beta, c.law);
  EXPECT_LE(after, 1.0 + p.tolerance + 1e-9);
  std::cout << "[ " << c.name << " ] worst ν over edges: " << before << " before, " << after << " after, " << sweeps
            << " sweeps\n";
  // Never a larger size: every generalized eigenvalue of (M_new, M_old) ≥ 1.
  for (std::size_t v = 0; v < m.size(); ++v) EXPECT_GE(generalized_eigenvalues(m[v], m0[v]).minCoeff(), 1.0 - 1e-12);
  if (c.isotropic_metrics && c.law == Gradation_law::isotropic) {
    // Sizes grow at most linearly: h_j ≤ (h_i + ‖e‖ ln β)·√(1 + tolerance).
    for (const auto& [i, j] : g.edges) {
      const double hi = m[i].sizes()[0], hj = m[j].sizes()[0], d = (g.points[j] - g.points[i]).norm();
      const double slack = std::sqrt(1.0 + p.tolerance) * (1.0 + 1e-12);
      EXPECT_LE(hj, (hi + d * std::log(c.beta)) * slack);
      EXPECT_LE(hi, (hj + d * std::log(c.beta)) * slack);
      EXPECT_NEAR(m[i].sizes()[0], m[i].sizes()[2], 1e-12 * hi) << "stays isotropic";
    }
  }
  // Already graded: unchanged, bit for bit, after one sweep that finds nothing
  // to do (gradate() counts the sweeps that changed something: 0 here).
  std::vector<Metric_3> again = m;
  EXPECT_LE(gradate(again, g.points, g.edges, p), 1);
  for (std::size_t v = 0; v < m.size(); ++v) EXPECT_EQ(again[v].components(), m[v].components());
}

INSTANTIATE_TEST_SUITE_P(
    Laws, Gradation,
    ::testing::Values(Law_case{"isotropic_law_isotropic_metrics", Gradation_law::isotropic, true, 1.5},
                      Law_case{"isotropic_law", Gradation_law::isotropic, false, 1.5},
                      Law_case{"anisotropic_law", Gradation_law::anisotropic, false, 1.5},
                      Law_case{"anisotropic_law_beta_2", Gradation_law::anisotropic, false, 2.0},
                      Law_case{"anisotropic_law_isotropic_metrics", Gradation_law::anisotropic, true, 1.3}),
    [](const auto& info) { return info.param.name; });

// A chain of 100 points along x, coarse everywhere but at its last point:
// the small size travels one vertex per sweep toward the low indices, so a
// small max_sweeps stops the gradation early (it returns max_sweeps, having
// only shrunk sizes), and a large one converges to sizes growing linearly
// away from the fine end.
TEST(Gradation, StopsWithinMaxSweeps) {
  Graph g;
  const int n = 100;
  for (int k = 0; k < n; ++k) g.points.push_back(Vector_3(0.01 * k, 0.0, 0.0));
  for (int k = 0; k + 1 < n; ++k) g.edges.push_back({Index(k), Index(k + 1)});
  std::vector<Metric_3> m0(n, Metric_3::isotropic(1.0));
  m0.back() = Metric_3::isotropic(1e-3);
  for (int max_sweeps : {1, 2, 5, 10}) {
    std::vector<Metric_3> m = m0;
    const int sweeps =
        gradate(m, g.points, g.edges, {.beta = 1.2, .law = Gradation_law::isotropic, .max_sweeps = max_sweeps});
    EXPECT_EQ(sweeps, max_sweeps);
    for (int k = 0; k < n; ++k) EXPECT_GE(generalized_eigenvalues(m[k], m0[k]).minCoeff(), 1.0 - 1e-12);
    // Only the last few points can have been reached.
    EXPECT_EQ(m[0].components(), m0[0].components());
  }
  std::vector<Metric_3> m = m0;
  const Gradation_parameters p{.beta = 1.2, .law = Gradation_law::isotropic, .max_sweeps = 500};
  const int sweeps = gradate(m, g.points, g.edges, p);
  EXPECT_LT(sweeps, p.max_sweeps);
  EXPECT_LE(worst_growth_violation(m, g, p.beta, p.law), 1.0 + p.tolerance + 1e-9);
  // The size 0.5 from the fine end is about 1e-3 + 0.5 ln 1.2 (to the tolerance per step).
  const double h = m[n - 1 - 50].sizes()[0], expected = 1e-3 + 0.5 * std::log(1.2);
  EXPECT_LE(h, expected * 1.02);
  EXPECT_GE(h, expected * 0.98);
}

TEST(Gradation, RefusesBetaNotAboveOne) {
  const Graph g = grid_graph({.n = 1});
  std::vector<Metric_3> m(g.points.size());
  EXPECT_THROW(gradate(m, g.points, g.edges, {.beta = 1.0}), Error);
  EXPECT_THROW(gradate(m, g.points, g.edges, {.beta = 0.5}), Error);
}

TEST(Gradation, LeavesAUniformFieldAlone) {
  const Graph g = grid_graph({.n = 3, .jitter = 0.2});
  std::vector<Metric_3> m(g.points.size(), Metric_3::diagonal(0.1, 0.05, 0.2));
  const std::vector<Metric_3> m0 = m;
  EXPECT_LE(gradate(m, g.points, g.edges, {}), 1);
  for (std::size_t v = 0; v < m.size(); ++v) EXPECT_EQ(m[v].components(), m0[v].components());
}

}  // namespace
