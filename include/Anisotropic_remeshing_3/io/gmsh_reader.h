// Anisotropic_remeshing_3 — reading Gmsh MSH 4.1 files, ASCII and binary
// (read_gmsh, read_gmsh_from_memory). What is read and what is not: io/gmsh.h.
#ifndef ANISOTROPIC_REMESHING_3_IO_GMSH_READER_H
#define ANISOTROPIC_REMESHING_3_IO_GMSH_READER_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace Anisotropic_remeshing_3::io {
namespace detail {


/// Nodes per element of the MSH element types (needed to skip the types we
/// do not read); -1 for a type the format does not define.
inline int gmsh_nodes_per_element(int type) {
  static const int table[] = {
      -1, 2, 3, 4, 4, 8, 6, 5, 3, 6,          // 0-9
      9, 10, 27, 18, 14, 1, 8, 20, 15, 13,    // 10-19
      9, 10, 12, 15, 15, 21, 4, 5, 6, 20,     // 20-29
      35, 56, -1, -1, -1, -1, 16, 25, 36, -1  // 30-39
  };
  if (type >= 0 && type < static_cast<int>(sizeof table / sizeof table[0])) return table[type];
  switch (type) {
    case 92: return 64;   // third-order hexahedron
    case 93: return 125;  // fourth-order hexahedron
    default: return -1;
  }
}

/// Reads the values of a Gmsh section in ASCII or in binary; in binary mode
/// positions are byte offsets, in ASCII lines.
class Gmsh_input {
 public:
  Gmsh_input(const std::string& path, std::span<const char> bytes)
      : text(path, bytes.data(), bytes.data() + bytes.size()) {}

  Text_scanner text;
  bool binary = false;
  bool swap = false;

  /// A size_t value (counts, node and element tags).
  bool try_size(std::uint64_t& v) {
    if (!binary) return text.try_unsigned(v);
    return read_raw(v);
  }
  bool try_int(int& v) {
    if (!binary) {
      std::int64_t s;
      if (!text.try_integer(s) || s < std::numeric_limits<int>::min() || s > std::numeric_limits<int>::max())
        return false;
      v = static_cast<int>(s);
      return true;
    }
    std::int32_t x;
    if (!read_raw(x)) return false;
    v = x;
    return true;
  }
  bool try_real(double& v) { return binary ? read_raw(v) : text.try_real(v); }

  /// "expected <what>, found <token or end of file>" at the current place.
  [[noreturn]] void fail_expected(const std::string& what) { fail_expected("", what); }
  /// "<context>: expected <what>, found ..." at the current place.
  [[noreturn]] void fail_expected(const std::string& context, const std::string& what) {
    std::string prefix = context.empty() ? std::string() : context + ": ";
    if (!binary) {
      std::string found = text.found();
      text.fail(prefix + "expected " + what + ", found " + found);
    }
    // In binary data a value can only be missing when the file ends.
    text.fail_here(prefix + "expected " + what + ", found end of file (truncated?)");
  }

  std::uint64_t size_value(const char* what) {
    std::uint64_t v;
    if (!try_size(v)) fail_expected(std::string(what) + " (a non-negative integer)");
    return v;
  }
  int int_value(const char* what) {
    int v;
    if (!try_int(v)) fail_expected(std::string(what) + " (an integer)");
    return v;
  }
  double real_value(const char* what) {
    double v;
    if (!try_real(v)) fail_expected(std::string(what) + " (a real number)");
    return v;
  }

  /// In binary mode, data starts right after the new line that ends the
  /// section header.
  void begin_section_data(std::string_view header) {
    if (!binary) return;
    const char* p = text.position();
    if (p != text.end() && *p == '\r') ++p;
    if (p == text.end() || *p != '\n')
      text.fail("expected a new line after " + std::string(header) + " (binary data follows it)");
    text.jump_to(p + 1);
  }

  void expect_word(std::string_view word, const char* context) {
    std::string_view w = text.peek_word();
    if (w != word) text.fail_expected(std::string(word) + context);
    text.read_word();
  }

