// Tests of io/read_write.h: dispatch by file extension, and the round trip
// .mesh -> .meshb (versions 2, 3, 4) -> .msh (ASCII, binary) -> .mesh.
#include <Anisotropic_remeshing_3/io/read_write.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Read_write : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;

const std::string read_write_data_dir = AR3_DATA_DIR;

/// What every format of the chain carries (Gmsh is the narrowest): points
/// bit-exact, elements, their references, corners and corner references.
void expect_same_geometry(const Mesh_data& a, const Mesh_data& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.points[i][k]), std::bit_cast<std::uint64_t>(b.points[i][k]))
          << "point " << i;
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.tetrahedron_refs, b.tetrahedron_refs);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_refs, b.triangle_refs);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.edge_refs, b.edge_refs);
  EXPECT_EQ(a.corners, b.corners);
  for (Index c : a.corners) EXPECT_EQ(a.point_refs[c], b.point_refs[c]);
}

}  // namespace

TEST_F(Read_write, ReadsEveryMeshFormatByExtension) {
  Mesh_data m = io::read_mesh(read_write_data_dir + "/cube-linear-00.mesh");
  EXPECT_EQ(m.points.size(), 64u);
  EXPECT_EQ(m.tetrahedra.size(), 162u);
  EXPECT_EQ(io::read_mesh(read_write_data_dir + "/cone-cone.meshb").points.size(), 17u);
  io::write_mesh(path("c.msh"), m);
  EXPECT_EQ(io::read_mesh(path("c.msh")).tetrahedra.size(), 162u);
  io::write_mesh(path("UPPER.MESH"), m);
  EXPECT_EQ(io::read_mesh(path("UPPER.MESH")).tetrahedra.size(), 162u);
}

TEST_F(Read_write, UnknownExtensionNamesFileAndAcceptedOnes) {
#ifdef AR3_HAVE_CGNS
  const std::string accepted = "expected .mesh, .meshb, .msh, .ugrid (.b8.ugrid, .lb8.ugrid), .su2, .vtu or .cgns";
#else
  const std::string accepted = "expected .mesh, .meshb, .msh, .ugrid (.b8.ugrid, .lb8.ugrid), .su2 or .vtu";
#endif
  std::string e = error_of([&] { io::read_mesh(path("mesh.stl")); });
  EXPECT_HAS(e, "mesh.stl: cannot read a mesh: unknown file extension '.stl': " + accepted);
  e = error_of([&] { io::write_mesh(path("noext"), Mesh_data{}); });
  EXPECT_HAS(e, "noext: cannot write a mesh: unknown file extension (none): " + accepted);
  e = error_of([&] { io::read_solution(path("m.txt")); });
  EXPECT_HAS(e, "expected .sol or .solb");
  e = error_of([&] { io::write_solution(path("m.mesh"), Solution_data{}); });
  EXPECT_HAS(e, "m.mesh: cannot write a solution");
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Read_write, RoundTripThroughEveryFormat) {
  // Start from the real cube-cylinder mesh plus the entities its file does
  // not hold, so that every section is exercised.
  Mesh_data original = io::read_mesh(read_write_data_dir + "/cube-cylinder.mesh");
  original.edges = {{0, 1}, {1, 2}, {2, 3}};
  original.edge_refs = {4, 4, 9};
  original.corners = {0, 3};
  original.point_refs[0] = 17;
  original.ridges = {0, 2};
  original.required_vertices = {5};
  original.required_edges = {1};
  original.required_triangles = {0, 9};

  io::write_mesh(path("a.mesh"), original);
  Mesh_data current = io::read_mesh(path("a.mesh"));
  expect_same_geometry(original, current);
  EXPECT_EQ(current.ridges, original.ridges);  // Medit carries everything
  EXPECT_EQ(current.point_refs, original.point_refs);
  EXPECT_EQ(current.required_triangles, original.required_triangles);

  for (int version : {2, 3, 4}) {
    SCOPED_TRACE("meshb version " + std::to_string(version));
    std::string name = path("b" + std::to_string(version) + ".meshb");
    io::write_mesh(name, current, {.medit_binary_version = version});
    Mesh_data next = io::read_mesh(name);
    expect_same_geometry(current, next);
    EXPECT_EQ(next.ridges, original.ridges);
    EXPECT_EQ(next.required_vertices, original.required_vertices);
    EXPECT_EQ(next.required_edges, original.required_edges);
    EXPECT_EQ(next.required_triangles, original.required_triangles);
    EXPECT_EQ(next.point_refs, original.point_refs);
    current = next;
  }
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "msh binary" : "msh ascii");
    std::string name = path(binary ? "c_bin.msh" : "c_ascii.msh");
    io::write_mesh(name, current, {.gmsh_binary = binary});
    Mesh_data next = io::read_mesh(name);
    expect_same_geometry(current, next);
    current = next;
  }
  io::write_mesh(path("d.mesh"), current);
  Mesh_data last = io::read_mesh(path("d.mesh"));
  expect_same_geometry(original, last);
  EXPECT_EQ(last.point_refs[0], 17);  // a corner: Gmsh carried its reference
  EXPECT_TRUE(last.ridges.empty());   // Gmsh does not carry ridges nor required entities
  EXPECT_TRUE(last.required_vertices.empty());
}

