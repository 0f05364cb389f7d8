// Tests of Tet_mesh_3: adjacency, boundary patches, vertex classes, feature
// edges, neighbourhoods, free lists, compaction and conversion, all on meshes
// built here from Mesh_data so that every expected answer is known exactly.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/concepts.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace Anisotropic_remeshing_3;

using Point = std::array<double, 3>;

// ---- mesh builders ------------------------------------------------------------

/// Side ids given to the six sides of the unit cube when triangles are written.
enum Cube_side : int { x_min = 1, x_max = 2, y_min = 3, y_max = 4, z_min = 5, z_max = 6 };
constexpr int interface_ref = 7;

struct Grid_options {
  int cubes_per_axis = 1;
  bool boundary_triangles = true;
  /// Left half (x < 1/2) is subdomain 1, right half subdomain 2; needs an even count.
  bool two_subdomains = false;
  bool interface_triangles = false;
  /// Sides (Cube_side) whose triangles are left out even when triangles are written.
  std::set<int> omitted_sides = {};
  /// Moves the points after the topology is built (to bend the surface, jitter...).
  std::function<Point(const Point&)> deform = {};
};

double signed_volume6(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Vector_3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]), pd(d[0], d[1], d[2]);
  return (pb - pa).dot((pc - pa).cross(pd - pa));
}

/// The unit cube cut in cubes_per_axis³ cubes, each cut in the 6 tets of the
/// Kuhn (Freudenthal) triangulation along its (0,0,0)-(1,1,1) diagonal, all
/// positive. The same split in every cube makes the mesh conforming.
Mesh_data make_grid(const Grid_options& options) {
  const int n = options.cubes_per_axis;
  const int np = n + 1;
  auto index = [np](int i, int j, int k) { return Index(i + np * (j + np * k)); };
  Mesh_data data;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        data.points.push_back({double(i) / n, double(j) / n, double(k) / n});
        data.point_refs.push_back(0);
      }
  std::array<int, 3> axes = {0, 1, 2};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::sort(axes.begin(), axes.end());
        do {
          // The monotone path from the cube's low corner to its high corner.
          std::array<int, 3> corner = {i, j, k};
          std::array<Index, 4> tet;
          tet[0] = index(i, j, k);
          for (int s = 0; s < 3; ++s) {
            ++corner[axes[s]];
            tet[s + 1] = index(corner[0], corner[1], corner[2]);
          }
          if (signed_volume6(data.points[tet[0]], data.points[tet[1]], data.points[tet[2]], data.points[tet[3]]) < 0)
            std::swap(tet[2], tet[3]);
          data.tetrahedra.push_back(tet);
          data.tetrahedron_refs.push_back(options.two_subdomains && 2 * i >= n ? 2 : 1);
        } while (std::next_permutation(axes.begin(), axes.end()));
      }

  // Triangles: faces seen once are outer, faces between subdomains interfaces.
  std::map<Face_key, std::vector<std::pair<std::size_t, int>>> faces;
  for (std::size_t t = 0; t < data.tetrahedra.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const auto& tv = data.tetrahedra[t];
      const auto& l = tet_face_vertices[f];
      faces[face_key(tv[l[0]], tv[l[1]], tv[l[2]])].push_back({t, f});
    }
  auto side_of = [&](const std::array<Index, 3>& tri) {
    for (int axis = 0; axis < 3; ++axis)
      for (double value : {0.0, 1.0})
        if (std::all_of(tri.begin(), tri.end(), [&](Index v) { return data.points[v][axis] == value; }))
          return 1 + 2 * axis + (value == 1.0 ? 1 : 0);
    return 0;
  };
  for (const auto& [key, sides] : faces) {
    const auto [t, f] = sides.front();
    const auto& tv = data.tetrahedra[t];
    const auto& l = tet_face_vertices[f];
    const std::array<Index, 3> tri = {tv[l[0]], tv[l[1]], tv[l[2]]};
    if (sides.size() == 1 && options.boundary_triangles) {
      const int side = side_of(tri);
      if (options.omitted_sides.count(side)) continue;
      data.triangles.push_back(tri);
      data.triangle_refs.push_back(side);
    } else if (sides.size() == 2 && options.interface_triangles &&
               data.tetrahedron_refs[t] != data.tetrahedron_refs[sides.back().first]) {
      data.triangles.push_back(tri);
      data.triangle_refs.push_back(interface_ref);
    }
  }
  if (options.deform)
    for (Point& p : data.points) p = options.deform(p);
  return data;
}

Mesh_data make_cube(bool boundary_triangles) {
  return make_grid({.cubes_per_axis = 1, .boundary_triangles = boundary_triangles});
}

// ---- what a mesh is, independently of its numbering ------------------------------

Point point_of(const Tet_mesh_3& mesh, Index v) {
  const Vector_3& p = mesh.point(v);
  return {p[0], p[1], p[2]};
}

std::set<Index> face_vertex_set(const Tet_mesh_3& mesh, Index t, int i) {
  const auto& tv = mesh.tet_vertices(t);
  const auto& l = tet_face_vertices[i];
  return {tv[l[0]], tv[l[1]], tv[l[2]]};
}

/// Everything the mesh says, in terms of point coordinates only, so two meshes
/// that differ by a renumbering have equal signatures.
struct Mesh_signature {
  // per tet: its points in its own order (orientation kept), subdomain, face patches
  std::vector<std::tuple<std::array<Point, 4>, int, std::array<int, 4>>> tets;
  std::map<Point, std::pair<Vertex_class, int>> vertices;  // class, reference
  std::map<std::pair<Point, Point>, int> feature_edges;
  friend bool operator==(const Mesh_signature&, const Mesh_signature&) = default;
};

Mesh_signature signature(const Tet_mesh_3& mesh) {
  Mesh_signature s;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    std::array<Point, 4> points;
    std::array<int, 4> patches;
    for (int i = 0; i < 4; ++i) {
      points[i] = point_of(mesh, mesh.tet_vertices(t)[i]);
      patches[i] = mesh.face_patch(t, i);
    }
    s.tets.push_back({points, mesh.subdomain(t), patches});
  }
  std::sort(s.tets.begin(), s.tets.end());
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v)) s.vertices[point_of(mesh, v)] = {mesh.vertex_class(v), mesh.vertex_ref(v)};
  for (const auto& [key, ref] : mesh.feature_edges()) {
    Point a = point_of(mesh, Index(key >> 32)), b = point_of(mesh, Index(key & 0xffffffffu));
    if (b < a) std::swap(a, b);
    s.feature_edges[{a, b}] = ref;
  }
  return s;
}

