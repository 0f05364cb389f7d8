// Remeshing_context's per-tet quality cache (tet_quality on a Tet_mesh_3,
// which stamps its changes): after any sequence of operations it gives what
// recomputation gives, bit for bit. Its location cache (interpolate_near):
// each new or moved vertex keeps the background cell that holds it.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/collapse_edge.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/smooth_vertex.h>
#include <Anisotropic_remeshing_3/operators/split_edge.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace remeshing_context_test {

using namespace ar3_test;

using Field = Analytic_metric_field<Metric_3 (*)(const Vector_3&)>;

/// Every live tet: the cached quality equals the recomputed one.
template <class Context>
::testing::AssertionResult cache_agrees(const Context& ctx, const Tet_mesh_3& mesh, std::size_t& tets) {
  tets = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    ++tets;
    const double cached = ctx.tet_quality(t), fresh = ctx.quality(mesh.tet_vertices(t));
    if (cached != fresh)
      return ::testing::AssertionFailure() << "tet " << t << ": cached " << cached << ", recomputed " << fresh;
  }
  return ::testing::AssertionSuccess();
}

// Random splits, collapses, edge removals, face swaps, smoothing moves, bare
// point moves, metric changes and renumberings, the cache read between every
// two (so most reads are hits and every kind of change must invalidate).
TEST(QualityCache, AgreesWithRecomputationAfterRandomOperations) {
  Tet_mesh_3 mesh(make_grid({.n = 4, .jitter = 0.3, .seed = 5}));
  const Field field(&varying_metric);
  Remeshing_context ctx(mesh, field);
  ctx.acceptance().relative = 1e6;  // let most operations through: the cache must follow many changes
  const Collapse_options any_length{.max_new_length = 1e300};
  Cavity cavity;
  std::mt19937 rng(11);
  std::size_t tets = 0;
  ASSERT_TRUE(cache_agrees(ctx, mesh, tets));
  std::array<std::size_t, 8> done{};
  auto random_tet = [&] {
    std::uniform_int_distribution<Index> pick(0, Index(mesh.tet_capacity() - 1));
    for (;;) {
      const Index t = pick(rng);
      if (mesh.is_tet_alive(t)) return t;
    }
  };
  for (int step = 0; step < 400; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const Index t = random_tet();
    const auto tv = mesh.tet_vertices(t);
    const int e = int(rng() % 6), kind = int(rng() % 8);
    const Index a = tv[tet_edge_vertices[e][0]], b = tv[tet_edge_vertices[e][1]];
    bool changed = false;
    switch (kind) {
      case 0: changed = split_edge(ctx, cavity, a, b, t) != invalid_index; break;
      case 1: changed = collapse_edge(ctx, cavity, a, b, any_length) || collapse_edge(ctx, cavity, b, a, any_length); break;
      case 2: changed = remove_edge(ctx, cavity, a, b, t); break;
      case 3: changed = swap_face(ctx, cavity, t, int(rng() % 4)); break;
      case 4: changed = smooth_vertex(ctx, a); break;
      case 5:  // a move the context does not see: only the mesh's stamp tells
        if (mesh.vertex_class(a) == Vertex_class::interior) {
          mesh.set_point(a, Vector_3(mesh.point(a) + Vector_3(1e-3, -2e-3, 1e-3)));
          changed = true;
        }
        break;
      case 6:  // a new metric at a vertex, the points unchanged
        ctx.set_metric(a, ctx.metric(a).scaled(1.5));
        changed = true;
        break;
      case 7:
        if (step % 5 == 0) {  // a renumbering (rarely: it empties the cache)
          ctx.renumber(mesh.compact());
          changed = true;
        }
        break;
    }
    done[kind] += changed;
    ASSERT_TRUE(cache_agrees(ctx, mesh, tets));
  }
  // Every kind of change happened (the random choices above reach them all).
  for (int k = 0; k < 8; ++k) EXPECT_GT(done[k], 0u) << "operation kind " << k;
  EXPECT_GT(tets, 100u);
}

// The location cache: splits and moves on a mesh whose metric is a
// background mesh's (another jittered grid). Each new or moved vertex keeps
// the background tet that holds its point (also through a renumbering), and
// its metric is the field's at that point, as located from scratch.
TEST(LocationCache, NewAndMovedVerticesKeepTheBackgroundTetThatHoldsThem) {
  Mesh_data bg = make_grid({.n = 5, .jitter = 0.3, .seed = 3});
  std::vector<Metric_3> bg_metrics;
  for (const auto& x : bg.points) bg_metrics.push_back(varying_metric(Vector_3(x[0], x[1], x[2])));
  const Background_metric_field field(bg, bg_metrics);
  Tet_mesh_3 mesh(make_grid({.n = 4, .jitter = 0.3, .seed = 5}));
  Remeshing_context ctx(mesh, field);
  ctx.acceptance().relative = 1e6;
  Cavity cavity;
  std::mt19937 rng(7);
  auto holds = [&](Index cell, const Vector_3& p) {
    if (cell >= bg.tetrahedra.size()) return false;
    Eigen::Matrix3d a;
    const auto& t = bg.tetrahedra[cell];
    const Vector_3 x0(bg.points[t[0]][0], bg.points[t[0]][1], bg.points[t[0]][2]);
    for (int k = 0; k < 3; ++k) {
      const auto& y = bg.points[t[k + 1]];
      a.col(k) = Vector_3(y[0], y[1], y[2]) - x0;
    }
    const Vector_3 l = a.partialPivLu().solve(p - x0);
    return l.minCoeff() >= -1e-9 && l.sum() <= 1.0 + 1e-9;
  };
  std::size_t checked = 0;
  for (int step = 0; step < 300; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    std::uniform_int_distribution<Index> pick(0, Index(mesh.tet_capacity() - 1));
    Index t = pick(rng);
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    const int e = int(rng() % 6);
    Index v = invalid_index;
    if (rng() % 2) {
      v = split_edge(ctx, cavity, tv[tet_edge_vertices[e][0]], tv[tet_edge_vertices[e][1]], t);
    } else if (const Index a = tv[tet_edge_vertices[e][0]]; smooth_vertex(ctx, a)) {
      v = a;
    }
    if (step % 50 == 49) {
      const std::vector<Index> old_to_new = mesh.compact();
      ctx.renumber(old_to_new);
      if (v != invalid_index) v = old_to_new[v];
    }
    if (v == invalid_index || mesh.vertex_class(v) != Vertex_class::interior) continue;
    ASSERT_TRUE(holds(ctx.located_cell(v), mesh.point(v))) << "vertex " << v << ", cell " << ctx.located_cell(v);
    Location_hint fresh;
    EXPECT_EQ(ctx.metric(v).tensor(), field.metric(mesh.point(v), fresh).tensor());
    ++checked;
  }
  EXPECT_GT(checked, 50u);
}

}  // namespace remeshing_context_test
