// Anisotropic_remeshing_3 — the mesh tables every model can share.
//
// - ball_of(), shell_of(): the neighbourhoods of the concept Remeshable_mesh_3
//   (`ball`, `shell`) as functions of any mesh that answers the concept's
//   reading side (tet_vertices, neighbor, incident_tet, local_index,
//   is_tet_alive, tet_capacity); a model forwards its ball() and shell() to them.
// - Ridge_table and its operations (is_ridge, ridge_ref, renumbered_ridges):
//   the one ridge table both kinds of tables below hold.
// - Mesh_side_tables_3: what a model keeps beside its coordinates and
//   connectivity (adjacency, face patches, vertex classes, incident tets, live
//   flags, free slots, ridges), filled by classify_boundary()
//   (boundary_classification.h) and renumbered by renumber(). With both, a
//   user's adaptor over a solver's arrays writes only storage
//   (examples/user_mesh.cpp).
// - internal::Mesh_tables_3: the full index tables of the library's two
//   models (Tet_mesh_3 and the CGAL backend), points and tets included.
#ifndef ANISOTROPIC_REMESHING_3_MESH_TABLES_H
#define ANISOTROPIC_REMESHING_3_MESH_TABLES_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The tets incident to v (its ball) in `mesh`, by walking face adjacency
/// from `mesh.incident_tet(v)`; `out` is cleared first. `marks`, when given,
/// is a scratch flag per tet, all 0 between calls (resized as needed): it
/// makes the walk linear; without it each tet found is looked up in `out`
/// (balls hold tens of tets).
template <class M>
void ball_of(const M& mesh, Index v, std::vector<Index>& out, std::vector<std::uint8_t>* marks = nullptr) {
  out.clear();
  const Index start = mesh.incident_tet(v);
  if (start == invalid_index) return;
  if (marks && marks->size() < mesh.tet_capacity()) marks->resize(mesh.tet_capacity(), 0);
  auto seen = [&](Index t) { return marks ? (*marks)[t] != 0 : std::find(out.begin(), out.end(), t) != out.end(); };
  out.push_back(start);
  if (marks) (*marks)[start] = 1;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const Index t = out[k];
    const int iv = mesh.local_index(t, v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;
      const Index n = mesh.neighbor(t, i);
      if (n == invalid_index || seen(n)) continue;
      if (marks) (*marks)[n] = 1;
      out.push_back(n);
    }
  }
  if (marks)
    for (Index t : out) (*marks)[t] = 0;
}

/// The tets containing edge (a, b) (its shell) in `mesh`, in no particular
/// order; empty when (a, b) is not an edge. `hint`, when it is a live tet
/// holding both, saves the search for a first tet (the shell is then a walk
/// around the edge, O(shell size)); otherwise the first is found in the ball
/// of a, computed in `scratch` (with `marks` as for ball_of()).
template <class M>
void shell_of(const M& mesh, Index a, Index b, std::vector<Index>& out, Index hint, std::vector<Index>& scratch,
              std::vector<std::uint8_t>* marks = nullptr) {
  out.clear();
  if (hint >= mesh.tet_capacity() || !mesh.is_tet_alive(hint) || mesh.local_index(hint, a) < 0 ||
      mesh.local_index(hint, b) < 0) {
    hint = invalid_index;
    ball_of(mesh, a, scratch, marks);
    for (Index t : scratch)
      if (mesh.local_index(t, b) >= 0) {
        hint = t;
        break;
      }
    if (hint == invalid_index) return;
  }
  // The two vertices of `hint` off the edge.
  Index others[2], n = 0;
  for (Index v : mesh.tet_vertices(hint))
    if (v != a && v != b) others[n++] = v;
  out.push_back(hint);
  // Walk across the face opposite `cross`, keeping `keep`; the next tet's new
  // vertex becomes the next `keep`. Both ways when the shell is open.
  for (int side = 0; side < 2; ++side) {
    Index cross = others[side], keep = others[1 - side];
    Index prev = hint;
    for (std::size_t guard = 0; guard < mesh.tet_capacity(); ++guard) {
      const Index cur = mesh.neighbor(prev, mesh.local_index(prev, cross));
      if (cur == invalid_index) break;
      if (cur == hint) return;  // closed shell, complete
      out.push_back(cur);
      Index next = invalid_index;
      for (Index v : mesh.tet_vertices(cur))
        if (v != a && v != b && v != keep) next = v;
      cross = keep, keep = next, prev = cur;
    }
  }
}

