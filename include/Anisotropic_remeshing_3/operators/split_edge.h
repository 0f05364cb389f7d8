// Anisotropic_remeshing_3 — edge split: the shell of edge (a, b) is cut in two
// at the point that halves the edge's metric length.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_SPLIT_EDGE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_SPLIT_EDGE_H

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

/// Splits edge (a, b) if the result passes the orientation and quality checks.
/// Returns the new vertex or invalid_index.
template <class Context>
Index split_edge(Context& ctx, Cavity& cavity, Index a, Index b, Index hint = invalid_index) {
  auto& mesh = ctx.mesh();
  mesh.shell(a, b, ctx.shell, hint);
  if (ctx.shell.empty()) return invalid_index;
  const Vector_3 pa = mesh.point(a), pb = mesh.point(b);
  const Vector_3 e = pb - pa;
  const double s = metric_midpoint_parameter(ctx.metric(a).length(e), ctx.metric(b).length(e));
  // a + s (b − a): keeps exactly every coordinate the two ends share, so a
  // point on an axis-aligned plane or line stays on it.
  Vector_3 p;
  for (int k = 0; k < 3; ++k) p[k] = pa[k] == pb[k] ? pa[k] : pa[k] + s * (pb[k] - pa[k]);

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
  const Metric_3 ms = [&] {
    const Metric_3 ends[2] = {ctx.metric(a), ctx.metric(b)};
    const double w[2] = {1.0 - s, s};
    return ctx.field().interpolate(p, ends, w);
  }();

  // Build the two halves of every shell tet; check them before touching the mesh.
  static thread_local std::vector<New_tet> halves;
  halves.clear();
  double q_old = 1e300, q_new = 1e300;
  const Index m = invalid_index - 1;  // placeholder index of the new vertex
  const double sqrt_det_m = std::sqrt(std::max(0.0, ms.determinant()));
  for (Index t : ctx.shell) {
    const auto tv = mesh.tet_vertices(t);
    q_old = std::min(q_old, ctx.quality(tv));
    const int ia = mesh.local_index(t, a), ib = mesh.local_index(t, b);
    for (int half = 0; half < 2; ++half) {
      New_tet nt;
      nt.vertices = tv;
      nt.vertices[half == 0 ? ia : ib] = m;
      nt.subdomain = mesh.subdomain(t);
      for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
      nt.patch[half == 0 ? ib : ia] = no_patch;  // the cut face, inside the old tet
      if (!ctx.is_positive_with(nt.vertices, m, p)) return ++ctx.counts().rejected, invalid_index;
      q_new = std::min(q_new, ctx.quality_with(nt.vertices, m, p, ms, sqrt_det_m));
      halves.push_back(nt);
    }
  }
  if (!ctx.acceptance().accepts(q_old, q_new)) return ++ctx.counts().rejected, invalid_index;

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
  const Index src[2] = {a, b};
  const double w[2] = {1.0 - s, s};
  ctx.interpolate_fields(v, src, w);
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
