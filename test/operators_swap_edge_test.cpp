// Tests of operators/swap_edge.h: edge removal n → 2n − 4 on explicit shells
// of n = 3..8 tets (counts, validity, boundary), the choice of the best
// triangulation of the ring against brute-force enumeration of all of them
// (n = 4..7, perturbed rings, anisotropic metrics), the 2 → 3 face swap, and
// every swap on moved grids, checked against the validity oracle; the swap
// of a boundary edge on a plane and a sphere, the removal of a boundary cap,
// and their refusals.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

using Field_function = std::function<Metric_3(const Vector_3&)>;
using Field = Analytic_metric_field<Field_function>;

/// A constant metric with sizes in [0.5, 2] along a random frame.
Metric_3 random_constant_metric(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.5, 2.0), angle(0.0, 2.0 * std::numbers::pi);
  const Matrix_3 R =
      (Eigen::AngleAxisd(angle(rng), Vector_3::UnitZ()) * Eigen::AngleAxisd(angle(rng), Vector_3::UnitX()) *
       Eigen::AngleAxisd(angle(rng), Vector_3::UnitZ()))
          .toRotationMatrix();
  return Metric_3::from_sizes(R, Vector_3(size(rng), size(rng), size(rng)));
}

/// All triangulations of the convex polygon 0..n−1, as lists of triangles (i < k < j).
using Triangulation = std::vector<std::array<int, 3>>;
std::vector<Triangulation> triangulations(int i, int j) {
  if (j <= i + 1) return {Triangulation{}};
  std::vector<Triangulation> all;
  for (int k = i + 1; k < j; ++k)
    for (const Triangulation& left : triangulations(i, k))
      for (const Triangulation& right : triangulations(k, j)) {
        Triangulation t = left;
        t.insert(t.end(), right.begin(), right.end());
        t.push_back({i, k, j});
        all.push_back(std::move(t));
      }
  return all;
}

/// UGAWG quality (metric of largest determinant among the corners), the
/// measure the operators optimise, computed here from the field.
double quality(const Tet_mesh_3& m, const Field& f, const std::array<Index, 4>& v) {
  std::array<Vector_3, 4> p;
  std::array<Metric_3, 4> ms;
  for (int i = 0; i < 4; ++i) p[i] = m.point(v[i]), ms[i] = f(p[i]);
  return ugawg_quality(p, ms);
}

double worst_quality(const Tet_mesh_3& m, const Field& f) {
  double q = 1e300;
  for (Index t = 0; t < m.tet_capacity(); ++t)
    if (m.is_tet_alive(t)) q = std::min(q, quality(m, f, m.tet_vertices(t)));
  return q;
}

/// Brute force: the best worst quality over every triangulation of the ring
/// of the shell made by make_shell (a = 0 below, b = 1 above, ring 2..n+1
/// counterclockwise seen from b): triangle (i, k, j) gives tets
/// (a, r_i, r_k, r_j) and (b, r_i, r_j, r_k).
double brute_force_best(const Tet_mesh_3& m, const Field& f, int n, std::size_t* count = nullptr) {
  double best = -1e300;
  const auto all = triangulations(0, n - 1);
  if (count) *count = all.size();
  for (const Triangulation& tr : all) {
    double worst = 1e300;
    for (const auto& [i, k, j] : tr) {
      worst = std::min(worst, quality(m, f, {0, Index(2 + i), Index(2 + k), Index(2 + j)}));
      worst = std::min(worst, quality(m, f, {1, Index(2 + i), Index(2 + j), Index(2 + k)}));
    }
    best = std::max(best, worst);
  }
  return best;
}

std::size_t catalan(int k) {
  std::size_t c = 1;
  for (int i = 0; i < k; ++i) c = c * 2 * (2 * i + 1) / (i + 2);
  return c;
}

