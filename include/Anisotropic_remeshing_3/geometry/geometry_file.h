// Anisotropic_remeshing_3 — the `--geometry` text format: analytic surfaces
// assigned to boundary patch ids.
//
//   # a comment; blank lines are ignored
//   patch 5 cylinder  PX PY PZ  AX AY AZ  RADIUS        (a point of the axis, the axis)
//   patch 1 plane     PX PY PZ  NX NY NZ                (a point, the normal)
//   patch 2 sphere    CX CY CZ  RADIUS
//   patch 3 cone      PX PY PZ  AX AY AZ  HALF_ANGLE_DEGREES   (apex, axis towards the nappe)
//   patch 4 torus     CX CY CZ  AX AY AZ  MAJOR MINOR
//
// Keywords are case-insensitive; numbers are C numbers. Every error names the
// file and the line. bind_to_mesh() refuses a patch id the mesh does not have.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_GEOMETRY_FILE_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_GEOMETRY_FILE_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Parses the text of a geometry file; `source` names it in errors.
inline Analytic_geometry_3 parse_geometry(const std::string& text, const std::string& source) {
  Analytic_geometry_3 g;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    for (std::string& s : w) {
      if (s.size() && std::isalpha(static_cast<unsigned char>(s[0])))
        std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    }
    if (w[0] != "patch") throw Error(where + "expected 'patch ID SURFACE ...', got '" + w[0] + "'");
    if (w.size() < 3) throw Error(where + "expected 'patch ID SURFACE ...' (plane, sphere, cylinder, cone or torus)");
    int patch = 0;
    {
      auto [end, ec] = std::from_chars(w[1].data(), w[1].data() + w[1].size(), patch);
      if (ec != std::errc() || end != w[1].data() + w[1].size() || patch <= 0)
        throw Error(where + "patch id '" + w[1] + "' is not a positive integer");
    }
    const std::string& type = w[2];
    std::size_t expected = 0;
    if (type == "plane" || type == "cylinder" || type == "cone") expected = type == "plane" ? 6 : 7;
    else if (type == "sphere") expected = 4;
    else if (type == "torus") expected = 8;
    else
      throw Error(where + "unknown surface type '" + type + "' (expected plane, sphere, cylinder, cone or torus)");
    if (w.size() - 3 != expected)
      throw Error(where + type + " needs " + std::to_string(expected) + " numbers, got " + std::to_string(w.size() - 3));
    std::vector<double> x(expected);
    for (std::size_t i = 0; i < expected; ++i) {
      const std::string& s = w[3 + i];
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x[i]);
      if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x[i]))
        throw Error(where + "'" + s + "' is not a finite number");
    }
    const Vector_3 a(x[0], x[1], x[2]);
    try {
      if (type == "plane") g.assign(patch, Analytic_surface_3::plane(a, Vector_3(x[3], x[4], x[5])));
      if (type == "sphere") g.assign(patch, Analytic_surface_3::sphere(a, x[3]));
      if (type == "cylinder") g.assign(patch, Analytic_surface_3::cylinder(a, Vector_3(x[3], x[4], x[5]), x[6]));
      if (type == "cone")
        g.assign(patch, Analytic_surface_3::cone(a, Vector_3(x[3], x[4], x[5]), x[6] * std::numbers::pi / 180.0));
      if (type == "torus") g.assign(patch, Analytic_surface_3::torus(a, Vector_3(x[3], x[4], x[5]), x[6], x[7]));
    } catch (const Error& e) {
      throw Error(where + e.what());
    }
    g.set_line(patch, number);
  }
  return g;
}

/// Reads and parses a geometry file.
inline Analytic_geometry_3 read_geometry(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open the geometry file");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_geometry(text.str(), path);
}

/// Refuses a geometry naming a patch id that no boundary triangle of `mesh` has.
inline void bind_to_mesh(const Analytic_geometry_3& g, const Mesh_data& mesh, const std::string& source) {
  const std::set<int> ids(mesh.triangle_refs.begin(), mesh.triangle_refs.end());
  for (const auto& [patch, surface] : g.surfaces())
    if (!ids.count(patch)) {
      std::string list;
      for (int id : ids) {
        if (!list.empty()) list += ' ';
        list += std::to_string(id);
      }
      const int line = g.line(patch);
      throw Error(source + (line ? ":" + std::to_string(line) : std::string()) + ": patch " + std::to_string(patch) + " (" + surface.name() +
                  ") is not a boundary patch of the mesh (its patches: " + (list.empty() ? "none" : list) + ")");
    }
}

}  // namespace Anisotropic_remeshing_3

#endif
