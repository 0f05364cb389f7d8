// Tests of metric_fields/cad_surface_metric.h: the CAD faces' principal
// curvatures, the eq. 10 metric built from them, and how the quadric fit of
// surface_metric.h compares on the UGAWG cube-cylinder (doc/cad.md quotes the
// numbers printed here).
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/cad_surface_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/geometric_surface_metric_field.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace ar3 = Anisotropic_remeshing_3;

// The LeakSanitizer suppressions for OpenCASCADE's static tables are defined
// once for the test program (ar3_cad_tests), in geometry_cad_geometry_3_test.cpp.
using ar3::Vector_3;

namespace {

const std::string cad_data = AR3_DATA_DIR;

struct Case {
  ar3::Mesh_data mesh;
  std::unique_ptr<ar3::Cad_geometry_3> geometry;
};
const Case& cube_cylinder() {
  static const Case c = [] {
    Case k;
    k.mesh = ar3::io::read_mesh(cad_data + "/cube-cylinder.mesh");
    k.geometry = std::make_unique<ar3::Cad_geometry_3>(cad_data + "/cube-cylinder.step", k.mesh);
    return k;
  }();
  return c;
}

/// The vertices on patch `patch` only.
std::vector<ar3::Index> vertices_only_on(const ar3::Mesh_data& mesh, int patch) {
  std::vector<std::set<int>> patches(mesh.points.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (ar3::Index v : mesh.triangles[t]) patches[v].insert(mesh.triangle_refs[t]);
  std::vector<ar3::Index> out;
  for (ar3::Index v = 0; v < mesh.points.size(); ++v)
    if (patches[v].size() == 1 && *patches[v].begin() == patch) out.push_back(v);
  return out;
}

}  // namespace

TEST(CadCurvature, CylinderAndPlane) {
  const ar3::Cad_model_3& m = cube_cylinder().geometry->model();
  // Face 5: radius 0.5, so principal curvatures ±2 around and 0 along z.
  const ar3::Cad_location l = m.project_on_face(5, Vector_3(0.3, 0.4, 0.5));
  const ar3::Cad_curvature c = m.curvature(5, l.u, l.v);
  ASSERT_TRUE(c.defined);
  const double around = std::abs(c.k_max) > std::abs(c.k_min) ? c.k_max : c.k_min;
  const double along = std::abs(c.k_max) > std::abs(c.k_min) ? c.k_min : c.k_max;
  const Vector_3 d_along = std::abs(c.k_max) > std::abs(c.k_min) ? c.d_min : c.d_max;
  EXPECT_NEAR(std::abs(around), 2.0, 1e-12);
  EXPECT_NEAR(along, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(d_along[2]), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(c.normal.dot(Vector_3(0.6, 0.8, 0))), 1.0, 1e-12);
  // A plane: flat.
  const ar3::Cad_curvature p = m.curvature(2, 0.5, 0.5);
  ASSERT_TRUE(p.defined);
  EXPECT_NEAR(p.k_max, 0.0, 1e-14);
  EXPECT_NEAR(p.k_min, 0.0, 1e-14);
}

TEST(CadSurfaceMetric, EigenvaluesFromTheCurvatures) {
  const Case& k = cube_cylinder();
  const double eps = 1e-3, hmax = 0.1;
  ar3::Surface_metric_report r;
  const std::vector<ar3::Metric_3> metrics =
      ar3::cad_surface_metric(k.mesh, *k.geometry, {.hausdorff = eps, .hmax = hmax}, &r);
  EXPECT_EQ(r.hausdorff, eps);
  EXPECT_EQ(r.unfitted, 0u);
  const std::vector<ar3::Index> cylinder = vertices_only_on(k.mesh, 5);
  ASSERT_GT(cylinder.size(), 50u);
  for (ar3::Index v : cylinder) {
    const Vector_3 x(k.mesh.points[v][0], k.mesh.points[v][1], k.mesh.points[v][2]);
    const Vector_3 around = Vector_3(-x[1], x[0], 0).normalized(), radial = Vector_3(x[0], x[1], 0).normalized();
    const ar3::Matrix_3 M = metrics[v].matrix();
    // Around: (κ/2)/(γ ε) = (2/2)/(1.5e-3) = 1000/1.5; along z and normal: hmax⁻² = 100.
    EXPECT_NEAR(around.dot(M * around), 1000.0 / 1.5, 1e-9 * 1000) << v;
    EXPECT_NEAR(M(2, 2), 100.0, 1e-9 * 100) << v;
    EXPECT_NEAR(radial.dot(M * radial), 100.0, 1e-9 * 100) << v;
  }
  // Vertices on planes only: hmax⁻² I.
  for (ar3::Index v : vertices_only_on(k.mesh, 1)) EXPECT_NEAR((metrics[v].matrix() - 100.0 * ar3::Matrix_3::Identity()).norm(), 0.0, 1e-9);
}

TEST(CadSurfaceMetric, PointEvaluatedFieldFromTheCadFaces) {
  // --surface-field on a CAD model: only the cylinder constrains the field; on
  // it the vertex metric of cad_surface_metric(); off it the size around grows
  // by d ln β along the radius; far from it hmax.
  const Case& k = cube_cylinder();
  const double eps = 1e-3, hmax = 0.1, beta = 1.3;
  auto g = std::make_shared<const ar3::Cad_geometry_3>(cad_data + "/cube-cylinder.step", k.mesh);
  const ar3::Geometric_surface_metric_parameters gp{.surface = {.hausdorff = eps, .hmax = hmax}, .hgrad = beta};
  const ar3::Geometric_surface_metric_field<ar3::Cad_geometry_3> field(g, k.mesh, gp);
  EXPECT_EQ(field.curved_patches(), std::vector<int>{5});
  const std::vector<ar3::Metric_3> vertex = ar3::cad_surface_metric(k.mesh, *k.geometry, gp.surface);
  const double h0 = std::sqrt(1.5 * eps);  // around: (κ/2)/(γ ε) = 1/(1.5e-3)
  for (ar3::Index v : vertices_only_on(k.mesh, 5)) {
    const Vector_3 x(k.mesh.points[v][0], k.mesh.points[v][1], k.mesh.points[v][2]);
    EXPECT_LT((ar3::metric_at(field, x).matrix() - vertex[v].matrix()).norm(), 1e-9 * vertex[v].matrix().norm()) << v;
    const Vector_3 radial = Vector_3(x[0], x[1], 0).normalized(), around = Vector_3(-x[1], x[0], 0).normalized();
    for (double d : {0.01, 0.05}) {
      const ar3::Matrix_3 m = ar3::metric_at(field, x + d * radial).matrix();
      EXPECT_NEAR(1 / std::sqrt(around.dot(m * around)), h0 + d * std::log(beta), 1e-9) << v << " " << d;
    }
  }
  EXPECT_NEAR((ar3::metric_at(field, Vector_3(1, 1, 0.5)).matrix() - 100.0 * ar3::Matrix_3::Identity()).norm(), 0.0, 1e-9);
}

TEST(CadSurfaceMetric, ConeApexHasNoCurvature) {
  const ar3::Mesh_data mesh = ar3::io::read_mesh(cad_data + "/cone-cone.meshb");
  const ar3::Cad_geometry_3 g(cad_data + "/cone-cone.step", mesh);
  ar3::Surface_metric_report r;
  const std::vector<ar3::Metric_3> metrics = ar3::cad_surface_metric(mesh, g, {.hausdorff = 1e-3, .hmax = 0.1}, &r);
  // The two apexes (1, 1, 0) and (1, 1, 0.2), each on one cone face.
  EXPECT_EQ(r.unfitted, 2u);
  for (const auto& m : metrics) EXPECT_TRUE(m.matrix().allFinite());
}

TEST(CadSurfaceMetric, QuadricFitAgainstTheCadCurvature) {
  // On the cylinder patch of the UGAWG tessellation, the half curvature
  // around (exactly 1 from the CAD) against the quadric fit's largest
  // |eigenvalue| of S, and the metric's eigenvalue around against 1000/γ.
  const Case& k = cube_cylinder();
  const ar3::Boundary_geometry bg = ar3::boundary_geometry(k.mesh);
  const std::vector<ar3::Metric_3> quadric = ar3::surface_metric(k.mesh, {.hausdorff = 1e-3, .hmax = 0.1});
  double worst = 0.0, sum = 0.0, worst_metric = 0.0;
  std::size_t n = 0;
  for (ar3::Index v : vertices_only_on(k.mesh, 5)) {
    const ar3::Local_quadric q = ar3::fit_local_quadric(k.mesh, bg, v, *bg.star(v, 5));
    ASSERT_TRUE(q.fitted);
    Eigen::Matrix2d s;
    s << q.a, 0.5 * q.c, 0.5 * q.c, q.b;
    const double half_kappa = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s).eigenvalues().cwiseAbs().maxCoeff();
    const ar3::Cad_curvature c = ar3::cad_vertex_curvature(k.mesh, *k.geometry, v, 5);
    const double cad = 0.5 * std::max(std::abs(c.k_max), std::abs(c.k_min));
    ASSERT_NEAR(cad, 1.0, 1e-12);
    const double e = std::abs(half_kappa - cad) / cad;
    worst = std::max(worst, e), sum += e, ++n;
    const Vector_3 x(k.mesh.points[v][0], k.mesh.points[v][1], k.mesh.points[v][2]);
    const Vector_3 around = Vector_3(-x[1], x[0], 0).normalized();
    worst_metric = std::max(worst_metric, std::abs(around.dot(quadric[v].matrix() * around) * 1.5 - 1000.0) / 1000.0);
  }
  std::printf("cylinder patch, %zu vertices: quadric fit's half curvature vs the CAD's: mean relative error %.4f, "
              "max %.4f; metric eigenvalue around: max relative error %.4f\n",
              n, sum / double(n), worst, worst_metric);
  // Measured (Release, 2026-12-16): mean 0.0237, max 0.2948 (at vertices next
  // to the ridges, whose stars are one-sided), metric 0.1543. Close on
  // average, not exact: the fit sees the facets, the CAD the surface.
  EXPECT_LT(sum / double(n), 0.05);
  EXPECT_LT(worst, 0.40);
  EXPECT_GT(worst, 0.01);
}
