// Tests of operators/cavity.h, the generic cavity replacement behind every
// operator: plans that make a conforming mesh are committed with the right
// adjacency, patches and incident tets (checked by the validity oracle and
// the mesh's own consistency); plans that would not conform (a face in three
// tets, the same tet twice, a duplicate of a tet outside, a hole, an open
// face inside the domain, two boundary faces glued, the paper's Fig. 2
// collapse) are refused without touching the mesh.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

bool positive(const Tet_mesh_3& m, const std::array<Index, 4>& v) {
  auto p = [&](int i) {
    const Vector_3& x = m.point(v[i]);
    return std::array<double, 3>{x[0], x[1], x[2]};
  };
  return is_positive(p(0), p(1), p(2), p(3));
}

/// The four tets joining p to the faces of t (a 1 → 4 insertion).
std::vector<New_tet> star_of_point(const Tet_mesh_3& m, Index t, Index p) {
  std::vector<New_tet> out;
  for (int k = 0; k < 4; ++k) {
    New_tet nt;
    nt.vertices = m.tet_vertices(t);
    nt.vertices[k] = p;
    nt.subdomain = m.subdomain(t);
    out.push_back(nt);
  }
  return out;
}

Vector_3 centroid(const Tet_mesh_3& m, Index t) {
  Vector_3 c = Vector_3::Zero();
  for (Index v : m.tet_vertices(t)) c += m.point(v) / 4.0;
  return c;
}

/// A tet of the mesh none of whose faces is a patch face, and one that has one.
Index interior_tet(const Tet_mesh_3& m) {
  for (Index t = 0; t < m.tet_capacity(); ++t) {
    bool inside = true;
    for (int i = 0; i < 4; ++i) inside = inside && m.face_patch(t, i) == no_patch;
    if (inside) return t;
  }
  return invalid_index;
}

TEST(Cavity, InsertsAPointInATet) {
  Tet_mesh_3 mesh(make_grid({.n = 3, .jitter = 0.2}));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  const Index t = interior_tet(mesh);
  ASSERT_NE(t, invalid_index);
  const std::size_t tets = mesh.number_of_tets(), vertices = mesh.number_of_vertices();
  const Index p = mesh.add_vertex(centroid(mesh, t), Vertex_class::interior);
  const auto created = star_of_point(mesh, t, p);
  for (const New_tet& nt : created) ASSERT_TRUE(positive(mesh, nt.vertices));
  Cavity cavity;
  const Index old[1] = {t};
  ASSERT_TRUE(cavity.plan(mesh, old, created));
  const auto& made = cavity.commit(mesh);
  ASSERT_EQ(made.size(), 4u);
  for (Index c : made) EXPECT_TRUE(mesh.is_tet_alive(c));
  EXPECT_EQ(cavity.created(), made);
  EXPECT_EQ(mesh.number_of_tets(), tets + 3);
  EXPECT_EQ(mesh.number_of_vertices(), vertices + 1);
  std::vector<Index> ball;
  mesh.ball(p, ball);
  EXPECT_EQ(ball.size(), 4u);
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(after));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
}

// A point on a boundary face: the tet becomes three and the face three
// triangles. With their patch given the plan conforms (the old face is
// dropped, the patch area is unchanged); without it the new faces would be
// open faces inside the domain and the plan is refused.
TEST(Cavity, SplitsABoundaryFaceOnlyWithItsPatch) {
  const Grid_options o{.n = 2};
  Tet_mesh_3 mesh(make_grid(o));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  Index t = invalid_index;
  int face = -1;
  for (Index s = 0; s < mesh.tet_capacity() && t == invalid_index; ++s)
    for (int i = 0; i < 4; ++i)
      if (mesh.neighbor(s, i) == invalid_index) {
        t = s, face = i;
        break;
      }
  ASSERT_NE(t, invalid_index);
  const auto tv = mesh.tet_vertices(t);
  const int patch = mesh.face_patch(t, face);
  const auto& f = tet_face_vertices[face];
  Vector_3 c = Vector_3::Zero();
  for (int k = 0; k < 3; ++k) c += mesh.point(tv[f[k]]);
  c /= 3.0;
  // Keep the plane coordinate exact.
  const auto [axis, value] = patch_plane(patch, o);
  c[axis] = value;
  const Index p = mesh.add_vertex(c, Vertex_class::surface);
  std::vector<New_tet> created;
  for (int k = 0; k < 3; ++k) {
    New_tet nt;
    nt.vertices = tv;
    nt.vertices[f[k]] = p;
    nt.subdomain = mesh.subdomain(t);
    created.push_back(nt);
  }
  for (const New_tet& nt : created) ASSERT_TRUE(positive(mesh, nt.vertices));
  Cavity cavity;
  const Index old[1] = {t};
  EXPECT_FALSE(cavity.plan(mesh, old, created)) << "the new boundary faces carry no patch";
  for (New_tet& nt : created) nt.patch[face] = patch;  // face opposite the apex: the boundary part
  ASSERT_TRUE(cavity.plan(mesh, old, created));
  cavity.commit(mesh);
  EXPECT_EQ(mesh.number_of_tets(), 48u + 2);
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(after));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
  EXPECT_TRUE(on_patch_planes(after, o));
}

