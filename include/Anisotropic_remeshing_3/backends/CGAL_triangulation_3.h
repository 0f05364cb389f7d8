// Anisotropic_remeshing_3 — the CGAL backend: a model of Remeshable_mesh_3
// over a CGAL Triangulation_3 whose cells carry a subdomain index, adapted in
// place.
//
//   CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K> tr = ...;
//   ar3::Triangulation_3_mesh<decltype(tr)> mesh(tr);
//   ar3::adapt(mesh, field);                      // tr is the adapted mesh
//
//   C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
//   ar3::Mesh_complex_3_mesh<C3t3> mesh(c3t3);    // the same, plus the complex
//   ar3::adapt(mesh, field);                      // (features, counts) kept in sync
//
// The domain is the set of finite cells of non-default subdomain index (not
// 0); its boundary is the set of facets between cells of different indices
// (the infinite cells count as index 0). Cells of index 0 inside the convex
// hull and the infinite cells are the *exterior*: they are not remeshed, but
// they follow every change of the domain boundary, so the triangulation is a
// valid CGAL triangulation after every operation:
// - splitting a boundary edge splits the exterior cells around it too;
// - collapsing a boundary vertex re-attaches its exterior cells as well
//   (refused unless the link condition holds in the whole triangulation and
//   every re-attached finite exterior cell stays positive);
// - moving a boundary vertex is refused if a finite exterior cell would not
//   stay positive.
// The operators ask through the optional members accepts_cavity(),
// cavity_committed() and accepts_move() (doc/concepts.md).
//
// Indices. Domain vertices and cells are named by 32-bit indices, kept in side
// tables (handle, point, class, incident cell; the 4 vertex indices, 4
// neighbour indices, 4 patch ids and the subdomain of each cell) that mirror
// the triangulation: every add_tet()/remove_tet()/set_neighbor() creates,
// deletes or links a CGAL cell at once (tds().create_cell, delete_cell,
// Cell::set_neighbor), every add_vertex()/set_point() a CGAL vertex. The
// operators read the side tables only (no handle chasing, no hashing).
// compact() drops dead slots and writes what is not mirrored at once: the
// surface patch index of each boundary facet (both sides) and the vertex
// dimension (3 interior, 2 surface, 1 ridge, 0 corner).
//
// Patch ids. A facet's Surface_patch_index becomes the integer patch id (the
// value itself when the index is an integer, else the order of first
// appearance, from 1); boundary facets without one get patches derived as
// Tet_mesh_3 derives them (connected regions between ridges), written back as
// the integer (integral index types) or as the pair of subdomain indices
// (std::pair, as Mesh_3's labeled domains use). Vertex classes and ridges are
// derived from the boundary by Tet_mesh_3's classification, plus the given
// features (for a C3t3: its edges and corners in complex).
#ifndef ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_H
#define ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>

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

namespace internal::cgal_backend {

/// Coordinates of a CGAL point or weighted point.
template <class P>
Vector_3 to_vector(const P& p) {
  if constexpr (requires { p.point(); p.weight(); })
    return Vector_3(CGAL::to_double(p.point().x()), CGAL::to_double(p.point().y()), CGAL::to_double(p.point().z()));
  else
    return Vector_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}

inline CGAL::Orientation orientation(const Vector_3& a, const Vector_3& b, const Vector_3& c, const Vector_3& d) {
  using P = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  return CGAL::orientation(P(a[0], a[1], a[2]), P(b[0], b[1], b[2]), P(c[0], c[1], c[2]), P(d[0], d[1], d[2]));
}

/// A facet named by its three vertices (addresses, sorted).
using Handle_key = std::array<std::uintptr_t, 3>;
template <class VH>
Handle_key handle_key(const VH& a, const VH& b, const VH& c) {
  Handle_key k = {reinterpret_cast<std::uintptr_t>(&*a), reinterpret_cast<std::uintptr_t>(&*b),
                  reinterpret_cast<std::uintptr_t>(&*c)};
  std::sort(k.begin(), k.end());
  return k;
}
template <class VH>
std::uintptr_t address(const VH& v) {
  return reinterpret_cast<std::uintptr_t>(&*v);
}

/// The Surface_patch_index written for patch `id` between subdomains sa and sb.
template <class SPI>
SPI make_patch_index(int id, int sa, int sb) {
  if constexpr (std::is_arithmetic_v<SPI>)
    return SPI(id);
  else if constexpr (requires { SPI(sa, sb); })
    return SPI(std::min(sa, sb), std::max(sa, sb));
  else
    return SPI();
}

}  // namespace internal::cgal_backend