/// Adjacency is symmetric, neighbours share exactly the face between them,
/// faces without a neighbour are boundary faces with a patch, interfaces carry
/// the same patch on both sides, and incident tets contain their vertex.
::testing::AssertionResult adjacency_is_consistent(const Tet_mesh_3& mesh) {
  std::map<std::set<Index>, int> face_uses;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t))
      for (int i = 0; i < 4; ++i) ++face_uses[face_vertex_set(mesh, t, i)];
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(t, i);
      const auto face = face_vertex_set(mesh, t, i);
      if (n == invalid_index) {
        if (face_uses[face] != 1)
          return ::testing::AssertionFailure() << "tet " << t << " face " << i << " has no neighbour but is shared";
        if (mesh.face_patch(t, i) == no_patch)
          return ::testing::AssertionFailure() << "boundary face " << i << " of tet " << t << " has no patch";
        continue;
      }
      if (n >= mesh.tet_capacity() || !mesh.is_tet_alive(n))
        return ::testing::AssertionFailure() << "tet " << t << " face " << i << ": neighbour " << n << " is not alive";
      const int j = mesh.neighbor_index(n, t);
      if (j < 0 || mesh.neighbor(n, j) != t)
        return ::testing::AssertionFailure() << "tet " << n << " does not point back to tet " << t;
      if (face_vertex_set(mesh, n, j) != face)
        return ::testing::AssertionFailure() << "tets " << t << " and " << n << " disagree on their shared face";
      if (mesh.tet_vertices(t)[i] == mesh.tet_vertices(n)[j])
        return ::testing::AssertionFailure() << "tets " << t << " and " << n << " have the same opposite vertex";
      if (mesh.face_patch(t, i) != mesh.face_patch(n, j))
        return ::testing::AssertionFailure() << "tets " << t << " and " << n << " disagree on the patch of their face";
      if (mesh.subdomain(t) != mesh.subdomain(n) && mesh.face_patch(t, i) == no_patch)
        return ::testing::AssertionFailure() << "interface face between tets " << t << " and " << n << " has no patch";
    }
  }
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    if (!mesh.is_vertex_alive(v) || mesh.incident_tet(v) == invalid_index) continue;
    const Index t = mesh.incident_tet(v);
    if (t >= mesh.tet_capacity() || !mesh.is_tet_alive(t) || mesh.local_index(t, v) < 0)
      return ::testing::AssertionFailure() << "incident tet " << t << " of vertex " << v << " does not contain it";
  }
  return ::testing::AssertionSuccess();
}

std::set<int> patch_ids(const Tet_mesh_3& mesh) {
  std::set<int> ids;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t))
      for (int i = 0; i < 4; ++i)
        if (mesh.face_patch(t, i) != no_patch) ids.insert(mesh.face_patch(t, i));
  return ids;
}

/// The cube side (Cube_side) a face lies on, 0 when none.
int cube_side_of_face(const Tet_mesh_3& mesh, Index t, int i) {
  const auto face = face_vertex_set(mesh, t, i);
  for (int axis = 0; axis < 3; ++axis)
    for (double value : {0.0, 1.0})
      if (std::all_of(face.begin(), face.end(), [&](Index v) { return mesh.point(v)[axis] == value; }))
        return 1 + 2 * axis + (value == 1.0 ? 1 : 0);
  return 0;
}

/// How many coordinates of p are 0 or 1: 3 at a cube corner, 2 on an edge,
/// 1 on a side, 0 inside.
int coordinates_on_cube_boundary(const Vector_3& p) {
  int count = 0;
  for (int k = 0; k < 3; ++k) count += (p[k] == 0.0 || p[k] == 1.0);
  return count;
}

std::vector<Index> tets_containing(const Tet_mesh_3& mesh, std::initializer_list<Index> vertices) {
  std::vector<Index> out;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) &&
        std::all_of(vertices.begin(), vertices.end(), [&](Index v) { return mesh.local_index(t, v) >= 0; }))
      out.push_back(t);
  return out;
}

std::vector<Index> sorted(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// ---- adjacency and boundary -------------------------------------------------------

TEST(Tet_mesh_3, CubeHasSixTetsAndConsistentAdjacency) {
  for (bool triangles : {true, false}) {
    SCOPED_TRACE(triangles ? "with boundary triangles" : "without boundary triangles");
    const Tet_mesh_3 mesh(make_cube(triangles));
    EXPECT_EQ(mesh.number_of_vertices(), 8u);
    EXPECT_EQ(mesh.number_of_tets(), 6u);
    EXPECT_TRUE(adjacency_is_consistent(mesh));
    int boundary_faces = 0, inner_faces = 0;
    for (Index t = 0; t < 6; ++t)
      for (int i = 0; i < 4; ++i) {
        if (mesh.neighbor(t, i) == invalid_index) {
          ++boundary_faces;
          EXPECT_TRUE(mesh.is_boundary_face(t, i));
          EXPECT_NE(cube_side_of_face(mesh, t, i), 0) << "a face with no neighbour must lie on the cube's surface";
        } else {
          ++inner_faces;
          EXPECT_FALSE(mesh.is_boundary_face(t, i)) << "a face inside one subdomain has no patch";
        }
      }
    EXPECT_EQ(boundary_faces, 12);
    EXPECT_EQ(inner_faces, 12);  // 6 inner faces, seen from both sides
  }
}

// Change stamps (the quality cache's ground): a moved vertex, a touched
// vertex and a new tet raise the stamps of exactly the tets they belong to;
// compact() starts a new epoch.
TEST(Tet_mesh_3, ChangeStampsFollowMovesTouchesAndNewTets) {
  Tet_mesh_3 mesh(make_cube(true));
  auto stamps = [&] {
    std::vector<std::uint32_t> s;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) s.push_back(mesh.tet_stamp(t));
    return s;
  };
  auto holds = [&](Index t, Index v) {
    const auto tv = mesh.tet_vertices(t);
    return std::find(tv.begin(), tv.end(), v) != tv.end();
  };
  for (Index v = 0; v < 8; ++v) {
    SCOPED_TRACE("vertex " + std::to_string(v));
    const std::vector<std::uint32_t> before = stamps();
    const std::uint32_t clock = mesh.stamp_clock();
    if (v % 2) mesh.set_point(v, mesh.point(v));
    else mesh.touch_vertex(v);
    EXPECT_GT(mesh.stamp_clock(), clock);
    const std::vector<std::uint32_t> after = stamps();
    for (Index t = 0; t < 6; ++t) {
      EXPECT_LE(before[t], clock) << "tet " << t;
      if (holds(t, v)) EXPECT_GT(after[t], clock) << "tet " << t;
      else EXPECT_EQ(after[t], before[t]) << "tet " << t;
    }
  }
  const std::uint32_t clock = mesh.stamp_clock();
  const auto tv = mesh.tet_vertices(0);
  mesh.remove_tet(0);
  const Index t = mesh.add_tet(tv, 1);  // the same slot again: a new tet all the same
  EXPECT_EQ(t, 0u);
  EXPECT_GT(mesh.tet_stamp(t), clock);
  const std::uint64_t epoch = mesh.stamp_epoch();
  mesh.compact();
  EXPECT_GT(mesh.stamp_epoch(), epoch);
  for (Index u = 0; u < mesh.tet_capacity(); ++u) EXPECT_LE(mesh.tet_stamp(u), mesh.stamp_clock());
}

