// Tests of io/cgns.h: CGNS meshes through the CGNS library, named boundary
// conditions and families, files written by the library directly (other
// layouts: MIXED sections, BCs on vertices, no BCs), bad input, and meshio
// reading what we write.
#include <Anisotropic_remeshing_3/io/cgns.h>
#include <Anisotropic_remeshing_3/io/read_write.h>

#include <gtest/gtest.h>

#include "meshio_helper.h"
#include "test_files.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Cgns_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;

Mesh_data cgns_two_tets() {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1.0 / 3.0}};
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tetrahedron_refs = {0, 0};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 4, 3}, {2, 3, 4}, {1, 2, 4}};
  m.triangle_refs = {1, 1, 2, 2, 7, 7};
  m.patch_names = {{1, "wall"}, {2, "farfield"}};
  return m;
}

/// Writes a CGNS file with the library directly: one base of the given
/// dimension, `zones` unstructured zones of the 5 points above, and what
/// `body(fn, base, zone)` adds to the first zone.
void write_raw(const std::string& path, const std::function<void(int, int, int)>& body, int cell_dim = 3, int zones = 1,
               double nan_at = 0) {
  int fn = 0, base = 0, zone = 0, c = 0;
  ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
  ASSERT_EQ(cg_base_write(fn, "B", cell_dim, 3, &base), CG_OK);
  for (int z = 1; z <= zones; ++z) {
    cgsize_t size[3] = {5, 2, 0};
    ASSERT_EQ(cg_zone_write(fn, base, ("Z" + std::to_string(z)).c_str(), size, CGNS_ENUMV(Unstructured), &zone), CG_OK);
    const Mesh_data m = cgns_two_tets();
    static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int k = 0; k < 3; ++k) {
      std::vector<double> x;
      for (const auto& p : m.points) x.push_back(p[k]);
      if (nan_at != 0 && k == 1) x[1] = std::numeric_limits<double>::quiet_NaN();
      ASSERT_EQ(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), names[k], x.data(), &c), CG_OK);
    }
    if (z == 1) body(fn, base, zone);
  }
  ASSERT_EQ(cg_close(fn), CG_OK);
}

void section(int fn, int base, int zone, const char* name, CGNS_ENUMT(ElementType_t) type, cgsize_t start, cgsize_t end,
             const std::vector<cgsize_t>& nodes) {
  int s = 0;
  ASSERT_EQ(cg_section_write(fn, base, zone, name, type, start, end, 0, nodes.data(), &s), CG_OK) << cg_get_error();
}

}  // namespace

TEST_F(Cgns_io, RoundTripKeepsPatchNames) {
  const Mesh_data m = cgns_two_tets();
  io::write_mesh(path("a.cgns"), m);
  EXPECT_EQ(files(), (std::set<std::string>{"a.cgns"}));
  const Mesh_data r = io::read_mesh(path("a.cgns"));
  EXPECT_EQ(r.points, m.points);
  EXPECT_EQ(r.tetrahedra, m.tetrahedra);
  EXPECT_EQ(r.tetrahedron_refs, m.tetrahedron_refs);
  EXPECT_EQ(r.triangles, m.triangles);  // already grouped by patch
  EXPECT_EQ(r.triangle_refs, m.triangle_refs);
  EXPECT_EQ(r.patch_names, m.patch_names);
  EXPECT_TRUE(r.subdomain_names.empty());
}

TEST_F(Cgns_io, SubdomainsAreSections) {
  Mesh_data m = cgns_two_tets();
  m.tetrahedron_refs = {3, 5};
  m.subdomain_names = {{5, "solid"}};
  io::write_cgns(path("a.cgns"), m);
  const Mesh_data r = io::read_cgns(path("a.cgns"));
  // CGNS names sections: an unnamed subdomain keeps its number, a named one
  // gets the first free id (patch_names.h).
  EXPECT_EQ(r.tetrahedron_refs, (std::vector<int>{3, 1}));
  EXPECT_EQ(r.subdomain_names, (std::map<int, std::string>{{1, "solid"}}));
}

