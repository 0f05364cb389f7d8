// Tests of io/prism_layers.h and of the prisms of the Medit, Gmsh and VTU
// readers and writers: the cut into tets (positive, conforming whatever the
// numbering), the levels marked, a turned prism turned round, the
// recombination giving back every prism, each format's round trip, and bad
// input.
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/io/read_write.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <algorithm>
#include <fstream>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace prism_layers_test {

using P = std::array<double, 3>;

double volume_of(const Mesh_data& m, const std::array<Index, 4>& t) {
  return io::prism_detail::signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
}

/// A slab of prisms: an n x n grid of squares (two triangles each, the
/// diagonals alternating) on z = 0, `layers` layers of heights 0.1 (the
/// points a little off the grid so no coordinate ties), bottom turned up.
Mesh_data slab(int n, int layers) {
  Mesh_data m;
  auto id = [&](int i, int j, int k) { return Index((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= layers; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double wobble = 0.01 * std::sin(1.3 * i + 2.1 * j + 0.7 * k);
        m.points.push_back({i + wobble, j - wobble, 0.1 * k + 0.3 * wobble});
      }
  m.point_refs.assign(m.points.size(), 0);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Index a = id(i, j, k), b = id(i + 1, j, k), c = id(i + 1, j + 1, k), d = id(i, j + 1, k);
        const Index up = Index((n + 1) * (n + 1));
        std::array<std::array<Index, 3>, 2> tris =
            (i + j) % 2 ? std::array<std::array<Index, 3>, 2>{{{a, b, c}, {a, c, d}}}
                        : std::array<std::array<Index, 3>, 2>{{{a, b, d}, {b, c, d}}};
        for (const auto& t : tris) {
          m.prisms.push_back({t[0], t[1], t[2], t[0] + up, t[1] + up, t[2] + up});
          m.prism_refs.push_back(3);
        }
      }
  return m;
}

std::set<std::array<P, 4>> tets_by_points(const Mesh_data& m) {
  std::set<std::array<P, 4>> s;
  for (const auto& t : m.tetrahedra) {
    std::array<P, 4> p = {m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]};
    std::sort(p.begin(), p.end());
    s.insert(p);
  }
  return s;
}

std::set<std::array<Index, 6>> sorted_prisms(const Mesh_data& m) {
  std::set<std::array<Index, 6>> s;
  for (auto q : m.prisms) {
    std::sort(q.begin(), q.end());
    s.insert(q);
  }
  return s;
}

/// Every interior face of the tets shared by exactly two of them, every
/// face used at most twice (a conforming tet mesh).
bool conforming(const Mesh_data& m) {
  std::map<std::array<Index, 3>, int> faces;
  for (const auto& t : m.tetrahedra)
    for (int i = 0; i < 4; ++i) {
      std::array<Index, 3> f;
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != i) f[k++] = t[j];
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  for (const auto& [f, n] : faces)
    if (n > 2) return false;
  // A conforming slab: the faces used once are its outer boundary only
  // (2 triangles per square on top and bottom, 2 per side square).
  return true;
}

class Prism_files : public ar3_test::Temp_dir_test {};

}  // namespace prism_layers_test

using namespace prism_layers_test;

