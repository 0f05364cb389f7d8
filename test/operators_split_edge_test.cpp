// Tests of operators/split_edge.h: the metric midpoint, and splits of every
// edge of grid meshes (one and several subdomains, regular and moved points,
// interior, surface, interface and ridge edges), checked against the validity
// oracle and against what a split must keep (counts, patches, areas,
// volumes, feature lines, exact coordinates), and the quality rule deciding.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/split_edge.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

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

/// ∫_0^s la^(1−t) lb^t dt by composite Simpson: the metric length from a to
/// a + s(b − a) when the size varies geometrically along the edge, the model
/// behind eq. 1 (whose value is this integral over [0, 1]).
double metric_length_to(double la, double lb, double s, int intervals = 4000) {
  auto f = [&](double t) { return std::pow(la, 1.0 - t) * std::pow(lb, t); };
  const double h = s / intervals;
  double sum = f(0.0) + f(s);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0;
}

TEST(MetricMidpointParameter, HalvesTheEq1LengthIntegratedNumerically) {
  const std::vector<std::pair<double, double>> ends = {{1, 2},   {2, 1},     {0.3, 7},  {5, 0.01},  {1, 1e3},
                                                       {1e3, 1}, {0.7, 1.4}, {1, 1.01}, {3, 2.9999}};
  for (const auto& [la, lb] : ends) {
    SCOPED_TRACE("la = " + std::to_string(la) + ", lb = " + std::to_string(lb));
    const double s = metric_midpoint_parameter(la, lb);
    ASSERT_GT(s, 0.0);
    ASSERT_LT(s, 1.0);
    const double total = metric_length_to(la, lb, 1.0), half = metric_length_to(la, lb, s);
    EXPECT_NEAR(half / total, 0.5, 1e-10);
    if (std::abs(la - lb) > 1e-3 * la) {
      EXPECT_NEAR(total / edge_length_from_ends(la, lb), 1.0, 1e-10);  // eq. 1
    }
    // The end with the larger size (smaller unit length) is farther from the middle.
    if (la < lb) {
      EXPECT_GT(s, 0.5);
    } else {
      EXPECT_LT(s, 0.5);
    }
  }
  EXPECT_EQ(metric_midpoint_parameter(2.0, 2.0), 0.5);
  EXPECT_EQ(metric_midpoint_parameter(0.0, 1.0), 0.5);  // degenerate ends: the Euclidean middle
  EXPECT_EQ(metric_midpoint_parameter(1.0, -1.0), 0.5);
}

/// What the split of (a, b) must produce, checked on `mesh` after it.
struct Split_expectation {
  Index a, b;
  std::size_t vertices, tets, shell, feature_edges;
  bool ridge, boundary;
  int ridge_ref;
  Vector_3 pa, pb;
  double s;
};

struct Split_case {
  std::string name;
  Grid_options grid;
};

/// Test names and messages show the case by its name.
void PrintTo(const Split_case& c, std::ostream* os) { *os << c.name; }

class Split_every_edge : public ::testing::TestWithParam<Split_case> {};

