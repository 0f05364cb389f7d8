// Anisotropic_remeshing_3 — CGAL triangulations from and to plain records, and
// their full check: build_triangulation(), triangulation_to_mesh_data(),
// is_valid_triangulation().
#ifndef ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_CONVERSION_H
#define ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_CONVERSION_H

#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3_mesh.h>
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_3.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Fills `tr` (cleared first) with the tetrahedra of `data`, which must fill
/// their convex hull (the infinite cells are built on its outer faces): the
/// cells get subdomain index = their reference, or `subdomain_of_ref_0` for
/// reference 0 (index 0 is the outside for CGAL); boundary facets given as
/// triangles get their reference as surface patch index, on both sides.
/// Throws Error for a face in more than two tetrahedra or a non-convex hull.
template <class Tr>
void build_triangulation(const Mesh_data& data, Tr& tr, int subdomain_of_ref_0 = 1) {
  using Vertex_handle = typename Tr::Vertex_handle;
  using Cell_handle = typename Tr::Cell_handle;
  using Cell = typename Tr::Triangulation_data_structure::Cell;
  using Subdomain_index = typename Cell::Subdomain_index;
  using Surface_patch_index = typename Cell::Surface_patch_index;
  using Bare = typename Tr::Geom_traits::Point_3;
  using internal::cgal_backend::Handle_key;
  using internal::cgal_backend::handle_key;
  auto& tds = tr.tds();
  tds.clear();
  const Vertex_handle inf = tds.create_vertex();
  tr.set_infinite_vertex(inf);
  tds.set_dimension(3);
  std::vector<Vertex_handle> vh;
  vh.reserve(data.points.size());
  for (const auto& p : data.points) {
    vh.push_back(tds.create_vertex());
    vh.back()->set_point(typename Tr::Point(Bare(p[0], p[1], p[2])));
  }
  struct Open {
    Handle_key key;
    Cell_handle cell;
    int index;
  };
  std::vector<Open> open;
  std::vector<Cell_handle> cells;
  for (std::size_t t = 0; t < data.tetrahedra.size(); ++t) {
    const auto& tv = data.tetrahedra[t];
    for (Index v : tv)
      if (v >= vh.size()) throw Error("build_triangulation: tetrahedron " + std::to_string(t + 1) + " has a vertex out of range");
    const Cell_handle c = tds.create_cell(vh[tv[0]], vh[tv[1]], vh[tv[2]], vh[tv[3]]);
    const int ref = t < data.tetrahedron_refs.size() ? data.tetrahedron_refs[t] : 0;
    c->set_subdomain_index(Subdomain_index(ref != 0 ? ref : subdomain_of_ref_0));
    cells.push_back(c);
    for (int i = 0; i < 4; ++i)
      open.push_back({handle_key(c->vertex((i + 1) & 3), c->vertex((i + 2) & 3), c->vertex((i + 3) & 3)), c, i});
    for (int k = 0; k < 4; ++k) c->vertex(k)->set_cell(c);
  }
  auto by_key = [](const Open& x, const Open& y) { return x.key < y.key; };
  std::sort(open.begin(), open.end(), by_key);
  std::vector<Open> infinite_open;
  for (std::size_t i = 0; i < open.size();) {
    std::size_t j = i + 1;
    while (j < open.size() && open[j].key == open[i].key) ++j;
    if (j - i > 2) throw Error("build_triangulation: a face is shared by more than two tetrahedra");
    if (j - i == 2) {
      open[i].cell->set_neighbor(open[i].index, open[i + 1].cell);
      open[i + 1].cell->set_neighbor(open[i + 1].index, open[i].cell);
    } else {
      // An outer face: an infinite cell on the other side, oppositely oriented.
      const Cell_handle c = open[i].cell;
      const int k = open[i].index;
      std::array<Vertex_handle, 4> v = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)};
      v[k] = inf;
      std::swap(v[(k + 1) & 3], v[(k + 2) & 3]);
      const Cell_handle n = tds.create_cell(v[0], v[1], v[2], v[3]);
      n->set_subdomain_index(Subdomain_index());
      c->set_neighbor(k, n);
      n->set_neighbor(k, c);
      inf->set_cell(n);
      for (int f = 0; f < 4; ++f)
        if (f != k) infinite_open.push_back({handle_key(v[(f + 1) & 3], v[(f + 2) & 3], v[(f + 3) & 3]), n, f});
    }
    i = j;
  }
  std::sort(infinite_open.begin(), infinite_open.end(), by_key);
  for (std::size_t i = 0; i < infinite_open.size(); i += 2) {
    if (i + 1 >= infinite_open.size() || infinite_open[i].key != infinite_open[i + 1].key ||
        (i + 2 < infinite_open.size() && infinite_open[i + 2].key == infinite_open[i].key))
      throw Error("build_triangulation: the outer boundary is not a closed manifold surface");
    const Open &x = infinite_open[i], &y = infinite_open[i + 1];
    x.cell->set_neighbor(x.index, y.cell);
    y.cell->set_neighbor(y.index, x.cell);
    // Convexity across the hull edge: y's finite apex is not beyond x's hull facet.
    const int ix = x.cell->index(inf), iy = y.cell->index(inf);
    const Vertex_handle apex = y.cell->vertex(x.index == ix ? iy : y.index);  // y's vertex off the shared facet
    std::array<Vector_3, 4> q;
    for (int k = 0; k < 4; ++k)
      q[k] = internal::cgal_backend::to_vector(k == ix ? apex->point() : x.cell->vertex(k)->point());
    if (apex != inf && Anisotropic_remeshing_3::orientation(q[0], q[1], q[2], q[3]) == CGAL::POSITIVE)
      throw Error("build_triangulation: the tetrahedra do not fill their convex hull (the outer boundary is not convex)");
  }
  // Surface patch indices of the given triangles, on both sides.
  std::vector<std::pair<Handle_key, int>> tris;
  for (std::size_t i = 0; i < data.triangles.size(); ++i) {
    const auto& t = data.triangles[i];
    if (t[0] >= vh.size() || t[1] >= vh.size() || t[2] >= vh.size())
      throw Error("build_triangulation: triangle " + std::to_string(i + 1) + " has a vertex out of range");
    tris.push_back({handle_key(vh[t[0]], vh[t[1]], vh[t[2]]), i < data.triangle_refs.size() ? data.triangle_refs[i] : 0});
  }
  std::sort(tris.begin(), tris.end());
  for (const Cell_handle& c : cells)
    for (int i = 0; i < 4; ++i) {
      const Handle_key k = handle_key(c->vertex((i + 1) & 3), c->vertex((i + 2) & 3), c->vertex((i + 3) & 3));
      auto it = std::lower_bound(tris.begin(), tris.end(), std::pair(k, INT_MIN));
      if (it == tris.end() || it->first != k) continue;
      const Cell_handle n = c->neighbor(i);
      const int sa = int(c->subdomain_index()), sb = int(n->subdomain_index());
      const Surface_patch_index spi = internal::cgal_backend::make_patch_index<Surface_patch_index>(it->second, sa, sb);
      c->set_surface_patch_index(i, spi);
      n->set_surface_patch_index(n->index(c), spi);
    }
}

