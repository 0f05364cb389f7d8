// Anisotropic_remeshing_3 — the CAD association side file, part of
// geometry/cad_geometry_3.h (issue "CAD geometry").
//
// Cad_vertex_record / cad_association_records / cad_association_text /
// parse_cad_association / read_cad_association: the side file giving, per
// boundary vertex of a mesh, its CAD entity (face with (u, v), edge with t,
// or vertex), as `ar3 adapt --cad-association FILE` writes it; format in
// doc/cad.md. Parse errors name the file and the line.
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_SIDE_FILE_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_SIDE_FILE_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/cad_association.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// One line of the association side file: mesh vertex (1-based) and its CAD entity.
struct Cad_vertex_record {
  Index vertex = 0;  ///< 1-based, as in the mesh file
  Cad_location::Entity entity = Cad_location::Entity::face;  ///< face, edge or vertex
  int id = 0;  ///< 1-based CAD number of the entity
  double u = 0.0, v = 0.0;  ///< face: (u, v); edge: t in u
};

/// The CAD entity of every boundary vertex of `mesh` (in vertex order).
inline std::vector<Cad_vertex_record> cad_association_records(const Mesh_data& mesh, const Cad_geometry_3& g) {
  const cad_detail::Boundary_topology topo = cad_detail::boundary_topology(mesh);
  const std::set<Index> corners(topo.corners.begin(), topo.corners.end());
  std::vector<Cad_vertex_record> out;
  for (Index v = 0; v < mesh.points.size(); ++v) {
    if (topo.patches[v].empty()) continue;
    const Cad_location r = g.locate(cad_detail::point(mesh, v), topo.patches[v]);
    out.push_back({v + 1, r.entity, r.id, r.u, r.v});
  }
  return out;
}

/// The side file text (doc/cad.md): a header naming the model, then one line
/// per boundary vertex: `VERTEX face ID U V`, `VERTEX edge ID T` or `VERTEX vertex ID`.
inline std::string cad_association_text(const std::vector<Cad_vertex_record>& records, const std::string& model,
                                        std::size_t mesh_vertices) {
  std::string s = "# ar3 CAD association: per boundary vertex (1-based), its CAD entity and parameters\n";
  s += "ar3-cad-association 1\nmodel " + model + "\nvertices " + std::to_string(mesh_vertices) + "\nrecords " +
       std::to_string(records.size()) + "\n";
  char b[128];
  for (const Cad_vertex_record& r : records) {
    if (r.entity == Cad_location::Entity::face)
      std::snprintf(b, sizeof b, "%u face %d %.17g %.17g\n", unsigned(r.vertex), r.id, r.u, r.v);
    else if (r.entity == Cad_location::Entity::edge)
      std::snprintf(b, sizeof b, "%u edge %d %.17g\n", unsigned(r.vertex), r.id, r.u);
    else
      std::snprintf(b, sizeof b, "%u vertex %d\n", unsigned(r.vertex), r.id);
    s += b;
  }
  return s;
}

/// What an association side file holds.
struct Cad_association_file {
  std::string model;                      ///< the model's name, as written
  std::size_t vertices = 0;               ///< the mesh's vertex count
  std::vector<Cad_vertex_record> records;  ///< one per boundary vertex
};

/// Parses an association side file; errors name the file and the line.
inline Cad_association_file parse_cad_association(const std::string& text, const std::string& source) {
  Cad_association_file f;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool magic = false;
  std::size_t expected = 0;
  bool have_records = false;
  auto fail = [&](const std::string& what) { throw Error(source + ":" + std::to_string(number) + ": " + what); };
  auto to_int = [&](const std::string& w, const char* what) {
    long long x = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || x < 0) fail(std::string("expected ") + what + ", got '" + w + "'");
    return x;
  };
  auto to_real = [&](const std::string& w) {
    double x = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x)) fail("expected a finite number, got '" + w + "'");
    return x;
  };
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    if (!magic) {
      if (w.size() != 2 || w[0] != "ar3-cad-association" || w[1] != "1") fail("expected 'ar3-cad-association 1'");
      magic = true;
    } else if (w[0] == "model") {
      f.model = line.substr(line.find("model") + 5);
      f.model.erase(0, f.model.find_first_not_of(" \t"));
      f.model.erase(f.model.find_last_not_of(" \t\r") + 1);
    } else if (w[0] == "vertices" && w.size() == 2) {
      f.vertices = std::size_t(to_int(w[1], "a vertex count"));
    } else if (w[0] == "records" && w.size() == 2) {
      expected = std::size_t(to_int(w[1], "a record count"));
      have_records = true;
    } else {
      if (w.size() < 3) fail("expected 'VERTEX face|edge|vertex ID ...'");
      Cad_vertex_record r;
      r.vertex = Index(to_int(w[0], "a vertex number"));
      if (r.vertex == 0 || (f.vertices && r.vertex > f.vertices)) fail("vertex " + w[0] + " out of range");
      r.id = int(to_int(w[2], "a CAD entity number"));
      std::size_t n = 0;
      if (w[1] == "face") r.entity = Cad_location::Entity::face, n = 2;
      else if (w[1] == "edge") r.entity = Cad_location::Entity::edge, n = 1;
      else if (w[1] == "vertex") r.entity = Cad_location::Entity::vertex, n = 0;
      else fail("unknown entity '" + w[1] + "' (expected face, edge or vertex)");
      if (w.size() != 3 + n) fail(w[1] + " needs " + std::to_string(n) + " parameters, got " + std::to_string(w.size() - 3));
      if (n >= 1) r.u = to_real(w[3]);
      if (n == 2) r.v = to_real(w[4]);
      f.records.push_back(r);
    }
  }
  if (!magic) throw Error(source + ": empty CAD association file (expected 'ar3-cad-association 1')");
  if (have_records && expected != f.records.size())
    throw Error(source + ": header says " + std::to_string(expected) + " records, the file has " + std::to_string(f.records.size()));
  return f;
}

/// Reads and parses an association side file.
inline Cad_association_file read_cad_association(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the CAD association file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_cad_association(text.str(), path);
}

}  // namespace Anisotropic_remeshing_3

#endif