/// The ridges of a mesh (feature edges): edge_key(a, b) -> the ridge's
/// reference. One table type and one set of operations for every model
/// (Mesh_side_tables_3 and internal::Mesh_tables_3 hold one and forward to
/// these).
using Ridge_table = std::unordered_map<std::uint64_t, int>;

/// (a, b) is a ridge of `r`.
inline bool is_ridge(const Ridge_table& r, Index a, Index b) { return r.count(edge_key(a, b)) != 0; }
/// The reference of ridge (a, b), 0 when (a, b) is not a ridge.
inline int ridge_ref(const Ridge_table& r, Index a, Index b) {
  const auto it = r.find(edge_key(a, b));
  return it == r.end() ? 0 : it->second;
}
/// The ridges of `r` in a new vertex numbering: `vmap` old-to-new
/// (invalid_index for a removed vertex, whose ridges are dropped).
inline Ridge_table renumbered_ridges(const Ridge_table& r, const std::vector<Index>& vmap) {
  Ridge_table out;
  for (const auto& [key, ref] : r) {
    const Index a = vmap[Index(key >> 32)], b = vmap[Index(key & 0xffffffffu)];
    if (a != invalid_index && b != invalid_index) out[edge_key(a, b)] = ref;
  }
  return out;
}

/// The side tables of a mesh whose coordinates and connectivity are kept
/// elsewhere (a solver's arrays): per vertex its class, one incident tet and
/// a live flag; per tet its 4 neighbours and 4 face patches; the free slots;
/// the ridges (feature edges, by edge_key(), with their reference).
/// classify_boundary() fills them from records; the slots follow the model's
/// own numbering (claim_vertex() and claim_tet() return the index the model
/// stores the point or the tet at).
struct Mesh_side_tables_3 {
  std::vector<Vertex_class> vertex_classes;        ///< per vertex slot
  std::vector<Index> incident_tets;                ///< per vertex slot; invalid_index: in no tet yet
  std::vector<std::uint8_t> vertex_alive;          ///< per vertex slot
  std::vector<std::array<Index, 4>> neighbors;     ///< per tet slot; neighbour i across face i
  std::vector<std::array<int, 4>> face_patches;    ///< per tet slot; no_patch inside a subdomain
  std::vector<Index> free_vertices, free_tets;     ///< dead slots, reused first
  Ridge_table feature_edges;                       ///< ridges: edge_key(a, b) -> reference

  // The members of Remeshable_mesh_3 these tables answer, so that a model
  // deriving from them writes only its storage (examples/user_mesh.cpp).
  /// Vertex slots, dead ones included.
  std::size_t vertex_capacity() const { return vertex_classes.size(); }
  /// Live vertices.
  std::size_t number_of_vertices() const { return vertex_classes.size() - free_vertices.size(); }
  /// False for a removed vertex.
  bool is_vertex_alive(Index v) const { return vertex_alive[v] != 0; }
  /// interior, surface, ridge or corner.
  Vertex_class vertex_class(Index v) const { return vertex_classes[v]; }
  /// One live tet holding v (invalid_index: in no tet yet).
  Index incident_tet(Index v) const { return incident_tets[v]; }
  /// Records t as a tet holding v.
  void set_incident_tet(Index v, Index t) { incident_tets[v] = t; }
  /// Tet slots, dead ones included.
  std::size_t tet_capacity() const { return neighbors.size(); }
  /// Live tets.
  std::size_t number_of_tets() const { return neighbors.size() - free_tets.size(); }
  /// The tet across face i of t, or invalid_index on the outer boundary.
  Index neighbor(Index t, int i) const { return neighbors[t][i]; }
  /// Links face i of t to n (one side).
  void set_neighbor(Index t, int i, Index n) { neighbors[t][i] = n; }
  /// Patch id of face i of t, or no_patch.
  int face_patch(Index t, int i) const { return face_patches[t][i]; }
  /// Sets the patch id of face i of t.
  void set_face_patch(Index t, int i, int patch) { face_patches[t][i] = patch; }
  /// The face of t across which n lies, or -1.
  int neighbor_index(Index t, Index n) const {
    for (int i = 0; i < 4; ++i)
      if (neighbors[t][i] == n) return i;
    return -1;
  }