TEST_F(Cgns_io, OtherLayouts) {
  // A MIXED section, a BC on vertices (the bottom: vertices 1 2 3), no family.
  write_raw(path("mixed.cgns"), [](int fn, int base, int zone) {
    const std::vector<cgsize_t> mixed = {CGNS_ENUMV(TETRA_4), 1, 2, 3, 4, CGNS_ENUMV(TETRA_4), 2, 3, 4, 5,
                                         CGNS_ENUMV(TRI_3),   1, 3, 2, CGNS_ENUMV(TRI_3),   1, 2, 4};
    const std::vector<cgsize_t> offsets = {0, 5, 10, 14, 18};
    int s = 0;
    ASSERT_EQ(cg_poly_section_write(fn, base, zone, "all", CGNS_ENUMV(MIXED), 1, 4, 0, mixed.data(), offsets.data(), &s),
              CG_OK)
        << cg_get_error();
    const cgsize_t bottom[3] = {1, 2, 3};
    int bc = 0;
    ASSERT_EQ(cg_boco_write(fn, base, zone, "bottom", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList), 3, bottom, &bc), CG_OK);
  });
  Mesh_data r = io::read_cgns(path("mixed.cgns"));
  EXPECT_EQ(r.tetrahedra.size(), 2u);
  EXPECT_EQ(r.triangles, (std::vector<std::array<Index, 3>>{{0, 2, 1}, {0, 1, 3}}));
  EXPECT_EQ(r.triangle_refs, (std::vector<int>{1, 0}));
  EXPECT_EQ(r.patch_names, (std::map<int, std::string>{{1, "bottom"}}));
  EXPECT_EQ(r.subdomain_names, (std::map<int, std::string>{{1, "all"}}));
  // No BC: each triangle section is a patch, named after it; an ElementList BC.
  write_raw(path("sections.cgns"), [](int fn, int base, int zone) {
    section(fn, base, zone, "GridElements", CGNS_ENUMV(TETRA_4), 1, 2, {1, 2, 3, 4, 2, 3, 4, 5});
    section(fn, base, zone, "4", CGNS_ENUMV(TRI_3), 3, 3, {1, 3, 2});
    section(fn, base, zone, "top", CGNS_ENUMV(TRI_3), 4, 5, {1, 2, 4, 2, 5, 4});
    section(fn, base, zone, "points", CGNS_ENUMV(NODE), 6, 6, {1});
  });
  r = io::read_cgns(path("sections.cgns"));
  EXPECT_EQ(r.tetrahedron_refs, (std::vector<int>{0, 0}));
  EXPECT_EQ(r.triangle_refs, (std::vector<int>{4, 1, 1}));
  EXPECT_EQ(r.patch_names, (std::map<int, std::string>{{1, "top"}}));
}

TEST_F(Cgns_io, BadInput) {
  EXPECT_HAS(error_of([&] { io::read_mesh(path("none.cgns")); }), "none.cgns: cannot open: No such file");
  write_file("text.cgns", "not a CGNS file\n");
  EXPECT_HAS(error_of([&] { io::read_mesh(path("text.cgns")); }), "text.cgns: cannot read as CGNS: not a CGNS file");
  auto tets = [](int fn, int base, int zone) {
    section(fn, base, zone, "GridElements", CGNS_ENUMV(TETRA_4), 1, 2, {1, 2, 3, 4, 2, 3, 4, 5});
  };
  write_raw(path("two-zones.cgns"), tets, 3, 2);
  EXPECT_HAS(error_of([&] { io::read_cgns(path("two-zones.cgns")); }), "two-zones.cgns: base 'B': 2 zones: expected one");
  write_raw(path("surface.cgns"), tets, 2);
  EXPECT_HAS(error_of([&] { io::read_cgns(path("surface.cgns")); }),
             "surface.cgns: base 'B': cell dimension 2, physical dimension 3: expected 3 and 3");
  write_raw(path("nan.cgns"), tets, 3, 1, 1);
  EXPECT_HAS(error_of([&] { io::read_cgns(path("nan.cgns")); }),
             "nan.cgns: zone 'Z1': vertex 2: CoordinateY is not a finite number");
  write_raw(path("prism.cgns"), [](int fn, int base, int zone) {
    section(fn, base, zone, "prisms", CGNS_ENUMV(PENTA_6), 1, 1, {1, 2, 3, 4, 5, 1});
  });
  EXPECT_HAS(error_of([&] { io::read_cgns(path("prism.cgns")); }),
             "prism.cgns: zone 'Z1', section 'prisms', element 1: element type PENTA_6 is not supported: expected TETRA_4");
  write_raw(path("index.cgns"), [](int fn, int base, int zone) {
    section(fn, base, zone, "GridElements", CGNS_ENUMV(TETRA_4), 1, 2, {1, 2, 3, 4, 2, 3, 4, 9});
  });
  EXPECT_HAS(error_of([&] { io::read_cgns(path("index.cgns")); }),
             "index.cgns: zone 'Z1', section 'GridElements', element 2: vertex 9 is out of range: expected 1 to 5");
}

