// Tests of metric_fields/surface_metric.h on surfaces whose curvatures are
// known: a sphere (icosphere), a cylinder, a plane, the edges of a cube; the
// Hermite mid-edge point of eq. 9 by hand; the mesh's own deviation; bad input.
#include <Anisotropic_remeshing_3/metric_fields/geometric_surface_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>
#include <numbers>

using namespace Anisotropic_remeshing_3;

namespace {

// An icosahedron subdivided `levels` times, projected on the sphere of radius r (patch 1).
Mesh_data icosphere(int levels, double r) {
  Mesh_data m;
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vector_3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(0.5 * (p[a] + p[b]));
      return mid[key] = Index(p.size() - 1);
    };
    std::vector<std::array<Index, 3>> g;
    for (const auto& tr : f) {
      const Index a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      g.push_back({tr[0], a, c}), g.push_back({tr[1], b, a}), g.push_back({tr[2], c, b}), g.push_back({a, b, c});
    }
    f = g;
  }
  for (const Vector_3& x : p) {
    const Vector_3 y = r * x.normalized();
    m.points.push_back({y[0], y[1], y[2]});
    m.point_refs.push_back(0);
  }
  m.triangles = f;
  m.triangle_refs.assign(f.size(), 1);
  return m;
}

// The tube of radius r around the z axis, z in [0, height], n around, k along (patch 2).
Mesh_data tube(double r, double height, int n, int k) {
  Mesh_data m;
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.5 * (j % 2)) / n;
      m.points.push_back({r * std::cos(a), r * std::sin(a), height * j / k});
      m.point_refs.push_back(0);
    }
  auto id = [n](int i, int j) { return Index(j * n + (i % n)); };
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < n; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  m.triangle_refs.assign(m.triangles.size(), 2);
  return m;
}

