// Tests of io/medit.h: Medit .mesh/.meshb/.sol/.solb reading and writing,
// and above all the rejection of bad input with messages that locate it.
#include <Anisotropic_remeshing_3/io/medit.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Medit_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;

/// Little builder of binary files, in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  Bytes& i32(std::int32_t v) { return raw(&v, 4); }
  Bytes& i64(std::int64_t v) { return raw(&v, 8); }
  Bytes& f32(float v) { return raw(&v, 4); }
  Bytes& f64(double v) { return raw(&v, 8); }
  std::size_t size() const { return data.size(); }
  std::string data;

 private:
  Bytes& raw(const void* p, std::size_t n) {
    char b[8];
    std::memcpy(b, p, n);
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    data.append(b, n);
    return *this;
  }
  bool big_;
};

/// One tetrahedron on 4 vertices, binary Medit version 2, with knobs to
/// break it. Layout: header 0-7; Dimension 8-19 (value at 16); Vertices at
/// 20 (count at 28, entries of 28 bytes from 32 to 144); Tetrahedra at 144
/// (count at 152, entries from 156 to 176); End at 176; 184 bytes in all.
struct Tiny_meshb {
  std::int32_t endian_code = 1;
  std::int32_t version = 2;
  std::int32_t dimension = 3;
  std::int32_t vertex_count = 4;
  std::int32_t last_tet_vertex = 4;
  double vertex2_x = 1.0;
  bool big_endian = false;
  bool unknown_record = false;  // a record of code 9999 after Dimension

  std::string bytes() const {
    Bytes b(big_endian);
    b.i32(endian_code).i32(version);
    b.i32(3).i32(20).i32(dimension);
    if (unknown_record) b.i32(9999).i32(int(b.size()) + 4);
    std::int32_t vertices_end = 32 + 28 * 4;
    b.i32(4).i32(vertices_end).i32(vertex_count);
    const double xyz[4][3] = {{0, 0, 0}, {vertex2_x, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 4; ++i) b.f64(xyz[i][0]).f64(xyz[i][1]).f64(xyz[i][2]).i32(i + 1);
    b.i32(8).i32(176).i32(1).i32(1).i32(2).i32(3).i32(last_tet_vertex).i32(7);
    b.i32(54).i32(0);
    return b.data;
  }
};

/// A mesh using every section Medit carries, with awkward doubles.
Mesh_data rich_mesh() {
  Mesh_data m;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 12; ++i) {
    m.points.push_back({u(rng), u(rng) * 1e-7, u(rng) * 1e12});
    m.point_refs.push_back(i % 3 - 1);
  }
  m.points[0] = {0.1, 1.0 / 3.0, -0.0};
  m.points[1] = {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                 std::numeric_limits<double>::epsilon()};
  for (Index t = 0; t < 6; ++t) {
    m.tetrahedra.push_back({t, Index(t + 1), Index(t + 2), Index(t + 3)});
    m.tetrahedron_refs.push_back(int(t % 2) + 1);
  }
  for (Index t = 0; t < 5; ++t) {
    m.triangles.push_back({t, Index(t + 4), Index(t + 7)});
    m.triangle_refs.push_back(int(t) * 10);
  }
  for (Index e = 0; e < 4; ++e) {
    m.edges.push_back({e, Index(11 - e)});
    m.edge_refs.push_back(-int(e));
  }
  m.corners = {0, 11, 5};
  m.ridges = {0, 3};
  m.required_vertices = {2, 4};
  m.required_edges = {1};
  m.required_triangles = {4, 0};
  return m;
}

void expect_same_mesh(const Mesh_data& a, const Mesh_data& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.points[i][k]), std::bit_cast<std::uint64_t>(b.points[i][k]))
          << "point " << i << " coordinate " << k;
  EXPECT_EQ(a.point_refs, b.point_refs);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.tetrahedron_refs, b.tetrahedron_refs);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_refs, b.triangle_refs);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.edge_refs, b.edge_refs);
  EXPECT_EQ(a.corners, b.corners);
  EXPECT_EQ(a.ridges, b.ridges);
  EXPECT_EQ(a.required_vertices, b.required_vertices);
  EXPECT_EQ(a.required_edges, b.required_edges);
  EXPECT_EQ(a.required_triangles, b.required_triangles);
}

