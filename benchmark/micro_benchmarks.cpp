// Google Benchmark micro-benchmarks of the engine's hot pieces:
//   build with -DAR3_BUILD_BENCHMARKS=ON, then  build/benchmark/micro_benchmarks
// Mean-ratio quality, point location in a background mesh, ball and shell,
// and one split, collapse, edge removal and smoothing move on a jittered grid
// (10³ cubes) with the analytic UGAWG linear metric. The operators change the
// mesh, so each of their iterations works on a fresh copy (copy time excluded).
// With OpenCASCADE (AR3_HAVE_OCCT): a CAD projection onto a face of each kind
// (Cad_model_3::project_on_face), points near the face in a random order and,
// for the B-spline face (the warm-started search), along a walk.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>
#include <benchmark/benchmark.h>

#include <random>
#include <type_traits>

#include "test_meshes.h"

#ifdef AR3_HAVE_OCCT
#include <Anisotropic_remeshing_3/geometry/cad_geometry_3.h>

#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#endif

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

#ifdef AR3_HAVE_OCCT
// One face of each kind: (model, face). From the repository's models where
// they have one (trimmed faces: the trim polygon works), else primitives.
struct Cad_face {
  std::shared_ptr<const Cad_model_3> model;
  int face = 0;
};
Cad_face cad_face(const std::string& kind) {
  static const std::string data = AR3_DATA_DIR;
  static const auto cube_cylinder = std::make_shared<const Cad_model_3>(Cad_model_3::read(data + "/cube-cylinder.step"));
  static const auto cone = std::make_shared<const Cad_model_3>(Cad_model_3::read(data + "/cone-cone.step"));
  static const auto wing = std::make_shared<const Cad_model_3>(Cad_model_3::read(data + "/wing-in-box.step"));
  static const auto sphere = std::make_shared<const Cad_model_3>(BRepPrimAPI_MakeSphere(1.0).Shape(), "sphere");
  static const auto torus = std::make_shared<const Cad_model_3>(BRepPrimAPI_MakeTorus(1.0, 0.3).Shape(), "torus");
  for (const auto& m : {cube_cylinder, cone, wing, sphere, torus})
    for (int f = 1; f <= m->face_count(); ++f) {
      if (m->face_kind(f) != kind) continue;
      // A plane trimmed by a curve, not a rectangle: the one with a circle edge.
      bool curved = false;
      for (int e : m->face_edges(f)) curved = curved || m->edge_kind(e) == "circle";
      if (kind == "plane" && !curved) continue;
      return {m, f};
    }
  throw Error("micro_benchmarks: no " + kind + " face");
}
// 1024 points within 1 % of the model's diagonal of face points, the face's
// (u, v) box widened by 10 % (some outside the trim: the boundary search);
// `walk`: successive points 1 % of the box apart, as the engine projects.
std::vector<Vector_3> cad_points(const Cad_face& c, bool walk) {
  std::mt19937 rng(5);
  const auto b = c.model->face_uv_bounds(c.face);
  const double du = b[1] - b[0], dv = b[3] - b[2];
  std::uniform_real_distribution<double> unit(0.0, 1.0), off(-1.0, 1.0);
  std::vector<Vector_3> p;
  double u = b[0] + 0.5 * du, v = b[2] + 0.5 * dv;
  for (int k = 0; k < 1024; ++k) {
    if (walk) {
      u = std::clamp(u + 0.01 * du * off(rng), b[0] - 0.1 * du, b[1] + 0.1 * du);
      v = std::clamp(v + 0.01 * dv * off(rng), b[2] - 0.1 * dv, b[3] + 0.1 * dv);
    } else {
      u = b[0] - 0.1 * du + 1.2 * du * unit(rng), v = b[2] - 0.1 * dv + 1.2 * dv * unit(rng);
    }
    p.push_back(c.model->face_point(c.face, u, v) + 0.01 * c.model->diagonal() * Vector_3(off(rng), off(rng), off(rng)));
  }
  return p;
}
void BM_cad_project_on_face(benchmark::State& state, const std::string& kind, bool walk) {
  const Cad_face c = cad_face(kind);
  const std::vector<Vector_3> p = cad_points(c, walk);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.model->project_on_face(c.face, p[k++ % p.size()]));
}
BENCHMARK_CAPTURE(BM_cad_project_on_face, plane, std::string("plane"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, cylinder, std::string("cylinder"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, cone, std::string("cone"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, sphere, std::string("sphere"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, torus, std::string("torus"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, bspline, std::string("bspline"), false);
BENCHMARK_CAPTURE(BM_cad_project_on_face, bspline_walk, std::string("bspline"), true);

// The closed-form projection onto a line and a circle edge.
void BM_cad_project_on_edge(benchmark::State& state, const std::string& kind) {
  const Cad_face c = cad_face("plane");
  int edge = 0;
  for (int e : c.model->face_edges(c.face))
    if (c.model->edge_kind(e) == kind) edge = e;
  if (edge == 0) throw Error("micro_benchmarks: no " + kind + " edge");
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> off(-1.0, 1.0);
  std::vector<Vector_3> p;
  const Vector_3 a = c.model->vertex_point(c.model->edge_vertices(edge)[0]);
  for (int k = 0; k < 1024; ++k) p.push_back(a + 0.2 * c.model->diagonal() * Vector_3(off(rng), off(rng), off(rng)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.model->project_on_edge(edge, p[k++ % p.size()]));
}
BENCHMARK_CAPTURE(BM_cad_project_on_edge, line, std::string("line"));
BENCHMARK_CAPTURE(BM_cad_project_on_edge, circle, std::string("circle"));
#endif

}  // namespace

BENCHMARK_MAIN();
