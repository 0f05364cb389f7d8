// Tests of geometry/surface_distance.h: distances of vertices, centroids and
// edge midpoints checked against values computed by hand (chords of a
// cylinder, an octahedron inscribed in a sphere), patches the geometry lacks
// not reported, totals, a reference triangulation as the geometry, the text
// and a JSON that parses; and the deviation of the committed test meshes
// (data/*-in-box.mesh, data/cube-cylinder.mesh) from their .geometry files.
#include <Anisotropic_remeshing_3/geometry/geometry_file.h>
#include <Anisotropic_remeshing_3/geometry/reference_surface_3.h>
#include <Anisotropic_remeshing_3/geometry/surface_distance.h>
#include <Anisotropic_remeshing_3/io/read_write.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

using namespace Anisotropic_remeshing_3;

namespace {


Index add_point(Mesh_data& m, double x, double y, double z) {
  m.points.push_back({x, y, z});
  m.point_refs.push_back(0);
  return static_cast<Index>(m.points.size() - 1);
}
void add_triangle(Mesh_data& m, Index a, Index b, Index c, int ref) {
  m.triangles.push_back({a, b, c});
  m.triangle_refs.push_back(ref);
}

// A quarter of the unit cylinder around z (patch 1: two triangles between the
// angles 0 and π/2, heights 0 and 1), the plane y = 0 next to it (patch 2:
// one triangle sharing the edge at angle 0) and a patch 3 the geometry lacks.
Mesh_data cylinder_quarter() {
  Mesh_data m;
  const Index a = add_point(m, 1, 0, 0), b = add_point(m, std::cos(std::numbers::pi / 2), 1, 0);
  const Index c = add_point(m, std::cos(std::numbers::pi / 2), 1, 1), d = add_point(m, 1, 0, 1);
  const Index e = add_point(m, 2, 0, 0);
  const Index f = add_point(m, 5, 5, 5), g = add_point(m, 6, 5, 5), h = add_point(m, 5, 6, 5);
  add_triangle(m, a, b, c, 1);
  add_triangle(m, a, c, d, 1);
  add_triangle(m, a, d, e, 2);
  add_triangle(m, f, g, h, 3);
  return m;
}

Analytic_geometry_3 cylinder_geometry() {
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::cylinder(Vector_3(0, 0, 0), Vector_3(0, 0, 1), 1.0));
  g.assign(2, Analytic_surface_3::plane(Vector_3(0, 0, 0), Vector_3(0, 1, 0)));
  g.assign(9, Analytic_surface_3::plane(Vector_3(0, 0, 0), Vector_3(0, 0, 1)));  // no such patch in the mesh
  return g;
}

// A minimal JSON validator (RFC 8259 values), enough to tell that the output parses.
struct Json_checker {
  const std::string& s;
  std::size_t i = 0;
  void space() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool literal(const char* w) {
    const std::string t(w);
    if (s.compare(i, t.size(), t) != 0) return false;
    i += t.size();
    return true;
  }
  bool string() {
    if (i >= s.size() || s[i] != '"') return false;
    for (++i; i < s.size(); ++i) {
      if (s[i] == '\\') ++i;
      else if (s[i] == '"') return ++i, true;
    }
    return false;
  }
  bool number() {
    const std::size_t start = i;
    if (i < s.size() && s[i] == '-') ++i;
    while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == 'e' ||
                            s[i] == 'E' || s[i] == '+' || s[i] == '-'))
      ++i;
    if (i == start) return false;
    try {
      std::size_t used = 0;
      std::stod(s.substr(start, i - start), &used);
      return used == i - start;
    } catch (...) {
      return false;
    }
  }
  bool value() {
    space();
    if (i >= s.size()) return false;
    bool ok = false;
    if (s[i] == '{') {
      ++i;
      space();
      if (i < s.size() && s[i] == '}') return ++i, true;
      for (;;) {
        space();
        if (!string()) return false;
        space();
        if (i >= s.size() || s[i++] != ':') return false;
        if (!value()) return false;
        space();
        if (i < s.size() && s[i] == ',') { ++i; continue; }
        return i < s.size() && s[i++] == '}';
      }
    }
    if (s[i] == '[') {
      ++i;
      space();
      if (i < s.size() && s[i] == ']') return ++i, true;
      for (;;) {
        if (!value()) return false;
        space();
        if (i < s.size() && s[i] == ',') { ++i; continue; }
        return i < s.size() && s[i++] == ']';
      }
    }
    if (s[i] == '"') ok = string();
    else if (literal("null") || literal("true") || literal("false")) ok = true;
    else ok = number();
    return ok;
  }
  bool document() {
    const bool ok = value();
    space();
    return ok && i == s.size();
  }
};
bool parses(const std::string& json) { return Json_checker{json}.document(); }

}  // namespace

