// Anisotropic_remeshing_3 — the C++20 concepts the algorithms are written against.
//
// Remeshable_mesh_3, its three named refinements for the optional members the
// operators call when a model has them (Cavity_vetoing_mesh_3,
// Cavity_observing_mesh_3, Move_vetoing_mesh_3), and Metric_field_3. A wrong
// type fails at the call with the concept's name in the first error line.
// doc/concepts.md documents every requirement one by one, with the models. No
// model is included here, directly or not (this file includes only the shared
// vocabulary, mesh_vocabulary.h): the models (Tet_mesh_3.h, backends/) include
// this file and are checked against it. The surface geometries
// (Surface_geometry_3, Ridge_projecting_geometry_3) are here too, with the one
// type they share, Surface_projection; their models are in geometry/.
#ifndef ANISOTROPIC_REMESHING_3_CONCEPTS_H
#define ANISOTROPIC_REMESHING_3_CONCEPTS_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>

#include <array>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

struct New_tet;  // a tet a cavity creates (operators/cavity.h)

/// A tetrahedral mesh the operators can change in place.
///
/// Vertices and tets are named by 32-bit indices below `vertex_capacity()` /
/// `tet_capacity()`; removed ones are reported dead by `is_vertex_alive` /
/// `is_tet_alive` and may be reused by later `add_*` calls. Tets are positive
/// in the convention det[b−a, c−a, d−a] > 0; neighbour i and face patch i are
/// those of the face opposite local vertex i; `no_patch` marks a face that is
/// neither on the outer boundary nor on an interface.
template <class M>
concept Remeshable_mesh_3 = requires(M& m, const M& cm, Index v, Index t, int i, const Vector_3& p,
                                     const std::array<Index, 4>& tv, std::vector<Index>& out) {
  // vertices
  { cm.vertex_capacity() } -> std::convertible_to<std::size_t>;
  { cm.number_of_vertices() } -> std::convertible_to<std::size_t>;
  { cm.is_vertex_alive(v) } -> std::convertible_to<bool>;
  { cm.point(v) } -> std::convertible_to<Vector_3>;
  { m.set_point(v, p) };
  { cm.vertex_class(v) } -> std::convertible_to<Vertex_class>;
  { cm.incident_tet(v) } -> std::convertible_to<Index>;
  { m.set_incident_tet(v, t) };
  { m.add_vertex(p, Vertex_class::interior) } -> std::convertible_to<Index>;
  { m.remove_vertex(v) };
  // tets
  { cm.tet_capacity() } -> std::convertible_to<std::size_t>;
  { cm.number_of_tets() } -> std::convertible_to<std::size_t>;
  { cm.is_tet_alive(t) } -> std::convertible_to<bool>;
  { cm.tet_vertices(t) } -> std::convertible_to<std::array<Index, 4>>;
  { cm.neighbor(t, i) } -> std::convertible_to<Index>;
  { m.set_neighbor(t, i, t) };
  { cm.face_patch(t, i) } -> std::convertible_to<int>;
  { m.set_face_patch(t, i, i) };
  { cm.subdomain(t) } -> std::convertible_to<int>;
  { m.add_tet(tv, i) } -> std::convertible_to<Index>;
  { m.remove_tet(t) };
  { cm.local_index(t, v) } -> std::convertible_to<int>;
  { cm.neighbor_index(t, t) } -> std::convertible_to<int>;
  // features
  { cm.is_feature_edge(v, v) } -> std::convertible_to<bool>;
  { cm.feature_edge_ref(v, v) } -> std::convertible_to<int>;
  { m.add_feature_edge(v, v, i) };
  { m.remove_feature_edge(v, v) };
  // neighbourhoods
  { cm.ball(v, out) };
  { cm.shell(v, v, out, t) };
  // renumbering between passes
  { m.compact() } -> std::convertible_to<std::vector<Index>>;
};

/// A Remeshable_mesh_3 that may refuse a cavity: `accepts_cavity(old_tets,
/// new_tets, renamed)` is asked by Cavity::plan once the plan was found
/// conforming in the domain (the tets removed, those that replace them
/// (New_tet, operators/cavity.h), and the collapsed pair (a, b) or
/// invalid_index twice); false refuses the operation, nothing being changed
/// yet. For a mesh embedded in more than the domain (the CGAL backend keeps
/// the cells outside it), which must follow a change of the domain boundary.
template <class M>
concept Cavity_vetoing_mesh_3 = Remeshable_mesh_3<M> && requires(const M& cm, std::span<const Index> old_tets,
                                                                 std::span<const New_tet> new_tets,
                                                                 std::pair<Index, Index> renamed) {
  { cm.accepts_cavity(old_tets, new_tets, renamed) } -> std::convertible_to<bool>;
};

/// A Remeshable_mesh_3 told when a cavity is committed: `cavity_committed()`
/// is called at the end of Cavity::commit, when the domain holds the new tets
/// (the CGAL backend then updates the cells outside the domain).
template <class M>
concept Cavity_observing_mesh_3 = Remeshable_mesh_3<M> && requires(M& m) {
  { m.cavity_committed() };
};

