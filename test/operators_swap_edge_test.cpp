// Tests of operators/swap_edge.h: edge removal n → 2n − 4 on explicit shells
// of n = 3..8 tets (counts, validity, boundary), the choice of the best
// triangulation of the ring against brute-force enumeration of all of them
// (n = 4..7, perturbed rings, anisotropic metrics), the 2 → 3 face swap, and
// every swap on moved grids, checked against the validity oracle.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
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