 private:
  template <class T>
  bool read_raw(T& v) {
    const char* p = text.position();
    if (static_cast<std::size_t>(text.end() - p) < sizeof(T)) return false;
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p, sizeof(T));
    if (swap) std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(&v, bytes, sizeof(T));
    text.skip_binary_to(p + sizeof(T));
    return true;
  }
};

struct Gmsh_entities {
  bool present = false;
  // physical[dim][entity tag] = first physical tag of that entity
  std::unordered_map<int, int> physical[4];

  int reference(int dim, int entity_tag) const {
    if (dim < 0 || dim > 3) return entity_tag;
    auto it = physical[dim].find(entity_tag);
    return it == physical[dim].end() ? entity_tag : it->second;
  }
};

inline void read_gmsh_physical_names(Gmsh_input& in, Mesh_data& m) {
  // Always ASCII, even in binary files. Surface names become patch names and
  // volume names subdomain names (element refs are physical tags).
  std::int64_t count;
  if (!in.text.try_integer(count) || count < 0) in.text.fail_expected("the number of physical names");
  for (std::int64_t i = 1; i <= count; ++i) {
    std::int64_t dim, tag;
    if (!in.text.try_integer(dim) || !in.text.try_integer(tag))
      in.text.fail_expected("physical name " + number(i), "its dimension and tag (integers)");
    in.text.skip_space();
    const char* p = in.text.position();
    if (p == in.text.end() || *p != '"') in.text.fail_expected("physical name " + number(i), "a quoted name");
    const char* close = std::find(p + 1, in.text.end(), '"');
    if (close == in.text.end()) in.text.fail("physical name " + number(i) + ": expected the closing quote of the name, found end of file");
    for (const char* q = p; q != close; ++q)
      if (*q == '\n') in.text.fail("physical name " + number(i) + ": expected the closing quote on the same line");
    if (tag >= std::numeric_limits<int>::min() && tag <= std::numeric_limits<int>::max() && close != p + 1) {
      if (dim == 2) m.patch_names[int(tag)] = std::string(p + 1, close);
      if (dim == 3) m.subdomain_names[int(tag)] = std::string(p + 1, close);
    }
    in.text.jump_to(close + 1);
  }
  in.expect_word("$EndPhysicalNames", " after the physical names");
}

inline Gmsh_entities read_gmsh_entities(Gmsh_input& in) {
  Gmsh_entities e;
  e.present = true;
  in.begin_section_data("$Entities");
  std::uint64_t counts[4];
  static const char* count_names[4] = {"the number of point entities", "the number of curve entities",
                                       "the number of surface entities", "the number of volume entities"};
  static const char* dim_names[4] = {"point", "curve", "surface", "volume"};
  for (int d = 0; d < 4; ++d) counts[d] = in.size_value(count_names[d]);
  for (int d = 0; d < 4; ++d) {
    for (std::uint64_t i = 0; i < counts[d]; ++i) {
      std::string what = std::string(dim_names[d]) + " entity " + unsigned_number(std::uint64_t(i) + 1) + " of " +
                         unsigned_number(std::uint64_t(counts[d]));
      int tag;
      if (!in.try_int(tag)) in.fail_expected(what, "its tag (an integer)");
      int reals = d == 0 ? 3 : 6;
      for (int k = 0; k < reals; ++k) {
        double x;
        if (!in.try_real(x)) in.fail_expected(what, d == 0 ? "its 3 coordinates" : "its bounding box (6 reals)");
      }
      std::uint64_t nphys;
      if (!in.try_size(nphys)) in.fail_expected(what, "its number of physical tags");
      for (std::uint64_t k = 0; k < nphys; ++k) {
        int phys;
        if (!in.try_int(phys)) in.fail_expected(what, "physical tag " + unsigned_number(std::uint64_t(k) + 1) + " of " + unsigned_number(std::uint64_t(nphys)));
        if (k == 0) e.physical[d][tag] = phys;
      }
      if (d > 0) {
        std::uint64_t nbound;
        if (!in.try_size(nbound)) in.fail_expected(what, "its number of bounding entities");
        for (std::uint64_t k = 0; k < nbound; ++k) {
          int b;
          if (!in.try_int(b)) in.fail_expected(what, "bounding entity " + unsigned_number(std::uint64_t(k) + 1) + " of " + unsigned_number(std::uint64_t(nbound)));
        }
      }
    }
  }
  in.expect_word("$EndEntities", " after the entities");
  return e;
}