/// The pair of tets on an interior face of `mesh` whose 2 → 3 swap is positive.
struct Face_pair {
  Index t = invalid_index, u = invalid_index;
  int i = -1;
  std::vector<New_tet> three;
};
Face_pair positive_face_swap(const Tet_mesh_3& mesh, bool need_interior_vertex) {
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Index u = mesh.neighbor(t, i);
      if (u == invalid_index || mesh.face_patch(t, i) != no_patch) continue;
      const auto tv = mesh.tet_vertices(t);
      const Index y = mesh.tet_vertices(u)[mesh.neighbor_index(u, t)];
      Face_pair fp{t, u, i, {}};
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        if (k == i) continue;
        New_tet nt;
        nt.vertices = tv;
        nt.vertices[k] = y;
        nt.subdomain = mesh.subdomain(t);
        ok = ok && positive(mesh, nt.vertices);
        fp.three.push_back(nt);
      }
      if (!ok) continue;
      if (need_interior_vertex) {
        bool interior = false;
        for (int k = 0; k < 3; ++k)
          interior = interior || mesh.vertex_class(tv[tet_face_vertices[i][k]]) == Vertex_class::interior;
        if (!interior) continue;
      }
      return fp;
    }
  return {};
}

// 2 → 3 then 3 → 2 by hand: both plans conform, the mesh is valid after
// each and back to the same tets (as sets) at the end.
TEST(Cavity, SwapsTwoThreeAndBack) {
  Tet_mesh_3 mesh(make_grid({.n = 3, .jitter = 0.2, .seed = 21}));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  auto tet_set = [](const Mesh_data& d) {
    std::set<std::array<Index, 4>> s;
    for (auto tv : d.tetrahedra) {
      std::sort(tv.begin(), tv.end());
      s.insert(tv);
    }
    return s;
  };
  const auto before = tet_set(mesh.to_mesh_data());
  const Face_pair fp = positive_face_swap(mesh, false);
  ASSERT_NE(fp.t, invalid_index);
  const std::array<Index, 4> t_old = mesh.tet_vertices(fp.t), u_old = mesh.tet_vertices(fp.u);
  Cavity cavity;
  const Index pair[2] = {fp.t, fp.u};
  ASSERT_TRUE(cavity.plan(mesh, pair, fp.three));
  const std::vector<Index> three = cavity.commit(mesh);
  ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  ASSERT_TRUE(consistent(mesh));
  std::vector<New_tet> two(2);
  two[0].vertices = t_old, two[1].vertices = u_old;
  two[0].subdomain = two[1].subdomain = 1;
  ASSERT_TRUE(cavity.plan(mesh, three, two));
  cavity.commit(mesh);
  const Mesh_data after = mesh.to_mesh_data();
  ASSERT_TRUE(valid_by_oracle(after));
  ASSERT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
  EXPECT_EQ(tet_set(after), before);
}

class Cavity_refusals : public ::testing::Test {
 protected:
  Cavity_refusals() : mesh(make_grid({.n = 3, .jitter = 0.2, .seed = 4})), before(mesh.to_mesh_data()) {
    t = interior_tet(mesh);
    p = mesh.add_vertex(centroid(mesh, t), Vertex_class::interior);
    star = star_of_point(mesh, t, p);
  }
  bool refused(std::span<const Index> old, const std::vector<New_tet>& created,
               std::pair<Index, Index> renamed = {invalid_index, invalid_index}) {
    Cavity cavity;
    const bool planned = cavity.plan(mesh, old, created, renamed);
    Mesh_data now = mesh.to_mesh_data();
    // The added vertex is the only difference from `before` (unused until a commit).
    now.points.pop_back(), now.point_refs.pop_back();
    return !planned && same_mesh(now, before);
  }
  Tet_mesh_3 mesh;
  Mesh_data before;
  Index t = invalid_index, p = invalid_index;
  std::vector<New_tet> star;
};

TEST_F(Cavity_refusals, AFaceInThreeTets) {
  std::vector<New_tet> created = star;
  New_tet extra = star[0];  // a third tet on the faces of star[0]: same vertices, another subdomain
  extra.subdomain = 2;
  created.push_back(extra);
  const Index old[1] = {t};
  EXPECT_TRUE(refused(old, created));
}

TEST_F(Cavity_refusals, TheSameTetTwiceAcrossAFace) {
  // Two new tets with the same four vertices glued along a face: refused.
  std::vector<New_tet> created = {star[0], star[0]};
  std::swap(created[1].vertices[0], created[1].vertices[1]);
  const Index old[1] = {t};
  EXPECT_TRUE(refused(old, created));
}

