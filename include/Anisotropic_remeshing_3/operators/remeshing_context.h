// Anisotropic_remeshing_3 — the state every local operator shares: the mesh,
// the metric field, the metric at each vertex (with its logarithm and √det,
// computed once per vertex per change), the acceptance tolerances, the
// visitors the operators call (the vertex fields that ride along, the
// user's), and reusable scratch buffers (no heap allocation in the inner
// loop once they have grown).
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_REMESHING_CONTEXT_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_REMESHING_CONTEXT_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/operators/adapt_visitor.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/quality_acceptance.h>
#include <Anisotropic_remeshing_3/predicates.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Counts of the operations applied, per pass and in total.
struct Operation_counts {
  std::size_t splits = 0, collapses = 0, edge_swaps = 0, face_swaps = 0, moves = 0;
  std::size_t rejected = 0;  // operations tried and refused (validity or quality)
  std::size_t projections = 0;          // boundary vertices moved onto the true geometry
  std::size_t projections_refused = 0;  // curved boundary points that would have inverted a tet: kept nearer the straight point
  std::size_t swaps() const { return edge_swaps + face_swaps; }
  Operation_counts& operator+=(const Operation_counts& o) {
    splits += o.splits, collapses += o.collapses, edge_swaps += o.edge_swaps;
    face_swaps += o.face_swaps, moves += o.moves, rejected += o.rejected;
    projections += o.projections, projections_refused += o.projections_refused;
    return *this;
  }
  Operation_counts& operator-=(const Operation_counts& o) {
    splits -= o.splits, collapses -= o.collapses, edge_swaps -= o.edge_swaps;
    face_swaps -= o.face_swaps, moves -= o.moves, rejected -= o.rejected;
    projections -= o.projections, projections_refused -= o.projections_refused;
    return *this;
  }
};

/// A field given at vertices (a solution) carried to new vertices by linear
/// interpolation.
struct Vertex_field {
  int components = 1;
  std::vector<double> values;  // vertex_capacity * components
};

/// The library's own model of Adapt_visitor: Vertex_fields carried to new and
/// moved vertices by the hooks' weights (Σ w_i values(source_i)), and
/// renumbered with the mesh.
class Vertex_field_transfer final : public Adapt_visitor {
 public:
  std::vector<Vertex_field>& fields() { return fields_; }
  bool empty() const { return fields_.empty(); }
  void after_split(Index v, std::span<const Index> src, std::span<const double> w) override { interpolate(v, src, w); }
  void after_move(Index v, std::span<const Index> src, std::span<const double> w) override { interpolate(v, src, w); }
  void after_renumber(std::span<const Index> old_to_new) override {
    std::size_t n = 0;
    for (Index x : old_to_new)
      if (x != invalid_index) n = std::max<std::size_t>(n, x + 1);
    for (Vertex_field& f : fields_) {
      std::vector<double> values(n * f.components);
      for (Index v = 0; v < old_to_new.size(); ++v)
        if (old_to_new[v] != invalid_index && std::size_t(v + 1) * f.components <= f.values.size())
          std::copy_n(f.values.begin() + std::size_t(v) * f.components, f.components,
                      values.begin() + std::size_t(old_to_new[v]) * f.components);
      f.values = std::move(values);
    }
  }

 private:
  /// Field values at v := Σ w_i values(src_i).
  void interpolate(Index v, std::span<const Index> src, std::span<const double> w) {
    for (Vertex_field& f : fields_) {
      const std::size_t need = std::size_t(v + 1) * f.components;
      if (f.values.size() < need) f.values.resize(std::max(need, f.values.size() * 3 / 2), 0.0);
      for (int c = 0; c < f.components; ++c) {
        double s = 0.0;
        for (std::size_t i = 0; i < src.size(); ++i) s += w[i] * f.values[std::size_t(src[i]) * f.components + c];
        f.values[std::size_t(v) * f.components + c] = s;
      }
    }
  }
  std::vector<Vertex_field> fields_;
};

template <Remeshable_mesh_3 Mesh, Metric_field_3 Field>
class Remeshing_context {
 public:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

