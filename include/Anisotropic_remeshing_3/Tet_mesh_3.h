// Anisotropic_remeshing_3 — the default tetrahedral mesh, a model of Remeshable_mesh_3.
//
// Structure of arrays with 32-bit indices: per tet 4 vertices, 4 neighbours
// (neighbour i is across the face opposite vertex i), 4 face patch ids (the
// boundary patch of that face, or no_patch) and a subdomain id; per vertex a
// point, one incident tet, a class (interior < surface < ridge < corner) and a
// reference. Removed entities go to free lists and are reused. Feature edges
// (ridges) are kept in a hash map.
//
// Orientation convention (that of Medit files): (a, b, c, d) is positive when
// det[b − a, c − a, d − a] > 0, i.e. CGAL::orientation(a, b, c, d) == POSITIVE.
#ifndef ANISOTROPIC_REMESHING_3_TET_MESH_3_H
#define ANISOTROPIC_REMESHING_3_TET_MESH_3_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Options of the boundary classification.
struct Classification_options {
  /// Boundary edges whose adjacent faces make a dihedral angle sharper than
  /// this (degrees between normals) are ridges; patches rebuilt for faces
  /// given without a triangle do not extend across such edges either.
  double ridge_angle_degrees = 45.0;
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
  bool is_feature_edge(Vertex a, Vertex b) const { return feature_edges_.count(edge_key(a, b)) != 0; }
  int feature_edge_ref(Vertex a, Vertex b) const {
    auto it = feature_edges_.find(edge_key(a, b));
    return it == feature_edges_.end() ? 0 : it->second;
  }
  void add_feature_edge(Vertex a, Vertex b, int ref) { feature_edges_[edge_key(a, b)] = ref; }
  void remove_feature_edge(Vertex a, Vertex b) { feature_edges_.erase(edge_key(a, b)); }
  const std::unordered_map<std::uint64_t, int>& feature_edges() const { return feature_edges_; }

  // ---- neighbourhoods -------------------------------------------------------------

  /// The tets incident to v (its ball), by walking face adjacency from the
  /// incident tet. `out` is cleared first; its capacity is reused.
  void ball(Vertex v, std::vector<Tet>& out) const {
    out.clear();
    const Tet start = vertex_tet_[v];
    if (start == invalid_index) return;
    if (marks_.size() < tets_.size()) marks_.resize(tets_.size(), 0);
    out.push_back(start);
    marks_[start] = 1;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Tet t = out[k];
      const int iv = local_index(t, v);
      for (int i = 0; i < 4; ++i) {
        if (i == iv) continue;
        const Tet n = neighbors_[t][i];
        if (n != invalid_index && !marks_[n]) marks_[n] = 1, out.push_back(n);
      }
    }
    for (Tet t : out) marks_[t] = 0;
  }

  /// The tets containing edge (a, b) (its shell), in no particular order.
  /// Empty when (a, b) is not an edge.
  /// `hint`, when it is a live tet holding both, saves the search for a first
  /// tet: the shell is then a walk around the edge, O(shell size).
  void shell(Vertex a, Vertex b, std::vector<Tet>& out, Tet hint = invalid_index) const {
    out.clear();
    if (hint >= tets_.size() || !is_tet_alive(hint) || local_index(hint, a) < 0 || local_index(hint, b) < 0) {
      hint = invalid_index;
      ball(a, scratch_ball_);
      for (Tet t : scratch_ball_)
        if (local_index(t, b) >= 0) {
          hint = t;
          break;
        }
      if (hint == invalid_index) return;
    }
    // The two vertices of `hint` off the edge.
    Index others[2], n = 0;
    for (Index v : tets_[hint])
      if (v != a && v != b) others[n++] = v;
    out.push_back(hint);
    // Walk across the face opposite `cross`, keeping `keep`; the next tet's new
    // vertex becomes the next `keep`. Both ways when the shell is open.
    for (int side = 0; side < 2; ++side) {
      Index cross = others[side], keep = others[1 - side];
      Tet prev = hint;
      for (std::size_t guard = 0; guard < tets_.size(); ++guard) {
        const Tet cur = neighbors_[prev][local_index(prev, cross)];
        if (cur == invalid_index) break;
        if (cur == hint) return;  // closed shell, complete
        out.push_back(cur);
        Index next = invalid_index;
        for (Index v : tets_[cur])
          if (v != a && v != b && v != keep) next = v;
        cross = keep, keep = next, prev = cur;
      }
    }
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
    std::unordered_map<std::uint64_t, int> features;
    for (const auto& [key, ref] : feature_edges_) {
      const Index a = vmap[Index(key >> 32)], b = vmap[Index(key & 0xffffffffu)];
      if (a != invalid_index && b != invalid_index) features[edge_key(a, b)] = ref;  // else at a removed vertex
    }
    feature_edges_ = std::move(features);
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

  std::unordered_map<std::uint64_t, int> feature_edges_;

  mutable std::vector<std::uint8_t> marks_;  // all 0 between calls of ball()
  mutable std::vector<Tet> scratch_ball_;
};

}  // namespace internal

