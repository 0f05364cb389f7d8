// Tests of geometry/reference_surface_3.h: closest points on a triangulated
// surface per patch (on the facets, closest, with the facet's normal), STL
// input, bad input, the Surface_geometry_3 concept, and the curved (PN
// triangle) interpolation of the facets.
#include <Anisotropic_remeshing_3/geometry/reference_surface_3.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

using namespace Anisotropic_remeshing_3;

namespace {

// The unit cube's surface: 12 triangles, patch = side (1..6, as the UGAWG cube).
Mesh_data cube_surface() {
  Mesh_data m;
  for (int k = 0; k < 8; ++k) m.points.push_back({double(k & 1), double((k >> 1) & 1), double((k >> 2) & 1)});
  auto quad = [&](Index a, Index b, Index c, Index d, int ref) {
    m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
    m.triangle_refs.insert(m.triangle_refs.end(), {ref, ref});
  };
  quad(0, 4, 6, 2, 1);  // x = 0
  quad(1, 3, 7, 5, 2);  // x = 1
  quad(0, 1, 5, 4, 3);  // y = 0
  quad(2, 6, 7, 3, 4);  // y = 1
  quad(0, 2, 3, 1, 5);  // z = 0
  quad(4, 5, 7, 6, 6);  // z = 1
  return m;
}

struct Broken_geometry {  // no has_patch
  Surface_projection project(int, const Vector_3& p) const { return {p, Vector_3(0, 0, 1)}; }
};

}  // namespace

static_assert(Surface_geometry_3<Reference_surface_3>);
static_assert(Surface_geometry_3<Analytic_geometry_3>);
static_assert(!Surface_geometry_3<Broken_geometry>);

TEST(ReferenceSurface, ClosestPointPerPatch) {
  const Reference_surface_3 s(cube_surface());
  for (int id = 1; id <= 6; ++id) {
    EXPECT_TRUE(s.has_patch(id));
    EXPECT_EQ(s.number_of_triangles(id), 2u);
  }
  EXPECT_FALSE(s.has_patch(7));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int k = 0; k < 500; ++k) {
    const Vector_3 p(u(rng), u(rng), u(rng));
    // Patch 5 is the square z = 0, 0 <= x, y <= 1: the closest point clamps x, y and sets z = 0.
    const Surface_projection q = s.project(5, p);
    const Vector_3 expected(std::clamp(p[0], 0.0, 1.0), std::clamp(p[1], 0.0, 1.0), 0.0);
    EXPECT_LT((q.point - expected).norm(), 1e-12) << p.transpose();
    EXPECT_NEAR(std::abs(q.normal[2]), 1.0, 1e-15);
    // Patch 2 is x = 1.
    EXPECT_NEAR(s.project(2, p).point[0], 1.0, 1e-15);
  }
  EXPECT_THROW(s.project(9, Vector_3::Zero()), Error);
}

TEST(ReferenceSurface, StlInput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ar3_reference_surface_test";
  std::filesystem::create_directories(dir);
  const std::string stl = (dir / "tet.stl").string();
  {
    std::ofstream f(stl);
    f << "solid tet\n";
    const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : faces) {
      f << " facet normal 0 0 0\n  outer loop\n";
      for (int c : t) f << "   vertex " << v[c][0] << " " << v[c][1] << " " << v[c][2] << "\n";
      f << "  endloop\n endfacet\n";
    }
    f << "endsolid tet\n";
  }
  const Reference_surface_3 s = Reference_surface_3::from_stl(stl);
  EXPECT_TRUE(s.has_patch(1));
  EXPECT_EQ(s.number_of_triangles(1), 4u);
  // Below the z = 0 facet: projects onto it.
  EXPECT_LT((s.project(1, Vector_3(0.2, 0.2, -1)).point - Vector_3(0.2, 0.2, 0)).norm(), 1e-12);
  // Beyond the slanted facet x + y + z = 1: along its normal.
  const Surface_projection q = s.project(1, Vector_3(1, 1, 1));
  EXPECT_LT((q.point - Vector_3(1, 1, 1) / 3.0).norm(), 1e-12);
  EXPECT_LT(std::abs(std::abs(q.normal.dot(Vector_3(1, 1, 1).normalized())) - 1.0), 1e-12);

  EXPECT_THROW(Reference_surface_3::from_stl((dir / "missing.stl").string()), Error);
  const std::string empty = (dir / "empty.stl").string();
  std::ofstream(empty) << "solid nothing\nendsolid nothing\n";
  EXPECT_THROW(Reference_surface_3::from_stl(empty), Error);
  std::filesystem::remove_all(dir);
}

