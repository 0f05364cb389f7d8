// Tests of io/su2.h and io/patch_names.h: SU2 meshes with named markers, bad
// input, and meshio reading and writing them.
#include <Anisotropic_remeshing_3/io/su2.h>

#include <gtest/gtest.h>

#include "meshio_helper.h"
#include "test_files.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Su2_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;
using ar3_test::slurp;

Mesh_data su2_two_tets() {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1.0 / 3.0}};
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 4, 3}, {2, 3, 4}, {1, 2, 4}};
  m.triangle_refs = {1, 1, 2, 2, 7, 7};
  m.patch_names = {{1, "wall"}, {2, "far_field"}};
  return m;
}

const char* const tet_su2 = R"(% one tetrahedron, NPOIN after NELEM, indices after the values
NDIME= 3
NELEM= 1
10 0 1 2 3 0
NPOIN= 4 4
0 0 0 0
1 0 0 1
0 1 0 2
0 0 1   3
NMARK=2
MARKER_TAG= bottom
MARKER_ELEMS= 1
5 0 2 1
MARKER_TAG = sides % three of them
MARKER_ELEMS =3
5 0 1 3
5 0 3 2
5 1 2 3
)";

}  // namespace

TEST(Patch_names, IdsFromNamesAndBack) {
  std::map<int, std::string> names;
  EXPECT_EQ(io::detail::ids_of_patch_names({"wall", "2", "far", "wall", "1x", "07", "0", "-4"}, names),
            (std::vector<int>{1, 2, 3, 1, 4, 5, 0, -4}));
  EXPECT_EQ(names, (std::map<int, std::string>{{1, "wall"}, {3, "far"}, {4, "1x"}, {5, "07"}}));
  EXPECT_EQ(io::detail::patch_label(names, 3), "far");
  EXPECT_EQ(io::detail::patch_label(names, 2), "2");
  EXPECT_FALSE(io::detail::number_name("2147483648"));
  EXPECT_FALSE(io::detail::number_name("+3"));
  EXPECT_FALSE(io::detail::number_name("-0"));
  EXPECT_FALSE(io::detail::number_name(""));
  EXPECT_EQ(io::detail::number_name("-3"), -3);
}

TEST_F(Su2_io, ReadsNamedMarkers) {
  const Mesh_data m = io::read_su2(write_file("t.su2", tet_su2));
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.points[3], (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
  EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{0}));
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangle_refs, (std::vector<int>{1, 2, 2, 2}));
  EXPECT_EQ(m.patch_names, (std::map<int, std::string>{{1, "bottom"}, {2, "sides"}}));
}

TEST_F(Su2_io, RoundTripKeepsNamesAndNumbers) {
  io::write_su2(path("a.su2"), su2_two_tets());
  const std::string text = slurp(path("a.su2"));
  EXPECT_HAS(text, "NDIME= 3\nNELEM= 2\n10 0 1 2 3 0\n");
  EXPECT_HAS(text, "NMARK= 3\nMARKER_TAG= wall\nMARKER_ELEMS= 2\n5 0 2 1\n");
  EXPECT_HAS(text, "MARKER_TAG= 7\n");
  const Mesh_data r = io::read_su2(path("a.su2"));
  const Mesh_data m = su2_two_tets();
  EXPECT_EQ(r.points, m.points);
  EXPECT_EQ(r.tetrahedra, m.tetrahedra);
  EXPECT_EQ(r.triangles, m.triangles);
  EXPECT_EQ(r.triangle_refs, m.triangle_refs);
  EXPECT_EQ(r.patch_names, m.patch_names);
}