TEST(Tet_mesh_3, GridAdjacencyIsSymmetric) {
  for (bool triangles : {true, false}) {
    SCOPED_TRACE(triangles ? "with boundary triangles" : "without boundary triangles");
    const int n = 3;
    const Tet_mesh_3 mesh(make_grid({.cubes_per_axis = n, .boundary_triangles = triangles}));
    EXPECT_EQ(mesh.number_of_vertices(), std::size_t((n + 1) * (n + 1) * (n + 1)));
    EXPECT_EQ(mesh.number_of_tets(), std::size_t(6 * n * n * n));
    EXPECT_TRUE(adjacency_is_consistent(mesh));
    int boundary_faces = 0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      for (int i = 0; i < 4; ++i) boundary_faces += mesh.neighbor(t, i) == invalid_index;
    EXPECT_EQ(boundary_faces, 6 * 2 * n * n);
  }
}

TEST(Tet_mesh_3, GivenTrianglesSetThePatches) {
  const Tet_mesh_3 mesh(make_grid({.cubes_per_axis = 2}));
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i)
      if (mesh.neighbor(t, i) == invalid_index) {
        EXPECT_EQ(mesh.face_patch(t, i), cube_side_of_face(mesh, t, i));
      }
  EXPECT_EQ(patch_ids(mesh), (std::set<int>{1, 2, 3, 4, 5, 6}));
}

/// Without triangles, every side of the cube becomes one patch of its own.
void expect_one_patch_per_cube_side(const Tet_mesh_3& mesh) {
  std::map<int, std::set<int>> patches_of_side, sides_of_patch;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i)
      if (mesh.neighbor(t, i) == invalid_index) {
        const int side = cube_side_of_face(mesh, t, i);
        patches_of_side[side].insert(mesh.face_patch(t, i));
        sides_of_patch[mesh.face_patch(t, i)].insert(side);
      }
  EXPECT_EQ(patches_of_side.size(), 6u);
  EXPECT_EQ(sides_of_patch.size(), 6u);
  for (const auto& [side, patches] : patches_of_side) EXPECT_EQ(patches.size(), 1u) << "side " << side;
  for (const auto& [patch, sides] : sides_of_patch) EXPECT_EQ(sides.size(), 1u) << "patch " << patch;
}

TEST(Tet_mesh_3, MissingTrianglesAreRebuiltAsOnePatchPerCubeSide) {
  for (int n : {1, 2, 3}) {
    SCOPED_TRACE("cubes per axis: " + std::to_string(n));
    const Tet_mesh_3 mesh(make_grid({.cubes_per_axis = n, .boundary_triangles = false}));
    EXPECT_EQ(patch_ids(mesh).size(), 6u);
    expect_one_patch_per_cube_side(mesh);
  }
}

TEST(Tet_mesh_3, PartlyMissingTrianglesGetNewIdsAfterTheLargestGivenOne) {
  const Tet_mesh_3 mesh(make_grid({.cubes_per_axis = 2, .omitted_sides = {x_min}}));
  expect_one_patch_per_cube_side(mesh);
  std::set<int> x_min_patches;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i)
      if (mesh.neighbor(t, i) == invalid_index && cube_side_of_face(mesh, t, i) == x_min)
        x_min_patches.insert(mesh.face_patch(t, i));
  EXPECT_EQ(x_min_patches, (std::set<int>{z_max + 1}));
}

/// Faces of the plane x = 1/2 between subdomains 1 and 2.
std::vector<std::pair<Index, int>> interface_faces(const Tet_mesh_3& mesh) {
  std::vector<std::pair<Index, int>> out;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(t, i);
      if (n != invalid_index && mesh.subdomain(n) != mesh.subdomain(t)) out.push_back({t, i});
    }
  return out;
}

TEST(Tet_mesh_3, InterfaceBetweenSubdomainsGetsOnePatchOnBothSides) {
  const int n = 4;
  for (bool triangles : {true, false}) {
    SCOPED_TRACE(triangles ? "with boundary and interface triangles" : "without triangles");
    const Tet_mesh_3 mesh(make_grid({.cubes_per_axis = n,
                                     .boundary_triangles = triangles,
                                     .two_subdomains = true,
                                     .interface_triangles = triangles}));
    EXPECT_TRUE(adjacency_is_consistent(mesh));
    const auto faces = interface_faces(mesh);
    EXPECT_EQ(faces.size(), std::size_t(2 * 2 * n * n));  // 2n² triangles, both sides
    std::set<int> interface_patches;
    for (const auto& [t, i] : faces) {
      for (Index v : face_vertex_set(mesh, t, i)) EXPECT_EQ(mesh.point(v)[0], 0.5);
      EXPECT_TRUE(mesh.is_boundary_face(t, i));
      const Index other = mesh.neighbor(t, i);
      EXPECT_EQ(mesh.face_patch(other, mesh.neighbor_index(other, t)), mesh.face_patch(t, i));
      interface_patches.insert(mesh.face_patch(t, i));
    }
    ASSERT_EQ(interface_patches.size(), 1u) << "the planar interface is one patch";
    if (triangles) {
      EXPECT_EQ(*interface_patches.begin(), interface_ref);
      EXPECT_EQ(patch_ids(mesh), (std::set<int>{1, 2, 3, 4, 5, 6, interface_ref}));
    } else {
      // x_min, x_max, four sides cut in two by the interface, and the interface.
      EXPECT_EQ(patch_ids(mesh).size(), 11u);
      std::set<int> outer;
      for (Index t = 0; t < mesh.tet_capacity(); ++t)
        for (int i = 0; i < 4; ++i)
          if (mesh.neighbor(t, i) == invalid_index) outer.insert(mesh.face_patch(t, i));
      EXPECT_EQ(outer.count(*interface_patches.begin()), 0u);
    }
    // Interface vertices are surface vertices; where the interface meets the
    // outer boundary they are ridges, and corners on the cube's edges.
    for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
      const Vector_3& p = mesh.point(v);
      if (p[0] != 0.5) continue;
      const int on_boundary = coordinates_on_cube_boundary(p);
      const Vertex_class expected = on_boundary == 0   ? Vertex_class::surface
                                    : on_boundary == 1 ? Vertex_class::ridge
                                                       : Vertex_class::corner;
      EXPECT_EQ(mesh.vertex_class(v), expected) << "vertex at " << p.transpose();
    }
  }
}