// For each n = 3..8 the first apex height (from a list) for which removing the
// axis improves the worst quality: n tets become 2n − 4, the vertices stay,
// the mesh is valid, its boundary triangles and volume unchanged, and the
// result is the brute-force best.
TEST(RemoveEdge, TurnsAShellOfNTetsInto2NMinus4) {
  const Field field([](const Vector_3&) { return Metric_3(); });
  for (int n = 3; n <= 8; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    bool done = false;
    for (double h : {0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0}) {
      Tet_mesh_3 mesh(make_shell(n, h));
      const Mesh_data before = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(before));
      const double q_old = worst_quality(mesh, field), best = brute_force_best(mesh, field, n);
      if (!(best > q_old * (1 + 1e-9))) continue;
      Remeshing_context ctx(mesh, field);
      Cavity cavity;
      std::vector<Index> ring;
      ASSERT_TRUE(ordered_ring(
          mesh,
          [&] {
            std::vector<Index> s;
            mesh.shell(0, 1, s);
            return s;
          }(),
          0, 1, ring));
      EXPECT_EQ(ring.size(), std::size_t(n));
      ASSERT_TRUE(remove_edge(ctx, cavity, 0, 1)) << "h = " << h;
      EXPECT_EQ(ctx.counts().edge_swaps, 1u);
      EXPECT_EQ(mesh.number_of_tets(), std::size_t(2 * n - 4));
      EXPECT_EQ(mesh.number_of_vertices(), std::size_t(n + 2));
      const Mesh_data after = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(after));
      ASSERT_TRUE(consistent(mesh));
      EXPECT_TRUE(kept(Invariants::of(before), after));
      std::vector<Index> shell;
      mesh.shell(0, 1, shell);
      EXPECT_TRUE(shell.empty()) << "the edge is gone";
      EXPECT_NEAR(worst_quality(mesh, field), best, 1e-12);
      done = true;
      break;
    }
    EXPECT_TRUE(done) << "no height made the removal worth it";
  }
}

// The chosen triangulation is the best one: for n = 4..7, random perturbed
// rings and random anisotropic metrics (constant, or varying in space), the
// worst quality after the removal equals the brute-force max-min over all
// Catalan(n − 2) triangulations; when that does not beat the shell's worst
// quality the removal is refused and the mesh untouched.
TEST(RemoveEdge, ChoosesTheBestTriangulationOfTheRing) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> height(0.3, 1.8);
  std::size_t applied = 0, refused = 0;
  for (int n = 4; n <= 7; ++n)
    for (int trial = 0; trial < 40; ++trial) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", trial " + std::to_string(trial));
      const Metric_3 m = random_constant_metric(rng);
      const Field field = trial % 4 == 3 ? Field(varying_metric) : Field([m](const Vector_3&) { return m; });
      Tet_mesh_3 mesh(make_shell(n, height(rng), 0.3, unsigned(1000 * n + trial)));
      const Mesh_data before = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(before));
      const double q_old = worst_quality(mesh, field);
      std::size_t count = 0;
      const double best = brute_force_best(mesh, field, n, &count);
      EXPECT_EQ(count, catalan(n - 2));
      Remeshing_context ctx(mesh, field);
      Cavity cavity;
      const bool done = remove_edge(ctx, cavity, 0, 1);
      if (std::abs(best - q_old) < 1e-12) continue;  // a tie: either answer is right
      ASSERT_EQ(done, best > q_old) << "best " << best << ", shell " << q_old;
      if (!done) {
        ++refused;
        EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
        continue;
      }
      ++applied;
      EXPECT_EQ(mesh.number_of_tets(), std::size_t(2 * n - 4));
      ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
      ASSERT_TRUE(consistent(mesh));
      EXPECT_TRUE(kept(Invariants::of(before), mesh.to_mesh_data()));
      EXPECT_NEAR(worst_quality(mesh, field), best, 1e-12 * std::abs(best));
    }
  std::cout << "edge removals matching brute force: " << applied << " applied, " << refused << " refused\n";
  EXPECT_GT(applied, 40u);
  EXPECT_GT(refused, 0u);
}

