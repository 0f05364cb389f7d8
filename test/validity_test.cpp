// Tests of validity.h: a valid mesh passes, and each kind of defect is found
// and reported by (1-based) number — one mutation of a valid mesh per test.
#include <Anisotropic_remeshing_3/validity.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace {

namespace ar3 = Anisotropic_remeshing_3;
namespace kind = ar3::validity_kind;
using ar3::Index;
using ar3::Mesh_data;

// ---- building test meshes ----------------------------------------------------

// Unit cubes on an integer grid, each cut into the 6 tetrahedra of Kuhn's
// triangulation (one per order of the axes; they all contain the cube's main
// diagonal), which is conforming between neighbouring cubes. Points are
// shared by integer coordinates, so cubes may touch at a face, an edge or a
// vertex.
class Cube_builder {
 public:
  explicit Cube_builder(double h = 1.0) : h_(h) {}

  Index point(int x, int y, int z) {
    auto [it, inserted] = index_.try_emplace({x, y, z}, static_cast<Index>(mesh_.points.size()));
    if (inserted) {
      mesh_.points.push_back({h_ * x, h_ * y, h_ * z});
      mesh_.point_refs.push_back(0);
    }
    return it->second;
  }

  void add_cube(int x, int y, int z, int ref = 0) {
    std::array<int, 3> axes{0, 1, 2};
    do {
      // Walk from the corner (x, y, z) to the opposite one, one axis at a time.
      std::array<int, 3> c{x, y, z};
      std::array<Index, 4> tet;
      tet[0] = point(c[0], c[1], c[2]);
      for (int k = 0; k < 3; ++k) {
        ++c[axes[k]];
        tet[k + 1] = point(c[0], c[1], c[2]);
      }
      // det = sign of the axis permutation: swap two vertices when odd.
      const int inversions = (axes[0] > axes[1]) + (axes[0] > axes[2]) + (axes[1] > axes[2]);
      if (inversions % 2 == 1) std::swap(tet[2], tet[3]);
      mesh_.tetrahedra.push_back(tet);
      mesh_.tetrahedron_refs.push_back(ref);
    } while (std::next_permutation(axes.begin(), axes.end()));
  }

  // Boundary triangles: faces of one tetrahedron, and (optionally) faces
  // between tetrahedra of different references. Counted with a std::map, a
  // different method from the one under test.
  Mesh_data finish(bool with_triangles = true, bool with_interfaces = true) {
    if (with_triangles) {
      std::map<std::array<Index, 3>, std::vector<std::size_t>> faces;
      for (std::size_t t = 0; t < mesh_.tetrahedra.size(); ++t)
        for (int i = 0; i < 4; ++i) {
          std::array<Index, 3> f;
          for (int j = 0, k = 0; j < 4; ++j)
            if (j != i) f[k++] = mesh_.tetrahedra[t][j];
          std::sort(f.begin(), f.end());
          faces[f].push_back(t);
        }
      for (const auto& [f, tets] : faces) {
        const bool outer = tets.size() == 1;
        const bool interface = tets.size() == 2 && mesh_.tetrahedron_refs[tets[0]] !=
                                                       mesh_.tetrahedron_refs[tets[1]];
        if (outer || (interface && with_interfaces)) {
          mesh_.triangles.push_back(f);
          mesh_.triangle_refs.push_back(interface ? 2 : 1);
        }
      }
    }
    return mesh_;
  }

 private:
  double h_;
  Mesh_data mesh_;
  std::map<std::array<int, 3>, Index> index_;
};

Mesh_data unit_cube() {
  Cube_builder b;
  b.add_cube(0, 0, 0);
  return b.finish();
}

// Just enough of an ASCII Medit reader for the files in data/ (the library's
// reader is written and tested elsewhere).
Mesh_data read_medit(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  Mesh_data m;
  std::string word;
  while (in >> word) {
    std::size_t n = 0;
    if (word == "Vertices") {
      in >> n;
      m.points.resize(n);
      m.point_refs.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        in >> m.points[i][0] >> m.points[i][1] >> m.points[i][2] >> m.point_refs[i];
    } else if (word == "Triangles") {
      in >> n;
      m.triangles.resize(n);
      m.triangle_refs.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        for (Index& v : m.triangles[i]) in >> v, --v;
        in >> m.triangle_refs[i];
      }
    } else if (word == "Tetrahedra") {
      in >> n;
      m.tetrahedra.resize(n);
      m.tetrahedron_refs.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        for (Index& v : m.tetrahedra[i]) in >> v, --v;
        in >> m.tetrahedron_refs[i];
      }
    }
  }
  return m;
}

