// Tests of io/ugrid.h: UGRID meshes in every encoding, their .mapbc, bad
// input, and meshio reading and writing them.
#include <Anisotropic_remeshing_3/io/ugrid.h>

#include <gtest/gtest.h>

#include "meshio_helper.h"
#include "test_files.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Ugrid_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;
using ar3_test::slurp;

/// Two tetrahedra sharing a face, their 6 boundary triangles on patches 1,
/// 2, 7 (7 unnamed), coordinates exact in float32 too.
Mesh_data ugrid_two_tets() {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.point_refs.assign(5, 0);
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};  // the second is negative; the reader does not judge
  m.tetrahedron_refs = {0, 0};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 4, 3}, {2, 3, 4}, {1, 2, 4}};
  m.triangle_refs = {1, 1, 2, 2, 7, 7};
  m.patch_names = {{1, "wall"}, {2, "farfield"}};
  m.patch_bc_codes = {{1, 4000}, {2, 5000}};
  return m;
}

void expect_same_ugrid_mesh(const Mesh_data& a, const Mesh_data& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_refs, b.triangle_refs);
}

}  // namespace

TEST_F(Ugrid_io, RoundTripsInEveryEncoding) {
  const Mesh_data m = ugrid_two_tets();
  for (const char* name : {"a.ugrid", "a.b8.ugrid", "a.lb8.ugrid", "a.b4.ugrid", "a.lb4.ugrid", "A.LB8.UGRID"}) {
    SCOPED_TRACE(name);
    io::write_ugrid(path(name), m);
    const Mesh_data r = io::read_ugrid(path(name));
    expect_same_ugrid_mesh(m, r);
    EXPECT_EQ(r.tetrahedron_refs, (std::vector<int>{0, 0}));
    EXPECT_EQ(r.point_refs.size(), 5u);
    EXPECT_EQ(r.patch_names, (std::map<int, std::string>{{1, "wall"}, {2, "farfield"}, {7, "7"}}));
    EXPECT_EQ(r.patch_bc_codes, (std::map<int, int>{{1, 4000}, {2, 5000}, {7, 0}}));
  }
  EXPECT_EQ(files(), (std::set<std::string>{"a.ugrid", "a.b8.ugrid", "a.lb8.ugrid", "a.b4.ugrid", "a.lb4.ugrid",
                                            "A.LB8.UGRID", "a.mapbc", "A.mapbc"}));
}

TEST_F(Ugrid_io, LayoutAndByteOrder) {
  io::write_ugrid(path("a.ugrid"), ugrid_two_tets());
  EXPECT_EQ(slurp(path("a.ugrid")).substr(0, 14), "5 6 0 2 0 0 0 ");
  EXPECT_EQ(slurp(path("a.mapbc")), "3\n1 4000 wall\n2 5000 farfield\n7 0 7\n");
  io::write_ugrid(path("b.b8.ugrid"), ugrid_two_tets());
  io::write_ugrid(path("l.lb8.ugrid"), ugrid_two_tets());
  const std::string b = slurp(path("b.b8.ugrid")), l = slurp(path("l.lb8.ugrid"));
  EXPECT_EQ(b.substr(0, 8), std::string("\0\0\0\5\0\0\0\6", 8));
  EXPECT_EQ(l.substr(0, 8), std::string("\5\0\0\0\6\0\0\0", 8));
  // 7 counts, 15 doubles, 6 x (3 + 1) triangle ints, 2 x 4 tet ints.
  EXPECT_EQ(b.size(), 28u + 15 * 8 + 24 * 4 + 8 * 4);
  EXPECT_EQ(io::ugrid_mapbc_path("/x/y/case.lb8.ugrid"), "/x/y/case.mapbc");
  EXPECT_EQ(io::ugrid_mapbc_path("case.ugrid"), "case.mapbc");
  EXPECT_EQ(io::ugrid_mapbc_path("case.v2.ugrid"), "case.v2.mapbc");
}

