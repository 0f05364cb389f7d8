// Tests of operators/boundary_projection.h (and of geometry/hermite_curve.h,
// geometry/boundary_projector.h): the Hermite curve, ridge tangents,
// projection on two surfaces, the type-erased geometry and vertex normals.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/geometry/hermite_curve.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_meshes.h"

using namespace Anisotropic_remeshing_3;

TEST(BoundaryProjection, HermiteInterpolatesItsEnds) {
  const Vector_3 x0(0, 0, 0), x1(1, 0, 0), t0(1, 1, 0), t1(1, -1, 0);
  EXPECT_EQ(hermite(x0, t0, x1, t1, 0.0), x0);
  EXPECT_LT((hermite(x0, t0, x1, t1, 1.0) - x1).norm(), 1e-15);
  // At s = 1/2 the curve is eq. 9's mid-edge point: (x0 + x1)/2 + (t0 − t1)/8.
  const Vector_3 m = hermite(x0, t0, x1, t1, 0.5);
  EXPECT_LT((m - Vector_3(0.5, 0.25, 0)).norm(), 1e-15);
  const Vector_3 n0(-1, 1, 0), n1(1, 1, 0);  // normals of a circle through x0, x1
  const Vector_3 h = surface_detail::hermite_midpoint(x0, n0.normalized(), x1, n1.normalized());
  const Vector_3 e = x1 - x0;
  EXPECT_LT((hermite(x0, surface_detail::hermite_tangent(e, n0.normalized()), x1,
                                        surface_detail::hermite_tangent(e, n1.normalized()), 0.5) -
             h).norm(),
            1e-15);
}

TEST(BoundaryProjection, HermiteOnACircleIsCloseToIt) {
  // Chord of 30° on the unit circle, tangents of the circle of the chord's
  // length: by hand, m = (cos a + sin² a / 2, 0), so the curve point is
  // 1 − cos a − sin² a / 2 = 5.8e-4 inside the circle, against the straight
  // point's sagitta 1 − cos a = 3.4e-2.
  const double a = std::numbers::pi / 12;
  const Vector_3 x0(std::cos(-a), std::sin(-a), 0), x1(std::cos(a), std::sin(a), 0);
  const double chord = (x1 - x0).norm();
  const Vector_3 t0 = Vector_3(-std::sin(-a), std::cos(-a), 0) * chord, t1 = Vector_3(-std::sin(a), std::cos(a), 0) * chord;
  const Vector_3 m = hermite(x0, t0, x1, t1, 0.5);
  EXPECT_NEAR(m[0], std::cos(a) + 0.5 * std::sin(a) * std::sin(a), 1e-15);
  EXPECT_NEAR(m[1], 0.0, 1e-15);
  EXPECT_LT(1.0 - m.norm(), 6e-4);
  // The straight midpoint is off by the sagitta, 1 − cos a = 3.4e-2.
  EXPECT_NEAR(1.0 - (0.5 * (x0 + x1)).norm(), 1.0 - std::cos(a), 1e-15);
}

TEST(BoundaryProjection, RidgeTangentOfCollinearPointsIsTheLine) {
  const Vector_3 u(0, 0, 0.1), v(0, 0, 0.3), w(0, 0, 0.7), z(0, 0, 0.8);
  const Vector_3 t = ridge_tangent(v, w, u, std::nullopt);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_NEAR(t[2], 1.0, 1e-14);  // the derivative of the parametrisation by length
  const Vector_3 te = ridge_tangent(v, w, std::nullopt, z);
  EXPECT_EQ(te[0], 0.0);
  EXPECT_NEAR(te[2], 1.0, 1e-14);
  EXPECT_EQ(ridge_tangent(v, w, std::nullopt, std::nullopt), Vector_3::Zero());
}

TEST(BoundaryProjection, RidgeTangentOnACircleIsPerpendicularToTheRadius) {
  // Three equally spaced points of a circle: the parabola's tangent at the
  // middle one is the circle's tangent (by symmetry), exactly up to rounding.
  const double a = 0.2;
  const Vector_3 u(std::cos(-a), std::sin(-a), 0), v(1, 0, 0), w(std::cos(a), std::sin(a), 0);
  const Vector_3 t = ridge_tangent(v, w, u, std::nullopt);
  EXPECT_NEAR(t.normalized().dot(v), 0.0, 1e-14);
  EXPECT_GT(t[1], 0.0);
}

