// Tests of geometry/reference_surface_3.h: closest points on a triangulated
// surface per patch (on the facets, closest, with the facet's normal), STL
// input, bad input, and the Surface_geometry_3 concept.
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
