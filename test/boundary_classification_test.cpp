// Tests of boundary_classification.h: classify_boundary() gives the side
// tables Tet_mesh_3 is built with (adjacency, patches, classes, ridges), on a
// cube with given and with derived patches, and rejects bad records.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace boundary_classification_test {

using namespace Anisotropic_remeshing_3;

/// Counts of each vertex class.
std::map<Vertex_class, int> class_counts(const Mesh_side_tables_3& s) {
  std::map<Vertex_class, int> n;
  for (Vertex_class c : s.vertex_classes) ++n[c];
  return n;
}

void expect_same_as_mesh(const Mesh_side_tables_3& s, const Tet_mesh_3& m) {
  ASSERT_EQ(s.vertex_capacity(), m.vertex_capacity());
  ASSERT_EQ(s.tet_capacity(), m.tet_capacity());
  for (Index v = 0; v < m.vertex_capacity(); ++v) {
    EXPECT_EQ(s.vertex_class(v), m.vertex_class(v));
    EXPECT_EQ(s.incident_tet(v), m.incident_tet(v));
    EXPECT_TRUE(s.is_vertex_alive(v));
  }
  for (Index t = 0; t < m.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(s.neighbor(t, i), m.neighbor(t, i));
      EXPECT_EQ(s.face_patch(t, i), m.face_patch(t, i));
    }
  EXPECT_EQ(s.feature_edges, m.feature_edges());
}

TEST(Boundary_classification, CubeWithGivenAndDerivedPatches) {
  // 3x3x3 cubes, 64 vertices: 8 corners, 12 edges of 2 ridge vertices, 6
  // sides of 4 surface vertices, 8 interior; 12 cube edges of 3 ridge edges.
  const Mesh_data given = ar3_test::make_grid({.n = 3});
  const Mesh_side_tables_3 s = classify_boundary(given);
  auto n = class_counts(s);
  EXPECT_EQ(n[Vertex_class::corner], 8);
  EXPECT_EQ(n[Vertex_class::ridge], 24);
  EXPECT_EQ(n[Vertex_class::surface], 24);
  EXPECT_EQ(n[Vertex_class::interior], 8);
  EXPECT_EQ(s.feature_edges.size(), 36u);
  std::set<int> patches;
  for (const auto& f : s.face_patches)
    for (int p : f)
      if (p != no_patch) patches.insert(p);
  EXPECT_EQ(patches, (std::set<int>{1, 2, 3, 4, 5, 6}));
  expect_same_as_mesh(s, Tet_mesh_3(given));
  // Without triangles the six sides are found between the ridges (ids from 1).
  Mesh_data bare = given;
  bare.triangles.clear(), bare.triangle_refs.clear();
  const Mesh_side_tables_3 b = classify_boundary(bare);
  patches.clear();
  for (const auto& f : b.face_patches)
    for (int p : f)
      if (p != no_patch) patches.insert(p);
  EXPECT_EQ(patches.size(), 6u);
  EXPECT_EQ(class_counts(b)[Vertex_class::corner], 8);
  expect_same_as_mesh(b, Tet_mesh_3(bare));
  // A sharper ridge angle than the cube's 90 degrees finds no ridge between
  // derived patches: one patch, no corner.
  const Mesh_side_tables_3 smooth = classify_boundary(bare, {.ridge_angle_degrees = 100.0});
  patches.clear();
  for (const auto& f : smooth.face_patches)
    for (int p : f)
      if (p != no_patch) patches.insert(p);
  EXPECT_EQ(patches.size(), 1u);
  EXPECT_EQ(class_counts(smooth)[Vertex_class::corner], 0);
}

TEST(Boundary_classification, RejectsBadRecords) {
  auto message = [](const Mesh_data& d) {
    try {
      classify_boundary(d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Mesh_data d = ar3_test::make_shell(4);
  d.tetrahedra[2][3] = d.tetrahedra[2][1];
  EXPECT_NE(message(d).find("tetrahedron 3: vertex"), std::string::npos) << message(d);
  EXPECT_NE(message(d).find("repeated"), std::string::npos);
  d = ar3_test::make_shell(4);
  d.tetrahedra[0][0] = 99;
  EXPECT_NE(message(d).find("tetrahedron 1: vertex index 100 out of range [1, 6]"), std::string::npos) << message(d);
  d = ar3_test::make_shell(4);
  d.tetrahedra.push_back(d.tetrahedra[0]);  // tet 1 twice more: its face (1, 2, 3) is in tets 1, 4 (its
  d.tetrahedra.push_back(d.tetrahedra[0]);  // neighbour around the edge), 5 and 6
  EXPECT_NE(message(d).find("face (1, 2, 3) is shared by 4 tetrahedra (at most 2 expected): tetrahedra 1 4 5 6"),
            std::string::npos)
      << message(d);
  d = ar3_test::make_shell(4);
  d.triangles.push_back({0, 1, 42});
  EXPECT_NE(message(d).find("triangle 1: vertex index 43 out of range"), std::string::npos) << message(d);
}

}  // namespace boundary_classification_test