std::string vertices_of(const std::array<Index, 4>& t) {
  return std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
         std::to_string(t[2] + 1) + " " + std::to_string(t[3] + 1);
}

// The only error kinds found, so a test also shows nothing else fired.
std::vector<std::string> error_kinds(const ar3::Validity_report& r) {
  std::vector<std::string> kinds;
  for (const auto& [k, n] : r.error_counts) kinds.push_back(k);
  return kinds;
}

using Kinds = std::vector<std::string>;

const ar3::Validity_issue* find_issue(const std::vector<ar3::Validity_issue>& issues,
                                      std::string_view k) {
  for (const auto& i : issues)
    if (i.kind == k) return &i;
  return nullptr;
}

// ---- valid meshes ---------------------------------------------------------------

TEST(Validity, UnitCubeIsValid) {
  const Mesh_data m = unit_cube();
  ASSERT_EQ(m.points.size(), 8u);
  ASSERT_EQ(m.tetrahedra.size(), 6u);
  ASSERT_EQ(m.triangles.size(), 12u);
  const auto r = ar3::check_validity(m);
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_TRUE(r.errors.empty());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.positive_tets, 6u);
  EXPECT_EQ(r.outer_boundary_faces, 12u);
  EXPECT_EQ(r.interior_faces, 6u);
  EXPECT_EQ(r.interface_faces, 0u);
  EXPECT_EQ(r.total_volume, 1.0);  // exactly: integer determinants, one division
  ASSERT_EQ(r.volume_by_subdomain.size(), 1u);
  EXPECT_EQ(r.volume_by_subdomain.at(0), 1.0);
  EXPECT_NE(r.summary().find("valid tetrahedral mesh"), std::string::npos);
  EXPECT_NO_THROW(ar3::throw_if_invalid(m, "unit cube"));
}

TEST(Validity, GridWithSubdomainsIsValid) {
  Cube_builder b(0.5);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) b.add_cube(i, j, k, i == 0 ? 1 : 2);
  const Mesh_data m = b.finish();
  const auto r = ar3::check_validity(m);
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_EQ(r.positive_tets, 162u);
  EXPECT_EQ(r.outer_boundary_faces, 6u * 9u * 2u);
  EXPECT_EQ(r.interface_faces, 9u * 2u);
  EXPECT_EQ(r.total_volume, 27 * 0.125);
  EXPECT_EQ(r.volume_by_subdomain.at(1), 9 * 0.125);
  EXPECT_EQ(r.volume_by_subdomain.at(2), 18 * 0.125);
}

TEST(Validity, MeditFilesInDataAreValid) {
  for (const char* name : {"cube-linear-00.mesh", "cube-cylinder.mesh"}) {
    const Mesh_data m = read_medit(std::string(AR3_DATA_DIR) + "/" + name);
    ASSERT_FALSE(m.tetrahedra.empty()) << name;
    const auto r = ar3::check_validity(m);
    EXPECT_TRUE(r.valid()) << name << ": " << r.summary();
    EXPECT_EQ(r.positive_tets, m.tetrahedra.size()) << name;
    EXPECT_GT(r.total_volume, 0.0) << name;
    if (std::string(name) == "cube-linear-00.mesh") {
      EXPECT_NEAR(r.total_volume, 1.0, 1e-13);
      EXPECT_EQ(r.outer_boundary_faces, m.triangles.size());
    }
  }
}

// A mesh file without a Triangles section: the boundary is whatever faces
// have one tetrahedron, and is not reported missing — unless asked.
TEST(Validity, BoundaryTrianglesRequiredOnlyIfTheMeshHasSome) {
  Cube_builder b;
  b.add_cube(0, 0, 0);
  const Mesh_data m = b.finish(/*with_triangles=*/false);
  EXPECT_TRUE(ar3::check_validity(m).valid());

  ar3::Validity_options required;
  required.require_boundary_triangles = true;
  const auto r = ar3::check_validity(m, required);
  EXPECT_EQ(error_kinds(r), Kinds{"missing_boundary_triangle"});
  EXPECT_EQ(r.count(kind::missing_boundary_triangle), 12u);
}

// ---- 1. well-formed records --------------------------------------------------

