// Tests of solution_interpolation.h: linear fields reproduced, points
// outside, the walk doing the work, non-convex domains, tensors, bad input.
#include <Anisotropic_remeshing_3/solution_interpolation.h>

#include "jittered_cube_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace {

using ar3_test::cube_mesh;


Vector_3 point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

double linear(const Vector_3& x) { return 1.5 - 2 * x[0] + 0.7 * x[1] + 3.1 * x[2]; }
Vector_3 linear_vector(const Vector_3& x) { return {x[0] + x[1], -x[2], 2 + 0.5 * x[0] - x[1]}; }
std::array<double, 6> linear_tensor(const Vector_3& x) {  // not SPD everywhere: interpolated linearly
  return {x[0] - 0.5, x[1], -x[2], 1 + x[0], 2 * x[1] - x[2], 0.3};
}

// Old solution with a scalar, a vector and a (non-SPD) tensor linear field.
Solution_data linear_solution(const Mesh_data& m) {
  Solution_data s;
  s.vertex_count = m.points.size();
  Field_data a{"a", Field_kind::scalar, {}}, b{"b", Field_kind::vector, {}}, c{"c", Field_kind::symmetric_tensor, {}};
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 x = point(m, v);
    a.values.push_back(linear(x));
    for (int k = 0; k < 3; ++k) b.values.push_back(linear_vector(x)[k]);
    for (double t : linear_tensor(x)) c.values.push_back(t);
  }
  s.fields = {a, b, c};
  return s;
}

// Largest deviation of the interpolated fields from the linear fields at `expected_at(i)`.
template <class F>
double linear_error(const Mesh_data& target, const Solution_data& s, F expected_at) {
  double e = 0;
  for (Index v = 0; v < target.points.size(); ++v) {
    const Vector_3 x = expected_at(v);
    e = std::max(e, std::abs(s.fields[0].values[v] - linear(x)));
    for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(s.fields[1].values[3 * v + k] - linear_vector(x)[k]));
    for (int k = 0; k < 6; ++k) e = std::max(e, std::abs(s.fields[2].values[6 * v + k] - linear_tensor(x)[k]));
  }
  return e;
}

Mesh_data points_only(const std::vector<Vector_3>& pts) {
  Mesh_data m;
  for (const Vector_3& p : pts) m.points.push_back({p[0], p[1], p[2]});
  return m;
}

}  // namespace

TEST(SolutionInterpolation, LinearFieldsAreReproducedBetweenMeshes) {
  const Mesh_data old_mesh = cube_mesh(6, 0.2, 1), new_mesh = cube_mesh(9, 0.2, 2);
  Interpolation_stats stats;
  const Solution_data s = interpolate_solution(old_mesh, linear_solution(old_mesh), new_mesh, stats);
  ASSERT_EQ(s.vertex_count, new_mesh.points.size());
  ASSERT_EQ(s.fields.size(), 3u);
  EXPECT_EQ(s.fields[1].kind, Field_kind::vector);
  EXPECT_LT(linear_error(new_mesh, s, [&](Index v) { return point(new_mesh, v); }), 1e-12);
  EXPECT_EQ(stats.outside, 0u);
}

