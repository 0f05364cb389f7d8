// Tests of metric_fields/boundary_layer_metric.h: the unit metric of a
// triangle (system (S)) by hand, the Log-Euclidean vertex average, the growth
// laws, eq. 11 and the field on the sphere in a box, bad input.
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/bounded_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/intersection_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

using namespace Anisotropic_remeshing_3;

namespace {
const Tet_mesh_3& sphere_in_box() {
  static const Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/sphere-in-box.mesh"));
  return mesh;
}
void expect_near(const Metric_3& a, const Metric_3& b, double tol) {
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.components()[i], b.components()[i], tol) << "component " << i;
}
}  // namespace

// (0,0,0), (1,0,0), (0,2,0): a = 1 (e1 = (1,0)), c = 1/4 (e3 = (0,−2)),
// e2 = (−1,2): a − 4b + 4c = 1 so b = 1/4. det = 3/16, mean size (3/16)^(−1/4).
TEST(BoundaryLayerMetric, TriangleUnitMetricByHand) {
  const Metric_3 m = triangle_unit_metric({0, 0, 0}, {1, 0, 0}, {0, 2, 0});
  const double hn2 = std::sqrt(3.0 / 16.0);  // h̄⁻² = det^(1/2)
  expect_near(m, Metric_3(Symmetric_3{{1.0, 0.25, 0.25, 0, 0, hn2}}), 1e-14);
  // Any triangle: its three edges have unit length in M_K.
  const Vector_3 a(0.3, -0.1, 0.7), b(1.1, 0.4, 0.2), c(-0.2, 0.9, 1.3);
  const Metric_3 k = triangle_unit_metric(a, b, c);
  EXPECT_TRUE(k.is_spd());
  for (const Vector_3& e : {Vector_3(b - a), Vector_3(c - b), Vector_3(a - c)}) EXPECT_NEAR(k.length(e), 1.0, 1e-12);
  // Equilateral of side h: h⁻² I.
  const double h = 0.01;
  expect_near(triangle_unit_metric({0, 0, 0}, {h, 0, 0}, {h / 2, h * std::sqrt(3.0) / 2, 0}), Metric_3::isotropic(h),
              1e-8);
  EXPECT_THROW(triangle_unit_metric({0, 0, 0}, {1, 0, 0}, {2, 0, 0}), Error);
}

TEST(BoundaryLayerMetric, GrowthLaws) {
  Boundary_layer_law g{Boundary_layer_law::Kind::geometric, 1e-5, 1.2, 10};
  for (int k = 0; k <= 10; ++k) {
    const double y = 1e-5 * (std::pow(1.2, k) - 1) / 0.2;
    EXPECT_NEAR(g.layer_height(k), y, 1e-15) << k;
    EXPECT_NEAR(g.normal_size(y), 1e-5 * std::pow(1.2, k), 1e-16) << k;
  }
  EXPECT_NEAR(g.thickness(), 1e-5 * (std::pow(1.2, 10) - 1) / 0.2, 1e-15);
  Boundary_layer_law q1{Boundary_layer_law::Kind::geometric, 0.1, 1.0, 3};
  EXPECT_NEAR(q1.layer_height(3), 0.3, 1e-15);
  Boundary_layer_law e{Boundary_layer_law::Kind::exponential, 1e-3, 2.0, 0};
  EXPECT_NEAR(e.normal_size(0.5), 1e-3 * std::exp(1.0), 1e-15);
  EXPECT_NEAR(e.layer_height(2), 1e-3 + 1e-3 * std::exp(2e-3), 1e-15);
  EXPECT_TRUE(std::isinf(e.thickness()));
  EXPECT_NO_THROW(g.check());
  EXPECT_THROW((Boundary_layer_law{Boundary_layer_law::Kind::geometric, 0.0, 1.2, 1}.check()), Error);
  EXPECT_THROW((Boundary_layer_law{Boundary_layer_law::Kind::geometric, -1e-5, 1.2, 1}.check()), Error);
  EXPECT_THROW((Boundary_layer_law{Boundary_layer_law::Kind::geometric, 1e-5, 0.9, 1}.check()), Error);
  EXPECT_THROW((Boundary_layer_law{Boundary_layer_law::Kind::exponential, 1e-5, -1.0, 1}.check()), Error);
  EXPECT_THROW((Boundary_layer_law{Boundary_layer_law::Kind::geometric, 1e-5, 1.2, -1}.check()), Error);
  try {
    Boundary_layer_law{Boundary_layer_law::Kind::geometric, 1e-5, 0.5, 1}.check();
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("q must be >= 1"), std::string::npos) << x.what();
  }
}

