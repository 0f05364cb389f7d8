// Tests of operators/collapse_edge.h: the rank rule, the link condition (the
// duplicate tet of the paper's Fig. 2; on the surface, the pinched boundary
// of a lens), exact orientation, the new-length bound, and collapses of every
// edge of grid meshes in both directions, checked against the validity oracle
// and what a collapse must keep.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/collapse_edge.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

Metric_3 unit_metric(const Vector_3&) { return Metric_3(); }
using Unit_field = Analytic_metric_field<Metric_3 (*)(const Vector_3&)>;
const Unit_field unit_field(unit_metric);

constexpr double no_quality_limit = std::numeric_limits<double>::infinity();

/// The rank rule, written out independently: a never moves if a corner, only
/// onto equal or higher rank, a ridge vertex along a feature edge, a surface
/// vertex along a boundary edge (of its patch).
bool rank_allows(const Tet_mesh_3& m, Index a, Index b) {
  const Vertex_class ca = m.vertex_class(a), cb = m.vertex_class(b);
  if (ca == Vertex_class::corner || int(ca) > int(cb)) return false;
  if (ca == Vertex_class::ridge) return m.is_feature_edge(a, b);
  if (ca == Vertex_class::surface) return !m.is_feature_edge(a, b) && is_boundary_edge(m, a, b);
  return true;
}

/// The exact orientation of the worst tet the collapse of a onto b would make:
/// every tet of a's ball without b, with a replaced by b.
CGAL::Orientation worst_collapse_orientation(const Tet_mesh_3& m, Index a, Index b) {
  std::vector<Index> ball;
  m.ball(a, ball);
  CGAL::Orientation worst = CGAL::POSITIVE;
  for (Index t : ball) {
    if (m.local_index(t, b) >= 0) continue;
    auto tv = m.tet_vertices(t);
    tv[m.local_index(t, a)] = b;
    auto p = [&](int i) {
      const Vector_3& x = m.point(tv[i]);
      return std::array<double, 3>{x[0], x[1], x[2]};
    };
    const CGAL::Orientation o = orientation(p(0), p(1), p(2), p(3));
    if (o == CGAL::NEGATIVE) return o;
    if (o == CGAL::ZERO) worst = o;
  }
  return worst;
}

struct Collapse_case {
  std::string name;
  Grid_options grid;
};

/// Test names and messages show the case by its name.
void PrintTo(const Collapse_case& c, std::ostream* os) { *os << c.name; }

class Collapse_every_edge : public ::testing::TestWithParam<Collapse_case> {};