const std::string data_dir = AR3_DATA_DIR;

// A small valid ASCII mesh: 4 vertices, 1 tetrahedron. Lines are numbered
// in the comments because the tests below check them.
const std::string tiny_head =
    "MeshVersionFormatted 2\n"  // 1
    "Dimension 3\n"             // 2
    "Vertices\n"                // 3
    "4\n"                       // 4
    "0 0 0 1\n"                 // 5
    "1 0 0 1\n"                 // 6
    "0 1 0 1\n"                 // 7
    "0 0 1 1\n";                // 8

}  // namespace

// ---------------------------------------------------------------- reading ----

TEST_F(Medit_io, ReadsCubeLinear) {
  Mesh_data m = io::read_medit_mesh(data_dir + "/cube-linear-00.mesh");
  EXPECT_EQ(m.points.size(), 64u);
  EXPECT_EQ(m.tetrahedra.size(), 162u);
  EXPECT_EQ(m.triangles.size(), 108u);
  EXPECT_EQ(m.point_refs.size(), 64u);
  EXPECT_EQ(m.tetrahedron_refs.size(), 162u);
  EXPECT_DOUBLE_EQ(m.points[1][0], 0.333333333333333);
  EXPECT_EQ(m.triangles[0], (std::array<Index, 3>{0, 4, 16}));  // "1 5 17" in the file
}

TEST_F(Medit_io, ReadsCubeCylinder) {
  Mesh_data m = io::read_medit_mesh(data_dir + "/cube-cylinder.mesh");
  EXPECT_EQ(m.points.size(), 286u);
  EXPECT_EQ(m.tetrahedra.size(), 952u);
  EXPECT_EQ(m.triangles.size(), 418u);
  int lo = *std::min_element(m.triangle_refs.begin(), m.triangle_refs.end());
  int hi = *std::max_element(m.triangle_refs.begin(), m.triangle_refs.end());
  EXPECT_EQ(lo, 1);
  EXPECT_EQ(hi, 7);
}

TEST_F(Medit_io, ReadsRealBinaryFileAndSkipsUnknownKeywords) {
  // cone-cone.meshb (version 2) also holds VerticesOnGeometric* records
  // (codes 40-42), which are skipped through their next-record position.
  Mesh_data m = io::read_medit_mesh(data_dir + "/cone-cone.meshb");
  EXPECT_EQ(m.points.size(), 17u);
  EXPECT_EQ(m.edges.size(), 19u);
  EXPECT_EQ(m.triangles.size(), 28u);
  EXPECT_EQ(m.tetrahedra.size(), 23u);
  EXPECT_DOUBLE_EQ(m.points[0][0], 0.2);
  EXPECT_EQ(m.edges[0], (std::array<Index, 2>{1, 0}));  // "2 1" with reference 1
  EXPECT_EQ(m.edge_refs[0], 1);
}

TEST_F(Medit_io, WritesBinaryLikeLibMeshb) {
  // Our version 2 writer gives the same bytes as the real file for every
  // record both hold (header, Dimension, Vertices, Edges, Triangles,
  // Tetrahedra: the first 1680 bytes).
  Mesh_data m = io::read_medit_mesh(data_dir + "/cone-cone.meshb");
  io::write_medit_mesh(path("cone.meshb"), m);
  std::vector<char> ours = io::detail::read_file_bytes(path("cone.meshb"));
  std::vector<char> real = io::detail::read_file_bytes(data_dir + "/cone-cone.meshb");
  ASSERT_GE(ours.size(), 1680u);
  EXPECT_TRUE(std::equal(real.begin(), real.begin() + 1680, ours.begin()));
  EXPECT_EQ(ours.size(), 1688u);  // + End record
}

