// Anisotropic_remeshing_3 — CGNS meshes (.cgns), through the CGNS library
// (Debian's libcgns-dev, HDF5 files). Optional: only compiled where the
// library is (CMake option AR3_WITH_CGNS, which defines AR3_HAVE_CGNS and
// links the target ar3_cgns); read_write.h dispatches .cgns here then, and
// says otherwise that the program was built without CGNS.
//
// Reading: the first base (cell dimension 3), its one unstructured zone
// (several zones are refused: they would need their interfaces merged); the
// coordinates (as doubles); the element sections of type TETRA_4 (each
// section a subdomain, its id from its name by the rule of patch_names.h; a
// single section named "GridElements", as meshio writes, is subdomain 0),
// TRI_3 (boundary triangles), BAR_2 (edges), MIXED sections of those, NODE
// sections (skipped). Other element types (prisms, pyramids, hexahedra,
// quadrilaterals, higher order) are refused with a message: Mesh_data holds
// none of them. Patches: every BC of the ZoneBC is a patch, named by its
// FamilyName when it has one, else by its own name; a BC on faces
// (ElementList/ElementRange, or PointList/PointRange at FaceCenter) gives
// its patch to those triangles, a BC on vertices to the triangles whose 3
// vertices it holds. Without any BC, each triangle section is a patch named
// after the section. Triangles no BC names get patch 0.
//
// Writing: base "Base", zone "Zone1" (the names meshio's reader looks for),
// GridCoordinates in doubles, one TETRA_4 section per subdomain ("GridElements"
// when there is one subdomain, else the subdomain's name or number), one TRI_3
// section per patch named after the patch, and per patch a BC (ElementRange of
// that section, GridLocation FaceCenter, BCType FamilySpecified) with the same
// FamilyName and a Family of that name in the base. Written through a
// temporary file renamed on success.
//
// Solution fields: read_cgns_solution() reads the FlowSolution nodes at
// Vertex of that zone, every field as a scalar field (read_solution() does it
// for .cgns, so `ar3 metric case.cgns case.cgns ...` works); write_cgns() with
// a Solution_data writes them in one FlowSolution at Vertex (a vector field
// NAME as NAMEX NAMEY NAMEZ, a tensor as NAMEXX NAMEXY NAMEYY NAMEXZ NAMEYZ
// NAMEZZ, the Medit order). Not read nor written: rind, grid connectivity,
// cell-centered solutions.
#ifndef ANISOTROPIC_REMESHING_3_IO_CGNS_H
#define ANISOTROPIC_REMESHING_3_IO_CGNS_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/io/patch_names.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

namespace Anisotropic_remeshing_3::io {
namespace detail {

/// Closes a CGNS file on every path out.
class Cgns_file {
 public:
  Cgns_file(const std::string& path, int mode, const std::string& what) : path_(path) {
    // Asked first: cg_open() of libcgns 3.4 leaks on files it refuses (meshio's bare HDF5 trees).
    int file_type = 0;
    if (mode == CG_MODE_READ && cg_is_cgns(path.c_str(), &file_type) != CG_OK)
      throw Error(path + ": cannot read as CGNS: not a CGNS file (the CGNS library finds no CGNS tree in it; "
                         "meshio's CGNS files lack the library's nodes)");
    if (cg_open(path.c_str(), mode, &fn_) != CG_OK) {
      fn_ = -1;
      throw Error(path + ": cannot " + what + " as CGNS: " + cg_get_error());
    }
  }
  Cgns_file(const Cgns_file&) = delete;
  Cgns_file& operator=(const Cgns_file&) = delete;
  ~Cgns_file() {
    if (fn_ >= 0) cg_close(fn_);
  }
  int id() const { return fn_; }
  /// Closes, throwing if the library fails to (writing: the file is then incomplete).
  void close() {
    const int fn = fn_;
    fn_ = -1;
    if (cg_close(fn) != CG_OK) throw Error(path_ + ": cannot finish the CGNS file: " + cg_get_error());
  }
  /// Throws unless `status` is CG_OK, naming the file and the call.
  void check(int status, const std::string& call) const {
    if (status != CG_OK) throw Error(path_ + ": CGNS " + call + ": " + cg_get_error());
  }

