// Tests of io/gmsh.h: Gmsh MSH 4.1 reading and writing (ASCII and binary),
// on files written by Gmsh itself and on bad input.
#include <Anisotropic_remeshing_3/io/gmsh.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Gmsh_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;

// A unit cube meshed by Gmsh 4.8.4 (OpenCASCADE box, mesh size 2), with
// physical groups: volume 7, surfaces 11 (bottom, z = 0) and 12 (the other
// faces), curve 21 (x = y = 0) and point 31 (CAD point 1, at (0, 0, 1)).
const char* const gmsh_ascii_cube = R"MSH($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
5
0 31 "corner"
1 21 "edge"
2 11 "bottom"
2 12 "others"
3 7 "fluid"
$EndPhysicalNames
$Entities
8 12 6 1
1 0 0 1 1 31 
2 0 0 0 0 
3 0 1 1 0 
4 0 1 0 0 
5 1 0 1 0 
6 1 0 0 0 
7 1 1 1 0 
8 1 1 0 0 
1 -1e-07 -1e-07 -9.999999994736442e-08 1e-07 1e-07 1.0000001 1 21 2 2 -1 
2 -1e-07 -9.999999994736442e-08 0.9999999000000001 1e-07 1.0000001 1.0000001 0 2 1 -3 
3 -1e-07 0.9999999000000001 -9.999999994736442e-08 1e-07 1.0000001 1.0000001 0 2 4 -3 
4 -1e-07 -9.999999994736442e-08 -1e-07 1e-07 1.0000001 1e-07 0 2 2 -4 
5 0.9999999000000001 -1e-07 -9.999999994736442e-08 1.0000001 1e-07 1.0000001 0 2 6 -5 
6 0.9999999000000001 -9.999999994736442e-08 0.9999999000000001 1.0000001 1.0000001 1.0000001 0 2 5 -7 
7 0.9999999000000001 0.9999999000000001 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 0 2 8 -7 
8 0.9999999000000001 -9.999999994736442e-08 -1e-07 1.0000001 1.0000001 1e-07 0 2 6 -8 
9 -9.999999994736442e-08 -1e-07 -1e-07 1.0000001 1e-07 1e-07 0 2 2 -6 
10 -9.999999994736442e-08 -1e-07 0.9999999000000001 1.0000001 1e-07 1.0000001 0 2 1 -5 
11 -9.999999994736442e-08 0.9999999000000001 -1e-07 1.0000001 1.0000001 1e-07 0 2 4 -8 
12 -9.999999994736442e-08 0.9999999000000001 0.9999999000000001 1.0000001 1.0000001 1.0000001 0 2 3 -7 
1 -1e-07 -9.999999994736442e-08 -9.999999994736442e-08 1e-07 1.0000001 1.0000001 1 12 4 1 2 -3 -4 
2 0.9999999000000001 -9.999999994736442e-08 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 1 12 4 5 6 -7 -8 
3 -9.999999994736442e-08 -1e-07 -9.999999994736442e-08 1.0000001 1e-07 1.0000001 1 12 4 9 5 -10 -1 
4 -9.999999994736442e-08 0.9999999000000001 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 1 12 4 11 7 -12 -3 
5 -9.999999994736442e-08 -9.999999994736442e-08 -1e-07 1.0000001 1.0000001 1e-07 1 11 4 4 11 -8 -9 
6 -9.999999994736442e-08 -9.999999994736442e-08 0.9999999000000001 1.0000001 1.0000001 1.0000001 1 12 4 2 12 -6 -10 
1 -9.999999994736442e-08 -9.999999994736442e-08 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 1 7 6 1 2 3 4 5 6 
$EndEntities
$Nodes
16 14 1 14
0 1 0 1
1
0 0 1
0 2 0 1
2
0 0 0
0 3 0 1
3
0 1 1
0 4 0 1
4
0 1 0
0 5 0 1
5
1 0 1
0 6 0 1
6
1 0 0
0 7 0 1
7
1 1 1
0 8 0 1
8
1 1 0
1 1 0 0
2 1 0 1
9
0 0.5 0.5
2 2 0 1
10
1 0.5 0.5
2 3 0 1
11
0.5 0 0.5
2 4 0 1
12
0.5 1 0.5
2 5 0 1
13
0.5 0.5 0
2 6 0 1
14
0.5 0.5 1
3 1 0 0
$EndNodes
$Elements
9 50 1 50
0 1 15 1
1 1 
1 1 1 1
2 2 1 
2 1 2 4
3 2 1 9 
4 1 3 9 
5 4 2 9 
6 3 4 9 
2 2 2 4
7 6 10 5 
8 5 10 7 
9 8 10 6 
10 7 10 8 
2 3 2 4
11 1 2 11 
12 5 1 11 
13 2 6 11 
14 6 5 11 
2 4 2 4
15 3 12 4 
16 7 12 3 
17 4 12 8 
18 8 12 7 
2 5 2 4
19 2 4 13 
20 6 2 13 
21 4 8 13 
22 8 6 13 
2 6 2 4
23 1 14 3 
24 5 14 1 
25 3 14 7 
26 7 14 5 
3 1 4 24
27 10 11 12 13 
28 9 12 14 11 
29 12 14 11 10 
30 9 12 11 13 
31 2 9 1 11 
32 1 9 3 14 
33 11 14 1 5 
34 4 9 12 3 
35 2 4 9 13 
36 12 3 14 7 
37 5 10 14 7 
38 7 10 12 8 
39 11 10 5 6 
40 12 4 8 13 
41 13 8 10 6 
42 13 11 2 6 
43 14 1 9 11 
44 9 12 3 14 
45 11 2 9 13 
46 12 9 4 13 
47 8 10 12 13 
48 14 11 10 5 
49 12 14 10 7 
50 13 10 11 6 
$EndElements
)MSH";