/// Node tag -> 0-based index: a dense table when tags are compact, a hash
/// map when they are sparse (tags may be any positive size_t).
class Gmsh_node_map {
 public:
  /// `expected_nodes` must already be bounded by what the file can hold, so
  /// a corrupt header cannot make the table huge.
  void reset(std::uint64_t max_tag, std::uint64_t expected_nodes) {
    dense_ = max_tag <= 4 * expected_nodes + 1024;
    table_.clear();
    sparse_.clear();
    if (dense_) table_.assign(static_cast<std::size_t>(max_tag) + 1, invalid_index);
  }
  /// False when the tag was already there.
  bool insert(std::uint64_t tag, Index index) {
    if (dense_) {
      Index& slot = table_[static_cast<std::size_t>(tag)];
      if (slot != invalid_index) return false;
      slot = index;
      return true;
    }
    return sparse_.try_emplace(tag, index).second;
  }
  Index find(std::uint64_t tag) const {
    if (dense_) return tag < table_.size() ? table_[static_cast<std::size_t>(tag)] : invalid_index;
    auto it = sparse_.find(tag);
    return it == sparse_.end() ? invalid_index : it->second;
  }

 private:
  bool dense_ = true;
  std::vector<Index> table_;
  std::unordered_map<std::uint64_t, Index> sparse_;
};