 private:
  std::string path_;
  int fn_ = -1;
};

inline std::string cgns_type_name(CGNS_ENUMT(ElementType_t) t) {
  const char* name = cg_ElementTypeName(t);
  return name ? name : "unknown";
}

struct Cgns_reader {
  std::string path;
  Cgns_file file;
  Mesh_data m;
  std::int64_t vertices = 0;
  // element id (1-based, as CGNS numbers them) -> triangle index
  std::map<cgsize_t, std::size_t> triangle_of_element;
  std::vector<std::pair<cgsize_t, cgsize_t>> triangle_ranges;  // [start, end] of TRI_3 sections
  std::vector<std::string> triangle_section_names;
  std::vector<std::size_t> triangle_section_of;  // per triangle

  explicit Cgns_reader(const std::string& p) : path(p), file(p, CG_MODE_READ, "read") {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(path + ": " + what); }

  Index vertex(cgsize_t v, const std::string& where) const {
    if (v < 1 || v > vertices)
      fail(where + ": vertex " + std::to_string(v) + " is out of range: expected 1 to " + std::to_string(vertices));
    return static_cast<Index>(v - 1);
  }

  void add_element(CGNS_ENUMT(ElementType_t) type, const cgsize_t* nodes, cgsize_t id, std::size_t tet_section,
                   std::size_t tri_section, const std::string& where) {
    const std::string element = where + ", element " + std::to_string(id);
    switch (type) {
      case CGNS_ENUMV(TETRA_4): {
        std::array<Index, 4> t;
        for (int k = 0; k < 4; ++k) t[k] = vertex(nodes[k], element);
        m.tetrahedra.push_back(t);
        m.tetrahedron_refs.push_back(static_cast<int>(tet_section));  // a section index, mapped to an id later
        break;
      }
      case CGNS_ENUMV(TRI_3): {
        std::array<Index, 3> t;
        for (int k = 0; k < 3; ++k) t[k] = vertex(nodes[k], element);
        triangle_of_element[id] = m.triangles.size();
        m.triangles.push_back(t);
        triangle_section_of.push_back(tri_section);
        break;
      }
      case CGNS_ENUMV(BAR_2):
        m.edges.push_back({vertex(nodes[0], element), vertex(nodes[1], element)});
        m.edge_refs.push_back(0);
        break;
      case CGNS_ENUMV(NODE):
        break;
      default:
        fail(element + ": element type " + cgns_type_name(type) +
             " is not supported: expected TETRA_4, TRI_3, BAR_2 or NODE (Mesh_data holds tetrahedra, triangles and edges only)");
    }
  }

  Mesh_data read() {
    const int fn = file.id();
    int bases = 0;
    file.check(cg_nbases(fn, &bases), "cg_nbases");
    if (bases < 1) fail("the file has no CGNSBase: expected one");
    char name[33] = {};
    int cell_dim = 0, phys_dim = 0;
    file.check(cg_base_read(fn, 1, name, &cell_dim, &phys_dim), "cg_base_read");
    const std::string base = "base '" + std::string(name) + "'";
    if (cell_dim != 3 || phys_dim != 3)
      fail(base + ": cell dimension " + std::to_string(cell_dim) + ", physical dimension " + std::to_string(phys_dim) +
           ": expected 3 and 3 (a volume mesh)");
    int zones = 0;
    file.check(cg_nzones(fn, 1, &zones), "cg_nzones");
    if (zones != 1)
      fail(base + ": " + std::to_string(zones) + " zones: expected one (merge the zones first)");
    CGNS_ENUMT(ZoneType_t) zone_type;
    file.check(cg_zone_type(fn, 1, 1, &zone_type), "cg_zone_type");
    cgsize_t size[3] = {};
    file.check(cg_zone_read(fn, 1, 1, name, size), "cg_zone_read");
    const std::string zone = "zone '" + std::string(name) + "'";
    if (zone_type != CGNS_ENUMV(Unstructured)) fail(zone + ": a structured zone: expected an unstructured one");
    vertices = size[0];
    if (vertices < 0 || std::uint64_t(vertices) >= invalid_index)
      fail(zone + ": " + std::to_string(vertices) + " vertices: expected 0 to 2^32 - 2");
    read_coordinates(zone);
    read_sections(zone);
    read_patches(zone);
    m.point_refs.assign(m.points.size(), 0);
    return std::move(m);
  }

