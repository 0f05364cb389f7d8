// Tests of operators/smooth_vertex.h: every move raises the worst quality of
// the vertex's ball, corners never move, surface vertices stay exactly on
// their plane and ridge vertices on their line, and the mesh stays valid with
// its patches, areas and subdomain volumes; plus the helpers (barycentric
// coordinates, move constraints).
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/smooth_vertex.h>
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

double ball_worst_quality(const Tet_mesh_3& m, const auto& ctx, const std::vector<Index>& ball) {
  double q = 1e300;
  for (Index t : ball) q = std::min(q, ctx.tet_quality(t));
  return q;
}

double mesh_worst_quality(const Tet_mesh_3& m, const auto& ctx) {
  double q = 1e300;
  for (Index t = 0; t < m.tet_capacity(); ++t)
    if (m.is_tet_alive(t)) q = std::min(q, ctx.tet_quality(t));
  return q;
}

/// Coordinates of p that lie on a plane of the grid's boundary or interfaces.
std::vector<int> constrained_coordinates(const Vector_3& p, const Grid_options& o) {
  std::vector<int> axes;
  const auto planes = interface_planes(o);
  for (int k = 0; k < 3; ++k)
    if (p[k] == 0.0 || p[k] == 1.0 || (k == 0 && std::find(planes.begin(), planes.end(), p[0]) != planes.end()))
      axes.push_back(k);
  return axes;
}

struct Smooth_case {
  std::string name;
  Grid_options grid;
  bool discrete_field;  // a Vertex_metric_field (Log-Euclidean) instead of the analytic one
};

/// Test names and messages show the case by its name.
void PrintTo(const Smooth_case& c, std::ostream* os) { *os << c.name; }

class Smooth_every_vertex : public ::testing::TestWithParam<Smooth_case> {};

// Three sweeps of smooth_vertex over every vertex of a moved grid. For each
// call: a corner never moves; a move raises the worst quality of the ball
// strictly (and so never lowers the mesh's worst quality); a surface vertex
// keeps its plane coordinate exactly, a ridge vertex both line coordinates;
// the ball stays positive. At the end the mesh is valid with the same
// patches, areas and subdomain volumes (1e-12) and every patch vertex on its plane.
TEST_P(Smooth_every_vertex, ImprovesTheBallAndKeepsTheBoundary) {
  const Smooth_case c = GetParam();
  const Grid_options o = c.grid;
  Tet_mesh_3 mesh(make_grid(o));
  const Mesh_data before = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(before));
  const Invariants invariants = Invariants::of(before);
  std::vector<Metric_3> vertex_metrics;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) vertex_metrics.push_back(varying_metric(mesh.point(v)));
  const Vertex_metric_field discrete(vertex_metrics);
  const Analytic_metric_field analytic(varying_metric);
  auto run = [&](auto& ctx) {
    std::map<Vertex_class, std::size_t> moves;
    std::vector<Index> ball;
    for (int sweep = 0; sweep < 3; ++sweep)
      for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
        SCOPED_TRACE("sweep " + std::to_string(sweep) + ", vertex " + std::to_string(v));
        const Vector_3 x = mesh.point(v);
        const Vertex_class cls = mesh.vertex_class(v);
        mesh.ball(v, ball);
        const double q_ball = ball_worst_quality(mesh, ctx, ball), q_mesh = mesh_worst_quality(mesh, ctx);
        const bool moved = smooth_vertex(ctx, v);
        const Vector_3 y = mesh.point(v);
        if (cls == Vertex_class::corner) {
          EXPECT_FALSE(moved);
          EXPECT_EQ(y, x);
          continue;
        }
        if (!moved) {
          EXPECT_EQ(y, x);
          continue;
        }
        ++moves[cls];
        EXPECT_NE(y, x);
        EXPECT_GT(ball_worst_quality(mesh, ctx, ball), q_ball);
        EXPECT_GE(mesh_worst_quality(mesh, ctx), q_mesh);
        for (Index t : ball) {
          const auto tv = mesh.tet_vertices(t);
          EXPECT_TRUE(ctx.is_positive(tv));
        }
        const std::vector<int> axes = constrained_coordinates(x, o);
        const std::size_t expected_axes = cls == Vertex_class::surface ? 1 : cls == Vertex_class::ridge ? 2 : 0;
        EXPECT_EQ(axes.size(), expected_axes);
        for (int k : axes) EXPECT_EQ(y[k], x[k]) << "coordinate " << k << " of a class " << int(cls) << " vertex";
      }
    return moves;
  };
  std::map<Vertex_class, std::size_t> moves;
  if (c.discrete_field) {
    Remeshing_context ctx(mesh, discrete);
    moves = run(ctx);
    EXPECT_EQ(ctx.counts().moves,
              moves[Vertex_class::interior] + moves[Vertex_class::surface] + moves[Vertex_class::ridge]);
  } else {
    Remeshing_context ctx(mesh, analytic);
    moves = run(ctx);
    EXPECT_EQ(ctx.counts().moves,
              moves[Vertex_class::interior] + moves[Vertex_class::surface] + moves[Vertex_class::ridge]);
  }
  const Mesh_data after = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(after));
  ASSERT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
  EXPECT_TRUE(on_patch_planes(after, o));
  std::cout << "[ " << c.name << " ] moves: interior " << moves[Vertex_class::interior] << ", surface "
            << moves[Vertex_class::surface] << ", ridge " << moves[Vertex_class::ridge] << "\n";
  EXPECT_GT(moves[Vertex_class::interior], 0u);
  EXPECT_GT(moves[Vertex_class::surface], 0u);
  EXPECT_GT(moves[Vertex_class::ridge], 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Grids, Smooth_every_vertex,
    ::testing::Values(
        Smooth_case{"cube4_moved", {.n = 4, .jitter = 0.3, .seed = 2}, false},
        Smooth_case{"cube4_moved_discrete_field", {.n = 4, .jitter = 0.3, .seed = 3}, true},
        Smooth_case{"box4_two_subdomains_moved", {.n = 4, .subdomains = 2, .jitter = 0.3, .seed = 6}, false},
        Smooth_case{"box6_three_subdomains_moved", {.n = 6, .subdomains = 3, .jitter = 0.25, .seed = 1}, true}),
    [](const auto& info) { return info.param.name; });