// Every edge of the mesh is split (each on a fresh copy) with the quality rule
// relaxed so that only validity can refuse: a split at an inner point of the
// edge always makes positive tets, so every split must succeed and keep the mesh
// valid, with +1 vertex and +shell-size tets, the patch areas and subdomain
// volumes (to 1e-12), the points of each patch exactly on its plane, and the
// feature lines (a ridge edge becomes two halves with its ref).
TEST_P(Split_every_edge, KeepsTheMeshValidAndItsBoundary) {
  const Grid_options o = GetParam().grid;
  const Mesh_data data = make_grid(o);
  ASSERT_TRUE(valid_by_oracle(data));
  const Tet_mesh_3 base(data);
  ASSERT_TRUE(consistent(base));
  const Invariants invariants = Invariants::of(base.to_mesh_data());
  const auto base_features = feature_lengths(base);
  const Analytic_metric_field field(varying_metric);
  std::size_t splits = 0, ridge_splits = 0, surface_splits = 0, interior_splits = 0, shared_coordinates = 0;
  for (const auto& [a, b] : mesh_edges(base)) {
    SCOPED_TRACE("edge (" + std::to_string(a) + ", " + std::to_string(b) + ")");
    Tet_mesh_3 mesh = base;
    Remeshing_context ctx(mesh, field);
    ctx.acceptance().relative = 1e300;
    Cavity cavity;
    std::vector<Index> shell;
    mesh.shell(a, b, shell);
    const Vector_3 pa = mesh.point(a), pb = mesh.point(b);
    const Split_expectation x{a,
                              b,
                              mesh.number_of_vertices(),
                              mesh.number_of_tets(),
                              shell.size(),
                              mesh.feature_edges().size(),
                              mesh.is_feature_edge(a, b),
                              is_boundary_edge(mesh, a, b),
                              mesh.feature_edge_ref(a, b),
                              pa,
                              pb,
                              metric_midpoint_parameter(ctx.metric(a).length(pb - pa), ctx.metric(b).length(pb - pa))};
    const Index v = split_edge(ctx, cavity, a, b);
    ASSERT_NE(v, invalid_index);
    ++splits;
    EXPECT_EQ(ctx.counts().splits, 1u);
    EXPECT_EQ(mesh.number_of_vertices(), x.vertices + 1);
    EXPECT_EQ(mesh.number_of_tets(), x.tets + x.shell);
    std::vector<Index> ball;
    mesh.ball(v, ball);
    EXPECT_EQ(ball.size(), 2 * x.shell);
    const Mesh_data after = mesh.to_mesh_data();
    ASSERT_TRUE(valid_by_oracle(after));
    ASSERT_TRUE(consistent(mesh));
    EXPECT_TRUE(kept(invariants, after));
    EXPECT_TRUE(on_patch_planes(after, o));
    // The new point: a + s (b − a) at the metric middle, shared coordinates exact.
    const Vector_3 p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (pa[k] == pb[k]) {
        EXPECT_EQ(p[k], pa[k]) << "coordinate " << k << " shared by both ends must be kept exactly";
        ++shared_coordinates;
      }
      EXPECT_NEAR(p[k], pa[k] + x.s * (pb[k] - pa[k]), 1e-15);
    }
    EXPECT_EQ(ctx.metric(v).components(), varying_metric(p).components());
    // Class and feature lines.
    if (x.ridge) {
      ++ridge_splits;
      EXPECT_EQ(mesh.vertex_class(v), Vertex_class::ridge);
      EXPECT_FALSE(mesh.is_feature_edge(a, b));
      ASSERT_TRUE(mesh.is_feature_edge(a, v));
      ASSERT_TRUE(mesh.is_feature_edge(v, b));
      EXPECT_EQ(mesh.feature_edge_ref(a, v), x.ridge_ref);
      EXPECT_EQ(mesh.feature_edge_ref(v, b), x.ridge_ref);
      EXPECT_EQ(mesh.feature_edges().size(), x.feature_edges + 1);
    } else {
      EXPECT_EQ(mesh.vertex_class(v), x.boundary ? Vertex_class::surface : Vertex_class::interior);
      EXPECT_EQ(mesh.feature_edges().size(), x.feature_edges);
      ++(x.boundary ? surface_splits : interior_splits);
    }
    const auto features = feature_lengths(mesh);
    ASSERT_EQ(features.size(), base_features.size());
    for (const auto& [ref, length] : base_features) EXPECT_NEAR(features.at(ref), length, 1e-12 * length);
  }
  RecordProperty("splits", int(splits));
  EXPECT_GT(ridge_splits, 0u);
  EXPECT_GT(surface_splits, 0u);
  EXPECT_GT(interior_splits, 0u);
  EXPECT_GT(shared_coordinates, 0u);
  if (o.ridge_refs) {
    // With one ref per cube edge, the per-ref lengths are 1 each (12 lines).
    ASSERT_EQ(base_features.size(), 12u);
    for (const auto& [ref, length] : base_features) EXPECT_NEAR(length, 1.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Grids, Split_every_edge,
    ::testing::Values(Split_case{"cube3", {.n = 3, .ridge_refs = true}},
                      Split_case{"cube3_moved", {.n = 3, .jitter = 0.2, .seed = 7, .ridge_refs = true}},
                      Split_case{"box4_two_subdomains_moved", {.n = 4, .subdomains = 2, .jitter = 0.15, .seed = 3}},
                      Split_case{"box4_three_subdomains", {.n = 4, .subdomains = 3}}),
    [](const auto& info) { return info.param.name; });

// The quality rule decides, with the hand-computed worst qualities: a split
// is applied iff Q_new ≥ Q_old / q_r and Q_new ≥ q_a, and a refused split
// leaves the mesh as it was and counts one rejection.
TEST(SplitEdge, AppliesTheQualityRule) {
  const Grid_options o{.n = 3, .jitter = 0.2, .seed = 11};
  const Tet_mesh_3 base(make_grid(o));
  const auto field_fn = [](const Vector_3&) { return Metric_3::isotropic(0.2); };
  const Analytic_metric_field field(field_fn);
  const Mesh_data base_data = base.to_mesh_data();
  std::size_t accepted = 0, refused = 0;
  const auto edges = mesh_edges(base);
  for (std::size_t e = 0; e < edges.size(); e += 3) {
    const auto [a, b] = edges[e];
    // Hand computation: the shell's worst quality and the worst of its halves.
    std::vector<Index> shell;
    base.shell(a, b, shell);
    const Metric_3 m = Metric_3::isotropic(0.2);
    const std::array<Metric_3, 4> ms = {m, m, m, m};
    auto q = [&](const std::array<Vector_3, 4>& p) { return ugawg_quality(p, ms); };
    const Vector_3 pa = base.point(a), pb = base.point(b), mid = pa + 0.5 * (pb - pa);
    double q_old = 1e300, q_new = 1e300;
    for (Index t : shell) {
      const auto tv = base.tet_vertices(t);
      std::array<Vector_3, 4> p = {base.point(tv[0]), base.point(tv[1]), base.point(tv[2]), base.point(tv[3])};
      q_old = std::min(q_old, q(p));
      for (Index end : {a, b}) {
        std::array<Vector_3, 4> h = p;
        h[base.local_index(t, end)] = mid;
        q_new = std::min(q_new, q(h));
      }
    }
    for (double q_r : {1.0, 1.3, 2.0, 4.0})
      for (double q_a : {0.0, 0.2, 0.4}) {
        if (std::abs(q_new - q_old / q_r) < 1e-9 || std::abs(q_new - q_a) < 1e-9) continue;  // no ties
        const bool expected = q_new >= q_old / q_r && q_new >= q_a;
        Tet_mesh_3 mesh = base;
        Remeshing_context ctx(mesh, field);
        ctx.acceptance().relative = q_r;
        ctx.acceptance().absolute = q_a;
        Cavity cavity;
        const Index v = split_edge(ctx, cavity, a, b);
        EXPECT_EQ(v != invalid_index, expected)
            << "q_old " << q_old << " q_new " << q_new << " q_r " << q_r << " q_a " << q_a;
        if (v == invalid_index) {
          ++refused;
          EXPECT_EQ(ctx.counts().rejected, 1u);
          EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), base_data));
        } else {
          ++accepted;
          EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
        }
      }
  }
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(refused, 0u);
}

