// Anisotropic_remeshing_3 — boundary layers, layer by layer (paper Section
// 4.2; DESIGN.md "Boundary layers, layer by layer").
//
// From the body patches the user names, the distance map Φ (with ∇Φ by L2
// projection) and the boundary-layer metric M_bl of eq. 11 are built
// (metric_fields/). Every body vertex P starts a column: its current top T
// (first P itself) and its direction n_P = ∇Φ(P)/‖∇Φ(P)‖. For each layer k,
// with height y_k from the growth law (y_k = h0 (q^k − 1)/(q − 1) for the
// geometric law), and for each column still growing:
//   1. insertion: among the edges (T, W) going up (W not a layer vertex,
//      (W − T)·n_P > 0), the one closest in angle to n_P is split at the point
//      of height (x − P)·n_P = y_k (a split at a given point, exact
//      orientation checks, through operators/cavity.h);
//   2. alignment: the new vertex is moved to P + y_k n_P, the point of the
//      column on ∇Φ (a smoothing move, tried at fractions 1, ½, ¼ of the way,
//      every tet of its ball kept positive by exact predicates);
//   3. swaps: every edge from a vertex of the new layer, except the column
//      edges, is offered to edge removal (operators/swap_edge.h), which keeps
//      a change only if the worst quality measured in M_bl rises.
// Only tets holding a body vertex or a new vertex are ever replaced (the
// shells and balls of these vertices), so the input mesh elsewhere is kept
// tet for tet.
//
// A column stops, and the report says where (layer, body vertex, point, why),
// when: ‖∇Φ(P)‖ < min_gradient (the medial axis: fronts from two sides meet);
// no edge goes up within max_angle of ∇Φ; the next vertex up is too close
// (the split point would be past `max_split_parameter` of the edge: the layer
// would collide with the mesh above or with another front); the exact
// distance at the column's target differs from y_k by more than
// `collision_tolerance` (another part of the body is nearer: layers would
// collide); the column edge lies on a boundary patch; or the split would
// create an invalid tet. Generation ends at the requested count or when no
// column is left.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

struct Boundary_layer_options {
  std::vector<int> body;            ///< the body's patch ids (required)
  Boundary_layer_law law;           ///< h0, growth, and the number of layers (≥ 1)
  double hmax = 0.0;                ///< M_bl's largest size (0: the bounding-box diagonal)
  double max_angle_degrees = 60.0;  ///< a column edge is at most this far from ∇Φ
  double min_gradient = 0.5;        ///< ‖∇Φ‖ below this: medial axis, the column stops
  double max_split_parameter = 0.5; ///< the split point is at most this far along its edge
  double collision_tolerance = 0.2; ///< |Φ(target) − y_k| ≤ this · y_k
  int swap_passes = 4;              ///< rounds of edge removal and re-alignment per layer
};

/// Where and why a column stopped.
struct Boundary_layer_stop {
  int layer = 0;  ///< the layer that could not be inserted (1-based)
  Index body_vertex = invalid_index;
  Vector_3 point = Vector_3::Zero();  ///< the column's top when it stopped
  std::string reason;
};

struct Boundary_layer_report {
  int layers_requested = 0;
  int layers_complete = 0;  ///< layers inserted at every column
  std::size_t columns = 0;  ///< body vertices
  std::vector<std::size_t> inserted;  ///< per layer, the points inserted
  std::vector<std::size_t> aligned;   ///< per layer, the points moved all the way onto ∇Φ
  std::size_t tets_before = 0, tets_after = 0, vertices_before = 0, vertices_after = 0;
  std::size_t swaps = 0;
  std::vector<Boundary_layer_stop> stops;
  double seconds = 0.0;
  /// Per body vertex, its column's vertices from the body up (first: the body vertex).
  std::map<Index, std::vector<Index>> column_vertices;
  /// Per body vertex, the column's direction n_P (unit ∇Φ at P when generated).
  std::map<Index, Vector_3> column_normal;
};