// The same mesh written by Gmsh as binary MSH 4.1 (hexadecimal bytes).
const char* const gmsh_binary_cube_hex =
    "244d657368466f726d61740a342e31203120380a010000000a24456e644d657368466f726d61740a2450687973696361"
    "6c4e616d65730a350a302033312022636f726e6572220a31203231202265646765220a322031312022626f74746f6d22"
    "0a3220313220226f7468657273220a3320372022666c756964220a24456e64506879736963616c4e616d65730a24456e"
    "7469746965730a08000000000000000c0000000000000006000000000000000100000000000000010000000000000000"
    "0000000000000000000000000000000000f03f01000000000000001f0000000200000000000000000000000000000000"
    "00000000000000000000000000000000000000030000000000000000000000000000000000f03f000000000000f03f00"
    "00000000000000040000000000000000000000000000000000f03f000000000000000000000000000000000500000000"
    "0000000000f03f0000000000000000000000000000f03f000000000000000006000000000000000000f03f0000000000"
    "0000000000000000000000000000000000000007000000000000000000f03f000000000000f03f000000000000f03f00"
    "0000000000000008000000000000000000f03f000000000000f03f000000000000000000000000000000000100000048"
    "afbc9af2d77abe48afbc9af2d77abe0000809af2d77abe48afbc9af2d77a3e48afbc9af2d77a3e9bf2d71a0000f03f01"
    "0000000000000015000000020000000000000002000000ffffffff0200000048afbc9af2d77abe0000809af2d77abecb"
    "1a50caffffef3f48afbc9af2d77a3e9bf2d71a0000f03f9bf2d71a0000f03f0000000000000000020000000000000001"
    "000000fdffffff0300000048afbc9af2d77abecb1a50caffffef3f0000809af2d77abe48afbc9af2d77a3e9bf2d71a00"
    "00f03f9bf2d71a0000f03f0000000000000000020000000000000004000000fdffffff0400000048afbc9af2d77abe00"
    "00809af2d77abe48afbc9af2d77abe48afbc9af2d77a3e9bf2d71a0000f03f48afbc9af2d77a3e000000000000000002"
    "0000000000000002000000fcffffff05000000cb1a50caffffef3f48afbc9af2d77abe0000809af2d77abe9bf2d71a00"
    "00f03f48afbc9af2d77a3e9bf2d71a0000f03f0000000000000000020000000000000006000000fbffffff06000000cb"
    "1a50caffffef3f0000809af2d77abecb1a50caffffef3f9bf2d71a0000f03f9bf2d71a0000f03f9bf2d71a0000f03f00"
    "00000000000000020000000000000005000000f9ffffff07000000cb1a50caffffef3fcb1a50caffffef3f0000809af2"
    "d77abe9bf2d71a0000f03f9bf2d71a0000f03f9bf2d71a0000f03f0000000000000000020000000000000008000000f9"
    "ffffff08000000cb1a50caffffef3f0000809af2d77abe48afbc9af2d77abe9bf2d71a0000f03f9bf2d71a0000f03f48"
    "afbc9af2d77a3e0000000000000000020000000000000006000000f8ffffff090000000000809af2d77abe48afbc9af2"
    "d77abe48afbc9af2d77abe9bf2d71a0000f03f48afbc9af2d77a3e48afbc9af2d77a3e00000000000000000200000000"
    "00000002000000faffffff0a0000000000809af2d77abe48afbc9af2d77abecb1a50caffffef3f9bf2d71a0000f03f48"
    "afbc9af2d77a3e9bf2d71a0000f03f0000000000000000020000000000000001000000fbffffff0b0000000000809af2"
    "d77abecb1a50caffffef3f48afbc9af2d77abe9bf2d71a0000f03f9bf2d71a0000f03f48afbc9af2d77a3e0000000000"
    "000000020000000000000004000000f8ffffff0c0000000000809af2d77abecb1a50caffffef3fcb1a50caffffef3f9b"
    "f2d71a0000f03f9bf2d71a0000f03f9bf2d71a0000f03f0000000000000000020000000000000003000000f9ffffff01"
    "00000048afbc9af2d77abe0000809af2d77abe0000809af2d77abe48afbc9af2d77a3e9bf2d71a0000f03f9bf2d71a00"
    "00f03f01000000000000000c00000004000000000000000100000002000000fdfffffffcffffff02000000cb1a50caff"
    "ffef3f0000809af2d77abe0000809af2d77abe9bf2d71a0000f03f9bf2d71a0000f03f9bf2d71a0000f03f0100000000"
    "0000000c00000004000000000000000500000006000000f9fffffff8ffffff030000000000809af2d77abe48afbc9af2"
    "d77abe0000809af2d77abe9bf2d71a0000f03f48afbc9af2d77a3e9bf2d71a0000f03f01000000000000000c00000004"
    "000000000000000900000005000000f6ffffffffffffff040000000000809af2d77abecb1a50caffffef3f0000809af2"
    "d77abe9bf2d71a0000f03f9bf2d71a0000f03f9bf2d71a0000f03f01000000000000000c00000004000000000000000b"
    "00000007000000f4fffffffdffffff050000000000809af2d77abe0000809af2d77abe48afbc9af2d77abe9bf2d71a00"
    "00f03f9bf2d71a0000f03f48afbc9af2d77a3e01000000000000000b0000000400000000000000040000000b000000f8"
    "fffffff7ffffff060000000000809af2d77abe0000809af2d77abecb1a50caffffef3f9bf2d71a0000f03f9bf2d71a00"
    "00f03f9bf2d71a0000f03f01000000000000000c0000000400000000000000020000000c000000fafffffff6ffffff01"
    "0000000000809af2d77abe0000809af2d77abe0000809af2d77abe9bf2d71a0000f03f9bf2d71a0000f03f9bf2d71a00"
    "00f03f01000000000000000700000006000000000000000100000002000000030000000400000005000000060000000a"
    "24456e64456e7469746965730a244e6f6465730a10000000000000000e0000000000000001000000000000000e000000"
    "000000000000000001000000000000000100000000000000010000000000000000000000000000000000000000000000"
    "000000000000f03f00000000020000000000000001000000000000000200000000000000000000000000000000000000"
    "000000000000000000000000000000000300000000000000010000000000000003000000000000000000000000000000"
    "000000000000f03f000000000000f03f0000000004000000000000000100000000000000040000000000000000000000"
    "00000000000000000000f03f000000000000000000000000050000000000000001000000000000000500000000000000"
    "000000000000f03f0000000000000000000000000000f03f000000000600000000000000010000000000000006000000"
    "00000000000000000000f03f000000000000000000000000000000000000000007000000000000000100000000000000"
    "0700000000000000000000000000f03f000000000000f03f000000000000f03f00000000080000000000000001000000"
    "000000000800000000000000000000000000f03f000000000000f03f0000000000000000010000000100000000000000"
    "000000000000000002000000010000000000000001000000000000000900000000000000000000000000000000000000"
    "0000e03f000000000000e03f02000000020000000000000001000000000000000a00000000000000000000000000f03f"
    "000000000000e03f000000000000e03f02000000030000000000000001000000000000000b0000000000000000000000"
    "0000e03f0000000000000000000000000000e03f02000000040000000000000001000000000000000c00000000000000"
    "000000000000e03f000000000000f03f000000000000e03f02000000050000000000000001000000000000000d000000"
    "00000000000000000000e03f000000000000e03f00000000000000000200000006000000000000000100000000000000"
    "0e00000000000000000000000000e03f000000000000e03f000000000000f03f03000000010000000000000000000000"
    "000000000a24456e644e6f6465730a24456c656d656e74730a0900000000000000320000000000000001000000000000"
    "00320000000000000000000000010000000f000000010000000000000001000000000000000100000000000000010000"
    "000100000001000000010000000000000002000000000000000200000000000000010000000000000002000000010000"
    "000200000004000000000000000300000000000000020000000000000001000000000000000900000000000000040000"
    "000000000001000000000000000300000000000000090000000000000005000000000000000400000000000000020000"
    "000000000009000000000000000600000000000000030000000000000004000000000000000900000000000000020000"
    "0002000000020000000400000000000000070000000000000006000000000000000a0000000000000005000000000000"
    "00080000000000000005000000000000000a000000000000000700000000000000090000000000000008000000000000"
    "000a0000000000000006000000000000000a0000000000000007000000000000000a0000000000000008000000000000"
    "0002000000030000000200000004000000000000000b00000000000000010000000000000002000000000000000b0000"
    "00000000000c00000000000000050000000000000001000000000000000b000000000000000d00000000000000020000"
    "000000000006000000000000000b000000000000000e00000000000000060000000000000005000000000000000b0000"
    "000000000002000000040000000200000004000000000000000f0000000000000003000000000000000c000000000000"
    "000400000000000000100000000000000007000000000000000c00000000000000030000000000000011000000000000"
    "0004000000000000000c000000000000000800000000000000120000000000000008000000000000000c000000000000"
    "000700000000000000020000000500000002000000040000000000000013000000000000000200000000000000040000"
    "00000000000d000000000000001400000000000000060000000000000002000000000000000d00000000000000150000"
    "0000000000040000000000000008000000000000000d0000000000000016000000000000000800000000000000060000"
    "00000000000d000000000000000200000006000000020000000400000000000000170000000000000001000000000000"
    "000e000000000000000300000000000000180000000000000005000000000000000e0000000000000001000000000000"
    "00190000000000000003000000000000000e0000000000000007000000000000001a0000000000000007000000000000"
    "000e00000000000000050000000000000003000000010000000400000018000000000000001b000000000000000a0000"
    "00000000000b000000000000000c000000000000000d000000000000001c0000000000000009000000000000000c0000"
    "00000000000e000000000000000b000000000000001d000000000000000c000000000000000e000000000000000b0000"
    "00000000000a000000000000001e0000000000000009000000000000000c000000000000000b000000000000000d0000"
    "00000000001f000000000000000200000000000000090000000000000001000000000000000b00000000000000200000"
    "00000000000100000000000000090000000000000003000000000000000e0000000000000021000000000000000b0000"
    "00000000000e000000000000000100000000000000050000000000000022000000000000000400000000000000090000"
    "00000000000c000000000000000300000000000000230000000000000002000000000000000400000000000000090000"
    "00000000000d0000000000000024000000000000000c0000000000000003000000000000000e00000000000000070000"
    "0000000000250000000000000005000000000000000a000000000000000e000000000000000700000000000000260000"
    "000000000007000000000000000a000000000000000c00000000000000080000000000000027000000000000000b0000"
    "00000000000a000000000000000500000000000000060000000000000028000000000000000c00000000000000040000"
    "000000000008000000000000000d0000000000000029000000000000000d0000000000000008000000000000000a0000"
    "000000000006000000000000002a000000000000000d000000000000000b000000000000000200000000000000060000"
    "00000000002b000000000000000e00000000000000010000000000000009000000000000000b000000000000002c0000"
    "000000000009000000000000000c0000000000000003000000000000000e000000000000002d000000000000000b0000"
    "0000000000020000000000000009000000000000000d000000000000002e000000000000000c00000000000000090000"
    "000000000004000000000000000d000000000000002f0000000000000008000000000000000a000000000000000c0000"
    "00000000000d0000000000000030000000000000000e000000000000000b000000000000000a00000000000000050000"
    "000000000031000000000000000c000000000000000e000000000000000a000000000000000700000000000000320000"
    "00000000000d000000000000000a000000000000000b0000000000000006000000000000000a24456e64456c656d656e"
    "74730a";