TEST(Validity, IndexOutOfRange) {
  Mesh_data m = unit_cube();
  m.tetrahedra[3][2] = 99;
  m.triangles[5][0] = 8;  // == number of vertices: one past the end
  m.corners = {0, 42};
  const auto r = ar3::check_validity(m);
  EXPECT_FALSE(r.valid());
  EXPECT_EQ(r.count(kind::index_out_of_range), 3u);
  const auto* issue = find_issue(r.errors, kind::index_out_of_range);
  ASSERT_NE(issue, nullptr);
  EXPECT_EQ(issue->entity, 3u);
  EXPECT_NE(issue->message.find("tetrahedron 4 "), std::string::npos) << issue->message;
  EXPECT_NE(issue->message.find("vertex 100 out of range (the mesh has 8 vertices)"),
            std::string::npos)
      << issue->message;
  EXPECT_NE(r.summary().find("triangle 6 "), std::string::npos) << r.summary();
  EXPECT_NE(r.summary().find("corners entry 2: 43 out of range"), std::string::npos)
      << r.summary();
  EXPECT_EQ(r.unchecked_tets, 1u);
}

TEST(Validity, RepeatedVertex) {
  Mesh_data m = unit_cube();
  m.tetrahedra[1][3] = m.tetrahedra[1][0];
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(r.count(kind::repeated_vertex), 1u);
  const auto* issue = find_issue(r.errors, kind::repeated_vertex);
  ASSERT_NE(issue, nullptr);
  EXPECT_EQ(issue->entity, 1u);
  EXPECT_NE(issue->message.find("tetrahedron 2 (vertices " + vertices_of(m.tetrahedra[1]) +
                                "): vertex " + std::to_string(m.tetrahedra[1][0] + 1) +
                                " appears twice"),
            std::string::npos)
      << issue->message;
}

TEST(Validity, NonFiniteCoordinate) {
  Mesh_data m = unit_cube();
  m.points[3][1] = std::numeric_limits<double>::quiet_NaN();
  m.points[5][2] = std::numeric_limits<double>::infinity();
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"non_finite_coordinate"});
  EXPECT_EQ(r.count(kind::non_finite_coordinate), 2u);
  ASSERT_GE(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].entity, 3u);
  EXPECT_NE(r.errors[0].message.find("vertex 4: non-finite coordinate"), std::string::npos)
      << r.errors[0].message;
  EXPECT_GT(r.unchecked_tets, 0u);  // tetrahedra on those vertices are not oriented
  EXPECT_THROW(ar3::throw_if_invalid(m, "nan.mesh"), ar3::Error);
}

TEST(Validity, ReferenceArraysOfTheWrongSize) {
  Mesh_data m = unit_cube();
  m.tetrahedron_refs.pop_back();
  EXPECT_EQ(error_kinds(ar3::check_validity(m)), Kinds{"size_mismatch"});
  m.tetrahedron_refs.clear();  // empty: every reference is 0, allowed
  EXPECT_TRUE(ar3::check_validity(m).valid());
}

TEST(Validity, NoTetrahedra) {
  Mesh_data m;
  m.points = {{0, 0, 0}};
  const auto r = ar3::check_validity(m);
  EXPECT_FALSE(r.valid());
  EXPECT_EQ(r.count(kind::no_tetrahedra), 1u);
}

// ---- 2. orientation ----------------------------------------------------------

TEST(Validity, SwappedVerticesAreReportedByIndexAsNegative) {
  Mesh_data m = unit_cube();
  std::swap(m.tetrahedra[2][0], m.tetrahedra[2][1]);
  const auto r = ar3::check_validity(m);
  EXPECT_FALSE(r.valid());
  // Only that: the tetrahedron still lies where it did, so its faces still
  // match its neighbours' from the other side.
  EXPECT_EQ(error_kinds(r), Kinds{"inverted_tetrahedron"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].entity, 2u);
  EXPECT_EQ(r.errors[0].message, "tetrahedron 3 (vertices " + vertices_of(m.tetrahedra[2]) +
                                     "): not positively oriented (orientation NEGATIVE)");
  EXPECT_EQ(r.negative_tets, 1u);
  EXPECT_EQ(r.positive_tets, 5u);
  EXPECT_NEAR(r.total_volume, 1.0 - 2.0 / 6.0, 1e-15);  // signed volumes
  EXPECT_NE(r.summary().find("numbered from 1"), std::string::npos);
  try {
    ar3::throw_if_invalid(m, "cube.mesh");
    ADD_FAILURE() << "no exception";
  } catch (const ar3::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("cube.mesh: invalid tetrahedral mesh", 0), 0u) << what;
    EXPECT_NE(what.find(r.errors[0].message), std::string::npos) << what;
  }
}