  void read_coordinates(const std::string& zone) {
    const int fn = file.id();
    m.points.resize(static_cast<std::size_t>(vertices));
    if (vertices == 0) return;
    std::vector<double> x(static_cast<std::size_t>(vertices));
    const cgsize_t lo = 1, hi = vertices;
    static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int k = 0; k < 3; ++k) {
      if (cg_coord_read(fn, 1, 1, names[k], CGNS_ENUMV(RealDouble), &lo, &hi, x.data()) != CG_OK)
        fail(zone + ": cannot read " + names[k] + ": " + cg_get_error() + " (expected Cartesian coordinates)");
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i]))
          fail(zone + ": vertex " + std::to_string(i + 1) + ": " + names[k] + " is not a finite number (expected a finite real)");
        m.points[i][k] = x[i];
      }
    }
  }

  void read_sections(const std::string& zone) {
    const int fn = file.id();
    int sections = 0;
    file.check(cg_nsections(fn, 1, 1, &sections), "cg_nsections");
    std::vector<std::string> tet_sections;
    for (int s = 1; s <= sections; ++s) {
      char name[33] = {};
      CGNS_ENUMT(ElementType_t) type;
      cgsize_t start = 0, end = 0;
      int boundary = 0, parent = 0;
      file.check(cg_section_read(fn, 1, 1, s, name, &type, &start, &end, &boundary, &parent), "cg_section_read");
      const std::string where = zone + ", section '" + std::string(name) + "'";
      if (end < start) fail(where + ": element range " + std::to_string(start) + " to " + std::to_string(end) + ": expected start <= end");
      cgsize_t data_size = 0;
      file.check(cg_ElementDataSize(fn, 1, 1, s, &data_size), "cg_ElementDataSize");
      std::vector<cgsize_t> data(static_cast<std::size_t>(data_size));
      if (type == CGNS_ENUMV(MIXED)) {
        std::vector<cgsize_t> offsets(static_cast<std::size_t>(end - start + 2));
        file.check(cg_poly_elements_read(fn, 1, 1, s, data.data(), offsets.data(), nullptr), "cg_poly_elements_read");
      } else {
        file.check(cg_elements_read(fn, 1, 1, s, data.data(), nullptr), "cg_elements_read");
      }
      const std::size_t tet_section = tet_sections.size();
      const std::size_t tri_section = triangle_section_names.size();
      bool has_tets = false, has_tris = false;
      std::size_t at = 0;
      for (cgsize_t id = start; id <= end; ++id) {
        CGNS_ENUMT(ElementType_t) t = type;
        if (type == CGNS_ENUMV(MIXED)) {
          if (at >= data.size()) fail(where + ": the MIXED data ends before element " + std::to_string(id));
          t = static_cast<CGNS_ENUMT(ElementType_t)>(data[at++]);
        }
        int nodes = 0;
        if (cg_npe(t, &nodes) != CG_OK || nodes <= 0)
          fail(where + ", element " + std::to_string(id) + ": element type " + cgns_type_name(t) +
               " is not supported: expected TETRA_4, TRI_3, BAR_2 or NODE");
        if (at + std::size_t(nodes) > data.size())
          fail(where + ": the element data ends inside element " + std::to_string(id));
        add_element(t, data.data() + at, id, tet_section, tri_section, where);
        has_tets |= t == CGNS_ENUMV(TETRA_4);
        has_tris |= t == CGNS_ENUMV(TRI_3);
        at += std::size_t(nodes);
      }
      if (has_tets) tet_sections.push_back(name);
      if (has_tris) triangle_section_names.push_back(name);
    }
    // Subdomain ids from the section names.
    std::vector<int> ids;
    if (tet_sections.size() == 1 && tet_sections[0] == "GridElements") {
      ids = {0};
    } else {
      ids = ids_of_patch_names(tet_sections, m.subdomain_names);
    }
    for (int& r : m.tetrahedron_refs) r = ids[static_cast<std::size_t>(r)];
  }

  void read_patches(const std::string& zone) {
    const int fn = file.id();
    int bcs = 0;
    file.check(cg_nbocos(fn, 1, 1, &bcs), "cg_nbocos");
    m.triangle_refs.assign(m.triangles.size(), 0);
    if (bcs == 0) {
      std::vector<int> ids = ids_of_patch_names(triangle_section_names, m.patch_names);
      for (std::size_t t = 0; t < m.triangles.size(); ++t) m.triangle_refs[t] = ids[triangle_section_of[t]];
      return;
    }
    std::vector<std::string> names;
    std::vector<std::vector<cgsize_t>> points;
    std::vector<bool> on_faces;
    for (int bc = 1; bc <= bcs; ++bc) {
      char name[33] = {};
      CGNS_ENUMT(BCType_t) type;
      CGNS_ENUMT(PointSetType_t) set;
      cgsize_t count = 0, normal_size = 0;
      int normal_index[3], datasets = 0;
      CGNS_ENUMT(DataType_t) normal_type;
      file.check(cg_boco_info(fn, 1, 1, bc, name, &type, &set, &count, normal_index, &normal_size, &normal_type, &datasets),
                 "cg_boco_info");
      CGNS_ENUMT(GridLocation_t) location = CGNS_ENUMV(Vertex);
      file.check(cg_boco_gridlocation_read(fn, 1, 1, bc, &location), "cg_boco_gridlocation_read");
      const std::string where = zone + ", BC '" + std::string(name) + "'";
      if (count < 0 || std::uint64_t(count) > 4 * std::uint64_t(m.triangles.size() + m.points.size()) + 2)
        fail(where + ": " + std::to_string(count) + " points: more than the zone has");
      std::vector<cgsize_t> list(static_cast<std::size_t>(count));
      file.check(cg_boco_read(fn, 1, 1, bc, list.data(), nullptr), "cg_boco_read");
      if (set == CGNS_ENUMV(PointRange) || set == CGNS_ENUMV(ElementRange)) {
        if (list.size() != 2 || list[1] < list[0]) fail(where + ": a range that is not 'first last' with first <= last");
        if (std::uint64_t(list[1] - list[0]) > 4 * std::uint64_t(m.triangles.size() + m.points.size()) + 2)
          fail(where + ": range " + std::to_string(list[0]) + " to " + std::to_string(list[1]) + ": more than the zone has");
        std::vector<cgsize_t> all;
        for (cgsize_t i = list[0]; i <= list[1]; ++i) all.push_back(i);
        list = std::move(all);
      } else if (set != CGNS_ENUMV(PointList) && set != CGNS_ENUMV(ElementList)) {
        fail(where + ": point set type " + std::string(cg_PointSetTypeName(set)) +
             ": expected PointList, PointRange, ElementList or ElementRange");
      }
      const bool faces = set == CGNS_ENUMV(ElementList) || set == CGNS_ENUMV(ElementRange) ||
                         location == CGNS_ENUMV(FaceCenter) || location == CGNS_ENUMV(CellCenter);
      std::string label = name;
      char family[33] = {};
      if (cg_goto(fn, 1, "Zone_t", 1, "ZoneBC_t", 1, "BC_t", bc, "end") == CG_OK && cg_famname_read(family) == CG_OK &&
          family[0] != '\0')
        label = family;
      names.push_back(label);
      points.push_back(std::move(list));
      on_faces.push_back(faces);
    }
    std::vector<int> ids = ids_of_patch_names(names, m.patch_names);
    std::vector<bool> given(m.triangles.size(), false);
    for (std::size_t b = 0; b < names.size(); ++b) {
      if (on_faces[b]) {
        for (cgsize_t e : points[b]) {
          auto it = triangle_of_element.find(e);
          if (it == triangle_of_element.end()) continue;  // a BC may also list edges or other elements
          m.triangle_refs[it->second] = ids[b];
          given[it->second] = true;
        }
      } else {
        std::unordered_set<cgsize_t> in(points[b].begin(), points[b].end());
        for (std::size_t t = 0; t < m.triangles.size(); ++t)
          if (!given[t] && in.count(cgsize_t(m.triangles[t][0]) + 1) && in.count(cgsize_t(m.triangles[t][1]) + 1) &&
              in.count(cgsize_t(m.triangles[t][2]) + 1)) {
            m.triangle_refs[t] = ids[b];
            given[t] = true;
          }
      }
    }
  }
};