std::string from_hex(const char* hex) {
  std::string out;
  for (const char* p = hex; p[0] && p[1]; p += 2) {
    auto nibble = [](char c) { return c <= '9' ? c - '0' : c - 'a' + 10; };
    out += static_cast<char>(nibble(p[0]) * 16 + nibble(p[1]));
  }
  return out;
}

/// A minimal valid ASCII file: 4 nodes, 1 tetrahedron in volume entity 1,
/// no $Entities (so the reference is the entity tag). Lines numbered.
std::string tiny_msh(const std::string& nodes_block = "1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n",
                     const std::string& element_line = "1 1 2 3 4\n") {
  return "$MeshFormat\n"    // 1
         "4.1 0 8\n"        // 2
         "$EndMeshFormat\n" // 3
         "$Nodes\n"         // 4
         "1 4 1 4\n"        // 5
         "3 1 0 4\n" +      // 6
         nodes_block +      // 7-14
         "$EndNodes\n"      // 15
         "$Elements\n"      // 16
         "1 1 1 1\n"        // 17
         "3 1 4 1\n" +      // 18
         element_line +     // 19
         "$EndElements\n";  // 20
}

Mesh_data rich_gmsh_mesh() {
  Mesh_data m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 12; ++i) {
    m.points.push_back({u(rng), u(rng) * 1e-9, u(rng) * 1e9});
    m.point_refs.push_back(0);
  }
  m.points[0] = {0.1, 1.0 / 3.0, -0.0};
  for (Index t = 0; t < 6; ++t) {
    m.tetrahedra.push_back({t, Index(t + 1), Index(t + 2), Index(t + 3)});
    m.tetrahedron_refs.push_back(t % 3 == 0 ? 5 : 2);  // interleaved: order must survive
  }
  for (Index t = 0; t < 5; ++t) {
    m.triangles.push_back({t, Index(t + 4), Index(t + 7)});
    m.triangle_refs.push_back(int(t % 2) * 10 + 1);
  }
  for (Index e = 0; e < 4; ++e) {
    m.edges.push_back({e, Index(11 - e)});
    m.edge_refs.push_back(int(e) + 100);
  }
  m.corners = {0, 11, 5};
  m.point_refs[0] = 3;
  m.point_refs[11] = 4;
  m.point_refs[5] = 3;
  return m;
}