// Eq. 11: the restriction of M_bl to the plane ⊥ n is that of M_P, the size
// along n is h_n(Φ), and beyond the thickness the field is hmax⁻² I.
TEST(BoundaryLayerMetric, Equation11) {
  Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Vector_3(1, 2, 3).normalized()).toRotationMatrix();
  const Metric_3 mp = Metric_3::from_sizes(r, {0.1, 0.2, 0.3});
  const Vector_3 n = Vector_3(0.2, -0.5, 1.0).normalized();
  const Boundary_layer_law law{Boundary_layer_law::Kind::geometric, 1e-4, 1.3, 5};
  const double phi = law.layer_height(3);
  const Metric_3 m = boundary_layer_metric(phi, n, mp, law, 10.0);
  EXPECT_NEAR(1.0 / m.length(n), 1e-4 * std::pow(1.3, 3), 1e-12);
  const auto [u, v] = boundary_layer_detail::plane_frame(n);
  for (const Vector_3& t : {u, v, Vector_3((u + 2 * v).normalized())}) {
    EXPECT_NEAR(m.squared_length(t), mp.squared_length(t), 1e-9 * mp.squared_length(t));
  }
  EXPECT_NEAR(n.dot(m.matrix() * u), 0.0, 1e-6);  // n is an eigenvector
  // hmax caps the sizes.
  const Metric_3 capped = boundary_layer_metric(phi, n, Metric_3::isotropic(5.0), law, 1.0);
  EXPECT_NEAR(capped.length(u), 1.0, 1e-9);
  // Off beyond the layers.
  expect_near(boundary_layer_metric(law.thickness() * 1.01, n, mp, law, 2.0), Metric_3::isotropic(2.0), 1e-15);
}

// The field on the sphere in a box (body 7): at vertices and at new points
// the normal size follows the law; at body vertices M_P is the area-weighted
// Log-Euclidean mean of the triangles' unit metrics; it intersects and grades.
TEST(BoundaryLayerMetric, FieldOnTheSphere) {
  const Tet_mesh_3& mesh = sphere_in_box();
  const int body_id[] = {7};
  const auto body_ptr = std::make_shared<const Body_surface>(mesh, body_id);
  const Body_surface& body = *body_ptr;
  const auto map_ptr = std::make_shared<const Distance_map>(distance_map(mesh, body));
  const Distance_map& map = *map_ptr;
  const Boundary_layer_law law{Boundary_layer_law::Kind::geometric, 0.01, 1.2, 10};
  const Boundary_layer_metric_field field(body_ptr, map_ptr, law, 0.5);
  static_assert(Metric_field_3<Boundary_layer_metric_field>);

  // M_P by hand at one body vertex.
  const Index p = body.vertices()[5];
  Symmetric_3 s{{0, 0, 0, 0, 0, 0}};
  double area = 0.0;
  for (Index k = 0; k < body.size(); ++k) {
    const auto& t = body.triangles()[k];
    if (t[0] != p && t[1] != p && t[2] != p) continue;
    const double a = 0.5 * body.area_normal(k).norm();
    s += a * triangle_unit_metric(body.point(t[0]), body.point(t[1]), body.point(t[2])).log();
    area += a;
  }
  expect_near(field.body_vertex_metric(p), Metric_3::exp((1.0 / area) * s), 1e-9 * field.body_vertex_metric(p).matrix().norm());
  // The tangential sizes of M_P are those of the surface mesh (≈ its edge lengths).
  const Vector_3 hp = field.body_vertex_metric(p).sizes();
  EXPECT_GT(hp[2], 0.03);
  EXPECT_LT(hp[0], 0.3);

  // At a vertex: the size along its normal is h_n(Φ).
  std::size_t checked = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    const Metric_3 m = metric_at_vertex(field, v, mesh.point(v));
    ASSERT_TRUE(m.is_spd()) << v;
    if (map.phi[v] > law.thickness()) {
      expect_near(m, Metric_3::isotropic(0.5), 1e-15);
      continue;
    }
    EXPECT_NEAR(1.0 / m.length(field.vertex_normal(v)), std::min(0.5, law.normal_size(map.phi[v])), 1e-9) << v;
    ++checked;
  }
  EXPECT_GT(checked, body.vertices().size() - 1);
  // At a new point on the radius of a body vertex, at height y_4.
  const Vector_3 x = body.point(p) + law.layer_height(4) * body.point(p).normalized();
  const Metric_3 mx = field.interpolate(x, {}, {});
  const Body_closest_point c = body.closest(x);
  EXPECT_NEAR(1.0 / mx.length((x - c.point).normalized()), law.normal_size(c.distance), 1e-12);
  EXPECT_NEAR(c.distance, law.layer_height(4), 1e-3 * law.layer_height(4));
  expect_near(field.at({0.9, 0.9, 0.9}), Metric_3::isotropic(0.5), 1e-15);

  // Intersects with another field, grades.
  const Analytic_metric_field iso([](const Vector_3&) { return Metric_3::isotropic(0.1); });
  const Intersection_metric_field both(field, iso);
  std::vector<Metric_3> metrics;
  std::vector<Vector_3> points;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    metrics.push_back(metric_at_vertex(both, v, mesh.point(v)));
    points.push_back(mesh.point(v));
    EXPECT_LE(metrics.back().sizes()[0], 0.1 * (1 + 1e-9));
  }
  const Mesh_data data = mesh.to_mesh_data();
  // q = 1.2 grows sizes with slope 0.2 < ln 1.5: already graded at β = 1.5, not at β = 1.1.
  EXPECT_EQ(gradate(metrics, points, unique_edges(data.tetrahedra), {.beta = 1.5}), 0);
  EXPECT_GE(gradate(metrics, points, unique_edges(data.tetrahedra), {.beta = 1.1}), 1);
  for (const Metric_3& m : metrics) EXPECT_TRUE(m.is_spd());

  EXPECT_THROW(Boundary_layer_metric_field(body_ptr, map_ptr, law, 0.0), Error);
  EXPECT_THROW(Boundary_layer_metric_field(body_ptr, map_ptr, Boundary_layer_law{Boundary_layer_law::Kind::geometric, 0.0, 1.2, 1}, 1.0), Error);
}