inline void write_cgns_solution(Cgns_file& file, int base, int zone, const std::string& path, const Mesh_data& m,
                                const Solution_data& solution) {
  const int fn = file.id();
  if (solution.fields.empty()) return;
  int sol = 0, index = 0;
  file.check(cg_sol_write(fn, base, zone, "FlowSolution", CGNS_ENUMV(Vertex), &sol), "cg_sol_write");
  std::vector<double> values(m.points.size());
  for (std::size_t f = 0; f < solution.fields.size(); ++f) {
    const Field_data& field = solution.fields[f];
    const std::string name = field.name.empty() ? "Field" + std::to_string(f + 1) : field.name;
    const int size = field_size(field.kind);
    if (field.values.size() != m.points.size() * std::size_t(size))
      throw Error(path + ": cannot write the solution: field '" + name + "' has " + std::to_string(field.values.size()) +
                  " values, expected " + std::to_string(m.points.size() * std::size_t(size)) + " (" +
                  std::to_string(m.points.size()) + " vertices of " + field_kind_name(field.kind) + ")");
    static const char* vector[3] = {"X", "Y", "Z"};
    static const char* tensor[6] = {"XX", "XY", "YY", "XZ", "YZ", "ZZ"};
    for (int c = 0; c < size; ++c) {
      const std::string component =
          name + (size == 1 ? std::string() : size == 3 ? std::string(vector[c]) : std::string(tensor[c]));
      if (component.size() > 32)
        throw Error(path + ": cannot write the solution: field name '" + component + "' is longer than 32 characters");
      for (std::size_t v = 0; v < m.points.size(); ++v) values[v] = field.values[v * std::size_t(size) + std::size_t(c)];
      file.check(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), component.c_str(), values.data(), &index),
                 "cg_field_write");
    }
  }
}