TEST(SmoothVertex, NeverMovesACorner) {
  Tet_mesh_3 mesh(make_grid({.n = 2, .jitter = 0.3}));
  const Analytic_metric_field field(varying_metric);
  Remeshing_context ctx(mesh, field);
  std::size_t corners = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.vertex_class(v) == Vertex_class::corner) {
      ++corners;
      const Vector_3 x = mesh.point(v);
      EXPECT_FALSE(smooth_vertex(ctx, v));
      EXPECT_EQ(mesh.point(v), x);
    }
  EXPECT_EQ(corners, 8u);
}

TEST(SmoothVertex, MoveConstraintsKeepAxisCoordinatesExactly) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int axis = 0; axis < 3; ++axis) {
    Move_constraint plane{.dimension = 2, .direction = Vector_3::Unit(axis)};
    Move_constraint line{.dimension = 1, .direction = -Vector_3::Unit(axis)};
    for (int i = 0; i < 100; ++i) {
      const Vector_3 d(u(rng), u(rng), u(rng));
      const Vector_3 in_plane = plane.project(d), along = line.project(d);
      EXPECT_EQ(in_plane[axis], 0.0);
      for (int k = 0; k < 3; ++k) {
        if (k != axis) {
          EXPECT_EQ(along[k], 0.0);
          EXPECT_NEAR(in_plane[k], d[k], 1e-15);
        }
      }
      EXPECT_NEAR(along[axis], d[axis], 1e-15);
    }
  }
  EXPECT_EQ(Move_constraint{.dimension = 0}.project(Vector_3(1, 2, 3)), Vector_3::Zero());
  EXPECT_EQ(Move_constraint{}.project(Vector_3(1, 2, 3)), Vector_3(1, 2, 3));
}

TEST(SmoothVertex, BarycentricCoordinates) {
  const Vector_3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  const auto at_c = barycentric(c, a, b, c, d);
  EXPECT_NEAR(at_c[0], 0.0, 1e-15);
  EXPECT_NEAR(at_c[2], 1.0, 1e-15);
  const auto mid = barycentric((a + b + c + d) / 4, a, b, c, d);
  for (double w : mid) EXPECT_NEAR(w, 0.25, 1e-15);
  const auto outside = barycentric(Vector_3(-1, 0.2, 0.2), a, b, c, d);
  EXPECT_LT(std::min({outside[0], outside[1], outside[2], outside[3]}), 0.0);
}

// optimize_vertex (the end game's move) where smooth_vertex is stuck: after
// smooth_vertex sweeps until nothing moves, the vertices of the worst tets
// still move by the gradient of their ball's worst tet. Each move raises
// its ball's worst quality strictly and keeps boundary coordinates exactly;
// the mesh's worst quality rises, and the mesh stays valid with its patches.
TEST(OptimizeVertex, LiftsTheWorstTetsWhereSmoothingIsStuck) {
  const Grid_options o{.n = 5, .jitter = 0.35, .seed = 4};
  Tet_mesh_3 mesh(make_grid(o));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  const Analytic_metric_field field(varying_metric);
  Remeshing_context ctx(mesh, field);
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool any = false;
    for (Index v = 0; v < mesh.vertex_capacity(); ++v) any |= smooth_vertex(ctx, v);
    if (!any) break;
  }
  const double stuck = mesh_worst_quality(mesh, ctx);
  std::size_t moves = 0;
  std::vector<Index> ball;
  for (int round = 0; round < 5; ++round) {
    std::vector<std::pair<double, Index>> worst;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t)) worst.push_back({ctx.tet_quality(t), t});
    std::sort(worst.begin(), worst.end());
    worst.resize(10);
    for (const auto& [q, t] : worst)
      for (Index v : mesh.tet_vertices(t)) {
        const Vector_3 x = mesh.point(v);
        mesh.ball(v, ball);
        const double q_ball = ball_worst_quality(mesh, ctx, ball);
        const int n = optimize_vertex(ctx, v);
        moves += std::size_t(n);
        if (n == 0) {
          EXPECT_EQ(mesh.point(v), x);
          continue;
        }
        EXPECT_GT(ball_worst_quality(mesh, ctx, ball), q_ball);
        for (int k : constrained_coordinates(x, o)) EXPECT_EQ(mesh.point(v)[k], x[k]);
      }
  }
  const double after = mesh_worst_quality(mesh, ctx);
  std::cout << "[ optimize_vertex ] worst quality " << stuck << " -> " << after << " in " << moves << " moves\n";
  EXPECT_GT(moves, 0u);
  EXPECT_GT(after, stuck + 1e-3);
  const Mesh_data result = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(result));
  EXPECT_TRUE(kept(invariants, result));
  EXPECT_TRUE(on_patch_planes(result, o));
}

}  // namespace
