// Anisotropic_remeshing_3 — patch ids from the names that CFD formats give
// their boundary patches, and names back from ids.
//
// SU2 markers and CGNS boundary conditions are known by a name only, while
// Mesh_data keys a patch by its integer ref (Mesh_data::patch_names maps
// refs to names). The rule, the same for every format, makes ids and names
// round-trip through each other:
//   - reading: a name that is a plain decimal integer ("7", "0", "-2"; no
//     sign '+', no leading zero) is that id and gets no name; every other name gets the smallest positive id that no
//     number-name takes and no earlier name took, in file order; the same
//     name twice is the same patch;
//   - writing: a patch with a name is written under its name, one without
//     under its number.
// So a mesh whose patches have no names writes "1", "2", ... and reads back
// with the same ids, and a file's named markers keep their names.
#ifndef ANISOTROPIC_REMESHING_3_IO_PATCH_NAMES_H
#define ANISOTROPIC_REMESHING_3_IO_PATCH_NAMES_H

#include <charconv>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace Anisotropic_remeshing_3::io::detail {

/// The id a name stands for when it is a plain decimal integer.
inline std::optional<int> number_name(std::string_view name) {
  const std::size_t digits = !name.empty() && name[0] == '-' ? 1 : 0;
  if (name.size() <= digits || (name[digits] == '0' && name.size() > digits + 1)) return std::nullopt;
  if (name == "-0") return std::nullopt;
  int id = 0;
  auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), id);
  if (ec != std::errc() || end != name.data() + name.size()) return std::nullopt;
  return id;
}

/// Ids for names given in file order (see the rule above); the names that
/// are not numbers go into `names` (id -> name).
inline std::vector<int> ids_of_patch_names(const std::vector<std::string>& tags, std::map<int, std::string>& names) {
  std::set<int> taken;
  for (const std::string& t : tags)
    if (auto id = number_name(t)) taken.insert(*id);
  std::map<std::string, int> id_of;
  std::vector<int> ids;
  int next = 1;
  for (const std::string& t : tags) {
    if (auto id = number_name(t)) {
      ids.push_back(*id);
      continue;
    }
    auto [it, inserted] = id_of.try_emplace(t, 0);
    if (inserted) {
      while (taken.count(next)) ++next;
      it->second = next;
      taken.insert(next);
      names[next] = t;
    }
    ids.push_back(it->second);
  }
  return ids;
}

/// The name a patch is written under: its name, or its number.
inline std::string patch_label(const std::map<int, std::string>& names, int id) {
  auto it = names.find(id);
  return it != names.end() && !it->second.empty() ? it->second : std::to_string(id);
}

}  // namespace Anisotropic_remeshing_3::io::detail

#endif