inline void write_cgns_file(const std::string& file_path, const std::string& path, const Mesh_data& m,
                            const Solution_data* solution) {
  Cgns_file file(file_path, CG_MODE_WRITE, "write");
  const int fn = file.id();
  int base = 0, zone = 0, index = 0;
  file.check(cg_base_write(fn, "Base", 3, 3, &base), "cg_base_write");
  cgsize_t size[3] = {cgsize_t(m.points.size()), cgsize_t(m.tetrahedra.size()), 0};
  file.check(cg_zone_write(fn, base, "Zone1", size, CGNS_ENUMV(Unstructured), &zone), "cg_zone_write");
  static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  std::vector<double> x(m.points.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = m.points[i][k];
    file.check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), names[k], x.data(), &index), "cg_coord_write");
  }
  auto label_ok = [&](const std::string& label, const char* what, int id) {
    if (label.empty() || label.size() > 32)
      throw Error(path + ": cannot write the mesh: the name of " + what + " " + std::to_string(id) + " ('" + label +
                  "') is not 1 to 32 characters (CGNS names are at most 32)");
    return label;
  };
  // Section names must be unique among the zone's children ("Duplicate child
  // name" otherwise): an unnamed subdomain 1 and an unnamed patch 1 would both
  // be "1". The tetrahedra's sections carry the subdomain ids (read back by
  // name); a triangle section carries nothing (its BC and Family name the
  // patch), so a triangle section whose name is taken gets another one.
  std::set<std::string> used = {"GridCoordinates", "ZoneBC", "ZoneType", "FlowSolution", "ZoneGridConnectivity",
                                "FamilyName", "Ordinal", "ReferenceState", "DataClass", "DimensionalUnits"};
  // Tetrahedra, one section per subdomain.
  std::map<int, std::vector<std::size_t>> by_subdomain;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) by_subdomain[ref_or_zero(m.tetrahedron_refs, t)].push_back(t);
  cgsize_t next = 1;
  std::vector<cgsize_t> nodes;
  for (const auto& [id, list] : by_subdomain) {
    const std::string label =
        by_subdomain.size() == 1 && !m.subdomain_names.count(id) && id == 0 ? std::string("GridElements")
                                                                             : label_ok(patch_label(m.subdomain_names, id), "subdomain", id);
    if (!used.insert(label).second)
      throw Error(path + ": cannot write the mesh: the name of subdomain " + std::to_string(id) + " ('" + label +
                  "') is a name CGNS gives another child of the zone, or the name of another subdomain");
    nodes.clear();
    for (std::size_t t : list)
      for (Index v : m.tetrahedra[t]) nodes.push_back(cgsize_t(v) + 1);
    const cgsize_t last = next + cgsize_t(list.size()) - 1;
    file.check(cg_section_write(fn, base, zone, label.c_str(), CGNS_ENUMV(TETRA_4), next, last, 0, nodes.data(), &index),
               "cg_section_write");
    next = last + 1;
  }
  // Triangles, one section, one BC and one family per patch.
  std::map<int, std::vector<std::size_t>> by_patch;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) by_patch[ref_or_zero(m.triangle_refs, t)].push_back(t);
  for (const auto& [id, list] : by_patch) {
    const std::string label = label_ok(patch_label(m.patch_names, id), "patch", id);
    std::string section = label;
    if (used.count(section)) section = label.substr(0, 32 - 6) + "_faces";
    for (int k = 1; used.count(section); ++k) section = "faces_" + std::to_string(k);
    used.insert(section);
    nodes.clear();
    for (std::size_t t : list)
      for (Index v : m.triangles[t]) nodes.push_back(cgsize_t(v) + 1);
    const cgsize_t last = next + cgsize_t(list.size()) - 1;
    file.check(cg_section_write(fn, base, zone, section.c_str(), CGNS_ENUMV(TRI_3), next, last, 0, nodes.data(), &index),
               "cg_section_write");
    const cgsize_t range[2] = {next, last};
    int bc = 0, family = 0;
    file.check(cg_boco_write(fn, base, zone, label.c_str(), CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointRange), 2,
                             range, &bc),
               "cg_boco_write");
    file.check(cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(FaceCenter)), "cg_boco_gridlocation_write");
    file.check(cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end"), "cg_goto");
    file.check(cg_famname_write(label.c_str()), "cg_famname_write");
    file.check(cg_family_write(fn, base, label.c_str(), &family), "cg_family_write");
    next = last + 1;
  }
  if (solution != nullptr) write_cgns_solution(file, base, zone, path, m, *solution);
  file.close();
}