/// Remeshable_mesh_3 over a CGAL triangulation `Tr` (Triangulation_3 or a
/// derived class: Regular_triangulation_3 as Mesh_3 builds it,
/// Tetrahedral_remeshing::Remeshing_triangulation_3) whose cells model
/// MeshCellBase_3 (subdomain_index(), set_subdomain_index(),
/// surface_patch_index(i), set_surface_patch_index(i, index)); in dimension 3.
/// The triangulation is changed in place; see the top of this file.
template <class Tr>
class Triangulation_3_mesh : public internal::Mesh_tables_3 {
 public:
  using Triangulation = Tr;
  using Tds = typename Tr::Triangulation_data_structure;
  using Vertex_handle = typename Tr::Vertex_handle;
  using Cell_handle = typename Tr::Cell_handle;
  using Cell = typename Tds::Cell;
  using Subdomain_index = typename Cell::Subdomain_index;
  using Surface_patch_index = typename Cell::Surface_patch_index;
  using Vertex = Index;
  using Tet = Index;

  /// A feature edge (ridge) given by its two vertices and a reference.
  struct Feature_edge {
    Vertex_handle a, b;
    int ref = 0;
  };

  /// Reads the domain of `tr`: its cells, boundary, patches, and vertex
  /// classes (from the boundary, the given feature edges and corners).
  /// Throws Error when `tr` is not of dimension 3 or has no domain cell.
  explicit Triangulation_3_mesh(Tr& tr, std::span<const Feature_edge> features = {},
                                std::span<const Vertex_handle> corners = {}, const Classification_options& options = {})
      : tr_(tr) {
    init(features, corners, options);
  }

  Triangulation_3_mesh(const Triangulation_3_mesh&) = delete;
  Triangulation_3_mesh& operator=(const Triangulation_3_mesh&) = delete;

  Tr& triangulation() { return tr_; }
  const Tr& triangulation() const { return tr_; }
  Vertex_handle vertex_handle(Vertex v) const { return vh_[v]; }
  Cell_handle cell_handle(Tet t) const { return ch_[t]; }
  static bool is_domain_cell(const Tr& tr, Cell_handle c) {
    return !tr.is_infinite(c) && c->subdomain_index() != Subdomain_index();
  }

  // ---- changes, mirrored in the triangulation (the reading side is Mesh_tables_3's) ----
  void set_point(Vertex v, const Vector_3& p) {
    points_[v] = p;
    vh_[v]->set_point(make_point(p));
  }
  void set_incident_tet(Vertex v, Tet t) {
    vertex_tet_[v] = t;
    if (t != invalid_index) vh_[v]->set_cell(ch_[t]);
  }
  Vertex add_vertex(const Vector_3& p, Vertex_class c) {
    const Vertex_handle h = tr_.tds().create_vertex();
    h->set_point(make_point(p));
    set_dimension(h, c);
    const Vertex v = claim_vertex(p, c);
    if (v == vh_.size()) vh_.push_back(h);
    else vh_[v] = h;
    return v;
  }
  void remove_vertex(Vertex v) {
    tr_.tds().delete_vertex(vh_[v]);
    vh_[v] = Vertex_handle();
    release_vertex(v);
  }

  /// Links face i of t to n in the side table and in the triangulation. With
  /// n = invalid_index the face faces the exterior: it is glued back to the
  /// exterior cell that faced it before the current cavity (same vertices),
  /// or waits for cavity_committed(), which re-triangulates the exterior.
  void set_neighbor(Tet t, int i, Tet n) {
    neighbors_[t][i] = n;
    const Cell_handle c = ch_[t];
    if (n != invalid_index) {
      c->set_neighbor(i, ch_[n]);
      return;
    }
    const auto key = face_handle_key(t, i);
    for (const Removed_face& r : removed_faces_)
      if (r.key == key) {
        c->set_neighbor(i, r.cell);
        r.cell->set_neighbor(r.index, c);
        return;
      }
    c->set_neighbor(i, Cell_handle());
    pending_.push_back({key, t, i});
  }

  Tet add_tet(const std::array<Index, 4>& v, int subdomain) {
    const Cell_handle c = tr_.tds().create_cell(vh_[v[0]], vh_[v[1]], vh_[v[2]], vh_[v[3]]);
    c->set_subdomain_index(Subdomain_index(subdomain));
    const Tet t = claim_tet(v, subdomain);
    if (t == ch_.size()) ch_.push_back(c);
    else ch_[t] = c;
    return t;
  }
  void remove_tet(Tet t) {
    const Cell_handle c = ch_[t];
    for (int i = 0; i < 4; ++i)
      if (neighbors_[t][i] == invalid_index) {
        const Cell_handle e = c->neighbor(i);
        if (e != Cell_handle()) removed_faces_.push_back({face_handle_key(t, i), e, e->index(c)});
      }
    tr_.tds().delete_cell(c);
    ch_[t] = Cell_handle();
    release_tet(t);
  }

  // ---- the exterior (optional members the operators call) ----------------------------

  /// Called by Cavity::plan on a conforming plan: plans the change of the
  /// exterior cells that a change of the domain boundary needs and returns
  /// false when it would not be valid there.
  bool accepts_cavity(std::span<const Index> old_tets, std::span<const New_tet> new_tets,
                      std::pair<Index, Index> renamed) const {
    plan_.clear();
    removed_faces_.clear();
    pending_.clear();
    bool touches = false;
    for (Index t : old_tets)
      for (int i = 0; i < 4 && !touches; ++i)
        if (neighbors_[t][i] == invalid_index) touches = true;
    if (!touches) return true;
    return plan_exterior(old_tets, new_tets, renamed);
  }

