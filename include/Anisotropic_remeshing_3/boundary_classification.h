// Anisotropic_remeshing_3 — the boundary classification every mesh model
// shares: from plain records (Mesh_data), the face adjacency, a patch id on
// every boundary and interface face (given triangles first; faces left
// without one get patches of connected regions between ridges), the ridges
// (patch borders, given Ridges, non-manifold and sharp boundary edges) and
// the vertex classes (interior, surface, ridge, corner). The result is the
// side tables a model keeps beside its coordinates and connectivity
// (Mesh_side_tables_3, mesh_tables.h): Tet_mesh_3, the CGAL backend and a
// user's adaptor (examples/user_mesh.cpp) fill theirs from it.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_CLASSIFICATION_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_CLASSIFICATION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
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

/// Computes the side tables of a Mesh_data in place of a mesh model: the
/// methods are those Tet_mesh_3 used on its own tables, on the records'
/// arrays.
class Boundary_classifier {
 public:
  using Vertex = Index;
  using Tet = Index;

  Boundary_classifier(const Mesh_data& data, Mesh_side_tables_3& out)
      : tets_(data.tetrahedra),
        neighbors_(out.neighbors),
        face_patch_(out.face_patches),
        vertex_class_(out.vertex_classes),
        vertex_tet_(out.incident_tets),
        feature_edges_(out.feature_edges) {
    const std::size_t nv = data.points.size(), nt = data.tetrahedra.size();
    points_.reserve(nv);
    for (const auto& p : data.points) points_.emplace_back(p[0], p[1], p[2]);
    for (std::size_t t = 0; t < nt; ++t) {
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
      subdomain_.push_back(t < data.tetrahedron_refs.size() ? data.tetrahedron_refs[t] : 0);
    }
    out.vertex_classes.assign(nv, Vertex_class::interior);
    out.incident_tets.assign(nv, invalid_index);
    out.vertex_alive.assign(nv, 1);
    out.neighbors.assign(nt, {invalid_index, invalid_index, invalid_index, invalid_index});
    out.face_patches.assign(nt, {no_patch, no_patch, no_patch, no_patch});
    out.feature_edges.clear();
    out.free_vertices.clear();
    out.free_tets.clear();
  }

  void run(const Mesh_data& data, const Classification_options& options) {
    build_adjacency();
    assign_boundary(data, options);
    classify(data, options);
  }

 private:
  int neighbor_index(Tet t, Tet n) const {
    for (int i = 0; i < 4; ++i)
      if (neighbors_[t][i] == n) return i;
    return -1;
  }
  int feature_edge_ref(Vertex a, Vertex b) const { return ridge_ref(feature_edges_, a, b); }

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

  const std::vector<std::array<Index, 4>>& tets_;
  std::vector<Vector_3> points_;
  std::vector<int> subdomain_;
  std::vector<std::array<Tet, 4>>& neighbors_;
  std::vector<std::array<int, 4>>& face_patch_;
  std::vector<Vertex_class>& vertex_class_;
  std::vector<Tet>& vertex_tet_;
  Ridge_table& feature_edges_;
};

}  // namespace internal

/// The side tables of the mesh in `data` (adjacency, face patches, vertex
/// classes, incident tets, ridges; every vertex alive, no free slot), indexed
/// like `data.points` and `data.tetrahedra`: what a model needs beside its
/// coordinates and connectivity. Throws Error for out-of-range indices, tets
/// with a repeated vertex and faces in more than two tets (orientation is
/// checked by validity.h).
inline Mesh_side_tables_3 classify_boundary(const Mesh_data& data, const Classification_options& options = {}) {
  Mesh_side_tables_3 tables;
  internal::Boundary_classifier classifier(data, tables);
  classifier.run(data, options);
  return tables;
}

}  // namespace Anisotropic_remeshing_3

#endif