// ---- vertex classes and feature edges ------------------------------------------------

void expect_cube_classes_and_feature_edges(const Tet_mesh_3& mesh, int n) {
  std::map<Vertex_class, int> count;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    const Vector_3& p = mesh.point(v);
    const Vertex_class expected = std::array{Vertex_class::interior, Vertex_class::surface, Vertex_class::ridge,
                                             Vertex_class::corner}[coordinates_on_cube_boundary(p)];
    EXPECT_EQ(mesh.vertex_class(v), expected) << "vertex " << v << " at " << p.transpose();
    ++count[mesh.vertex_class(v)];
  }
  EXPECT_EQ(count[Vertex_class::corner], 8);
  EXPECT_EQ(count[Vertex_class::ridge], 12 * (n - 1));
  EXPECT_EQ(count[Vertex_class::surface], 6 * (n - 1) * (n - 1));
  EXPECT_EQ(count[Vertex_class::interior], (n - 1) * (n - 1) * (n - 1));

  // The feature edges are the 12 cube edges, each cut in n.
  EXPECT_EQ(mesh.feature_edges().size(), std::size_t(12 * n));
  for (const auto& [key, ref] : mesh.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    EXPECT_TRUE(mesh.is_feature_edge(a, b));
    EXPECT_TRUE(mesh.is_feature_edge(b, a));
    EXPECT_GE(coordinates_on_cube_boundary(mesh.point(a)), 2);
    EXPECT_GE(coordinates_on_cube_boundary(mesh.point(b)), 2);
    const Vector_3 d = mesh.point(b) - mesh.point(a);
    EXPECT_NEAR(d.norm(), 1.0 / n, 1e-12) << "a feature edge joins consecutive points of a cube edge";
    EXPECT_EQ((d.array().abs() > 0).count(), 1) << "a feature edge is parallel to an axis";
    // both ends share the two coordinates that put them on a cube edge
    int shared = 0;
    for (int k = 0; k < 3; ++k)
      shared += mesh.point(a)[k] == mesh.point(b)[k] && (mesh.point(a)[k] == 0 || mesh.point(a)[k] == 1);
    EXPECT_EQ(shared, 2);
  }
}

TEST(Tet_mesh_3, CubeVertexClassesAndFeatureEdges) {
  for (int n : {1, 2, 3}) {
    for (bool triangles : {true, false}) {
      SCOPED_TRACE("cubes per axis: " + std::to_string(n) + (triangles ? ", with triangles" : ", without"));
      expect_cube_classes_and_feature_edges(
          Tet_mesh_3(make_grid({.cubes_per_axis = n, .boundary_triangles = triangles})), n);
    }
  }
}

TEST(Tet_mesh_3, GivenCornersRidgesAndRequiredVerticesAreHonoured) {
  // Two cubes per axis; point (i, j, k) has index i + 3 (j + 3 k).
  auto index = [](int i, int j, int k) { return Index(i + 3 * (j + 3 * k)); };
  Mesh_data data = make_grid({.cubes_per_axis = 2});
  // A feature line across the z = 0 side, along y = 1/2, with reference 5.
  data.edges = {{index(0, 1, 0), index(1, 1, 0)}, {index(1, 1, 0), index(2, 1, 0)},
                // half of a cube edge, given as a plain edge with reference 9
                {index(0, 0, 0), index(1, 0, 0)}};
  data.edge_refs = {5, 5, 9};
  data.ridges = {0, 1};
  data.corners = {index(1, 1, 2)};             // the centre of the z = 1 side
  data.required_vertices = {index(1, 1, 1)};  // the centre of the cube
  const Tet_mesh_3 mesh(data);

  EXPECT_TRUE(mesh.is_feature_edge(index(0, 1, 0), index(1, 1, 0)));
  EXPECT_TRUE(mesh.is_feature_edge(index(2, 1, 0), index(1, 1, 0)));
  EXPECT_EQ(mesh.feature_edge_ref(index(0, 1, 0), index(1, 1, 0)), 5);
  EXPECT_EQ(mesh.feature_edge_ref(index(1, 1, 0), index(2, 1, 0)), 5);
  EXPECT_EQ(mesh.feature_edges().size(), 12u * 2 + 2);
  // A plain edge lying on a detected ridge gives it its reference.
  EXPECT_EQ(mesh.feature_edge_ref(index(0, 0, 0), index(1, 0, 0)), 9);
  EXPECT_EQ(mesh.feature_edge_ref(index(1, 0, 0), index(2, 0, 0)), 0);
  EXPECT_FALSE(mesh.is_feature_edge(index(0, 0, 0), index(1, 1, 0)));
  EXPECT_EQ(mesh.feature_edge_ref(index(0, 0, 0), index(1, 1, 0)), 0);

  EXPECT_EQ(mesh.vertex_class(index(1, 1, 0)), Vertex_class::ridge) << "middle of the given feature line";
  EXPECT_EQ(mesh.vertex_class(index(0, 1, 0)), Vertex_class::corner) << "where the given line meets a cube edge";
  EXPECT_EQ(mesh.vertex_class(index(2, 1, 0)), Vertex_class::corner);
  EXPECT_EQ(mesh.vertex_class(index(1, 0, 0)), Vertex_class::corner) << "where the reference along a ridge changes";
  EXPECT_EQ(mesh.vertex_class(index(1, 1, 2)), Vertex_class::corner) << "given corner";
  EXPECT_EQ(mesh.vertex_class(index(1, 1, 1)), Vertex_class::corner) << "given required vertex";
  EXPECT_EQ(mesh.vertex_class(index(1, 2, 2)), Vertex_class::ridge) << "untouched cube edge";
  EXPECT_EQ(mesh.vertex_class(index(1, 0, 1)), Vertex_class::surface) << "untouched side";
}

