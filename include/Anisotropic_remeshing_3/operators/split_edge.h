// Anisotropic_remeshing_3 — edge split: the shell of edge (a, b) is cut in two
// at the point that halves the edge's metric length.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_SPLIT_EDGE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_SPLIT_EDGE_H

#include <Anisotropic_remeshing_3/geometry/hermite_curve.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>

#include <cmath>

namespace Anisotropic_remeshing_3 {

/// Parameter s in [0, 1] of the point that halves the eq. 1 length of an edge
/// whose end lengths are la and lb: with geometric size interpolation the
/// length from a to s is la (r^s − 1)/ln r, r = lb/la, so s = ln((1 + r)/2)/ln r.
inline double metric_midpoint_parameter(double la, double lb) {
  if (!(la > 0.0) || !(lb > 0.0)) return 0.5;
  const double r = lb / la;
  if (std::abs(r - 1.0) < 1e-6) return 0.5;
  return std::log(0.5 * (1.0 + r)) / std::log(r);
}

/// The point at parameter s of boundary edge (a, b) on the surface it stands
/// for (see boundary_projection.h); `straight` is the point on the segment.
/// Uses ctx.ball, ctx.ball2, ctx.link, ctx.link2; ctx.shell must hold the shell.
template <class Context>
Vector_3 boundary_edge_point(Context& ctx, Index a, Index b, double s, const Vector_3& straight, bool ridge) {
  using namespace projection_detail;
  auto& mesh = ctx.mesh();
  std::array<int, 2> patches{no_patch, no_patch};
  const int np = edge_patches(mesh, ctx.shell, a, b, patches);
  if (np == 0 || np > 2 || (!ridge && np != 1)) return straight;
  const Boundary_projector* g = ctx.geometry();
  const Vector_3 xa = mesh.point(a), xb = mesh.point(b), e = xb - xa;
  const double scale = e.norm();
  if (!ridge && g && g->has_patch(patches[0])) {
    const Surface_projection q = g->project(patches[0], straight);
    if (!q.ambiguous && q.point.allFinite()) return q.point;
  }
  mesh.ball(a, ctx.ball);
  mesh.ball(b, ctx.ball2);
  if (!ridge) {
    Patch_star sa = patch_star(mesh, a, ctx.ball, patches[0]), sb = patch_star(mesh, b, ctx.ball2, patches[0]);
    if (sa.faces == 0 || sb.faces == 0) return straight;
    // At a ridge or corner end the patch may go on across the ridge (a patch
    // given whole, with its ridges as features): the normal there is that of
    // the boundary faces through the edge.
    if (mesh.vertex_class(a) != Vertex_class::surface || mesh.vertex_class(b) != Vertex_class::surface) {
      Patch_star edge_faces = patch_star(mesh, a, ctx.shell, patches[0], b);  // the faces through a and b
      if (edge_faces.faces == 0) return straight;
      if (mesh.vertex_class(a) != Vertex_class::surface) sa = edge_faces;
      if (mesh.vertex_class(b) != Vertex_class::surface) sb = edge_faces;
    }
    if (sa.planar && sb.planar && parallel(sa.normal, sb.normal)) return straight;
    return hermite(xa, surface_detail::hermite_tangent(e, sa.normal), xb, surface_detail::hermite_tangent(e, sb.normal), s);
  }
  if (np == 2) {  // on the intersection of the two patches' surfaces when both are known
    Patch_star st[2][2];
    for (int k = 0; k < 2; ++k)
      st[k][0] = patch_star(mesh, a, ctx.ball, patches[k]), st[k][1] = patch_star(mesh, b, ctx.ball2, patches[k]);
    Local_surface ls[2];
    for (int k = 0; k < 2; ++k) ls[k] = local_surface(mesh, g, patches[k], {{a, &st[k][0]}, {b, &st[k][1]}});
    if (ls[0].kind != Local_surface::Kind::none && ls[1].kind != Local_surface::Kind::none) {
      if (ls[0].kind == Local_surface::Kind::plane && ls[1].kind == Local_surface::Kind::plane) return straight;
      if (ls[0].kind != Local_surface::Kind::geometry) std::swap(ls[0], ls[1]);
      if (const auto q = project_on_both(ls[0], ls[1], g, straight, scale)) return *q;
    }
  }
  // The cubic of the ridge: end tangents from three consecutive ridge vertices.
  link_of(mesh, a, ctx.ball, ctx.link);
  link_of(mesh, b, ctx.ball2, ctx.link2);
  static thread_local std::vector<Index> ra, rb;
  ridge_neighbours(mesh, a, ctx.link, ra);
  ridge_neighbours(mesh, b, ctx.link2, rb);
  auto other = [&](const std::vector<Index>& r, Index v, Index w) -> std::optional<Vector_3> {
    if (mesh.vertex_class(v) != Vertex_class::ridge || r.size() != 2) return std::nullopt;
    return mesh.point(r[0] == w ? r[1] : r[0]);
  };
  const auto ua = other(ra, a, b), ub = other(rb, b, a);
  Vector_3 ta = ridge_tangent(xa, xb, ua, ub), tb = -ridge_tangent(xb, xa, ub, ua);
  if (!(ta.norm() > 0.0) || !(tb.norm() > 0.0)) return straight;
  if (parallel(ta, e) && parallel(tb, e)) return straight;
  if (ta.dot(e) <= 0.0 || tb.dot(e) <= 0.0) return straight;  // a turn of more than 90°: not a smooth curve
  ta *= scale / ta.norm(), tb *= scale / tb.norm();
  return hermite(xa, ta, xb, tb, s);
}

struct Split_options {
  /// Refuse when an edge from the new point to the shell's ring would be
  /// shorter than this (0: no bound); 1/√2 keeps split and collapse from
  /// undoing each other.
  double min_new_length = 0.0;
  /// Split at this point instead of the metric middle (the boundary layers'
  /// columns, boundary_layers/layer_operations.h): interior edges only (a
  /// boundary or feature edge is refused), the new vertex anywhere the star
  /// of the point over the shell's boundary is positive (a split and a move
  /// in one cavity); its metric and the visitor's weights are those of the
  /// point's projection on the edge.
  std::optional<Vector_3> at{};
  /// Apply the quality rule (Quality_acceptance); false: orientation and
  /// conformity only (the layers' swaps follow).
  bool check_quality = true;
};

/// Splits edge (a, b) if the result passes the orientation and quality checks
/// (at its metric middle, or at Split_options::at). Returns the new vertex or
/// invalid_index.
template <class Context>
Index split_edge(Context& ctx, Cavity& cavity, Index a, Index b, Index hint = invalid_index,
                 const Split_options& opt = {}) {
  auto& mesh = ctx.mesh();
  mesh.shell(a, b, ctx.shell, hint);
  if (ctx.shell.empty()) return invalid_index;
  const Vector_3 pa = mesh.point(a), pb = mesh.point(b);
  const Vector_3 e = pb - pa;
  const double s = opt.at ? std::clamp((*opt.at - pa).dot(e) / e.squaredNorm(), 0.0, 1.0)
                          : metric_midpoint_parameter(ctx.metric(a).length(e), ctx.metric(b).length(e));
  // a + s (b − a): keeps exactly every coordinate the two ends share, so a
  // point on an axis-aligned plane or line stays on it.
  Vector_3 straight;
  for (int k = 0; k < 3; ++k) straight[k] = pa[k] == pb[k] ? pa[k] : pa[k] + s * (pb[k] - pa[k]);
  if (opt.at) straight = *opt.at;

  // The class of the new vertex: on a ridge, on a boundary patch, or inside.
  Vertex_class cls = Vertex_class::interior;
  const bool ridge = mesh.is_feature_edge(a, b);
  if (ridge) {
    cls = Vertex_class::ridge;
  } else {
    for (Index t : ctx.shell) {
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i)
        if (tv[i] != a && tv[i] != b && mesh.face_patch(t, i) != no_patch) cls = Vertex_class::surface;
    }
  }
  if (cls != Vertex_class::interior && (ctx.keep_boundary() || opt.at)) return invalid_index;
  if (cls != Vertex_class::interior && ctx.frozen(a) && ctx.frozen(b)) return invalid_index;  // maybe a frozen face's edge
  // A boundary point goes on the surface; if that would invert a tet it is
  // drawn back towards the straight point (and counted).
  const Vector_3 curved = cls == Vertex_class::interior ? straight : boundary_edge_point(ctx, a, b, s, straight, ridge);
  const bool is_curved = curved != straight;
  const Metric_3 ms = [&] {
    const Metric_3 ends[2] = {ctx.metric(a), ctx.metric(b)};
    const double w[2] = {1.0 - s, s};
    // A field that wants the new vertex's place (local parameters: metric_fields/local_parameters.h).
    if constexpr (Split_placing_metric_field_3<std::remove_cvref_t<decltype(ctx.field())>, std::remove_cvref_t<decltype(mesh)>>)
      return ctx.field().metric_at_split(mesh, a, b, std::span<const Index>(ctx.shell), curved, ends, w);
    return ctx.interpolate_near(curved, ends, w, a);
  }();

