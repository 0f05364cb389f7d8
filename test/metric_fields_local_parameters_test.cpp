// Tests of metric_fields/local_parameters.h: the rule that combines the
// bounds of the patches and subdomains at a place, the size clamp (hand-computed
// eigenvalues), the wrapper at input vertices, at splits and at moves, and an
// adapt() run where one patch with a small hmax ends up finer than the rest.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/local_parameters.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

#include <cmath>
#include <map>
#include <set>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace local_parameters_field_test {

using ar3_test::make_grid;

/// The eigenvalues of m, ascending.
std::vector<double> eigenvalues(const Metric_3& m) {
  const Vector_3 l = m.eigen().values;
  std::vector<double> v = {l[0], l[1], l[2]};
  std::sort(v.begin(), v.end());
  return v;
}

void expect_isotropic(const Metric_3& m, double lambda, const char* where) {
  for (double l : eigenvalues(m)) EXPECT_NEAR(l, lambda, 1e-9 * lambda) << where;
}

TEST(Local_parameters, BoundsOfAPlace) {
  Local_parameters p;
  p.hmin = 0.01, p.hmax = 10.0;
  p.patches[1] = {.hmax = 0.1};
  p.patches[2] = {.hmin = 0.05, .hmax = 0.3};
  p.patches[4] = {.hausd = 0.001};  // no size: the other bounds hold
  p.subdomains[1] = {.hmin = 0.02, .hmax = 0.25};
  auto at = [&](std::vector<int> patches, std::vector<int> subdomains) {
    return local_size_bounds(p, patches, subdomains);
  };
  // Nothing given: the global bounds.
  EXPECT_EQ(at({}, {}).hmin, 0.01);
  EXPECT_EQ(at({}, {}).hmax, 10.0);
  EXPECT_EQ(at({4, 9}, {7}).hmax, 10.0);
  // A subdomain's bounds in its tets.
  EXPECT_EQ(at({}, {1}).hmin, 0.02);
  EXPECT_EQ(at({}, {1}).hmax, 0.25);
  // A patch wins over the subdomain, bound by bound: hmax from patch 1, hmin from the subdomain.
  EXPECT_EQ(at({1}, {1}).hmax, 0.1);
  EXPECT_EQ(at({1}, {1}).hmin, 0.02);
  // Patches 1 and 2 (a ridge): the tightest of both.
  EXPECT_EQ(at({1, 2}, {}).hmax, 0.1);
  EXPECT_EQ(at({1, 2}, {}).hmin, 0.05);
  // hmin above hmax: hmax wins.
  Local_parameters q;
  q.patches[1] = {.hmax = 0.1};
  q.patches[2] = {.hmin = 0.2};
  EXPECT_EQ(local_size_bounds(q, std::vector<int>{1, 2}, std::vector<int>{}).hmin, 0.1);
  EXPECT_EQ(local_size_bounds(q, std::vector<int>{1, 2}, std::vector<int>{}).hmax, 0.1);
}

TEST(Local_parameters, ClampKeepsEigenvectorsAndClampsEigenvalues) {
  // M = R diag(1/0.5², 1/0.05², 1/5²) Rᵀ, R a rotation by 0.3 about (1, 1, 1)/√3.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d lambda(4.0, 400.0, 0.04);
  const Metric_3 m = Metric_3::from_matrix(r * lambda.asDiagonal() * r.transpose());
  // Sizes 0.5, 0.05 and 5 clamped to [0.1, 1]: 0.5, 0.1, 1, i.e. eigenvalues 4, 100, 1.
  const Metric_3 c = clamp_sizes(m, {0.1, 1.0});
  const Eigen::Vector3d expected(4.0, 100.0, 1.0);
  const Matrix_3 mc = c.matrix();
  for (int k = 0; k < 3; ++k) {
    const Vector_3 e = r.col(k);
    EXPECT_NEAR((mc * e - expected[k] * e).norm(), 0.0, 1e-9 * expected[k]) << "eigenvector " << k;
  }
  EXPECT_NEAR(eigenvalues(c)[0], 1.0, 1e-9);
  EXPECT_NEAR(eigenvalues(c)[1], 4.0, 1e-9);
  EXPECT_NEAR(eigenvalues(c)[2], 100.0, 1e-9);
  // No bounds: unchanged.
  EXPECT_EQ(clamp_sizes(m, {}), m);
}

