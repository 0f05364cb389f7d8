// Anisotropic_remeshing_3 — metric-aware vertex smoothing.
//
// The target of vertex v is the mean over its neighbours w of the point at
// unit metric distance from w on the segment w→v: where v would be if every
// edge had length 1. The move is tried at full, half and quarter length and
// kept when every tet of the ball stays positive and the worst quality of the
// ball improves. Boundary vertices on planar patches and straight ridges move
// inside their plane or along their line, exactly; on curved patches they move
// in the tangent plane and are projected back onto the surface (the true
// geometry when given, else the initial discrete surface when given); on
// curved ridges they move along the tangent and are projected on the
// intersection of the two patches when both surfaces are known (a geometry or
// a plane), else they stay. Corners never move.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_SMOOTH_VERTEX_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_SMOOTH_VERTEX_H

#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Cholesky>

namespace Anisotropic_remeshing_3 {

/// Barycentric coordinates of p in tet (a, b, c, d).
inline std::array<double, 4> barycentric(const Vector_3& p, const Vector_3& a, const Vector_3& b, const Vector_3& c,
                                         const Vector_3& d) {
  const double v = tet_volume(a, b, c, d);
  const double l0 = tet_volume(p, b, c, d) / v, l1 = tet_volume(a, p, c, d) / v, l2 = tet_volume(a, b, p, d) / v;
  return {l0, l1, l2, 1.0 - l0 - l1 - l2};
}

/// The subspace a boundary vertex may move in: the whole space (interior), a
/// plane through it (planar surface), a line (straight ridge), or nothing.
struct Move_constraint {
  int dimension = 3;                      // 3, 2, 1 or 0
  Vector_3 direction = Vector_3::Zero();  // plane normal (2) or line direction (1), unit length
  Vector_3 project(const Vector_3& d) const {
    if (dimension == 3) return d;
    if (dimension == 2) {
      Vector_3 r = d - d.dot(direction) * direction;
      for (int k = 0; k < 3; ++k)  // axis-aligned planes keep that coordinate exactly
        if (direction[k] == 1.0 || direction[k] == -1.0) r[k] = 0.0;
      return r;
    }
    if (dimension == 1) {
      Vector_3 r = d.dot(direction) * direction;
      for (int k = 0; k < 3; ++k)
        if (direction[k] == 0.0) r[k] = 0.0;
      return r;
    }
    return Vector_3::Zero();
  }
};

/// Tolerance on unit normals for "the same plane".
inline constexpr double coplanar_tolerance = 1e-12;

template <class Mesh>
Move_constraint move_constraint(const Mesh& mesh, Index v, const std::vector<Index>& ball,
                                const std::vector<Index>& link) {
  Move_constraint c;
  switch (mesh.vertex_class(v)) {
    case Vertex_class::interior:
      return c;
    case Vertex_class::corner:
      c.dimension = 0;
      return c;
    case Vertex_class::surface: {
      bool first = true;
      for (Index t : ball) {
        const auto tv = mesh.tet_vertices(t);
        for (int i = 0; i < 4; ++i) {
          if (tv[i] == v || mesh.face_patch(t, i) == no_patch) continue;
          const auto& f = tet_face_vertices[i];
          const Vector_3 p0 = mesh.point(tv[f[0]]);
          Vector_3 n = (mesh.point(tv[f[1]]) - p0).cross(mesh.point(tv[f[2]]) - p0);
          const double len = n.norm();
          if (!(len > 0.0)) return c.dimension = 0, c;
          n /= len;
          // Exactly axis-aligned normals are kept exact.
          for (int k = 0; k < 3; ++k)
            if (std::abs(n[k]) > 1.0 - 1e-15) {
              const double sign = n[k] > 0 ? 1.0 : -1.0;
              n = Vector_3::Zero();
              n[k] = sign;
            }
          if (first) c.direction = n, first = false;
          else if (std::abs(std::abs(n.dot(c.direction)) - 1.0) > coplanar_tolerance) return c.dimension = 0, c;
        }
      }
      c.dimension = first ? 0 : 2;
      return c;
    }
    case Vertex_class::ridge: {
      Index ends[2];
      int count = 0;
      for (Index w : link)
        if (mesh.is_feature_edge(v, w)) {
          if (count == 2) return c.dimension = 0, c;
          ends[count++] = w;
        }
      if (count != 2) return c.dimension = 0, c;
      const Vector_3 d0 = (mesh.point(v) - mesh.point(ends[0])).normalized();
      const Vector_3 d1 = (mesh.point(ends[1]) - mesh.point(v)).normalized();
      if (d0.dot(d1) < 1.0 - coplanar_tolerance) return c.dimension = 0, c;
      c.dimension = 1;
      c.direction = d0;
      for (int k = 0; k < 3; ++k)
        if (std::abs(d0[k]) > 1.0 - 1e-15) c.direction = Vector_3::Zero(), c.direction[k] = d0[k] > 0 ? 1.0 : -1.0;
      return c;
    }
  }
  return c;
}

/// A move on a curved patch or ridge: the tangent subspace, and the projection
/// back onto the surface.
struct Curved_move {
  int dimension = 0;                      // 2: surface, 1: ridge, 0: cannot move
  Vector_3 direction = Vector_3::Zero();  // surface normal (2) or ridge tangent (1)
  Local_surface surfaces[2];              // the patch (2) or the two patches (1)
  bool initial = false;                   // project on the initial discrete surface
  Vector_3 tangent_part(const Vector_3& d) const {
    return dimension == 2 ? Vector_3(d - d.dot(direction) * direction) : Vector_3(d.dot(direction) * direction);
  }
};

/// The distinct patches of the boundary faces around v (at most 3 kept).
template <class Mesh>
int vertex_patches(const Mesh& mesh, Index v, const std::vector<Index>& ball, std::array<int, 3>& out) {
  int count = 0;
  for (Index t : ball) {
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      const int p = mesh.face_patch(t, i);
      if (tv[i] == v || p == no_patch) continue;
      if (std::find(out.begin(), out.begin() + std::min(count, 3), p) != out.begin() + std::min(count, 3)) continue;
      if (count < 3) out[count] = p;
      ++count;
    }
  }
  return count;
}