TEST_F(Cgns_io, WriteRefusesBadNamesAndLeavesNothing) {
  Mesh_data m = cgns_two_tets();
  m.patch_names[1] = std::string(33, 'x');
  EXPECT_HAS(error_of([&] { io::write_cgns(path("x.cgns"), m); }),
             "x.cgns: cannot write the mesh: the name of patch 1 ('xxxxxxxxx");
  m = cgns_two_tets();
  m.tetrahedra[0][0] = 7;
  EXPECT_HAS(error_of([&] { io::write_cgns(path("x.cgns"), m); }), "x.cgns: cannot write the mesh: tetrahedron 1");
  EXPECT_TRUE(files().empty());
}

TEST_F(Cgns_io, UnnamedPatchAndSubdomainOfOneIdGetUniqueSectionNames) {
  // Subdomain 1 and patch 1, both unnamed, would both be section "1" of the
  // zone (the CGNS library: "Duplicate child name"): the triangle section is
  // renamed, its BC and Family keep the patch's name, so everything reads back.
  Mesh_data m = cgns_two_tets();
  m.tetrahedron_refs = {1, 1};
  m.triangle_refs = {1, 1, 2, 2, 1, 2};
  m.patch_names.clear();
  io::write_cgns(path("a.cgns"), m);
  const Mesh_data r = io::read_cgns(path("a.cgns"));
  EXPECT_EQ(r.points, m.points);
  EXPECT_EQ(r.tetrahedra, m.tetrahedra);
  EXPECT_EQ(r.tetrahedron_refs, m.tetrahedron_refs);
  EXPECT_EQ(r.triangle_refs, (std::vector<int>{1, 1, 1, 2, 2, 2}));  // grouped by patch
  EXPECT_TRUE(r.patch_names.empty());
  EXPECT_TRUE(r.subdomain_names.empty());
  // Two subdomains 1 and 2 and patches 1, 2, 3: "1_faces", "2_faces", "3".
  m.tetrahedron_refs = {1, 2};
  m.triangle_refs = {1, 1, 2, 2, 3, 3};
  io::write_cgns(path("b.cgns"), m);
  const Mesh_data b = io::read_cgns(path("b.cgns"));
  EXPECT_EQ(b.tetrahedron_refs, m.tetrahedron_refs);
  EXPECT_EQ(b.triangle_refs, m.triangle_refs);
  // A named patch whose name a subdomain has: the same.
  m.patch_names = {{3, "fluid"}};
  m.subdomain_names = {{2, "fluid"}};
  io::write_cgns(path("c.cgns"), m);
  const Mesh_data c = io::read_cgns(path("c.cgns"));
  EXPECT_EQ(c.patch_names.size(), 1u);
  EXPECT_EQ(c.patch_names.begin()->second, "fluid");
  EXPECT_EQ(c.subdomain_names.begin()->second, "fluid");
  // A subdomain named as a node CGNS puts in the zone is refused, nothing written.
  m.subdomain_names = {{2, "ZoneBC"}};
  EXPECT_HAS(error_of([&] { io::write_cgns(path("d.cgns"), m); }),
             "d.cgns: cannot write the mesh: the name of subdomain 2 ('ZoneBC') is a name CGNS gives another child");
  EXPECT_FALSE(fs::exists(path("d.cgns")));
  // The tree as an independent HDF5 reader (h5py, which meshio reads CGNS
  // with) sees it: unique children, the BCs and families under the patch
  // names. meshio 5.0 itself reads only a tetrahedra section named
  // "GridElements" (subdomain 0), so it cannot read a mesh of subdomain 1 at
  // all; MeshioReadsWhatWeWrite checks it on subdomain 0.
  if (!ar3_test::meshio_available()) {
    std::cout << "meshio (and its h5py) cannot be imported by /usr/bin/python3: the h5py check of a.cgns is skipped\n";
    return;
  }
  int status = 0;
  const std::string out = ar3_test::run_python(dir_, R"PY(
import h5py
f = h5py.File("a.cgns", "r")
zone = f["Base"]["Zone1"]
children = sorted(k for k in zone.keys() if not k.startswith(" "))
bcs = sorted(k for k in zone["ZoneBC"].keys() if not k.startswith(" "))
families = sorted(k for k in f["Base"].keys() if not k.startswith(" ") and k != "Zone1")
print("children", children, "bcs", bcs, "families", families)
)PY",
                                               status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_HAS(out, "children ['1', '1_faces', '2', 'GridCoordinates', 'ZoneBC', 'ZoneType'] bcs ['1', '2'] families ['1', '2']");
}