TEST(Validity, FlatTetrahedronIsZero) {
  Mesh_data m;
  m.points = {{0.1, 0.2, 0.3}, {1.1, 0.2, 0.3}, {0.1, 1.2, 0.3}, {1.1, 1.2, 0.3}};
  m.tetrahedra = {{0, 1, 2, 3}};
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"flat_tetrahedron"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message,
            "tetrahedron 1 (vertices 1 2 3 4): not positively oriented (orientation ZERO)");
  EXPECT_EQ(r.flat_tets, 1u);
}

// ---- 3. duplicates -----------------------------------------------------------

TEST(Validity, DuplicateTetrahedron) {
  Mesh_data m = unit_cube();
  auto copy = m.tetrahedra[4];
  std::rotate(copy.begin(), copy.begin() + 1, copy.begin() + 4);  // odd: now inverted too
  std::swap(copy[0], copy[1]);                                    // even again: positive
  m.tetrahedra.push_back(copy);
  m.tetrahedron_refs.push_back(0);
  const auto r = ar3::check_validity(m);
  // Reported once, not also as 4 faces in 3 tetrahedra.
  EXPECT_EQ(error_kinds(r), Kinds{"duplicate_tetrahedron"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].entity, 6u);
  EXPECT_EQ(r.errors[0].message, "tetrahedron 7 (vertices " + vertices_of(copy) +
                                     "): same vertices as tetrahedron 5 (vertices " +
                                     vertices_of(m.tetrahedra[4]) + ")");
}

TEST(Validity, DuplicateTriangle) {
  Mesh_data m = unit_cube();
  auto copy = m.triangles[7];
  std::swap(copy[0], copy[2]);
  m.triangles.push_back(copy);
  m.triangle_refs.push_back(1);
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"duplicate_triangle"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].entity, 12u);
  EXPECT_NE(r.errors[0].message.find("triangle 13 "), std::string::npos);
  EXPECT_NE(r.errors[0].message.find("same vertices as triangle 8 "), std::string::npos)
      << r.errors[0].message;
}

// ---- 4. conformity -----------------------------------------------------------

TEST(Validity, MissingBoundaryTriangle) {
  Mesh_data m = unit_cube();
  const auto removed = m.triangles[5];
  m.triangles.erase(m.triangles.begin() + 5);
  m.triangle_refs.erase(m.triangle_refs.begin() + 5);
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"missing_boundary_triangle"});
  ASSERT_EQ(r.errors.size(), 1u);
  const std::string face = "face (vertices " + std::to_string(removed[0] + 1) + " " +
                           std::to_string(removed[1] + 1) + " " + std::to_string(removed[2] + 1) +
                           ")";
  EXPECT_EQ(r.errors[0].message.rfind(face + " of tetrahedron ", 0), 0u) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find("not a boundary triangle"), std::string::npos);
}

TEST(Validity, OrphanTriangle) {
  Mesh_data m = unit_cube();
  // Every tetrahedron holds the diagonal (0,0,0)-(1,1,1), so every face holds
  // one of its ends; this triangle holds neither.
  Index x = 0, y = 0, z = 0;
  for (Index i = 0; i < m.points.size(); ++i) {
    if (m.points[i] == std::array<double, 3>{1, 0, 0}) x = i;
    if (m.points[i] == std::array<double, 3>{0, 1, 0}) y = i;
    if (m.points[i] == std::array<double, 3>{0, 0, 1}) z = i;
  }
  m.triangles.push_back({x, y, z});
  m.triangle_refs.push_back(3);
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"orphan_triangle"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].entity, 12u);
  EXPECT_EQ(r.errors[0].message, "triangle 13 (vertices " + std::to_string(x + 1) + " " +
                                     std::to_string(y + 1) + " " + std::to_string(z + 1) +
                                     "): not a face of any tetrahedron");
}

// Half cube x >= y in subdomain 1, the other half in subdomain 2: exact 0.5
// each, and the two triangles of the plane x = y are the interface.
Mesh_data two_half_cubes(bool with_interfaces) {
  Cube_builder b;
  b.add_cube(0, 0, 0);
  Mesh_data m = b.finish(false);
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    double cx = 0, cy = 0;
    for (Index v : m.tetrahedra[t]) cx += m.points[v][0], cy += m.points[v][1];
    m.tetrahedron_refs[t] = cx > cy ? 1 : 2;
  }
  // Boundary: faces of one tetrahedron, interfaces on demand.
  std::map<std::array<Index, 3>, std::vector<std::size_t>> faces;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      std::array<Index, 3> f;
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != i) f[k++] = m.tetrahedra[t][j];
      std::sort(f.begin(), f.end());
      faces[f].push_back(t);
    }
  for (const auto& [f, tets] : faces) {
    const bool interface =
        tets.size() == 2 && m.tetrahedron_refs[tets[0]] != m.tetrahedron_refs[tets[1]];
    if (tets.size() == 1 || (interface && with_interfaces)) {
      m.triangles.push_back(f);
      m.triangle_refs.push_back(interface ? 2 : 1);
    }
  }
  return m;
}