  /// Called at the end of Cavity::commit: applies the planned exterior change.
  void cavity_committed() {
    if (plan_.active) apply_exterior_plan();
    else if (!pending_.empty())
      throw Error("Triangulation_3_mesh: a boundary face was created without an exterior plan (internal error)");
    plan_.clear();
    removed_faces_.clear();
    pending_.clear();
  }

  /// Called by smooth_vertex before a move: the finite exterior cells at v
  /// must stay positive.
  bool accepts_move(Vertex v, const Vector_3& p) const {
    if (vertex_class_[v] == Vertex_class::interior) return true;
    const Vertex_handle h = vh_[v];
    cells_scratch_.clear();
    tr_.tds().incident_cells(h, std::back_inserter(cells_scratch_));
    for (const Cell_handle& c : cells_scratch_) {
      if (tr_.is_infinite(c) || is_domain_cell(tr_, c)) continue;
      std::array<Vector_3, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = c->vertex(k) == h ? p : point_of(c->vertex(k));
      if (internal::cgal_backend::orientation(q[0], q[1], q[2], q[3]) != CGAL::POSITIVE) return false;
    }
    return true;
  }

  // ---- renumbering ---------------------------------------------------------------------

  /// Drops dead slots, renumbers as Tet_mesh_3::compact does, and writes the
  /// surface patch indices and vertex dimensions into the triangulation.
  /// Returns the old-to-new vertex map.
  std::vector<Index> compact() {
    // The order of Tet_mesh_3::compact (so both backends run the same
    // operations in the same order on the same input).
    std::vector<Vertex> vertex_order;
    std::vector<Tet> tet_order;
    std::vector<Index> vmap = compact_tables(vertex_order, tet_order);
    permute(vh_, vertex_order);
    permute(ch_, tet_order);
    write_attributes();
    return vmap;
  }

  /// Writes the patch ids of every domain facet (and of the exterior side of
  /// boundary facets) as Surface_patch_index, and the vertex dimensions.
  void write_attributes() {
    for (Tet t = 0; t < tets_.size(); ++t) {
      if (!is_tet_alive(t)) continue;
      const Cell_handle c = ch_[t];
      for (int i = 0; i < 4; ++i) {
        const int patch = face_patch_[t][i];
        const Surface_patch_index spi = patch == no_patch ? Surface_patch_index() : patch_index(t, i);
        c->set_surface_patch_index(i, spi);
        if (neighbors_[t][i] == invalid_index) {
          const Cell_handle e = c->neighbor(i);
          e->set_surface_patch_index(e->index(c), spi);
        }
      }
    }
    for (Vertex v = 0; v < points_.size(); ++v)
      if (vertex_alive_[v]) set_dimension(vh_[v], vertex_class_[v]);
  }

  /// The Surface_patch_index that patch id `patch` is written as.
  Surface_patch_index patch_index_of(int patch) const {
    auto it = patch_index_.find(patch);
    return it == patch_index_.end() ? Surface_patch_index() : it->second;
  }

  // ---- conversion -------------------------------------------------------------------

  /// The domain as plain records, as Tet_mesh_3::to_mesh_data writes them
  /// (points of the live domain vertices in index order, cells with their
  /// subdomain, each boundary facet once with its patch id, ridges, corners).
  Mesh_data to_mesh_data() const { return tables_to_mesh_data(nullptr, nullptr); }

 private:
  struct Removed_face {
    internal::cgal_backend::Handle_key key;
    Cell_handle cell;  // the exterior cell
    int index;         // the facet's index in it
  };
  struct Pending_face {
    internal::cgal_backend::Handle_key key;
    Tet tet;
    int face;
  };
  struct Exterior_facet {  // an existing cell's facet bounding the exterior cavity
    internal::cgal_backend::Handle_key key;
    Cell_handle cell;
    int index;
  };
  struct Exterior_plan {
    bool active = false;
    std::vector<Cell_handle> removed;                 // exterior cells replaced
    std::vector<std::array<Vertex_handle, 4>> cells;  // their replacements
    std::vector<Subdomain_index> subdomains;
    std::vector<Exterior_facet> rim;  // facets of cells kept, bounding the exterior cavity
    std::vector<internal::cgal_backend::Handle_key> new_boundary;  // domain faces newly facing the exterior
    void clear() {
      active = false;
      removed.clear(), cells.clear(), subdomains.clear(), rim.clear(), new_boundary.clear();
    }
  };

  static typename Tr::Point make_point(const Vector_3& p) {
    using Bare = typename Tr::Geom_traits::Point_3;
    return typename Tr::Point(Bare(p[0], p[1], p[2]));
  }
  static void set_dimension(const Vertex_handle& h, Vertex_class c) {
    if constexpr (requires { h->set_dimension(3); }) h->set_dimension(3 - int(c));
  }
  Vector_3 point_of(const Vertex_handle& h) const { return internal::cgal_backend::to_vector(h->point()); }