  /// A vertex slot of class c in no tet: a free one, or a new one at the end
  /// (then equal to the old vertex_classes.size(): the model appends its point).
  Index claim_vertex(Vertex_class c) {
    Index v;
    if (!free_vertices.empty()) {
      v = free_vertices.back(), free_vertices.pop_back();
      vertex_classes[v] = c, incident_tets[v] = invalid_index, vertex_alive[v] = 1;
    } else {
      v = Index(vertex_classes.size());
      vertex_classes.push_back(c), incident_tets.push_back(invalid_index), vertex_alive.push_back(1);
    }
    return v;
  }
  /// v is dead; its slot may be reused.
  void remove_vertex(Index v) { vertex_alive[v] = 0, incident_tets[v] = invalid_index, free_vertices.push_back(v); }
  /// A tet slot without neighbours and patches: a free one, or a new one at
  /// the end (then equal to the old neighbors.size()).
  Index claim_tet() {
    Index t;
    if (!free_tets.empty()) {
      t = free_tets.back(), free_tets.pop_back();
    } else {
      t = Index(neighbors.size());
      neighbors.emplace_back(), face_patches.emplace_back();
    }
    neighbors[t] = {invalid_index, invalid_index, invalid_index, invalid_index};
    face_patches[t] = {no_patch, no_patch, no_patch, no_patch};
    return t;
  }
  /// t is dead; its slot may be reused (the model marks it dead in its own storage).
  void release_tet(Index t) { free_tets.push_back(t); }

  /// (a, b) is a ridge.
  bool is_feature_edge(Index a, Index b) const { return is_ridge(feature_edges, a, b); }
  /// The reference of ridge (a, b), 0 when (a, b) is not a ridge.
  int feature_edge_ref(Index a, Index b) const { return ridge_ref(feature_edges, a, b); }
  /// Makes (a, b) a ridge of reference `ref`.
  void add_feature_edge(Index a, Index b, int ref) { feature_edges[edge_key(a, b)] = ref; }
  /// (a, b) is no ridge any more.
  void remove_feature_edge(Index a, Index b) { feature_edges.erase(edge_key(a, b)); }

  /// After the model packed its storage: `vmap`, `tmap` old-to-new vertex and
  /// tet maps (invalid_index for dead slots, new indices in the old order or
  /// any order). Moves every table to the new numbering, drops dead slots and
  /// the ridges left at a removed vertex.
  void renumber(const std::vector<Index>& vmap, const std::vector<Index>& tmap) {
    std::size_t nv = 0, nt = 0;
    for (Index w : vmap) nv += w != invalid_index;
    for (Index u : tmap) nt += u != invalid_index;
    std::vector<Vertex_class> classes(nv);
    std::vector<Index> incident(nv, invalid_index);
    for (Index v = 0; v < vmap.size(); ++v)
      if (vmap[v] != invalid_index)
        classes[vmap[v]] = vertex_classes[v],
        incident[vmap[v]] = incident_tets[v] == invalid_index ? invalid_index : tmap[incident_tets[v]];
    std::vector<std::array<Index, 4>> nbr(nt);
    std::vector<std::array<int, 4>> patches(nt);
    for (Index t = 0; t < tmap.size(); ++t) {
      if (tmap[t] == invalid_index) continue;
      for (int i = 0; i < 4; ++i) nbr[tmap[t]][i] = neighbors[t][i] == invalid_index ? invalid_index : tmap[neighbors[t][i]];
      patches[tmap[t]] = face_patches[t];
    }
    vertex_classes = std::move(classes), incident_tets = std::move(incident), vertex_alive.assign(nv, 1);
    neighbors = std::move(nbr), face_patches = std::move(patches), feature_edges = renumbered_ridges(feature_edges, vmap);
    free_vertices.clear(), free_tets.clear();
  }
};