Vector_3 at(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

// The torus of major radius R, minor r about the z axis: n around the axis, k around the tube (patch 3).
Mesh_data torus_grid(double R, double r, int n, int k) {
  Mesh_data m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double a = 2 * std::numbers::pi * i / n, b = 2 * std::numbers::pi * j / k;
      m.points.push_back({(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)});
      m.point_refs.push_back(0);
    }
  auto id = [n, k](int i, int j) { return Index((i % n) * k + (j % k)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.triangle_refs.assign(m.triangles.size(), 3);
  return m;
}

}  // namespace

TEST(SurfaceMetric, HermiteMidpointByHand) {
  // A quarter circle of radius 1 from (1, 0, 0) to (0, 1, 0) with the circle's normals:
  // r1 = √2 (0, 1, 0), r2 = √2 (−1, 0, 0), m = (½, ½, 0) + √2 (1, 1, 0)/8.
  const Vector_3 m = surface_detail::hermite_midpoint(Vector_3(1, 0, 0), Vector_3(1, 0, 0), Vector_3(0, 1, 0),
                                                      Vector_3(0, 1, 0));
  EXPECT_NEAR(m[0], 0.5 + std::sqrt(2.0) / 8, 1e-15);
  EXPECT_NEAR(m[1], 0.5 + std::sqrt(2.0) / 8, 1e-15);
  EXPECT_NEAR(m[2], 0.0, 1e-15);
  // |m| = √2/2 + 1/4: 85 % of the way from the chord (√2/2) to the arc (1) at this
  // 90° arc; for small angles the Hermite sagitta is h²/(8R), the arc's (OwnDeviationIsTheSagitta).
  EXPECT_NEAR(m.norm(), std::sqrt(2.0) / 2 + 0.25, 1e-15);
  // Equal normals across a flat edge: the chord's midpoint.
  const Vector_3 flat = surface_detail::hermite_midpoint(Vector_3(0, 0, 0), Vector_3(0, 0, 1), Vector_3(2, 1, 0),
                                                         Vector_3(0, 0, 1));
  EXPECT_LT((flat - Vector_3(1, 0.5, 0)).norm(), 1e-15);
}

TEST(SurfaceMetric, SphereNormalsAndCurvatures) {
  const double radius = 2.0;
  const Mesh_data m = icosphere(3, radius);  // 642 vertices
  const Boundary_geometry g = boundary_geometry(m);
  double worst_normal = 0.0, worst_curvature = 0.0;
  for (Index v = 0; v < m.points.size(); ++v) {
    ASSERT_EQ(g.stars[v].size(), 1u);
    const auto& s = g.stars[v][0];
    EXPECT_TRUE(s.neighbours.size() == 5 || s.neighbours.size() == 6);
    worst_normal = std::max(worst_normal, (s.normal - at(m, v).normalized()).norm());
    const Local_quadric q = fit_local_quadric(m, g, v, s);
    ASSERT_TRUE(q.fitted);
    // σ = −(u² + v²)/(2R) below the tangent plane: a = b = −1/(2R), c = 0.
    worst_curvature = std::max({worst_curvature, std::abs(q.a + 0.5 / radius), std::abs(q.b + 0.5 / radius),
                                std::abs(q.c)});
  }
  EXPECT_LT(worst_normal, 1e-2);
  EXPECT_LT(worst_curvature, 0.03 * 0.5 / radius);
}

TEST(SurfaceMetric, SphereMetricSizesFollowTheTolerance) {
  const double radius = 2.0, eps = 1e-3, hmax = 1.0;
  const Mesh_data m = icosphere(3, radius);
  Surface_metric_report report;
  const std::vector<Metric_3> metric = surface_metric(m, {.hausdorff = eps, .hmax = hmax}, &report);
  EXPECT_EQ(report.surface_vertices, m.points.size());
  EXPECT_EQ(report.unfitted, 0u);
  EXPECT_DOUBLE_EQ(report.hausdorff, eps);
  // Tangential eigenvalues |s|/(γ ε) = 1/(2Rγε) = 250/1.5; normal hmax⁻² = 1.
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 n = at(m, v).normalized();
    EXPECT_NEAR(n.dot(metric[v].matrix() * n), 1.0, 0.5) << v;
    const Vector_3 t = n.cross(Vector_3(0.3, 0.4, 0.5)).normalized();
    EXPECT_NEAR(t.dot(metric[v].matrix() * t), 250.0 / 1.5, 250.0 / 1.5 * 0.04) << v;
  }
  // Halving ε doubles the tangential eigenvalues.
  const std::vector<Metric_3> finer = surface_metric(m, {.hausdorff = eps / 2, .hmax = hmax});
  EXPECT_NEAR(finer[0].eigen().values.maxCoeff() / metric[0].eigen().values.maxCoeff(), 2.0, 1e-9);
}

// The factor γ = 3/2 of the tangential eigenvalues |s|/(γ ε): on a sphere of
// radius R (exact curvature), an equilateral triangle with its three vertices on
// the sphere and its edges of metric length √2 (the unit bound) has its centroid
// ε off the sphere, to leading order in h/R (the next term is r⁴/(8R³)); γ = 1
// (eq. 10 as written) left it at 2ε/3.
TEST(SurfaceMetric, WorstUnitTriangleCentroidIsAtTheTolerance) {
  EXPECT_DOUBLE_EQ(surface_deviation_factor, 1.5);
  const double radius = 2.0, eps = 1e-3, hmax = 1.0;
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::sphere(Vector_3(0, 0, 0), radius));
  const Mesh_data m = icosphere(2, radius);
  const std::vector<Metric_3> metric = analytic_surface_metric(m, g, {.hausdorff = eps, .hmax = hmax});
  const Vector_3 n = at(m, 0).normalized();
  const Vector_3 t = n.cross(Vector_3(0.3, 0.4, 0.5)).normalized();
  const double lambda = t.dot(metric[0].matrix() * t);
  EXPECT_NEAR(lambda, 1.0 / (2.0 * radius * surface_deviation_factor * eps), 1e-9);
  const double h = std::sqrt(2.0) / std::sqrt(lambda);  // Euclidean length of a √2 edge
  const double r = h / std::sqrt(3.0);                   // the triangle's circumradius
  const double deviation = radius - std::sqrt(radius * radius - r * r);
  EXPECT_NEAR(deviation, eps, 1e-3 * eps);
  EXPECT_GT(deviation, eps);  // the leading order is exact; the rest is r⁴/(8R³) > 0
  EXPECT_LT(deviation - eps, std::pow(r, 4) / (8 * std::pow(radius, 3)) * 1.01);
}