  internal::cgal_backend::Handle_key face_handle_key(Tet t, int i) const {
    const auto& f = tet_face_vertices[i];
    const auto& tv = tets_[t];
    return internal::cgal_backend::handle_key(vh_[tv[f[0]]], vh_[tv[f[1]]], vh_[tv[f[2]]]);
  }

  /// Surface_patch_index of face i of t, made (and remembered) for derived ids.
  Surface_patch_index patch_index(Tet t, int i) {
    const int patch = face_patch_[t][i];
    auto it = patch_index_.find(patch);
    if (it != patch_index_.end()) return it->second;
    const Tet n = neighbors_[t][i];
    const int other = n == invalid_index ? 0 : subdomain_[n];
    const Surface_patch_index spi =
        internal::cgal_backend::make_patch_index<Surface_patch_index>(patch, subdomain_[t], other);
    patch_index_.emplace(patch, spi);
    return spi;
  }

  void init(std::span<const Feature_edge> features, std::span<const Vertex_handle> corners,
            const Classification_options& options) {
    if (tr_.dimension() != 3) throw Error("Triangulation_3_mesh: the triangulation must be of dimension 3");
    std::unordered_map<std::uintptr_t, Index> vertex_index, cell_index;
    Mesh_data d;
    for (auto c = tr_.finite_cells_begin(); c != tr_.finite_cells_end(); ++c) {
      const Cell_handle ch = c;
      if (ch->subdomain_index() == Subdomain_index()) continue;
      cell_index.emplace(internal::cgal_backend::address(ch), Index(ch_.size()));
      ch_.push_back(ch);
    }
    if (ch_.empty()) throw Error("Triangulation_3_mesh: no cell has a non-zero subdomain index (empty domain)");
    for (const Cell_handle& c : ch_) {
      std::array<Index, 4> tv;
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle h = c->vertex(k);
        auto [it, inserted] = vertex_index.emplace(internal::cgal_backend::address(h), Index(vh_.size()));
        if (inserted) {
          vh_.push_back(h);
          d.points.push_back({0, 0, 0});
          const Vector_3 p = point_of(h);
          d.points.back() = {p[0], p[1], p[2]};
        }
        tv[k] = it->second;
      }
      d.tetrahedra.push_back(tv);
      d.tetrahedron_refs.push_back(int(c->subdomain_index()));
    }
    // Boundary facets with a surface patch index: given triangles.
    std::map<Surface_patch_index, int> id_of;
    for (Index t = 0; t < ch_.size(); ++t) {
      const Cell_handle c = ch_[t];
      for (int i = 0; i < 4; ++i) {
        const Cell_handle n = c->neighbor(i);
        const bool n_domain = is_domain_cell(tr_, n);
        if (n_domain && n->subdomain_index() == c->subdomain_index()) continue;
        if (n_domain && cell_index.at(internal::cgal_backend::address(n)) < t) continue;  // once
        const Surface_patch_index spi = c->surface_patch_index(i);
        if (spi == Surface_patch_index()) continue;  // derived later
        int id;
        if constexpr (std::is_arithmetic_v<Surface_patch_index>) {
          id = int(spi);
        } else {
          auto it = id_of.find(spi);
          if (it == id_of.end()) it = id_of.emplace(spi, int(id_of.size()) + 1).first;
          id = it->second;
        }
        patch_index_.emplace(id, spi);
        const auto& f = tet_face_vertices[i];
        const auto& tv = d.tetrahedra[t];
        d.triangles.push_back({tv[f[0]], tv[f[1]], tv[f[2]]});
        d.triangle_refs.push_back(id);
      }
    }
    for (const Feature_edge& e : features) {
      auto ia = vertex_index.find(internal::cgal_backend::address(e.a));
      auto ib = vertex_index.find(internal::cgal_backend::address(e.b));
      if (ia == vertex_index.end() || ib == vertex_index.end()) continue;  // not on the domain
      d.ridges.push_back(Index(d.edges.size()));
      d.edges.push_back({ia->second, ib->second});
      d.edge_refs.push_back(e.ref);
    }
    for (const Vertex_handle& h : corners) {
      auto it = vertex_index.find(internal::cgal_backend::address(h));
      if (it != vertex_index.end()) d.corners.push_back(it->second);
    }
    // The library's classification (patches for facets without one, ridges, corners).
    const Tet_mesh_3 classified(d, options);
    const std::size_t nv = vh_.size(), nt = ch_.size();
    points_.resize(nv), vertex_class_.resize(nv), vertex_tet_.resize(nv), vertex_alive_.assign(nv, 1);
    for (Vertex v = 0; v < nv; ++v) {
      points_[v] = classified.point(v);
      vertex_class_[v] = classified.vertex_class(v);
      vertex_tet_[v] = classified.incident_tet(v);
      vh_[v]->set_cell(ch_[vertex_tet_[v]]);
    }
    tets_.resize(nt), neighbors_.resize(nt), face_patch_.resize(nt), subdomain_.resize(nt);
    for (Tet t = 0; t < nt; ++t) {
      tets_[t] = d.tetrahedra[t];
      subdomain_[t] = d.tetrahedron_refs[t];
      for (int i = 0; i < 4; ++i) {
        face_patch_[t][i] = classified.face_patch(t, i);
        const Cell_handle n = ch_[t]->neighbor(i);
        neighbors_[t][i] =
            is_domain_cell(tr_, n) ? cell_index.at(internal::cgal_backend::address(n)) : invalid_index;
      }
    }
    feature_edges_ = classified.feature_edges();
    marks_.assign(nt, 0);
  }

  /// Exterior cells that an operation on the domain boundary changes, and
  /// their replacements; false when the result would not be valid.
  bool plan_exterior(std::span<const Index> old_tets, std::span<const New_tet> new_tets,
                     std::pair<Index, Index> renamed) const {
    using internal::cgal_backend::Handle_key;
    using internal::cgal_backend::handle_key;
    // Faces after the change around the cavity: new cell faces, and faces of
    // domain cells outside the cavity that bound it. Those seen once face the
    // exterior; old exterior-facing faces not among them are dropped.
    std::vector<Handle_key> after;
    std::vector<Index> sorted_old(old_tets.begin(), old_tets.end());
    std::sort(sorted_old.begin(), sorted_old.end());
    auto in_cavity = [&](Index t) { return std::binary_search(sorted_old.begin(), sorted_old.end(), t); };
    std::vector<Handle_key> old_outer;
    for (Index t : old_tets)
      for (int i = 0; i < 4; ++i) {
        const Index n = neighbors_[t][i];
        if (n == invalid_index) old_outer.push_back(face_handle_key(t, i));
        else if (!in_cavity(n)) after.push_back(face_handle_key(t, i));  // renamed faces never bound the cavity here
      }
    for (const New_tet& nt : new_tets)
      for (int i = 0; i < 4; ++i) {
        const auto& f = tet_face_vertices[i];
        after.push_back(handle_key(vh_[nt.vertices[f[0]]], vh_[nt.vertices[f[1]]], vh_[nt.vertices[f[2]]]));
      }
    std::sort(after.begin(), after.end());
    std::sort(old_outer.begin(), old_outer.end());
    std::vector<Handle_key> once, dropped;
    for (std::size_t i = 0; i < after.size();) {
      std::size_t j = i + 1;
      while (j < after.size() && after[j] == after[i]) ++j;
      if (j - i == 1 && !std::binary_search(old_outer.begin(), old_outer.end(), after[i])) once.push_back(after[i]);
      i = j;
    }
    for (const Handle_key& k : old_outer)
      if (!std::binary_search(after.begin(), after.end(), k)) dropped.push_back(k);
    if (once.empty() && dropped.empty()) return true;  // the boundary is kept face by face

    const Tds& tds = tr_.tds();
    std::vector<Cell_handle> exterior;
    std::vector<std::array<Vertex_handle, 4>> cells;
    std::vector<Subdomain_index> subdomains;
    if (renamed.first != invalid_index) {
      // Collapse of a onto b: the exterior cells at a are re-attached to b.
      const Vertex_handle a = vh_[renamed.first], b = vh_[renamed.second];
      if (!link_condition(a, b)) return false;
      cells_scratch_.clear();
      tds.incident_cells(a, std::back_inserter(cells_scratch_));
      for (const Cell_handle& c : cells_scratch_) {
        if (is_domain_cell(tr_, c)) continue;
        exterior.push_back(c);
        if (c->has_vertex(b)) continue;  // flattened
        std::array<Vertex_handle, 4> v;
        for (int k = 0; k < 4; ++k) v[k] = c->vertex(k) == a ? b : c->vertex(k);
        cells.push_back(v), subdomains.push_back(c->subdomain_index());
      }
    } else {
      // Split of edge (a, b) at m: the exterior cells around it are cut in two.
      Index m = invalid_index;
      for (const New_tet& nt : new_tets)
        for (Index v : nt.vertices)
          if (!contains_vertex(old_tets, v)) {
            if (m != invalid_index && m != v) return false;
            m = v;
          }
      if (m == invalid_index) return false;
      // The edge: the two vertices of the first old cell that m replaces in
      // the new cells made from it (its halves).
      std::vector<Index> common;
      const Index t0 = old_tets[0];
      for (const New_tet& nt : new_tets) {
        int inside = 0;
        for (Index v : nt.vertices)
          if (v != m && local_index(t0, v) >= 0) ++inside;
        if (inside != 3) continue;
        for (Index v : tets_[t0])
          if (std::find(nt.vertices.begin(), nt.vertices.end(), v) == nt.vertices.end() &&
              std::find(common.begin(), common.end(), v) == common.end())
            common.push_back(v);
      }
      if (common.size() != 2) return false;
      const Vertex_handle a = vh_[common[0]], b = vh_[common[1]], hm = vh_[m];
      const Cell_handle start = ch_[old_tets[0]];
      auto circ = tds.incident_cells(start, start->index(a), start->index(b));
      auto done = circ;
      do {
        const Cell_handle c = circ;
        if (!is_domain_cell(tr_, c)) {
          exterior.push_back(c);
          for (const Vertex_handle& replaced : {a, b}) {
            std::array<Vertex_handle, 4> v;
            for (int k = 0; k < 4; ++k) v[k] = c->vertex(k) == replaced ? hm : c->vertex(k);
            cells.push_back(v), subdomains.push_back(c->subdomain_index());
          }
        }
      } while (++circ != done);
    }
    if (exterior.empty()) return false;
    // Every dropped face faced a replaced exterior cell.
    std::unordered_set<std::uintptr_t> replaced;
    for (const Cell_handle& c : exterior) replaced.insert(internal::cgal_backend::address(c));
    // Finite new exterior cells are positive.
    const Vertex_handle inf = tr_.infinite_vertex();
    for (const auto& v : cells) {
      if (v[0] == inf || v[1] == inf || v[2] == inf || v[3] == inf) continue;
      if (internal::cgal_backend::orientation(point_of(v[0]), point_of(v[1]), point_of(v[2]), point_of(v[3])) !=
          CGAL::POSITIVE)
        return false;
    }
    // The rim: facets of kept cells (not replaced, not in the domain cavity) on replaced cells.
    std::unordered_set<std::uintptr_t> cavity_cells;
    for (Index t : old_tets) cavity_cells.insert(internal::cgal_backend::address(ch_[t]));
    std::vector<Exterior_facet> rim;
    for (const Cell_handle& c : exterior)
      for (int i = 0; i < 4; ++i) {
        const Cell_handle n = c->neighbor(i);
        const auto an = internal::cgal_backend::address(n);
        if (replaced.count(an) || cavity_cells.count(an)) continue;
        const int j = n->index(c);
        rim.push_back({handle_key(n->vertex((j + 1) & 3), n->vertex((j + 2) & 3), n->vertex((j + 3) & 3)), n, j});
      }
    for (const Handle_key& k : dropped) {
      bool found = false;
      for (Index t : old_tets)
        for (int i = 0; i < 4 && !found; ++i)
          if (neighbors_[t][i] == invalid_index && face_handle_key(t, i) == k)
            found = replaced.count(internal::cgal_backend::address(ch_[t]->neighbor(i))) != 0;
      if (!found) return false;
    }
    // Simulate the gluing: every facet key exactly twice, never the same cell twice.
    struct Open {
      Handle_key key;
      int kind;  // 0 new exterior cell, 1 new domain face, 2 rim
      std::uintptr_t opposite;
    };
    std::vector<Open> open;
    for (const auto& v : cells)
      for (int i = 0; i < 4; ++i)
        open.push_back({handle_key(v[(i + 1) & 3], v[(i + 2) & 3], v[(i + 3) & 3]), 0,
                        internal::cgal_backend::address(v[i])});
    for (const Handle_key& k : once) {
      std::uintptr_t opp = 0;
      for (const New_tet& nt : new_tets)
        for (int i = 0; i < 4; ++i) {
          const auto& f = tet_face_vertices[i];
          if (handle_key(vh_[nt.vertices[f[0]]], vh_[nt.vertices[f[1]]], vh_[nt.vertices[f[2]]]) == k)
            opp = internal::cgal_backend::address(vh_[nt.vertices[i]]);
        }
      open.push_back({k, 1, opp});  // opp 0: a face of a domain cell outside the cavity (checked by the link condition)
    }
    for (const Exterior_facet& r : rim)
      open.push_back({r.key, 2, internal::cgal_backend::address(r.cell->vertex(r.index))});
    std::sort(open.begin(), open.end(), [](const Open& x, const Open& y) {
      return x.key != y.key ? x.key < y.key : x.kind < y.kind;
    });
    if (open.size() % 2) return false;
    for (std::size_t i = 0; i < open.size(); i += 2) {
      const Open &x = open[i], &y = open[i + 1];
      if (x.key != y.key || (i + 2 < open.size() && open[i + 2].key == x.key)) return false;
      if (x.kind != 0) return false;  // a face between two kept cells, or a domain face on a kept cell
      if (x.opposite == y.opposite && y.opposite != 0) return false;  // the same cell twice
    }
    plan_.active = true;
    plan_.removed = std::move(exterior);
    plan_.cells = std::move(cells);
    plan_.subdomains = std::move(subdomains);
    plan_.rim = std::move(rim);
    plan_.new_boundary = std::move(once);
    return true;
  }

  bool contains_vertex(std::span<const Index> tets, Index v) const {
    for (Index t : tets)
      if (local_index(t, v) >= 0) return true;
    return false;
  }

  /// Lk(a) ∩ Lk(b) = Lk(ab) in the whole triangulation (vertices, edges, triangles).
  bool link_condition(const Vertex_handle& a, const Vertex_handle& b) const {
    using internal::cgal_backend::address;
    std::vector<Cell_handle> ca, cb;
    tr_.tds().incident_cells(a, std::back_inserter(ca));
    tr_.tds().incident_cells(b, std::back_inserter(cb));
    std::vector<std::uintptr_t> va, vb, ring;
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ea, eb, eab;
    std::vector<internal::cgal_backend::Handle_key> fa, fb;
    auto edge = [](std::uintptr_t x, std::uintptr_t y) { return x < y ? std::pair(x, y) : std::pair(y, x); };
    auto collect = [&](const std::vector<Cell_handle>& cells, const Vertex_handle& self, const Vertex_handle& other,
                       std::vector<std::uintptr_t>& verts, std::vector<std::pair<std::uintptr_t, std::uintptr_t>>& edges,
                       std::vector<internal::cgal_backend::Handle_key>& faces) {
      for (const Cell_handle& c : cells) {
        std::uintptr_t o[3];
        int n = 0;
        const bool has_other = c->has_vertex(other);
        for (int k = 0; k < 4; ++k) {
          const Vertex_handle w = c->vertex(k);
          if (w == self) continue;
          if (w != other) verts.push_back(address(w));
          o[n++] = address(w);
        }
        if (has_other) {
          if (&self == &a) {  // the edge opposite (a, b), once
            std::uintptr_t x[2];
            int m = 0;
            for (int k = 0; k < 3; ++k)
              if (o[k] != address(other)) x[m++] = o[k];
            ring.push_back(x[0]), ring.push_back(x[1]);
            eab.push_back(edge(x[0], x[1]));
          }
          continue;
        }
        edges.push_back(edge(o[0], o[1])), edges.push_back(edge(o[1], o[2])), edges.push_back(edge(o[0], o[2]));
        std::array<std::uintptr_t, 3> f = {o[0], o[1], o[2]};
        std::sort(f.begin(), f.end());
        faces.push_back(f);
      }
    };
    collect(ca, a, b, va, ea, fa);
    collect(cb, b, a, vb, eb, fb);
    for (auto* v : {&va, &vb, &ring}) std::sort(v->begin(), v->end()), v->erase(std::unique(v->begin(), v->end()), v->end());
    for (auto* e : {&ea, &eb, &eab}) std::sort(e->begin(), e->end()), e->erase(std::unique(e->begin(), e->end()), e->end());
    std::sort(fa.begin(), fa.end());
    std::sort(fb.begin(), fb.end());
    for (std::uintptr_t v : va)
      if (std::binary_search(vb.begin(), vb.end(), v) && !std::binary_search(ring.begin(), ring.end(), v)) return false;
    // Edges of Lk(a) not through b, against those of Lk(b) not through a.
    for (const auto& e : ea) {
      if (e.first == address(b) || e.second == address(b)) continue;
      if (std::binary_search(eb.begin(), eb.end(), e) && !std::binary_search(eab.begin(), eab.end(), e)) return false;
    }
    for (const auto& f : fa)
      if (std::binary_search(fb.begin(), fb.end(), f)) return false;
    return true;
  }

  void apply_exterior_plan() {
    using internal::cgal_backend::address;
    using internal::cgal_backend::Handle_key;
    using internal::cgal_backend::handle_key;
    Tds& tds = tr_.tds();
    // The pending domain faces are exactly the planned new boundary faces.
    {
      std::vector<Handle_key> got;
      for (const Pending_face& p : pending_) got.push_back(p.key);
      std::sort(got.begin(), got.end());
      if (got != plan_.new_boundary)
        throw Error("Triangulation_3_mesh: the exterior plan does not match the committed cavity (internal error)");
    }
    std::vector<Cell_handle> created;
    for (std::size_t k = 0; k < plan_.cells.size(); ++k) {
      const auto& v = plan_.cells[k];
      const Cell_handle c = tds.create_cell(v[0], v[1], v[2], v[3]);
      c->set_subdomain_index(plan_.subdomains[k]);
      created.push_back(c);
    }
    struct Open {
      Handle_key key;
      Cell_handle cell;
      int index;
    };
    std::vector<Open> open;
    for (const Cell_handle& c : created)
      for (int i = 0; i < 4; ++i)
        open.push_back({handle_key(c->vertex((i + 1) & 3), c->vertex((i + 2) & 3), c->vertex((i + 3) & 3)), c, i});
    for (const Pending_face& p : pending_) open.push_back({p.key, ch_[p.tet], p.face});
    for (const Exterior_facet& r : plan_.rim) open.push_back({r.key, r.cell, r.index});
    std::sort(open.begin(), open.end(), [](const Open& x, const Open& y) { return x.key < y.key; });
    for (std::size_t i = 0; i + 1 < open.size(); i += 2) {
      if (open[i].key != open[i + 1].key)
        throw Error("Triangulation_3_mesh: exterior facets do not match (internal error)");
      open[i].cell->set_neighbor(open[i].index, open[i + 1].cell);
      open[i + 1].cell->set_neighbor(open[i + 1].index, open[i].cell);
    }
    // Vertices whose cell is about to go point to a cell that stays.
    std::unordered_set<std::uintptr_t> removed;
    for (const Cell_handle& c : plan_.removed) removed.insert(address(c));
    auto repoint = [&](const Cell_handle& c) {
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle v = c->vertex(k);
        if (v->cell() == Cell_handle() || removed.count(address(v->cell()))) v->set_cell(c);
      }
    };
    for (const Cell_handle& c : created) repoint(c);
    for (const Exterior_facet& r : plan_.rim) repoint(r.cell);
    for (const Cell_handle& c : plan_.removed) {
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle v = c->vertex(k);
        if (removed.count(address(v->cell()))) {
          // A vertex left only in cells outside the plan: find one through a kept neighbour.
          for (int i = 0; i < 4; ++i) {
            const Cell_handle n = c->neighbor(i);
            if (i != k && !removed.count(address(n)) && n->has_vertex(v)) {
              v->set_cell(n);
              break;
            }
          }
        }
      }
    }
    for (const Cell_handle& c : plan_.removed) tds.delete_cell(c);
  }

  Tr& tr_;
  std::vector<Vertex_handle> vh_;  // per vertex, beside Mesh_tables_3's tables
  std::vector<Cell_handle> ch_;    // per tet
  std::map<int, Surface_patch_index> patch_index_;

  mutable std::vector<Cell_handle> cells_scratch_;
  mutable Exterior_plan plan_;
  mutable std::vector<Removed_face> removed_faces_;
  mutable std::vector<Pending_face> pending_;
};