/// The unit cube, n = 4, two slabs (subdomains 1: x < 0.5, 2: x > 0.5; interface patch 7).
/// Vertex (i, j, k) is i + 5 (j + 5 k).
constexpr Index grid_vertex(int i, int j, int k) { return Index(i + 5 * (j + 5 * k)); }

TEST(Local_size_field, ClampsByThePlaceOfEachVertex) {
  const Tet_mesh_3 mesh(make_grid({.n = 4, .subdomains = 2}));
  const Analytic_metric_field unit([](const Vector_3&) { return Metric_3::isotropic(1.0); });
  Local_parameters p;
  p.hmax = 10.0;
  p.patches[ar3_test::x_min] = {.hmax = 0.1};
  p.patches[ar3_test::y_min] = {.hmin = 0.2, .hmax = 0.3};
  p.subdomains[1] = {.hmin = 0.15, .hmax = 0.25};
  p.subdomains[2] = {.hmin = 2.0};
  const Local_size_field field(unit, mesh, p);
  auto at = [&](Index v) { return metric_at_vertex(field, v, mesh.point(v)); };
  // Inside subdomain 1: its hmax 0.25 (λ = 16); inside subdomain 2: its hmin 2 (λ = 1/4).
  expect_isotropic(at(grid_vertex(1, 2, 2)), 16.0, "inside subdomain 1");
  expect_isotropic(at(grid_vertex(3, 2, 2)), 0.25, "inside subdomain 2");
  // On x_min in subdomain 1: the patch's hmax 0.1 wins over the subdomain's
  // [0.15, 0.25]; the subdomain's hmin 0.15 is above it: hmax wins (λ = 100).
  expect_isotropic(at(grid_vertex(0, 2, 2)), 100.0, "on x_min");
  // The ridge x_min ∩ y_min: hmax min(0.1, 0.3), hmin 0.2 above it: 0.1.
  expect_isotropic(at(grid_vertex(0, 0, 2)), 100.0, "on the ridge x_min, y_min");
  // On y_min alone (in subdomain 1): [0.2, 0.3] from the patch: the field's 1 -> 0.3.
  expect_isotropic(at(grid_vertex(1, 0, 2)), 1.0 / 0.09, "on y_min");
  // The interface (patch 7, no entry) between both subdomains: hmin max(0.15, 2) above hmax 0.25: 0.25.
  expect_isotropic(at(grid_vertex(2, 2, 2)), 16.0, "on the interface");
  // x_max (no entry), in subdomain 2: the subdomain's hmin 2.
  expect_isotropic(at(grid_vertex(4, 2, 2)), 0.25, "on x_max");

  // New vertices: where they are made. An interior edge from x_min into subdomain 1
  // takes the subdomain's bounds; an edge of x_min the patch's.
  std::vector<Index> shell;
  const Metric_3 ends[2] = {Metric_3::isotropic(1.0), Metric_3::isotropic(1.0)};
  const double w[2] = {0.5, 0.5};
  const Index a = grid_vertex(0, 2, 2), inside = grid_vertex(1, 2, 2), along = grid_vertex(0, 1, 2);
  mesh.shell(a, inside, shell);
  ASSERT_FALSE(shell.empty());
  expect_isotropic(field.metric_at_split(mesh, a, inside, shell, Vector_3(0.125, 0.5, 0.5), ends, w), 16.0,
                   "split of an edge into subdomain 1");
  mesh.shell(a, along, shell);
  ASSERT_FALSE(shell.empty());
  expect_isotropic(field.metric_at_split(mesh, a, along, shell, Vector_3(0.0, 0.375, 0.5), ends, w), 100.0,
                   "split of an edge of x_min");
  std::vector<Index> ball;
  mesh.ball(a, ball);
  const Metric_3 corners[4] = {ends[0], ends[0], ends[0], ends[0]};
  const double w4[4] = {0.25, 0.25, 0.25, 0.25};
  expect_isotropic(field.metric_at_move(mesh, a, ball, Vector_3(0.0, 0.51, 0.5), corners, w4), 100.0,
                   "x_min vertex moved");
  // Without a place (not the engine): the global bounds only.
  expect_isotropic(field.interpolate(Vector_3(0.1, 0.5, 0.5), ends, w), 1.0, "no place");
  // Bad parameters are refused when the field is built.
  Local_parameters bad;
  bad.patches[1] = {.hmin = 1.0, .hmax = 0.5};
  EXPECT_THROW(Local_size_field(unit, mesh, bad), Error);
}

