// Anisotropic_remeshing_3 — replace a set of tets (a cavity) by new tets that
// fill the same region: the one mechanism behind split, collapse and swaps.
//
// `plan` matches the faces of the new tets with each other and with the faces
// of the cavity boundary (by sorted vertex triple) and refuses, without
// touching the mesh, any result that would not be a conforming mesh: a face
// in three tets (the duplicate faces of the paper's Fig. 2), a duplicated tet,
// a hole, two boundary patches glued together. `commit` then rewrites the
// tets and the adjacency. Orientation and quality are the operators' checks.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_CAVITY_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_CAVITY_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <algorithm>
#include <array>
#include <span>
#include <vector>

namespace Anisotropic_remeshing_3 {

class Cavity {
 public:
  /// Plans replacing `old_tets` by `new_tets`. When `renamed` is set, vertex
  /// renamed.first of the cavity boundary faces is read as renamed.second
  /// (an edge collapse). Faces of tets outside the cavity that no new tet
  /// covers become boundary faces of patch `exposed_patch` when one is given
  /// (a boundary cap removed); otherwise they are a hole. Returns false when
  /// the result would not conform.
  template <Remeshable_mesh_3 Mesh>
  bool plan(const Mesh& mesh, std::span<const Index> old_tets, std::span<const New_tet> new_tets,
            std::pair<Index, Index> renamed = {invalid_index, invalid_index}, int exposed_patch = no_patch) {
    old_.assign(old_tets.begin(), old_tets.end());
    std::sort(old_.begin(), old_.end());
    new_.assign(new_tets.begin(), new_tets.end());
    records_.clear();
    auto rename = [&](Index v) { return v == renamed.first ? renamed.second : v; };
    auto in_cavity = [&](Index t) { return std::binary_search(old_.begin(), old_.end(), t); };
    // Faces on the cavity boundary.
    for (Index t : old_) {
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const Index n = mesh.neighbor(t, i);
        if (n != invalid_index && in_cavity(n)) continue;
        const auto& f = tet_face_vertices[i];
        const Index a = rename(tv[f[0]]), b = rename(tv[f[1]]), c = rename(tv[f[2]]);
        if (a == b || b == c || a == c) continue;  // collapsed to an edge
        Face r;
        r.key = face_key(a, b, c);
        r.kind = Face::outside;
        r.tet = n;
        r.face = n == invalid_index ? -1 : neighbor_face(mesh, n, t);
        r.patch = mesh.face_patch(t, i);
        r.opposite = n == invalid_index ? invalid_index : mesh.tet_vertices(n)[r.face];
        records_.push_back(r);
      }
    }
    for (Index k = 0; k < new_.size(); ++k)
      for (int i = 0; i < 4; ++i) {
        const auto& tv = new_[k].vertices;
        const auto& f = tet_face_vertices[i];
        Face r;
        r.key = face_key(tv[f[0]], tv[f[1]], tv[f[2]]);
        r.kind = Face::inside;
        r.tet = k;
        r.face = i;
        r.patch = new_[k].patch[i];
        r.opposite = tv[i];
        records_.push_back(r);
      }
    std::sort(records_.begin(), records_.end(), [](const Face& x, const Face& y) {
      return x.key != y.key ? x.key < y.key : x.kind < y.kind;
    });
    links_.clear();
    for (std::size_t i = 0; i < records_.size();) {
      std::size_t j = i + 1;
      while (j < records_.size() && records_[j].key == records_[i].key) ++j;
      if (j - i > 2) return false;  // a face in three tets
      const Face& x = records_[i];
      if (j - i == 1) {
        if (x.kind == Face::inside) {
          if (x.patch == no_patch) return false;  // an open face inside the domain: a hole
          links_.push_back({x, Face{}});
        } else if (x.tet != invalid_index) {
          if (exposed_patch == no_patch || x.patch != no_patch) return false;  // a cavity face left uncovered
          Face e = x;
          e.patch = exposed_patch;
          links_.push_back({e, Face{}});  // becomes a boundary face of the tet beyond
        }
        // An unmatched outer boundary face of the cavity was subdivided: dropped.
      } else {
        const Face& y = records_[i + 1];
        if (x.kind == Face::inside && y.kind == Face::inside) {
          if (x.opposite == y.opposite) return false;  // the same tet twice
        } else if (x.kind != y.kind) {  // x: cavity face, y: new face (sorted so)
          if (x.tet != invalid_index && x.opposite == y.opposite) return false;  // duplicate tet
        } else {
          // Two cavity faces glued together (collapse).
          if (x.tet == invalid_index && y.tet == invalid_index) return false;
          if (x.tet == y.tet) return false;
          if (x.patch != no_patch && y.patch != no_patch) return false;
          if (x.tet != invalid_index && y.tet != invalid_index && x.opposite == y.opposite) return false;
        }
        links_.push_back({x, y});
      }
      i = j;
    }
    // A backend whose mesh is embedded in more than the domain (a CGAL
    // triangulation keeps cells outside it) may refuse a change of the
    // domain boundary it cannot follow there (optional, see doc/concepts.md).
    if constexpr (Cavity_vetoing_mesh_3<Mesh>)
      if (!mesh.accepts_cavity(std::span<const Index>(old_), std::span<const New_tet>(new_), renamed)) return false;
    return true;
  }