  // New edges too short: the collapse pass would take them out again.
  if (opt.min_new_length > 0.0)
    for (Index t : ctx.shell)
      for (Index w : mesh.tet_vertices(t))
        if (w != a && w != b && ctx.edge_length(curved, ms, w) < opt.min_new_length)
          return ++ctx.counts().rejected, invalid_index;

  // Build the two halves of every shell tet; check them before touching the mesh.
  static thread_local std::vector<New_tet> halves;
  double q_old = 1e300;
  if (opt.check_quality)
    for (Index t : ctx.shell) q_old = std::min(q_old, ctx.tet_quality(t));
  const Index m = invalid_index - 1;  // placeholder index of the new vertex
  const double sqrt_det_m = std::sqrt(std::max(0.0, ms.determinant()));
  Vector_3 p = curved;
  bool built = false;
  double q_new = 1e300;
  for (double fraction : {1.0, 0.5, 0.25, 0.0}) {
    if (!is_curved && fraction < 1.0) break;
    p = fraction == 0.0 ? straight : fraction == 1.0 ? curved : Vector_3(straight + fraction * (curved - straight));
    halves.clear();
    q_new = 1e300;
    bool positive = true;
    for (Index t : ctx.shell) {
      const auto tv = mesh.tet_vertices(t);
      const int ia = mesh.local_index(t, a), ib = mesh.local_index(t, b);
      for (int half = 0; half < 2 && positive; ++half) {
        New_tet nt;
        nt.vertices = tv;
        nt.vertices[half == 0 ? ia : ib] = m;
        nt.subdomain = mesh.subdomain(t);
        for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
        nt.patch[half == 0 ? ib : ia] = no_patch;  // the cut face, inside the old tet
        if (!ctx.is_positive_with(nt.vertices, m, p)) positive = false;
        else if (opt.check_quality) q_new = std::min(q_new, ctx.quality_with(nt.vertices, m, p, ms, sqrt_det_m));
        halves.push_back(nt);
      }
      if (!positive) break;
      // A straight point has no other try: once the worst new tet fails the
      // rule (q_new only falls), the split is refused as it would be at the end.
      if (!is_curved && opt.check_quality && !ctx.acceptance().accepts(q_old, q_new))
        return ++ctx.counts().rejected, invalid_index;
    }
    if (positive) {
      built = true;
      if (fraction < 1.0) ++ctx.counts().projections_refused;
      break;
    }
  }
  if (!built) return ++ctx.counts().rejected, invalid_index;
  if (opt.check_quality && !ctx.acceptance().accepts(q_old, q_new)) return ++ctx.counts().rejected, invalid_index;

  const Index v = mesh.add_vertex(p, cls);
  for (New_tet& nt : halves)
    for (Index& x : nt.vertices)
      if (x == m) x = v;
  if (!cavity.plan(mesh, ctx.shell, halves)) {
    mesh.remove_vertex(v);
    return ++ctx.counts().rejected, invalid_index;
  }
  cavity.commit(mesh);
  ctx.set_metric(v, ms);
  ctx.keep_cell(v);
  const Index src[2] = {a, b};
  const double w[2] = {1.0 - s, s};
  ctx.after_split(v, src, w);
  if (ridge) {
    const int ref = mesh.feature_edge_ref(a, b);
    mesh.remove_feature_edge(a, b);
    mesh.add_feature_edge(a, v, ref);
    mesh.add_feature_edge(v, b, ref);
  }
  ++ctx.counts().splits;
  return v;
}

}  // namespace Anisotropic_remeshing_3

#endif
