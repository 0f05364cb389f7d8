// Tests of mesh_tables.h: the neighbourhood walks over any model (ball_of,
// shell_of) and the side tables of a storage-only model (Mesh_side_tables_3:
// slots, concept members, renumbering) and the one ridge table both kinds of
// tables hold, on meshes whose answers are known.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace mesh_tables_test {

using namespace Anisotropic_remeshing_3;

/// A model's reading side seen through a Tet_mesh_3, without its tables'
/// ball and shell: what ball_of and shell_of need, and nothing else.
struct Reading_side {
  const Tet_mesh_3& m;
  std::size_t tet_capacity() const { return m.tet_capacity(); }
  bool is_tet_alive(Index t) const { return m.is_tet_alive(t); }
  std::array<Index, 4> tet_vertices(Index t) const { return m.tet_vertices(t); }
  Index neighbor(Index t, int i) const { return m.neighbor(t, i); }
  Index incident_tet(Index v) const { return m.incident_tet(v); }
  int local_index(Index t, Index v) const { return m.local_index(t, v); }
};

std::set<Index> as_set(const std::vector<Index>& v) { return {v.begin(), v.end()}; }

TEST(Mesh_tables, BallOfAndShellOfOnAnyModel) {
  // The shell of 6 tets around the edge (0, 1): the ball of 0 and the shell
  // of (0, 1) are all 6; the ball of ring vertex 2 is its 2 tets.
  const Tet_mesh_3 mesh(ar3_test::make_shell(6));
  const Reading_side side{mesh};
  std::vector<Index> out, scratch, expected;
  ball_of(side, 0, out);
  EXPECT_EQ(as_set(out), (std::set<Index>{0, 1, 2, 3, 4, 5}));
  ball_of(side, 2, out);
  EXPECT_EQ(as_set(out), (std::set<Index>{0, 5}));
  shell_of(side, 0, 1, out, invalid_index, scratch);
  EXPECT_EQ(out.size(), 6u);
  EXPECT_EQ(as_set(out), (std::set<Index>{0, 1, 2, 3, 4, 5}));
  shell_of(side, 0, 1, out, 3, scratch);  // from a hint
  EXPECT_EQ(out.size(), 6u);
  EXPECT_EQ(out.front(), 3u);
  shell_of(side, 2, 4, out, invalid_index, scratch);  // not an edge
  EXPECT_TRUE(out.empty());
  // On a grid, every vertex's ball and every edge's shell equal the tables'
  // (the same walk, with and without marks).
  const Tet_mesh_3 grid(ar3_test::make_grid({.n = 3, .jitter = 0.2}));
  const Reading_side g{grid};
  std::vector<std::uint8_t> marks;
  for (Index v = 0; v < grid.vertex_capacity(); ++v) {
    grid.ball(v, expected);
    ball_of(g, v, out);
    ASSERT_EQ(out, expected) << "vertex " << v;
    ball_of(g, v, out, &marks);
    ASSERT_EQ(out, expected) << "vertex " << v;
    ASSERT_TRUE(std::all_of(marks.begin(), marks.end(), [](std::uint8_t x) { return x == 0; }));
    for (Index w : grid.tet_vertices(expected.front())) {
      if (w == v) continue;
      std::vector<Index> shell_expected;
      grid.shell(v, w, shell_expected);
      shell_of(g, v, w, out, invalid_index, scratch);
      ASSERT_EQ(out, shell_expected) << "edge " << v << " " << w;
    }
  }
}