void expect_same_as_gmsh_carries(const Mesh_data& a, const Mesh_data& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.points[i][k]), std::bit_cast<std::uint64_t>(b.points[i][k]));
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

// ---------------------------------------------------------------- reading ----

TEST_F(Gmsh_io, ReadsAsciiFileWrittenByGmsh) {
  Mesh_data m = io::read_gmsh(write_file("cube.msh", gmsh_ascii_cube));
  EXPECT_EQ(m.points.size(), 14u);
  EXPECT_EQ(m.tetrahedra.size(), 24u);
  EXPECT_EQ(m.triangles.size(), 24u);
  EXPECT_EQ(m.edges.size(), 1u);
  ASSERT_EQ(m.corners.size(), 1u);
  EXPECT_EQ(std::set<int>(m.tetrahedron_refs.begin(), m.tetrahedron_refs.end()), std::set<int>{7});
  EXPECT_EQ(std::count(m.triangle_refs.begin(), m.triangle_refs.end(), 11), 4);
  EXPECT_EQ(std::count(m.triangle_refs.begin(), m.triangle_refs.end(), 12), 20);
  EXPECT_EQ(m.edge_refs[0], 21);
  EXPECT_EQ(m.point_refs[m.corners[0]], 31);
  // Every triangle of patch 11 lies on z = 0.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.triangle_refs[t] == 11) {
      for (Index v : m.triangles[t]) EXPECT_EQ(m.points[v][2], 0.0);
    }
  }
}