inline Solution_data read_cgns_solution_file(const std::string& path) {
  Cgns_file file(path, CG_MODE_READ, "read");
  const int fn = file.id();
  int bases = 0, zones = 0, solutions = 0;
  file.check(cg_nbases(fn, &bases), "cg_nbases");
  if (bases < 1) throw Error(path + ": the file has no CGNSBase: expected one");
  file.check(cg_nzones(fn, 1, &zones), "cg_nzones");
  if (zones != 1) throw Error(path + ": " + std::to_string(zones) + " zones: expected one (merge the zones first)");
  char name[33] = {};
  cgsize_t size[3] = {};
  file.check(cg_zone_read(fn, 1, 1, name, size), "cg_zone_read");
  Solution_data out;
  out.vertex_count = static_cast<std::size_t>(std::max<cgsize_t>(size[0], 0));
  file.check(cg_nsols(fn, 1, 1, &solutions), "cg_nsols");
  for (int s = 1; s <= solutions; ++s) {
    CGNS_ENUMT(GridLocation_t) location;
    file.check(cg_sol_info(fn, 1, 1, s, name, &location), "cg_sol_info");
    if (location != CGNS_ENUMV(Vertex)) continue;
    const std::string where = "FlowSolution '" + std::string(name) + "'";
    int fields = 0;
    file.check(cg_nfields(fn, 1, 1, s, &fields), "cg_nfields");
    for (int f = 1; f <= fields; ++f) {
      CGNS_ENUMT(DataType_t) type;
      char field_name[33] = {};
      file.check(cg_field_info(fn, 1, 1, s, f, &type, field_name), "cg_field_info");
      Field_data field{field_name, Field_kind::scalar, std::vector<double>(out.vertex_count)};
      const cgsize_t lo = 1, hi = size[0];
      if (out.vertex_count != 0)
        file.check(cg_field_read(fn, 1, 1, s, field_name, CGNS_ENUMV(RealDouble), &lo, &hi, field.values.data()),
                   "cg_field_read of " + where + " field '" + field_name + "'");
      for (std::size_t v = 0; v < field.values.size(); ++v)
        if (!std::isfinite(field.values[v]))
          throw Error(path + ": " + where + ", field '" + field_name + "', vertex " + std::to_string(v + 1) +
                      ": value is not a finite number (expected a finite real)");
      out.fields.push_back(std::move(field));
    }
  }
  if (out.fields.empty())
    throw Error(path + ": no FlowSolution field at Vertex: expected vertex fields (cell-centered ones are not read)");
  return out;
}

}  // namespace detail