TEST_F(Su2_io, BadInput) {
  auto read = [&](const std::string& text) {
    const std::string p = write_file("bad.su2", text);
    return error_of([&] { io::read_su2(p); });
  };
  const std::string head = "NDIME= 3\nNPOIN= 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  EXPECT_HAS(read(""), "bad.su2:1: the file is empty");
  EXPECT_HAS(read("% nothing\n"), "bad.su2:2: the file is empty");
  EXPECT_HAS(read("NDIME= 2\n"), "bad.su2:1: NDIME= 2 is not supported: expected NDIME= 3");
  EXPECT_HAS(read("NELEM= 1\n"), "bad.su2:1: expected NDIME= 3 before NELEM=");
  EXPECT_HAS(read("NDIME 3\n"), "bad.su2:1: expected '=' after 'NDIME'");
  EXPECT_HAS(read("NDIME= 3\nNZONE= 2\n"), "bad.su2:2: NZONE= 2: expected one zone");
  EXPECT_HAS(read("NDIME= 3\nWHAT= 3\n"), "bad.su2:2: unknown keyword 'WHAT'");
  EXPECT_HAS(read("NDIME= x\n"), "bad.su2:1: NDIME=: expected a non-negative integer, found 'x'");
  EXPECT_HAS(read("NDIME=\n-1\n"), "bad.su2:2: NDIME=: expected a non-negative integer, found -1");
  EXPECT_HAS(read(head), "expected an NELEM section, found end of file");
  EXPECT_HAS(read("NDIME= 3\nNELEM= 0\n"), "expected an NPOIN section, found end of file");
  EXPECT_HAS(read(head + "NPOIN= 1\n"), "bad.su2:7: a second NPOIN section");
  EXPECT_HAS(read("NDIME= 3\nNPOIN= 2\n0 0 0\n1 inf 0\n"), "bad.su2:4: point 1: the y coordinate is not a finite");
  EXPECT_HAS(read("NDIME= 3\nNPOIN= 2\n0 0 0\n1 0\n"), "bad.su2:5: point 1 (2 of 2): expected its z coordinate (a real number), found end of file");
  EXPECT_HAS(read("NDIME= 3\nNPOIN= 1\n0 0 0 0 7\n"), "bad.su2:3: point 0: expected the end of the line, found '7'");
  EXPECT_HAS(read("NDIME= 3\nNPOIN= 1\n0 0 0 x\n"), "bad.su2:3: point 0: expected the end of the line (or an index), found 'x'");
  EXPECT_HAS(read(head + "NELEM= 1\n13 0 1 2 3 0 1\n"),
             "bad.su2:8: element 1 of 1: VTK type 13 (prism) is not supported: expected 10 (tetrahedron");
  EXPECT_HAS(read(head + "NELEM= 1\n42 0 1 2 3\n"), "bad.su2:8: element 1 of 1: VTK type 42 (unknown): expected 10");
  EXPECT_HAS(read(head + "NELEM= 1\n10 0 1 2 4\n"),
             "bad.su2:8: element 1: vertex index 4 is out of range: expected 0 to 3 (indices start at 0)");
  EXPECT_HAS(read(head + "NELEM= 1\n10 0 1 -2 3\n"), "bad.su2:8: element 1: vertex index -2 is out of range");
  EXPECT_HAS(read(head + "NELEM= 1\n10 0 1 2\n"), "bad.su2:9: element 1 of 1: expected vertex index 4 of 4, found end of file");
  // Elements before the points: checked at the end, from where the section starts.
  EXPECT_HAS(read("NDIME= 3\nNELEM= 1\n10 0 1 2 9\nNPOIN= 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"),
             "bad.su2:3: in the section starting here: element 1: vertex index 9 is out of range: expected 0 to 3");
  EXPECT_HAS(read("NDIME= 3\nNMARK= 1\nMARKER_TAG= w\nMARKER_ELEMS= 1\n5 0 1 8\nNELEM= 0\nNPOIN= 0\n"),
             "bad.su2:5: in the section starting here: marker element 1: vertex index 0 is out of range: the file has no points");
  EXPECT_HAS(read(head + "NELEM= 0\nNMARK= 1\nMARKER_ELEMS= 1\n"), "bad.su2:9: marker 1 of 1: expected MARKER_TAG=, found 'MARKER_ELEMS='");
  EXPECT_HAS(read(head + "NELEM= 0\nNMARK= 1\nMARKER_TAG=\nMARKER_ELEMS= 1\n"), "bad.su2:9: MARKER_TAG=: expected a name on the same line");
  EXPECT_HAS(read(head + "NELEM= 0\nNMARK= 1\nMARKER_TAG= w\nMARKER_ELEMS= 1\n9 0 1 2 3\n"),
             "bad.su2:11: marker 'w' element 1 of 1: VTK type 9 (quadrilateral) is not supported: expected 5 (triangle");
  EXPECT_HAS(read(head + "NELEM= 0\nNMARK= 2\nMARKER_TAG= w\nMARKER_ELEMS= 0\n"),
             "marker 2 of 2: expected MARKER_TAG=, found end of file");
  EXPECT_HAS(read(head + "NELEM= 0\nNELEM= 0\n"), "bad.su2:8: a second NELEM section");
  EXPECT_HAS(read(head + "NELEM= 0\nNMARK= 0\nNMARK= 0\n"), "bad.su2:9: a second NMARK section");
  EXPECT_HAS(error_of([&] { io::read_su2(path("none.su2")); }), "none.su2: cannot open");
}

TEST_F(Su2_io, IgnoresFfdBoxes) {
  const Mesh_data m = io::read_su2(write_file("t.su2", std::string(tet_su2) + "FFD_NBOX= 1\nFFD_NLEVEL= 1\nwhatever\n"));
  EXPECT_EQ(m.triangles.size(), 4u);
}

TEST_F(Su2_io, WriteRefusesBadNamesAndLeavesNothing) {
  Mesh_data m = su2_two_tets();
  m.patch_names[1] = "two words";
  EXPECT_HAS(error_of([&] { io::write_su2(path("x.su2"), m); }),
             "x.su2: cannot write the mesh: the name of patch 1 ('two words') holds a blank");
  m = su2_two_tets();
  m.triangles[0][0] = 5;
  EXPECT_HAS(error_of([&] { io::write_su2(path("x.su2"), m); }), "x.su2: cannot write the mesh: triangle 1");
  EXPECT_TRUE(files().empty());
}

TEST_F(Su2_io, MeshioReadsWhatWeWriteAndWeReadWhatMeshioWrites) {
  AR3_SKIP_WITHOUT_MESHIO();
  Mesh_data ours = su2_two_tets();
  ours.patch_names.clear();  // meshio reads number tags only
  io::write_su2(path("ours.su2"), ours);
  int status = 0;
  const std::string out = ar3_test::run_python(dir_, R"PY(
import meshio, numpy as np
m = meshio.read("ours.su2")
print("ours", len(m.points), len(m.cells_dict["tetra"]), len(m.cells_dict["triangle"]),
      [int(t) for t in m.cell_data_dict["su2:tag"]["triangle"]], m.points[4].tolist())
points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
# meshio 5.0's SU2 writer fails on any boundary cell (it unpacks a CellBlock
# as a tuple), so what it can write has tetrahedra only: NMARK= 0.
meshio.write("theirs.su2", meshio.Mesh(points, [("tetra", np.array([[0, 1, 2, 3]]))]))
)PY",
                                               status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_HAS(out, "ours 5 2 6 [1, 1, 2, 2, 7, 7] [1.0, 1.0, 0.3333333333333333]");
  const Mesh_data m = io::read_su2(path("theirs.su2"));
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_EQ(m.points[3], (std::array<double, 3>{0, 0, 1}));
}