TEST_F(Cavity_refusals, ACopyOfATetOutsideTheCavity) {
  // Replace t by the tet on the other side of one of its faces: that face
  // would then hold two copies of the neighbour.
  const Index u = mesh.neighbor(t, 0);
  ASSERT_NE(u, invalid_index);
  std::vector<New_tet> created(1);
  created[0].vertices = mesh.tet_vertices(u);
  created[0].subdomain = mesh.subdomain(u);
  const Index old[1] = {t};
  EXPECT_TRUE(refused(old, created));
}

TEST_F(Cavity_refusals, AHole) {
  // Three of the four tets of the star: the fourth face of t is left uncovered.
  const std::vector<New_tet> created(star.begin(), star.begin() + 3);
  const Index old[1] = {t};
  EXPECT_TRUE(refused(old, created));
}

TEST_F(Cavity_refusals, NothingAtAll) {
  const Index old[1] = {t};
  EXPECT_TRUE(refused(old, {}));
}

TEST_F(Cavity_refusals, TheStarIsAcceptedByTheSamePlan) {
  const Index old[1] = {t};
  Cavity cavity;
  EXPECT_TRUE(cavity.plan(mesh, old, star));
}

// Collapsing the only tet of a mesh onto one of its edges would glue its
// two boundary faces at that edge into one face with nothing on either side.
TEST(Cavity, RefusesGluingTwoBoundaryFaces) {
  Mesh_data d;
  d.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  d.tetrahedra = {{0, 1, 2, 3}};
  Tet_mesh_3 mesh(d);
  Cavity cavity;
  const Index old[1] = {0};
  EXPECT_FALSE(cavity.plan(mesh, old, {}, {0, 1}));
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
}

// The paper's Fig. 2 at the level of the cavity: after a 2 → 3 swap of the
// tets on face (a, b, c), collapsing interior vertex a onto b (its ball
// without the shell of (a, b), a renamed b) would duplicate tet (x, y, b, c).
// Even without the collapse operator's link test, the plan refuses it.
TEST(Cavity, RefusesTheFig2CollapseByItself) {
  Tet_mesh_3 mesh(make_grid({.n = 3, .jitter = 0.2, .seed = 21}));
  const Face_pair fp = positive_face_swap(mesh, true);
  ASSERT_NE(fp.t, invalid_index);
  const auto tv = mesh.tet_vertices(fp.t);
  Index a = invalid_index, b = invalid_index;
  for (int k = 0; k < 3; ++k) {
    const Index v = tv[tet_face_vertices[fp.i][k]];
    if (mesh.vertex_class(v) == Vertex_class::interior && a == invalid_index)
      a = v;
    else if (b == invalid_index)
      b = v;
  }
  Cavity cavity;
  const Index pair[2] = {fp.t, fp.u};
  ASSERT_TRUE(cavity.plan(mesh, pair, fp.three));
  cavity.commit(mesh);
  ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  std::vector<Index> ball;
  mesh.ball(a, ball);
  std::vector<New_tet> renamed;
  for (Index t : ball) {
    if (mesh.local_index(t, b) >= 0) continue;
    New_tet nt;
    nt.vertices = mesh.tet_vertices(t);
    nt.vertices[mesh.local_index(t, a)] = b;
    nt.subdomain = mesh.subdomain(t);
    for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
    renamed.push_back(nt);
  }
  const Mesh_data before = mesh.to_mesh_data();
  EXPECT_FALSE(cavity.plan(mesh, ball, renamed, {a, b}));
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

// A legal collapse through the same plan (an interior vertex of the regular
// grid whose ball stays positive) is accepted and committed.
TEST(Cavity, CommitsALegalCollapse) {
  Tet_mesh_3 mesh(make_grid({.n = 3, .jitter = 0.15, .seed = 2}));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  std::size_t done = 0;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    if (done) break;
    if (mesh.vertex_class(a) != Vertex_class::interior) continue;
    std::vector<Index> ball;
    mesh.ball(a, ball);
    std::vector<New_tet> renamed;
    bool ok = true;
    std::size_t shell = 0;
    for (Index t : ball) {
      if (mesh.local_index(t, b) >= 0) {
        ++shell;
        continue;
      }
      New_tet nt;
      nt.vertices = mesh.tet_vertices(t);
      nt.vertices[mesh.local_index(t, a)] = b;
      nt.subdomain = mesh.subdomain(t);
      for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
      ok = ok && positive(mesh, nt.vertices);
      renamed.push_back(nt);
    }
    if (!ok) continue;
    Cavity cavity;
    ASSERT_TRUE(cavity.plan(mesh, ball, renamed, {a, b}));
    const std::size_t tets = mesh.number_of_tets();
    cavity.commit(mesh);
    mesh.remove_vertex(a);
    ++done;
    EXPECT_EQ(mesh.number_of_tets(), tets - shell);
    const Mesh_data after = mesh.to_mesh_data();
    EXPECT_TRUE(valid_by_oracle(after));
    EXPECT_TRUE(consistent(mesh));
    EXPECT_TRUE(kept(invariants, after));
  }
  EXPECT_EQ(done, 1u);
}

}  // namespace