namespace boundary_layer_detail {

/// Splits interior edge (a, b) with the new vertex at p (on the segment, or
/// anywhere the star of p over the shell's boundary is positive: a split
/// and a move in one cavity). Returns the new vertex,
/// or invalid_index when the edge is on the boundary or a new tet would not
/// be positive (exact predicates) or not conform. No quality check: the
/// layer's swaps follow.
template <class Context>
Index split_edge_at(Context& ctx, Cavity& cavity, Index a, Index b, const Vector_3& p, bool& on_boundary) {
  auto& mesh = ctx.mesh();
  on_boundary = false;
  mesh.shell(a, b, ctx.shell, invalid_index);
  if (ctx.shell.empty()) return invalid_index;
  for (Index t : ctx.shell) {
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i)
      if (tv[i] != a && tv[i] != b && mesh.face_patch(t, i) != no_patch) on_boundary = true;
  }
  if (on_boundary || mesh.is_feature_edge(a, b)) return on_boundary = true, invalid_index;
  static thread_local std::vector<New_tet> halves;
  halves.clear();
  const Index m = invalid_index - 1;
  for (Index t : ctx.shell) {
    const auto tv = mesh.tet_vertices(t);
    const int ia = mesh.local_index(t, a), ib = mesh.local_index(t, b);
    for (int half = 0; half < 2; ++half) {
      New_tet nt;
      nt.vertices = tv;
      nt.vertices[half == 0 ? ia : ib] = m;
      nt.subdomain = mesh.subdomain(t);
      for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
      nt.patch[half == 0 ? ib : ia] = no_patch;
      if (!ctx.is_positive_with(nt.vertices, m, p)) return ++ctx.counts().rejected, invalid_index;
      halves.push_back(nt);
    }
  }
  const Index v = mesh.add_vertex(p, Vertex_class::interior);
  for (New_tet& nt : halves)
    for (Index& x : nt.vertices)
      if (x == m) x = v;
  if (!cavity.plan(mesh, ctx.shell, halves)) {
    mesh.remove_vertex(v);
    return ++ctx.counts().rejected, invalid_index;
  }
  cavity.commit(mesh);
  ctx.set_metric(v, ctx.field().at(p));
  const Vector_3 ab = mesh.point(b) - mesh.point(a);
  const double s = std::clamp((p - mesh.point(a)).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  const Index src[2] = {a, b};
  const double w[2] = {1.0 - s, s};
  ctx.interpolate_fields(v, src, w);
  ++ctx.counts().splits;
  return v;
}

/// Moves interior vertex v towards `target` (fractions 1, ½, ¼) if every tet
/// of its ball stays positive. Returns the fraction reached (0: not moved).
template <class Context>
double move_towards(Context& ctx, Index v, const Vector_3& target) {
  auto& mesh = ctx.mesh();
  if (mesh.vertex_class(v) != Vertex_class::interior) return 0.0;
  mesh.ball(v, ctx.ball);
  const Vector_3 x = mesh.point(v);
  for (double f : {1.0, 0.5, 0.25}) {
    const Vector_3 p = x + f * (target - x);
    bool positive = true;
    for (Index t : ctx.ball)
      if (!ctx.is_positive_with(mesh.tet_vertices(t), v, p)) {
        positive = false;
        break;
      }
    if (!positive) continue;
    mesh.set_point(v, p);
    ctx.set_metric(v, ctx.field().at(p));
    ++ctx.counts().moves;
    return f;
  }
  return 0.0;
}

inline std::string format_point(const Vector_3& p) {
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
}

}  // namespace boundary_layer_detail