TEST_F(Medit_io, SkipsCommentsAndUnknownSections) {
  std::string text =
      "# a comment line\n"
      "MeshVersionFormatted 2 # trailing comment\n"
      "Dimension\n3\n"
      "Identifier \"a name with blanks\"\n"
      "Vertices\n4\n"
      "0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n"
      "Normals\n2\n1 0 0\n0 1 0\n"
      "NormalAtVertices\n2\n1 1\n2 2\n"
      "Quadrilaterals\n1\n1 2 3 4 0\n"
      "Hexahedra\n0\n"
      "Tetrahedra\n1\n1 2 3 4 9\n"
      "AngleOfCornerBound 45.5\n"
      "Corners\n1\n4\n"
      "End\n"
      "anything after End is ignored\n";
  Mesh_data m = io::read_medit_mesh(write_file("skip.mesh", text));
  EXPECT_EQ(m.points.size(), 4u);
  ASSERT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(m.tetrahedron_refs[0], 9);
  EXPECT_EQ(m.corners, (std::vector<Index>{3}));
  EXPECT_TRUE(m.triangles.empty());
}

TEST_F(Medit_io, AcceptsSectionsBeforeWhatTheyIndex) {
  std::string text =
      "MeshVersionFormatted 2\nDimension 3\n"
      "Tetrahedra\n1\n1 2 3 4 0\n"
      "Ridges\n1\n1\n"
      "Edges\n1\n1 2 5\n"
      "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
      "End\n";
  Mesh_data m = io::read_medit_mesh(write_file("order.mesh", text));
  EXPECT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(m.ridges, (std::vector<Index>{0}));
}

TEST_F(Medit_io, ReadsBigEndianBinary) {
  Tiny_meshb t;
  t.big_endian = true;
  Mesh_data m = io::read_medit_mesh(write_file("big.meshb", t.bytes()));
  ASSERT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.points[1][0], 1.0);
  EXPECT_EQ(m.point_refs[3], 4);
  EXPECT_EQ(m.tetrahedra[0], (std::array<Index, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m.tetrahedron_refs[0], 7);
}

// ------------------------------------------------------------- round trips ----

TEST_F(Medit_io, AsciiRoundTripIsBitExact) {
  Mesh_data m = rich_mesh();
  io::write_medit_mesh(path("rich.mesh"), m);
  expect_same_mesh(m, io::read_medit_mesh(path("rich.mesh")));
}

TEST_F(Medit_io, BinaryRoundTripAllVersions) {
  Mesh_data m = rich_mesh();
  for (int version : {2, 3, 4}) {
    SCOPED_TRACE("version " + std::to_string(version));
    std::string p = path("rich_v" + std::to_string(version) + ".meshb");
    io::write_medit_mesh(p, m, version);
    std::vector<char> bytes = io::detail::read_file_bytes(p);
    std::int32_t v;
    std::memcpy(&v, bytes.data() + 4, 4);
    EXPECT_EQ(v, version);
    expect_same_mesh(m, io::read_medit_mesh(p));
  }
  // Version 1 stores float32 reals: coordinates come back rounded to float,
  // and coordinates beyond the float range are refused.
  EXPECT_HAS(error_of([&] { io::write_medit_mesh(path("rich_v1.meshb"), m, 1); }),
             "point 2 has a coordinate beyond the float32 range");
  m.points[1] = {1, 2, 3};
  io::write_medit_mesh(path("rich_v1.meshb"), m, 1);
  Mesh_data back = io::read_medit_mesh(path("rich_v1.meshb"));
  EXPECT_EQ(back.tetrahedra, m.tetrahedra);
  EXPECT_EQ(back.points[0][0], double(float(0.1)));
}

TEST_F(Medit_io, DefaultBinaryVersionIsTwo) {
  io::write_medit_mesh(path("a.meshb"), rich_mesh());
  std::vector<char> bytes = io::detail::read_file_bytes(path("a.meshb"));
  std::int32_t code, version;
  std::memcpy(&code, bytes.data(), 4);
  std::memcpy(&version, bytes.data() + 4, 4);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(version, 2);
}