TEST_F(Ugrid_io, ReadsWithoutMapbcAndIgnoresTrailingRecords) {
  const std::string p = write_file("t.ugrid",
                                   "4 1 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n9\n1 2 3 4\n"
                                   "0 0 0 1 2 3\n");
  const Mesh_data m = io::read_ugrid(p);
  EXPECT_EQ(m.triangle_refs, (std::vector<int>{9}));
  EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
  EXPECT_TRUE(m.patch_names.empty());
  // A mapbc without names, with comments and blanks.
  write_file("t.mapbc", "# patches\n1\n9 3000\n");
  EXPECT_EQ(io::read_ugrid(p).patch_bc_codes, (std::map<int, int>{{9, 3000}}));
  EXPECT_TRUE(io::read_ugrid(p).patch_names.empty());
}

TEST_F(Ugrid_io, BadAsciiInput) {
  auto read = [&](const std::string& text) {
    const std::string p = write_file("bad.ugrid", text);
    return error_of([&] { io::read_ugrid(p); });
  };
  EXPECT_HAS(read(""), "bad.ugrid:1: the file is empty");
  EXPECT_HAS(read(std::string("\4\0\0\0\1\0\0\0", 8)), "bad.ugrid:1: this looks like a binary file");
  EXPECT_HAS(read("4 1 0 -1 0 0 0"), "bad.ugrid:1: header: the number of tetrahedra is -1: expected a non-negative");
  EXPECT_HAS(read("4 1 0 1 0 2 0"), "bad.ugrid:1: the header declares 2 prisms: expected 0");
  EXPECT_HAS(read("4 1 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n9\n1 2 3"),
             "bad.ugrid:8: tetrahedron 1 of 1: vertex 4 of 4: expected an integer, found end of file");
  EXPECT_HAS(read("4 1 0 1 0 0 0\n0 0 0\n1 nan 0\n"), "bad.ugrid:3: vertex 2: the y coordinate is not a finite");
  EXPECT_HAS(read("4 1 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 5\n"),
             "bad.ugrid:6: triangle 1: vertex number 5 is out of range: expected 1 to 4");
  EXPECT_HAS(read("4 1 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n9\n0 2 3 4"),
             "bad.ugrid:8: tetrahedron 1: vertex number 0 is out of range");
  EXPECT_HAS(read("4 1 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n99999999999\n"),
             "bad.ugrid:7: triangle 1: patch id 99999999999 is out of range");
  EXPECT_HAS(read("4 1 0 x"), "bad.ugrid:1: header: the number of tetrahedra: expected an integer, found 'x'");
  EXPECT_HAS(read("4294967295 0 0 0 0 0 0"), "vertices: expected fewer than 2^32 - 1");
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("missing.ugrid")); }), "missing.ugrid: cannot open");
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("x.r8.ugrid")); }), "x.r8.ugrid: Fortran-record UGRID (.r8.ugrid) is not supported");
}

TEST_F(Ugrid_io, BadBinaryInput) {
  io::write_ugrid(path("a.lb8.ugrid"), ugrid_two_tets());
  const std::string good = slurp(path("a.lb8.ugrid"));
  // The same bytes read as big-endian: the counts do not fit the file.
  write_file("swapped.b8.ugrid", good);
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("swapped.b8.ugrid")); }),
             "swapped.b8.ugrid: byte 0: the header's counts (83886080 vertices");
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("swapped.b8.ugrid")); }), "truncated, or not big-endian");
  write_file("cut.lb8.ugrid", good.substr(0, good.size() - 3));
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("cut.lb8.ugrid")); }), "cut.lb8.ugrid: byte 0: the header's counts");
  write_file("short.lb8.ugrid", good.substr(0, 10));
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("short.lb8.ugrid")); }),
             "short.lb8.ugrid: byte 10: expected header: the number of quadrilaterals (a 4-byte integer), found end of file");
  std::string bad = good;
  bad[28 + 15 * 8] = 9;  // triangle 1, vertex 1
  write_file("index.lb8.ugrid", bad);
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("index.lb8.ugrid")); }),
             "index.lb8.ugrid: byte 148: triangle 1: vertex number 9 is out of range: expected 1 to 5");
  bad = good;
  bad[28 + 8 + 6] = '\xf8';  // vertex 1, y: 0x7ff8... a NaN
  bad[28 + 8 + 7] = '\x7f';
  write_file("nan.lb8.ugrid", bad);
  EXPECT_HAS(error_of([&] { io::read_ugrid(path("nan.lb8.ugrid")); }),
             "nan.lb8.ugrid: byte 36: vertex 1: the y coordinate is not a finite");
  EXPECT_HAS(error_of([&] { io::read_ugrid_from_memory({}, "m.lb8.ugrid"); }), "m.lb8.ugrid: byte 0: the file is empty");
}