TEST(SurfaceMetric, CylinderIsCurvedAroundAndFlatAlong) {
  const double r = 0.5, eps = 1e-3, hmax = 0.4;
  const Mesh_data m = tube(r, 2.0, 48, 20);
  const std::vector<Metric_3> metric = surface_metric(m, {.hausdorff = eps, .hmax = hmax});
  const Boundary_geometry g = boundary_geometry(m);
  int checked = 0;
  for (Index v = 0; v < m.points.size(); ++v) {
    if (m.points[v][2] < 0.3 || m.points[v][2] > 1.7) continue;  // away from the open ends
    const Vector_3 n(m.points[v][0] / r, m.points[v][1] / r, 0);
    const Vector_3 around = Vector_3(0, 0, 1).cross(n);
    // Around: |s| = 1/(2r) = 1, eigenvalue 1/(γ ε) = 1000/1.5; along the axis and normal: hmax⁻².
    EXPECT_NEAR(around.dot(metric[v].matrix() * around), 1000.0 / 1.5, 1000.0 / 1.5 * 0.05) << v;
    EXPECT_NEAR(metric[v].matrix()(2, 2), 1 / (hmax * hmax), 0.05 / (hmax * hmax)) << v;
    EXPECT_LT((g.stars[v][0].normal - n).norm(), 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

// From the exact curvature of the analytic cylinder (patch 2), the same
// metric without the fit's error: around the axis exactly 1/(γ ε) = 1000/1.5, along
// it and normal hmax⁻²; at every tube vertex, open ends included, where the
// fit is off. A patch the geometry does not describe keeps the fit.
TEST(SurfaceMetric, ExactCurvatureOfAnAnalyticSurface) {
  const double r = 0.5, eps = 1e-3, hmax = 0.4;
  const Mesh_data m = tube(r, 2.0, 48, 20);
  Analytic_geometry_3 g;
  g.assign(2, Analytic_surface_3::cylinder(Vector_3(0, 0, 0), Vector_3(0, 0, 1), r));
  Surface_metric_report report;
  const std::vector<Metric_3> metric = analytic_surface_metric(m, g, {.hausdorff = eps, .hmax = hmax}, &report);
  EXPECT_EQ(report.unfitted, 0u);
  int checked = 0;
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 n(m.points[v][0] / r, m.points[v][1] / r, 0);
    const Vector_3 around = Vector_3(0, 0, 1).cross(n);
    EXPECT_NEAR(around.dot(metric[v].matrix() * around), 1000.0 / 1.5, 1e-9) << v;
    EXPECT_NEAR(metric[v].matrix()(2, 2), 1 / (hmax * hmax), 1e-9) << v;
    EXPECT_NEAR(n.dot(metric[v].matrix() * n), 1 / (hmax * hmax), 1e-9) << v;
    ++checked;
  }
  EXPECT_EQ(checked, 48 * 21);
  // Patch 2 not described: the quadric fit, as surface_metric().
  const Analytic_geometry_3 none;
  const std::vector<Metric_3> fitted = analytic_surface_metric(m, none, {.hausdorff = eps, .hmax = hmax});
  const std::vector<Metric_3> reference = surface_metric(m, {.hausdorff = eps, .hmax = hmax});
  for (Index v = 0; v < m.points.size(); ++v) EXPECT_EQ(fitted[v].matrix(), reference[v].matrix()) << v;
}

TEST(SurfaceMetric, ExactCurvatureMetricFollowsTheGeometryNotTheMesh) {
  // A second cycle sees a finer mesh of the same surface: at the points both
  // meshes share, the metric from the geometry's curvatures is the same (the
  // quadric fit of the facets is not: its curvatures improve with the mesh).
  const double R = 1.0, r = 0.3, eps = 1e-3, hmax = 0.5;
  Analytic_geometry_3 g;
  g.assign(3, Analytic_surface_3::torus(Vector_3(0, 0, 0), Vector_3(0, 0, 1), R, r));
  const Mesh_data coarse = torus_grid(R, r, 24, 12), fine = torus_grid(R, r, 48, 24);
  const Surface_metric_parameters sp{.hausdorff = eps, .hmax = hmax};
  const std::vector<Metric_3> c = analytic_surface_metric(coarse, g, sp), f = analytic_surface_metric(fine, g, sp);
  const std::vector<Metric_3> cq = surface_metric(coarse, sp), fq = surface_metric(fine, sp);
  double fit_change = 0.0;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 12; ++j) {
      const Index vc = Index(i * 12 + j), vf = Index(2 * i * 24 + 2 * j);
      ASSERT_LT((at(coarse, vc) - at(fine, vf)).norm(), 1e-12);
      EXPECT_LT((c[vc].matrix() - f[vf].matrix()).norm(), 1e-9 * f[vf].matrix().norm()) << vc;
      fit_change = std::max(fit_change, (cq[vc].matrix() - fq[vf].matrix()).norm() / fq[vf].matrix().norm());
    }
  EXPECT_GT(fit_change, 1e-3);  // the fit does follow the mesh: the comparison is not vacuous
}

TEST(SurfaceMetric, PointEvaluatedFieldIsTheSameOnEveryMeshOfTheSurface) {
  // The field of --hausd with a geometry (geometric_surface_metric_field.h):
  // built from a coarse and a fine mesh of the torus, the same metric at any
  // point (on the surface, off it, far away); on the surface the vertex
  // metric of analytic_surface_metric(); off it the sizes grown by d ln β.
  const double R = 1.0, r = 0.3, eps = 1e-3, hmax = 0.5, beta = 1.3;
  auto g = std::make_shared<Analytic_geometry_3>();
  g->assign(3, Analytic_surface_3::torus(Vector_3(0, 0, 0), Vector_3(0, 0, 1), R, r));
  const Mesh_data coarse = torus_grid(R, r, 24, 12), fine = torus_grid(R, r, 48, 24);
  const Geometric_surface_metric_parameters gp{.surface = {.hausdorff = eps, .hmax = hmax}, .hgrad = beta};
  const Geometric_surface_metric_field<Analytic_geometry_3> fc(g, coarse, gp), ff(g, fine, gp);
  ASSERT_EQ(fc.curved_patches(), std::vector<int>{3});
  // In the tangent plane the vertex metric of analytic_surface_metric(); across, the turned size.
  const std::vector<Metric_3> vertex = analytic_surface_metric(fine, *g, gp.surface);
  for (Index v = 0; v < fine.points.size(); v += 7) {
    const Metric_3 m = metric_at(ff, at(fine, v));
    const Surface_curvature c = g->curvature(3, at(fine, v));
    for (const Vector_3& t : {c.d_max, c.d_min, Vector_3((c.d_max + c.d_min).normalized())})
      EXPECT_NEAR(t.dot(m.matrix() * t), t.dot(vertex[v].matrix() * t), 1e-9 * vertex[v].matrix().norm()) << v;
    EXPECT_GT(c.normal.dot(m.matrix() * c.normal), 1.0001 / (hmax * hmax)) << v;
  }
  // turned_size against the least of (h + s ln β) / sin(κ s) over a fine grid of arcs.
  for (const auto& [h, kappa] : {std::pair{0.27, 2.0}, std::pair{0.05, 1 / 0.3}, std::pair{3.87, 0.01}}) {
    double least = std::numeric_limits<double>::infinity();
    for (int i = 1; i < 200000; ++i) {
      const double s = i * (std::numbers::pi / kappa) / 200000;
      least = std::min(least, (h + s * std::log(beta)) / std::sin(kappa * s));
    }
    EXPECT_NEAR(turned_size(h, kappa, std::log(beta)), least, 1e-6 * least) << h << " " << kappa;
  }
  double largest_difference = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.37 * i, b = 1.13 * i, d = 0.004 * (i % 50) - 0.05;
    const Vector_3 n(std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), std::sin(b));
    const Vector_3 x = Vector_3(R * std::cos(a), R * std::sin(a), 0) + (r + d) * n;
    const Metric_3 mc = metric_at(fc, x), mf = metric_at(ff, x);
    largest_difference = std::max(largest_difference, (mc.matrix() - mf.matrix()).norm() / mf.matrix().norm());
  }
  EXPECT_LT(largest_difference, 1e-12);
  // On the outer equator, around the tube: κ = 1/r, size √(γ ε 2 r) on the
  // surface, that plus d ln β at distance d outside.
  const double h0 = std::sqrt(surface_deviation_factor * eps * 2 * r);
  for (double d : {0.0, 0.01, 0.1}) {
    const Metric_3 m = metric_at(fc, Vector_3(R + r + d, 0, 0));
    const Vector_3 around(0, 0, 1);
    EXPECT_NEAR(1 / std::sqrt(around.dot(m.matrix() * around)), h0 + d * std::log(beta), 1e-9) << d;
  }
  // Far from the torus: hmax.
  EXPECT_NEAR((metric_at(fc, Vector_3(10, 10, 10)).matrix() - Metric_3::isotropic(hmax).matrix()).norm(), 0.0, 1e-12);
  // A patch the geometry does not describe is refused.
  Mesh_data other = coarse;
  other.triangle_refs.assign(other.triangles.size(), 4);
  EXPECT_THROW((Geometric_surface_metric_field<Analytic_geometry_3>(g, other, gp)), Error);
}