/// Adds opt.law.layers layers on the body patches of `mesh` (see the file comment).
/// Throws on a body id the mesh does not have, h0 ≤ 0, q < 1, or no layer asked.
template <Remeshable_mesh_3 Mesh>
Boundary_layer_report generate_boundary_layers(Mesh& mesh, const Boundary_layer_options& opt) {
  using namespace boundary_layer_detail;
  const auto start = std::chrono::steady_clock::now();
  opt.law.check();
  if (opt.law.layers < 1) throw Error("boundary layers: ask for at least one layer, got " + std::to_string(opt.law.layers));
  Boundary_layer_report r;
  r.layers_requested = opt.law.layers;
  r.tets_before = mesh.number_of_tets();
  r.vertices_before = mesh.number_of_vertices();
  const Body_surface body(mesh, opt.body);
  const Distance_map map = distance_map(mesh, body);
  double hmax = opt.hmax;
  if (!(hmax > 0.0)) {
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
    hmax = (hi - lo).norm();
  }
  const Boundary_layer_metric_field field(body, map, opt.law, hmax);
  Remeshing_context<Mesh, Boundary_layer_metric_field> ctx(mesh, field);
  Cavity cavity;
  const double cos_max = std::cos(opt.max_angle_degrees * std::numbers::pi / 180.0);

  struct Column {
    Index root, top;
    Vector_3 n;
    bool growing = true;
  };
  std::vector<Column> columns;
  std::vector<std::uint8_t> layer_vertex(mesh.vertex_capacity(), 0);
  auto mark_layer_vertex = [&](Index v) {
    if (v >= layer_vertex.size()) layer_vertex.resize(std::max<std::size_t>(v + 1, layer_vertex.size() * 3 / 2), 0);
    layer_vertex[v] = 1;
  };
  for (Index p : body.vertices()) {
    columns.push_back({p, p, field.vertex_normal(p)});
    mark_layer_vertex(p);
    r.column_vertices[p] = {p};
    r.column_normal[p] = columns.back().n;
  }
  r.columns = columns.size();
  auto stop = [&](Column& c, int layer, std::string why) {
    c.growing = false;
    r.stops.push_back({layer, c.root, mesh.point(c.top), std::move(why)});
  };
  std::vector<Index> link, new_vertices;
  std::vector<Vector_3> targets;
  std::vector<std::pair<double, Index>> candidates;
  std::map<std::uint64_t, char> column_edges;
  for (int k = 1; k <= opt.law.layers; ++k) {
    const double y = opt.law.layer_height(k);
    std::size_t inserted = 0, aligned = 0;
    new_vertices.clear();
    targets.clear();
    for (Column& c : columns) {
      if (!c.growing) continue;
      const Vector_3 P = body.point(c.root);
      if (map.gradient[c.root].norm() < opt.min_gradient) {
        stop(c, k, "|grad phi| = " + std::to_string(map.gradient[c.root].norm()) + " < " +
                       std::to_string(opt.min_gradient) + ": the medial axis, layers from two sides would collide");
        continue;
      }
      const Vector_3 target = P + y * c.n;
      const Body_closest_point at_target = body.closest(target);
      if (std::abs(at_target.distance - y) > opt.collision_tolerance * y) {
        stop(c, k, "the distance at the target is " + std::to_string(at_target.distance) + " for a layer height " +
                       std::to_string(y) + ": another part of the body is nearer, layers would collide");
        continue;
      }
      // The edge going up closest to n.
      mesh.ball(c.top, ctx.ball);
      link.clear();
      for (Index t : ctx.ball)
        for (Index w : mesh.tet_vertices(t))
          if (w != c.top) link.push_back(w);
      std::sort(link.begin(), link.end());
      link.erase(std::unique(link.begin(), link.end()), link.end());
      const Vector_3 T = mesh.point(c.top);
      candidates.clear();
      for (Index w : link) {
        if (w < layer_vertex.size() && layer_vertex[w]) continue;
        const Vector_3 e = mesh.point(w) - T;
        if (!(e.dot(c.n) > 0.0)) continue;
        candidates.push_back({e.dot(c.n) / e.norm(), w});
      }
      std::sort(candidates.begin(), candidates.end(), std::greater<>());
      if (candidates.empty() || candidates.front().first < cos_max) {
        stop(c, k, "no edge goes up within " + std::to_string(opt.max_angle_degrees) + " degrees of grad phi");
        continue;
      }
      const Index best = candidates.front().second;
      const Vector_3 W = mesh.point(best);
      const double rise = (W - T).dot(c.n);
      const double t = (y - (T - P).dot(c.n)) / rise;
      if (!(t > 0.0) || t > opt.max_split_parameter) {
        stop(c, k, "the next vertex up is at height " + std::to_string((W - P).dot(c.n)) + ", too close to the layer height " +
                       std::to_string(y) + ": the layer would collide with the mesh above");
        continue;
      }
      // The split of the edge closest to ∇Φ with the new point already on ∇Φ
      // (split and alignment in one cavity) when that keeps every tet positive,
      // else the next closest edges; else the split at the layer height on the
      // closest edge, then the alignment move as far as it goes.
      bool on_boundary = false;
      Index v = invalid_index;
      for (const auto& [cs, w] : candidates) {
        if (cs < cos_max) break;
        const Vector_3 e = mesh.point(w) - T;
        if ((y - (T - P).dot(c.n)) / e.dot(c.n) > opt.max_split_parameter) continue;
        v = split_edge_at(ctx, cavity, c.top, w, target, on_boundary);
        if (v != invalid_index) break;
      }
      if (v != invalid_index) {
        ++aligned;
      } else {
        const Vector_3 on_edge = T + t * (W - T);
        v = split_edge_at(ctx, cavity, c.top, best, on_edge, on_boundary);
        if (v == invalid_index) {
          stop(c, k, on_boundary ? "the column edge lies on a boundary patch"
                                 : "inserting the point at " + format_point(on_edge) + " would create an invalid tet");
          continue;
        }
        if (move_towards(ctx, v, target) == 1.0) ++aligned;
      }
      mark_layer_vertex(v);
      ++inserted;
      column_edges[edge_key(c.top, v)] = 1;
      c.top = v;
      r.column_vertices[c.root].push_back(v);
      new_vertices.push_back(v);
      targets.push_back(target);
    }
    // Swaps in M_bl around the new layer (column edges kept), then the points
    // a swap freed are moved onto ∇Φ; a few rounds.
    std::vector<std::uint8_t> is_aligned(new_vertices.size(), 0);
    for (std::size_t i = 0; i < new_vertices.size(); ++i) is_aligned[i] = mesh.point(new_vertices[i]) == targets[i];
    for (int round = 0; round < opt.swap_passes; ++round) {
      std::size_t swapped = 0;
      for (Index v : new_vertices) {
        mesh.ball(v, ctx.ball);
        link.clear();
        for (Index t : ctx.ball)
          for (Index w : mesh.tet_vertices(t))
            if (w != v) link.push_back(w);
        std::sort(link.begin(), link.end());
        link.erase(std::unique(link.begin(), link.end()), link.end());
        for (Index w : link) {
          if (column_edges.count(edge_key(v, w))) continue;
          if (remove_edge(ctx, cavity, v, w)) ++swapped;
        }
      }
      r.swaps += swapped;
      std::size_t moved = 0;
      for (std::size_t i = 0; i < new_vertices.size(); ++i)
        if (!is_aligned[i] && move_towards(ctx, new_vertices[i], targets[i]) == 1.0) is_aligned[i] = 1, ++aligned, ++moved;
      if (!swapped && !moved) break;
    }
    r.inserted.push_back(inserted);
    r.aligned.push_back(aligned);
    if (inserted == columns.size()) r.layers_complete = k;
    if (inserted == 0) break;
  }
  r.tets_after = mesh.number_of_tets();
  r.vertices_after = mesh.number_of_vertices();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

/// The measures of a layer mesh that the issue asks for, from a report and the mesh.
struct Boundary_layer_measures {
  std::size_t columns_measured = 0;     ///< columns with all the requested layers
  std::size_t heights_within = 0;       ///< of those, with every layer height within `height_tolerance` of y_k − y_{k−1}
  double worst_height_error = 0.0;      ///< relative, over measured columns
  std::size_t column_edges = 0;         ///< edges between consecutive column vertices still in the mesh
  std::size_t column_edges_missing = 0;
  double worst_column_angle_degrees = 0.0;  ///< of column edges to ∇Φ at the root
  std::size_t column_edges_aligned = 0;     ///< column edges within `angle_tolerance_degrees` of ∇Φ
};

/// Layer heights along n_P: (c_k − c_{k−1})·n_P against h_k = y_k − y_{k−1};
/// column edges against n_P.
template <Remeshable_mesh_3 Mesh>
Boundary_layer_measures measure_boundary_layers(const Mesh& mesh, const Boundary_layer_report& r,
                                                const Boundary_layer_law& law, double height_tolerance = 0.2,
                                                double angle_tolerance_degrees = 15.0) {
  Boundary_layer_measures m;
  std::vector<Index> shell;
  for (const auto& [root, col] : r.column_vertices) {
    const Vector_3 n = r.column_normal.at(root);
    for (std::size_t k = 1; k < col.size(); ++k) {
      mesh.shell(col[k - 1], col[k], shell, invalid_index);
      if (shell.empty()) {
        ++m.column_edges_missing;
        continue;
      }
      ++m.column_edges;
      const Vector_3 e = mesh.point(col[k]) - mesh.point(col[k - 1]);
      const double angle = std::acos(std::clamp(e.dot(n) / e.norm(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
      m.worst_column_angle_degrees = std::max(m.worst_column_angle_degrees, angle);
      if (angle <= angle_tolerance_degrees) ++m.column_edges_aligned;
    }
    if (int(col.size()) != law.layers + 1) continue;
    ++m.columns_measured;
    bool ok = true;
    for (int k = 1; k <= law.layers; ++k) {
      const double h = (mesh.point(col[k]) - mesh.point(col[k - 1])).dot(n);
      const double expected = law.layer_height(k) - law.layer_height(k - 1);
      const double err = std::abs(h - expected) / expected;
      m.worst_height_error = std::max(m.worst_height_error, err);
      ok = ok && err <= height_tolerance;
    }
    if (ok) ++m.heights_within;
  }
  return m;
}

}  // namespace Anisotropic_remeshing_3

#endif