TEST_F(Gmsh_io, ReadsBinaryFileWrittenByGmsh) {
  Mesh_data a = io::read_gmsh(write_file("cube_ascii.msh", gmsh_ascii_cube));
  Mesh_data b = io::read_gmsh(write_file("cube_binary.msh", from_hex(gmsh_binary_cube_hex)));
  expect_same_as_gmsh_carries(a, b);
  EXPECT_EQ(b.point_refs, a.point_refs);
}

TEST_F(Gmsh_io, SparseTagsBlocksParametricNodesAndSkippedParts) {
  std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Comments\nanything $Nodes here is ignored\n$EndComments\n"
      "$PhysicalNames\n1\n3 4 \"a volume with blanks\"\n$EndPhysicalNames\n"
      "$Entities\n0 0 1 1\n"
      "2 0 0 0 1 1 0 0 0\n"                 // surface 2, no physical tag
      "9 0 0 0 1 1 1 2 4 5 1 2\n"           // volume 9, physical tags 4 and 5, bounded by surface 2
      "$EndEntities\n"
      "$Nodes\n2 5 10 1000000000000\n"
      "2 2 1 2\n"                          // parametric block on surface 2: u v follow xyz
      "1000000000000\n10\n"
      "0 0 0 0.5 0.5\n1 0 0 0.25 0.75\n"
      "3 9 0 3\n30\n20\n40\n"
      "0 1 0\n0 0 1\n1 1 1\n"
      "$EndNodes\n"
      "$Elements\n3 4 1 4\n"
      "2 2 3 1\n1 10 30 20 40\n"            // a quadrangle: skipped
      "3 9 4 2\n2 1000000000000 10 30 20\n3 10 30 20 40\n"
      "2 2 2 1\n4 10 30 20\n"
      "$EndElements\n"
      "$NodeData\n1\n\"u\"\n1\n0.0\n3\n0\n1\n1\n10 1.0\n$EndNodeData\n";
  Mesh_data m = io::read_gmsh(write_file("sparse.msh", text));
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[1], (std::array<double, 3>{1, 0, 0}));  // node 10
  EXPECT_EQ(m.points[3], (std::array<double, 3>{0, 0, 1}));  // node 20
  ASSERT_EQ(m.tetrahedra.size(), 2u);
  EXPECT_EQ(m.tetrahedra[0], (std::array<Index, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m.tetrahedra[1], (std::array<Index, 4>{1, 2, 3, 4}));
  EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{4, 4}));  // first physical tag of volume 9
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangle_refs[0], 2);  // no physical tag: the entity tag
}

