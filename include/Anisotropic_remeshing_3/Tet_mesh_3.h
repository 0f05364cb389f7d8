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

#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The default mesh: a model of Remeshable_mesh_3 on the library's own
/// tables (internal::Mesh_tables_3), with a reference per vertex and change
/// stamps; built from records by classify_boundary().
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

  /// Replaces the mesh by the one in `data` (see the constructor); a new
  /// stamp epoch. On bad records throws Error and leaves the mesh as it was.
  void assign(const Mesh_data& data, const Classification_options& options = {}) {
    Mesh_side_tables_3 side = classify_boundary(data, options);
    const std::uint64_t epoch = stamp_epoch_;
    *this = Tet_mesh_3();
    stamp_epoch_ = epoch + 1;
    for (std::size_t i = 0; i < data.points.size(); ++i)
      add_vertex({data.points[i][0], data.points[i][1], data.points[i][2]}, Vertex_class::interior,
                 i < data.point_refs.size() ? data.point_refs[i] : 0);
    for (std::size_t t = 0; t < data.tetrahedra.size(); ++t)
      add_tet(data.tetrahedra[t], t < data.tetrahedron_refs.size() ? data.tetrahedron_refs[t] : 0);
    take_side_tables(std::move(side));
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

  std::vector<int> vertex_ref_;
  std::vector<std::uint32_t> vertex_stamp_, tet_stamp_;
  std::uint32_t stamp_clock_ = 1;
  std::uint64_t stamp_epoch_ = 0;
};

static_assert(Remeshable_mesh_3<Tet_mesh_3>);

}  // namespace Anisotropic_remeshing_3

#endif