// best_ring_triangulation with a floor (the shell's worst quality, as
// remove_edge passes it) skips apexes that cannot beat it: whenever the best
// triangulation beats the floor, its value and every split on the way to it
// are those of the full dynamic programme; otherwise the value is at most the
// floor. Random rings (n = 3..12), random metrics, floors around the optimum.
TEST(RemoveEdge, RingTriangulationWithAFloorMatchesTheFullOne) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> height(0.3, 1.8), factor(0.5, 1.2);
  std::size_t above = 0, below = 0;
  for (int n = 3; n <= max_swap_ring; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", trial " + std::to_string(trial));
      const Metric_3 m = random_constant_metric(rng);
      const Field field = trial % 3 == 2 ? Field(varying_metric) : Field([m](const Vector_3&) { return m; });
      Tet_mesh_3 mesh(make_shell(n, height(rng), 0.3, unsigned(500 * n + trial)));
      Remeshing_context ctx(mesh, field);
      std::vector<Index> shell, ring;
      mesh.shell(0, 1, shell);
      ASSERT_TRUE(ordered_ring(mesh, shell, 0, 1, ring));
      Ring_triangulation full, floored;
      best_ring_triangulation(ctx, 0, 1, ring, full);
      const double floor = full.best[0][n - 1] * factor(rng);
      best_ring_triangulation(ctx, 0, 1, ring, floored, floor);
      if (full.best[0][n - 1] > floor) {
        ++above;
        ASSERT_EQ(floored.best[0][n - 1], full.best[0][n - 1]);
        // The splits on the chosen triangulation's tree agree.
        std::function<void(int, int)> same = [&](int i, int j) {
          if (j <= i + 1) return;
          ASSERT_EQ(floored.split[i][j], full.split[i][j]) << i << ", " << j;
          ASSERT_EQ(floored.best[i][j], full.best[i][j]) << i << ", " << j;
          same(i, full.split[i][j]), same(full.split[i][j], j);
        };
        same(0, n - 1);
      } else {
        ++below;
        EXPECT_LE(floored.best[0][n - 1], floor);
      }
    }
  EXPECT_GT(above, 60u);
  EXPECT_GT(below, 20u);
}

TEST(RemoveEdge, RefusesBoundaryEdges) {
  Tet_mesh_3 mesh(make_grid({.n = 2}));
  const Field field([](const Vector_3&) { return Metric_3::isotropic(0.5); });
  Remeshing_context ctx(mesh, field);
  Cavity cavity;
  const Mesh_data before = mesh.to_mesh_data();
  std::vector<Index> shell, ring;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    if (!is_boundary_edge(mesh, a, b)) continue;
    mesh.shell(a, b, shell);
    EXPECT_FALSE(ordered_ring(mesh, shell, a, b, ring));
    EXPECT_FALSE(remove_edge(ctx, cavity, a, b));
  }
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

/// Two tets on the triangle (a, b, c) of the plane z = 0 (circumradius 1),
/// apexes x = (0, 0, −h1) and y = offset + (0, 0, h2).
Mesh_data make_pair(double h1, double h2, Vector_3 offset = Vector_3::Zero()) {
  Mesh_data d;
  for (int i = 0; i < 3; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 3;
    d.points.push_back({std::cos(t), std::sin(t), 0.0});
  }
  d.points.push_back({0.0, 0.0, -h1});
  d.points.push_back({offset[0], offset[1], offset[2] + h2});
  d.tetrahedra = {{3, 0, 2, 1}, {4, 0, 1, 2}};
  for (auto& tv : d.tetrahedra)
    if (det6(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]) < 0) std::swap(tv[2], tv[3]);
  d.tetrahedron_refs = {1, 1};
  d.point_refs.assign(5, 0);
  return d;
}