/// Reads a CGNS file (see the top of this header for what is taken).
inline Mesh_data read_cgns(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": cannot open: No such file or directory");
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": cannot read: this is a folder, expected a file");
  return detail::Cgns_reader(path).read();
}

/// Writes a CGNS (HDF5) file through a temporary file renamed on success.
inline void write_cgns(const std::string& path, const Mesh_data& mesh) {
  detail::check_writable(mesh, path);
  if (mesh.points.size() > 0x7fffffffu || mesh.tetrahedra.size() + mesh.triangles.size() > 0x7fffffffu)
    throw Error(path + ": cannot write the mesh: more than 2^31 - 1 entities for this CGNS library's 32-bit sizes");
  Atomic_output_file out(path);  // owns the temporary name; the library writes the file under it
  detail::write_cgns_file(out.temporary_path(), path, mesh, nullptr);
  out.commit();
}

/// The same with the vertex fields of `solution` in a FlowSolution.
inline void write_cgns(const std::string& path, const Mesh_data& mesh, const Solution_data& solution) {
  detail::check_writable(mesh, path);
  Atomic_output_file out(path);
  detail::write_cgns_file(out.temporary_path(), path, mesh, &solution);
  out.commit();
}

/// The vertex fields (FlowSolution at Vertex) of a CGNS file, each a scalar field.
inline Solution_data read_cgns_solution(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": cannot open: No such file or directory");
  return detail::read_cgns_solution_file(path);
}

}  // namespace Anisotropic_remeshing_3::io

#endif