namespace internal {

/// The index tables both mesh types of the library keep (Tet_mesh_3 and the
/// CGAL Triangulation_3 adapter): per vertex a point, a class, one incident
/// tet and a live flag; per tet 4 vertices, 4 neighbours, 4 face patches and
/// a subdomain; free lists; the feature edges. It answers every read-only
/// question of Remeshable_mesh_3 that needs only these tables (the
/// neighbourhoods included); the derived class adds what changes the mesh,
/// because there the two differ (the adapter mirrors every change in the
/// triangulation).
class Mesh_tables_3 {
 public:
  using Vertex = Index;
  using Tet = Index;

  // ---- vertices ---------------------------------------------------------------
  std::size_t vertex_capacity() const { return points_.size(); }
  std::size_t number_of_vertices() const { return points_.size() - free_vertices_.size(); }
  bool is_vertex_alive(Vertex v) const { return vertex_alive_[v] != 0; }
  const Vector_3& point(Vertex v) const { return points_[v]; }
  Vertex_class vertex_class(Vertex v) const { return vertex_class_[v]; }
  Tet incident_tet(Vertex v) const { return vertex_tet_[v]; }

  // ---- tets -------------------------------------------------------------------
  std::size_t tet_capacity() const { return tets_.size(); }
  std::size_t number_of_tets() const { return tets_.size() - free_tets_.size(); }
  bool is_tet_alive(Tet t) const { return tets_[t][0] != invalid_index; }
  const std::array<Index, 4>& tet_vertices(Tet t) const { return tets_[t]; }
  Tet neighbor(Tet t, int i) const { return neighbors_[t][i]; }
  int face_patch(Tet t, int i) const { return face_patch_[t][i]; }
  void set_face_patch(Tet t, int i, int patch) { face_patch_[t][i] = patch; }
  int subdomain(Tet t) const { return subdomain_[t]; }
  /// True when face i of t is on the boundary or on an interface.
  bool is_boundary_face(Tet t, int i) const { return face_patch_[t][i] != no_patch; }

  /// Local index (0..3) of vertex v in tet t, or -1.
  int local_index(Tet t, Vertex v) const {
    const auto& tv = tets_[t];
    for (int i = 0; i < 4; ++i)
      if (tv[i] == v) return i;
    return -1;
  }
  /// Local index of the face of t across which n lies, or -1.
  int neighbor_index(Tet t, Tet n) const {
    for (int i = 0; i < 4; ++i)
      if (neighbors_[t][i] == n) return i;
    return -1;
  }

  // ---- features -----------------------------------------------------------------
  bool is_feature_edge(Vertex a, Vertex b) const { return is_ridge(feature_edges_, a, b); }
  int feature_edge_ref(Vertex a, Vertex b) const { return ridge_ref(feature_edges_, a, b); }
  void add_feature_edge(Vertex a, Vertex b, int ref) { feature_edges_[edge_key(a, b)] = ref; }
  void remove_feature_edge(Vertex a, Vertex b) { feature_edges_.erase(edge_key(a, b)); }
  const Ridge_table& feature_edges() const { return feature_edges_; }

  // ---- neighbourhoods -------------------------------------------------------------

  /// The tets incident to v (its ball): ball_of() with the tables' marks.
  /// `out` is cleared first; its capacity is reused.
  void ball(Vertex v, std::vector<Tet>& out) const { ball_of(*this, v, out, &marks_); }

  /// The tets containing edge (a, b) (its shell): shell_of(). Empty when
  /// (a, b) is not an edge; `hint`, when a live tet holding both, saves the
  /// search for a first tet.
  void shell(Vertex a, Vertex b, std::vector<Tet>& out, Tet hint = invalid_index) const {
    shell_of(*this, a, b, out, hint, scratch_ball_, &marks_);
  }