/// A full check of a CGAL triangulation: Triangulation_3::is_valid() (the
/// data structure: adjacency, orientation consistency, Euler relation; it
/// does not report badly oriented cells in its result when CGAL's assertions
/// are off) and the exact orientation of every finite cell. For a
/// Delaunay or regular triangulation (Mesh_3's), the Triangulation_3 level
/// is checked: an anisotropic mesh is not Delaunay, by design.
/// `message`, when given, receives what is wrong.
template <class Tr>
bool is_valid_triangulation(const Tr& tr, std::string* message = nullptr) {
  auto fail = [&](const std::string& m) {
    if (message) *message = m;
    return false;
  };
  using Base = CGAL::Triangulation_3<typename Tr::Geom_traits, typename Tr::Triangulation_data_structure>;
  bool valid;
  if constexpr (std::is_base_of_v<Base, Tr>) valid = static_cast<const Base&>(tr).is_valid();
  else valid = tr.is_valid();
  if (!valid) return fail("Triangulation_3::is_valid() is false (data structure)");
  std::size_t k = 0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c, ++k) {
    std::array<Vector_3, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = internal::cgal_backend::to_vector(c->vertex(i)->point());
    if (Anisotropic_remeshing_3::orientation(q[0], q[1], q[2], q[3]) != CGAL::POSITIVE)
      return fail("finite cell " + std::to_string(k + 1) + " is not positively oriented");
  }
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    if (!v->cell()->has_vertex(v)) return fail("a vertex's cell does not hold it");
  return true;
}

/// The domain of a triangulation (its finite cells of non-zero subdomain
/// index) as plain records, read from the triangulation alone (no adaptor
/// needed, e.g. to write a C3t3 after adaptation): points of the vertices of
/// domain cells, cells with their subdomain index as reference, and each
/// boundary facet (between different indices) once, oriented out of the cell
/// of lower index, with its surface patch index as reference (the value for
/// integral indices; else 1, 2, ... in order of first appearance, 0 for
/// facets without one).
template <class Tr>
Mesh_data triangulation_to_mesh_data(const Tr& tr) {
  using Cell = typename Tr::Triangulation_data_structure::Cell;
  using Subdomain_index = typename Cell::Subdomain_index;
  using Surface_patch_index = typename Cell::Surface_patch_index;
  Mesh_data d;
  std::unordered_map<std::uintptr_t, Index> index;
  std::map<Surface_patch_index, int> id_of;
  auto domain = [&](auto c) { return !tr.is_infinite(c) && c->subdomain_index() != Subdomain_index(); };
  auto vertex = [&](auto h) {
    auto [it, inserted] = index.emplace(internal::cgal_backend::address(h), Index(d.points.size()));
    if (inserted) {
      const Vector_3 p = internal::cgal_backend::to_vector(h->point());
      d.points.push_back({p[0], p[1], p[2]});
      d.point_refs.push_back(0);
    }
    return it->second;
  };
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    if (!domain(c)) continue;
    d.tetrahedra.push_back({vertex(c->vertex(0)), vertex(c->vertex(1)), vertex(c->vertex(2)), vertex(c->vertex(3))});
    d.tetrahedron_refs.push_back(int(c->subdomain_index()));
    for (int i = 0; i < 4; ++i) {
      const auto n = c->neighbor(i);
      const int sc = int(c->subdomain_index()), sn = domain(n) ? int(n->subdomain_index()) : 0;
      if (sc == sn || (domain(n) && sn < sc)) continue;  // not boundary, or written from the other side
      const Surface_patch_index spi = c->surface_patch_index(i);
      int ref = 0;
      if (spi != Surface_patch_index()) {
        if constexpr (std::is_arithmetic_v<Surface_patch_index>) {
          ref = int(spi);
        } else {
          auto it = id_of.find(spi);
          if (it == id_of.end()) it = id_of.emplace(spi, int(id_of.size()) + 1).first;
          ref = it->second;
        }
      }
      const auto& f = tet_face_vertices[i];
      d.triangles.push_back({vertex(c->vertex(f[0])), vertex(c->vertex(f[1])), vertex(c->vertex(f[2]))});
      d.triangle_refs.push_back(ref);
    }
  }
  return d;
}

}  // namespace Anisotropic_remeshing_3

#endif