template <class Context>
Curved_move curved_move(Context& ctx, Index v) {
  auto& mesh = ctx.mesh();
  const Boundary_projector* g = ctx.geometry();
  Curved_move c;
  std::array<int, 3> patches{};
  const int np = vertex_patches(mesh, v, ctx.ball, patches);
  const Vector_3 x = mesh.point(v);
  if (mesh.vertex_class(v) == Vertex_class::surface && np == 1) {
    const Patch_star st = patch_star(mesh, v, ctx.ball, patches[0]);
    if (st.faces == 0) return c;
    c.surfaces[0] = local_surface(mesh, g, patches[0], {{v, &st}});
    c.direction = st.normal;
    if (c.surfaces[0].kind == Local_surface::Kind::geometry) {
      const Surface_projection q = g->project(patches[0], x);
      if (!q.ambiguous && q.normal.allFinite()) c.direction = q.normal;
    } else if (c.surfaces[0].kind == Local_surface::Kind::none) {
      const Boundary_projector* s = ctx.initial_surface();
      if (!s || !s->has_patch(patches[0])) return c;
      c.initial = true;
    }
    c.dimension = 2;
    return c;
  }
  if (mesh.vertex_class(v) == Vertex_class::ridge && np == 2) {
    Patch_star st[2] = {patch_star(mesh, v, ctx.ball, patches[0]), patch_star(mesh, v, ctx.ball, patches[1])};
    for (int k = 0; k < 2; ++k) {
      c.surfaces[k] = local_surface(mesh, g, patches[k], {{v, &st[k]}});
      // A curved patch without a true geometry: its initial discrete surface.
      const Boundary_projector* s = ctx.initial_surface();
      if (c.surfaces[k].kind == Local_surface::Kind::none && s && s->has_patch(patches[k]))
        c.surfaces[k].kind = Local_surface::Kind::geometry, c.surfaces[k].projector = s;
    }
    if (c.surfaces[0].kind == Local_surface::Kind::none || c.surfaces[1].kind == Local_surface::Kind::none) return c;
    if (c.surfaces[0].kind != Local_surface::Kind::geometry) std::swap(c.surfaces[0], c.surfaces[1]), std::swap(st[0], st[1]);
    if (c.surfaces[0].kind != Local_surface::Kind::geometry) return c;  // two planes: a straight ridge, handled exactly
    Vector_3 n[2];
    for (int k = 0; k < 2; ++k) {
      n[k] = c.surfaces[k].kind == Local_surface::Kind::plane ? c.surfaces[k].normal : st[k].normal;
      if (c.surfaces[k].kind == Local_surface::Kind::geometry) {
        const Surface_projection q = (c.surfaces[k].projector ? c.surfaces[k].projector : g)->project(c.surfaces[k].patch, x);
        if (q.ambiguous || !q.normal.allFinite()) return c;
        n[k] = q.normal;
      }
    }
    const Vector_3 t = n[0].cross(n[1]);
    if (!(t.norm() > 1e-3)) return c;  // tangent surfaces: no stable ridge direction
    c.direction = t.normalized();
    c.dimension = 1;
  }
  return c;
}