  /// The vertices adjacent to v, sorted.
  void vertex_link(Vertex v, std::vector<Vertex>& out) const {
    ball(v, scratch_ball_);
    out.clear();
    for (Tet t : scratch_ball_)
      for (Index w : tets_[t])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 protected:
  /// A vertex slot for (p, c), from the free list or appended. A derived
  /// class's own per-vertex table is one shorter than ours exactly when the
  /// slot was appended, so it can size itself alike.
  Vertex claim_vertex(const Vector_3& p, Vertex_class c) {
    Vertex v;
    if (!free_vertices_.empty()) {
      v = free_vertices_.back();
      free_vertices_.pop_back();
      points_[v] = p, vertex_class_[v] = c, vertex_tet_[v] = invalid_index, vertex_alive_[v] = 1;
    } else {
      v = Vertex(points_.size());
      points_.push_back(p), vertex_class_.push_back(c), vertex_tet_.push_back(invalid_index), vertex_alive_.push_back(1);
    }
    return v;
  }
  void release_vertex(Vertex v) {
    vertex_alive_[v] = 0;
    vertex_tet_[v] = invalid_index;
    free_vertices_.push_back(v);
  }
  /// A tet slot for v with no neighbours and no face patches.
  Tet claim_tet(const std::array<Index, 4>& v, int subdomain) {
    Tet t;
    if (!free_tets_.empty()) {
      t = free_tets_.back();
      free_tets_.pop_back();
      tets_[t] = v;
      neighbors_[t] = {invalid_index, invalid_index, invalid_index, invalid_index};
      face_patch_[t] = {no_patch, no_patch, no_patch, no_patch};
      subdomain_[t] = subdomain;
    } else {
      t = Tet(tets_.size());
      tets_.push_back(v);
      neighbors_.push_back({invalid_index, invalid_index, invalid_index, invalid_index});
      face_patch_.push_back({no_patch, no_patch, no_patch, no_patch});
      subdomain_.push_back(subdomain);
    }
    return t;
  }
  void release_tet(Tet t) {
    tets_[t][0] = invalid_index;
    free_tets_.push_back(t);
  }

  /// Takes the side tables of the vertices and tets already claimed (in the
  /// same numbering, all alive: classify_boundary() of the records they were
  /// made from); points, tets and subdomains stay.
  void take_side_tables(Mesh_side_tables_3&& side) {
    vertex_class_ = std::move(side.vertex_classes);
    vertex_tet_ = std::move(side.incident_tets);
    neighbors_ = std::move(side.neighbors);
    face_patch_ = std::move(side.face_patches);
    feature_edges_ = std::move(side.feature_edges);
    marks_.assign(tets_.size(), 0);
  }

  /// Drops dead entities and renumbers these tables: vertices along a Morton
  /// (Z-order) curve of their quantized position, so that neighbours in
  /// space are neighbours in memory, tets by their smallest new vertex index.
  /// Feature edges left at a removed vertex are dropped. Returns the
  /// old-to-new vertex map (invalid_index for removed vertices); the orders
  /// (new index -> old index) let the derived class permute its own tables
  /// alike (permute()).
  std::vector<Index> compact_tables(std::vector<Vertex>& vertex_order, std::vector<Tet>& tet_order) {
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    for (Vertex v = 0; v < points_.size(); ++v)
      if (vertex_alive_[v]) lo = lo.cwiseMin(points_[v]), hi = hi.cwiseMax(points_[v]);
    const Vector_3 span = (hi - lo).cwiseMax(1e-300);
    std::vector<std::pair<std::uint64_t, Vertex>> order;
    for (Vertex v = 0; v < points_.size(); ++v)
      if (vertex_alive_[v]) order.push_back({morton_code(points_[v], lo, span), v});
    std::sort(order.begin(), order.end());
    std::vector<Index> vmap(points_.size(), invalid_index);
    vertex_order.resize(order.size());
    for (Index i = 0; i < order.size(); ++i) vmap[order[i].second] = i, vertex_order[i] = order[i].second;

    std::vector<std::pair<std::uint64_t, Tet>> torder;
    for (Tet t = 0; t < tets_.size(); ++t) {
      if (!is_tet_alive(t)) continue;
      const auto& tv = tets_[t];
      const Index m = std::min({vmap[tv[0]], vmap[tv[1]], vmap[tv[2]], vmap[tv[3]]});
      torder.push_back({std::uint64_t(m) << 32 | t, t});
    }
    std::sort(torder.begin(), torder.end());
    std::vector<Index> tmap(tets_.size(), invalid_index);
    tet_order.resize(torder.size());
    for (Index i = 0; i < torder.size(); ++i) tmap[torder[i].second] = i, tet_order[i] = torder[i].second;

    for (Tet& t : vertex_tet_)
      if (t != invalid_index) t = tmap[t];
    permute(points_, vertex_order), permute(vertex_class_, vertex_order), permute(vertex_tet_, vertex_order);
    vertex_alive_.assign(vertex_order.size(), 1);
    free_vertices_.clear();
    permute(tets_, tet_order), permute(neighbors_, tet_order), permute(face_patch_, tet_order), permute(subdomain_, tet_order);
    for (auto& tv : tets_)
      for (Index& v : tv) v = vmap[v];
    for (auto& tn : neighbors_)
      for (Tet& n : tn)
        if (n != invalid_index) n = tmap[n];
    free_tets_.clear();
    marks_.assign(tets_.size(), 0);
    feature_edges_ = renumbered_ridges(feature_edges_, vmap);  // those at a removed vertex dropped
    return vmap;
  }
  /// The tables as plain records (see Tet_mesh_3::to_mesh_data), the vertex
  /// references taken from `vertex_refs` (per vertex slot; null: all 0).
  Mesh_data tables_to_mesh_data(const int* vertex_refs, std::vector<Index>* old_to_new) const {
    Mesh_data d;
    std::vector<Index> map(points_.size(), invalid_index);
    for (Index v = 0; v < points_.size(); ++v) {
      if (!vertex_alive_[v]) continue;
      map[v] = Index(d.points.size());
      d.points.push_back({points_[v][0], points_[v][1], points_[v][2]});
      d.point_refs.push_back(vertex_refs ? vertex_refs[v] : 0);
      if (vertex_class_[v] == Vertex_class::corner) d.corners.push_back(map[v]);
    }
    for (Tet t = 0; t < tets_.size(); ++t) {
      if (!is_tet_alive(t)) continue;
      const auto& tv = tets_[t];
      d.tetrahedra.push_back({map[tv[0]], map[tv[1]], map[tv[2]], map[tv[3]]});
      d.tetrahedron_refs.push_back(subdomain_[t]);
      for (int i = 0; i < 4; ++i) {
        if (face_patch_[t][i] == no_patch) continue;
        const Tet n = neighbors_[t][i];
        // Each interface face once: from the tet of smaller index.
        if (n != invalid_index && n < t) continue;
        const auto& f = tet_face_vertices[i];
        d.triangles.push_back({map[tv[f[0]]], map[tv[f[1]]], map[tv[f[2]]]});
        d.triangle_refs.push_back(face_patch_[t][i]);
      }
    }
    std::vector<std::pair<std::uint64_t, int>> ridges(feature_edges_.begin(), feature_edges_.end());
    std::sort(ridges.begin(), ridges.end());
    for (const auto& [key, ref] : ridges) {
      const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
      if (map[a] == invalid_index || map[b] == invalid_index) continue;  // at a removed vertex
      d.ridges.push_back(Index(d.edges.size()));
      d.edges.push_back({map[a], map[b]});
      d.edge_refs.push_back(ref);
    }
    if (old_to_new) *old_to_new = std::move(map);
    return d;
  }
  /// a[i] = old a[order[i]].
  template <class T>
  static void permute(std::vector<T>& a, const std::vector<Index>& order) {
    std::vector<T> r(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) r[i] = a[order[i]];
    a = std::move(r);
  }
  static std::uint64_t morton_code(const Vector_3& p, const Vector_3& lo, const Vector_3& span) {
    std::uint64_t code = 0;
    std::uint32_t q[3];
    for (int k = 0; k < 3; ++k)
      q[k] = std::uint32_t(std::clamp((p[k] - lo[k]) / span[k], 0.0, 1.0) * 2097151.0);  // 21 bits
    for (int bit = 20; bit >= 0; --bit)
      for (int k = 0; k < 3; ++k) code = (code << 1) | ((q[k] >> bit) & 1u);
    return code;
  }

  std::vector<Vector_3> points_;
  std::vector<Vertex_class> vertex_class_;
  std::vector<Tet> vertex_tet_;
  std::vector<std::uint8_t> vertex_alive_;
  std::vector<Vertex> free_vertices_;

  std::vector<std::array<Index, 4>> tets_;
  std::vector<std::array<Tet, 4>> neighbors_;
  std::vector<std::array<int, 4>> face_patch_;
  std::vector<int> subdomain_;
  std::vector<Tet> free_tets_;

  Ridge_table feature_edges_;

  mutable std::vector<std::uint8_t> marks_;  // all 0 between calls of ball()
  mutable std::vector<Tet> scratch_ball_;
};

}  // namespace internal

}  // namespace Anisotropic_remeshing_3

#endif
