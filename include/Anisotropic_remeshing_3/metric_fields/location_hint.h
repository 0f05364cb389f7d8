// Anisotropic_remeshing_3 — Location_hint: what the caller of a metric field
// knows about a point, given to Metric_field_3's `metric(p, hint)`.
//
//   Location_hint hint;                                  // nothing known: any field answers
//   for (Index v = 0; v < n; ++v) {
//     hint.vertex = v;                                   // p is vertex v (its mesh's numbering)
//     metrics[v] = field.metric(point(v), hint);         // a discrete field sets hint.cell
//   }
//
// The hint belongs to the caller (one per thread, or per loop), so a field
// keeps no walk state of its own and one field object may be evaluated by
// several threads at once. A hint is advice: a field answers the same metric
// whatever the cell says (a good cell, a wrong one, none); only the time of a
// point location changes. The vertex is a statement: fields that know their
// metric only at vertices (Vertex_metric_field) need it and use it as given;
// fields on a mesh of their own (Background_metric_field,
// Boundary_layer_metric_field) use it only where p is that vertex's point.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LOCATION_HINT_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LOCATION_HINT_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

namespace Anisotropic_remeshing_3 {

/// Where a point is, as far as the caller of a metric field knows.
struct Location_hint {
  /// The vertex at p, when p is one: of the mesh being adapted (the numbering
  /// the engine's fields share), or invalid_index.
  Index vertex = invalid_index;
  /// A cell to start a point location from, or invalid_index; a discrete
  /// field sets it to the cell where it found p (with `cell_owner`).
  Index cell = invalid_index;
  /// Whose cells `cell` numbers (an address the field that set it chose);
  /// a field ignores a cell set by another one.
  const void* cell_owner = nullptr;

  /// A hint that says p is vertex v.
  static Location_hint at_vertex(Index v) {
    Location_hint h;
    h.vertex = v;
    return h;
  }
};

/// `field.metric(p, hint)` with a hint of its own that says p is vertex v (a
/// one-off evaluation: no cell to carry to the next point).
template <class Field>
Metric_3 metric_at_vertex(const Field& field, Index v, const Vector_3& p) {
  Location_hint hint = Location_hint::at_vertex(v);
  return field.metric(p, hint);
}

/// `field.metric(p, hint)` with an empty hint of its own (nothing known about p).
template <class Field>
Metric_3 metric_at(const Field& field, const Vector_3& p) {
  Location_hint hint;
  return field.metric(p, hint);
}

}  // namespace Anisotropic_remeshing_3

#endif