TEST(Mesh_tables, SideTablesSlotsAndRenumbering) {
  Mesh_side_tables_3 s = classify_boundary(ar3_test::make_shell(4));
  ASSERT_EQ(s.vertex_capacity(), 6u);
  ASSERT_EQ(s.tet_capacity(), 4u);
  EXPECT_EQ(s.number_of_vertices(), 6u);
  EXPECT_EQ(s.number_of_tets(), 4u);
  // A new vertex is appended; a removed one is reused first.
  const Index v = s.claim_vertex(Vertex_class::surface);
  EXPECT_EQ(v, 6u);
  EXPECT_EQ(s.vertex_class(v), Vertex_class::surface);
  EXPECT_EQ(s.incident_tet(v), invalid_index);
  s.remove_vertex(3);
  EXPECT_FALSE(s.is_vertex_alive(3));
  EXPECT_EQ(s.number_of_vertices(), 6u);
  EXPECT_EQ(s.claim_vertex(Vertex_class::interior), 3u);
  EXPECT_TRUE(s.is_vertex_alive(3));
  // A new tet has no neighbours and no patches; a released slot is reused.
  const Index t = s.claim_tet();
  EXPECT_EQ(t, 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.neighbor(t, i), invalid_index);
    EXPECT_EQ(s.face_patch(t, i), no_patch);
  }
  s.release_tet(1);
  EXPECT_EQ(s.number_of_tets(), 4u);
  EXPECT_EQ(s.claim_tet(), 1u);
  EXPECT_EQ(s.neighbor(1, 0), invalid_index);
  // Ridges.
  s.add_feature_edge(5, 2, 7);
  EXPECT_TRUE(s.is_feature_edge(2, 5));
  EXPECT_EQ(s.feature_edge_ref(2, 5), 7);
  s.remove_feature_edge(2, 5);
  EXPECT_FALSE(s.is_feature_edge(5, 2));
  EXPECT_EQ(s.feature_edge_ref(5, 2), 0);

  // Renumbering: drop vertex 6 and tet 4, reverse the tets.
  Mesh_side_tables_3 r = classify_boundary(ar3_test::make_shell(4));
  r.claim_vertex(Vertex_class::interior);
  r.claim_tet();
  r.add_feature_edge(0, 6, 3);  // at the vertex that goes
  r.add_feature_edge(2, 4, 9);
  r.remove_vertex(6);
  r.release_tet(4);
  const Mesh_side_tables_3 before = r;
  const std::vector<Index> vmap = {0, 1, 2, 3, 4, 5, invalid_index};
  const std::vector<Index> tmap = {3, 2, 1, 0, invalid_index};
  r.renumber(vmap, tmap);
  ASSERT_EQ(r.vertex_capacity(), 6u);
  ASSERT_EQ(r.tet_capacity(), 4u);
  EXPECT_TRUE(r.free_vertices.empty());
  EXPECT_TRUE(r.free_tets.empty());
  for (Index w = 0; w < 6; ++w) {
    EXPECT_EQ(r.vertex_class(w), before.vertex_class(w));
    EXPECT_EQ(r.incident_tet(w), tmap[before.incident_tet(w)]);
  }
  for (Index u = 0; u < 4; ++u)
    for (int i = 0; i < 4; ++i) {
      const Index n = before.neighbor(u, i);
      EXPECT_EQ(r.neighbor(tmap[u], i), n == invalid_index ? invalid_index : tmap[n]);
      EXPECT_EQ(r.face_patch(tmap[u], i), before.face_patch(u, i));
      if (n != invalid_index) {
        EXPECT_EQ(r.neighbor_index(tmap[u], tmap[n]), i);
      }
    }
  EXPECT_EQ(r.feature_edge_ref(2, 4), 9);
  EXPECT_FALSE(r.is_feature_edge(0, 6));
  EXPECT_EQ(r.feature_edges.size(), before.feature_edges.size() - 1);
}

// The one ridge table both kinds of tables use: lookups in either order of
// the ends, the reference (0 off the table), and a renumbering that drops the
// ridges at a removed vertex; the side tables and Tet_mesh_3 answer the same.
TEST(Mesh_tables, RidgeTableSharedByBothTables) {
  Ridge_table r;
  r[edge_key(4, 1)] = 7;
  r[edge_key(2, 3)] = 0;
  r[edge_key(0, 4)] = 5;
  EXPECT_TRUE(is_ridge(r, 1, 4));
  EXPECT_TRUE(is_ridge(r, 4, 1));
  EXPECT_FALSE(is_ridge(r, 1, 2));
  EXPECT_EQ(ridge_ref(r, 1, 4), 7);
  EXPECT_EQ(ridge_ref(r, 3, 2), 0);
  EXPECT_EQ(ridge_ref(r, 0, 1), 0);
  // Vertex 0 removed; 1 -> 2, 2 -> 0, 3 -> 1, 4 -> 3.
  const std::vector<Index> vmap{invalid_index, 2, 0, 1, 3};
  const Ridge_table n = renumbered_ridges(r, vmap);
  EXPECT_EQ(n.size(), 2u);
  EXPECT_EQ(ridge_ref(n, 2, 3), 7);
  EXPECT_TRUE(is_ridge(n, 0, 1));
  EXPECT_FALSE(is_ridge(n, 3, 0));  // (0, 4) went with vertex 0
  Mesh_side_tables_3 side;
  side.feature_edges = r;
  EXPECT_EQ(side.feature_edge_ref(4, 1), 7);
  EXPECT_TRUE(side.is_feature_edge(0, 4));
  // A Tet_mesh_3's table: the cube's 12 ridges, each found from both ends.
  const Tet_mesh_3 cube(ar3_test::make_grid({.n = 1}));
  ASSERT_EQ(cube.feature_edges().size(), 12u);
  for (const auto& [key, ref] : cube.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    EXPECT_TRUE(cube.is_feature_edge(b, a));
    EXPECT_EQ(cube.feature_edge_ref(b, a), ridge_ref(cube.feature_edges(), a, b));
  }
}

}  // namespace mesh_tables_test