/// Boundary vertices and mean boundary edge length per patch.
struct Patch_sizes {
  std::map<int, std::size_t> vertices;
  std::map<int, double> mean_edge;
};
Patch_sizes patch_sizes(const Mesh_data& d) {
  Patch_sizes s;
  std::map<int, std::set<Index>> verts;
  std::map<int, std::set<std::pair<Index, Index>>> edges;
  for (std::size_t t = 0; t < d.triangles.size(); ++t) {
    const auto& tri = d.triangles[t];
    for (int k = 0; k < 3; ++k) {
      verts[d.triangle_refs[t]].insert(tri[k]);
      edges[d.triangle_refs[t]].insert(std::minmax(tri[k], tri[(k + 1) % 3]));
    }
  }
  for (const auto& [id, vs] : verts) s.vertices[id] = vs.size();
  for (const auto& [id, es] : edges) {
    double sum = 0.0;
    for (const auto& [a, b] : es) sum += (ar3_test::vec(d.points[a]) - ar3_test::vec(d.points[b])).norm();
    s.mean_edge[id] = sum / double(es.size());
  }
  return s;
}

TEST(Local_size_field, APatchWithASmallHmaxEndsUpFinerThanTheRest) {
  // A uniform size 0.5 everywhere, hmax 0.1 on x_min: the result is fine on
  // x_min and coarse elsewhere; without --hgrad and with gradation (the graded
  // metrics clamped again).
  for (double hgrad : {0.0, 2.0}) {
    Tet_mesh_3 mesh(make_grid({.n = 4}));
    const Analytic_metric_field uniform([](const Vector_3&) { return Metric_3::isotropic(0.5); });
    Local_parameters p;
    p.patches[ar3_test::x_min] = {.hmax = 0.1};
    const Local_size_field field(uniform, mesh, p);
    const Adapt_report r = adapt(mesh, field, {.max_passes = 8, .hgrad = hgrad});
    const Mesh_data out = mesh.to_mesh_data();
    ASSERT_TRUE(ar3_test::valid_by_oracle(out));
    const Patch_sizes s = patch_sizes(out);
    // x_min: edges near 0.1 (a unit mesh: lengths in [1/√2, √2] × 0.1);
    // x_max, opposite: near 0.5 (at most 1/4 of the cube: the grid's 0.25 coarsened).
    EXPECT_GT(s.mean_edge.at(ar3_test::x_min), 0.07) << "hgrad " << hgrad;
    EXPECT_LT(s.mean_edge.at(ar3_test::x_min), 0.14) << "hgrad " << hgrad;
    EXPECT_GT(s.mean_edge.at(ar3_test::x_max), 0.3) << "hgrad " << hgrad;
    // About (1/0.1)² / (1/0.5)² = 25 times the vertices of x_max; at least 10.
    EXPECT_GT(s.vertices.at(ar3_test::x_min), 10 * s.vertices.at(ar3_test::x_max)) << "hgrad " << hgrad;
    EXPECT_GT(r.total.splits, 0u);
  }
}

}  // namespace local_parameters_field_test