inline void read_gmsh_nodes(Gmsh_input& in, Mesh_data& m, Gmsh_node_map& map) {
  in.begin_section_data("$Nodes");
  std::uint64_t blocks = in.size_value("the number of node blocks");
  std::uint64_t total = in.size_value("the number of nodes");
  in.size_value("the smallest node tag");
  std::uint64_t max_tag = in.size_value("the largest node tag");
  if (total >= invalid_index)
    in.text.fail_at_last_token("expected fewer than 2^32 - 1 nodes (32-bit indices), found " +
                               unsigned_number(std::uint64_t(total)));
  std::size_t left = static_cast<std::size_t>(in.text.end() - in.text.position());
  // Each node takes at least 8 bytes in ASCII (tag and 3 coordinates) and
  // 32 in binary: that bounds what a corrupt header can make us allocate.
  std::uint64_t plausible = std::min<std::uint64_t>(total, left / 8);
  map.reset(max_tag, plausible);
  reserve_bounded(m.points, static_cast<std::int64_t>(total), left, 8);
  std::vector<std::uint64_t> block_tags;
  std::uint64_t read = 0;
  for (std::uint64_t b = 1; b <= blocks; ++b) {
    // Built only when a message needs it: files may hold millions of blocks.
    auto block = [&] { return "node block " + unsigned_number(std::uint64_t(b)) + " of " + unsigned_number(std::uint64_t(blocks)); };
    int dim, entity, parametric;
    if (!in.try_int(dim) || !in.try_int(entity) || !in.try_int(parametric))
      in.fail_expected(block(), "its entity dimension, entity tag and parametric flag (integers)");
    if (dim < 0 || dim > 3)
      in.text.fail_at_last_token(block() + ": expected an entity dimension from 0 to 3, found " + number(dim));
    if (parametric != 0 && parametric != 1)
      in.text.fail_at_last_token(block() + ": expected a parametric flag 0 or 1, found " + number(parametric));
    std::uint64_t n;
    if (!in.try_size(n)) in.fail_expected(block(), "its number of nodes");
    if (n > total - read)
      in.text.fail_at_last_token(block() + ": its " + unsigned_number(std::uint64_t(n)) + " nodes exceed the " +
                                 unsigned_number(std::uint64_t(total)) + " nodes declared in the $Nodes header: expected at most " +
                                 unsigned_number(std::uint64_t(total - read)));
    block_tags.clear();
    for (std::uint64_t i = 0; i < n; ++i) {
      std::uint64_t t;
      if (!in.try_size(t))
        in.fail_expected(block(), "the tag of node " + unsigned_number(std::uint64_t(i) + 1) + " of " + unsigned_number(std::uint64_t(n)));
      if (t == 0 || t > max_tag)
        in.text.fail_at_last_token(block() + ": node tag " + unsigned_number(std::uint64_t(t)) + " is out of range: expected 1 to " +
                                   unsigned_number(std::uint64_t(max_tag)) + " (the largest tag of the $Nodes header)");
      if (!map.insert(t, static_cast<Index>(read + i)))
        in.text.fail_at_last_token(block() + ": node tag " + unsigned_number(std::uint64_t(t)) +
                                   " is defined twice: expected unique node tags");
      block_tags.push_back(t);
    }
    read += n;
    int extra = parametric ? dim : 0;
    static const char* axis[3] = {"x", "y", "z"};
    for (std::uint64_t i = 0; i < n; ++i) {
      std::array<double, 3> p;
      std::uint64_t tag = block_tags[static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        if (!in.try_real(p[k]))
          in.fail_expected(block(), std::string("the ") + axis[k] + " coordinate of node " + unsigned_number(std::uint64_t(tag)) +
                           " (a real number)");
        if (!std::isfinite(p[k]))
          in.text.fail_at_last_token("node " + unsigned_number(std::uint64_t(tag)) + ": the " + axis[k] +
                                     " coordinate is not a finite number (expected a finite real)");
      }
      for (int k = 0; k < extra; ++k) {
        double u;
        if (!in.try_real(u))
          in.fail_expected(block(), "parametric coordinate " + number(k + 1) + " of node " + unsigned_number(std::uint64_t(tag)));
      }
      m.points.push_back(p);
    }
  }
  if (read != total)
    in.text.fail("the $Nodes header declares " + unsigned_number(std::uint64_t(total)) + " nodes but its blocks hold " +
                 unsigned_number(std::uint64_t(read)) + ": expected the same number");
  in.expect_word("$EndNodes", " after the nodes");
  m.point_refs.assign(m.points.size(), 0);
}

