// Tests of geometry/geometry_file.h: every surface type parsed, comments and
// case, and every error naming the file and line; binding to a mesh refuses
// a patch the mesh does not have.
#include <Anisotropic_remeshing_3/geometry/geometry_file.h>

#include <gtest/gtest.h>

#include <numbers>
#include <string>

using namespace Anisotropic_remeshing_3;

namespace {

// The message of the Error thrown by parse_geometry(text), or "" if none.
std::string error_of(const std::string& text) {
  try {
    parse_geometry(text, "g.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GeometryFile, EverySurfaceType) {
  const Analytic_geometry_3 g = parse_geometry(
      "# the cube-cylinder case\n"
      "patch 5 cylinder 0 0 0  0 0 1  0.25   # the hole\n"
      "\n"
      "PATCH 1 Plane 0 0 0 0 0 -1\n"
      "patch 2 sphere 0.5 0.5 0.5 0.3\n"
      "patch 3 cone 0 0 0 0 0 1 30\n"
      "patch 4 torus 0 0 0 0 0 1 1 0.25\n",
      "g.txt");
  ASSERT_EQ(g.surfaces().size(), 5u);
  EXPECT_EQ(g.surface(5).name(), "cylinder");
  EXPECT_EQ(g.surface(1).name(), "plane");
  EXPECT_EQ(g.surface(2).name(), "sphere");
  EXPECT_EQ(g.surface(3).name(), "cone");
  EXPECT_EQ(g.surface(4).name(), "torus");
  EXPECT_NEAR(g.project(5, Vector_3(1, 0, 0)).point[0], 0.25, 1e-15);
  EXPECT_NEAR(g.project(1, Vector_3(1, 2, 3)).point[2], 0.0, 1e-15);
  EXPECT_NEAR((g.project(2, Vector_3(0.5, 0.5, 2)).point - Vector_3(0.5, 0.5, 0.8)).norm(), 0.0, 1e-15);
  // 30° cone: the generator through (sin 30°, 0, cos 30°).
  const Vector_3 on_cone = g.project(3, Vector_3(0.5, 0, 0.866)).point;
  EXPECT_NEAR(std::atan2(on_cone[0], on_cone[2]), std::numbers::pi / 6, 1e-12);
  EXPECT_NEAR(g.project(4, Vector_3(2, 0, 0)).point[0], 1.25, 1e-15);
}

TEST(GeometryFile, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(error_of("patch 5 cylinder 0 0 0 0 0 1 0.25\n"), "");
  EXPECT_EQ(error_of("\n\npatch 5 ellipsoid 0 0 0 1 1 1\n"),
            "g.txt:3: unknown surface type 'ellipsoid' (expected plane, sphere, cylinder, cone or torus)");
  EXPECT_EQ(error_of("patch 5 cylinder 0 0 0 0 0 1\n"), "g.txt:1: cylinder needs 7 numbers, got 6");
  EXPECT_EQ(error_of("patch 5 sphere 0 0 0 x\n"), "g.txt:1: 'x' is not a finite number");
  EXPECT_EQ(error_of("patch 5 sphere 0 0 0 nan\n"), "g.txt:1: 'nan' is not a finite number");
  EXPECT_EQ(error_of("patch -2 sphere 0 0 0 1\n"), "g.txt:1: patch id '-2' is not a positive integer");
  EXPECT_EQ(error_of("surface 5 sphere 0 0 0 1\n"), "g.txt:1: expected 'patch ID SURFACE ...', got 'surface'");
  EXPECT_EQ(error_of("patch 5\n"), "g.txt:1: expected 'patch ID SURFACE ...' (plane, sphere, cylinder, cone or torus)");
  EXPECT_EQ(error_of("patch 5 sphere 0 0 0 -1\n"), "g.txt:1: sphere radius must be a positive number, got -1.000000");
  EXPECT_EQ(error_of("patch 5 sphere 0 0 0 1\npatch 5 sphere 0 0 0 2\n"), "g.txt:2: patch 5 is given two surfaces");
  EXPECT_EQ(error_of("patch 3 cone 0 0 0 0 0 1 90\n"), "g.txt:1: cone half angle must be in (0, 90) degrees, got 90.000000");
  EXPECT_EQ(error_of("patch 3 plane 0 0 0 0 0 0\n"), "g.txt:1: plane normal must be a non-zero finite vector");
  EXPECT_EQ(error_of("patch 1 plane 1e308 -1e308 1e308 1 -1 1\n"),
            "g.txt:1: plane point must have finite coordinates of at most 1e100 in magnitude, got 1e+308");
  EXPECT_EQ(error_of("patch 1 torus 0 0 0 0 0 1 1e308 1e307\n"), "g.txt:1: torus major radius must be at most 1e100, got 1e+308");
}

TEST(GeometryFile, MissingFileAndPatchesTheMeshDoesNotHave) {
  try {
    read_geometry("/nonexistent/geometry.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/geometry.txt: cannot open the geometry file");
  }
  Mesh_data m;
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_refs = {1, 5};
  const Analytic_geometry_3 good = parse_geometry("patch 5 cylinder 0 0 0 0 0 1 0.25\n", "g.txt");
  EXPECT_NO_THROW(bind_to_mesh(good, m, "g.txt"));
  const Analytic_geometry_3 bad = parse_geometry("# a comment\npatch 7 sphere 0 0 0 1\n", "g.txt");
  try {
    bind_to_mesh(bad, m, "g.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "g.txt:2: patch 7 (sphere) is not a boundary patch of the mesh (its patches: 1 5)");
  }
}