TEST(SurfaceMetric, FlatPatchesAndRidgesGetHmax) {
  // Two faces of a unit cube meeting along an edge, 5×5 squares each: patches 1 and 2.
  Mesh_data m;
  const int n = 5;
  auto add = [&](const Vector_3& x) {
    m.points.push_back({x[0], x[1], x[2]});
    m.point_refs.push_back(0);
    return Index(m.points.size() - 1);
  };
  std::map<std::array<int, 3>, Index> ids;
  auto vertex = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    auto it = ids.find(key);
    return it != ids.end() ? it->second : ids[key] = add(Vector_3(i, j, k) / n);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // z = 0 face (patch 1) and x = 0 face (patch 2), sharing the edge x = z = 0.
      m.triangles.push_back({vertex(i, j, 0), vertex(i, j + 1, 0), vertex(i + 1, j, 0)});
      m.triangles.push_back({vertex(i + 1, j, 0), vertex(i, j + 1, 0), vertex(i + 1, j + 1, 0)});
      m.triangle_refs.insert(m.triangle_refs.end(), {1, 1});
      m.triangles.push_back({vertex(0, j, i), vertex(0, j, i + 1), vertex(0, j + 1, i)});
      m.triangles.push_back({vertex(0, j + 1, i), vertex(0, j, i + 1), vertex(0, j + 1, i + 1)});
      m.triangle_refs.insert(m.triangle_refs.end(), {2, 2});
    }
  Surface_metric_report report;
  const std::vector<Metric_3> metric = surface_metric(m, {.hausdorff = 1e-3, .hmax = 0.3}, &report);
  EXPECT_NEAR(report.input_deviation, 0.0, 1e-15);
  const Boundary_geometry g = boundary_geometry(m);
  int ridge = 0;
  for (Index v = 0; v < m.points.size(); ++v) {
    EXPECT_LT((metric[v].matrix() - Metric_3::isotropic(0.3).matrix()).norm(), 1e-9) << v;
    ridge += g.stars[v].size() == 2;
  }
  EXPECT_EQ(ridge, n + 1);  // the shared edge's vertices are on both patches
}