// 2 → 3: two tets across a face become three around the edge x–y, when the
// worst quality improves; +1 tet, valid, boundary and volume unchanged.
// When it does not improve, or when x–y misses the triangle (a new tet would
// be inverted), the swap is refused and the mesh untouched.
TEST(SwapFace, TurnsTwoTetsIntoThreeWhenBetter) {
  const Field field([](const Vector_3&) { return Metric_3(); });
  std::size_t applied = 0, refused = 0;
  for (double h : {0.2, 0.4, 0.8, 1.2, 2.0, 3.0})
    for (const Vector_3& offset : {Vector_3(0, 0, 0), Vector_3(0.2, -0.1, 0), Vector_3(1.5, 0.3, 0)}) {
      SCOPED_TRACE("h = " + std::to_string(h) + ", offset " + std::to_string(offset[0]));
      Tet_mesh_3 mesh(make_pair(h, 0.9 * h, offset));
      const Mesh_data before = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(before));
      const double q_old = worst_quality(mesh, field);
      // The three tets around x–y, computed here.
      const bool pierces = offset.norm() < 0.5;  // x–y meets the inside of abc
      double q_new = 1e300;
      for (int e = 0; e < 3; ++e) {
        std::array<Index, 4> t = {3, 4, Index(e), Index((e + 1) % 3)};
        if (det6(mesh.to_mesh_data().points[t[0]], mesh.to_mesh_data().points[t[1]], mesh.to_mesh_data().points[t[2]],
                 mesh.to_mesh_data().points[t[3]]) < 0)
          std::swap(t[0], t[1]);
        q_new = std::min(q_new, quality(mesh, field, t));
      }
      Remeshing_context ctx(mesh, field);
      ctx.acceptance().relative = 1e300;
      Cavity cavity;
      // The face shared by tets 0 and 1 is the face of tet 0 opposite vertex x = 3.
      const int i = mesh.local_index(0, 3);
      ASSERT_EQ(mesh.neighbor(0, i), 1u);
      const bool done = swap_face(ctx, cavity, 0, i);
      if (!pierces) {
        EXPECT_FALSE(done) << "a new tet would be inverted";
      } else if (std::abs(q_new - q_old) > 1e-12) {
        EXPECT_EQ(done, q_new > q_old) << "q_old " << q_old << ", q_new " << q_new;
      }
      if (!done) {
        ++refused;
        EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
        continue;
      }
      ++applied;
      EXPECT_EQ(ctx.counts().face_swaps, 1u);
      EXPECT_EQ(mesh.number_of_tets(), 3u);
      const Mesh_data after = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(after));
      ASSERT_TRUE(consistent(mesh));
      EXPECT_TRUE(kept(Invariants::of(before), after));
      EXPECT_NEAR(worst_quality(mesh, field), q_new, 1e-12);
    }
  EXPECT_GT(applied, 0u);
  EXPECT_GT(refused, 0u);
}

// Every interior face, then every interior edge of moved grids, in an
// anisotropic field that makes the grid tets poor: each applied swap keeps the mesh valid,
// the patches, areas and volumes, changes the tet count by n − 4 (edge
// removal of an n-shell) or +1 (2 → 3), and raises the worst quality of the
// cavity strictly.
TEST(Swaps, EveryAppliedSwapKeepsTheMeshValidAndImproves) {
  for (const Grid_options& o : {Grid_options{.n = 3, .jitter = 0.25, .seed = 4},
                                Grid_options{.n = 4, .subdomains = 2, .jitter = 0.2, .seed = 8}}) {
    Tet_mesh_3 mesh(make_grid(o));
    const Field field(varying_metric);
    Remeshing_context ctx(mesh, field);
    Cavity cavity;
    const Invariants invariants = Invariants::of(mesh.to_mesh_data());
    std::size_t edge_swaps = 0, face_swaps = 0;
    // Face swaps.
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      for (int i = 0; i < 4; ++i) {
        if (!mesh.is_tet_alive(t)) break;
        const Index u = mesh.neighbor(t, i);
        if (u == invalid_index) continue;
        const double q_old = std::min(ctx.tet_quality(t), ctx.tet_quality(u));
        const std::size_t tets = mesh.number_of_tets();
        if (!swap_face(ctx, cavity, t, i)) continue;
        ++face_swaps;
        EXPECT_EQ(mesh.number_of_tets(), tets + 1);
        double q_new = 1e300;
        for (Index c : cavity.created()) q_new = std::min(q_new, ctx.tet_quality(c));
        EXPECT_GT(q_new, q_old);
        ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
        ASSERT_TRUE(consistent(mesh));
      }
    // Edge removals.
    for (const auto& [a, b] : mesh_edges(mesh)) {
      if (!mesh.is_vertex_alive(a)) continue;
      std::vector<Index> shell;
      mesh.shell(a, b, shell);
      if (shell.empty()) continue;  // removed by an earlier swap
      double q_old = 1e300;
      for (Index t : shell) q_old = std::min(q_old, ctx.tet_quality(t));
      const std::size_t tets = mesh.number_of_tets();
      if (!remove_edge(ctx, cavity, a, b)) continue;
      ++edge_swaps;
      EXPECT_EQ(mesh.number_of_tets() + shell.size(), tets + 2 * shell.size() - 4);
      double q_new = 1e300;
      for (Index t : cavity.created()) q_new = std::min(q_new, ctx.tet_quality(t));
      EXPECT_GT(q_new, q_old);
      ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
      ASSERT_TRUE(consistent(mesh));
    }
    const Mesh_data after = mesh.to_mesh_data();
    EXPECT_TRUE(kept(invariants, after));
    EXPECT_TRUE(on_patch_planes(after, o));
    std::cout << "grid n = " << o.n << ": " << edge_swaps << " edge removals, " << face_swaps << " face swaps\n";
    EXPECT_GT(edge_swaps, 0u);
    EXPECT_GT(face_swaps, 0u);
  }
}

}  // namespace