TEST_F(Gmsh_io, WithoutEntitiesTheReferenceIsTheEntityTag) {
  Mesh_data m = io::read_gmsh(write_file("tiny.msh", tiny_msh()));
  ASSERT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(m.tetrahedron_refs[0], 1);
  EXPECT_EQ(m.point_refs, (std::vector<int>{0, 0, 0, 0}));
}

// ------------------------------------------------------------- round trips ----

TEST_F(Gmsh_io, RoundTripAscii) {
  Mesh_data m = rich_gmsh_mesh();
  io::write_gmsh(path("rich.msh"), m, false);
  Mesh_data back = io::read_gmsh(path("rich.msh"));
  expect_same_as_gmsh_carries(m, back);
  // Not carried by Gmsh: references of vertices other than corners, ridges
  // and required entities.
  EXPECT_EQ(back.point_refs[1], 0);
  EXPECT_TRUE(back.ridges.empty());
  EXPECT_TRUE(back.required_triangles.empty());
}

TEST_F(Gmsh_io, RoundTripBinary) {
  Mesh_data m = rich_gmsh_mesh();
  io::write_gmsh(path("rich.msh"), m, true);
  std::vector<char> bytes = io::detail::read_file_bytes(path("rich.msh"));
  EXPECT_EQ(std::string(bytes.data(), 20), "$MeshFormat\n4.1 1 8\n");
  expect_same_as_gmsh_carries(m, io::read_gmsh(path("rich.msh")));
}

TEST_F(Gmsh_io, RoundTripOfTheGmshFile) {
  Mesh_data m = io::read_gmsh(write_file("cube.msh", gmsh_ascii_cube));
  for (bool binary : {false, true}) {
    io::write_gmsh(path("again.msh"), m, binary);
    Mesh_data back = io::read_gmsh(path("again.msh"));
    expect_same_as_gmsh_carries(m, back);
  }
}