  Remeshing_context(Mesh& mesh, const Field& field) : mesh_(mesh), field_(field) {
    if constexpr (requires { requires Field::ignores_corners; }) corners_ignored_ = true;
    else if constexpr (requires { field.corners_ignored(); }) corners_ignored_ = field.corners_ignored();
    const std::size_t n = mesh.vertex_capacity();
    metric_.resize(n), sqrt_det_.resize(n);
    for (Index v = 0; v < n; ++v)
      if (mesh.is_vertex_alive(v)) set_metric(v, metric_at_vertex(field, v, mesh.point(v)));
  }

  Mesh& mesh() { return mesh_; }
  const Mesh& mesh() const { return mesh_; }
  const Field& field() const { return field_; }
  Quality_acceptance& acceptance() { return acceptance_; }
  const Quality_acceptance& acceptance() const { return acceptance_; }
  Operation_counts& counts() { return counts_; }

  /// The true geometry of boundary patches (none: the discrete surface).
  const Boundary_projector* geometry() const { return geometry_; }
  void set_geometry(const Boundary_projector* g) { geometry_ = g; }
  /// The initial discrete surface (the input's boundary triangles), onto which
  /// vertices moved on curved patches without a true geometry are projected.
  const Boundary_projector* initial_surface() const { return initial_surface_; }
  void set_initial_surface(const Boundary_projector* g) { initial_surface_ = g; }
  /// The largest distance allowed between a boundary edge's midpoint and its
  /// patch's true geometry (Adapt_parameters::hausd; 0: not checked).
  double hausd() const { return hausd_; }
  void set_hausd(double h) { hausd_ = h; }
  /// When set, boundary vertices, edges and faces are not touched (--nosurf).
  bool keep_boundary() const { return keep_boundary_; }
  void set_keep_boundary(bool k) { keep_boundary_ = k; }