inline void read_gmsh_elements(Gmsh_input& in, Mesh_data& m, const Gmsh_node_map& map,
                               const Gmsh_entities& entities) {
  in.begin_section_data("$Elements");
  std::uint64_t blocks = in.size_value("the number of element blocks");
  std::uint64_t total = in.size_value("the number of elements");
  in.size_value("the smallest element tag");
  in.size_value("the largest element tag");
  std::uint64_t seen = 0;
  std::uint64_t skipped_volume_elements = 0;
  int skipped_volume_type = 0;
  for (std::uint64_t b = 1; b <= blocks; ++b) {
    auto block = [&] { return "element block " + unsigned_number(std::uint64_t(b)) + " of " + unsigned_number(std::uint64_t(blocks)); };
    int dim, entity, type;
    if (!in.try_int(dim) || !in.try_int(entity) || !in.try_int(type))
      in.fail_expected(block(), "its entity dimension, entity tag and element type (integers)");
    if (dim < 0 || dim > 3) in.text.fail_at_last_token(block() + ": expected an entity dimension from 0 to 3, found " + number(dim));
    int nodes = gmsh_nodes_per_element(type);
    if (nodes < 0)
      in.text.fail_at_last_token(block() + ": unknown element type " + number(type) +
                   ": expected a MSH 4.1 element type (1 line, 2 triangle, 4 tetrahedron, 15 point, ...)");
    std::uint64_t n;
    if (!in.try_size(n)) in.fail_expected(block(), "its number of elements");
    if (n > total - seen)
      in.text.fail_at_last_token(block() + ": its " + unsigned_number(std::uint64_t(n)) + " elements exceed the " + unsigned_number(std::uint64_t(total)) +
                   " elements declared in the $Elements header");
    seen += n;
    int ref = entities.reference(dim, entity);
    if (dim == 3 && type != 4 && type != 6 && n != 0) {
      skipped_volume_elements += n;
      skipped_volume_type = type;
    }
    for (std::uint64_t i = 0; i < n; ++i) {
      std::uint64_t element_tag;
      if (!in.try_size(element_tag))
        in.fail_expected(block(), "the tag of element " + unsigned_number(std::uint64_t(i) + 1) + " of " + unsigned_number(std::uint64_t(n)));
      std::array<Index, 6> v{};
      for (int k = 0; k < nodes; ++k) {
        std::uint64_t t;
        if (!in.try_size(t))
          in.fail_expected("element " + unsigned_number(std::uint64_t(element_tag)) + " (type " + number(type) + ")",
                           number(nodes) + " node tags");
        if (k >= 6) continue;  // only the first nodes of linear types are used
        Index idx = map.find(t);
        if (idx == invalid_index && (type == 1 || type == 2 || type == 4 || type == 6 || type == 15))
          in.text.fail_at_last_token("element " + unsigned_number(std::uint64_t(element_tag)) + ": node tag " +
                                     unsigned_number(std::uint64_t(t)) + " is not defined in $Nodes: expected the tag of a node");
        v[k] = idx;
      }
      switch (type) {
        case 4:
          m.tetrahedra.push_back({v[0], v[1], v[2], v[3]});
          m.tetrahedron_refs.push_back(ref);
          break;
        case 6:
          m.prisms.push_back(v);
          m.prism_refs.push_back(ref);
          break;
        case 2:
          m.triangles.push_back({v[0], v[1], v[2]});
          m.triangle_refs.push_back(ref);
          break;
        case 1:
          m.edges.push_back({v[0], v[1]});
          m.edge_refs.push_back(ref);
          break;
        case 15:
          m.corners.push_back(v[0]);
          m.point_refs[v[0]] = ref;
          break;
        default:
          break;  // other element types are not part of Mesh_data
      }
    }
  }
  if (seen != total)
    in.text.fail("the $Elements header declares " + unsigned_number(std::uint64_t(total)) + " elements but its blocks hold " +
                 unsigned_number(std::uint64_t(seen)) + ": expected the same number");
  // A file of only second-order or hexahedral cells would otherwise read as
  // a mesh without volume: say why instead.
  if (m.tetrahedra.empty() && m.prisms.empty() && skipped_volume_elements != 0)
    in.text.fail("the $Elements section holds " + unsigned_number(std::uint64_t(skipped_volume_elements)) +
                 " volume elements (type " + number(skipped_volume_type) +
                 ") but no linear tetrahedra: expected element type 4 (convert with: gmsh file.msh -order 1 -save)");
  in.expect_word("$EndElements", " after the elements");
}

/// Skips a section the library does not read, up to its "$End<name>".
inline void skip_gmsh_section(Gmsh_input& in, std::string_view header) {
  std::string end_marker = "$End" + std::string(header.substr(1));
  const char* from = in.text.position();
  const char* hit = std::search(from, in.text.end(), end_marker.begin(), end_marker.end());
  while (hit != in.text.end()) {
    // The marker must be a whole token (not a prefix of a longer name).
    const char* after = hit + end_marker.size();
    bool whole = (after == in.text.end() || is_blank(*after)) && (hit == from || is_blank(hit[-1]));
    if (whole) break;
    hit = std::search(hit + 1, in.text.end(), end_marker.begin(), end_marker.end());
  }
  if (hit == in.text.end())
    in.text.fail_at_last_token("expected " + end_marker + " to close " + std::string(header) + ", found end of file");
  // Keep line numbers right in ASCII files: walk the scanner over the text.
  if (!in.binary) {
    for (;;) {
      in.text.skip_space();
      if (in.text.position() >= hit) break;
      in.text.read_word();
    }
  } else {
    in.text.jump_to(hit);
  }
  in.text.read_word();
}