class Tet_mesh_3 : public internal::Mesh_tables_3 {
 public:
  using Vertex = Index;
  using Tet = Index;

  Tet_mesh_3() = default;

  /// Builds the mesh, its adjacency, its boundary and the vertex classes.
  /// Throws Error for out-of-range indices, faces in more than two tets and
  /// tets with a repeated vertex (orientation is checked by validity.h).
  explicit Tet_mesh_3(const Mesh_data& data, const Classification_options& options = {}) {
    assign(data, options);
  }

  // ---- change stamps --------------------------------------------------------------
  // Every change that alters a tet's quality stamps it: a new tet, a moved
  // vertex, a vertex whose metric changed (touch_vertex, called by the
  // remeshing context's set_metric). Stamps come from one increasing clock,
  // so a value computed on tet t when the clock read c is still right while
  // tet_stamp(t) <= c. compact() and assign() renumber everything: they start
  // a new epoch, in which no earlier value counts. The remeshing context's
  // per-tet quality cache rests on this (operators/remeshing_context.h).
  static constexpr bool has_change_stamps = true;
  /// The latest stamp of t and of its four vertices.
  std::uint32_t tet_stamp(Tet t) const {
    const auto& tv = tets_[t];
    return std::max({tet_stamp_[t], vertex_stamp_[tv[0]], vertex_stamp_[tv[1]], vertex_stamp_[tv[2]],
                     vertex_stamp_[tv[3]]});
  }
  std::uint32_t stamp_clock() const { return stamp_clock_; }
  std::uint64_t stamp_epoch() const { return stamp_epoch_; }
  /// v changed in a way the tables do not see (its metric).
  void touch_vertex(Vertex v) { vertex_stamp_[v] = next_stamp(); }

  // ---- changes (the reading side is Mesh_tables_3's) ---------------------------
  void set_point(Vertex v, const Vector_3& p) {
    points_[v] = p;
    touch_vertex(v);
  }
  void set_vertex_class(Vertex v, Vertex_class c) { vertex_class_[v] = c; }
  int vertex_ref(Vertex v) const { return vertex_ref_[v]; }
  void set_incident_tet(Vertex v, Tet t) { vertex_tet_[v] = t; }

  Vertex add_vertex(const Vector_3& p, Vertex_class c, int ref = 0) {
    const Vertex v = claim_vertex(p, c);
    if (v == vertex_ref_.size()) vertex_ref_.push_back(ref);
    else vertex_ref_[v] = ref;
    if (v >= vertex_stamp_.size()) vertex_stamp_.resize(points_.size(), 0);
    touch_vertex(v);
    return v;
  }
  void remove_vertex(Vertex v) { release_vertex(v); }

  void set_neighbor(Tet t, int i, Tet n) { neighbors_[t][i] = n; }
  Tet add_tet(const std::array<Index, 4>& v, int subdomain) {
    const Tet t = claim_tet(v, subdomain);
    if (t >= tet_stamp_.size()) tet_stamp_.resize(tets_.size(), 0);
    tet_stamp_[t] = next_stamp();
    return t;
  }
  void remove_tet(Tet t) { release_tet(t); }

  // ---- conversion -----------------------------------------------------------------