TEST(SolutionInterpolation, LinearFieldsAtArbitraryInsidePoints) {
  const Mesh_data old_mesh = cube_mesh(5, 0.2, 3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vector_3> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(unit(rng), unit(rng), unit(rng));  // random order: long walks
  const Mesh_data target = points_only(pts);
  Interpolation_stats stats;
  const Solution_data s = interpolate_solution(old_mesh, linear_solution(old_mesh), target, stats);
  EXPECT_LT(linear_error(target, s, [&](Index v) { return pts[v]; }), 1e-12);
  EXPECT_EQ(stats.fallback_calls, 0u);  // convex domain: the walk always arrives
}

TEST(SolutionInterpolation, PointsSlightlyOutsideGetTheClosestValue) {
  const Mesh_data old_mesh = cube_mesh(4, 0.2, 4);
  const std::vector<Vector_3> pts = {{1.001, 0.3, 0.6}, {-0.002, 0.5, 0.5}, {0.4, 0.7, 1.003},
                                     {1.001, 1.002, 0.5}, {-0.001, -0.001, -0.001}, {0.5, 0.5, 0.5}};
  const Mesh_data target = points_only(pts);
  Interpolation_stats stats;
  const Solution_data s = interpolate_solution(old_mesh, linear_solution(old_mesh), target, stats);
  // The closest point of the cube: the coordinates clamped to [0, 1].
  EXPECT_LT(linear_error(target, s, [&](Index v) { return Vector_3(pts[v].cwiseMax(0.0).cwiseMin(1.0)); }), 1e-12);
  EXPECT_EQ(stats.outside, 5u);
  EXPECT_EQ(stats.points, 6u);
}

TEST(SolutionInterpolation, TheWalkDoesTheWorkOnLargeMeshes) {
  const Mesh_data old_mesh = cube_mesh(10, 0.2, 5), new_mesh = cube_mesh(24, 0.2, 6);  // 15625 points
  Interpolation_stats stats;
  const Solution_data s = interpolate_solution(old_mesh, linear_solution(old_mesh), new_mesh, stats);
  std::printf("points %zu, walk steps %zu (%.2f per point), fallbacks %zu\n", stats.points, stats.walk_steps,
              double(stats.walk_steps) / stats.points, stats.fallback_calls);
  EXPECT_EQ(stats.points, new_mesh.points.size());
  EXPECT_EQ(stats.fallback_calls, 0u);
  EXPECT_LT(double(stats.walk_steps) / stats.points, 4.0);  // starts from the previous point's tet
  EXPECT_LT(linear_error(new_mesh, s, [&](Index v) { return point(new_mesh, v); }), 1e-12);
}

TEST(SolutionInterpolation, NonConvexDomainUsesTheFallback) {
  // L-shaped domain: the cube without the quarter x > 0.5, y > 0.5.
  const Mesh_data cube = cube_mesh(4, 0.0);
  Mesh_data old_mesh;
  old_mesh.points = cube.points;
  for (const auto& t : cube.tetrahedra) {
    Vector_3 c = Vector_3::Zero();
    for (Index v : t) c += 0.25 * point(cube, v);
    if (!(c[0] > 0.5 && c[1] > 0.5)) old_mesh.tetrahedra.push_back(t);
  }
  // Alternate between the two arms so the straight walk meets the notch.
  std::vector<Vector_3> pts;
  for (int i = 0; i < 10; ++i) {
    pts.emplace_back(0.9, 0.1 + 0.01 * i, 0.3);
    pts.emplace_back(0.1 + 0.01 * i, 0.9, 0.7);
  }
  const Mesh_data target = points_only(pts);
  Interpolation_stats stats;
  const Solution_data s = interpolate_solution(old_mesh, linear_solution(old_mesh), target, stats);
  EXPECT_LT(linear_error(target, s, [&](Index v) { return pts[v]; }), 1e-12);
  EXPECT_GT(stats.fallback_calls, 0u);
  EXPECT_EQ(stats.outside, 0u);
}

TEST(SolutionInterpolation, MetricsAreInterpolatedLogEuclidean) {
  const Mesh_data old_mesh = cube_mesh(3, 0.2, 8);
  Solution_data sol;
  sol.vertex_count = old_mesh.points.size();
  Field_data f{"metric", Field_kind::symmetric_tensor, {}};
  for (Index v = 0; v < old_mesh.points.size(); ++v) {
    // ln M linear in x: the Log-Euclidean interpolant reproduces it exactly.
    const Vector_3 x = point(old_mesh, v);
    const Metric_3 m = Metric_3::exp(Symmetric_3{{x[0], 0.2 * x[1], -x[2], 0.1, 0.0, 0.5 * x[0]}});
    for (double c : m.components()) f.values.push_back(c);
  }
  sol.fields.push_back(f);
  const Mesh_data target = points_only({{0.3, 0.6, 0.2}, {0.71, 0.05, 0.9}});
  const Solution_data s = interpolate_solution(old_mesh, sol, target);
  for (Index v = 0; v < 2; ++v) {
    const Vector_3 x = point(target, v);
    const Metric_3 expected = Metric_3::exp(Symmetric_3{{x[0], 0.2 * x[1], -x[2], 0.1, 0.0, 0.5 * x[0]}});
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(s.fields[0].values[6 * v + k], expected.components()[k], 1e-12);
  }
}

TEST(SolutionInterpolation, BadInputIsAnError) {
  const Mesh_data old_mesh = cube_mesh(2, 0.0);
  Solution_data sol = linear_solution(old_mesh);
  sol.fields[1].values.pop_back();
  EXPECT_THROW(interpolate_solution(old_mesh, sol, old_mesh), Error);
  sol = linear_solution(old_mesh);
  sol.vertex_count += 1;
  EXPECT_THROW(interpolate_solution(old_mesh, sol, old_mesh), Error);
  EXPECT_THROW(interpolate_solution(Mesh_data{}, Solution_data{}, old_mesh), Error);
}