namespace boundary_swap {

/// Two tets (a, b, r0, p) and (a, b, r1, p) on the boundary edge a–b: the
/// quad a r0 b r1 (long diagonal a–b, along x) is on the surface z = f(x, y)
/// as patch 1, the four side faces to the apex p below are patches 2..5.
Mesh_data make_quad(const std::function<double(double, double)>& f, double s = 0.2) {
  Mesh_data d;
  auto point = [&](double x, double y) { d.points.push_back({x, y, f(x, y)}); };
  point(-1.5 * s, 0), point(1.5 * s, 0), point(0, -0.5 * s), point(0, 0.5 * s);  // a b r0 r1
  d.points.push_back({0.0, 0.0, -0.8 * s});                                        // p
  d.tetrahedra = {{0, 1, 2, 4}, {0, 1, 3, 4}};
  for (auto& tv : d.tetrahedra)
    if (det6(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]) < 0) std::swap(tv[2], tv[3]);
  d.tetrahedron_refs = {1, 1};
  d.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}};
  d.triangle_refs = {1, 1, 2, 3, 4, 5};
  d.point_refs.assign(5, 0);
  return d;
}

/// The patch-1 triangles of a mesh, each as a sorted vertex triple.
std::set<std::array<Index, 3>> patch_triangles(const Mesh_data& d, int patch) {
  std::set<std::array<Index, 3>> s;
  for (std::size_t i = 0; i < d.triangles.size(); ++i)
    if (d.triangle_refs[i] == patch) {
      std::array<Index, 3> t = d.triangles[i];
      std::sort(t.begin(), t.end());
      s.insert(t);
    }
  return s;
}

double volume(const Mesh_data& d) {
  double v = 0.0;
  for (const auto& tv : d.tetrahedra) v += det6(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]) / 6;
  return v;
}

const Field identity([](const Vector_3&) { return Metric_3(); });

}  // namespace boundary_swap

// On a plane (the four points exactly coplanar): the long diagonal a–b of the
// patch becomes r0–r1; two tets stay two, better; the mesh is valid, the
// patch keeps its id and area, the side patches and the volume are unchanged.
TEST(SwapBoundaryEdge, SwapsTheDiagonalOfAPlanarPatch) {
  using namespace boundary_swap;
  Tet_mesh_3 mesh(make_quad([](double, double) { return 0.0; }));
  const Mesh_data before = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(before));
  const double q_old = worst_quality(mesh, identity);
  Remeshing_context ctx(mesh, identity);
  Cavity cavity;
  ASSERT_TRUE(swap_boundary_edge(ctx, cavity, 0, 1));
  EXPECT_EQ(ctx.counts().edge_swaps, 1u);
  EXPECT_EQ(mesh.number_of_tets(), 2u);
  const Mesh_data after = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(after));
  ASSERT_TRUE(consistent(mesh));
  EXPECT_GT(worst_quality(mesh, identity), q_old);
  EXPECT_EQ(patch_triangles(after, 1), (std::set<std::array<Index, 3>>{{0, 2, 3}, {1, 2, 3}}));
  for (int side = 2; side <= 5; ++side) EXPECT_EQ(patch_triangles(after, side), patch_triangles(before, side));
  EXPECT_NEAR(volume(after), volume(before), 1e-15);
  std::vector<Index> shell;
  mesh.shell(0, 1, shell);
  EXPECT_TRUE(shell.empty()) << "the edge is gone";
}

