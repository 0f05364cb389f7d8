// Tests of geometry/analytic_surface_3.h: for every surface kind the closest
// point is on the surface (implicit equation), no sampled surface point is
// closer, the normal is unit and along p − q, projection is idempotent, the
// ambiguous points are flagged, and bad parameters are refused.
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

using namespace Anisotropic_remeshing_3;

namespace {

constexpr double pi = std::numbers::pi;

struct Case {
  Analytic_surface_3 surface;
  std::function<double(const Vector_3&)> implicit;            // 0 on the surface (a distance-like residual)
  std::function<Vector_3(double, double)> parametrization;  // (s, t) in [0, 1]² onto (a bounded part of) it
};

// A frame (a, u, v) for axis a.
struct Frame {
  Vector_3 a, u, v;
  explicit Frame(Vector_3 axis) : a(axis.normalized()) {
    u = a.cross(std::abs(a[0]) < 0.9 ? Vector_3(1, 0, 0) : Vector_3(0, 1, 0)).normalized();
    v = a.cross(u);
  }
};

std::vector<Case> cases() {
  std::vector<Case> c;
  const Vector_3 o(0.2, -0.1, 0.3);
  const Frame f(Vector_3(1, 2, 2));
  c.push_back({Analytic_surface_3::plane(o, Vector_3(0, 0, 2)), [o](const Vector_3& p) { return p[2] - o[2]; },
               [o](double s, double t) { return Vector_3(o[0] + 4 * s - 2, o[1] + 4 * t - 2, o[2]); }});
  c.push_back({Analytic_surface_3::sphere(o, 0.7), [o](const Vector_3& p) { return (p - o).norm() - 0.7; },
               [o](double s, double t) {
                 const double th = pi * s, ph = 2 * pi * t;
                 return Vector_3(o + 0.7 * Vector_3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
               }});
  c.push_back({Analytic_surface_3::cylinder(o, f.a, 0.4),
               [o, f](const Vector_3& p) {
                 const Vector_3 d = p - o;
                 return (d - d.dot(f.a) * f.a).norm() - 0.4;
               },
               [o, f](double s, double t) {
                 return Vector_3(o + (6 * s - 3) * f.a + 0.4 * (std::cos(2 * pi * t) * f.u + std::sin(2 * pi * t) * f.v));
               }});
  const double alpha = 25 * pi / 180;
  c.push_back({Analytic_surface_3::cone(o, f.a, alpha),
               [o, f, alpha](const Vector_3& p) {
                 // Distance-like residual: ρ cos α − z sin α (0 on the cone).
                 const Vector_3 d = p - o;
                 const double z = d.dot(f.a);
                 return (d - z * f.a).norm() * std::cos(alpha) - z * std::sin(alpha);
               },
               [o, f, alpha](double s, double t) {
                 const double r = 4 * s;  // along the generator
                 return Vector_3(o + r * std::cos(alpha) * f.a +
                                 r * std::sin(alpha) * (std::cos(2 * pi * t) * f.u + std::sin(2 * pi * t) * f.v));
               }});
  c.push_back({Analytic_surface_3::torus(o, f.a, 0.6, 0.2),
               [o, f](const Vector_3& p) {
                 const Vector_3 d = p - o;
                 const double z = d.dot(f.a), rho = (d - z * f.a).norm();
                 return std::hypot(rho - 0.6, z) - 0.2;
               },
               [o, f](double s, double t) {
                 const double u = 2 * pi * s, v = 2 * pi * t;
                 const Vector_3 e = std::cos(u) * f.u + std::sin(u) * f.v;
                 return Vector_3(o + (0.6 + 0.2 * std::cos(v)) * e + 0.2 * std::sin(v) * f.a);
               }});
  return c;
}

}  // namespace

TEST(AnalyticSurface, ClosestPointIsOnTheSurfaceAndClosest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(-1.5, 1.5);
  for (const Case& c : cases()) {
    // A dense sample of the surface, to check that nothing is closer.
    std::vector<Vector_3> sample;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j) sample.push_back(c.parametrization(i / 200.0, j / 200.0));
    for (int k = 0; k < 200; ++k) {
      const Vector_3 p(box(rng), box(rng), box(rng));
      const Surface_projection q = c.surface.project(p);
      EXPECT_NEAR(c.implicit(q.point), 0.0, 1e-12) << c.surface.name();
      EXPECT_NEAR(q.normal.norm(), 1.0, 1e-14) << c.surface.name();
      const Vector_3 d = p - q.point;
      if (d.norm() > 1e-9 && !q.ambiguous) {
        EXPECT_LT(d.normalized().cross(q.normal).norm(), 1e-9) << c.surface.name();
      }
      double best = 1e300;
      for (const Vector_3& s : sample) best = std::min(best, (s - p).norm());
      // The sample spacing bounds how much closer a sampled point may look.
      EXPECT_LE(d.norm(), best + 1e-12) << c.surface.name() << " at " << p.transpose();
      EXPECT_GT(d.norm(), best - 0.05) << c.surface.name();
      // Idempotent.
      EXPECT_LT((c.surface.project(q.point).point - q.point).norm(), 1e-13) << c.surface.name();
      EXPECT_NEAR(c.surface.distance(p), d.norm(), 1e-15);
    }
  }
}