namespace {
/// A boundary-layer field, intersected and bounded, whose body and distance
/// map exist only inside this function: the field holds them (it referred
/// to them before, and this returned a field of dangling references).
auto returned_boundary_layer_field(const Tet_mesh_3& mesh, const Boundary_layer_law& law) {
  const int body_id[] = {7};
  auto body = std::make_shared<const Body_surface>(mesh, body_id);
  auto map = std::make_shared<const Distance_map>(distance_map(mesh, *body));
  return Bounded_metric_field(
      Intersection_metric_field(Boundary_layer_metric_field(std::move(body), std::move(map), law, 0.5),
                                Analytic_metric_field([](const Vector_3&) { return Metric_3::isotropic(0.2); })),
      0.0, std::numeric_limits<double>::infinity(), 0.0);
}
}  // namespace

TEST(BoundaryLayerMetric, AFieldBuiltInAFunctionHoldsWhatItCombines) {
  const Tet_mesh_3& mesh = sphere_in_box();
  const Boundary_layer_law law{Boundary_layer_law::Kind::geometric, 0.01, 1.2, 10};
  const auto returned = returned_boundary_layer_field(mesh, law);
  const int body_id[] = {7};
  const Body_surface body(mesh, body_id);
  // At vertices and at new points: the layer's metric ∩ 0.2⁻² I, as built here.
  std::size_t finer = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); v += 7) {
    const Metric_3 m = metric_at_vertex(returned, v, mesh.point(v));
    const Body_closest_point c = body.closest(mesh.point(v));
    ASSERT_TRUE(m.is_spd()) << v;
    EXPECT_LE(m.sizes().maxCoeff(), 0.2 * (1 + 1e-9)) << v;
    if (c.distance < law.thickness() && law.normal_size(c.distance) < 0.2) ++finer;
    const Vector_3 x = mesh.point(v) + Vector_3(1e-3, -2e-3, 1.5e-3);
    const Body_closest_point cx = body.closest(x);
    const Metric_3 mx = returned.interpolate(x, {}, {});
    if (cx.distance > 1e-6 && cx.distance < law.thickness())
      EXPECT_NEAR(1.0 / mx.length((x - cx.point).normalized()), std::min(0.2, law.normal_size(cx.distance)),
                  1e-7 * 0.2)
          << v;
  }
  EXPECT_GT(finer, 0u);
}

TEST(BoundaryLayerMetric, PatchIdLists) {
  EXPECT_EQ(parse_patch_ids("7"), std::vector<int>({7}));
  EXPECT_EQ(parse_patch_ids("1,2,7"), std::vector<int>({1, 2, 7}));
  for (const char* bad : {"", "7,", "a", "1,,2", "3x"}) EXPECT_THROW(parse_patch_ids(bad), Error) << bad;
}