/// The point of the surface (or ridge) of `c` for the trial point p.
template <class Context>
std::optional<Vector_3> project_move(const Context& ctx, const Curved_move& c, const Vector_3& p, double scale) {
  const Boundary_projector* g = ctx.geometry();
  if (c.dimension == 1) return project_on_both(c.surfaces[0], c.surfaces[1], g, p, scale);
  if (c.initial) return project_on(Local_surface{Local_surface::Kind::geometry, c.surfaces[0].patch}, ctx.initial_surface(), p);
  return project_on(c.surfaces[0], g, p);
}

/// The trial move's check, shared by the smoothing, the projection of boundary
/// vertices (adapt.h) and the boundary layers: moving v to p keeps every tet
/// of its ball (ctx.ball) positive (exact predicates), and a mesh that may
/// refuse moves (Move_vetoing_mesh_3) accepts it.
template <class Context>
bool move_keeps_ball_valid(Context& ctx, Index v, const Vector_3& p) {
  auto& mesh = ctx.mesh();
  for (Index t : ctx.ball)
    if (!ctx.is_positive_with(mesh.tet_vertices(t), v, p)) return false;
  // Optional: a backend with cells outside the domain checks them too.
  if constexpr (Move_vetoing_mesh_3<std::remove_cvref_t<decltype(mesh)>>)
    if (!mesh.accepts_move(v, p)) return false;
  return true;
}

/// The metric of v moved to p, which lies in the old tet with vertices `hv`
/// at barycentric weights `w`: the field's metric_at_move when it wants the
/// place (Move_placing_metric_field_3), else its interpolation of the
/// corners. Never `metric(p, hint)` with v as the hint's vertex: a discrete
/// field answers a vertex hint from its data at v's old place.
template <class Context>
Metric_3 moved_vertex_metric(const Context& ctx, Index v, const Vector_3& p, const std::array<Index, 4>& hv,
                             const std::array<double, 4>& w) {
  using Field = std::remove_cvref_t<decltype(ctx.field())>;
  using Mesh = std::remove_cvref_t<decltype(ctx.mesh())>;
  const std::array<Metric_3, 4> corners = {ctx.metric(hv[0]), ctx.metric(hv[1]), ctx.metric(hv[2]), ctx.metric(hv[3])};
  if constexpr (Move_placing_metric_field_3<Field, Mesh>)
    return ctx.field().metric_at_move(ctx.mesh(), v, std::span<const Index>(ctx.ball), p, corners, w);
  else
    return ctx.interpolate_near(p, corners, w, v);
}

/// Commits the trial move of v to p (checked by move_keeps_ball_valid) with
/// metric m: the visitors are told the old tet `hv` and the weights of p in
/// it (Adapt_visitor::after_move), and the move is counted.
template <class Context>
void commit_move(Context& ctx, Index v, const Vector_3& p, const Metric_3& m, const std::array<Index, 4>& hv,
                 const std::array<double, 4>& w) {
  ctx.mesh().set_point(v, p);
  ctx.set_metric(v, m);
  ctx.keep_cell(v);  // the last location's cell: where v's next walk starts
  // Fields at v: interpolated at the new place from the host tet (v's own
  // old value takes part when v is a corner of the host).
  ctx.after_move(v, hv, w);
  ++ctx.counts().moves;
}

