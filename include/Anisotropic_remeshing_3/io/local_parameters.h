// Anisotropic_remeshing_3 — the local parameter file of `ar3 adapt
// --local-parameters FILE` (doc/formats.md "Local parameters").
//
//   # hmin, hmax and hausd per boundary patch, hmin and hmax per subdomain
//   patch     body_nose      hmax=0.02  hausd=0.001
//   patch     3              hmin=0.5
//   patch     "inlet duct"   hmax=1
//   subdomain fluid          hmax=0.5
//
// One entry a line: `patch` or `subdomain`, the entity by number (its id,
// the ref in the file) or by the name the mesh's format carries (CGNS
// ZoneBC/Family, Gmsh physical name, SU2 MARKER_TAG, UGRID .mapbc; in double
// quotes when it holds blanks), then one or more KEY=VALUE: hmin, hmax (sizes)
// and, for patches, hausd (the surface-deviation tolerance). `#` starts a
// comment; blank lines are skipped. Every value is a positive number; an
// entity appears once. Errors name the file, the line and what was expected;
// a name the mesh does not have lists the names it has.
#ifndef ANISOTROPIC_REMESHING_3_IO_LOCAL_PARAMETERS_H
#define ANISOTROPIC_REMESHING_3_IO_LOCAL_PARAMETERS_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/patch_names.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/local_parameters.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace Anisotropic_remeshing_3::io {

/// One line of a local parameter file, its entity not yet resolved.
struct Local_parameter_entry {
  bool subdomain = false;  ///< false: a boundary patch
  std::string entity;      ///< as written (a number or a name)
  Local_size size;
  int line = 0;
};

/// A parsed local parameter file.
struct Local_parameter_file {
  std::string path;
  std::vector<Local_parameter_entry> entries;
};

namespace detail {

inline std::string local_parameters_error(const std::string& path, int line, const std::string& what) {
  return path + ": line " + std::to_string(line) + ": " + what;
}

/// The blank-separated tokens of one line (a token may be "double quoted");
/// stops at '#' outside quotes.
inline std::vector<std::string> local_parameter_tokens(std::string_view text, const std::string& path, int line) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < text.size()) {
    while (i < text.size() && blank(text[i])) ++i;
    if (i >= text.size() || text[i] == '#') break;
    std::string t;
    if (text[i] == '"') {
      const std::size_t close = text.find('"', i + 1);
      if (close == std::string_view::npos)
        throw Error(local_parameters_error(path, line, "a name opened by '\"' is not closed on the line"));
      t.assign(text.substr(i + 1, close - i - 1));
      if (t.empty()) throw Error(local_parameters_error(path, line, "an empty name \"\""));
      i = close + 1;
      if (i < text.size() && !blank(text[i]) && text[i] != '#')
        throw Error(local_parameters_error(path, line, "expected a blank after the closing '\"' of \"" + t + "\""));
    } else {
      const std::size_t start = i;
      while (i < text.size() && !blank(text[i]) && text[i] != '#') {
        if (text[i] == '"')
          throw Error(local_parameters_error(path, line, "a '\"' inside a word: quote the whole name"));
        ++i;
      }
      t.assign(text.substr(start, i - start));
    }
    tokens.push_back(std::move(t));
  }
  return tokens;
}

inline std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 60)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
  if (s.size() > 60) out += "...";
  return out;
}

inline std::string number_text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace detail

/// Parses a local parameter file held in memory (`path` names it in errors).
inline Local_parameter_file read_local_parameters_from_memory(std::span<const char> bytes, const std::string& path) {
  Local_parameter_file file;
  file.path = path;
  const std::string_view all(bytes.data(), bytes.size());
  std::map<std::pair<bool, std::string>, int> seen;  // (subdomain, entity) -> line
  std::size_t pos = 0;
  int line = 0;
  while (pos < all.size()) {
    const std::size_t end = std::min(all.find('\n', pos), all.size());
    const std::string_view text = all.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (text.find('\0') != std::string_view::npos)
      throw Error(detail::local_parameters_error(path, line, "a NUL byte: expected a text file"));
    const std::vector<std::string> tok = detail::local_parameter_tokens(text, path, line);
    if (tok.empty()) continue;
    Local_parameter_entry e;
    e.line = line;
    if (tok[0] == "patch") e.subdomain = false;
    else if (tok[0] == "subdomain") e.subdomain = true;
    else
      throw Error(detail::local_parameters_error(
          path, line, "expected 'patch' or 'subdomain' to start an entry, got '" + detail::printable(tok[0]) + "'"));
    const std::string kind = e.subdomain ? "subdomain" : "patch";
    if (tok.size() < 2 || tok[1].find('=') != std::string::npos)
      throw Error(detail::local_parameters_error(path, line, "'" + kind + "' needs a " + kind + " number or name"));
    e.entity = tok[1];
    if (tok.size() < 3)
      throw Error(detail::local_parameters_error(
          path, line,
          kind + " '" + detail::printable(e.entity) + "' sets nothing: expected hmin=H, hmax=H" +
              (e.subdomain ? "" : " or hausd=E")));
    for (std::size_t k = 2; k < tok.size(); ++k) {
      const std::string& t = tok[k];
      const std::size_t eq = t.find('=');
      const std::string key = eq == std::string::npos ? t : t.substr(0, eq);
      std::optional<double>* slot = key == "hmin" ? &e.size.hmin : key == "hmax" ? &e.size.hmax
                                  : key == "hausd" ? &e.size.hausd : nullptr;
      if (!slot || eq == std::string::npos)
        throw Error(detail::local_parameters_error(
            path, line,
            "expected hmin=H, hmax=H" + std::string(e.subdomain ? "" : " or hausd=E") + ", got '" +
                detail::printable(t) + "'"));
      if (e.subdomain && slot == &e.size.hausd)
        throw Error(detail::local_parameters_error(
            path, line, "hausd is the surface tolerance of a boundary patch: a subdomain takes hmin and hmax only"));
      if (*slot) throw Error(detail::local_parameters_error(path, line, key + " given twice"));
      const std::string value = t.substr(eq + 1);
      double x = 0.0;
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
      if (value.empty() || ec != std::errc() || p != value.data() + value.size() || !(x > 0.0) || !std::isfinite(x))
        throw Error(detail::local_parameters_error(
            path, line, key + ": expected a positive number, got '" + detail::printable(value) + "'"));
      *slot = x;
    }
    if (e.size.hmin && e.size.hmax && *e.size.hmin > *e.size.hmax)
      throw Error(detail::local_parameters_error(path, line,
                                                 "hmin " + detail::number_text(*e.size.hmin) + " is larger than hmax " +
                                                     detail::number_text(*e.size.hmax) + ": expected hmin <= hmax"));
    const auto [it, fresh] = seen.try_emplace({e.subdomain, e.entity}, line);
    if (!fresh)
      throw Error(detail::local_parameters_error(path, line,
                                                 kind + " '" + detail::printable(e.entity) +
                                                     "' is already given on line " + std::to_string(it->second)));
    file.entries.push_back(std::move(e));
  }
  if (file.entries.empty())
    throw Error(path + ": no entry: expected lines such as 'patch wall hmax=0.1' or 'subdomain 1 hmin=0.01'");
  return file;
}