TEST(ReferenceSurface, BadInputIsAnError) {
  Mesh_data m = cube_surface();
  m.triangles[3][2] = 99;
  try {
    Reference_surface_3 s(m, "surf.mesh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "surf.mesh: triangle 4 has vertex 100 of 8");
  }
  m = cube_surface();
  m.triangles[0] = {0, 1, 1};
  EXPECT_THROW(Reference_surface_3 s(m), Error);
  EXPECT_THROW(Reference_surface_3 s(Mesh_data{}), Error);
}

namespace {

// The side of the cylinder x² + y² = 0.5², 0 ≤ z ≤ 1, as 12 × 4 quads split
// in two (patch 1): chords of 30°, whose sagitta 0.5 (1 − cos 15°) = 1.70e-2
// is the facets' distance from the cylinder.
Mesh_data cylinder_surface() {
  Mesh_data m;
  const int nt = 12, nz = 4;
  for (int k = 0; k <= nz; ++k)
    for (int i = 0; i < nt; ++i) {
      const double a = 2.0 * std::acos(-1.0) * i / nt;
      m.points.push_back({0.5 * std::cos(a), 0.5 * std::sin(a), double(k) / nz});
    }
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nt; ++i) {
      const Index a = k * nt + i, b = k * nt + (i + 1) % nt, c = a + nt, d = b + nt;
      m.triangles.push_back({a, b, d}), m.triangles.push_back({a, d, c});
      m.triangle_refs.insert(m.triangle_refs.end(), {1, 1});
    }
  return m;
}

}  // namespace

// Curved: the lifted points lie on the cubic (PN) triangles, which interpolate
// the input vertices and, on the cylinder, come within a tenth of the facets'
// distance to it (measured here: the largest |r − 0.5| over 2000 points near
// the surface); on the planar cube patches the two interpolations agree.
TEST(ReferenceSurface, CurvedInterpolationIsCloserToTheSmoothSurface) {
  const Mesh_data m = cylinder_surface();
  const Reference_surface_3 flat(m), curved(m, "cylinder", Reference_surface_3::Interpolation::curved);
  EXPECT_FALSE(flat.curved());
  EXPECT_TRUE(curved.curved());
  for (const auto& x : m.points) {
    const Vector_3 p(x[0], x[1], x[2]);
    EXPECT_LT((curved.project(1, p).point - p).norm(), 1e-15);
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::acos(-1.0)), z(0.05, 0.95), r(0.45, 0.55);
  double flat_error = 0.0, curved_error = 0.0, normal_error = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double a = angle(rng), rr = r(rng);
    const Vector_3 p(rr * std::cos(a), rr * std::sin(a), z(rng));
    const Surface_projection qf = flat.project(1, p), qc = curved.project(1, p);
    flat_error = std::max(flat_error, std::abs(std::hypot(qf.point[0], qf.point[1]) - 0.5));
    curved_error = std::max(curved_error, std::abs(std::hypot(qc.point[0], qc.point[1]) - 0.5));
    const Vector_3 radial = Vector_3(qc.point[0], qc.point[1], 0).normalized();
    normal_error = std::max(normal_error, std::acos(std::min(1.0, std::abs(qc.normal.dot(radial)))));
  }
  EXPECT_GT(flat_error, 1.5e-2);
  EXPECT_LT(flat_error, 1.71e-2);
  EXPECT_LT(curved_error, 0.1 * flat_error) << "curved " << curved_error << ", facets " << flat_error;
  EXPECT_LT(normal_error, 0.05) << "radians";  // the facets' normals are off by up to 15° = 0.26

  const Reference_surface_3 cube(cube_surface(), "cube", Reference_surface_3::Interpolation::curved);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Vector_3 p(u(rng), u(rng), u(rng));
    const Vector_3 expected(std::clamp(p[0], 0.0, 1.0), std::clamp(p[1], 0.0, 1.0), 0.0);
    EXPECT_LT((cube.project(5, p).point - expected).norm(), 1e-12) << p.transpose();
  }
}