/// The one trial move of v (its ball in ctx.ball, worst quality `q_old`) to
/// p: the metric at p, every tet of the ball better than `q_beat`, the
/// acceptance rule, the exact validity check; committed when all pass.
/// `curved`: p was projected onto a curved surface and may lie just outside
/// the ball (the nearest tet then gives its metric, with clamped weights).
/// `first`: a tet of the ball checked first (its worst one: the likeliest to
/// refuse the move, so a refusal costs one quality instead of several).
template <class Context>
bool try_move(Context& ctx, Index v, const Vector_3& p, double q_old, double q_beat, bool curved,
              Index first = invalid_index) {
  auto& mesh = ctx.mesh();
  // A tet that p would flatten or invert has a quality ≤ 0 (the same volume
  // as quality_with's), so refuses the move whatever the metric at p: checked
  // before that metric (a point location and an interpolation) is computed.
  if (q_beat >= 0.0)
    for (Index t : ctx.ball) {
      std::array<Vector_3, 4> x;
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) x[i] = tv[i] == v ? p : mesh.point(tv[i]);
      if (!(tet_volume(x[0], x[1], x[2], x[3]) > 0.0)) return false;
    }
  // Metric at p: from the ball tet containing it (Log-Euclidean for discrete
  // fields). A field that ignores the corners, with no vertex fields to
  // carry, needs no host for an interior vertex: a point outside its ball
  // then fails the exact orientation test below (all ball tets positive puts
  // p in the ball's kernel). Not for a boundary vertex: its ball does not
  // surround it, so its tets can all stay positive while p leaves the ball
  // and its boundary faces fold over their patch (Degenerate_input.SliverInTheInput).
  Index host = invalid_index;
  std::array<double, 4> w{};
  double best_min = -1e300;
  using Field = std::remove_cvref_t<decltype(ctx.field())>;
  using Mesh = std::remove_cvref_t<decltype(mesh)>;
  bool any_host = false;  // the field's interpolation ignores the corners (statically, or a type-erased field's answer)
  if constexpr (!Move_placing_metric_field_3<Field, Mesh>) any_host = ctx.corners_ignored();
  if (any_host && !ctx.has_vertex_fields() && mesh.vertex_class(v) == Vertex_class::interior) host = ctx.ball.front(), best_min = 0.0, w = {0.25, 0.25, 0.25, 0.25};
  else for (Index t : ctx.ball) {
    const auto tv = mesh.tet_vertices(t);
    const auto wt = barycentric(p, mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3]));
    const double mn = std::min({wt[0], wt[1], wt[2], wt[3]});
    if (mn > best_min) best_min = mn, host = t, w = wt;
    if (mn >= -1e-12) break;
  }
  if (host == invalid_index || !(best_min >= -1e-12 || curved)) return false;
  if (best_min < 0.0) {
    double sum = 0.0;
    for (double& wi : w) wi = std::max(0.0, wi), sum += wi;
    if (!(sum > 0.0)) return false;
    for (double& wi : w) wi /= sum;
  }
  const std::array<Index, 4> hv = mesh.tet_vertices(host);
  // A field that wants the vertex's place (local parameters: metric_fields/local_parameters.h).
  const Metric_3 m = moved_vertex_metric(ctx, v, p, hv, w);
  const double sqrt_det = std::sqrt(std::max(0.0, m.determinant()));
  // Compared as q³ (no cube root); the exact quality of the worst tet only.
  const double beat_cubed = q_beat * q_beat * q_beat;
  double worst_cubed = std::numeric_limits<double>::infinity();
  Index worst = invalid_index;
  auto check = [&](Index t) {
    const double c = ctx.quality_cubed_with(mesh.tet_vertices(t), v, p, m, sqrt_det);
    if (!(c > beat_cubed)) return false;  // the worst of the ball would not improve: stop early
    if (c < worst_cubed) worst_cubed = c, worst = t;
    return true;
  };
  if (first != invalid_index && !check(first)) return false;
  for (Index t : ctx.ball)
    if (t != first && !check(t)) return false;
  if (worst == invalid_index) return false;
  const double q_new = ctx.quality_with(mesh.tet_vertices(worst), v, p, m, sqrt_det);
  if (!(q_new > q_beat) || !ctx.acceptance().accepts(q_old, q_new)) return false;
  if (!move_keeps_ball_valid(ctx, v, p)) return false;
  commit_move(ctx, v, p, m, hv, w);
  return true;
}