TEST(SurfaceMetric, RidgeBoundsTheFit) {
  // One patch folded along x = 0: two planar halves z = |x| tan(a) meeting at
  // a sharp edge (a = 40°: 80° between the normals), as a trailing edge meshed
  // as a single patch. Flat on both sides: every vertex must get hmax, the fit
  // never reaching across the fold.
  Mesh_data m;
  const int n = 6;
  const double slope = std::tan(40.0 * std::numbers::pi / 180.0);
  for (int j = 0; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      m.points.push_back({x, y, std::abs(x) * slope});
      m.point_refs.push_back(0);
    }
  auto id = [&](int i, int j) { return Index((i + n) + (2 * n + 1) * j); };
  for (int j = 0; j < n; ++j)
    for (int i = -n; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.triangle_refs.insert(m.triangle_refs.end(), {1, 1});
    }
  const double hmax = 0.5;
  Surface_metric_report report;
  const std::vector<Metric_3> metric = surface_metric(m, {.hausdorff = 1e-3, .hmax = hmax}, &report);
  const Boundary_geometry g = boundary_geometry(m);
  EXPECT_EQ(g.ridge_edges, std::size_t(7 * n));  // the fold's n edges and the border's 6n (one triangle each)
  for (Index v = 0; v < m.points.size(); ++v) {
    EXPECT_LT((metric[v].matrix() - Metric_3::isotropic(hmax).matrix()).norm(), 1e-6 * metric[v].matrix().norm())
        << "vertex " << v << " at x = " << m.points[v][0];
    // Fold vertices: one star per side, each with its side's normal.
    if (m.points[v][0] == 0.0 && m.points[v][1] > 0.0 && m.points[v][1] < 1.0) {
      ASSERT_EQ(g.stars[v].size(), 2u) << v;
      for (const auto& s : g.stars[v]) EXPECT_NEAR(std::abs(s.normal[0]), std::sin(40.0 * std::numbers::pi / 180.0), 1e-12);
    }
  }
  // Without ridges inside patches (angle 180°) the fit reaches across the fold
  // and the fold vertices get a size far below hmax: what the ridge prevents.
  const std::vector<Metric_3> across = surface_metric(m, {.hausdorff = 1e-3, .hmax = hmax, .ridge_angle_degrees = 180.0});
  const Index fold = id(0, n / 2);
  EXPECT_GT(across[fold].eigen().values.maxCoeff(), 100.0 / (hmax * hmax));
}