/// Two cubes per axis, with the z = 1 side folded along x = 1/2 into a roof
/// whose two halves make `fold_degrees` between their normals. All other
/// sides stay planar.
Mesh_data make_roof(double fold_degrees, bool boundary_triangles) {
  const double slope = std::tan(0.5 * fold_degrees * std::numbers::pi / 180.0);
  return make_grid({.cubes_per_axis = 2,
                    .boundary_triangles = boundary_triangles,
                    .deform = [slope](const Point& p) {
                      return Point{p[0], p[1], p[2] * (1.0 + slope * (0.5 - std::abs(p[0] - 0.5)))};
                    }});
}

TEST(Tet_mesh_3, RidgeAngleOptionDecidesWhetherAFoldIsARidge) {
  // Point (i, j, k) has index i + 3 (j + 3 k); the fold is the line i = 1, k = 2.
  auto index = [](int i, int j, int k) { return Index(i + 3 * (j + 3 * k)); };
  const Index fold_middle = index(1, 1, 2), fold_end = index(1, 0, 2);
  struct Case {
    double fold_degrees, ridge_angle_degrees;
    bool fold_is_ridge;
  };
  for (const Case& c : {Case{20, 45, false}, Case{20, 15, true}, Case{50, 45, true}, Case{50, 55, false}}) {
    for (bool triangles : {true, false}) {
      SCOPED_TRACE("fold " + std::to_string(c.fold_degrees) + "°, ridge angle " +
                   std::to_string(c.ridge_angle_degrees) + "°" + (triangles ? ", with triangles" : ", without"));
      const Tet_mesh_3 mesh(make_roof(c.fold_degrees, triangles), {.ridge_angle_degrees = c.ridge_angle_degrees});
      EXPECT_EQ(mesh.is_feature_edge(fold_middle, fold_end), c.fold_is_ridge);
      EXPECT_EQ(mesh.is_feature_edge(fold_middle, index(1, 2, 2)), c.fold_is_ridge);
      EXPECT_EQ(mesh.feature_edges().size(), std::size_t(24 + (c.fold_is_ridge ? 2 : 0)));
      EXPECT_EQ(mesh.vertex_class(fold_middle), c.fold_is_ridge ? Vertex_class::ridge : Vertex_class::surface);
      // The end of the fold is on the (bent) top edge of the y = 0 side: a
      // ridge where that edge turns less than the ridge angle, a corner where
      // the fold meets it.
      EXPECT_EQ(mesh.vertex_class(fold_end), c.fold_is_ridge ? Vertex_class::corner : Vertex_class::ridge);
      if (!triangles) {
        EXPECT_EQ(patch_ids(mesh).size(), c.fold_is_ridge ? 7u : 6u);
      }
    }
  }
}

TEST(Tet_mesh_3, KnifeEdgesInOnePatchAreRidges) {
  // A flat tet: the faces along each edge of its base make 160° or more
  // between their normals, the three upper faces about 26°. Given as one
  // patch, the angle alone must make the base edges ridges.
  Mesh_data data;
  data.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0.1}};
  data.tetrahedra = {{0, 1, 2, 3}};
  data.triangles = {{0, 2, 1}, {1, 2, 3}, {0, 3, 2}, {0, 1, 3}};
  data.triangle_refs = {1, 1, 1, 1};
  const Tet_mesh_3 mesh(data);
  EXPECT_EQ(mesh.feature_edges().size(), 3u);
  EXPECT_TRUE(mesh.is_feature_edge(0, 1));
  EXPECT_TRUE(mesh.is_feature_edge(1, 2));
  EXPECT_TRUE(mesh.is_feature_edge(2, 0));
  for (Index v : {0, 1, 2}) EXPECT_EQ(mesh.vertex_class(v), Vertex_class::corner) << "the base turns sharply at " << v;
  EXPECT_EQ(mesh.vertex_class(3), Vertex_class::surface);
}

// ---- neighbourhoods ----------------------------------------------------------------

std::vector<Mesh_data> neighbourhood_test_meshes() {
  return {make_cube(true), make_grid({.cubes_per_axis = 3}),
          make_grid({.cubes_per_axis = 2, .boundary_triangles = false, .two_subdomains = true})};
}

TEST(Tet_mesh_3, BallIsExactlyTheTetsContainingTheVertex) {
  for (const Mesh_data& data : neighbourhood_test_meshes()) {
    const Tet_mesh_3 mesh(data);
    std::vector<Index> ball;
    for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
      mesh.ball(v, ball);
      const std::size_t size = ball.size();
      EXPECT_EQ(sorted(ball), tets_containing(mesh, {v})) << "vertex " << v;
      EXPECT_EQ(std::set<Index>(ball.begin(), ball.end()).size(), size) << "no tet twice in the ball of " << v;
    }
  }
}

TEST(Tet_mesh_3, BallOfAnIsolatedVertexIsEmpty) {
  Mesh_data data = make_cube(true);
  data.points.push_back({5, 5, 5});
  const Tet_mesh_3 mesh(data);
  std::vector<Index> ball = {1, 2, 3};
  mesh.ball(8, ball);
  EXPECT_TRUE(ball.empty());
  EXPECT_EQ(mesh.vertex_class(8), Vertex_class::interior);
}

TEST(Tet_mesh_3, ShellIsExactlyTheTetsContainingTheEdge) {
  for (const Mesh_data& data : neighbourhood_test_meshes()) {
    const Tet_mesh_3 mesh(data);
    std::vector<Index> shell;
    int edges = 0;
    for (Index a = 0; a < mesh.vertex_capacity(); ++a)
      for (Index b = 0; b < mesh.vertex_capacity(); ++b) {
        if (a == b) continue;
        mesh.shell(a, b, shell);
        const auto expected = tets_containing(mesh, {a, b});
        EXPECT_EQ(sorted(shell), expected) << "edge " << a << "-" << b;
        edges += !expected.empty();
      }
    EXPECT_GT(edges, 0);
  }
}

TEST(Tet_mesh_3, VertexLinkIsTheSortedSetOfAdjacentVertices) {
  for (const Mesh_data& data : neighbourhood_test_meshes()) {
    const Tet_mesh_3 mesh(data);
    std::vector<Index> link;
    for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
      std::set<Index> expected;
      for (Index t : tets_containing(mesh, {v}))
        for (Index w : mesh.tet_vertices(t))
          if (w != v) expected.insert(w);
      mesh.vertex_link(v, link);
      EXPECT_EQ(link, std::vector<Index>(expected.begin(), expected.end())) << "vertex " << v;
    }
  }
}

// ---- free lists ----------------------------------------------------------------------