// Refused, the mesh untouched: on a ridge (the two triangles in different
// patches), under keep_boundary, when a new normal turns by more than 45°,
// on a curved patch without a surface to compare against, and on a cylinder
// along a–b, where a–b lies on the surface and r0–r1 would cut below it.
TEST(SwapBoundaryEdge, RefusesRidgesKeptBoundariesTurnsAndEdgesOffTheSurface) {
  using namespace boundary_swap;
  Cavity cavity;
  auto untouched = [&](Tet_mesh_3& mesh, const Mesh_data& before, const char* why) {
    SCOPED_TRACE(why);
    Remeshing_context ctx(mesh, identity);
    EXPECT_FALSE(swap_boundary_edge(ctx, cavity, 0, 1));
    EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
  };
  {
    Mesh_data d = make_quad([](double, double) { return 0.0; });
    d.triangle_refs[1] = 6;  // (a, b, r1) in another patch: a–b is a ridge
    Tet_mesh_3 mesh(d);
    untouched(mesh, mesh.to_mesh_data(), "ridge");
  }
  {
    Tet_mesh_3 mesh(make_quad([](double, double) { return 0.0; }));
    const Mesh_data before = mesh.to_mesh_data();
    Remeshing_context ctx(mesh, identity);
    ctx.set_keep_boundary(true);
    EXPECT_FALSE(swap_boundary_edge(ctx, cavity, 0, 1));
    EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
  }
  {
    // r1 high above: the new triangles' normals turn by more than 45°
    // (the new faces through r0–r1 lean towards r1).
    Tet_mesh_3 mesh(make_quad([](double x, double y) { return y > 0 && x == 0 ? 0.3 : 0.0; }));
    untouched(mesh, mesh.to_mesh_data(), "normal turn");
  }
  {
    // A dome without a surface to compare against.
    Tet_mesh_3 mesh(make_quad([](double x, double y) { return -0.2 * (x * x + y * y); }));
    untouched(mesh, mesh.to_mesh_data(), "curved, no surface");
  }
  {
    const double R = 1.0;
    Analytic_geometry_3 g;
    g.assign(1, Analytic_surface_3::cylinder(Vector_3(0, 0, -R), Vector_3(1, 0, 0), R));
    const Boundary_projector proj(g);
    Tet_mesh_3 mesh(make_quad([&](double, double y) { return std::sqrt(R * R - y * y) - R; }));
    const Mesh_data before = mesh.to_mesh_data();
    Remeshing_context ctx(mesh, identity);
    ctx.set_geometry(&proj);
    EXPECT_FALSE(swap_boundary_edge(ctx, cavity, 0, 1));
    EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
  }
}

// On a sphere the short chord r0–r1 is closer to the surface than a–b: the
// swap is made, the mesh valid, the new boundary triangles in patch 1, and
// the volume changes by exactly the tet (a, b, r0, r1) between the old and
// new surface triangles.
TEST(SwapBoundaryEdge, SwapsOnASphereWhenTheNewEdgeIsCloser) {
  using namespace boundary_swap;
  const double R = 1.0;
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::sphere(Vector_3(0, 0, -R), R));
  const Boundary_projector proj(g);
  Tet_mesh_3 mesh(make_quad([&](double x, double y) { return std::sqrt(R * R - x * x - y * y) - R; }));
  const Mesh_data before = mesh.to_mesh_data();
  Remeshing_context ctx(mesh, identity);
  ctx.set_geometry(&proj);
  Cavity cavity;
  ASSERT_TRUE(swap_boundary_edge(ctx, cavity, 0, 1));
  const Mesh_data after = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(after));
  ASSERT_TRUE(consistent(mesh));
  EXPECT_EQ(patch_triangles(after, 1), (std::set<std::array<Index, 3>>{{0, 2, 3}, {1, 2, 3}}));
  const auto& P = before.points;
  const double t = std::abs(det6(P[0], P[1], P[2], P[3])) / 6;
  EXPECT_GT(t, 0.0);
  EXPECT_NEAR(std::abs(volume(after) - volume(before)), t, 1e-15);
}