static_assert(Surface_geometry_3<Analytic_geometry_3>);
static_assert(Surface_geometry_3<Reference_surface_3>);

TEST(SurfaceDistance, ChordsOfACylinder) {
  const Surface_distance_report r = surface_distance(cylinder_quarter(), cylinder_geometry());
  EXPECT_EQ(r.mesh_vertices, 8u);
  EXPECT_EQ(r.mesh_tetrahedra, 0u);
  EXPECT_EQ(r.mesh_triangles, 4u);
  ASSERT_EQ(r.patches.size(), 2u);  // patch 3 has no surface, patch 9 no triangles
  EXPECT_EQ(r.find(3), nullptr);
  EXPECT_EQ(r.find(9), nullptr);

  const Patch_surface_distance& c = *r.find(1);
  EXPECT_EQ(r.patches[0].patch, 1);
  EXPECT_EQ(c.triangles, 2u);
  EXPECT_EQ(c.vertices.count, 4u);
  EXPECT_NEAR(c.vertices.max, 0.0, 1e-15);
  // Each triangle has two vertices at one angle and one at the other, 90° apart:
  // its centroid is at (R/3)|2 + e^{iπ/2}| = √5/3 from the axis (R = 1).
  const double centroid = 1.0 - std::sqrt(5.0) / 3.0;
  EXPECT_EQ(c.centroids.count, 2u);
  EXPECT_NEAR(c.centroids.max, centroid, 1e-15);
  EXPECT_NEAR(c.centroids.mean, centroid, 1e-15);
  // 5 distinct edges: 2 along the axis (midpoint on the surface), 3 chords of
  // 90° (the two horizontal ones and the diagonal) with sagitta R(1 − cos 45°).
  const double sagitta = 1.0 - std::sqrt(0.5);
  EXPECT_EQ(c.midpoints.count, 5u);
  EXPECT_NEAR(c.midpoints.max, sagitta, 1e-15);
  EXPECT_NEAR(c.midpoints.mean, 3.0 * sagitta / 5.0, 1e-15);
  EXPECT_EQ(c.ambiguous, 0u);
  EXPECT_TRUE(c.worst_triangle == 0u || c.worst_triangle == 1u);

  // The plane y = 0: everything on it, its ridge vertices measured again here.
  const Patch_surface_distance& p = *r.find(2);
  EXPECT_EQ(p.triangles, 1u);
  EXPECT_EQ(p.vertices.count, 3u);
  EXPECT_EQ(p.midpoints.count, 3u);
  EXPECT_EQ(p.vertices.max, 0.0);
  EXPECT_EQ(p.centroids.max, 0.0);
  EXPECT_EQ(p.midpoints.max, 0.0);
  EXPECT_EQ(p.worst_triangle, 2u);

  // Totals: counts summed, the largest maxima, count-weighted means.
  EXPECT_EQ(r.total.patch, 0);
  EXPECT_EQ(r.total.triangles, 3u);
  EXPECT_EQ(r.total.vertices.count, 7u);
  EXPECT_EQ(r.total.centroids.count, 3u);
  EXPECT_EQ(r.total.midpoints.count, 8u);
  EXPECT_NEAR(r.total.centroids.max, centroid, 1e-15);
  EXPECT_NEAR(r.total.centroids.mean, 2.0 * centroid / 3.0, 1e-15);
  EXPECT_NEAR(r.total.midpoints.mean, 3.0 * sagitta / 8.0, 1e-15);
  EXPECT_TRUE(r.total.worst_triangle == 0u || r.total.worst_triangle == 1u);
}