TEST(Validity, VolumePerSubdomainOfTwoHalfCubes) {
  const Mesh_data m = two_half_cubes(true);
  const auto r = ar3::check_validity(m);
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_EQ(r.interface_faces, 2u);
  ASSERT_EQ(r.volume_by_subdomain.size(), 2u);
  EXPECT_EQ(r.volume_by_subdomain.at(1), 0.5);
  EXPECT_EQ(r.volume_by_subdomain.at(2), 0.5);
  EXPECT_EQ(r.total_volume, 1.0);
}

TEST(Validity, VolumePerSubdomainOfTwoUnitCubes) {
  Cube_builder b;
  b.add_cube(0, 0, 0, 7);
  b.add_cube(1, 0, 0, 9);
  const auto r = ar3::check_validity(b.finish());
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_EQ(r.volume_by_subdomain.at(7), 1.0);
  EXPECT_EQ(r.volume_by_subdomain.at(9), 1.0);
  EXPECT_EQ(r.total_volume, 2.0);
  EXPECT_EQ(r.interface_faces, 2u);
}

TEST(Validity, MissingInterfaceTriangle) {
  const Mesh_data m = two_half_cubes(false);
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"missing_interface_triangle"});
  EXPECT_EQ(r.count(kind::missing_interface_triangle), 2u);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_NE(r.errors[0].message.find("(subdomain 1)"), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find("(subdomain 2)"), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find("interface between subdomains"), std::string::npos);

  ar3::Validity_options lenient;
  lenient.require_interface_triangles = false;
  EXPECT_TRUE(ar3::check_validity(m, lenient).valid());
}

// Three tetrahedra on one face: two above it, one below.
TEST(Validity, FaceInThreeTetrahedra) {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.2, 0.2, -1}, {0.3, 0.1, 2}};
  m.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
  m.tetrahedron_refs = {0, 0, 0};
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(r.positive_tets, 3u);
  ASSERT_EQ(r.count(kind::non_conforming_face), 1u) << r.summary();
  const auto* issue = find_issue(r.errors, kind::non_conforming_face);
  ASSERT_NE(issue, nullptr);
  EXPECT_EQ(issue->message, "face (vertices 1 2 3): shared by 3 tetrahedra (1 2 3), at most 2 allowed");
  // Its edges are then in 3 outer faces each.
  EXPECT_EQ(r.count(kind::non_manifold_edge), 3u);
}

// Two tetrahedra on the same side of their common face overlap.
TEST(Validity, TetrahedraOnTheSameSideOfTheirFace) {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.1, 2}};
  m.tetrahedra = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(r.positive_tets, 2u);
  EXPECT_EQ(error_kinds(r), Kinds{"overlapping_tetrahedra"});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message,
            "tetrahedra 1 and 2 share face (vertices 1 2 3) but lie on the same side of it (they "
            "overlap)");
}

// ---- 5. manifold boundary -------------------------------------------------------

TEST(Validity, TwoCubesTouchingAlongAnEdge) {
  Cube_builder b;
  b.add_cube(0, 0, 0);
  b.add_cube(1, 1, 0);  // shares the edge (1,1,0)-(1,1,1) only
  const Mesh_data m = b.finish();
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"non_manifold_edge"});
  ASSERT_EQ(r.errors.size(), 1u);
  Index p = 0, q = 0;
  for (Index i = 0; i < m.points.size(); ++i) {
    if (m.points[i] == std::array<double, 3>{1, 1, 0}) p = i;
    if (m.points[i] == std::array<double, 3>{1, 1, 1}) q = i;
  }
  EXPECT_EQ(r.errors[0].message, "edge (vertices " + std::to_string(std::min(p, q) + 1) + " " +
                                     std::to_string(std::max(p, q) + 1) +
                                     "): in 4 outer boundary faces, a manifold boundary has "
                                     "exactly 2");
  EXPECT_EQ(r.total_volume, 2.0);
}