// A cap: one tet (a, b, r0, r1) whose faces (a, b, r0) and (a, b, r1) are on
// patch 1, a–b at height h above the plane z = 0 of the patch and r0, r1 on
// it, resting on two tets to an apex below. The boundary swap of a–b removes
// the cap: its faces (a, r0, r1) and (b, r0, r1) become patch-1 triangles of
// the tets below, the volume drops by the cap's, the mesh is valid. Without a
// surface to compare against, or when the cap is the whole mesh, it stays.
TEST(SwapBoundaryEdge, RemovesACapWhoseEdgeIsOffTheSurface) {
  using namespace boundary_swap;
  const double h = 0.01;
  Mesh_data d;
  d.points = {{-0.3, 0, h}, {0.3, 0, h}, {0, -0.1, 0}, {0, 0.1, 0}, {0, 0, -0.16}};
  d.tetrahedra = {{0, 1, 2, 3}, {0, 2, 3, 4}, {1, 2, 3, 4}};
  for (auto& tv : d.tetrahedra)
    if (det6(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]) < 0) std::swap(tv[2], tv[3]);
  d.tetrahedron_refs = {1, 1, 1};
  d.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 4}, {0, 3, 4}, {1, 2, 4}, {1, 3, 4}};
  d.triangle_refs = {1, 1, 2, 3, 4, 5};
  d.point_refs.assign(5, 0);
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::plane(Vector_3(0, 0, 0), Vector_3(0, 0, 1)));
  const Boundary_projector proj(g);
  Cavity cavity;
  {
    Tet_mesh_3 mesh(d);
    const Mesh_data before = mesh.to_mesh_data();
    ASSERT_TRUE(valid_by_oracle(before));
    Remeshing_context ctx(mesh, identity);
    EXPECT_FALSE(swap_boundary_edge(ctx, cavity, 0, 1)) << "no surface";
    EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
    ctx.set_geometry(&proj);
    ASSERT_TRUE(swap_boundary_edge(ctx, cavity, 0, 1));
    EXPECT_EQ(ctx.counts().edge_swaps, 1u);
    EXPECT_EQ(mesh.number_of_tets(), 2u);
    const Mesh_data after = mesh.to_mesh_data();
    ASSERT_TRUE(valid_by_oracle(after));
    ASSERT_TRUE(consistent(mesh));
    EXPECT_EQ(patch_triangles(after, 1), (std::set<std::array<Index, 3>>{{0, 2, 3}, {1, 2, 3}}));
    for (int side = 2; side <= 5; ++side) EXPECT_EQ(patch_triangles(after, side), patch_triangles(before, side));
    const auto& P = before.points;
    EXPECT_NEAR(volume(before) - volume(after), det6(P[0], P[1], P[2], P[3]) / 6 * (det6(P[0], P[1], P[2], P[3]) > 0 ? 1 : -1), 1e-15);
    for (Index v = 0; v < 5; ++v) EXPECT_TRUE(mesh.is_tet_alive(mesh.incident_tet(v))) << "vertex " << v;
  }
  {
    // The cap alone: nothing would be left at a and b.
    Mesh_data one = d;
    one.tetrahedra.resize(1), one.tetrahedron_refs.resize(1);
    one.points.resize(4), one.point_refs.resize(4);
    one.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    one.triangle_refs = {1, 1, 2, 3};
    Tet_mesh_3 mesh(one);
    const Mesh_data before = mesh.to_mesh_data();
    Remeshing_context ctx(mesh, identity);
    ctx.set_geometry(&proj);
    EXPECT_FALSE(swap_boundary_edge(ctx, cavity, 0, 1));
    EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
  }
}
