// Google Benchmark micro-benchmarks of the engine's hot pieces:
//   build with -DAR3_BUILD_BENCHMARKS=ON, then  build/benchmark/micro_benchmarks
// Mean-ratio quality, point location in a background mesh, ball and shell,
// and one split, collapse, edge removal and smoothing move on a jittered grid
// (10³ cubes) with the analytic UGAWG linear metric. The operators change the
// mesh, so each of their iterations works on a fresh copy (copy time excluded).
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>
#include <benchmark/benchmark.h>

#include <random>
#include <type_traits>

#include "test_meshes.h"

namespace {
using namespace Anisotropic_remeshing_3;

const Mesh_data& grid() {
  static const Mesh_data g = ar3_test::make_grid({.n = 10, .jitter = 0.2});
  return g;
}
Metric_3 metric(const Vector_3&) { return Metric_3::diagonal(0.05, 0.07, 0.09); }

void BM_mean_ratio_quality(benchmark::State& state) {
  const std::array<Vector_3, 4> p = {Vector_3(0, 0, 0), Vector_3(0.1, 0, 0), Vector_3(0.03, 0.09, 0),
                                     Vector_3(0.04, 0.03, 0.08)};
  const Metric_3 m = Metric_3::diagonal(0.1, 0.1, 0.05);
  const double sd = std::sqrt(m.determinant());
  for (auto _ : state) benchmark::DoNotOptimize(mean_ratio_quality(p, m.tensor(), sd));
}
BENCHMARK(BM_mean_ratio_quality);

void BM_point_location_walk(benchmark::State& state) {
  const Mesh_data& g = grid();
  Point_locator locator(g);
  Interpolation_stats stats;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  std::vector<Vector_3> points(4096);
  for (Vector_3& p : points) p = Vector_3(u(rng), u(rng), u(rng));
  Index hint = 0;
  std::size_t k = 0;
  // Consecutive queries a short step apart, as new points along a work list.
  for (auto _ : state) {
    const Vector_3 p = 0.98 * points[k++ & 4095] + 0.02 * points[(k + 1) & 4095];
    const Point_location where = locator.locate(p, hint, stats);
    hint = where.tet;
    benchmark::DoNotOptimize(where);
  }
}
BENCHMARK(BM_point_location_walk);

void BM_ball(benchmark::State& state) {
  Tet_mesh_3 mesh(grid());
  std::vector<Index> ball;
  Index v = 0;
  for (auto _ : state) {
    mesh.ball(v, ball);
    benchmark::DoNotOptimize(ball.data());
    v = (v + 37) % Index(mesh.vertex_capacity());
  }
}
BENCHMARK(BM_ball);

void BM_shell(benchmark::State& state) {
  Tet_mesh_3 mesh(grid());
  std::vector<Index> shell;
  Index t = 0;
  for (auto _ : state) {
    const auto tv = mesh.tet_vertices(t);
    mesh.shell(tv[0], tv[1], shell, t);
    benchmark::DoNotOptimize(shell.data());
    t = (t + 37) % Index(mesh.tet_capacity());
  }
}
BENCHMARK(BM_shell);

/// Runs `op(ctx, cavity, k)` on a fresh copy of the grid each iteration.
template <class Op>
void on_fresh_mesh(benchmark::State& state, Op op) {
  const Analytic_metric_field field(metric);
  std::size_t k = 0, done = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Tet_mesh_3 mesh(grid());
    Remeshing_context<Tet_mesh_3, std::remove_const_t<decltype(field)>> ctx(mesh, field);
    ctx.acceptance().relative = 1e6;
    Cavity cavity;
    state.ResumeTiming();
    done += op(ctx, cavity, k++);
  }
  state.counters["accepted"] = double(done) / double(std::max<std::size_t>(k, 1));
}

Index interior_tet(const Tet_mesh_3& mesh, std::size_t k) {
  return Index((mesh.tet_capacity() / 2 + 13 * k) % mesh.tet_capacity());
}

void BM_split_edge(benchmark::State& state) {
  on_fresh_mesh(state, [](auto& ctx, Cavity& cavity, std::size_t k) {
    const Index t = interior_tet(ctx.mesh(), k);
    const auto tv = ctx.mesh().tet_vertices(t);
    return split_edge(ctx, cavity, tv[0], tv[1], t) != invalid_index;
  });
}
BENCHMARK(BM_split_edge);

void BM_collapse_edge(benchmark::State& state) {
  on_fresh_mesh(state, [](auto& ctx, Cavity& cavity, std::size_t k) {
    const auto tv = ctx.mesh().tet_vertices(interior_tet(ctx.mesh(), k));
    return collapse_edge(ctx, cavity, tv[0], tv[1]) || collapse_edge(ctx, cavity, tv[1], tv[0]);
  });
}
BENCHMARK(BM_collapse_edge);

void BM_remove_edge(benchmark::State& state) {
  on_fresh_mesh(state, [](auto& ctx, Cavity& cavity, std::size_t k) {
    const Index t = interior_tet(ctx.mesh(), k);
    const auto tv = ctx.mesh().tet_vertices(t);
    return remove_edge(ctx, cavity, tv[0], tv[1], t);
  });
}
BENCHMARK(BM_remove_edge);

void BM_smooth_vertex(benchmark::State& state) {
  on_fresh_mesh(state, [](auto& ctx, Cavity&, std::size_t k) {
    return smooth_vertex(ctx, ctx.mesh().tet_vertices(interior_tet(ctx.mesh(), k))[0]);
  });
}
BENCHMARK(BM_smooth_vertex);

}  // namespace

BENCHMARK_MAIN();