struct Smooth_options {
  /// Leave v when the worst tet of its ball is at least this good.
  double only_below = std::numeric_limits<double>::infinity();
  /// A move must raise the worst quality of the ball by more than this.
  double min_gain = 0.0;
};

/// Smooths v; returns true when it moved (ctx.ball then holds its ball).
template <class Context>
bool smooth_vertex(Context& ctx, Index v, const Smooth_options& opt = {}) {
  auto& mesh = ctx.mesh();
  if (mesh.vertex_class(v) == Vertex_class::corner || ctx.frozen(v)) return false;
  mesh.ball(v, ctx.ball);
  if (ctx.ball.empty()) return false;
  double q_old = 1e300;
  Index worst = invalid_index;
  for (Index t : ctx.ball)
    if (const double q = ctx.tet_quality(t); q < q_old) q_old = q, worst = t;
  if (q_old >= opt.only_below) return false;
  const double q_beat = q_old + opt.min_gain;  // a move must do better than this
  auto& link = ctx.link;
  ctx.gather_vertices(ctx.ball, v, v, link);
  if (ctx.keep_boundary() && mesh.vertex_class(v) != Vertex_class::interior) return false;
  const Move_constraint constraint = move_constraint(mesh, v, ctx.ball, link);
  Curved_move curved;
  if (constraint.dimension == 0) {
    curved = curved_move(ctx, v);
    if (curved.dimension == 0) return false;
  }

  const Vector_3 x = mesh.point(v);
  Vector_3 target = Vector_3::Zero();
  double scale = 0.0;
  for (Index w : link) {
    const double l = ctx.edge_length(v, w);
    const Vector_3 xw = mesh.point(w);
    target += l > 0.0 ? Vector_3(xw + (x - xw) / l) : x;
    scale = std::max(scale, (xw - x).norm());
  }
  target /= double(link.size());
  const Vector_3 d = curved.dimension ? curved.tangent_part(target - x) : constraint.project(target - x);
  if (!(d.squaredNorm() > 0.0)) return false;

  for (double omega : {1.0, 0.5, 0.25}) {
    Vector_3 p = x + omega * d;
    for (int k = 0; k < 3; ++k)
      if (d[k] == 0.0) p[k] = x[k];
    if (curved.dimension) {
      const auto q = project_move(ctx, curved, p, scale);
      if (!q || !q->allFinite()) continue;
      p = *q;
    }
    if (try_move(ctx, v, p, q_old, q_beat, curved.dimension != 0, worst)) return true;
  }
  return false;
}