TEST_F(Medit_io, BinaryVersionChoice) {
  using io::detail::choose_medit_version;
  const std::uint64_t big = 3'000'000'000ull;
  EXPECT_EQ(choose_medit_version(0, 1000, 10, "x.meshb"), 2);
  EXPECT_EQ(choose_medit_version(0, big, 10, "x.meshb"), 3);   // positions need 64 bits
  EXPECT_EQ(choose_medit_version(0, big, big, "x.meshb"), 4);  // counts and indices too
  EXPECT_EQ(choose_medit_version(4, 1000, 10, "x.meshb"), 4);
  EXPECT_HAS(error_of([] { choose_medit_version(2, big, 10, "x.meshb"); }), "x.meshb: cannot write binary Medit version 2");
  EXPECT_HAS(error_of([&] { choose_medit_version(3, big, big, "x.meshb"); }), "need version 4");
}

TEST_F(Medit_io, SolutionRoundTripAsciiAndBinary) {
  Solution_data s;
  s.vertex_count = 5;
  Field_data scalar{"", Field_kind::scalar, {}}, vec{"", Field_kind::vector, {}}, tensor{"", Field_kind::symmetric_tensor, {}};
  for (int i = 0; i < 5; ++i) {
    scalar.values.push_back(0.1 * i);
    for (int k = 0; k < 3; ++k) vec.values.push_back(i + k / 7.0);
    for (int k = 0; k < 6; ++k) tensor.values.push_back(1e-9 * (i + 1) * (k + 1) + (k == 0 ? 1 : 0));
  }
  s.fields = {scalar, vec, tensor};
  for (std::string name : {"s.sol", "s.solb"}) {
    for (int version : {0, 2, 3, 4}) {
      if (name == "s.sol" && version != 0) continue;
      SCOPED_TRACE(name + " version " + std::to_string(version));
      io::write_medit_solution(path(name), s, version);
      Solution_data back = io::read_medit_solution(path(name));
      EXPECT_EQ(back.vertex_count, 5u);
      ASSERT_EQ(back.fields.size(), 3u);
      for (int f = 0; f < 3; ++f) {
        EXPECT_EQ(back.fields[f].kind, s.fields[f].kind);
        EXPECT_EQ(back.fields[f].values, s.fields[f].values);
      }
    }
  }
}

