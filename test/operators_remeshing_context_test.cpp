// Remeshing_context's per-tet quality cache (tet_quality on a Tet_mesh_3,
// which stamps its changes): after any sequence of operations it gives what
// recomputation gives, bit for bit.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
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

}  // namespace remeshing_context_test