TEST_F(Read_write, WritesVtu) {
  Mesh_data m = io::read_mesh(read_write_data_dir + "/cube-linear-00.mesh");
  io::write_mesh(path("m.vtu"), m);
  io::write_mesh(path("a.vtu"), m, {.vtu_binary = false, .vtu_boundary_triangles = true});
  std::ifstream in(path("a.vtu"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("NumberOfPoints=\"64\" NumberOfCells=\"270\""), std::string::npos);
  EXPECT_GT(fs::file_size(path("m.vtu")), 0u);
  const Mesh_data back = io::read_mesh(path("m.vtu"));  // the default carries the triangles
  EXPECT_EQ(back.tetrahedra, m.tetrahedra);
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(back.triangle_refs, m.triangle_refs);
  io::write_mesh(path("t.vtu"), m, {.vtu_boundary_triangles = false});
  EXPECT_TRUE(io::read_mesh(path("t.vtu")).triangles.empty());
}

std::set<int> patch_ids(const Mesh_data& d) { return {d.triangle_refs.begin(), d.triangle_refs.end()}; }

TEST_F(Read_write, EveryFormatRoundTripsTheMeshAndItsPatches) {
  Mesh_data m = io::read_mesh(read_write_data_dir + "/cube-linear-00.mesh");
  m.patch_names = {{1, "bottom"}};
  for (const char* name : {"c.mesh", "c.meshb", "c.msh", "c.ugrid", "c.b8.ugrid", "c.lb8.ugrid", "c.su2", "c.vtu"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(io::is_mesh_input(name) && io::is_mesh_output(name));
    io::write_mesh(path(name), m);
    const Mesh_data r = io::read_mesh(path(name));
    EXPECT_EQ(r.points, m.points);
    EXPECT_EQ(r.tetrahedra, m.tetrahedra);
    EXPECT_EQ(r.triangles.size(), m.triangles.size());
    EXPECT_EQ(patch_ids(r), patch_ids(m));
    // The formats that name patches keep the name.
    if (std::string(name).find("ugrid") != std::string::npos || std::string(name).find("su2") != std::string::npos) {
      EXPECT_EQ(r.patch_names.at(1), "bottom");
    }
  }
  EXPECT_FALSE(io::is_mesh_input("x.stl"));
  EXPECT_FALSE(io::is_mesh_output("x.sol"));
}

TEST_F(Read_write, SolutionsByExtension) {
  Solution_data s;
  s.vertex_count = 2;
  s.fields = {{"", Field_kind::scalar, {1.5, -2.5}}};
  for (const char* name : {"s.sol", "s.solb"}) {
    io::write_solution(path(name), s);
    Solution_data back = io::read_solution(path(name));
    EXPECT_EQ(back.vertex_count, 2u);
    ASSERT_EQ(back.fields.size(), 1u);
    EXPECT_EQ(back.fields[0].values, s.fields[0].values);
    EXPECT_NO_THROW(io::check_solution_size(back, 2, path(name)));
  }
  io::write_solution(path("v4.solb"), s, {.medit_binary_version = 4});
  EXPECT_EQ(io::read_solution(path("v4.solb")).fields[0].values, s.fields[0].values);
}

TEST_F(Read_write, CorruptFilesOnlyEverThrowError) {
  // Truncations and random byte changes of valid files of every format must
  // either read or throw Error: never crash, never another exception (such
  // as bad_alloc from a corrupt count).
  Mesh_data m = io::read_mesh(read_write_data_dir + "/cone-cone.meshb");
  m.corners = {0, 4};
  m.ridges = {1};
  m.required_triangles = {2};
  Solution_data s;
  s.vertex_count = m.points.size();
  s.fields = {{"", Field_kind::symmetric_tensor, std::vector<double>(6 * m.points.size(), 1.0)},
              {"", Field_kind::scalar, std::vector<double>(m.points.size(), 2.0)}};
  io::write_mesh(path("f.mesh"), m);
  io::write_mesh(path("f.meshb"), m);
  io::write_mesh(path("f4.meshb"), m, {.medit_binary_version = 4});
  io::write_mesh(path("f.msh"), m);
  io::write_mesh(path("fb.msh"), m, {.gmsh_binary = true});
  io::write_solution(path("f.sol"), s);
  io::write_solution(path("f.solb"), s);
  std::mt19937 rng(2024);
  int errors = 0;
  for (std::string name : {"f.mesh", "f.meshb", "f4.meshb", "f.msh", "fb.msh", "f.sol", "f.solb"}) {
    std::vector<char> original = io::detail::read_file_bytes(path(name));
    bool solution = name.find(".sol") != std::string::npos;
    for (int i = 0; i < 300; ++i) {
      std::vector<char> bytes = original;
      if (i % 3 == 0) {
        bytes.resize(rng() % bytes.size());
      } else {
        for (int k = 0; k < 1 + int(rng() % 4); ++k)
          bytes[rng() % bytes.size()] = (rng() % 2) ? char(rng()) : "0123456789 -.e\n$"[rng() % 16];
      }
      std::string corrupt = path("x_" + name);
      std::ofstream(corrupt, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
      try {
        if (solution)
          io::read_solution(corrupt);
        else
          io::read_mesh(corrupt);
      } catch (const Error& e) {
        ++errors;
        ASSERT_NE(std::string(e.what()).find(corrupt), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        FAIL() << name << " corruption " << i << ": not an Error: " << e.what();
      }
    }
  }
  EXPECT_GT(errors, 1000);
}

// ---- reading from memory (the entry points of the fuzzers) ---------------------

namespace {
std::vector<char> file_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST_F(Read_write, FromMemoryReadsWhatTheFileReadersRead) {
  const Mesh_data m = io::read_mesh(read_write_data_dir + "/cube-cylinder.mesh");
  for (const char* name : {"m.mesh", "m.meshb", "m.msh"}) {
    SCOPED_TRACE(name);
    io::write_mesh(path(name), m);
    const std::vector<char> bytes = file_bytes(path(name));
    expect_same_geometry(io::read_mesh(path(name)), io::read_mesh_from_memory(bytes, name));
  }
  io::write_mesh(path("b.msh"), m, {.gmsh_binary = true});
  expect_same_geometry(m, io::read_gmsh_from_memory(file_bytes(path("b.msh")), "b.msh"));
  // The binary Medit reader is chosen by the name, or by the first bytes when the name says nothing.
  expect_same_geometry(m, io::read_medit_mesh_from_memory(file_bytes(path("m.meshb")), "buffer"));

  Solution_data sol;
  sol.vertex_count = 3;
  sol.fields.push_back({"", Field_kind::scalar, {0.5, 0.25, 2.0}});
  for (const char* name : {"s.sol", "s.solb"}) {
    SCOPED_TRACE(name);
    io::write_solution(path(name), sol);
    const Solution_data back = io::read_solution_from_memory(file_bytes(path(name)), name);
    ASSERT_EQ(back.fields.size(), 1u);
    EXPECT_EQ(back.fields[0].values, sol.fields[0].values);
    EXPECT_EQ(io::read_medit_solution_from_memory(file_bytes(path(name)), name).vertex_count, 3u);
  }
}

TEST_F(Read_write, FromMemoryErrorsNameTheGivenName) {
  const std::string text = "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 nan 0\nEnd\n";
  std::string e = error_of([&] { io::read_mesh_from_memory(text, "request-17.mesh"); });
  EXPECT_HAS(e, "request-17.mesh:5: vertex 1: the z coordinate is not a finite number");
  e = error_of([&] { io::read_mesh_from_memory(text, "buffer.stl"); });
  EXPECT_HAS(e, "buffer.stl: cannot read a mesh: unknown file extension '.stl'");
  e = error_of([&] { io::read_solution_from_memory(std::span<const char>(), "empty.solb"); });
  EXPECT_HAS(e, "empty.solb: byte 0: expected the endianness code 1");
  // A buffer cut anywhere gives an Error, never a read past its end (the
  // fuzzers check the same under AddressSanitizer).
  io::write_mesh(path("c.meshb"), io::read_mesh(read_write_data_dir + "/cube-linear-00.mesh"));
  const std::vector<char> bytes = file_bytes(path("c.meshb"));
  for (std::size_t n = 0; n < bytes.size(); n += 97) {
    const std::vector<char> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
    EXPECT_THROW(io::read_mesh_from_memory(cut, "cut.meshb"), Error) << n << " bytes";
  }
}