TEST(Tet_mesh_3, RemovedVerticesAreReusedByAddVertex) {
  Tet_mesh_3 mesh(make_cube(true));
  mesh.remove_vertex(3);
  mesh.remove_vertex(5);
  EXPECT_FALSE(mesh.is_vertex_alive(3));
  EXPECT_FALSE(mesh.is_vertex_alive(5));
  EXPECT_TRUE(mesh.is_vertex_alive(4));
  EXPECT_EQ(mesh.number_of_vertices(), 6u);
  EXPECT_EQ(mesh.vertex_capacity(), 8u);

  const Index a = mesh.add_vertex(Vector_3(2, 0, 0), Vertex_class::surface, 11);
  const Index b = mesh.add_vertex(Vector_3(3, 0, 0), Vertex_class::ridge);
  EXPECT_EQ((std::set<Index>{a, b}), (std::set<Index>{3, 5}));
  EXPECT_EQ(mesh.vertex_capacity(), 8u);
  EXPECT_EQ(mesh.number_of_vertices(), 8u);
  EXPECT_TRUE(mesh.is_vertex_alive(a));
  EXPECT_EQ(mesh.point(a), Vector_3(2, 0, 0));
  EXPECT_EQ(mesh.vertex_class(a), Vertex_class::surface);
  EXPECT_EQ(mesh.vertex_ref(a), 11);
  EXPECT_EQ(mesh.vertex_class(b), Vertex_class::ridge);
  EXPECT_EQ(mesh.incident_tet(a), invalid_index) << "a reused vertex starts without incident tet";

  const Index c = mesh.add_vertex(Vector_3(4, 0, 0), Vertex_class::interior);
  EXPECT_EQ(c, 8u) << "with the free list empty, vertices are appended";
  EXPECT_EQ(mesh.vertex_capacity(), 9u);
}

TEST(Tet_mesh_3, RemovedTetsAreReusedByAddTet) {
  Tet_mesh_3 mesh(make_cube(true));
  mesh.remove_tet(2);
  mesh.remove_tet(4);
  EXPECT_FALSE(mesh.is_tet_alive(2));
  EXPECT_FALSE(mesh.is_tet_alive(4));
  EXPECT_EQ(mesh.number_of_tets(), 4u);
  EXPECT_EQ(mesh.tet_capacity(), 6u);

  const std::array<Index, 4> vertices = {0, 1, 3, 7};
  const Index a = mesh.add_tet(vertices, 42);
  const Index b = mesh.add_tet({0, 2, 3, 7}, 43);
  EXPECT_EQ((std::set<Index>{a, b}), (std::set<Index>{2, 4}));
  EXPECT_EQ(mesh.tet_capacity(), 6u);
  EXPECT_EQ(mesh.number_of_tets(), 6u);
  EXPECT_TRUE(mesh.is_tet_alive(a));
  EXPECT_EQ(mesh.tet_vertices(a), vertices);
  EXPECT_EQ(mesh.subdomain(a), 42);
  EXPECT_EQ(mesh.subdomain(b), 43);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(mesh.neighbor(a, i), invalid_index) << "a reused tet starts without neighbours";
    EXPECT_EQ(mesh.face_patch(a, i), no_patch) << "a reused tet starts without patches";
  }
  EXPECT_EQ(mesh.add_tet({0, 1, 2, 3}, 1), 6u) << "with the free list empty, tets are appended";
  EXPECT_EQ(mesh.number_of_tets(), 7u);
}

// ---- compaction ----------------------------------------------------------------------

/// Renumbers vertex v and tet t by hand the way local operators leave a mesh:
/// each gets a copy at the end of the arrays and the original is removed, so
/// the mesh is unchanged but has dead entries in the middle.
void move_vertex_and_tet_to_the_end(Tet_mesh_3& mesh, Index v, Index t) {
  std::vector<Index> ball;
  mesh.ball(v, ball);
  const Index w = mesh.add_vertex(mesh.point(v), mesh.vertex_class(v), mesh.vertex_ref(v));
  // Feature edges of v become feature edges of w.
  std::vector<std::pair<Index, int>> features;
  for (const auto& [key, ref] : mesh.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    if (a == v || b == v) features.push_back({a == v ? b : a, ref});
  }
  for (const auto& [other, ref] : features) {
    mesh.remove_feature_edge(v, other);
    mesh.add_feature_edge(w, other, ref);
  }
  // Tets of the ball are rebuilt with w in place of v; t is moved as well.
  for (Index old : ball) {
    std::array<Index, 4> tv = mesh.tet_vertices(old);
    for (Index& x : tv)
      if (x == v) x = w;
    const Index copy = mesh.add_tet(tv, mesh.subdomain(old));
    for (int i = 0; i < 4; ++i) {
      mesh.set_face_patch(copy, i, mesh.face_patch(old, i));
      const Index n = mesh.neighbor(old, i);
      mesh.set_neighbor(copy, i, n);
      if (n != invalid_index) mesh.set_neighbor(n, mesh.neighbor_index(n, old), copy);
    }
    for (Index x : tv) mesh.set_incident_tet(x, copy);
    mesh.remove_tet(old);
  }
  if (mesh.is_tet_alive(t)) {
    const std::array<Index, 4> tv = mesh.tet_vertices(t);
    const Index copy = mesh.add_tet(tv, mesh.subdomain(t));
    for (int i = 0; i < 4; ++i) {
      mesh.set_face_patch(copy, i, mesh.face_patch(t, i));
      const Index n = mesh.neighbor(t, i);
      mesh.set_neighbor(copy, i, n);
      if (n != invalid_index) mesh.set_neighbor(n, mesh.neighbor_index(n, t), copy);
    }
    for (Index x : tv) mesh.set_incident_tet(x, copy);
    mesh.remove_tet(t);
  }
  mesh.remove_vertex(v);
}

/// A mesh with every kind of data (two subdomains, rebuilt patches, a given
/// feature line with a reference, point references) and dead entries.
Tet_mesh_3 make_mesh_with_dead_entries() {
  Mesh_data data = make_grid({.cubes_per_axis = 2, .boundary_triangles = false, .two_subdomains = true});
  data.edges = {{0, 1}};  // half a cube edge, reference 3
  data.edge_refs = {3};
  data.point_refs[4] = 8;
  Tet_mesh_3 mesh(data);
  move_vertex_and_tet_to_the_end(mesh, 1, 10);   // a ridge vertex with the referenced feature edge
  move_vertex_and_tet_to_the_end(mesh, 4, 20);   // a surface vertex with a reference
  move_vertex_and_tet_to_the_end(mesh, 13, 30);  // the interior vertex, at the centre
  return mesh;
}