TEST(SurfaceMetric, HminBoundsTheSurfaceSizes) {
  // A small sphere and a tolerance it cannot meet above hmin: sizes stop at hmin.
  const Mesh_data m = icosphere(2, 0.1);
  const std::vector<Metric_3> metric = surface_metric(m, {.hausdorff = 1e-6, .hmin = 0.05, .hmax = 1.0});
  for (Index v = 0; v < m.points.size(); ++v) EXPECT_LE(metric[v].eigen().values.maxCoeff(), 1.0 / (0.05 * 0.05) * (1 + 1e-9));
}

TEST(SurfaceMetric, OwnDeviationIsTheSagitta) {
  // Sagitta of a chord of length h on a circle of radius R: h²/(8R) (to O(h⁴)).
  const double radius = 1.0;
  const Mesh_data m = icosphere(3, radius);
  double longest = 0.0;
  for (const auto& t : m.triangles)
    for (int c = 0; c < 3; ++c) longest = std::max(longest, (at(m, t[c]) - at(m, t[(c + 1) % 3])).norm());
  Surface_metric_report report;
  const std::vector<Metric_3> own = surface_metric(m, {.hmax = 1.0}, &report);
  EXPECT_NEAR(report.input_deviation, longest * longest / (8 * radius), 0.1 * longest * longest / (8 * radius));
  EXPECT_DOUBLE_EQ(report.hausdorff, report.input_deviation);
  // With ε the mesh's own deviation, sizes are about the mesh's (h² = ε/|s| = h_max²/4 · 2R/R...):
  // the tangential size √(ε/|s|) = √(2R · h²/(8R)) = h/2.
  const double size = 1.0 / std::sqrt(own[0].eigen().values.maxCoeff());
  EXPECT_NEAR(size, longest / 2, 0.15 * longest);
}

TEST(SurfaceMetric, BadInputIsAnError) {
  Mesh_data m = icosphere(0, 1.0);
  EXPECT_THROW(surface_metric(m, {.hausdorff = 1e-3, .hmax = 0.0}), Error);
  EXPECT_THROW(surface_metric(m, {.hausdorff = -1.0, .hmax = 1.0}), Error);
  EXPECT_THROW(surface_metric(m, {.hausdorff = 1e-3, .hmin = 2.0, .hmax = 1.0}), Error);
  Mesh_data bad = m;
  bad.triangles[3][1] = Index(bad.points.size());
  try {
    surface_metric(bad, {.hausdorff = 1e-3, .hmax = 1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boundary triangle 4 has vertex"), std::string::npos) << e.what();
  }
  bad = m;
  bad.triangles[0] = {0, 0, 1};
  EXPECT_THROW(surface_metric(bad, {.hausdorff = 1e-3, .hmax = 1.0}), Error);
}