/// Reads a local parameter file.
inline Local_parameter_file read_local_parameters(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the local parameter file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": read error");
  return read_local_parameters_from_memory(bytes, path);
}

/// The ids of the file's entities in `mesh` (named `mesh_name` in errors): a
/// number is the patch or subdomain of that ref, a name one of
/// Mesh_data::patch_names / subdomain_names. An entity the mesh does not
/// have is an error that lists the ones it has. Two lines naming the same id
/// (its number and its name) are an error too. `global` gives the global
/// bounds (Local_parameters::hmin, hmax).
inline Local_parameters resolve_local_parameters(const Local_parameter_file& file, const Mesh_data& mesh,
                                                 const std::string& mesh_name, Size_bounds global = {}) {
  Local_parameters out;
  out.hmin = global.hmin, out.hmax = global.hmax;
  const std::set<int> patch_ids(mesh.triangle_refs.begin(), mesh.triangle_refs.end());
  const std::set<int> subdomain_ids(mesh.tetrahedron_refs.begin(), mesh.tetrahedron_refs.end());
  std::map<std::pair<bool, int>, int> line_of;
  for (const Local_parameter_entry& e : file.entries) {
    const std::set<int>& ids = e.subdomain ? subdomain_ids : patch_ids;
    const std::map<int, std::string>& names = e.subdomain ? mesh.subdomain_names : mesh.patch_names;
    const std::string kind = e.subdomain ? "subdomain" : "patch";
    auto known = [&] {
      std::string list;
      std::size_t n = 0;
      for (int id : ids) {
        if (++n > 40) {
          list += ", ...";
          break;
        }
        list += (list.empty() ? "" : ", ") + detail::patch_label(names, id);
        if (names.count(id) && !names.at(id).empty()) list += " (" + std::to_string(id) + ")";
      }
      return list.empty() ? std::string("none") : list;
    };
    std::optional<int> id;
    if (const auto number = detail::number_name(e.entity)) {
      if (ids.count(*number)) id = number;
    } else {
      for (const auto& [i, name] : names)
        if (name == e.entity && ids.count(i)) id = i;
    }
    if (!id)
      throw Error(detail::local_parameters_error(file.path, e.line,
                                                 "no " + kind + " " + (detail::number_name(e.entity) ? "" : "named ") +
                                                     "'" + detail::printable(e.entity) + "' in " + mesh_name + "; its " +
                                                     (e.subdomain ? "subdomains" : "patches") + ": " + known()));
    const auto [it, fresh] = line_of.try_emplace({e.subdomain, *id}, e.line);
    if (!fresh)
      throw Error(detail::local_parameters_error(file.path, e.line,
                                                 kind + " '" + detail::printable(e.entity) + "' is " + kind + " " +
                                                     std::to_string(*id) + ", already given on line " +
                                                     std::to_string(it->second)));
    (e.subdomain ? out.subdomains : out.patches)[*id] = e.size;
  }
  return out;
}

/// One line telling what the local parameters set, by entity (names from `mesh`).
inline std::string local_parameters_summary(const Local_parameters& p, const Mesh_data& mesh) {
  std::string out;
  for (const auto& [kind, m, names] : {std::tuple{"patch", &p.patches, &mesh.patch_names},
                                       std::tuple{"subdomain", &p.subdomains, &mesh.subdomain_names}})
    for (const auto& [id, s] : *m) {
      out += (out.empty() ? "" : "; ") + std::string(kind) + " " + detail::patch_label(*names, id);
      if (names->count(id)) out += " (" + std::to_string(id) + ")";
      if (s.hmin) out += " hmin " + detail::number_text(*s.hmin);
      if (s.hmax) out += " hmax " + detail::number_text(*s.hmax);
      if (s.hausd) out += " hausd " + detail::number_text(*s.hausd);
    }
  return out;
}

}  // namespace Anisotropic_remeshing_3::io

#endif