TEST(Tet_mesh_3, MovingEntitiesByHandKeepsTheMesh) {
  // The helper above must itself be right for the compaction tests to mean anything.
  const Tet_mesh_3 original(make_grid({.cubes_per_axis = 2, .boundary_triangles = false, .two_subdomains = true}));
  Tet_mesh_3 mesh = original;
  move_vertex_and_tet_to_the_end(mesh, 13, 30);
  EXPECT_LT(mesh.number_of_tets(), mesh.tet_capacity());
  EXPECT_LT(mesh.number_of_vertices(), mesh.vertex_capacity());
  EXPECT_TRUE(adjacency_is_consistent(mesh));
  EXPECT_EQ(signature(mesh), signature(original));
}

TEST(Tet_mesh_3, CompactDropsDeadEntitiesAndKeepsTheMesh) {
  Tet_mesh_3 mesh = make_mesh_with_dead_entries();
  ASSERT_TRUE(adjacency_is_consistent(mesh));
  const Mesh_signature before = signature(mesh);
  const std::size_t vertex_count = mesh.number_of_vertices(), tet_count = mesh.number_of_tets();
  const std::size_t old_capacity = mesh.vertex_capacity();
  std::vector<Point> old_points;
  std::vector<bool> old_alive;
  for (Index v = 0; v < old_capacity; ++v) {
    old_points.push_back(point_of(mesh, v));
    old_alive.push_back(mesh.is_vertex_alive(v));
  }

  const std::vector<Index> old_to_new = mesh.compact();

  EXPECT_EQ(mesh.vertex_capacity(), vertex_count);
  EXPECT_EQ(mesh.number_of_vertices(), vertex_count);
  EXPECT_EQ(mesh.tet_capacity(), tet_count);
  EXPECT_EQ(mesh.number_of_tets(), tet_count);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) EXPECT_TRUE(mesh.is_vertex_alive(v));
  for (Index t = 0; t < mesh.tet_capacity(); ++t) EXPECT_TRUE(mesh.is_tet_alive(t));
  EXPECT_TRUE(adjacency_is_consistent(mesh));
  EXPECT_EQ(signature(mesh), before);

  // The returned map sends each live vertex to its new index, dead ones nowhere.
  ASSERT_EQ(old_to_new.size(), old_capacity);
  std::set<Index> targets;
  for (Index v = 0; v < old_capacity; ++v) {
    if (!old_alive[v]) {
      EXPECT_EQ(old_to_new[v], invalid_index);
      continue;
    }
    ASSERT_LT(old_to_new[v], mesh.vertex_capacity());
    EXPECT_EQ(point_of(mesh, old_to_new[v]), old_points[v]);
    targets.insert(old_to_new[v]);
  }
  EXPECT_EQ(targets.size(), vertex_count);

  // Every vertex can still find its ball, and new entities append.
  std::vector<Index> ball;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    mesh.ball(v, ball);
    EXPECT_EQ(sorted(ball), tets_containing(mesh, {v}));
  }
  EXPECT_EQ(mesh.add_vertex(Vector_3(9, 9, 9), Vertex_class::interior), vertex_count);
  EXPECT_EQ(mesh.add_tet({0, 1, 2, 3}, 1), tet_count);
}

TEST(Tet_mesh_3, FeatureEdgesLeftAtRemovedVerticesAreDropped) {
  // An operator that forgets to remove them must not leave edges to nowhere.
  Tet_mesh_3 mesh(make_cube(true));
  const Index w = mesh.add_vertex(Vector_3(2, 2, 2), Vertex_class::ridge);
  mesh.add_feature_edge(w, 0, 4);
  mesh.remove_vertex(w);
  const Mesh_data data = mesh.to_mesh_data();
  EXPECT_EQ(data.ridges.size(), 12u);
  for (const auto& e : data.edges) EXPECT_TRUE(e[0] < 8 && e[1] < 8);
  mesh.compact();
  EXPECT_EQ(mesh.feature_edges().size(), 12u);
  for (const auto& [key, ref] : mesh.feature_edges()) EXPECT_NE(ref, 4);
}

/// Cell of p at `depth` in the octree of the box [lo, lo + span]: 3 bits per level.
unsigned octree_cell(const Vector_3& p, const Vector_3& lo, const Vector_3& span, int depth) {
  unsigned cell = 0;
  for (int k = 0; k < 3; ++k) {
    const unsigned q = std::min(unsigned(std::ldexp((p[k] - lo[k]) / span[k], depth)), (1u << depth) - 1);
    cell = cell * (1u << depth) + q;
  }
  return cell;
}

/// Whatever its axis order, a Z-order (Morton) curve visits each octree cell,
/// at every depth, in one run.
::testing::AssertionResult octree_cells_are_contiguous(const Tet_mesh_3& mesh, int depth) {
  Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
  std::set<unsigned> finished;
  unsigned current = octree_cell(mesh.point(0), lo, hi - lo, depth);
  for (Index v = 1; v < mesh.vertex_capacity(); ++v) {
    const unsigned cell = octree_cell(mesh.point(v), lo, hi - lo, depth);
    if (cell == current) continue;
    finished.insert(current);
    if (finished.count(cell))
      return ::testing::AssertionFailure() << "vertex " << v << " returns to octree cell " << cell << " at depth "
                                           << depth;
    current = cell;
  }
  return ::testing::AssertionSuccess();
}

TEST(Tet_mesh_3, CompactOrdersVerticesAlongTheMortonCurve) {
  // Inner grid coordinates are moved off the octree planes (multiples of 1/4)
  // so that each point's cell is unambiguous at depths 1 and 2.
  auto jitter = [](const Point& p) {
    Point q = p;
    for (int k = 0; k < 3; ++k)
      if (p[k] > 0 && p[k] < 1) q[k] += (int(p[0] * 4 + 2 * p[1] * 4 + 3 * p[2] * 4 + k) % 2 ? 0.03 : -0.03);
    return q;
  };
  Tet_mesh_3 mesh(make_grid({.cubes_per_axis = 4, .deform = jitter}));
  const Mesh_signature before = signature(mesh);
  ASSERT_FALSE(octree_cells_are_contiguous(mesh, 1)) << "the grid's own order is not a Morton order";
  mesh.compact();
  EXPECT_TRUE(octree_cells_are_contiguous(mesh, 1));
  EXPECT_TRUE(octree_cells_are_contiguous(mesh, 2));
  EXPECT_TRUE(adjacency_is_consistent(mesh));
  EXPECT_EQ(signature(mesh), before);
}