TEST_F(Gmsh_io, WritesOneEntityPerReference) {
  Mesh_data m = rich_gmsh_mesh();
  io::write_gmsh(path("rich.msh"), m, false);
  std::vector<char> bytes = io::detail::read_file_bytes(path("rich.msh"));
  std::string text(bytes.begin(), bytes.end());
  // 3 corners, 4 edge refs, 2 triangle refs, 2 tetrahedron refs.
  EXPECT_HAS(text, "$Entities\n3 4 2 2 \n");
}

TEST_F(Gmsh_io, WritesEmptyMesh) {
  io::write_gmsh(path("empty.msh"), Mesh_data{}, false);
  Mesh_data back = io::read_gmsh(path("empty.msh"));
  EXPECT_TRUE(back.points.empty());
  EXPECT_TRUE(back.tetrahedra.empty());
}

// ---------------------------------------------------------------- bad input ----

TEST_F(Gmsh_io, RejectsOldVersion) {
  std::string p = write_file("old.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "old.msh:2: ");
  EXPECT_HAS(e, "unsupported MSH format version '2.2': expected 4.1");
}

TEST_F(Gmsh_io, RejectsNonGmshFile) {
  std::string p = write_file("bad.msh", "hello world\n");
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:1: ");
  EXPECT_HAS(e, "expected $MeshFormat at the start of a Gmsh .msh file, found 'hello'");
}

TEST_F(Gmsh_io, RejectsTruncatedNodes) {
  std::string p = write_file("cut.msh", tiny_msh().substr(0, 81));  // cut after "0 1" of node 3
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "cut.msh:13: ");
  EXPECT_HAS(e, "node block 1 of 1: expected the z coordinate of node 3 (a real number), found end of file");
}