// Every edge, both ways, each on a fresh copy, with the quality rule switched
// off (q_r = ∞, q_a = 0: a flat tet would pass it), so only the topological
// and geometric checks decide. Applied collapses must keep the mesh valid,
// remove one vertex and the shell's tets, keep patch ids, areas and volumes
// (1e-12), points on their planes, and each feature line's length; they must
// obey the rank rule. Refused ones leave the mesh untouched. Collapses whose
// result would hold a flat or inverted tet (exact predicates, computed here)
// must be refused: the regular grid has flat ones, the moved grid inverted ones.
TEST_P(Collapse_every_edge, KeepsTheMeshValidAndObeysTheRules) {
  const Grid_options o = GetParam().grid;
  const Mesh_data data = make_grid(o);
  ASSERT_TRUE(valid_by_oracle(data));
  const Tet_mesh_3 base(data);
  const Mesh_data base_data = base.to_mesh_data();
  const Invariants invariants = Invariants::of(base_data);
  const auto base_features = feature_lengths(base);
  std::map<Vertex_class, std::size_t> applied;
  std::size_t refused = 0, flat = 0, inverted = 0, rank_refused = 0;
  for (const auto& [e0, e1] : mesh_edges(base))
    for (const auto& [a, b] : {std::pair{e0, e1}, std::pair{e1, e0}}) {
      SCOPED_TRACE("collapse " + std::to_string(a) + " onto " + std::to_string(b));
      Tet_mesh_3 mesh = base;
      Remeshing_context ctx(mesh, unit_field);
      ctx.acceptance().relative = no_quality_limit;
      Cavity cavity;
      std::vector<Index> shell;
      mesh.shell(a, b, shell);
      const Vertex_class ca = mesh.vertex_class(a);
      const bool allowed = rank_allows(mesh, a, b);
      const CGAL::Orientation worst = worst_collapse_orientation(mesh, a, b);
      const bool done = collapse_edge(ctx, cavity, a, b);
      if (!allowed) {
        ++rank_refused;
        EXPECT_FALSE(done) << "the rank rule forbids it (classes " << int(ca) << " -> " << int(mesh.vertex_class(b))
                           << ")";
        EXPECT_EQ(ctx.counts().rejected, 0u) << "refused by topology, before any geometry";
      }
      if (worst != CGAL::POSITIVE) {
        ++(worst == CGAL::ZERO ? flat : inverted);
        EXPECT_FALSE(done) << "the result would hold a " << (worst == CGAL::ZERO ? "flat" : "inverted") << " tet";
      }
      if (!done) {
        ++refused;
        EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), base_data));
        continue;
      }
      ++applied[ca];
      EXPECT_EQ(ctx.counts().collapses, 1u);
      EXPECT_FALSE(mesh.is_vertex_alive(a));
      EXPECT_EQ(mesh.number_of_vertices(), base.number_of_vertices() - 1);
      EXPECT_EQ(mesh.number_of_tets(), base.number_of_tets() - shell.size());
      const Mesh_data after = mesh.to_mesh_data();
      ASSERT_TRUE(valid_by_oracle(after));
      ASSERT_TRUE(consistent(mesh));
      EXPECT_TRUE(kept(invariants, after));
      EXPECT_TRUE(on_patch_planes(after, o));
      const auto features = feature_lengths(mesh);
      ASSERT_EQ(features.size(), base_features.size());
      for (const auto& [ref, length] : base_features) EXPECT_NEAR(features.at(ref), length, 1e-12 * length);
      const std::size_t merged = ca == Vertex_class::ridge ? 1 : 0;  // two ridge edges become one
      EXPECT_EQ(mesh.feature_edges().size(), base.feature_edges().size() - merged);
    }
  EXPECT_GT(applied[Vertex_class::interior], 0u);
  EXPECT_GT(applied[Vertex_class::surface], 0u);
  EXPECT_GT(applied[Vertex_class::ridge], 0u);
  EXPECT_EQ(applied[Vertex_class::corner], 0u);
  EXPECT_GT(rank_refused, 0u);
  if (o.jitter == 0.0) {
    EXPECT_GT(flat, 0u);
  } else {
    EXPECT_GT(inverted, 0u);
  }
  std::cout << "[ " << GetParam().name << " ] applied interior " << applied[Vertex_class::interior] << ", surface "
            << applied[Vertex_class::surface] << ", ridge " << applied[Vertex_class::ridge] << "; refused " << refused
            << " (rank rule " << rank_refused << ", would be flat " << flat << ", inverted " << inverted << ")\n";
}

INSTANTIATE_TEST_SUITE_P(
    Grids, Collapse_every_edge,
    ::testing::Values(Collapse_case{"cube3", {.n = 3, .ridge_refs = true}},
                      Collapse_case{"cube3_moved", {.n = 3, .jitter = 0.25, .seed = 5, .ridge_refs = true}},
                      Collapse_case{"box4_two_subdomains_moved", {.n = 4, .subdomains = 2, .jitter = 0.2, .seed = 9}}),
    [](const auto& info) { return info.param.name; });

Index grid_vertex(int n, int i, int j, int k) { return Index(i + (n + 1) * (j + (n + 1) * k)); }