  void assign(const Mesh_data& data, const Classification_options& options = {}) {
    const std::uint64_t epoch = stamp_epoch_;
    *this = Tet_mesh_3();
    stamp_epoch_ = epoch + 1;
    const std::size_t nv = data.points.size();
    for (std::size_t i = 0; i < nv; ++i)
      add_vertex({data.points[i][0], data.points[i][1], data.points[i][2]}, Vertex_class::interior,
                 i < data.point_refs.size() ? data.point_refs[i] : 0);
    for (std::size_t t = 0; t < data.tetrahedra.size(); ++t) {
      const auto& tv = data.tetrahedra[t];
      for (int i = 0; i < 4; ++i) {
        if (tv[i] >= nv) {
          std::ostringstream o;
          o << "tetrahedron " << t + 1 << ": vertex index " << tv[i] + 1 << " out of range [1, " << nv << "]";
          throw Error(o.str());
        }
        for (int j = 0; j < i; ++j)
          if (tv[i] == tv[j]) {
            std::ostringstream o;
            o << "tetrahedron " << t + 1 << ": vertex " << tv[i] + 1 << " repeated";
            throw Error(o.str());
          }
      }
      add_tet(tv, t < data.tetrahedron_refs.size() ? data.tetrahedron_refs[t] : 0);
    }
    build_adjacency();
    assign_boundary(data, options);
    classify(data, options);
  }

  /// The mesh as plain records, compacted (dead entities dropped) in the
  /// current order. Boundary triangles are the patch faces, each once,
  /// oriented outward from the tet of smaller index that holds it (outward
  /// from the domain on the outer boundary). Ridges are written as Edges +
  /// Ridges (except those left at a removed vertex), corners as Corners.
  Mesh_data to_mesh_data(std::vector<Index>* old_to_new = nullptr) const {
    return tables_to_mesh_data(vertex_ref_.data(), old_to_new);
  }

  /// Drops dead entities and renumbers vertices and tets along a Morton
  /// (Z-order) curve, so that neighbours in space are neighbours in memory.
  /// Returns the old-to-new vertex map (invalid_index for removed vertices),
  /// which callers use to permute their per-vertex data. Feature edges left
  /// at a removed vertex are dropped.
  std::vector<Index> compact() {
    std::vector<Vertex> vertex_order;
    std::vector<Tet> tet_order;
    std::vector<Index> vmap = compact_tables(vertex_order, tet_order);
    permute(vertex_ref_, vertex_order);
    new_epoch();
    return vmap;
  }

 private:
  std::uint32_t next_stamp() {
    if (stamp_clock_ == std::numeric_limits<std::uint32_t>::max()) new_epoch();  // the clock wraps: start again
    return ++stamp_clock_;
  }
  /// Every entity stamped anew, in a new epoch (after a renumbering).
  void new_epoch() {
    ++stamp_epoch_;
    stamp_clock_ = 1;
    vertex_stamp_.assign(points_.size(), 1);
    tet_stamp_.assign(tets_.size(), 1);
  }

  /// Face adjacency in O(n log n): sort the 4n face keys, match equal neighbours.
  void build_adjacency() {
    struct Entry {
      Face_key key;
      Index tet;
      int face;
    };
    std::vector<Entry> faces;
    faces.reserve(4 * tets_.size());
    for (Tet t = 0; t < tets_.size(); ++t)
      for (int i = 0; i < 4; ++i) {
        const auto& f = tet_face_vertices[i];
        faces.push_back({face_key(tets_[t][f[0]], tets_[t][f[1]], tets_[t][f[2]]), t, i});
      }
    std::sort(faces.begin(), faces.end(),
              [](const Entry& x, const Entry& y) { return std::tie(x.key, x.tet) < std::tie(y.key, y.tet); });
    for (std::size_t i = 0; i < faces.size();) {
      std::size_t j = i + 1;
      while (j < faces.size() && faces[j].key == faces[i].key) ++j;
      if (j - i > 2) {
        std::ostringstream o;
        o << "face (" << faces[i].key[0] + 1 << ", " << faces[i].key[1] + 1 << ", " << faces[i].key[2] + 1
          << ") is shared by " << (j - i) << " tetrahedra (at most 2 expected): tetrahedra";
        for (std::size_t k = i; k < j; ++k) o << ' ' << faces[k].tet + 1;
        throw Error(o.str());
      }
      if (j - i == 2) {
        neighbors_[faces[i].tet][faces[i].face] = faces[i + 1].tet;
        neighbors_[faces[i + 1].tet][faces[i + 1].face] = faces[i].tet;
      }
      i = j;
    }
    for (Tet t = 0; t < tets_.size(); ++t)
      for (Index v : tets_[t]) vertex_tet_[v] = t;
  }