TEST_F(Medit_io, ReadsAsciiSolutionInMeditLayout) {
  std::string text =
      "MeshVersionFormatted 2\nDimension 3\n"
      "SolAtVertices\n2\n2 1 3\n"
      "0.5 1 2 3 4 5 6\n"
      "1.5 7 8 9 10 11 12\n"
      "End\n";
  Solution_data s = io::read_medit_solution(write_file("m.sol", text));
  ASSERT_EQ(s.fields.size(), 2u);
  EXPECT_EQ(s.fields[0].values, (std::vector<double>{0.5, 1.5}));
  EXPECT_EQ(s.fields[1].kind, Field_kind::symmetric_tensor);
  EXPECT_EQ(s.fields[1].values, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
}

TEST_F(Medit_io, CheckSolutionSize) {
  Solution_data s;
  s.vertex_count = 3;
  s.fields.push_back({"", Field_kind::scalar, {1, 2, 3}});
  EXPECT_NO_THROW(io::check_solution_size(s, 3, "m.sol"));
  std::string e = error_of([&] { io::check_solution_size(s, 4, "m.sol"); });
  EXPECT_HAS(e, "m.sol");
  EXPECT_HAS(e, "3 vertices but the mesh has 4");
  EXPECT_HAS(e, "expected one value set per mesh vertex");
  s.fields[0].values.pop_back();
  e = error_of([&] { io::check_solution_size(s, 3, "m.sol"); });
  EXPECT_HAS(e, "field 1 has 2 values: expected 3");
}

// ---------------------------------------------------------------- writing ----

TEST_F(Medit_io, WriterRejectsInconsistentMeshAndLeavesNoFile) {
  Mesh_data m = rich_mesh();
  m.tetrahedra[2][1] = 99;
  std::string e = error_of([&] { io::write_medit_mesh(path("bad.mesh"), m); });
  EXPECT_HAS(e, "bad.mesh");
  EXPECT_HAS(e, "tetrahedron 3 refers to point 100 of 12");
  EXPECT_TRUE(fs::is_empty(dir_));
  m = rich_mesh();
  m.triangle_refs.pop_back();
  e = error_of([&] { io::write_medit_mesh(path("bad.meshb"), m); });
  EXPECT_HAS(e, "4 references for 5 triangles");
}

TEST_F(Medit_io, WriterRejectsBadNamesAndVersions) {
  Mesh_data m = rich_mesh();
  EXPECT_HAS(error_of([&] { io::write_medit_mesh(path("a.msh"), m); }), "expected a file name ending in .mesh or .meshb");
  EXPECT_HAS(error_of([&] { io::write_medit_mesh(path("a.mesh"), m, 3); }), "name it .meshb");
  EXPECT_HAS(error_of([&] { io::write_medit_mesh(path("a.meshb"), m, 5); }), "expected 1, 2, 3 or 4");
  EXPECT_TRUE(fs::is_empty(dir_));
}

// -------------------------------------------------- bad ASCII mesh input ----

TEST_F(Medit_io, AsciiTruncatedMidSection) {
  std::string p = write_file("bad.mesh", tiny_head + "Tetrahedra\n3\n1 2 3 4 0\n1 2 3");  // lines 9-12
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:12: ");
  EXPECT_HAS(e, "tetrahedron 2 of 3: expected 4 vertex indices and a reference");
  EXPECT_HAS(e, "found end of file");
}

TEST_F(Medit_io, AsciiMissingEnd) {
  std::string p = write_file("bad.mesh", tiny_head + "Tetrahedra\n1\n1 2 3 4 0\n\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:13: ");
  EXPECT_HAS(e, "expected a keyword or End, found end of file");
}

TEST_F(Medit_io, AsciiFewerEntriesThanDeclared) {
  std::string p = write_file("bad.mesh",
                             "MeshVersionFormatted 2\nDimension 3\nVertices\n5\n"
                             "0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n"  // lines 5-8
                             "Tetrahedra\n1\n1 2 3 4 0\nEnd\n");    // line 9
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:9: ");
  EXPECT_HAS(e, "vertex 5 of 5: expected its x coordinate (a real number), found 'Tetrahedra'");
}

TEST_F(Medit_io, AsciiNegativeCount) {
  std::string p = write_file("bad.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n-3\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:4: ");
  EXPECT_HAS(e, "expected a non-negative number of entries after Vertices, found -3");
}

TEST_F(Medit_io, AsciiVertexIndexZero) {
  std::string p = write_file("bad.mesh", tiny_head + "Tetrahedra\n1\n1 0 3 4 0\nEnd\n");  // line 11
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:11: ");
  EXPECT_HAS(e, "tetrahedron 1: vertex index 0 is out of range: expected 1 to 4 (indices start at 1)");
}

TEST_F(Medit_io, AsciiVertexIndexTooLarge) {
  std::string p = write_file("bad.mesh", tiny_head + "Triangles\n2\n1 2 3 5\n1 2 5 0\nEnd\n");  // line 12
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:12: ");
  EXPECT_HAS(e, "triangle 2: vertex index 5 is out of range: expected 1 to 4");
}

TEST_F(Medit_io, AsciiNaNCoordinate) {
  std::string p = write_file("bad.mesh",
                             "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n"
                             "0 0 0 1\n1 0 0 1\n0 nan 0 1\nEnd\n");  // line 7
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:7: ");
  EXPECT_HAS(e, "vertex 3: the y coordinate is not a finite number");
}

TEST_F(Medit_io, AsciiInfiniteCoordinate) {
  std::string p = write_file("bad.mesh",
                             "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n"
                             "0 0 0 1\n1 0 -inf 1\nEnd\n");  // line 6
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:6: ");
  EXPECT_HAS(e, "vertex 2: the z coordinate is not a finite number");
}

TEST_F(Medit_io, AsciiNonNumericToken) {
  std::string p = write_file("bad.mesh",
                             "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n"
                             "0 0 0 1\n1 0x1 0 1\nEnd\n");  // line 6
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:6: ");
  EXPECT_HAS(e, "vertex 2 of 2: expected its y coordinate (a real number), found '0x1'");
}

TEST_F(Medit_io, AsciiRealWhereAnIntegerIsExpected) {
  std::string p = write_file("bad.mesh", tiny_head + "Tetrahedra\n1\n1 2 3 4 1.5\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:11: ");
  EXPECT_HAS(e, "tetrahedron 1 of 1: expected the reference (an integer) after its 4 vertex indices, found '1.5'");
}

TEST_F(Medit_io, AsciiDimensionTwo) {
  std::string p = write_file("flat.mesh", "MeshVersionFormatted 2\n\nDimension 2\nVertices\n0\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "flat.mesh:3: ");
  EXPECT_HAS(e, "Dimension 2 is not supported: expected 3");
}

TEST_F(Medit_io, AsciiUnsupportedVersion) {
  std::string p = write_file("bad.mesh", "MeshVersionFormatted 7\nDimension 3\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:1: ");
  EXPECT_HAS(e, "unsupported MeshVersionFormatted 7: expected 1, 2, 3 or 4");
}

TEST_F(Medit_io, AsciiDataBeforeDimension) {
  std::string p = write_file("bad.mesh", "MeshVersionFormatted 2\nVertices\n0\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:2: ");
  EXPECT_HAS(e, "expected 'Dimension 3' before Vertices");
}

TEST_F(Medit_io, AsciiDuplicateSection) {
  std::string p = write_file("bad.mesh", tiny_head + "Vertices\n0\nEnd\n");  // line 9
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:9: ");
  EXPECT_HAS(e, "a second Vertices section");
  EXPECT_HAS(e, "bad.mesh:3");  // where the first one is
}

TEST_F(Medit_io, AsciiRidgeIndexBeyondEdges) {
  std::string p = write_file("bad.mesh", tiny_head + "Edges\n1\n1 2 0\nRidges\n2\n1\n2\nEnd\n");  // line 15
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:15: ");
  EXPECT_HAS(e, "ridge 2: edge index 2 is out of range: expected 1 to 1");
}

TEST_F(Medit_io, AsciiLateIndexCheckNamesTheSection) {
  std::string p = write_file("bad.mesh",
                             "MeshVersionFormatted 2\nDimension 3\n"
                             "Tetrahedra\n2\n1 2 3 4 0\n1 2 3 9 0\n"  // Tetrahedra at line 3
                             "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:3: ");
  EXPECT_HAS(e, "in the Tetrahedra section starting here");
  EXPECT_HAS(e, "tetrahedron 2: vertex index 9 is out of range: expected 1 to 4");
}

TEST_F(Medit_io, AsciiNoVerticesAtAll) {
  std::string p = write_file("bad.mesh", "MeshVersionFormatted 2\nDimension 3\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "bad.mesh:3: ");
  EXPECT_HAS(e, "the file has no Vertices");
}

TEST_F(Medit_io, BinaryContentInAsciiFile) {
  std::string p = write_file("wrong.mesh", Tiny_meshb{}.bytes());
  std::string e = error_of([&] { io::read_medit_mesh(p); });
  EXPECT_HAS(e, "wrong.mesh:1: ");
  EXPECT_HAS(e, "looks like a binary Medit file");
}

TEST_F(Medit_io, MissingFile) {
  std::string e = error_of([&] { io::read_medit_mesh(path("nowhere.mesh")); });
  EXPECT_HAS(e, "nowhere.mesh: cannot open");
}

// ------------------------------------------------- bad binary mesh input ----

TEST_F(Medit_io, BinaryValidTinyFileReads) {
  Mesh_data m = io::read_medit_mesh(write_file("ok.meshb", Tiny_meshb{}.bytes()));
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(Tiny_meshb{}.bytes().size(), 184u);
}

TEST_F(Medit_io, BinaryWrongEndiannessCode) {
  Tiny_meshb t;
  t.endian_code = 7;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 0: ");
  EXPECT_HAS(e, "expected the endianness code 1 (binary Medit file), found 7");
}

TEST_F(Medit_io, BinaryUnsupportedVersion) {
  Tiny_meshb t;
  t.version = 5;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 4: ");
  EXPECT_HAS(e, "unsupported binary Medit version 5: expected 1, 2, 3 or 4");
}

TEST_F(Medit_io, BinaryUnknownKeywordCode) {
  Tiny_meshb t;
  t.unknown_record = true;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 20: ");
  EXPECT_HAS(e, "unknown keyword code 9999: expected a Medit keyword code");
}

TEST_F(Medit_io, BinaryDimensionTwo) {
  Tiny_meshb t;
  t.dimension = 2;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("flat.meshb", t.bytes())); });
  EXPECT_HAS(e, "flat.meshb: byte 16: ");
  EXPECT_HAS(e, "Dimension 2 is not supported: expected 3");
}