  /// Frozen vertices (Adapt_parameters::frozen_patches): the vertices of the
  /// frozen faces. A frozen vertex is never moved nor removed; an edge with
  /// two frozen ends on the boundary is never split, collapsed nor swapped,
  /// so every frozen face survives bit-identical. New vertices are never
  /// frozen. Data, not a lock: the parallel driver freezes part interfaces
  /// with it, the boundary layers their layers.
  bool frozen(Index v) const { return v < frozen_.size() && frozen_[v] != 0; }
  bool has_frozen() const { return any_frozen_; }
  /// Freezes the vertices of every boundary face whose patch is in `patches` (sorted).
  void freeze_patches(std::span<const int> patches) {
    frozen_.assign(mesh_.vertex_capacity(), 0);
    any_frozen_ = false;
    if (patches.empty()) return;
    for (Index t = 0; t < mesh_.tet_capacity(); ++t) {
      if (!mesh_.is_tet_alive(t)) continue;
      const auto tv = mesh_.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const int patch = mesh_.face_patch(t, i);
        if (patch == no_patch || !std::binary_search(patches.begin(), patches.end(), patch)) continue;
        for (int k = 0; k < 4; ++k)
          if (k != i) frozen_[tv[k]] = 1, any_frozen_ = true;
      }
    }
  }

  const Metric_3& metric(Index v) const { return metric_[v]; }
  /// ln M_v, computed on demand (no operator needs it in its inner loop;
  /// computing it at every set_metric was an eigen-solve per new or moved
  /// vertex for nothing).
  Symmetric_3 log_metric(Index v) const { return metric_[v].log(); }
  std::span<const Metric_3> metrics() const { return metric_; }

  void set_metric(Index v, const Metric_3& m) {
    if (v >= metric_.size()) grow(v + 1);
    metric_[v] = m;
    sqrt_det_[v] = std::sqrt(std::max(0.0, m.determinant()));
    if constexpr (stamped) mesh_.touch_vertex(v);
  }

  /// The field's interpolation of `corners` at weights `w` at p (a new or
  /// moved vertex's metric). A field that ignores them locates p itself (a
  /// background mesh): then its location starts from the cell where vertex
  /// `near`'s metric was found (its own old place for a move, an end of the
  /// edge for a split), a step or two from p, in place of the field's own
  /// start (its grid, far in a graded mesh: 9.7 steps per point on the
  /// UGAWG cube ×2 step). The cell found waits for keep_cell().
  Metric_3 interpolate_near(const Vector_3& p, std::span<const Metric_3> corners, std::span<const double> w,
                            Index near) const {
    if (!corners_ignored_) return field_.interpolate(p, corners, w);
    Location_hint hint;
    if (near < cell_.size()) hint.cell = cell_[near], hint.cell_owner = cell_owner_;
    const Metric_3 m = field_.metric(p, hint);
    found_cell_ = hint.cell, cell_owner_ = hint.cell_owner;
    return m;
  }
  /// The field's interpolation ignores the corners (statically, or a
  /// type-erased field's answer): it locates the point itself.
  bool corners_ignored() const { return corners_ignored_; }
  /// The cell where v's metric was found (interpolate_near, kept), or invalid_index.
  Index located_cell(Index v) const { return v < cell_.size() ? cell_[v] : invalid_index; }
  /// v's metric is the last interpolate_near()'s: so is its cell.
  void keep_cell(Index v) {
    if (!corners_ignored_) return;
    if (v >= cell_.size()) cell_.resize(std::max<std::size_t>(v + 1, cell_.size() * 3 / 2 + 16), invalid_index);
    cell_[v] = found_cell_;
  }

  /// Replaces every vertex metric (e.g. after gradation).
  void set_metrics(std::span<const Metric_3> m) {
    for (Index v = 0; v < m.size(); ++v)
      if (mesh_.is_vertex_alive(v)) set_metric(v, m[v]);
  }

  // ---- visitors: the vertex fields that ride along, and the user's ---------------
  std::vector<Vertex_field>& vertex_fields() { return transfer_.fields(); }
  bool has_vertex_fields() const { return !transfer_.empty(); }
  /// The user's visitor (Adapt_parameters::visitor; null: none).
  void set_visitor(Adapt_visitor* v) { visitor_ = v; }
  Adapt_visitor* visitor() const { return visitor_; }
  /// The hooks the operators call (Adapt_visitor): each goes to the vertex
  /// field transfer (when there are fields), then to the user's visitor.
  void after_split(Index v, std::span<const Index> src, std::span<const double> w) {
    if (!transfer_.empty()) transfer_.after_split(v, src, w);
    if (visitor_) visitor_->after_split(v, src, w);
  }
  void after_move(Index v, std::span<const Index> src, std::span<const double> w) {
    if (!transfer_.empty()) transfer_.after_move(v, src, w);
    if (visitor_) visitor_->after_move(v, src, w);
  }
  void before_collapse(Index removed, Index kept) {
    if (visitor_) visitor_->before_collapse(removed, kept);
  }
  void after_collapse(Index removed, Index kept) {
    if (visitor_) visitor_->after_collapse(removed, kept);
  }
  void after_swap(std::span<const Index> new_tets) {
    if (visitor_) visitor_->after_swap(new_tets);
  }

  // ---- metric measures ----------------------------------------------------------

  /// Eq. 1 length of edge (a, b).
  double edge_length(Index a, Index b) const {
    const Vector_3 e = mesh_.point(b) - mesh_.point(a);
    const double la = std::sqrt(std::max(0.0, metric_[a].squared_length(e)));
    const double lb = std::sqrt(std::max(0.0, metric_[b].squared_length(e)));
    return edge_length_from_ends(la, lb);
  }
  /// Length of the edge from point p with metric mp to vertex b.
  double edge_length(const Vector_3& p, const Metric_3& mp, Index b) const {
    const Vector_3 e = mesh_.point(b) - p;
    return edge_length_from_ends(mp.length(e), metric_[b].length(e));
  }

  /// UGAWG mean-ratio quality of the tet with these vertices, the metric being
  /// the corner metric of largest determinant (the reported measure, so the
  /// engine optimises what benchmarks measure).
  double quality(const std::array<Index, 4>& v) const {
    std::array<Vector_3, 4> p = {mesh_.point(v[0]), mesh_.point(v[1]), mesh_.point(v[2]), mesh_.point(v[3])};
    return quality(p, v);
  }
  double quality(const std::array<Vector_3, 4>& p, const std::array<Index, 4>& v) const {
    int best = 0;
    for (int i = 1; i < 4; ++i)
      if (sqrt_det_[v[i]] > sqrt_det_[v[best]]) best = i;
    return mean_ratio_quality(p, metric_[v[best]].tensor(), sqrt_det_[v[best]]);
  }
  /// The points of v with vertex `moved` at p, and the metric the quality
  /// uses (the corner's of largest determinant, m at `moved`) with its √det.
  const Symmetric_3& gather_with(const std::array<Index, 4>& v, Index moved, const Vector_3& p, const Metric_3& m,
                                 double sqrt_det_m, std::array<Vector_3, 4>& pts, double& best_det) const {
    int best = -1;
    best_det = -1.0;
    for (int i = 0; i < 4; ++i) {
      const bool is_moved = v[i] == moved;
      pts[i] = is_moved ? p : mesh_.point(v[i]);
      const double d = is_moved ? sqrt_det_m : sqrt_det_[v[i]];
      if (d > best_det) best_det = d, best = i;
    }
    return v[best] == moved ? m.tensor() : metric_[v[best]].tensor();
  }
  /// Quality with vertex `moved` of v placed at p with metric m (for trial moves).
  double quality_with(const std::array<Index, 4>& v, Index moved, const Vector_3& p, const Metric_3& m,
                      double sqrt_det_m) const {
    std::array<Vector_3, 4> pts;
    double best_det;
    const Symmetric_3& mb = gather_with(v, moved, p, m, sqrt_det_m, pts, best_det);
    return mean_ratio_quality(pts, mb, best_det);
  }
  /// quality_with(v, moved, p, m, sqrt_det_m) cubed, computed without its
  /// cube root: q³ = sign(r) r² / (Σ l²/6)³ orders tets as q does (x³ is
  /// increasing), so a trial move compares q³ with q_beat³ and takes the one
  /// cube root of its worst tet only (the root was most of the trial moves'
  /// quality cost, and they most of the engine's).
  double quality_cubed_with(const std::array<Index, 4>& v, Index moved, const Vector_3& p, const Metric_3& m,
                            double sqrt_det_m) const {
    std::array<Vector_3, 4> pts;
    double best_det;
    const Symmetric_3& mb = gather_with(v, moved, p, m, sqrt_det_m, pts, best_det);
    const double vol = tet_volume(pts[0], pts[1], pts[2], pts[3]) * best_det;
    double sum = 0.0;
    for (const auto& ev : tet_edge_vertices) sum += mb.quadratic_form(pts[ev[1]] - pts[ev[0]]);
    if (!(sum > 0.0)) return 0.0;
    constexpr double v_eq = 0.11785113019775792;  // 1/(6√2), as mean_ratio_quality
    const double r = vol / v_eq, s = sum / 6.0;
    return std::copysign(r * r, r) / (s * s * s);
  }
  /// The quality of live tet t. With a mesh that stamps its changes
  /// (Tet_mesh_3::has_change_stamps) it is cached per tet and recomputed
  /// only when t, one of its vertices or one of their metrics changed since.
  double tet_quality(Index t) const {
    if constexpr (stamped) {
      if (quality_epoch_ != mesh_.stamp_epoch()) {
        quality_epoch_ = mesh_.stamp_epoch();
        quality_stamp_.assign(mesh_.tet_capacity(), 0);
        quality_cache_.resize(mesh_.tet_capacity());
      }
      if (t >= quality_stamp_.size()) {
        const std::size_t n = std::max<std::size_t>(mesh_.tet_capacity(), t + 1);
        quality_stamp_.resize(n, 0), quality_cache_.resize(n);
      }
      if (quality_stamp_[t] != 0 && mesh_.tet_stamp(t) <= quality_stamp_[t]) return quality_cache_[t];
      const double q = quality(mesh_.tet_vertices(t));
      quality_cache_[t] = q, quality_stamp_[t] = mesh_.stamp_clock();
      return q;
    } else {
      return quality(mesh_.tet_vertices(t));
    }
  }

  /// Exact orientation test of a tet given by vertices (one may be at a trial point).
  bool is_positive(const std::array<Index, 4>& v) const {
    return orientation(mesh_.point(v[0]), mesh_.point(v[1]), mesh_.point(v[2]), mesh_.point(v[3])) ==
           CGAL::POSITIVE;
  }
  bool is_positive_with(const std::array<Index, 4>& v, Index moved, const Vector_3& p) const {
    auto pt = [&](int i) -> Vector_3 { return v[i] == moved ? p : Vector_3(mesh_.point(v[i])); };  // by value: point() may return one
    return orientation(pt(0), pt(1), pt(2), pt(3)) == CGAL::POSITIVE;
  }
  /// The library's one orientation predicate (predicates.h).
  static CGAL::Orientation orientation(const Vector_3& a, const Vector_3& b, const Vector_3& c, const Vector_3& d) {
    return Anisotropic_remeshing_3::orientation(a, b, c, d);
  }

  /// Makes room for per-vertex data of a new vertex index.
  void grow(std::size_t n) {
    if (n <= metric_.size()) return;
    const std::size_t cap = std::max(n, metric_.size() * 3 / 2 + 16);
    metric_.resize(cap), sqrt_det_.resize(cap, 0.0);
  }

  /// After Mesh::compact(): permutes per-vertex data by the old-to-new map
  /// (and tells the visitors).
  void renumber(const std::vector<Index>& old_to_new) {
    std::size_t n = 0;
    for (Index x : old_to_new)
      if (x != invalid_index) n = std::max<std::size_t>(n, x + 1);
    std::vector<Metric_3> m(n);
    std::vector<double> s(n);
    for (Index v = 0; v < old_to_new.size(); ++v)
      if (old_to_new[v] != invalid_index)
        m[old_to_new[v]] = metric_[v], s[old_to_new[v]] = sqrt_det_[v];
    metric_ = std::move(m), sqrt_det_ = std::move(s);
    if (!cell_.empty()) {
      std::vector<Index> c(n, invalid_index);
      for (Index v = 0; v < old_to_new.size() && v < cell_.size(); ++v)
        if (old_to_new[v] != invalid_index) c[old_to_new[v]] = cell_[v];
      cell_ = std::move(c);
    }
    if (any_frozen_) {
      std::vector<std::uint8_t> fz(n, 0);
      for (Index v = 0; v < old_to_new.size() && v < frozen_.size(); ++v)
        if (old_to_new[v] != invalid_index) fz[old_to_new[v]] = frozen_[v];
      frozen_ = std::move(fz);
    }
    if (!transfer_.empty()) transfer_.after_renumber(old_to_new);
    if (visitor_) visitor_->after_renumber(old_to_new);
  }

  /// The vertices of `tets` other than `skip_a` and `skip_b`, each once, in
  /// increasing order (a link, or a ring): gathered with a mark per vertex,
  /// then only the distinct ones sorted (a sort of every corner was a tenth
  /// of the run).
  template <class Tets>
  void gather_vertices(const Tets& tets, Index skip_a, Index skip_b, std::vector<Index>& out) const {
    out.clear();
    if (vertex_mark_.size() < mesh_.vertex_capacity()) vertex_mark_.resize(mesh_.vertex_capacity(), 0);
    for (Index t : tets)
      for (Index w : mesh_.tet_vertices(t))
        if (w != skip_a && w != skip_b && !vertex_mark_[w]) vertex_mark_[w] = 1, out.push_back(w);
    for (Index w : out) vertex_mark_[w] = 0;
    std::sort(out.begin(), out.end());
  }

  // Scratch buffers shared by the operators (one operator runs at a time).
  std::vector<Index> ball, ball2, shell, link, link2;
  std::vector<std::array<Index, 4>> new_tets;

 private:
  static constexpr bool stamped = requires { requires Mesh::has_change_stamps; };
  Mesh& mesh_;
  const Field& field_;
  std::vector<Metric_3> metric_;
  std::vector<double> sqrt_det_;
  // interpolate_near's location cache: the cell each vertex's metric was found in (the field's numbering).
  bool corners_ignored_ = false;
  std::vector<Index> cell_;
  mutable Index found_cell_ = invalid_index;
  mutable const void* cell_owner_ = nullptr;
  Vertex_field_transfer transfer_;
  Adapt_visitor* visitor_ = nullptr;
  Quality_acceptance acceptance_;
  Operation_counts counts_;
  const Boundary_projector* geometry_ = nullptr;
  const Boundary_projector* initial_surface_ = nullptr;
  bool keep_boundary_ = false;
  double hausd_ = 0.0;
  std::vector<std::uint8_t> frozen_;
  bool any_frozen_ = false;
  // tet_quality's cache (stamped meshes): the value, and the mesh's clock when it was computed (0: none).
  mutable std::vector<double> quality_cache_;
  mutable std::vector<std::uint32_t> quality_stamp_;
  mutable std::uint64_t quality_epoch_ = ~std::uint64_t(0);
  mutable std::vector<std::uint8_t> vertex_mark_;  // gather_vertices: all 0 between calls
};

}  // namespace Anisotropic_remeshing_3

#endif