TEST(Tet_mesh_3, CompactOfAFlatOrEmptyMeshIsHarmless) {
  Tet_mesh_3 empty;
  EXPECT_TRUE(empty.compact().empty());
  EXPECT_EQ(empty.number_of_vertices(), 0u);

  // Points only, all in the plane z = 0: the box has no thickness.
  Mesh_data data;
  data.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  Tet_mesh_3 flat(data);
  const auto map = flat.compact();
  EXPECT_EQ(std::set<Index>(map.begin(), map.end()), (std::set<Index>{0, 1, 2, 3}));
}

// ---- conversion ------------------------------------------------------------------------

TEST(Tet_mesh_3, ToMeshDataRoundTrip) {
  std::vector<std::pair<std::string, Tet_mesh_3>> cases;
  cases.push_back({"cube without triangles", Tet_mesh_3(make_cube(false))});
  cases.push_back({"two subdomains without triangles",
                   Tet_mesh_3(make_grid({.cubes_per_axis = 2, .boundary_triangles = false, .two_subdomains = true}))});
  cases.push_back({"roof with a ridge at 15°", Tet_mesh_3(make_roof(20, false), {.ridge_angle_degrees = 15})});
  cases.push_back({"mesh with dead entries", make_mesh_with_dead_entries()});
  {
    Mesh_data data = make_grid({.cubes_per_axis = 2});
    data.edges = {{0, 1}, {3, 4}};
    data.edge_refs = {3, 4};
    data.ridges = {1};
    data.corners = {13};
    cases.push_back({"given ridges and corners", Tet_mesh_3(data)});
  }
  for (const auto& [name, mesh] : cases) {
    SCOPED_TRACE(name);
    std::vector<Index> old_to_new;
    const Mesh_data data = mesh.to_mesh_data(&old_to_new);
    EXPECT_EQ(data.points.size(), mesh.number_of_vertices());
    EXPECT_EQ(data.point_refs.size(), mesh.number_of_vertices());
    EXPECT_EQ(data.tetrahedra.size(), mesh.number_of_tets());
    EXPECT_EQ(data.tetrahedron_refs.size(), mesh.number_of_tets());
    EXPECT_EQ(data.triangles.size(), data.triangle_refs.size());
    EXPECT_EQ(data.ridges.size(), mesh.feature_edges().size());
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) {
        ASSERT_LT(old_to_new[v], data.points.size());
        EXPECT_EQ(data.points[old_to_new[v]], point_of(mesh, v));
      }
    // Each patch face once; outer triangles oriented out of the domain.
    int patch_faces = 0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t))
        for (int i = 0; i < 4; ++i) patch_faces += mesh.is_boundary_face(t, i) ? 1 : 0;
    int outer_faces = 0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t))
        for (int i = 0; i < 4; ++i) outer_faces += mesh.neighbor(t, i) == invalid_index;
    EXPECT_EQ(int(data.triangles.size()), outer_faces + (patch_faces - outer_faces) / 2);
    Vector_3 flux = Vector_3::Zero();  // Σ of outward area vectors of a closed surface is 0
    for (const auto& tri : data.triangles) {
      const auto& a = data.points[tri[0]], &b = data.points[tri[1]], &c = data.points[tri[2]];
      flux += (Vector_3(b[0], b[1], b[2]) - Vector_3(a[0], a[1], a[2]))
                  .cross(Vector_3(c[0], c[1], c[2]) - Vector_3(a[0], a[1], a[2]));
    }
    if (std::set<int>(data.tetrahedron_refs.begin(), data.tetrahedron_refs.end()).size() == 1) {
      EXPECT_LT(flux.norm(), 1e-12) << "with one subdomain, the triangles are its closed outward boundary";
    }

    const Tet_mesh_3 rebuilt(data);
    EXPECT_EQ(rebuilt.number_of_vertices(), mesh.number_of_vertices());
    EXPECT_EQ(rebuilt.number_of_tets(), mesh.number_of_tets());
    EXPECT_EQ(patch_ids(rebuilt), patch_ids(mesh));
    EXPECT_TRUE(adjacency_is_consistent(rebuilt));
    EXPECT_EQ(signature(rebuilt), signature(mesh));
  }
}

// ---- errors ---------------------------------------------------------------------------

/// The message of the Error thrown when building a mesh from `data`.
std::string construction_error(const Mesh_data& data) {
  try {
    Tet_mesh_3 mesh(data);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no Error thrown";
  return {};
}

::testing::AssertionResult mentions(const std::string& message, std::initializer_list<std::string> words) {
  for (const std::string& w : words)
    if (message.find(w) == std::string::npos)
      return ::testing::AssertionFailure() << "\"" << message << "\" does not mention \"" << w << "\"";
  return ::testing::AssertionSuccess();
}

TEST(Tet_mesh_3, TetVertexOutOfRangeIsAnError) {
  Mesh_data data = make_cube(true);
  data.tetrahedra[1][2] = 8;
  EXPECT_TRUE(mentions(construction_error(data), {"tetrahedron 2", "9", "out of range"}));
}

TEST(Tet_mesh_3, RepeatedVertexInATetIsAnError) {
  Mesh_data data = make_cube(true);
  data.tetrahedra[0] = {0, 1, 1, 7};
  EXPECT_TRUE(mentions(construction_error(data), {"tetrahedron 1", "vertex 2", "repeated"}));
}

TEST(Tet_mesh_3, FaceInThreeTetsIsAnError) {
  Mesh_data data;
  data.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 1}};
  data.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
  EXPECT_TRUE(mentions(construction_error(data), {"face (1, 2, 3)", "3 tetrahedra", "1 2 3"}));
}

TEST(Tet_mesh_3, TriangleVertexOutOfRangeIsAnError) {
  Mesh_data data = make_cube(true);
  data.triangles[3][1] = 100;
  EXPECT_TRUE(mentions(construction_error(data), {"triangle 4", "101", "out of range"}));
}

TEST(Tet_mesh_3, FeatureIndicesOutOfRangeAreErrors) {
  {
    Mesh_data data = make_cube(true);
    data.edges = {{0, 1}};
    data.ridges = {1};
    EXPECT_TRUE(mentions(construction_error(data), {"ridge 1", "edge index 2", "out of range"}));
  }
  {
    Mesh_data data = make_cube(true);
    data.edges = {{0, 1}, {2, 20}};
    data.ridges = {1};
    EXPECT_TRUE(mentions(construction_error(data), {"edge 2", "21", "out of range"}));
  }
  {
    Mesh_data data = make_cube(true);
    data.corners = {8};
    EXPECT_TRUE(mentions(construction_error(data), {"corner", "9", "out of range"}));
  }
  {
    Mesh_data data = make_cube(true);
    data.required_vertices = {12};
    EXPECT_TRUE(mentions(construction_error(data), {"required vertex", "13", "out of range"}));
  }
}

}  // namespace
