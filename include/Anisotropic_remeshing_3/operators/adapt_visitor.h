// Anisotropic_remeshing_3 — the visitor of adapt(): hooks the operators call
// around every split, collapse, swap and move, and after each renumbering
// (the counterpart of CGAL's remeshing visitor). User data per vertex (a
// solution field) rides along through them; the library's own transfer of
// Adapt_parameters::vertex_fields is a model of it (Vertex_field_transfer,
// operators/remeshing_context.h), called by the same hook calls.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_ADAPT_VISITOR_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_ADAPT_VISITOR_H

#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <span>

namespace Anisotropic_remeshing_3 {

/// Hooks around the operations of adapt() (Adapt_parameters::visitor). Every
/// hook does nothing by default; derive and override those you need. Each
/// hook is called once per operation applied (never for one tried and
/// refused), so the calls count as Adapt_report::total does: after_split
/// `splits`, after_collapse `collapses`, after_swap `swaps()`, after_move
/// `moves`. Vertex indices are the mesh's, valid until the next
/// after_renumber. Boundary vertices moved onto the true geometry
/// (projections, not counted as moves) are not reported: their data stays.
struct Adapt_visitor {
  virtual ~Adapt_visitor() = default;
  /// New vertex `v` made by a split, placed between `sources` (the split
  /// edge's ends, or a tet's corners) with these barycentric `weights` (sum 1):
  /// data linear in space is Σ weights[i] · data(sources[i]) at v. `v` may be
  /// a reused index, above every index seen so far or not.
  virtual void after_split(Index v, std::span<const Index> sources, std::span<const double> weights) {
    (void)v, (void)sources, (void)weights;
  }
  /// Vertex `removed` is about to be merged into `kept` (the collapse is
  /// planned and will be committed).
  virtual void before_collapse(Index removed, Index kept) { (void)removed, (void)kept; }
  /// `removed` is gone (its index may be reused); `kept` took its edges.
  virtual void after_collapse(Index removed, Index kept) { (void)removed, (void)kept; }
  /// A swap (edge removal, 2 → 3 face swap, or boundary edge swap) made these tets.
  virtual void after_swap(std::span<const Index> new_tets) { (void)new_tets; }
  /// Vertex `v` was moved to a point of the old tet `sources` (four corners,
  /// v itself among them when it is a corner of that tet) with these
  /// barycentric `weights`: Σ weights[i] · data(sources[i]) with the data
  /// from before the move (read v's own value before writing it).
  virtual void after_move(Index v, std::span<const Index> sources, std::span<const double> weights) {
    (void)v, (void)sources, (void)weights;
  }
  /// After Mesh::compact(): vertex i is now old_to_new[i] (invalid_index: removed).
  virtual void after_renumber(std::span<const Index> old_to_new) { (void)old_to_new; }
};

}  // namespace Anisotropic_remeshing_3

#endif
