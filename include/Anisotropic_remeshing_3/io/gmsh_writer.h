// Anisotropic_remeshing_3 — writing Gmsh MSH 4.1 files, ASCII and binary
// (write_gmsh). What is written and what is lost: io/gmsh.h.
#ifndef ANISOTROPIC_REMESHING_3_IO_GMSH_WRITER_H
#define ANISOTROPIC_REMESHING_3_IO_GMSH_WRITER_H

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


/// Writes either ASCII tokens separated by blanks or raw binary values.
class Gmsh_output {
 public:
  Gmsh_output(Atomic_output_file& out, bool binary) : out_(out), binary_(binary) {}
  void size(std::uint64_t v) {
    if (binary_) out_.put_binary<std::uint64_t>(v);
    else { out_.put_integer(v); out_.put(' '); }
  }
  void integer(int v) {
    if (binary_) out_.put_binary<std::int32_t>(v);
    else { out_.put_integer(v); out_.put(' '); }
  }
  void real(double v) {
    if (binary_) out_.put_binary<double>(v);
    else { out_.put_real(v); out_.put(' '); }
  }
  void end_line() { if (!binary_) out_.put('\n'); }
  void begin_section(const char* name) { out_.put(name); out_.put('\n'); }
  void end_section(const char* name) {
    if (binary_) out_.put('\n');  // binary data is followed by a new line
    out_.put(name);
    out_.put('\n');
  }

 private:
  Atomic_output_file& out_;
  bool binary_;
};