/// A Remeshable_mesh_3 that may refuse moving a vertex: `accepts_move(v, p)`
/// is asked by the smoothing (and the boundary repair) before set_point(v, p);
/// false refuses the move.
template <class M>
concept Move_vetoing_mesh_3 = Remeshable_mesh_3<M> && requires(const M& cm, Index v, const Vector_3& p) {
  { cm.accepts_move(v, p) } -> std::convertible_to<bool>;
};

/// A metric field: the metric at any point p, given what the caller knows
/// about p (a Location_hint, metric_fields/location_hint.h: the vertex at p,
/// a cell to start a point location from, which a discrete field updates),
/// and the metric at a new point given the simplex (edge or tet) that
/// contains it, its corner metrics and barycentric weights. Analytic fields
/// evaluate at the point; discrete fields locate it in their own mesh, or
/// interpolate the corners in the Log-Euclidean sense. A field keeps no
/// mutable state: the hint is the caller's.
template <class F>
concept Metric_field_3 = requires(const F& f, const Vector_3& p, Location_hint& hint,
                                  std::span<const Metric_3> corners, std::span<const double> weights) {
  { f.metric(p, hint) } -> std::convertible_to<Metric_3>;
  { f.interpolate(p, corners, weights) } -> std::convertible_to<Metric_3>;
};

// ---- optional hooks of a metric field, asked for by the operators ----

/// A Metric_field_3 that wants the place of the vertex a split makes:
/// `f.metric_at_split(mesh, a, b, shell, x, ends, weights)` (edge (a, b) of
/// `mesh`, the tets around it, the new point x, the two end metrics and their
/// weights) gives its metric, instead of `interpolate(x, ends, weights)`
/// (split_edge(), operators/split_edge.h). E.g. Local_size_field
/// (metric_fields/local_parameters.h): the size bounds of the patches and
/// subdomains around the new vertex.
template <class F, class M>
concept Split_placing_metric_field_3 =
    Metric_field_3<F> && Remeshable_mesh_3<M> &&
    requires(const F& f, const M& cm, Index a, std::span<const Index> tets, const Vector_3& x,
             std::span<const Metric_3> corners, std::span<const double> weights) {
      { f.metric_at_split(cm, a, a, tets, x, corners, weights) } -> std::convertible_to<Metric_3>;
    };

/// A Metric_field_3 that wants the place of a moved vertex:
/// `f.metric_at_move(mesh, v, ball, x, corners, weights)` (v's ball, its new
/// point x, the corner metrics of the old tet holding x and the barycentric
/// weights) gives its metric, instead of `interpolate(x, corners, weights)`
/// (the smoothing's trial move, operators/smooth_vertex.h). The field is
/// never asked `metric(x, hint)` with a moved vertex as the hint's vertex: a
/// discrete field answers a vertex hint from its own data at the old place.
template <class F, class M>
concept Move_placing_metric_field_3 =
    Metric_field_3<F> && Remeshable_mesh_3<M> &&
    requires(const F& f, const M& cm, Index v, std::span<const Index> tets, const Vector_3& x,
             std::span<const Metric_3> corners, std::span<const double> weights) {
      { f.metric_at_move(cm, v, tets, x, corners, weights) } -> std::convertible_to<Metric_3>;
    };

/// A Metric_field_3 that can wrap another field `g` the same way it wraps its
/// own: `f.with_field(g)` is a Metric_field_3 (holding a reference to g).
/// adapt() with gradation (Adapt_parameters::hgrad > 1) carries the graded
/// vertex metrics as a field G and asks for `with_field` so that local size
/// bounds are applied again after gradation (Local_size_field).
template <class F, class G>
concept Rewrapping_metric_field_3 = Metric_field_3<F> && Metric_field_3<G> && requires(const F& f, const G& g) {
  { f.with_field(g) } -> Metric_field_3;
};

/// The closest point of a surface to p and the surface's unit normal there.
struct Surface_projection {
  Vector_3 point;
  Vector_3 normal;
  bool ambiguous = false;  ///< p was on an axis or at a centre: one of several closest points
};

/// A surface geometry the projection step can use: the closest point and the
/// normal per boundary patch. Models: Analytic_geometry_3
/// (geometry/analytic_surface_3.h), Reference_surface_3, Cad_geometry_3, the
/// type-erased Boundary_projector (geometry/boundary_projector.h).
template <class G>
concept Surface_geometry_3 = requires(const G& g, int patch, const Vector_3& p) {
  { g.has_patch(patch) } -> std::convertible_to<bool>;
  { g.project(patch, p) } -> std::convertible_to<Surface_projection>;
};

/// A Surface_geometry_3 that also knows its ridges: `g.project_ridge(a, b,
/// p)` -> std::optional<Vector_3>, the closest point to p on the curve where
/// patches a and b meet (a CAD model's shared edges; nullopt when unknown).
/// Model: Cad_geometry_3.
template <class G>
concept Ridge_projecting_geometry_3 = Surface_geometry_3<G> && requires(const G& g, int a, const Vector_3& p) {
  { g.project_ridge(a, a, p) } -> std::convertible_to<std::optional<Vector_3>>;
};

}  // namespace Anisotropic_remeshing_3

#endif