TEST_F(Medit_io, BinaryTruncatedMidSection) {
  std::string bytes = Tiny_meshb{}.bytes().substr(0, 100);
  std::string e = error_of([&] { io::read_medit_mesh(write_file("cut.meshb", bytes)); });
  EXPECT_HAS(e, "cut.meshb: byte 100: ");
  EXPECT_HAS(e, "Vertices: expected 4 entries of 28 bytes from byte 32, found end of file after 2 complete vertex entries");
}

TEST_F(Medit_io, BinaryMissingEnd) {
  std::string bytes = Tiny_meshb{}.bytes().substr(0, 176);
  std::string e = error_of([&] { io::read_medit_mesh(write_file("cut.meshb", bytes)); });
  EXPECT_HAS(e, "cut.meshb: byte 176: ");
  EXPECT_HAS(e, "expected a keyword code (or End), found end of file");
}

TEST_F(Medit_io, BinaryVertexIndexOutOfRange) {
  Tiny_meshb t;
  t.last_tet_vertex = 5;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 168: ");
  EXPECT_HAS(e, "tetrahedron 1: vertex index 5 is out of range: expected 1 to 4");
  t.last_tet_vertex = 0;
  e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "vertex index 0 is out of range");
}

TEST_F(Medit_io, BinaryNaNCoordinate) {
  Tiny_meshb t;
  t.vertex2_x = std::numeric_limits<double>::quiet_NaN();
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 60: ");
  EXPECT_HAS(e, "vertex 2: the x coordinate is not a finite number");
}