/// The same over the triangulation of a Mesh_3 complex
/// (CGAL::Mesh_complex_3_in_triangulation_3): its edges in complex are the
/// initial ridges and its corners the initial corners; ridges found by the
/// classification are added to the complex; every later change of a ridge
/// is mirrored in the complex, and compact() recounts the cells and facets
/// in complex (rescan_after_load_of_triangulation).
template <class C3T3>
class Mesh_complex_3_mesh : public Triangulation_3_mesh<typename C3T3::Triangulation> {
  using Base = Triangulation_3_mesh<typename C3T3::Triangulation>;

 public:
  using typename Base::Feature_edge;
  using typename Base::Vertex_handle;
  using Curve_index = typename C3T3::Curve_index;

  explicit Mesh_complex_3_mesh(C3T3& c3t3, const Classification_options& options = {})
      : Mesh_complex_3_mesh(c3t3, read_features(c3t3), read_corners(c3t3), options) {}

  C3T3& complex() { return c3t3_; }

  void add_feature_edge(Index a, Index b, int ref) {
    Base::add_feature_edge(a, b, ref);
    const Vertex_handle va = this->vertex_handle(a), vb = this->vertex_handle(b);
    if (c3t3_.is_in_complex(va, vb)) c3t3_.remove_from_complex(va, vb);
    c3t3_.add_to_complex(va, vb, Curve_index(ref));
  }
  void remove_feature_edge(Index a, Index b) {
    Base::remove_feature_edge(a, b);
    const Vertex_handle va = this->vertex_handle(a), vb = this->vertex_handle(b);
    if (c3t3_.is_in_complex(va, vb)) c3t3_.remove_from_complex(va, vb);
  }
  std::vector<Index> compact() {
    std::vector<Index> map = Base::compact();
    c3t3_.rescan_after_load_of_triangulation();
    return map;
  }

 private:
  Mesh_complex_3_mesh(C3T3& c3t3, std::vector<Feature_edge> features, std::vector<Vertex_handle> corners,
                      const Classification_options& options)
      : Base(c3t3.triangulation(), features, corners, options), c3t3_(c3t3) {
    // The complex's edges become exactly the ridges kept.
    for (const Feature_edge& e : features)
      if (c3t3_.is_in_complex(e.a, e.b)) c3t3_.remove_from_complex(e.a, e.b);
    for (const auto& [key, ref] : this->feature_edges())
      c3t3_.add_to_complex(this->vertex_handle(Index(key >> 32)), this->vertex_handle(Index(key & 0xffffffffu)),
                           Curve_index(ref));
    this->write_attributes();
    c3t3_.rescan_after_load_of_triangulation();
  }
  static std::vector<Feature_edge> read_features(const C3T3& c3t3) {
    std::vector<Feature_edge> f;
    for (auto e = c3t3.edges_in_complex_begin(); e != c3t3.edges_in_complex_end(); ++e)
      f.push_back({e->first->vertex(e->second), e->first->vertex(e->third), int(c3t3.curve_index(*e))});
    return f;
  }
  static std::vector<Vertex_handle> read_corners(const C3T3& c3t3) {
    std::vector<Vertex_handle> c;
    for (auto v = c3t3.vertices_in_complex_begin(); v != c3t3.vertices_in_complex_end(); ++v) c.push_back(v);
    return c;
  }

  C3T3& c3t3_;
};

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
    if (apex != inf && internal::cgal_backend::orientation(q[0], q[1], q[2], q[3]) == CGAL::POSITIVE)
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
    if (internal::cgal_backend::orientation(q[0], q[1], q[2], q[3]) != CGAL::POSITIVE)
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