TEST(Validity, TwoCubesTouchingAtAVertex) {
  Cube_builder b;
  b.add_cube(0, 0, 0);
  b.add_cube(1, 1, 1);  // shares the vertex (1,1,1) only
  const Mesh_data m = b.finish();
  const auto r = ar3::check_validity(m);
  EXPECT_EQ(error_kinds(r), Kinds{"non_manifold_vertex"});
  ASSERT_EQ(r.errors.size(), 1u);
  Index p = 0;
  for (Index i = 0; i < m.points.size(); ++i)
    if (m.points[i] == std::array<double, 3>{1, 1, 1}) p = i;
  EXPECT_EQ(r.errors[0].entity, p);
  EXPECT_EQ(r.errors[0].message.rfind("vertex " + std::to_string(p + 1) +
                                          ": the outer boundary faces around it form 2 separate "
                                          "fans",
                                      0),
            0u)
      << r.errors[0].message;
  EXPECT_THROW(ar3::throw_if_invalid(m, "touching.mesh"), ar3::Error);

  ar3::Validity_options no_manifold_check;
  no_manifold_check.check_manifold_boundary = false;
  EXPECT_TRUE(ar3::check_validity(m, no_manifold_check).valid());
}

// ---- 7. warnings --------------------------------------------------------------

TEST(Validity, UnusedAndCoincidentVerticesAreWarningsOnly) {
  Mesh_data m = unit_cube();
  m.points.push_back({5, 5, 5});  // vertex 9: unused
  m.points.push_back({1, 1, 1});  // vertex 10: unused, and where another vertex is
  m.point_refs.resize(m.points.size(), 0);
  const auto r = ar3::check_validity(m);
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_EQ(r.count(kind::unused_vertex), 2u);
  EXPECT_EQ(r.count(kind::coincident_vertices), 1u);
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_EQ(r.warnings[0].message, "vertex 9: used by no tetrahedron");
  EXPECT_EQ(r.warnings[1].message, "vertex 10: used by no tetrahedron");
  EXPECT_NE(r.warnings[2].message.find("vertex 10: same coordinates as vertex "),
            std::string::npos)
      << r.warnings[2].message;
  EXPECT_NO_THROW(ar3::throw_if_invalid(m, "cube"));

  ar3::Validity_options quiet;
  quiet.warn_unused_vertices = false;
  quiet.warn_coincident_vertices = false;
  EXPECT_TRUE(ar3::check_validity(m, quiet).warnings.empty());
}

// ---- reporting -----------------------------------------------------------------

TEST(Validity, CountsAllButReportsAtMostMaxPerKind) {
  Cube_builder b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) b.add_cube(i, j, k);
  Mesh_data m = b.finish();
  for (auto& t : m.tetrahedra) std::swap(t[0], t[1]);
  ar3::Validity_options options;
  options.max_reported_per_kind = 5;
  const auto r = ar3::check_validity(m, options);
  EXPECT_EQ(error_kinds(r), Kinds{"inverted_tetrahedron"});
  EXPECT_EQ(r.count(kind::inverted_tetrahedron), 162u);
  EXPECT_EQ(r.error_count(), 162u);
  EXPECT_EQ(r.errors.size(), 5u);
  EXPECT_NE(r.summary().find("(157 more inverted_tetrahedron errors not listed)"),
            std::string::npos)
      << r.summary();
  EXPECT_EQ(r.total_volume, -27.0);

  EXPECT_EQ(ar3::check_validity(m).errors.size(), 20u);  // the default
}

// Millions of tetrahedra must take seconds: check the growth on a grid of
// 40^3 cubes (384 000 tetrahedra) stays well under that.
// Speed is measured in benchmark/, not here: this checks a large mesh is handled right.
TEST(Validity, LargeTwoSubdomainGridIsValid) {
  Cube_builder b(1.0 / 40);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) b.add_cube(i, j, k, i < 20 ? 1 : 2);
  const Mesh_data m = b.finish();
  const auto start = std::chrono::steady_clock::now();
  const auto r = ar3::check_validity(m);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.valid()) << r.summary();
  EXPECT_EQ(r.positive_tets, m.tetrahedra.size());
  EXPECT_NEAR(r.total_volume, 1.0, 1e-12);
  EXPECT_NEAR(r.volume_by_subdomain.at(1), 0.5, 1e-12);
  std::printf("check_validity: %zu tetrahedra in %.3f s\n", m.tetrahedra.size(), seconds);
}

}  // namespace