TEST_F(Medit_io, BinaryNegativeCount) {
  Tiny_meshb t;
  t.vertex_count = -4;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 28: ");
  EXPECT_HAS(e, "expected a non-negative number of entries for Vertices, found -4");
}

TEST_F(Medit_io, BinaryMoreEntriesDeclaredThanPresent) {
  Tiny_meshb t;
  t.vertex_count = 1000;
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", t.bytes())); });
  EXPECT_HAS(e, "bad.meshb: byte 184: ");
  EXPECT_HAS(e, "expected 1000 entries of 28 bytes");
  EXPECT_HAS(e, "found end of file");
}

TEST_F(Medit_io, BinaryUnreadRecordPointingOutsideTheFile) {
  Bytes b;
  b.i32(1).i32(2).i32(3).i32(20).i32(3);
  b.i32(40).i32(5000).i32(6);  // VerticesOnGeometricVertices, next position beyond the file
  std::string e = error_of([&] { io::read_medit_mesh(write_file("bad.meshb", b.data)); });
  EXPECT_HAS(e, "bad.meshb: byte 24: ");
  EXPECT_HAS(e, "keyword 40: the next record position 5000 is outside the file (32 bytes)");
}

TEST_F(Medit_io, BinaryEmptyFile) {
  std::string e = error_of([&] { io::read_medit_mesh(write_file("empty.meshb", "")); });
  EXPECT_HAS(e, "empty.meshb: byte 0: ");
  EXPECT_HAS(e, "expected the endianness code 1 and the version (8 bytes), found end of file");
}

// ---------------------------------------------------- bad solution input ----

TEST_F(Medit_io, AsciiSolutionUnknownFieldType) {
  std::string p = write_file("bad.sol",
                             "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n"
                             "2 1 7\n"  // line 5
                             "1 2\n3 4\nEnd\n");
  std::string e = error_of([&] { io::read_medit_solution(p); });
  EXPECT_HAS(e, "bad.sol:5: ");
  EXPECT_HAS(e, "SolAtVertices field 2: unknown field type 7: expected 1 (scalar), 2 (vector) or 3 (symmetric tensor)");
}