TEST_F(Cgns_io, MeshioReadsWhatWeWrite) {
  AR3_SKIP_WITHOUT_MESHIO();
  io::write_cgns(path("ours.cgns"), cgns_two_tets());
  int status = 0;
  const std::string out = ar3_test::run_python(dir_, R"PY(
import meshio, numpy as np
m = meshio.read("ours.cgns")
print("ours", len(m.points), len(m.cells_dict["tetra"]), m.cells_dict["tetra"][1].tolist(), m.points[4].tolist())
points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
meshio.write("theirs.cgns", meshio.Mesh(points, [("tetra", np.array([[0, 1, 2, 3]]))]))
)PY",
                                               status);
  ASSERT_EQ(status, 0) << out;
  // meshio's CGNS reader takes the points and the tetrahedra of "GridElements" only.
  EXPECT_HAS(out, "ours 5 2 [1, 2, 3, 4] [1.0, 1.0, 0.3333333333333333]");
  // meshio writes a bare HDF5 tree without the CGNS library's metadata: the
  // library refuses it, and so, clearly, does ar3.
  const std::string e = error_of([&] { io::read_cgns(path("theirs.cgns")); });
  EXPECT_HAS(e, "theirs.cgns: cannot read as CGNS: not a CGNS file");
}

TEST_F(Cgns_io, FlowSolutionVertexFields) {
  const Mesh_data m = cgns_two_tets();
  Solution_data s;
  s.vertex_count = 5;
  s.fields = {{"Density", Field_kind::scalar, {1, 2, 3, 4, 5}},
              {"Velocity", Field_kind::vector, {}},
              {"", Field_kind::symmetric_tensor, {}}};
  for (int v = 0; v < 5; ++v) {
    for (int k = 0; k < 3; ++k) s.fields[1].values.push_back(10 * v + k);
    for (int k = 0; k < 6; ++k) s.fields[2].values.push_back(100 * v + k);
  }
  io::write_cgns(path("s.cgns"), m, s);
  EXPECT_EQ(io::read_cgns(path("s.cgns")).points, m.points);
  const Solution_data r = io::read_solution(path("s.cgns"));
  EXPECT_EQ(r.vertex_count, 5u);
  ASSERT_EQ(r.fields.size(), 1u + 3 + 6);
  EXPECT_EQ(r.fields[0].name, "Density");
  EXPECT_EQ(r.fields[0].values, s.fields[0].values);
  EXPECT_EQ(r.fields[2].name, "VelocityY");
  EXPECT_EQ(r.fields[2].values, (std::vector<double>{1, 11, 21, 31, 41}));
  EXPECT_EQ(r.fields[9].name, "Field3ZZ");
  EXPECT_EQ(r.fields[9].values, (std::vector<double>{5, 105, 205, 305, 405}));
  s.fields[0].values.pop_back();
  EXPECT_HAS(error_of([&] { io::write_cgns(path("bad.cgns"), m, s); }),
             "bad.cgns: cannot write the solution: field 'Density' has 4 values, expected 5");
  EXPECT_FALSE(fs::exists(path("bad.cgns")));
  io::write_cgns(path("none.cgns"), m);
  EXPECT_HAS(error_of([&] { io::read_solution(path("none.cgns")); }), "none.cgns: no FlowSolution field at Vertex");
}

TEST_F(Cgns_io, MeshWithSolutionKeepsNamesAndFields) {
  // What `ar3 interpolate OLD.cgns OLD.cgns NEW.cgns -o OUT.cgns` writes:
  // the new mesh, its patch names, and the fields as FlowSolution.
  Mesh_data m = cgns_two_tets();
  m.patch_names[7] = "symmetry";
  Solution_data s;
  s.vertex_count = m.points.size();
  s.fields = {{"Pressure", Field_kind::scalar, {}}};
  for (std::size_t v = 0; v < m.points.size(); ++v) s.fields[0].values.push_back(0.5 * double(v));
  io::write_mesh_with_solution(path("out.cgns"), m, s);
  const Mesh_data r = io::read_mesh(path("out.cgns"));
  EXPECT_EQ(r.points, m.points);
  ASSERT_EQ(r.triangle_refs.size(), m.triangle_refs.size());
  for (std::size_t t = 0; t < m.triangle_refs.size(); ++t)  // named patches: ids by the name rule, same names
    EXPECT_EQ(r.patch_names.at(r.triangle_refs[t]), m.patch_names.at(m.triangle_refs[t])) << t;
  const Solution_data f = io::read_solution(path("out.cgns"));
  ASSERT_EQ(f.fields.size(), 1u);
  EXPECT_EQ(f.fields[0].name, "Pressure");
  EXPECT_EQ(f.fields[0].values, s.fields[0].values);
  EXPECT_HAS(error_of([&] { io::write_mesh_with_solution(path("out.sol"), m, s); }), "out.sol");
  EXPECT_FALSE(fs::exists(path("out.sol")));
}