/// Fixture: a regular 3×3×3 grid, unit metric, no quality limit.
class Collapse_rank_rule : public ::testing::Test {
 protected:
  Collapse_rank_rule() : mesh(make_grid({.n = 3, .ridge_refs = true})), before(mesh.to_mesh_data()) {
    ctx.acceptance().relative = no_quality_limit;
  }
  Index v(int i, int j, int k) const { return grid_vertex(3, i, j, k); }
  bool refused_untouched(Index a, Index b) {
    const std::size_t rejected = ctx.counts().rejected;
    const bool done = collapse_edge(ctx, cavity, a, b);
    return !done && ctx.counts().rejected == rejected && same_mesh(mesh.to_mesh_data(), before);
  }
  Tet_mesh_3 mesh;
  Mesh_data before;
  Remeshing_context<Tet_mesh_3, Unit_field> ctx{mesh, unit_field};
  Cavity cavity;
};

TEST_F(Collapse_rank_rule, NeverMovesACorner) {
  ASSERT_EQ(mesh.vertex_class(v(0, 0, 0)), Vertex_class::corner);
  ASSERT_EQ(mesh.vertex_class(v(1, 0, 0)), Vertex_class::ridge);
  EXPECT_TRUE(refused_untouched(v(0, 0, 0), v(1, 0, 0)));  // along its ridge
  EXPECT_TRUE(refused_untouched(v(0, 0, 0), v(1, 1, 1)));  // into the volume
}

TEST_F(Collapse_rank_rule, RefusesASurfaceVertexOntoAnInteriorOne) {
  ASSERT_EQ(mesh.vertex_class(v(1, 1, 0)), Vertex_class::surface);
  ASSERT_EQ(mesh.vertex_class(v(1, 1, 1)), Vertex_class::interior);
  EXPECT_TRUE(refused_untouched(v(1, 1, 0), v(1, 1, 1)));
  // The other way is allowed: the interior vertex goes to the surface.
  EXPECT_TRUE(collapse_edge(ctx, cavity, v(1, 1, 1), v(1, 1, 0)));
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
}

TEST_F(Collapse_rank_rule, MovesARidgeVertexOnlyAlongItsRidge) {
  const Index a = v(1, 0, 0);  // on the cube edge y = z = 0
  ASSERT_EQ(mesh.vertex_class(a), Vertex_class::ridge);
  EXPECT_TRUE(refused_untouched(a, v(1, 1, 0)));  // onto the side z = 0 (surface: lower rank)
  EXPECT_TRUE(refused_untouched(a, v(1, 1, 1)));  // into the volume
  // Along the ridge onto the corner: the ridge is then (0,0,0)–(2/3,0,0), same ref.
  const int ref = mesh.feature_edge_ref(a, v(2, 0, 0));
  ASSERT_TRUE(collapse_edge(ctx, cavity, a, v(0, 0, 0)));
  EXPECT_TRUE(mesh.is_feature_edge(v(0, 0, 0), v(2, 0, 0)));
  EXPECT_EQ(mesh.feature_edge_ref(v(0, 0, 0), v(2, 0, 0)), ref);
  EXPECT_NEAR(feature_lengths(mesh).at(ref), 1.0, 1e-15);
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  EXPECT_TRUE(consistent(mesh));
}

// Two ridge vertices on different ridges joined by a non-feature edge (on the
// side y = 0 of a two-subdomain box: one on the cube edge z = 0, one on the
// interface line x = 1/2): neither may go onto the other.
TEST(CollapseEdge, RefusesARidgeVertexOntoAnotherRidge) {
  const Grid_options o{.n = 4, .subdomains = 2};
  Tet_mesh_3 mesh(make_grid(o));
  const Mesh_data before = mesh.to_mesh_data();
  Remeshing_context ctx(mesh, unit_field);
  ctx.acceptance().relative = no_quality_limit;
  Cavity cavity;
  std::size_t pairs = 0;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    if (mesh.vertex_class(a) != Vertex_class::ridge || mesh.vertex_class(b) != Vertex_class::ridge ||
        mesh.is_feature_edge(a, b))
      continue;
    ++pairs;
    EXPECT_FALSE(collapse_edge(ctx, cavity, a, b));
    EXPECT_FALSE(collapse_edge(ctx, cavity, b, a));
  }
  EXPECT_GT(pairs, 0u);
  EXPECT_EQ(ctx.counts().rejected, 0u);
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
  const Index a = grid_vertex(4, 1, 0, 0), b = grid_vertex(4, 2, 0, 1);  // (1/4, 0, 0) and (1/2, 0, 1/4)
  EXPECT_EQ(mesh.vertex_class(a), Vertex_class::ridge);
  EXPECT_EQ(mesh.vertex_class(b), Vertex_class::ridge);
}