  /// Patch ids on faces: from the given triangles, and for faces left without
  /// one (outer faces, interfaces between subdomains), from connected regions
  /// of such faces that do not cross a ridge, numbered after the largest given id.
  void assign_boundary(const Mesh_data& data, const Classification_options& options) {
    // Hash given triangles.
    struct Tri {
      Face_key key;
      int ref;
      Index index;
    };
    std::vector<Tri> tris;
    tris.reserve(data.triangles.size());
    const std::size_t nv = points_.size();
    for (std::size_t i = 0; i < data.triangles.size(); ++i) {
      const auto& t = data.triangles[i];
      for (Index v : t)
        if (v >= nv) {
          std::ostringstream o;
          o << "triangle " << i + 1 << ": vertex index " << v + 1 << " out of range [1, " << nv << "]";
          throw Error(o.str());
        }
      tris.push_back({face_key(t[0], t[1], t[2]), i < data.triangle_refs.size() ? data.triangle_refs[i] : 0,
                      Index(i)});
    }
    std::sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) { return a.key < b.key; });
    int max_ref = 0;
    for (const Tri& t : tris) max_ref = std::max(max_ref, t.ref);
    for (Tet t = 0; t < tets_.size(); ++t)
      for (int i = 0; i < 4; ++i) {
        const auto& f = tet_face_vertices[i];
        const Face_key k = face_key(tets_[t][f[0]], tets_[t][f[1]], tets_[t][f[2]]);
        auto it = std::lower_bound(tris.begin(), tris.end(), k,
                                   [](const Tri& a, const Face_key& key) { return a.key < key; });
        if (it != tris.end() && it->key == k) face_patch_[t][i] = it->ref;
      }
    // Faces that must be boundary but were not given: flood fill into new patches.
    auto needs_patch = [&](Tet t, int i) {
      const Tet n = neighbors_[t][i];
      return face_patch_[t][i] == no_patch && (n == invalid_index || subdomain_[n] != subdomain_[t]);
    };
    bool missing = false;
    for (Tet t = 0; t < tets_.size() && !missing; ++t)
      for (int i = 0; i < 4; ++i)
        if (needs_patch(t, i)) missing = true;
    if (missing) fill_missing_patches(needs_patch, max_ref + 1, options);
    // Make both sides of an interface agree.
    for (Tet t = 0; t < tets_.size(); ++t)
      for (int i = 0; i < 4; ++i) {
        const Tet n = neighbors_[t][i];
        if (n == invalid_index || face_patch_[t][i] == no_patch) continue;
        const int j = neighbor_index(n, t);
        face_patch_[n][j] = face_patch_[t][i];
      }
  }

  Vector_3 face_normal(Tet t, int i) const {
    const auto& f = tet_face_vertices[i];
    const Vector_3& a = points_[tets_[t][f[0]]];
    return (points_[tets_[t][f[1]]] - a).cross(points_[tets_[t][f[2]]] - a);
  }

  /// Which of the two tets holding face i of t records it when each face must
  /// be seen once: the tet itself on the outer boundary, the tet of lower
  /// subdomain on an interface (so the normals of one interface all point the
  /// same way, out of the lower subdomain), else the tet of lower index.
  bool owns_face(Tet t, int i) const {
    const Tet n = neighbors_[t][i];
    if (n == invalid_index) return true;
    if (subdomain_[n] != subdomain_[t]) return subdomain_[t] < subdomain_[n];
    return t < n;
  }

  template <class Needs>
  void fill_missing_patches(Needs needs_patch, int first_id, const Classification_options& options) {
    // Boundary faces lacking a patch, grouped by edge-connected regions whose
    // adjacent normals differ by less than the ridge angle: a cube gets its six
    // sides. Interface faces are taken once, from their owner: seen from both
    // sides, each interface edge would have four faces and never be crossed.
    struct F {
      Tet t;
      int i;
      Face_key key;
    };
    std::vector<F> faces;
    for (Tet t = 0; t < tets_.size(); ++t)
      for (int i = 0; i < 4; ++i)
        if (needs_patch(t, i) && owns_face(t, i)) {
          const auto& f = tet_face_vertices[i];
          faces.push_back({t, i, face_key(tets_[t][f[0]], tets_[t][f[1]], tets_[t][f[2]])});
        }
    // Edge -> faces.
    std::vector<std::pair<std::uint64_t, Index>> edges;
    for (Index k = 0; k < faces.size(); ++k) {
      const auto& key = faces[k].key;
      edges.push_back({edge_key(key[0], key[1]), k});
      edges.push_back({edge_key(key[1], key[2]), k});
      edges.push_back({edge_key(key[0], key[2]), k});
    }
    std::sort(edges.begin(), edges.end());
    std::vector<Index> parent(faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](Index x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    const double cos_limit = std::cos(options.ridge_angle_degrees * std::numbers::pi / 180.0);
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i + 1;
      while (j < edges.size() && edges[j].first == edges[i].first) ++j;
      if (j - i == 2) {
        const F& a = faces[edges[i].second];
        const F& b = faces[edges[i + 1].second];
        const Vector_3 na = face_normal(a.t, a.i).normalized(), nb = face_normal(b.t, b.i).normalized();
        const bool same_side_kind = (neighbors_[a.t][a.i] == invalid_index) == (neighbors_[b.t][b.i] == invalid_index);
        if (same_side_kind && na.dot(nb) > cos_limit) parent[find(edges[i].second)] = find(edges[i + 1].second);
      }
      i = j;
    }
    std::unordered_map<Index, int> id_of_root;
    for (Index k = 0; k < faces.size(); ++k) {
      const Index r = find(k);
      auto it = id_of_root.find(r);
      if (it == id_of_root.end()) it = id_of_root.emplace(r, first_id + int(id_of_root.size())).first;
      face_patch_[faces[k].t][faces[k].i] = it->second;
    }
  }

  /// Vertex classes from the boundary: ridges are patch borders, given Ridges,
  /// non-manifold boundary edges and sharp edges; corners are given Corners and
  /// RequiredVertices, ends and junctions of ridges, and sharp ridge turns.
  void classify(const Mesh_data& data, const Classification_options& options) {
    // Boundary edges with the patches and normals of their faces, one record per
    // face side (interfaces are counted once, from the tet of smaller index).
    struct Side {
      std::uint64_t edge;
      int patch;
      Vector_3 normal;
      bool oriented;  // normal outward (outer face) or out of the lower subdomain (interface)
    };
    std::vector<Side> sides;
    for (Tet t = 0; t < tets_.size(); ++t)
      for (int i = 0; i < 4; ++i) {
        if (face_patch_[t][i] == no_patch) continue;
        if (!owns_face(t, i)) continue;
        const Tet n = neighbors_[t][i];
        const bool oriented = n == invalid_index || subdomain_[n] != subdomain_[t];
        const auto& f = tet_face_vertices[i];
        const Index a = tets_[t][f[0]], b = tets_[t][f[1]], c = tets_[t][f[2]];
        const Vector_3 normal = face_normal(t, i).normalized();
        sides.push_back({edge_key(a, b), face_patch_[t][i], normal, oriented});
        sides.push_back({edge_key(b, c), face_patch_[t][i], normal, oriented});
        sides.push_back({edge_key(c, a), face_patch_[t][i], normal, oriented});
        for (Index v : {a, b, c}) vertex_class_[v] = Vertex_class::surface;
      }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.edge < y.edge; });
    const double cos_ridge = std::cos(options.ridge_angle_degrees * std::numbers::pi / 180.0);
    for (std::size_t i = 0; i < sides.size();) {
      std::size_t j = i + 1;
      while (j < sides.size() && sides[j].edge == sides[i].edge) ++j;
      bool ridge = (j - i) != 2;
      if (!ridge) {
        // With consistent normals a knife edge (normals nearly opposite) is a
        // ridge; only faces inside one subdomain, whose normals may point
        // either way, compare the angle up to sign.
        const double cos_angle = sides[i].normal.dot(sides[i + 1].normal);
        const bool consistent = sides[i].oriented && sides[i + 1].oriented;
        ridge = sides[i].patch != sides[i + 1].patch || (consistent ? cos_angle : std::abs(cos_angle)) < cos_ridge;
      }
      if (ridge) feature_edges_[sides[i].edge] = 0;
      i = j;
    }
    for (std::size_t e = 0; e < data.edges.size(); ++e)
      for (Index v : data.edges[e])
        if (v >= points_.size()) {
          std::ostringstream o;
          o << "edge " << e + 1 << ": vertex index " << v + 1 << " out of range [1, " << points_.size() << "]";
          throw Error(o.str());
        }
    for (std::size_t e = 0; e < data.ridges.size(); ++e) {
      const Index ei = data.ridges[e];
      if (ei >= data.edges.size()) {
        std::ostringstream o;
        o << "ridge " << e + 1 << ": edge index " << ei + 1 << " out of range [1, " << data.edges.size() << "]";
        throw Error(o.str());
      }
      feature_edges_[edge_key(data.edges[ei][0], data.edges[ei][1])] =
          ei < data.edge_refs.size() ? data.edge_refs[ei] : 0;
    }
    // Edges in Edges (not only Ridges) carry their refs onto matching ridges.
    for (std::size_t e = 0; e < data.edges.size(); ++e) {
      auto it = feature_edges_.find(edge_key(data.edges[e][0], data.edges[e][1]));
      if (it != feature_edges_.end() && e < data.edge_refs.size()) it->second = data.edge_refs[e];
    }
    // Ridge vertices, corners at ends, junctions and sharp turns.
    std::vector<std::vector<Index>> ridge_neighbors(points_.size());
    for (const auto& [key, ref] : feature_edges_) {
      const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
      ridge_neighbors[a].push_back(b);
      ridge_neighbors[b].push_back(a);
    }
    for (Index v = 0; v < points_.size(); ++v) {
      const auto& rn = ridge_neighbors[v];
      if (rn.empty()) continue;
      if (rn.size() != 2) {
        vertex_class_[v] = Vertex_class::corner;
        continue;
      }
      const Vector_3 d0 = (points_[rn[0]] - points_[v]).normalized();
      const Vector_3 d1 = (points_[v] - points_[rn[1]]).normalized();
      vertex_class_[v] = d0.dot(d1) < cos_ridge ? Vertex_class::corner : Vertex_class::ridge;
    }
    for (Index c : data.corners) {
      if (c >= points_.size()) throw Error("corner index " + std::to_string(c + 1) + " out of range");
      vertex_class_[c] = Vertex_class::corner;
    }
    for (Index c : data.required_vertices) {
      if (c >= points_.size()) throw Error("required vertex index " + std::to_string(c + 1) + " out of range");
      vertex_class_[c] = Vertex_class::corner;
    }
    // A ridge vertex whose two ridge edges belong to different feature lines
    // (refs), or a surface vertex touching three patches, is a corner too.
    for (Index v = 0; v < points_.size(); ++v) {
      const auto& rn = ridge_neighbors[v];
      if (rn.size() == 2 && vertex_class_[v] == Vertex_class::ridge &&
          feature_edge_ref(v, rn[0]) != feature_edge_ref(v, rn[1]))
        vertex_class_[v] = Vertex_class::corner;
    }
  }

  std::vector<int> vertex_ref_;
  std::vector<std::uint32_t> vertex_stamp_, tet_stamp_;
  std::uint32_t stamp_clock_ = 1;
  std::uint64_t stamp_epoch_ = 0;
};

static_assert(Remeshable_mesh_3<Tet_mesh_3>);

}  // namespace Anisotropic_remeshing_3

#endif