struct Gmsh_entity_out {
  int tag;
  int physical;
  std::array<double, 3> lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
  std::array<double, 3> hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  void add(const std::array<double, 3>& p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
};

/// Entities of one dimension: one per distinct reference, tags 1, 2, ...
/// in increasing reference order.
template <class Items>
std::vector<Gmsh_entity_out> gmsh_entities_by_ref(const Items& items, const std::vector<int>& refs,
                                                  const Mesh_data& m, std::map<int, std::size_t>& by_ref) {
  for (std::size_t i = 0; i < items.size(); ++i) by_ref.emplace(ref_or_zero(refs, i), 0);
  std::vector<Gmsh_entity_out> out;
  for (auto& [ref, slot] : by_ref) {
    slot = out.size();
    out.push_back({static_cast<int>(out.size()) + 1, ref});
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    Gmsh_entity_out& e = out[by_ref[ref_or_zero(refs, i)]];
    for (Index v : items[i]) e.add(m.points[v]);
  }
  return out;
}

inline void write_gmsh_file(Atomic_output_file& file, const Mesh_data& m, bool binary) {
  Gmsh_output out(file, binary);
  file.put("$MeshFormat\n4.1 ");
  file.put(binary ? "1 8\n" : "0 8\n");
  if (binary) {
    file.put_binary<std::int32_t>(1);
    file.put('\n');
  }
  file.put("$EndMeshFormat\n");

  // ---- physical names of the patches and subdomains that have one
  std::vector<std::pair<int, const std::pair<const int, std::string>*>> named;
  std::set<int> used_patches(m.triangle_refs.begin(), m.triangle_refs.end());
  std::set<int> used_subdomains(m.tetrahedron_refs.begin(), m.tetrahedron_refs.end());
  used_subdomains.insert(m.prism_refs.begin(), m.prism_refs.end());
  if (m.triangle_refs.empty() && !m.triangles.empty()) used_patches.insert(0);
  if (m.tetrahedron_refs.empty() && !m.tetrahedra.empty()) used_subdomains.insert(0);
  if (m.prism_refs.empty() && !m.prisms.empty()) used_subdomains.insert(0);
  for (const auto& entry : m.patch_names)
    if (used_patches.count(entry.first) && !entry.second.empty() && entry.second.find_first_of("\"\n") == std::string::npos)
      named.push_back({2, &entry});
  for (const auto& entry : m.subdomain_names)
    if (used_subdomains.count(entry.first) && !entry.second.empty() &&
        entry.second.find_first_of("\"\n") == std::string::npos)
      named.push_back({3, &entry});
  if (!named.empty()) {
    file.put("$PhysicalNames\n");
    file.put_integer(named.size());
    file.put('\n');
    for (const auto& [dim, entry] : named) {
      file.put_integer(dim);
      file.put(' ');
      file.put_integer(entry->first);
      file.put(" \"");
      file.put(entry->second);
      file.put("\"\n");
    }
    file.put("$EndPhysicalNames\n");
  }

  // ---- entities
  std::vector<Gmsh_entity_out> points;
  for (std::size_t i = 0; i < m.corners.size(); ++i) {
    Gmsh_entity_out e{static_cast<int>(i) + 1, ref_or_zero(m.point_refs, m.corners[i])};
    e.add(m.points[m.corners[i]]);
    points.push_back(e);
  }
  std::map<int, std::size_t> curve_of, surface_of, volume_of;
  std::vector<Gmsh_entity_out> curves = gmsh_entities_by_ref(m.edges, m.edge_refs, m, curve_of);
  std::vector<Gmsh_entity_out> surfaces = gmsh_entities_by_ref(m.triangles, m.triangle_refs, m, surface_of);
  std::vector<Gmsh_entity_out> volumes = gmsh_entities_by_ref(m.tetrahedra, m.tetrahedron_refs, m, volume_of);
  if (!m.prisms.empty()) {  // one volume entity per reference of the tets and prisms together
    std::vector<std::array<Index, 6>> cells(m.prisms);
    std::vector<int> refs(m.prism_refs);
    refs.resize(cells.size(), 0);
    for (std::size_t i = 0; i < m.tetrahedra.size(); ++i) {
      const auto& t = m.tetrahedra[i];
      cells.push_back({t[0], t[1], t[2], t[3], t[3], t[3]});
      refs.push_back(ref_or_zero(m.tetrahedron_refs, i));
    }
    volume_of.clear();
    volumes = gmsh_entities_by_ref(cells, refs, m, volume_of);
  }

  // The nodes need an entity to live in: the first of the highest dimension,
  // or a volume without physical tag when there are no elements at all.
  bool host_is_extra = false;
  int host_dim = 3, host_tag = 1;
  if (!volumes.empty()) host_dim = 3;
  else if (!surfaces.empty()) host_dim = 2;
  else if (!curves.empty()) host_dim = 1;
  else if (!points.empty()) host_dim = 0;
  else host_is_extra = !m.points.empty();

  out.begin_section("$Entities");
  out.size(points.size());
  out.size(curves.size());
  out.size(surfaces.size());
  out.size(volumes.size() + (host_is_extra ? 1 : 0));
  out.end_line();
  for (const Gmsh_entity_out& e : points) {
    out.integer(e.tag);
    for (int k = 0; k < 3; ++k) out.real(e.lo[k]);
    out.size(1);
    out.integer(e.physical);
    out.end_line();
  }
  auto write_entities = [&](const std::vector<Gmsh_entity_out>& list) {
    for (const Gmsh_entity_out& e : list) {
      out.integer(e.tag);
      for (int k = 0; k < 3; ++k) out.real(e.lo[k]);
      for (int k = 0; k < 3; ++k) out.real(e.hi[k]);
      out.size(1);
      out.integer(e.physical);
      out.size(0);  // bounding entities: not known, and not needed by readers
      out.end_line();
    }
  };
  write_entities(curves);
  write_entities(surfaces);
  write_entities(volumes);
  if (host_is_extra) {
    Gmsh_entity_out e{1, 0};
    for (const auto& p : m.points) e.add(p);
    out.integer(1);
    for (int k = 0; k < 3; ++k) out.real(e.lo[k]);
    for (int k = 0; k < 3; ++k) out.real(e.hi[k]);
    out.size(0);
    out.size(0);
    out.end_line();
  }
  out.end_section("$EndEntities");

  // ---- nodes: one block, tags 1..N
  const std::size_t n = m.points.size();
  out.begin_section("$Nodes");
  out.size(n == 0 ? 0 : 1);
  out.size(n);
  out.size(n == 0 ? 0 : 1);
  out.size(n);
  out.end_line();
  if (n != 0) {
    out.integer(host_dim);
    out.integer(host_tag);
    out.integer(0);
    out.size(n);
    out.end_line();
    for (std::size_t i = 0; i < n; ++i) {
      out.size(i + 1);
      out.end_line();
    }
    for (const auto& p : m.points) {
      for (double x : p) out.real(x);
      out.end_line();
    }
  }
  out.end_section("$EndNodes");

  // ---- elements: point, line, triangle, tetrahedron blocks, in input order
  struct Block {
    int dim, entity, type;
    std::size_t first, count;
  };
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < m.corners.size(); ++i) blocks.push_back({0, points[i].tag, 15, i, 1});
  auto runs = [&](int dim, int type, std::size_t size, const std::vector<int>& refs,
                  const std::vector<Gmsh_entity_out>& ents, std::map<int, std::size_t>& of) {
    std::size_t i = 0;
    while (i < size) {
      int ref = ref_or_zero(refs, i);
      std::size_t j = i + 1;
      while (j < size && ref_or_zero(refs, j) == ref) ++j;
      blocks.push_back({dim, ents[of[ref]].tag, type, i, j - i});
      i = j;
    }
  };
  runs(1, 1, m.edges.size(), m.edge_refs, curves, curve_of);
  runs(2, 2, m.triangles.size(), m.triangle_refs, surfaces, surface_of);
  runs(3, 4, m.tetrahedra.size(), m.tetrahedron_refs, volumes, volume_of);
  runs(3, 6, m.prisms.size(), m.prism_refs, volumes, volume_of);
  const std::size_t total =
      m.corners.size() + m.edges.size() + m.triangles.size() + m.tetrahedra.size() + m.prisms.size();
  out.begin_section("$Elements");
  out.size(blocks.size());
  out.size(total);
  out.size(total == 0 ? 0 : 1);
  out.size(total);
  out.end_line();
  std::uint64_t tag = 1;
  for (const Block& b : blocks) {
    out.integer(b.dim);
    out.integer(b.entity);
    out.integer(b.type);
    out.size(b.count);
    out.end_line();
    for (std::size_t i = b.first; i < b.first + b.count; ++i) {
      out.size(tag++);
      switch (b.type) {
        case 15: out.size(std::uint64_t(m.corners[i]) + 1); break;
        case 1: for (Index v : m.edges[i]) out.size(std::uint64_t(v) + 1); break;
        case 2: for (Index v : m.triangles[i]) out.size(std::uint64_t(v) + 1); break;
        case 6: for (Index v : m.prisms[i]) out.size(std::uint64_t(v) + 1); break;
        default: for (Index v : m.tetrahedra[i]) out.size(std::uint64_t(v) + 1); break;
      }
      out.end_line();
    }
  }
  out.end_section("$EndElements");
}

}  // namespace detail

/// Writes a Gmsh MSH 4.1 file (ASCII, or binary with `binary`) through a
/// temporary file renamed on success.
inline void write_gmsh(const std::string& path, const Mesh_data& mesh, bool binary = false) {
  detail::check_writable(mesh, path);
  Atomic_output_file out(path);
  detail::write_gmsh_file(out, mesh, binary);
  out.commit();
}

}  // namespace Anisotropic_remeshing_3::io

#endif