TEST(AnalyticSurface, NormalsPointAwayFromTheCentreOrAxis) {
  const Analytic_surface_3 s = Analytic_surface_3::sphere(Vector_3::Zero(), 1.0);
  EXPECT_LT((s.project(Vector_3(0.3, 0, 0)).normal - Vector_3(1, 0, 0)).norm(), 1e-15);  // from inside too
  const Analytic_surface_3 c = Analytic_surface_3::cylinder(Vector_3::Zero(), Vector_3(0, 0, 1), 0.5);
  EXPECT_LT((c.project(Vector_3(0, 2, 7)).normal - Vector_3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((c.project(Vector_3(0, 2, 7)).point - Vector_3(0, 0.5, 7)).norm(), 1e-15);
  const Analytic_surface_3 t = Analytic_surface_3::torus(Vector_3::Zero(), Vector_3(0, 0, 1), 1.0, 0.25);
  EXPECT_LT((t.project(Vector_3(1, 0, 1)).normal - Vector_3(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((t.project(Vector_3(1, 0, 1)).point - Vector_3(1, 0, 0.25)).norm(), 1e-15);
  // Cone of half angle 45° around z: the point (1, 0, 0) projects to (0.5, 0, 0.5).
  const Analytic_surface_3 k = Analytic_surface_3::cone(Vector_3::Zero(), Vector_3(0, 0, 1), pi / 4);
  EXPECT_LT((k.project(Vector_3(1, 0, 0)).point - Vector_3(0.5, 0, 0.5)).norm(), 1e-15);
  EXPECT_LT((k.project(Vector_3(1, 0, 0)).normal - Vector_3(1, 0, -1).normalized()).norm(), 1e-15);
  // Behind the apex: the apex.
  EXPECT_LT(k.project(Vector_3(0.1, 0, -2)).point.norm(), 1e-15);
  EXPECT_TRUE(k.project(Vector_3(0.1, 0, -2)).ambiguous);
}

TEST(AnalyticSurface, AmbiguousPointsAreFlagged) {
  EXPECT_TRUE(Analytic_surface_3::sphere(Vector_3(1, 1, 1), 2.0).project(Vector_3(1, 1, 1)).ambiguous);
  EXPECT_FALSE(Analytic_surface_3::sphere(Vector_3(1, 1, 1), 2.0).project(Vector_3(1, 1, 1.1)).ambiguous);
  const Analytic_surface_3 c = Analytic_surface_3::cylinder(Vector_3::Zero(), Vector_3(0, 0, 1), 0.5);
  const Surface_projection q = c.project(Vector_3(0, 0, 3));
  EXPECT_TRUE(q.ambiguous);
  EXPECT_NEAR(std::hypot(q.point[0], q.point[1]), 0.5, 1e-15);  // still on the surface
  EXPECT_TRUE(Analytic_surface_3::torus(Vector_3::Zero(), Vector_3(0, 0, 1), 1, 0.2).project(Vector_3(0, 0, 0.5)).ambiguous);
}

TEST(AnalyticSurface, BadParametersAreRefused) {
  const Vector_3 o = Vector_3::Zero(), z(0, 0, 1);
  EXPECT_THROW(Analytic_surface_3::plane(o, Vector_3::Zero()), Error);
  EXPECT_THROW(Analytic_surface_3::sphere(o, 0.0), Error);
  EXPECT_THROW(Analytic_surface_3::sphere(o, std::nan("")), Error);
  EXPECT_THROW(Analytic_surface_3::cylinder(o, Vector_3::Zero(), 1.0), Error);
  EXPECT_THROW(Analytic_surface_3::cylinder(o, z, -1.0), Error);
  EXPECT_THROW(Analytic_surface_3::cone(o, z, 0.0), Error);
  EXPECT_THROW(Analytic_surface_3::cone(o, z, pi / 2), Error);
  EXPECT_THROW(Analytic_surface_3::torus(o, z, 1.0, 1.0), Error);
  EXPECT_THROW(Analytic_surface_3::torus(o, z, -1.0, 0.5), Error);
  // Finite but huge: the closest-point arithmetic would overflow (found by fuzz_geometry).
  EXPECT_THROW(Analytic_surface_3::plane(Vector_3(1e308, -1e308, 1e308), Vector_3(1, -1, 1)), Error);
  EXPECT_THROW(Analytic_surface_3::sphere(Vector_3(0, 2e100, 0), 1.0), Error);
  EXPECT_THROW(Analytic_surface_3::torus(o, z, 1e308, 1e307), Error);
  EXPECT_THROW(Analytic_surface_3::cone(Vector_3(1e308, 1e308, 0), Vector_3(1, 1, 0), pi / 4), Error);
  EXPECT_THROW(Analytic_surface_3::cylinder(Vector_3(std::nan(""), 0, 0), z, 1.0), Error);
  try {
    Analytic_surface_3::cylinder(o, z, -1.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder radius must be a positive number"), std::string::npos) << e.what();
  }
}

// At the largest accepted sizes every closest point is still finite, and a
// direction with huge components is normalized without overflow.
TEST(AnalyticSurface, LargestAcceptedParametersProjectFinitely) {
  const double big = Analytic_surface_3::max_extent;
  const Vector_3 far(big, -big, big), p(0.3, -0.2, 0.7);
  const Analytic_surface_3 surfaces[] = {
      Analytic_surface_3::plane(far, Vector_3(1e200, -1e200, 1e200)),
      Analytic_surface_3::sphere(far, big),
      Analytic_surface_3::cylinder(far, Vector_3(1, 1, 1), big),
      Analytic_surface_3::cone(far, Vector_3(-1, 1, -1), pi / 4),
      Analytic_surface_3::torus(far, Vector_3(0, 0, 1), big, big / 2)};
  for (const Analytic_surface_3& s : surfaces) {
    const Surface_projection q = s.project(p);
    EXPECT_TRUE(q.point.allFinite()) << s.name();
    EXPECT_TRUE(q.normal.allFinite()) << s.name();
    EXPECT_NEAR(q.normal.norm(), 1.0, 1e-12) << s.name();
  }
  const auto* plane = std::get_if<Plane_surface>(&surfaces[0].kind());
  ASSERT_NE(plane, nullptr);
  EXPECT_NEAR((plane->normal - Vector_3(1, -1, 1) / std::sqrt(3.0)).norm(), 0.0, 1e-15);
}

// Principal curvatures by hand at chosen points: the values, and directions
// that are unit, tangent and orthogonal; undefined on an axis or at an apex.
TEST(AnalyticSurface, PrincipalCurvaturesByHand) {
  auto check_frame = [](const Surface_curvature& c) {
    EXPECT_NEAR(c.d_max.norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.d_min.norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.d_max.dot(c.d_min), 0.0, 1e-15);
    EXPECT_NEAR(c.d_max.dot(c.normal), 0.0, 1e-15);
    EXPECT_NEAR(c.d_min.dot(c.normal), 0.0, 1e-15);
    EXPECT_GE(c.k_max, c.k_min);
  };
  const auto plane = Analytic_surface_3::plane(Vector_3(0, 0, 1), Vector_3(0, 0, 2)).curvature(Vector_3(3, 4, 5));
  EXPECT_TRUE(plane.defined);
  EXPECT_EQ(plane.k_max, 0.0);
  check_frame(plane);
  const auto sphere = Analytic_surface_3::sphere(Vector_3(1, 0, 0), 0.25).curvature(Vector_3(1, 2, 0));
  EXPECT_DOUBLE_EQ(sphere.k_max, 4.0);
  EXPECT_DOUBLE_EQ(sphere.k_min, 4.0);
  check_frame(sphere);
  EXPECT_FALSE(Analytic_surface_3::sphere(Vector_3(1, 0, 0), 0.25).curvature(Vector_3(1, 0, 0)).defined);
  // Cylinder of radius 0.5 around z: 2 around (direction ±y at (1, 0, z)), 0 along z.
  const auto cyl = Analytic_surface_3::cylinder(Vector_3(0, 0, 0), Vector_3(0, 0, 1), 0.5).curvature(Vector_3(1, 0, 0.3));
  EXPECT_DOUBLE_EQ(cyl.k_max, 2.0);
  EXPECT_EQ(cyl.k_min, 0.0);
  EXPECT_NEAR(std::abs(cyl.d_max[1]), 1.0, 1e-15);
  EXPECT_NEAR(std::abs(cyl.d_min[2]), 1.0, 1e-15);
  check_frame(cyl);
  EXPECT_FALSE(Analytic_surface_3::cylinder(Vector_3(0, 0, 0), Vector_3(0, 0, 1), 0.5).curvature(Vector_3(0, 0, 2)).defined);
  // Cone of half angle 30° along z from the origin: the point at distance 2
  // along the generator has ρ = 1, curvature around cos 30° / 1.
  const double a = std::numbers::pi / 6;
  const auto cone_surface = Analytic_surface_3::cone(Vector_3(0, 0, 0), Vector_3(0, 0, 1), a);
  const Vector_3 on_cone(std::sin(a) * 2, 0, std::cos(a) * 2);
  const auto cone = cone_surface.curvature(on_cone + 0.01 * cone_surface.project(on_cone).normal);
  EXPECT_NEAR(cone.k_max, std::cos(a), 1e-14);
  EXPECT_EQ(cone.k_min, 0.0);
  check_frame(cone);
  EXPECT_FALSE(cone_surface.curvature(Vector_3(0, 0, -1)).defined);  // behind the apex
  // Torus R = 1, r = 0.25 around z: outer equator 1/1.25 around the axis,
  // inner equator 1/0.75, top 0; always 4 around the tube.
  const auto torus = Analytic_surface_3::torus(Vector_3(0, 0, 0), Vector_3(0, 0, 1), 1.0, 0.25);
  const auto outer = torus.curvature(Vector_3(1.3, 0, 0)), inner = torus.curvature(Vector_3(0, 0.7, 0)),
             top = torus.curvature(Vector_3(-1, 0, 0.3));
  EXPECT_DOUBLE_EQ(outer.k_max, 4.0);
  EXPECT_NEAR(outer.k_min, 1 / 1.25, 1e-15);
  EXPECT_NEAR(inner.k_min, 1 / 0.75, 1e-14);
  EXPECT_NEAR(top.k_min, 0.0, 1e-15);
  for (const auto& c : {outer, inner, top}) check_frame(c);
  EXPECT_NEAR(std::abs(outer.d_min[1]), 1.0, 1e-15);  // around the axis at (1.25, 0, 0): ±y
}

TEST(AnalyticGeometry, PatchesAndErrors) {
  Analytic_geometry_3 g;
  g.assign(5, Analytic_surface_3::cylinder(Vector_3::Zero(), Vector_3(0, 0, 1), 0.25));
  EXPECT_TRUE(g.has_patch(5));
  EXPECT_FALSE(g.has_patch(4));
  EXPECT_NEAR(g.project(5, Vector_3(1, 0, 0.3)).point[0], 0.25, 1e-15);
  EXPECT_THROW(g.assign(5, Analytic_surface_3::sphere(Vector_3::Zero(), 1.0)), Error);
  EXPECT_THROW(g.project(4, Vector_3::Zero()), Error);
}
