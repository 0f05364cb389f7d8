// Tests of metric_fields/distance_map.h: the distance to a sphere and to a
// plane against the exact distance, ∇Φ by L2 projection (‖∇Φ‖ ≈ 1), the
// stored nearest triangle, the band, bad input.
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace Anisotropic_remeshing_3;

namespace {

const Tet_mesh_3& distance_sphere_in_box() {
  static const Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/sphere-in-box.mesh"));
  return mesh;
}

// The point of triangle k at barycentric coordinates w.
Vector_3 at(const Body_surface& body, const Body_closest_point& c) {
  const auto& t = body.triangles()[c.triangle];
  return c.barycentric[0] * body.point(t[0]) + c.barycentric[1] * body.point(t[1]) + c.barycentric[2] * body.point(t[2]);
}

}  // namespace

// Φ to the polyhedral sphere (patch 7, vertices on the sphere of radius 0.5):
// the faces lie inside the ball, at most δ = 0.5 − (distance from the centre to
// the polyhedron) from the sphere, so |x| − 0.5 ≤ Φ ≤ |x| − 0.5 + δ.
TEST(DistanceMap, SphereWithinTheSurfaceDiscretizationError) {
  const Tet_mesh_3& mesh = distance_sphere_in_box();
  const int body_id[] = {7};
  const Body_surface body(mesh, body_id);
  EXPECT_EQ(body.size(), 314u);
  const double delta = 0.5 - body.closest(Vector_3::Zero()).distance;
  EXPECT_GT(delta, 0.0);
  EXPECT_LT(delta, 0.03);
  const Distance_map d = distance_map(mesh, body);
  EXPECT_EQ(d.queries, mesh.number_of_vertices());
  double worst = 0.0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    const double exact = mesh.point(v).norm() - 0.5;
    EXPECT_GE(d.phi[v], exact - 1e-12) << v;
    EXPECT_LE(d.phi[v], exact + delta + 1e-12) << v;
    worst = std::max(worst, std::abs(d.phi[v] - exact));
    // The stored nearest triangle and coordinates give the nearest point.
    ASSERT_NE(d.nearest[v].triangle, invalid_index);
    EXPECT_NEAR((at(body, d.nearest[v]) - mesh.point(v)).norm(), d.phi[v], 1e-12) << v;
  }
  EXPECT_LE(worst, delta + 1e-12);
  for (Index v : body.vertices()) EXPECT_EQ(d.phi[v], 0.0);
}

// ‖∇Φ‖ within 5 % of 1 at interior vertices (the medial axis of a sphere is
// its centre, outside the domain) and ∇Φ along the radius. At vertices on the
// domain boundary (the body, the box) the lumped projection is one-sided:
// within 10 % there (measured: 8.0 % worst on the body, 8.9 % on the box).
TEST(DistanceMap, GradientHasUnitLengthAwayFromTheMedialAxis) {
  const Tet_mesh_3& mesh = distance_sphere_in_box();
  const int body_id[] = {7};
  const Body_surface body(mesh, body_id);
  const Distance_map d = distance_map(mesh, body);
  std::size_t n = 0, within = 0;
  double worst_angle = 0.0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    const double g = d.gradient[v].norm();
    EXPECT_NEAR(g, 1.0, 0.10) << v;
    if (mesh.vertex_class(v) != Vertex_class::interior) continue;
    ++n;
    if (std::abs(g - 1.0) <= 0.05) ++within;
    worst_angle = std::max(worst_angle, std::acos(std::clamp(d.gradient[v].normalized().dot(mesh.point(v).normalized()), -1.0, 1.0)));
  }
  EXPECT_EQ(within, n) << within << " of " << n << " vertices have |grad| within 5 % of 1";
  EXPECT_LT(worst_angle * 180 / M_PI, 15.0);
}

// A planar body (a box face): Φ is linear, its P1 interpolant exact, ∇Φ the
// face's normal at every vertex.
TEST(DistanceMap, PlaneIsExact) {
  const Tet_mesh_3& mesh = distance_sphere_in_box();
  const int body_id[] = {1};
  const Body_surface body(mesh, body_id);
  // The constant coordinate of the face, and its side.
  const Vector_3 p0 = body.point(body.vertices().front());
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    bool constant = true;
    for (Index v : body.vertices()) constant = constant && body.point(v)[k] == p0[k];
    if (constant) axis = k;
  }
  ASSERT_GE(axis, 0);
  const double sign = p0[axis] < 0 ? 1.0 : -1.0;
  const Distance_map d = distance_map(mesh, body);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    EXPECT_NEAR(d.phi[v], sign * (mesh.point(v)[axis] - p0[axis]), 1e-12) << v;
    Vector_3 e = Vector_3::Zero();
    e[axis] = sign;
    EXPECT_LT((d.gradient[v] - e).norm(), 1e-9) << v;
  }
  // The body triangles' normals point into the domain.
  for (Index k = 0; k < body.size(); ++k) EXPECT_GT(sign * body.area_normal(k)[axis], 0.0);
}

// In a band, the vertices near the body get the same Φ, the far ones +∞, and
// fewer queries are made.
TEST(DistanceMap, BandComputesOnlyNearTheBody) {
  const Tet_mesh_3& mesh = distance_sphere_in_box();
  const int body_id[] = {7};
  const Body_surface body(mesh, body_id);
  const Distance_map full = distance_map(mesh, body);
  const Distance_map band = distance_map(mesh, body, 0.2);
  EXPECT_LT(band.queries, full.queries / 2);
  std::size_t near = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    if (full.phi[v] <= 0.2) {
      EXPECT_EQ(band.phi[v], full.phi[v]) << v;
      ++near;
    }
    if (std::isfinite(band.phi[v])) {
      EXPECT_EQ(band.phi[v], full.phi[v]);
    }
  }
  EXPECT_GT(near, body.vertices().size());
  EXPECT_THROW(distance_map(mesh, body, 0.0), Error);
}

TEST(DistanceMap, BadBodyIdsAreRefused) {
  const Tet_mesh_3& mesh = distance_sphere_in_box();
  const int unknown[] = {7, 9};
  try {
    Body_surface b(mesh, unknown);
    FAIL() << "accepted patch 9";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("body patch 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("patches: 1 2 3 4 5 6 7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Body_surface(mesh, std::span<const int>()), Error);
}