TEST_F(Ugrid_io, BadMapbc) {
  io::write_ugrid(path("a.ugrid"), ugrid_two_tets());
  auto read = [&](const std::string& mapbc) {
    write_file("a.mapbc", mapbc);
    return error_of([&] { io::read_ugrid(path("a.ugrid")); });
  };
  EXPECT_HAS(read("x"), "a.mapbc:1: expected the number of patches (a non-negative integer), found 'x'");
  EXPECT_HAS(read("2\n1 4000 wall\n"), "a.mapbc:3: patch 2 of 2: expected its patch id (an integer), found end of file");
  EXPECT_HAS(read("1\n1 wall\n"), "a.mapbc:2: patch 1 of 1: expected its boundary condition code (an integer), found 'wall'");
  EXPECT_HAS(read("2\n1 0 a\n1 0 b\n"), "a.mapbc:3: patch 2 of 2: patch id 1 is given twice");
  EXPECT_HAS(read("1\n1 0 a\n2 0 b\n"), "a.mapbc:3: expected end of file after the 1 patches, found '2'");
}

TEST_F(Ugrid_io, WriteRefusesBadMeshesAndLeavesNothing) {
  Mesh_data m = ugrid_two_tets();
  m.tetrahedra[1][3] = 9;
  EXPECT_HAS(error_of([&] { io::write_ugrid(path("x.lb8.ugrid"), m); }), "x.lb8.ugrid: cannot write the mesh: tetrahedron 2");
  m = ugrid_two_tets();
  m.patch_names[1] = "two\nlines";
  EXPECT_HAS(error_of([&] { io::write_ugrid(path("x.ugrid"), m); }), "the name of patch 1 holds a new line");
  EXPECT_HAS(error_of([&] { io::write_ugrid(path("x.lr8.ugrid"), ugrid_two_tets()); }), "not supported");
  EXPECT_TRUE(files().empty());
}

TEST_F(Ugrid_io, MeshioReadsWhatWeWriteAndWeReadWhatMeshioWrites) {
  AR3_SKIP_WITHOUT_MESHIO();
  io::write_ugrid(path("ours.ugrid"), ugrid_two_tets());
  io::write_ugrid(path("ours.b8.ugrid"), ugrid_two_tets());
  io::write_ugrid(path("ours.lb8.ugrid"), ugrid_two_tets());
  int status = 0;
  const std::string out = ar3_test::run_python(dir_, R"PY(
import meshio, numpy as np
for name in ["ours.ugrid", "ours.b8.ugrid", "ours.lb8.ugrid"]:
    m = meshio.read(name)
    tags = [int(t) for t in m.cell_data_dict["ugrid:ref"]["triangle"]]
    print(name, len(m.points), len(m.cells_dict["tetra"]), len(m.cells_dict["triangle"]), tags,
          m.cells_dict["tetra"][1].tolist(), m.points[4].tolist())
points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
cells = [("triangle", np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])), ("tetra", np.array([[0, 1, 2, 3]]))]
m = meshio.Mesh(points, cells)  # meshio 5.0 cannot write ugrid:ref (a bug of its writer): its tags are all 1
for name in ["theirs.ugrid", "theirs.b8.ugrid", "theirs.lb8.ugrid"]:
    meshio.write(name, m)
)PY",
                                               status);
  ASSERT_EQ(status, 0) << out;
  for (const char* name : {"ours.ugrid", "ours.b8.ugrid", "ours.lb8.ugrid"})
    EXPECT_HAS(out, std::string(name) + " 5 2 6 [1, 1, 2, 2, 7, 7] [1, 2, 3, 4] [1.0, 1.0, 1.0]");
  for (const char* name : {"theirs.ugrid", "theirs.b8.ugrid", "theirs.lb8.ugrid"}) {
    SCOPED_TRACE(name);
    const Mesh_data m = io::read_ugrid(path(name));
    EXPECT_EQ(m.points.size(), 4u);
    EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
    EXPECT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(m.triangle_refs, (std::vector<int>{1, 1, 1, 1}));
  }
}