TEST(BoundaryProjection, ProjectionOnCylinderAndPlaneLandsOnTheCircle) {
  Analytic_geometry_3 g;
  g.assign(5, Analytic_surface_3::cylinder(Vector_3(0, 0, 0), Vector_3(0, 0, 1), 0.5));
  const Boundary_projector proj(g);
  EXPECT_TRUE(proj.has_patch(5));
  EXPECT_FALSE(proj.has_patch(1));
  Local_surface cylinder{Local_surface::Kind::geometry, 5};
  Local_surface plane{Local_surface::Kind::plane, 1, Vector_3(0, 0, 0), Vector_3(0, 0, -1)};
  const auto p = project_on_both(cylinder, plane, &proj, Vector_3(0.4, 0.2, 0.03), 0.1);
  ASSERT_TRUE(p);
  EXPECT_EQ((*p)[2], 0.0);  // exactly on the axis-aligned plane
  EXPECT_NEAR(std::hypot((*p)[0], (*p)[1]), 0.5, 1e-15);
  EXPECT_NEAR(std::atan2((*p)[1], (*p)[0]), std::atan2(0.2, 0.4), 1e-15);
  // Parallel surfaces never meet: no point.
  Local_surface plane2{Local_surface::Kind::plane, 2, Vector_3(0, 0, 1), Vector_3(0, 0, 1)};
  EXPECT_FALSE(project_on_both(plane2, plane, &proj, Vector_3(0.4, 0.2, 0.5), 0.1));
  // A point on the axis has no unique closest point on the cylinder.
  EXPECT_FALSE(project_on(cylinder, &proj, Vector_3(0, 0, 0.3)));
}

TEST(BoundaryProjection, PatchStarOfACubeCornerAndFace) {
  const Mesh_data data = ar3_test::make_grid({.n = 2});
  Tet_mesh_3 mesh(data);
  // The vertex at the centre of face x = 0: one plane, normal ±x.
  Index centre = invalid_index;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.point(v) == Vector_3(0, 0.5, 0.5)) centre = v;
  ASSERT_NE(centre, invalid_index);
  std::vector<Index> ball;
  mesh.ball(centre, ball);
  int patch = no_patch;
  for (Index t : ball)
    for (int i = 0; i < 4; ++i)
      if (mesh.face_patch(t, i) != no_patch) patch = mesh.face_patch(t, i);
  ASSERT_NE(patch, no_patch);
  const Patch_star s = patch_star(mesh, centre, ball, patch);
  EXPECT_TRUE(s.planar);
  EXPECT_GE(s.faces, 4);
  EXPECT_NEAR(std::abs(s.normal[0]), 1.0, 1e-15);
  EXPECT_EQ(s.normal[1], 0.0);
  EXPECT_EQ(s.normal[2], 0.0);
  // A patch the vertex does not touch: no faces, not planar.
  const Patch_star none = patch_star(mesh, centre, ball, patch + 1000);
  EXPECT_EQ(none.faces, 0);
  EXPECT_FALSE(none.planar);
}

namespace {

// Two planes meeting along the y axis (patch 1: z = 0, patch 2: x = 0) that
// also know their ridge, a little off it (as a CAD edge within its tolerance).
struct Planes_with_ridge {
  mutable int ridge_calls = 0;
  bool has_patch(int patch) const { return patch == 1 || patch == 2; }
  Surface_projection project(int patch, const Vector_3& p) const {
    if (patch == 1) return {Vector_3(p[0], p[1], 0.0), Vector_3(0, 0, 1)};
    return {Vector_3(0.0, p[1], p[2]), Vector_3(1, 0, 0)};
  }
  std::optional<Vector_3> project_ridge(int a, int b, const Vector_3& p) const {
    ++ridge_calls;
    if (std::pair<int, int>(std::minmax(a, b)) != std::pair(1, 2)) return std::nullopt;
    return Vector_3(1e-9, p[1], -1e-9);
  }
};

}  // namespace

// A geometry that knows its ridges is asked for them: the ridge point is the
// start, and the alternation then lands exactly on both planes; a geometry
// without project_ridge does not claim to know them.
TEST(BoundaryProjection, RidgeOfTheGeometryIsTheStartOfTheProjection) {
  const Planes_with_ridge planes;
  const Boundary_projector proj(planes);
  EXPECT_TRUE(proj.knows_ridges());
  Local_surface s1{Local_surface::Kind::geometry, 1}, s2{Local_surface::Kind::geometry, 2};
  const auto q = project_on_both(s1, s2, &proj, Vector_3(0.3, 0.7, 0.2), 1.0);
  ASSERT_TRUE(q);
  EXPECT_EQ(planes.ridge_calls, 1);
  EXPECT_EQ((*q)[0], 0.0);
  EXPECT_EQ((*q)[2], 0.0);
  EXPECT_NEAR((*q)[1], 0.7, 1e-15);
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::plane(Vector_3(0, 0, 0), Vector_3(0, 0, 1)));
  EXPECT_FALSE(Boundary_projector(g).knows_ridges());
  EXPECT_FALSE(Boundary_projector(g).project_ridge(1, 2, Vector_3::Zero()));
}