  /// Applies the last successful plan. Returns the indices of the new tets.
  template <Remeshable_mesh_3 Mesh>
  const std::vector<Index>& commit(Mesh& mesh) {
    for (Index t : old_) mesh.remove_tet(t);
    created_.clear();
    for (const New_tet& nt : new_) created_.push_back(mesh.add_tet(nt.vertices, nt.subdomain));
    auto set = [&](const Face& f, Index n, int patch) {
      const Index t = f.kind == Face::inside ? created_[f.tet] : f.tet;
      if (t == invalid_index) return;
      mesh.set_neighbor(t, f.face, n);
      mesh.set_face_patch(t, f.face, patch);
    };
    for (const auto& [x, y] : links_) {
      if (y.kind == Face::none) {  // new boundary face
        set(x, invalid_index, x.patch);
        continue;
      }
      const int patch = x.patch != no_patch ? x.patch : y.patch;
      const Index tx = x.kind == Face::inside ? created_[x.tet] : x.tet;
      const Index ty = y.kind == Face::inside ? created_[y.tet] : y.tet;
      set(x, ty, patch);
      set(y, tx, patch);
    }
    for (Index k = 0; k < created_.size(); ++k)
      for (Index v : new_[k].vertices) mesh.set_incident_tet(v, created_[k]);
    // Outside tets glued together may be the only ones left at some vertices.
    for (const auto& [x, y] : links_)
      for (const Face* f : {&x, &y})
        if (f->kind == Face::outside && f->tet != invalid_index)
          for (Index v : mesh.tet_vertices(f->tet)) {
            const Index it = mesh.incident_tet(v);
            if (it == invalid_index || !mesh.is_tet_alive(it) || !contains(mesh.tet_vertices(it), v))
              mesh.set_incident_tet(v, f->tet);
          }
    if constexpr (Cavity_observing_mesh_3<Mesh>) mesh.cavity_committed();  // optional, as accepts_cavity
    return created_;
  }

  const std::vector<Index>& created() const { return created_; }

 private:
  struct Face {
    enum Kind : int { outside = 0, inside = 1, none = 2 };
    Face_key key{};
    int kind = none;
    Index tet = invalid_index;  // outside: the mesh tet beyond; inside: index into new_
    int face = -1;
    int patch = no_patch;
    Index opposite = invalid_index;  // vertex opposite the face in `tet`
  };

  static bool contains(const std::array<Index, 4>& tv, Index v) {
    return tv[0] == v || tv[1] == v || tv[2] == v || tv[3] == v;
  }
  template <class Mesh>
  static int neighbor_face(const Mesh& mesh, Index n, Index t) {
    for (int j = 0; j < 4; ++j)
      if (mesh.neighbor(n, j) == t) return j;
    return -1;
  }

  std::vector<Index> old_;
  std::vector<New_tet> new_;
  std::vector<Face> records_;
  std::vector<std::pair<Face, Face>> links_;
  std::vector<Index> created_;
};

}  // namespace Anisotropic_remeshing_3

#endif