TEST_F(Collapse_rank_rule, RefusesVerticesThatAreNotAnEdge) { EXPECT_TRUE(refused_untouched(v(1, 1, 1), v(1, 1, 3))); }

// The link condition, the paper's Fig. 2: after a 2→3 swap of the two tets on
// face (a, b, c), the edge x–y pierces the triangle abc, which is no face any
// more, while a, b and c stay pairwise joined. Collapsing a onto b would turn
// tet (x, y, c, a) into a second copy of (x, y, b, c) (and glue faces
// in threes): it must be refused by the topological test, leaving the mesh as it was.
TEST(CollapseEdge, LinkConditionRefusesADuplicateTetFig2) {
  const Grid_options o{.n = 3, .jitter = 0.2, .seed = 21};
  Tet_mesh_3 mesh(make_grid(o));
  Remeshing_context ctx(mesh, unit_field);
  ctx.acceptance().relative = no_quality_limit;
  Cavity cavity;
  // An interior face with an interior vertex whose 2→3 swap is positive.
  Index a = invalid_index, b = invalid_index, c = invalid_index;
  std::vector<New_tet> created;
  for (Index t = 0; t < mesh.tet_capacity() && a == invalid_index; ++t)
    for (int i = 0; i < 4 && a == invalid_index; ++i) {
      const Index u = mesh.neighbor(t, i);
      if (u == invalid_index || mesh.face_patch(t, i) != no_patch) continue;
      const auto tv = mesh.tet_vertices(t);
      const Index y = mesh.tet_vertices(u)[mesh.neighbor_index(u, t)];
      created.clear();
      bool positive = true;
      for (int k = 0; k < 4; ++k) {
        if (k == i) continue;
        New_tet nt;
        nt.vertices = tv;
        nt.vertices[k] = y;
        nt.subdomain = mesh.subdomain(t);
        positive = positive && ctx.is_positive(nt.vertices);
        created.push_back(nt);
      }
      if (!positive) continue;
      const auto& f = tet_face_vertices[i];
      for (int k = 0; k < 3; ++k)
        if (mesh.vertex_class(tv[f[k]]) == Vertex_class::interior) {
          a = tv[f[k]], b = tv[f[(k + 1) % 3]], c = tv[f[(k + 2) % 3]];
          break;
        }
      if (a == invalid_index) continue;
      const Index pair[2] = {t, u};
      ASSERT_TRUE(cavity.plan(mesh, pair, created));
      cavity.commit(mesh);
    }
  ASSERT_NE(a, invalid_index) << "no positive 2→3 swap found";
  ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  ASSERT_TRUE(consistent(mesh));
  std::vector<Index> shell;
  mesh.shell(a, b, shell);
  ASSERT_FALSE(shell.empty());
  std::vector<Index> link_a, link_b;
  mesh.vertex_link(a, link_a);
  mesh.vertex_link(b, link_b);
  ASSERT_TRUE(std::binary_search(link_a.begin(), link_a.end(), c));
  ASSERT_TRUE(std::binary_search(link_b.begin(), link_b.end(), c));
  for (Index t : shell) ASSERT_LT(mesh.local_index(t, c), 0) << "c must not be on the ring of (a, b)";

  // What the collapse would make if nothing checked: a duplicate tet.
  {
    Tet_mesh_3 copy = mesh;
    std::vector<Index> ball;
    copy.ball(a, ball);
    Mesh_data naive = copy.to_mesh_data();
    naive.triangles.clear(), naive.triangle_refs.clear();
    std::vector<Index> old_to_new;
    copy.to_mesh_data(&old_to_new);
    std::set<std::array<Index, 4>> removed;
    for (Index t : shell) {
      auto tv = copy.tet_vertices(t);
      for (Index& x : tv) x = old_to_new[x];
      removed.insert(tv);
    }
    Mesh_data result;
    result.points = naive.points;
    for (auto tv : naive.tetrahedra) {
      if (removed.count(tv)) continue;
      for (Index& x : tv)
        if (x == old_to_new[a]) x = old_to_new[b];
      result.tetrahedra.push_back(tv);
    }
    const Validity_report r = check_validity(result);
    EXPECT_GT(r.count(validity_kind::duplicate_tetrahedron), 0u) << r.summary();
  }

  ASSERT_TRUE(collapse_keeps_topology(mesh, shell, a, b));  // the rank rule lets it through
  const Mesh_data before = mesh.to_mesh_data();
  const std::size_t rejected = ctx.counts().rejected;
  EXPECT_FALSE(collapse_edge(ctx, cavity, a, b));
  EXPECT_EQ(ctx.counts().rejected, rejected) << "refused by the link test, before any geometric check";
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

// The link condition on the surface. A lens: two domes of 3 tets each,
// around the edges a–w (below) and a–w' (above), glued on the triangle
// (a, b, x). Every vertex is on the boundary, and so are the three edges of
// the triangle, an inner face: a tunnel through the surface, as in a layer
// one tet thick. Collapsing a onto b (a short edge) passes the tet link
// condition (x is on the ring of (a, b)), makes positive tets and keeps the
// boundary normals within 45°, but merges the boundary edges a–x and b–x:
// the two domes are left touching along the edge b–x, a boundary that is no
// manifold (what `ar3 adapt` made in a boundary layer around a sphere, and
// later operations turned into two pinched vertices). It must be refused by
// the topological test, the mesh untouched.
TEST(CollapseEdge, SurfaceLinkConditionRefusesPinchingTheBoundary) {
  Mesh_data data;
  data.points = {{0.0, 0.0, 0.0},   {0.2, 0.0, 0.0}, {0.1, 1.0, 0.0},  // a, b, x
                 {0.07, 0.3, -0.4}, {0.13, 0.6, -0.4},                // v, w below
                 {0.07, 0.3, 0.4},  {0.13, 0.6, 0.4}};                // v', w' above
  const Index a = 0, b = 1, x = 2;
  for (const Index v : {Index(3), Index(5)}) {
    const Index w = v + 1;
    for (std::array<Index, 4> tet : {std::array{a, w, b, x}, std::array{a, w, x, v}, std::array{a, w, v, b}}) {
      if (det6(data.points[tet[0]], data.points[tet[1]], data.points[tet[2]], data.points[tet[3]]) < 0)
        std::swap(tet[2], tet[3]);
      data.tetrahedra.push_back(tet);
      data.tetrahedron_refs.push_back(1);
    }
  }
  data.point_refs.assign(data.points.size(), 0);
  ASSERT_TRUE(valid_by_oracle(data));
  Tet_mesh_3 mesh(data, {.ridge_angle_degrees = 180.0});  // one smooth patch, no ridges
  for (Index v : {a, b, x}) ASSERT_EQ(mesh.vertex_class(v), Vertex_class::surface);
  for (const auto& [v, w] : {std::pair{a, b}, std::pair{a, x}, std::pair{b, x}}) {
    ASSERT_TRUE(is_boundary_edge(mesh, v, w));
    ASSERT_FALSE(mesh.is_feature_edge(v, w));
  }
  std::vector<Index> shell;
  mesh.shell(a, b, shell);
  bool x_on_ring = false;
  for (Index t : shell) x_on_ring = x_on_ring || mesh.local_index(t, x) >= 0;
  ASSERT_TRUE(x_on_ring);
  ASSERT_TRUE(collapse_keeps_topology(mesh, shell, a, b));  // the rank rule lets it through
  ASSERT_EQ(worst_collapse_orientation(mesh, a, b), CGAL::POSITIVE);  // and so does geometry

  // What the collapse would make if the surface were not checked: a
  // non-manifold boundary.
  {
    std::vector<Index> old_to_new;
    const Mesh_data naive = mesh.to_mesh_data(&old_to_new);
    std::set<std::array<Index, 4>> removed;
    for (Index t : shell) {
      auto tv = mesh.tet_vertices(t);
      for (Index& v : tv) v = old_to_new[v];
      removed.insert(tv);
    }
    Mesh_data result;
    result.points = naive.points;
    for (auto tv : naive.tetrahedra) {
      if (removed.count(tv)) continue;
      for (Index& v : tv)
        if (v == old_to_new[a]) v = old_to_new[b];
      result.tetrahedra.push_back(tv);
    }
    const Validity_report r = check_validity(result);
    EXPECT_EQ(r.positive_tets, result.tetrahedra.size());
    EXPECT_GT(r.count(validity_kind::non_manifold_edge) + r.count(validity_kind::non_manifold_vertex), 0u)
        << r.summary();
  }

  Remeshing_context ctx(mesh, unit_field);
  ctx.acceptance().relative = no_quality_limit;
  Cavity cavity;
  const Mesh_data before = mesh.to_mesh_data();
  EXPECT_FALSE(collapse_edge(ctx, cavity, a, b));
  EXPECT_FALSE(collapse_edge(ctx, cavity, b, a));
  EXPECT_EQ(ctx.counts().rejected, 0u) << "refused by the link test, before any geometric check";
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

// A collapse that would invert a tet, built by hand: in the regular grid the
// ball of a = (1/3, 1/3, 1/3) is convex, so collapsing it onto b = (2/3, 2/3, 2/3)
// makes at worst flat tets; pulling one interior neighbour w of a toward a
// dents the ball so that b sees some face through w from behind. Such
// collapses are refused as geometry (one rejection counted), the mesh untouched.
TEST(CollapseEdge, RefusesACollapseThatInvertsATet) {
  const Mesh_data data = make_grid({.n = 3});
  const Index a = grid_vertex(3, 1, 1, 1), b = grid_vertex(3, 2, 2, 2);
  const Tet_mesh_3 grid(data);
  std::vector<Index> link;
  grid.vertex_link(a, link);
  std::size_t found = 0;
  for (Index w : link) {
    if (w == b || grid.vertex_class(w) != Vertex_class::interior) continue;
    for (double f : {0.3, 0.5, 0.7}) {
      Mesh_data d = data;
      for (int k = 0; k < 3; ++k) d.points[w][k] += f * (d.points[a][k] - d.points[w][k]);
      if (!check_validity(d).valid()) continue;
      Tet_mesh_3 mesh(d);
      if (worst_collapse_orientation(mesh, a, b) != CGAL::NEGATIVE) continue;
      ++found;
      Remeshing_context ctx(mesh, unit_field);
      ctx.acceptance().relative = no_quality_limit;
      Cavity cavity;
      const Mesh_data before = mesh.to_mesh_data();
      EXPECT_FALSE(collapse_edge(ctx, cavity, a, b));
      EXPECT_EQ(ctx.counts().rejected, 1u);
      EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
    }
  }
  EXPECT_GT(found, 0u);
}

// New edges longer than Collapse_options::max_new_length are refused.
TEST(CollapseEdge, RefusesNewEdgesLongerThanTheBound) {
  Tet_mesh_3 mesh(make_grid({.n = 3}));
  Remeshing_context ctx(mesh, unit_field);
  ctx.acceptance().relative = no_quality_limit;
  Cavity cavity;
  const Mesh_data before = mesh.to_mesh_data();
  const Index a = grid_vertex(3, 1, 1, 1), b = grid_vertex(3, 2, 1, 1);
  // Grid edges are 1/3..√3/3 long in the unit metric; a's far neighbours end up 2/3 from b.
  EXPECT_FALSE(collapse_edge(ctx, cavity, a, b, {.max_new_length = 0.5}));
  EXPECT_EQ(ctx.counts().rejected, 1u);
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before));
}

}  // namespace