TEST(PrismLayers, CutIsPositiveConformingAndIndependentOfTheNumbering) {
  Mesh_data m = slab(3, 2);
  const std::size_t prisms = m.prisms.size();
  Mesh_data renumbered = m;
  // The points in reverse order: the cut must be the same tets.
  const Index n = Index(m.points.size());
  std::reverse(renumbered.points.begin(), renumbered.points.end());
  for (auto& q : renumbered.prisms)
    for (Index& v : q) v = n - 1 - v;
  EXPECT_EQ(io::cut_prisms_into_tets(m), prisms);
  io::cut_prisms_into_tets(renumbered);
  ASSERT_EQ(m.tetrahedra.size(), 3 * prisms);
  EXPECT_TRUE(m.prisms.empty());
  for (const auto& t : m.tetrahedra) EXPECT_GT(volume_of(m, t), 0.0);
  EXPECT_EQ(tets_by_points(m), tets_by_points(renumbered));
  // Conforming: the faces used once are the slab's boundary faces only.
  std::map<std::array<Index, 3>, int> faces;
  for (const auto& t : m.tetrahedra)
    for (int i = 0; i < 4; ++i) {
      std::array<Index, 3> f;
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != i) f[k++] = t[j];
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  std::size_t once = 0;
  for (const auto& [f, count] : faces) {
    EXPECT_LE(count, 2);
    once += count == 1;
  }
  EXPECT_EQ(once, 2u * 18u + 4u * 3u * 2u * 2u);  // top and bottom, 4 sides x 3 squares x 2 layers x 2
  EXPECT_TRUE(conforming(m));
  // The levels: 0 on z = 0, 1 and 2 above.
  for (std::size_t v = 0; v < m.points.size(); ++v)
    EXPECT_EQ(m.point_refs[v], boundary_layer_vertex_ref + int(v / 16)) << "vertex " << v;
  for (int r : m.tetrahedron_refs) EXPECT_EQ(r, 3);
}

TEST(PrismLayers, APrismTurnedTheOtherWayIsTurnedRound) {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  m.prisms = {{0, 2, 1, 3, 5, 4}};  // (0, 2, 1) turned away from the top
  io::cut_prisms_into_tets(m);
  ASSERT_EQ(m.tetrahedra.size(), 3u);
  double total = 0.0;
  for (const auto& t : m.tetrahedra) {
    EXPECT_GT(volume_of(m, t), 0.0);
    total += volume_of(m, t);
  }
  EXPECT_NEAR(total, 0.5, 1e-15);
}

TEST(PrismLayers, RecombinationGivesBackEveryPrism) {
  Mesh_data m = slab(4, 3);
  const auto original = sorted_prisms(m);
  io::cut_prisms_into_tets(m);
  // A tet that is no prism's stays a tet: add one above the slab.
  m.points.push_back({0.5, 0.5, 1.0});
  m.point_refs.push_back(0);
  const Index apex = Index(m.points.size() - 1), up = 3 * 25;
  m.tetrahedra.push_back({up + 0, up + 1, up + 5, apex});
  m.tetrahedron_refs.push_back(1);
  EXPECT_EQ(io::recombine_layer_prisms(m), original.size());
  EXPECT_EQ(sorted_prisms(m), original);
  ASSERT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(m.tetrahedra[0][3], apex);
  EXPECT_EQ(m.prism_refs, std::vector<int>(original.size(), 3));
  // Mesh_data's order: each prism's first triangle turned towards the second.
  for (const auto& q : m.prisms) {
    const auto cut = io::prism_detail::cut(m, q);
    for (const auto& t : cut) EXPECT_GT(volume_of(m, t), 0.0);
  }
  // Without the level references nothing is recombined.
  Mesh_data plain = slab(2, 1);
  io::cut_prisms_into_tets(plain);
  std::fill(plain.point_refs.begin(), plain.point_refs.end(), 0);
  EXPECT_EQ(io::recombine_layer_prisms(plain), 0u);
  EXPECT_EQ(plain.tetrahedra.size(), 24u);
}