TEST(SurfaceDistance, OctahedronInASphere) {
  // The regular octahedron inscribed in the sphere of radius 2 around (1, 1, 1):
  // face centroids at 2/√3 from the centre, edge midpoints at 2/√2.
  Mesh_data m;
  const Vector_3 o(1, 1, 1);
  Index v[6];
  for (int k = 0; k < 6; ++k) {
    Vector_3 p = o;
    p[k / 2] += k % 2 ? -2.0 : 2.0;
    v[k] = add_point(m, p[0], p[1], p[2]);
  }
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 2; sy < 4; ++sy)
      for (int sz = 4; sz < 6; ++sz) add_triangle(m, v[sx], v[sy], v[sz], 4);
  Analytic_geometry_3 g;
  g.assign(4, Analytic_surface_3::sphere(o, 2.0));
  const Surface_distance_report r = surface_distance(m, g);
  ASSERT_EQ(r.patches.size(), 1u);
  const Patch_surface_distance& s = r.patches[0];
  EXPECT_EQ(s.patch, 4);
  EXPECT_EQ(s.triangles, 8u);
  EXPECT_EQ(s.vertices.count, 6u);
  EXPECT_EQ(s.midpoints.count, 12u);
  EXPECT_NEAR(s.vertices.max, 0.0, 1e-15);
  EXPECT_NEAR(s.centroids.max, 2.0 - 2.0 / std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(s.centroids.mean, 2.0 - 2.0 / std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(s.midpoints.max, 2.0 - std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(s.midpoints.mean, 2.0 - std::sqrt(2.0), 1e-14);
  EXPECT_EQ(s.ambiguous, 0u);
}

TEST(SurfaceDistance, NothingToReport) {
  Mesh_data m = cylinder_quarter();
  Analytic_geometry_3 g;
  g.assign(8, Analytic_surface_3::sphere(Vector_3(0, 0, 0), 1.0));
  const Surface_distance_report r = surface_distance(m, g);
  EXPECT_TRUE(r.patches.empty());
  EXPECT_EQ(r.total.triangles, 0u);
  EXPECT_EQ(r.total.centroids.max, 0.0);
  EXPECT_EQ(r.total.worst_triangle, invalid_index);
  EXPECT_NE(surface_distance_text(r).find("no boundary patch"), std::string::npos);
  const std::string j = surface_distance_json(r);
  EXPECT_TRUE(parses(j)) << j;
  EXPECT_NE(j.find("\"patches\": []"), std::string::npos) << j;
}

TEST(SurfaceDistance, AmbiguousProjectionsAreCounted) {
  // A triangle whose centroid is the sphere's centre.
  Mesh_data m;
  add_triangle(m, add_point(m, 1, 0, 0), add_point(m, -0.5, std::sqrt(0.75), 0),
               add_point(m, -0.5, -std::sqrt(0.75), 0), 1);
  Analytic_geometry_3 g;
  g.assign(1, Analytic_surface_3::sphere(Vector_3(0, 0, 0), 1.0));
  const Surface_distance_report r = surface_distance(m, g);
  ASSERT_EQ(r.patches.size(), 1u);
  EXPECT_GE(r.patches[0].ambiguous, 1u);
  EXPECT_NEAR(r.patches[0].centroids.max, 1.0, 1e-15);
}

TEST(SurfaceDistance, IndexOutOfRangeIsRefused) {
  Mesh_data m = cylinder_quarter();
  m.triangles[1][2] = 99;
  EXPECT_THROW(surface_distance(m, cylinder_geometry()), Error);
}

TEST(SurfaceDistance, ReferenceSurfaceOfItself) {
  // Any Surface_geometry_3: a mesh against its own triangles is at distance 0.
  const Mesh_data m = cylinder_quarter();
  const Reference_surface_3 reference(m);
  const Surface_distance_report r = surface_distance(m, reference);
  ASSERT_EQ(r.patches.size(), 3u);
  for (const Patch_surface_distance& p : r.patches) {
    EXPECT_NEAR(p.vertices.max, 0.0, 1e-15) << p.patch;
    EXPECT_NEAR(p.centroids.max, 0.0, 1e-15) << p.patch;
    EXPECT_NEAR(p.midpoints.max, 0.0, 1e-15) << p.patch;
  }
}

TEST(SurfaceDistance, TextAndJson) {
  const Surface_distance_report r = surface_distance(cylinder_quarter(), cylinder_geometry());
  const std::string text = surface_distance_text(r);
  EXPECT_NE(text.find("patch 1: 2 triangles, 4 vertices, 5 edges"), std::string::npos) << text;
  EXPECT_NE(text.find("patch 2: 1 triangles, 3 vertices, 3 edges"), std::string::npos) << text;
  EXPECT_NE(text.find("total (2 patches)"), std::string::npos) << text;
  EXPECT_EQ(text.find("patch 3"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);

  const std::string j = surface_distance_json(r);
  EXPECT_TRUE(parses(j)) << j;
  for (const char* key : {"\"mesh\"", "\"vertices\"", "\"tetrahedra\"", "\"triangles\"", "\"patches\"", "\"patch\"",
                          "\"centroids\"", "\"midpoints\"", "\"count\"", "\"max\"", "\"mean\"", "\"ambiguous\"",
                          "\"worst_triangle\"", "\"total\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  const auto parsed = nlohmann::ordered_json::parse(j);
  const auto& first = parsed["patches"][0];
  std::vector<std::string> keys;
  for (const auto& item : first.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"patch", "triangles", "vertices", "centroids", "midpoints", "ambiguous",
                                            "worst_triangle"}))
      << j;
  EXPECT_EQ(first["patch"], 1) << j;
  EXPECT_EQ(first["triangles"], 2) << j;
  EXPECT_EQ(first["vertices"]["count"], 4) << j;
  EXPECT_EQ(first["centroids"]["count"], 2) << j;
  EXPECT_EQ(first["centroids"]["max"].get<double>(), r.patches[0].centroids.max) << j;  // round trip
  EXPECT_EQ(j.find("\"patch\": 3"), std::string::npos) << j;
  EXPECT_FALSE(parsed["total"].contains("patch")) << j;
  EXPECT_FALSE(parses("{\"a\": 1,}"));  // the checker does reject bad JSON
  EXPECT_FALSE(parses("{\"a\": 1"));
}

// The committed test meshes against their geometry files: vertices on the
// true surfaces, the input chordal deviation in the expected range.
struct Data_case {
  const char* mesh;
  const char* geometry;
  int curved_patch;
  std::size_t patches;
  double centroid_low, centroid_high;
};

class CommittedMeshes : public testing::TestWithParam<Data_case> {};

TEST_P(CommittedMeshes, OnTheTrueSurface) {
  const Data_case c = GetParam();
  const Mesh_data m = io::read_mesh(std::string(AR3_DATA_DIR) + "/" + c.mesh);
  const std::string geometry_file = std::string(AR3_DATA_DIR) + "/" + c.geometry;
  const Analytic_geometry_3 g = read_geometry(geometry_file);
  bind_to_mesh(g, m, geometry_file);
  const Surface_distance_report r = surface_distance(m, g);
  std::cout << c.mesh << " (" << r.mesh_vertices << " vertices, " << r.mesh_tetrahedra << " tetrahedra)\n"
            << surface_distance_text(r);
  ASSERT_EQ(r.patches.size(), c.patches);
  for (const Patch_surface_distance& p : r.patches) {
    EXPECT_LT(p.vertices.max, 1e-12) << "patch " << p.patch;
    EXPECT_EQ(p.ambiguous, 0u) << "patch " << p.patch;
    if (p.patch != c.curved_patch) {
      EXPECT_LT(p.centroids.max, 1e-12) << "planar patch " << p.patch;
    }
  }
  const Patch_surface_distance* curved = r.find(c.curved_patch);
  ASSERT_NE(curved, nullptr);
  EXPECT_GT(curved->centroids.max, c.centroid_low);
  EXPECT_LT(curved->centroids.max, c.centroid_high);
  EXPECT_GE(curved->midpoints.max, curved->vertices.max);
}

INSTANTIATE_TEST_SUITE_P(SurfaceDistance, CommittedMeshes,
                         testing::Values(Data_case{"sphere-in-box.mesh", "sphere-in-box.geometry", 7, 7, 1e-2, 3e-2},
                                         Data_case{"torus-in-box.mesh", "torus-in-box.geometry", 7, 7, 1e-2, 3e-2},
                                         Data_case{"cube-cylinder.mesh", "cube-cylinder.geometry", 5, 1, 1e-3, 1e-2}),
                         [](const testing::TestParamInfo<Data_case>& info) {
                           std::string name = info.param.mesh;
                           name = name.substr(0, name.find('.'));
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });
