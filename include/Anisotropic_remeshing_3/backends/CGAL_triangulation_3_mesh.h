// Anisotropic_remeshing_3 — the CGAL backend's adaptor Triangulation_3_mesh:
// a model of Remeshable_mesh_3 over a CGAL Triangulation_3 whose cells carry
// a subdomain index, adapted in place (what it does: backends/CGAL_triangulation_3.h
// and doc/concepts.md).
#ifndef ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_MESH_H
#define ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_MESH_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>
#include <Anisotropic_remeshing_3/predicates.h>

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
      if (Anisotropic_remeshing_3::orientation(q[0], q[1], q[2], q[3]) != CGAL::POSITIVE) return false;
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
    // The library's classification (patches for facets without one, ridges,
    // corners), straight into the tables.
    Mesh_side_tables_3 side = classify_boundary(d, options);
    const std::size_t nv = vh_.size(), nt = ch_.size();
    for (Vertex v = 0; v < nv; ++v) claim_vertex(Vector_3(d.points[v][0], d.points[v][1], d.points[v][2]), Vertex_class::interior);
    for (Tet t = 0; t < nt; ++t) claim_tet(d.tetrahedra[t], d.tetrahedron_refs[t]);
    take_side_tables(std::move(side));
    for (Vertex v = 0; v < nv; ++v) vh_[v]->set_cell(ch_[vertex_tet_[v]]);
    for (Tet t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i) {
        const Cell_handle n = ch_[t]->neighbor(i);
        neighbors_[t][i] =
            is_domain_cell(tr_, n) ? cell_index.at(internal::cgal_backend::address(n)) : invalid_index;
      }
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
      if (Anisotropic_remeshing_3::orientation(point_of(v[0]), point_of(v[1]), point_of(v[2]), point_of(v[3])) !=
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

}  // namespace Anisotropic_remeshing_3

#endif