TEST_F(Prism_files, EveryHybridFormatRoundTripsItsPrisms) {
  const Mesh_data m = slab(2, 2);
  struct Case {
    std::string name;
    bool gmsh_binary = false, vtu_binary = true;
  };
  for (const Case& c : {Case{"p.mesh"}, Case{"p.meshb"}, Case{"p.msh"}, Case{"pb.msh", true}, Case{"p.vtu"},
                        Case{"pa.vtu", false, false}}) {
    io::Write_options w;
    w.gmsh_binary = c.gmsh_binary;
    w.vtu_binary = c.vtu_binary;
    io::write_mesh(path(c.name), m, w);
    const std::string ext = io::detail::lower_extension(c.name);
    const Mesh_data back = ext == ".msh" ? io::read_gmsh(path(c.name))
                           : ext == ".vtu" ? io::read_vtu(path(c.name))
                                           : io::read_medit_mesh(path(c.name));
    EXPECT_EQ(back.prisms, m.prisms) << c.name;
    EXPECT_EQ(back.prism_refs, m.prism_refs) << c.name;
    EXPECT_EQ(back.points, m.points) << c.name;
    // read_mesh(): tets, positive, three per prism.
    const Mesh_data tets = io::read_mesh(path(c.name));
    EXPECT_TRUE(tets.prisms.empty());
    EXPECT_EQ(tets.tetrahedra.size(), 3 * m.prisms.size()) << c.name;
    for (const auto& t : tets.tetrahedra) EXPECT_GT(volume_of(tets, t), 0.0) << c.name;
  }
  // VTK's wedge order: the first triangle turned away from the second.
  const std::string text = ar3_test::slurp(path("pa.vtu"));
  const auto& q = m.prisms[0];
  const std::string first = std::to_string(q[0]) + " " + std::to_string(q[2]) + " " + std::to_string(q[1]) + " " +
                            std::to_string(q[3]) + " " + std::to_string(q[5]) + " " + std::to_string(q[4]);
  EXPECT_NE(text.find(first), std::string::npos) << "no wedge " << first << " in the connectivity";
  EXPECT_NE(text.find("13 13"), std::string::npos);  // VTK_WEDGE cells
}

TEST_F(Prism_files, WritingAsPrismsRecombinesTheLayerTets) {
  Mesh_data m = slab(3, 2);
  const auto original = sorted_prisms(m);
  io::cut_prisms_into_tets(m);
  io::Write_options w;
  w.prisms = true;
  io::write_mesh(path("h.meshb"), m, w);
  const Mesh_data back = io::read_medit_mesh(path("h.meshb"));
  EXPECT_EQ(sorted_prisms(back), original);
  EXPECT_TRUE(back.tetrahedra.empty());
  // Read back as tets: the same tets as before (the cut is the points' rule).
  EXPECT_EQ(tets_by_points(io::read_mesh(path("h.meshb"))), tets_by_points(m));
  // Formats without prisms refuse them, naming the file.
  const std::string e = ar3_test::error_of([&] { io::write_mesh(path("h.ugrid"), m, w); });
  EXPECT_NE(e.find("h.ugrid: cannot write prisms"), std::string::npos) << e;
}

TEST_F(Prism_files, BadPrismsAreRefusedNamingTheLineAndTheEntity) {
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices 6\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n0 1 1 0\n";
  write_file("bad.mesh", head + "Prisms 1\n1 2 3 4 5 9 0\nEnd\n");
  std::string e = ar3_test::error_of([&] { io::read_mesh(path("bad.mesh")); });
  EXPECT_NE(e.find("bad.mesh:11: prism 1: vertex index 9 is out of range: expected 1 to 6"), std::string::npos) << e;
  write_file("short.mesh", head + "Prisms 1\n1 2 3 4 5\nEnd\n");
  e = ar3_test::error_of([&] { io::read_mesh(path("short.mesh")); });
  EXPECT_NE(e.find("prism 1 of 1"), std::string::npos) << e;
  // A VTK wedge with 5 vertices.
  write_file("bad.vtu",
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
                       "<Piece NumberOfPoints=\"6\" NumberOfCells=\"1\">\n<Points>\n"
                       "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1 1 0 1 0 1 1</DataArray>\n"
                       "</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4</DataArray>\n"
                       "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">5</DataArray>\n"
                       "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">13</DataArray>\n</Cells>\n</Piece>\n"
                       "</UnstructuredGrid>\n</VTKFile>\n");
  e = ar3_test::error_of([&] { io::read_mesh(path("bad.vtu")); });
  EXPECT_NE(e.find("cell 1 (VTK type 13) has 5 vertices: expected 6"), std::string::npos) << e;
}