inline Mesh_data read_gmsh_buffer(const std::string& path, std::span<const char> bytes) {
  Gmsh_input in(path, bytes);
  if (in.text.peek_word() != "$MeshFormat")
    in.text.fail_expected("$MeshFormat at the start of a Gmsh .msh file");
  in.text.read_word();
  std::string_view version = in.text.read_word();
  if (version != "4.1") {
    std::string shown = version.empty() ? std::string("end of file") : quote_token(version.data(), version.data() + version.size());
    in.text.fail_at_last_token("unsupported MSH format version " + shown +
                               ": expected 4.1 (convert with: gmsh file.msh -save -format msh41)");
  }
  std::int64_t file_type, data_size;
  if (!in.text.try_integer(file_type) || (file_type != 0 && file_type != 1))
    in.text.fail_expected("the file type after the version (0 ASCII, 1 binary)");
  if (!in.text.try_integer(data_size)) in.text.fail_expected("the data size after the file type");
  if (file_type == 1) {
    if (data_size != 8)
      in.text.fail_at_last_token("binary MSH with data size " + number(data_size) + ": expected 8 (64-bit size_t)");
    in.binary = true;
    in.text.report_byte_offsets(true);
    // The binary int 1 follows the new line of the format line.
    in.begin_section_data("the MSH format line");
    const char* p = in.text.position();
    if (in.text.end() - p < 4) in.text.fail("expected the binary integer 1 (byte order mark), found end of file");
    std::int32_t one;
    std::memcpy(&one, p, 4);
    if (one == 0x01000000) {
      in.swap = true;
    } else if (one != 1) {
      in.text.fail("expected the binary integer 1 (byte order mark) after the format line, found " + number(one));
    }
    in.text.jump_to(p + 4);
  }
  in.expect_word("$EndMeshFormat", " after the format line");

  Mesh_data m;
  Gmsh_entities entities;
  Gmsh_node_map map;
  bool have_nodes = false, have_elements = false;
  while (!in.text.at_end()) {
    std::string_view header = in.text.peek_word();
    if (header.empty() || header[0] != '$')
      in.text.fail_expected("a section header such as $Nodes or $Elements");
    in.text.read_word();
    if (header == "$PhysicalNames") {
      read_gmsh_physical_names(in, m);
    } else if (header == "$Entities") {
      entities = read_gmsh_entities(in);
    } else if (header == "$Nodes") {
      if (have_nodes) in.text.fail_at_last_token("a second $Nodes section: expected one");
      read_gmsh_nodes(in, m, map);
      have_nodes = true;
    } else if (header == "$Elements") {
      if (!have_nodes) in.text.fail_at_last_token("expected $Nodes before $Elements");
      if (have_elements) in.text.fail_at_last_token("a second $Elements section: expected one");
      read_gmsh_elements(in, m, map, entities);
      have_elements = true;
    } else if (header.size() > 4 && header.substr(0, 4) == "$End") {
      in.text.fail_at_last_token("unexpected " + std::string(header) + ": expected a section header");
    } else {
      skip_gmsh_section(in, header);
    }
  }
  if (!have_nodes) in.text.fail("expected a $Nodes section, found end of file");
  if (!have_elements) in.text.fail("expected an $Elements section, found end of file");
  return m;
}

}  // namespace detail

/// Reads a Gmsh MSH 4.1 file (ASCII or binary). Throws Error on bad input,
/// naming the file, the line (ASCII) or byte offset (binary) and what was
/// expected.
inline Mesh_data read_gmsh(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return detail::read_gmsh_buffer(path, bytes);
}

/// The same reader on the bytes of a file in memory; `name` stands for the
/// file in error messages. Never reads outside `bytes`.
inline Mesh_data read_gmsh_from_memory(std::span<const char> bytes, const std::string& name) {
  return detail::read_gmsh_buffer(name, bytes);
}

}  // namespace Anisotropic_remeshing_3::io

#endif