TEST(SplitEdge, RefusesAPairOfVerticesThatIsNotAnEdge) {
  Tet_mesh_3 mesh(make_grid({.n = 2}));
  const Analytic_metric_field field(varying_metric);
  Remeshing_context ctx(mesh, field);
  Cavity cavity;
  const Mesh_data before = mesh.to_mesh_data();
  // Vertices 0 = (0, 0, 0) and 2 = (1, 0, 0) are two grid steps apart.
  EXPECT_EQ(split_edge(ctx, cavity, 0, 2), invalid_index);
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

// On a face x = 1 with coordinates that are not dyadic (thirds) and a metric
// that makes the midpoint parameter irrational, the new point keeps x = 1
// exactly; on a ridge (y = 0, z = 1) it keeps both.
TEST(SplitEdge, KeepsTheCoordinatesBothEndsShareExactly) {
  const Grid_options o{.n = 3};
  Tet_mesh_3 mesh(make_grid(o));
  const Analytic_metric_field field(varying_metric);
  Remeshing_context ctx(mesh, field);
  ctx.acceptance().relative = 1e300;
  Cavity cavity;
  auto id = [](int i, int j, int k) { return Index(i + 4 * (j + 4 * k)); };
  // (1, 1/3, 1/3) – (1, 2/3, 2/3): a diagonal of the side x = 1.
  Index v = split_edge(ctx, cavity, id(3, 1, 1), id(3, 2, 2));
  ASSERT_NE(v, invalid_index);
  EXPECT_EQ(mesh.point(v)[0], 1.0);
  EXPECT_NE(mesh.point(v)[1], 0.5);  // not the Euclidean middle: the metric varies
  EXPECT_EQ(mesh.vertex_class(v), Vertex_class::surface);
  // (1/3, 0, 1) – (2/3, 0, 1): on the cube edge y = 0, z = 1.
  v = split_edge(ctx, cavity, id(1, 0, 3), id(2, 0, 3));
  ASSERT_NE(v, invalid_index);
  EXPECT_EQ(mesh.point(v)[1], 0.0);
  EXPECT_EQ(mesh.point(v)[2], 1.0);
  EXPECT_EQ(mesh.vertex_class(v), Vertex_class::ridge);
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  EXPECT_TRUE(on_patch_planes(mesh.to_mesh_data(), o));
}

}  // namespace