TEST_F(Gmsh_io, RejectsUndefinedNodeTag) {
  std::string p = write_file("bad.msh", tiny_msh("1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "1 1 2 99 4\n"));
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:19: ");
  EXPECT_HAS(e, "element 1: node tag 99 is not defined in $Nodes");
}

TEST_F(Gmsh_io, RejectsMissingEndNodes) {
  std::string text = tiny_msh();
  text.erase(text.find("$EndNodes\n"), 10);
  std::string e = error_of([&] { io::read_gmsh(write_file("bad.msh", text)); });
  EXPECT_HAS(e, "bad.msh:15: ");
  EXPECT_HAS(e, "expected $EndNodes after the nodes, found '$Elements'");
}

TEST_F(Gmsh_io, RejectsNodeCountMismatch) {
  std::string text = tiny_msh();
  text.replace(text.find("1 4 1 4\n"), 8, "1 5 1 5\n");
  std::string e = error_of([&] { io::read_gmsh(write_file("bad.msh", text)); });
  EXPECT_HAS(e, "bad.msh:15: ");
  EXPECT_HAS(e, "the $Nodes header declares 5 nodes but its blocks hold 4");
}

TEST_F(Gmsh_io, RejectsNaNCoordinate) {
  std::string p = write_file("bad.msh", tiny_msh("1\n2\n3\n4\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n"));
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:12: ");
  EXPECT_HAS(e, "node 2: the y coordinate is not a finite number");
}

TEST_F(Gmsh_io, RejectsDuplicateNodeTag) {
  std::string p = write_file("bad.msh", tiny_msh("1\n2\n2\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"));
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:9: ");
  EXPECT_HAS(e, "node tag 2 is defined twice");
}

TEST_F(Gmsh_io, RejectsUnknownElementType) {
  std::string text = tiny_msh();
  text.replace(text.find("3 1 4 1\n"), 8, "3 1 200 1\n");
  std::string e = error_of([&] { io::read_gmsh(write_file("bad.msh", text)); });
  EXPECT_HAS(e, "bad.msh:18: ");
  EXPECT_HAS(e, "element block 1 of 1: unknown element type 200");
}

TEST_F(Gmsh_io, RejectsNonNumericElementData) {
  std::string p = write_file("bad.msh", tiny_msh("1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "1 1 2 three 4\n"));
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:19: ");
  EXPECT_HAS(e, "element 1 (type 4): expected 4 node tags, found 'three'");
}

TEST_F(Gmsh_io, RejectsElementsBeforeNodes) {
  std::string p = write_file("bad.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Elements\n0 0 0 0\n$EndElements\n");
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:4: ");
  EXPECT_HAS(e, "expected $Nodes before $Elements");
}

TEST_F(Gmsh_io, RejectsMissingElements) {
  std::string text = tiny_msh();
  text.erase(text.find("$Elements"));
  std::string e = error_of([&] { io::read_gmsh(write_file("bad.msh", text)); });
  EXPECT_HAS(e, "bad.msh:16: ");
  EXPECT_HAS(e, "expected an $Elements section, found end of file");
}

TEST_F(Gmsh_io, RejectsUnclosedUnknownSection) {
  std::string p = write_file("bad.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Comments\nno end\n");
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:4: ");
  EXPECT_HAS(e, "expected $EndComments to close $Comments, found end of file");
}

TEST_F(Gmsh_io, RejectsSecondOrderOnlyMesh) {
  std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 10 1 10\n3 1 0 10\n"
      "1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 0 0\n0.5 0.5 0\n0 0.5 0\n0 0 0.5\n0.5 0 0.5\n0 0.5 0.5\n"
      "$EndNodes\n$Elements\n1 1 1 1\n3 1 11 1\n1 1 2 3 4 5 6 7 8 9 10\n$EndElements\n";
  std::string e = error_of([&] { io::read_gmsh(write_file("p2.msh", text)); });
  EXPECT_HAS(e, "p2.msh:");
  EXPECT_HAS(e, "1 volume elements (type 11) but no linear tetrahedra: expected element type 4");
}

TEST_F(Gmsh_io, RejectsTruncatedBinary) {
  io::write_gmsh(path("whole.msh"), rich_gmsh_mesh(), true);
  std::vector<char> bytes = io::detail::read_file_bytes(path("whole.msh"));
  std::string text(bytes.begin(), bytes.end());
  std::size_t cut = text.find("$Elements\n") + 10 + 40;  // inside the first element block
  std::string e = error_of([&] { io::read_gmsh(write_file("cut.msh", text.substr(0, cut))); });
  EXPECT_HAS(e, "cut.msh: byte ");
  EXPECT_HAS(e, "found end of file");
  EXPECT_HAS(e, "expected");
}

TEST_F(Gmsh_io, RejectsBadByteOrderMark) {
  std::string text = "$MeshFormat\n4.1 1 8\n";
  std::int32_t two = 2;
  text.append(reinterpret_cast<const char*>(&two), 4);
  text += "\n$EndMeshFormat\n";
  std::string e = error_of([&] { io::read_gmsh(write_file("bad.msh", text)); });
  EXPECT_HAS(e, "bad.msh: byte 20: ");
  EXPECT_HAS(e, "expected the binary integer 1 (byte order mark) after the format line, found 2");
}

TEST_F(Gmsh_io, RejectsBinaryDataSizeOtherThanEight) {
  std::string p = write_file("bad.msh", "$MeshFormat\n4.1 1 4\n");
  std::string e = error_of([&] { io::read_gmsh(p); });
  EXPECT_HAS(e, "bad.msh:2: ");
  EXPECT_HAS(e, "binary MSH with data size 4: expected 8");
}

TEST_F(Gmsh_io, PhysicalNamesArePatchAndSubdomainNames) {
  const std::string p = path("cube.msh");
  std::ofstream(p) << gmsh_ascii_cube;
  Mesh_data m = io::read_gmsh(p);
  EXPECT_EQ(m.patch_names, (std::map<int, std::string>{{11, "bottom"}, {12, "others"}}));
  EXPECT_EQ(m.subdomain_names, (std::map<int, std::string>{{7, "fluid"}}));
  m.patch_names[99] = "unused";    // no triangle has it: not written
  m.patch_names[12] = "a \"quote";  // cannot be written in quotes: left out
  io::write_gmsh(path("out.msh"), m);
  const Mesh_data r = io::read_gmsh(path("out.msh"));
  EXPECT_EQ(r.patch_names, (std::map<int, std::string>{{11, "bottom"}}));
  EXPECT_EQ(r.subdomain_names, (std::map<int, std::string>{{7, "fluid"}}));
  EXPECT_EQ(r.triangle_refs, m.triangle_refs);
}