/// Optimisation-based smoothing of v, for the worst tets at the end: steepest
/// ascent of the worst quality of v's ball (the gradient of the worst tet,
/// or of the tets within 0.02 of it, by central differences along the unit
/// directions of v's metric), with a backtracking line search from 0.3 unit
/// lengths; repeated while it gains, at most `iterations` moves. Interior
/// vertices, and boundary vertices on a planar patch or a straight ridge
/// (inside their plane or line); curved ones stay. Every move is try_move's.
/// A move must also keep what the benchmarks measure around v: no fewer
/// of v's edges of unit length (in [1/√2, √2]) and no lower mean quality
/// of the ball. Without that guard, on a mesh that is not converged (many
/// tets below the end game's threshold), lifting each ball's worst tet cost
/// more than it gained: on the CGAL backend's torus 5 000 such moves took
/// the unit share from 90.6 % to 86.5 % and the mean quality from 0.788 to
/// 0.754 (examples/mesh_3_then_adapt.cpp).
/// Returns the number of moves (ctx.ball then holds v's ball).
template <class Context>
int optimize_vertex(Context& ctx, Index v, int iterations = 6) {
  auto& mesh = ctx.mesh();
  if (mesh.vertex_class(v) == Vertex_class::corner || ctx.frozen(v)) return 0;
  if (ctx.keep_boundary() && mesh.vertex_class(v) != Vertex_class::interior) return 0;
  constexpr double h = 1e-4;  // difference step, in unit lengths of v's metric
  int moves = 0;
  for (int it = 0; it < iterations; ++it) {
    mesh.ball(v, ctx.ball);
    if (ctx.ball.empty()) return moves;
    ctx.gather_vertices(ctx.ball, v, v, ctx.link);
    const Move_constraint constraint = move_constraint(mesh, v, ctx.ball, ctx.link);
    if (constraint.dimension == 0) return moves;
    double q_old = 1e300;
    for (Index t : ctx.ball) q_old = std::min(q_old, ctx.tet_quality(t));
    const Vector_3 x = mesh.point(v);
    const Metric_3& mv = ctx.metric(v);
    const double sqrt_det = std::sqrt(std::max(0.0, mv.determinant()));
    // The guard: v's unit edges and the ball's quality sum, at x and at a trial point.
    auto unit_edges = [&](const Vector_3& at) {
      int n = 0;
      for (Index w : ctx.link)
        if (const double l = ctx.edge_length(at, mv, w); l >= unit_length_min && l <= unit_length_max) ++n;
      return n;
    };
    const int unit_old = unit_edges(x);
    double sum_old = 0.0;
    for (Index t : ctx.ball) sum_old += ctx.tet_quality(t);
    auto keeps_measures = [&](const Vector_3& at) {
      if (unit_edges(at) < unit_old) return false;
      double sum = 0.0;
      for (Index t : ctx.ball) sum += ctx.quality_with(mesh.tet_vertices(t), v, at, mv, sqrt_det);
      return sum >= sum_old;
    };
    const Eigen::LLT<Matrix_3> llt(mv.matrix());
    if (llt.info() != Eigen::Success) return moves;
    const Matrix_3 unit = llt.matrixU().solve(Matrix_3::Identity());  // columns of metric length 1
    Vector_3 u[3];
    for (int k = 0; k < 3; ++k) u[k] = constraint.project(unit.col(k));
    // The ascent direction of tet t's quality (Σ_k g_k u_k, g_k its derivative along u_k).
    auto ascent = [&](Index t) {
      const auto tv = mesh.tet_vertices(t);
      Vector_3 d = Vector_3::Zero();
      for (int k = 0; k < 3; ++k) {
        const double g = (ctx.quality_with(tv, v, Vector_3(x + h * u[k]), mv, sqrt_det) -
                          ctx.quality_with(tv, v, Vector_3(x - h * u[k]), mv, sqrt_det)) / (2 * h);
        d += g * u[k];
      }
      return d;
    };
    Index worst = invalid_index;
    Vector_3 active = Vector_3::Zero();
    int near = 0;
    for (Index t : ctx.ball) {
      const double q = ctx.tet_quality(t);
      if (q == q_old && worst == invalid_index) worst = t;
      if (q < q_old + 0.02) {
        const Vector_3 d = ascent(t);
        const double n = std::sqrt(std::max(0.0, mv.squared_length(d)));
        if (n > 0.0) active += d / n, ++near;
      }
    }
    if (worst == invalid_index) return moves;
    bool moved = false;
    for (int attempt = 0; attempt < (near > 1 ? 2 : 1) && !moved; ++attempt) {
      const Vector_3 d = attempt == 0 ? ascent(worst) : active;
      const double n = std::sqrt(std::max(0.0, mv.squared_length(d)));
      if (!(n > 0.0) || !std::isfinite(n)) continue;
      for (double s = 0.3; s > 0.004 && !moved; s *= 0.5) {
        Vector_3 p = x + (s / n) * d;
        for (int k = 0; k < 3; ++k)
          if (d[k] == 0.0) p[k] = x[k];
        moved = keeps_measures(p) && try_move(ctx, v, p, q_old, q_old + 1e-6, false, worst);
      }
    }
    if (!moved) return moves;
    ++moves;
  }
  return moves;
}

}  // namespace Anisotropic_remeshing_3

#endif