TEST_F(Medit_io, BinarySolutionUnknownFieldType) {
  Bytes b;
  b.i32(1).i32(2).i32(3).i32(20).i32(3);
  b.i32(62).i32(60).i32(1).i32(1).i32(4).f64(1).f64(2).f64(3).f64(4);  // type 4 at byte 36
  b.i32(54).i32(0);
  std::string e = error_of([&] { io::read_medit_solution(write_file("bad.solb", b.data)); });
  EXPECT_HAS(e, "bad.solb: byte 36: ");
  EXPECT_HAS(e, "unknown field type 4");
}

TEST_F(Medit_io, AsciiSolutionTooFewValues) {
  std::string p = write_file("bad.sol",
                             "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 2\n"
                             "1 2 3\n4 5 6\nEnd\n");  // line 8: End instead of vertex 3
  std::string e = error_of([&] { io::read_medit_solution(p); });
  EXPECT_HAS(e, "bad.sol:8: ");
  EXPECT_HAS(e, "vertex 3 of 3, field 1 (vector): expected 3 real values, found 'End'");
}

TEST_F(Medit_io, AsciiSolutionNaNValue) {
  std::string p = write_file("bad.sol", "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n1 1\n1\nnan\nEnd\n");
  std::string e = error_of([&] { io::read_medit_solution(p); });
  EXPECT_HAS(e, "bad.sol:7: ");
  EXPECT_HAS(e, "vertex 2, field 1: value is not a finite number");
}

TEST_F(Medit_io, SolutionWithoutSolAtVertices) {
  std::string p = write_file("bad.sol", "MeshVersionFormatted 2\nDimension 3\nEnd\n");
  std::string e = error_of([&] { io::read_medit_solution(p); });
  EXPECT_HAS(e, "bad.sol:3: ");
  EXPECT_HAS(e, "expected a SolAtVertices section before End");
}

TEST_F(Medit_io, BinarySolutionTruncated) {
  Bytes b;
  b.i32(1).i32(2).i32(3).i32(20).i32(3);
  b.i32(62).i32(64).i32(3).i32(1).i32(1).f64(1).f64(2);  // 3 scalars declared, 2 present
  std::string e = error_of([&] { io::read_medit_solution(write_file("cut.solb", b.data)); });
  EXPECT_HAS(e, "cut.solb: byte 56: ");
  EXPECT_HAS(e, "SolAtVertices: expected 3 entries of 8 bytes from byte 40, found end of file");
}

// ------------------------------------ not Medit at all (issue 8, bad inputs) ----

TEST_F(Medit_io, EmptyFileSaysItIsEmpty) {
  std::string e = error_of([&] { io::read_medit_mesh(write_file("empty.mesh", "")); });
  EXPECT_HAS(e, "empty.mesh:1: the file is empty: expected a Medit mesh");
  e = error_of([&] { io::read_medit_solution(write_file("empty.sol", "")); });
  EXPECT_HAS(e, "empty.sol:1: the file is empty: expected a Medit solution");
}

TEST_F(Medit_io, TextWithoutAnyMeditKeywordIsNotMedit) {
  // Words only (read as unknown keywords and skipped): say what the file is
  // not, not that it "misses End".
  std::string e = error_of([&] { io::read_medit_mesh(write_file("notes.mesh", "hello world\nsecond line\n")); });
  EXPECT_HAS(e, "notes.mesh:1: not a Medit mesh: the file holds no Medit keyword");
  EXPECT_HAS(e, "it starts with 'hello'");
  e = error_of([&] { io::read_medit_solution(write_file("notes.sol", "# a comment\nsolid cube\n")); });
  EXPECT_HAS(e, "notes.sol:2: not a Medit solution");  // the first word is on line 2
  EXPECT_HAS(e, "'solid'");
  // A file with a keyword that only misses End keeps the old message.
  e = error_of([&] { io::read_medit_mesh(write_file("cut.mesh", "MeshVersionFormatted 2\nDimension 3\n")); });
  EXPECT_HAS(e, "cut.mesh:3: expected a keyword or End, found end of file");
  e = error_of([&] { io::read_medit_solution(write_file("cut.sol", "Dimension 3\n")); });
  EXPECT_HAS(e, "cut.sol:2: expected a keyword or End");
}
