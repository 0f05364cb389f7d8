// Anisotropic_remeshing_3 — the driver: adapt a mesh to a metric field by
// local operations only (Section 4.1 of Loseille & Löhner).
//
//   Tet_mesh_3 mesh(io::read_mesh("in.mesh"));
//   auto report = adapt(mesh, Analytic_metric_field(ugawg::linear), {.max_passes = 20});
//
// Each pass: collapse edges shorter than 1/√2 (shortest first), split edges
// longer than √2 (longest first) at their metric middle, remove edges and swap
// faces to raise quality, smooth vertices; then a line of progress. Every
// operation keeps a valid mesh (exact orientation, conformity, boundary).
// After the size passes, optimisation passes raise q_a to the worst quality of
// the mesh, so swaps and moves can only improve it.
#ifndef ANISOTROPIC_REMESHING_3_ADAPT_H
#define ANISOTROPIC_REMESHING_3_ADAPT_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/operators/boundary_repair.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/collapse_edge.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/smooth_vertex.h>
#include <Anisotropic_remeshing_3/operators/split_edge.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Parameters of adapt(); every default is the documented one.
struct Adapt_parameters {
  int max_passes = 10;            ///< size passes (collapse, split, swap, smooth) at most
  int optimization_passes = 4;    ///< swap + smooth passes at the end, q_a = worst quality
  double hgrad = 0.0;             ///< gradation β (> 1 to grade the field; ≤ 1: off)
  Gradation_law gradation_law = Gradation_law::anisotropic;
  double hmin = 0.0;              ///< smallest size allowed (0: none)
  double hmax = std::numeric_limits<double>::infinity();  ///< largest size allowed
  double max_anisotropy = 0.0;    ///< largest size ratio in one metric (0: none)
  double relative_tolerance = 1e6;  ///< q_r of the first pass (≥ 1), decreasing geometrically to 1 at the last size pass: coarse anisotropic meshes must get worse in metric before they get better
  double absolute_tolerance = 0.0;  ///< q_a during the size passes
  int smoothing_sweeps = 2;       ///< smoothing sweeps per pass
  double swap_quality = 0.6;      ///< tets below this quality are worked on by swaps
  /// Swap edges of the boundary too (two triangles of a patch exchanged for
  /// the other two on the same four points, within 45° and no farther from
  /// the surface). The CGAL Triangulation_3 backend refuses them: it cannot
  /// yet re-plan its exterior cells for them.
  bool boundary_swaps = true;
  bool validate_each_pass = false;  ///< call `validator` after each pass
  /// The true geometry of boundary patches: new and moved boundary points go
  /// on it, and boundary vertices off it are moved onto it before the first
  /// pass and after each pass. Null: the discrete surface (Hermite curves,
  /// local quadrics). Must outlive adapt().
  const Boundary_projector* geometry = nullptr;
  /// The input's boundary as a surface (e.g. a Reference_surface_3 of its
  /// triangles): vertices of curved patches without a true geometry are
  /// smoothed on it, so the surface never drifts from the input facets.
  /// Null: such vertices do not move. Must outlive adapt().
  const Boundary_projector* initial_surface = nullptr;
  bool keep_boundary = false;  ///< leave boundary vertices, edges and faces untouched (--nosurf)
  double convergence_ratio = 1e-3;  ///< stop size passes when splits + collapses ≤ this × vertices
  /// Growth guard: stop growing (no more size passes, no splits after) once
  /// the mesh has more than this × the vertices its metric's complexity
  /// predicts on the current mesh (2 per unit of ∫ √det M) and more than 1000.
  /// 0: never (ar3 adapt: 4).
  double max_vertex_ratio = 0.0;
};

/// What one pass did and how the mesh stands after it.
struct Pass_report {
  int pass = 0;
  bool optimization = false;
  Operation_counts counts;
  std::size_t vertices = 0, tets = 0;
  double worst_quality = 0.0, mean_quality = 0.0;
  double unit_share = 0.0;  ///< share of edges with length in [1/√2, √2]
  double seconds = 0.0;     ///< elapsed since the start of adapt()
};

struct Adapt_report {
  std::vector<Pass_report> passes;
  Operation_counts total;
  double seconds = 0.0;
  bool converged = false;
  std::size_t gradation_sweeps = 0;
  std::string stopped;  ///< why the growth guard stopped the size passes (empty: it did not)
};

/// Hooks: a line of progress per pass, and an optional validity check.
struct Adapt_callbacks {
  std::function<void(const Pass_report&)> on_pass;
  std::function<void(int pass)> validator;  ///< throws on an invalid mesh
};

/// A field with sizes bounded to [hmin, hmax] and anisotropy to max_ratio.
template <Metric_field_3 Field>
class Bounded_metric_field {
 public:
  Bounded_metric_field(const Field& f, double hmin, double hmax, double ratio)
      : f_(f), hmin_(hmin), hmax_(hmax), ratio_(ratio) {}
  Metric_3 bound(const Metric_3& m) const {
    if (hmin_ <= 0.0 && !std::isfinite(hmax_) && ratio_ <= 0.0) return m;
    return m.bounded(hmin_ > 0.0 ? hmin_ : 1e-300, std::isfinite(hmax_) ? hmax_ : 1e300, ratio_);
  }
  Metric_3 vertex_metric(Index v, const Vector_3& p) const { return bound(f_.vertex_metric(v, p)); }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const {
    return bound(f_.interpolate(p, c, w));
  }

 private:
  const Field& f_;
  double hmin_, hmax_, ratio_;
};

namespace internal {

struct Edge_work {
  double length;
  Index a, b;
  Index tet;  // a tet that held the edge when it was listed
};

template <class Context>
void collect_edges(Context& ctx, std::vector<Edge_work>& out, double& unit_share) {
  auto& mesh = ctx.mesh();
  // Each edge once, from the tet of smallest index holding it (kept as a hint
  // for the shell walk).
  static thread_local std::vector<std::pair<std::uint64_t, Index>> keys;
  keys.clear();
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    for (const auto& ev : tet_edge_vertices) keys.push_back({edge_key(tv[ev[0]], tv[ev[1]]), t});
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
             keys.end());
  out.clear();
  std::size_t unit = 0;
  for (const auto& [k, t] : keys) {
    const Index a = Index(k >> 32), b = Index(k & 0xffffffffu);
    const double l = ctx.edge_length(a, b);
    if (l >= unit_length_min && l <= unit_length_max) ++unit;
    out.push_back({l, a, b, t});
  }
  unit_share = keys.empty() ? 0.0 : double(unit) / double(keys.size());
}

template <class Context>
void quality_summary(Context& ctx, double& worst, double& mean) {
  auto& mesh = ctx.mesh();
  worst = 1e300;
  double sum = 0.0;
  std::size_t n = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const double q = ctx.tet_quality(t);
    worst = std::min(worst, q), sum += q, ++n;
  }
  mean = n ? sum / double(n) : 0.0;
  if (!n) worst = 0.0;
}

template <class Context>
std::size_t collapse_short_edges(Context& ctx, Cavity& cavity, std::vector<Edge_work>& edges) {
  std::vector<Edge_work> work;
  for (const Edge_work& e : edges)
    if (e.length < unit_length_min) work.push_back(e);
  std::sort(work.begin(), work.end(), [](const Edge_work& x, const Edge_work& y) { return x.length < y.length; });
  auto& mesh = ctx.mesh();
  std::size_t done = 0;
  for (const Edge_work& e : work) {
    if (!mesh.is_vertex_alive(e.a) || !mesh.is_vertex_alive(e.b)) continue;
    // Re-check: the edge may have changed since it was listed.
    if (ctx.edge_length(e.a, e.b) >= unit_length_min) continue;
    // Remove the vertex of lower rank first; both directions are tried.
    Index a = e.a, b = e.b;
    if (int(mesh.vertex_class(a)) > int(mesh.vertex_class(b))) std::swap(a, b);
    if (collapse_edge(ctx, cavity, a, b) || collapse_edge(ctx, cavity, b, a)) ++done;
  }
  return done;
}

template <class Context>
std::size_t split_long_edges(Context& ctx, Cavity& cavity, std::vector<Edge_work>& edges) {
  std::vector<Edge_work> work;
  for (const Edge_work& e : edges)
    if (e.length > unit_length_max) work.push_back(e);
  std::sort(work.begin(), work.end(), [](const Edge_work& x, const Edge_work& y) { return x.length > y.length; });
  std::size_t done = 0;
  auto& mesh = ctx.mesh();
  for (const Edge_work& e : work) {
    if (!mesh.is_vertex_alive(e.a) || !mesh.is_vertex_alive(e.b)) continue;
    if (split_edge(ctx, cavity, e.a, e.b, e.tet) != invalid_index) ++done;
  }
  return done;
}

template <class Context>
void swap_bad_tets(Context& ctx, Cavity& cavity, double threshold, bool boundary_swaps = true) {
  auto& mesh = ctx.mesh();
  std::vector<std::pair<double, Index>> bad;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const double q = ctx.tet_quality(t);
      if (q < threshold) bad.push_back({q, t});
    }
  std::sort(bad.begin(), bad.end());
  for (const auto& [q0, t] : bad) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    if (ctx.tet_quality(t) >= threshold) continue;
    bool done = false;
    for (const auto& ev : tet_edge_vertices) {
      if (remove_edge(ctx, cavity, tv[ev[0]], tv[ev[1]], t)) {
        done = true;
        break;
      }
    }
    if (done || !mesh.is_tet_alive(t)) continue;
    for (int i = 0; i < 4 && !done; ++i) done = swap_face(ctx, cavity, t, i);
    if (done || !mesh.is_tet_alive(t) || !boundary_swaps) continue;
    // Edges of the boundary: the tets of a curved patch often have two faces
    // or three vertices on it, which only a swap of the surface edge mends.
    for (const auto& ev : tet_edge_vertices)
      if (mesh.vertex_class(tv[ev[0]]) != Vertex_class::interior &&
          mesh.vertex_class(tv[ev[1]]) != Vertex_class::interior &&
          swap_boundary_edge(ctx, cavity, tv[ev[0]], tv[ev[1]], t))
        break;
  }
}

template <class Context>
void smooth_vertices(Context& ctx, int sweeps) {
  auto& mesh = ctx.mesh();
  for (int s = 0; s < sweeps; ++s)
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) smooth_vertex(ctx, v);
}

/// Moves boundary vertices that are off their patch's true geometry onto it
/// (ridge vertices onto the intersection of their two patches), when every
/// tet of the ball stays positive; otherwise as far as half or a quarter of
/// the way, counted as refused. Corners stay.
template <class Context>
void project_boundary_vertices(Context& ctx) {
  auto& mesh = ctx.mesh();
  const Boundary_projector* g = ctx.geometry();
  if (!g || ctx.keep_boundary()) return;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    if (!mesh.is_vertex_alive(v)) continue;
    const Vertex_class cls = mesh.vertex_class(v);
    if (cls != Vertex_class::surface && cls != Vertex_class::ridge) continue;
    mesh.ball(v, ctx.ball);
    std::array<int, 3> patches{};
    const int np = vertex_patches(mesh, v, ctx.ball, patches);
    const Vector_3 x = mesh.point(v);
    std::optional<Vector_3> target;
    if (np == 1) {  // (a ridge inside one patch too: its face is the geometry)
      if (!g->has_patch(patches[0])) continue;
      target = project_on(Local_surface{Local_surface::Kind::geometry, patches[0]}, g, x);
    } else if (cls == Vertex_class::ridge && np == 2) {
      Local_surface s[2];
      for (int k = 0; k < 2; ++k) {
        const Patch_star st = patch_star(mesh, v, ctx.ball, patches[k]);
        s[k] = local_surface(mesh, g, patches[k], {{v, &st}});
      }
      if (s[0].kind != Local_surface::Kind::geometry) std::swap(s[0], s[1]);
      if (s[0].kind != Local_surface::Kind::geometry || s[1].kind == Local_surface::Kind::none) continue;
      double scale = 0.0;
      for (Index t : ctx.ball)
        for (Index w : mesh.tet_vertices(t)) scale = std::max(scale, (mesh.point(w) - x).norm());
      target = project_on_both(s[0], s[1], g, x, scale);
    }
    if (!target || *target == x) continue;
    bool moved = false;
    for (double fraction : {1.0, 0.5, 0.25}) {
      if (fraction == 0.5 && repair_off_surface_vertex(ctx, v, *target) != Boundary_repair::none) {  // boundary_repair.h
        ++ctx.counts().projections;
        moved = true;
        break;
      }
      const Vector_3 p = fraction == 1.0 ? *target : Vector_3(x + fraction * (*target - x));
      bool positive = true;
      for (Index t : ctx.ball)
        if (!ctx.is_positive_with(mesh.tet_vertices(t), v, p)) {
          positive = false;
          break;
        }
      if (!positive) continue;
      if constexpr (requires { mesh.accepts_move(v, p); })
        if (!mesh.accepts_move(v, p)) continue;
      mesh.set_point(v, p);
      if (fraction == 1.0) ++ctx.counts().projections;
      else ++ctx.counts().projections_refused;
      moved = true;
      break;
    }
    if (!moved) ++ctx.counts().projections_refused;
  }
}

/// The growth guard (Adapt_parameters::max_vertex_ratio): the reason to stop, or "".
template <class Context>
std::string growth_guard(Context& ctx, double ratio) {
  auto& mesh = ctx.mesh();
  if (!(ratio > 0.0) || mesh.number_of_vertices() <= 1000) return "";
  double complexity = 0.0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const auto tv = mesh.tet_vertices(t);
      complexity += metric_volume({mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3])},
                                  {ctx.metric(tv[0]), ctx.metric(tv[1]), ctx.metric(tv[2]), ctx.metric(tv[3])});
    }
  if (double(mesh.number_of_vertices()) <= ratio * 2.0 * complexity) return "";
  return std::to_string(mesh.number_of_vertices()) + " vertices, more than " + std::to_string(ratio).substr(0, 4) +
         " x the " + std::to_string(std::size_t(2.0 * complexity)) +
         " the metric's complexity predicts: stopped growing (a metric the mesh cannot follow, e.g. a surface metric "
         "without hmin)";
}

template <class Mesh, class Field>
Adapt_report run_passes(Mesh& mesh, const Field& field, const Adapt_parameters& p, const Adapt_callbacks& cb,
                        std::chrono::steady_clock::time_point start, Adapt_report report,
                        std::vector<Metric_3>* final_metrics, std::vector<Vertex_field>* vertex_fields) {
  Remeshing_context<Mesh, Field> ctx(mesh, field);
  if (vertex_fields) {
    for (const Vertex_field& f : *vertex_fields)
      if (f.components < 1 || f.values.size() < mesh.vertex_capacity() * std::size_t(f.components))
        throw Error("adapt: a vertex field needs " + std::to_string(f.components) + " value(s) per vertex for " +
                    std::to_string(mesh.vertex_capacity()) + " vertices, got " + std::to_string(f.values.size()));
    ctx.vertex_fields() = std::move(*vertex_fields);
  }
  ctx.set_geometry(p.geometry);
  ctx.set_initial_surface(p.initial_surface);
  ctx.set_keep_boundary(p.keep_boundary);
  project_boundary_vertices(ctx);
  Cavity cavity;
  std::vector<Edge_work> edges;
  double unit_share = 0.0;
  auto finish_pass = [&](int pass, bool optimization, const Operation_counts& before) {
    Pass_report r;
    r.pass = pass;
    r.optimization = optimization;
    r.counts = ctx.counts();
    r.counts -= before;
    r.vertices = mesh.number_of_vertices(), r.tets = mesh.number_of_tets();
    collect_edges(ctx, edges, unit_share);
    r.unit_share = unit_share;
    quality_summary(ctx, r.worst_quality, r.mean_quality);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.passes.push_back(r);
    if (cb.on_pass) cb.on_pass(r);
    if (p.validate_each_pass && cb.validator) cb.validator(pass);
    return r;
  };

  collect_edges(ctx, edges, unit_share);
  int pass = 0;
  for (; pass < p.max_passes; ++pass) {
    const Operation_counts before = ctx.counts();
    ctx.acceptance().relative = Quality_acceptance::relaxation_schedule(p.relative_tolerance, pass, p.max_passes);
    ctx.acceptance().absolute = p.absolute_tolerance;
    collapse_short_edges(ctx, cavity, edges);
    collect_edges(ctx, edges, unit_share);
    split_long_edges(ctx, cavity, edges);
    swap_bad_tets(ctx, cavity, p.swap_quality, p.boundary_swaps);
    smooth_vertices(ctx, p.smoothing_sweeps);
    swap_bad_tets(ctx, cavity, p.swap_quality, p.boundary_swaps);
    project_boundary_vertices(ctx);
    // Renumber along the space-filling curve now and then: locality of memory.
    if ((pass % 4) == 3) ctx.renumber(mesh.compact());
    const Pass_report r = finish_pass(pass + 1, false, before);
    if (report.stopped = growth_guard(ctx, p.max_vertex_ratio); !report.stopped.empty()) {
      ++pass;
      break;
    }
    // Converged when size operations touch fewer than 1 vertex in 1000.
    if (double(r.counts.splits + r.counts.collapses) <= p.convergence_ratio * double(r.vertices)) {
      report.converged = true;
      ++pass;
      break;
    }
  }
  for (int k = 0; k < p.optimization_passes; ++k) {
    const Operation_counts before = ctx.counts();
    double worst, mean;
    quality_summary(ctx, worst, mean);
    ctx.acceptance().relative = 1.0;
    ctx.acceptance().absolute = worst;
    // A last chance for short and long edges without hurting the worst tet.
    collect_edges(ctx, edges, unit_share);
    collapse_short_edges(ctx, cavity, edges);
    collect_edges(ctx, edges, unit_share);
    if (report.stopped.empty()) split_long_edges(ctx, cavity, edges);
    swap_bad_tets(ctx, cavity, p.swap_quality, p.boundary_swaps);
    smooth_vertices(ctx, p.smoothing_sweeps);
    project_boundary_vertices(ctx);  // what the pass's splits left off the geometry
    finish_pass(pass + k + 1, true, before);
  }
  ctx.renumber(mesh.compact());
  report.total = ctx.counts();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (final_metrics) {
    final_metrics->assign(ctx.metrics().begin(), ctx.metrics().begin() + mesh.vertex_capacity());
  }
  if (vertex_fields) {
    *vertex_fields = std::move(ctx.vertex_fields());
    for (Vertex_field& f : *vertex_fields) f.values.resize(mesh.vertex_capacity() * std::size_t(f.components), 0.0);
  }
  return report;
}

}  // namespace internal

/// Adapts `mesh` in place to `field`. `final_metrics`, when given, receives
/// the metric at every vertex of the result (in the mesh's final numbering).
/// `vertex_fields`, when given, holds fields at the vertices of the input
/// (solutions): they ride along, linearly interpolated at new and moved
/// vertices, and hold the values at the vertices of the result on return.
template <Remeshable_mesh_3 Mesh, Metric_field_3 Field>
Adapt_report adapt(Mesh& mesh, const Field& field, const Adapt_parameters& p = {}, const Adapt_callbacks& cb = {},
                   std::vector<Metric_3>* final_metrics = nullptr, std::vector<Vertex_field>* vertex_fields = nullptr) {
  if (p.max_passes < 0 || p.optimization_passes < 0) throw Error("adapt: pass counts must be >= 0");
  if (p.relative_tolerance < 1.0)
    throw Error("adapt: relative quality tolerance must be >= 1, got " + std::to_string(p.relative_tolerance));
  if (p.absolute_tolerance < 0.0 || p.absolute_tolerance >= 1.0)
    throw Error("adapt: absolute quality tolerance must be in [0, 1), got " + std::to_string(p.absolute_tolerance));
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Error("adapt: sizes must satisfy 0 <= hmin <= hmax, got hmin = " + std::to_string(p.hmin) +
                ", hmax = " + std::to_string(p.hmax));
  const auto start = std::chrono::steady_clock::now();
  Adapt_report report;
  Bounded_metric_field<Field> bounded(field, p.hmin, p.hmax, p.max_anisotropy);
  if (p.hgrad > 1.0) {
    // Grade the vertex metrics, then carry them as a discrete field.
    std::vector<Metric_3> metrics(mesh.vertex_capacity());
    std::vector<Vector_3> points(mesh.vertex_capacity(), Vector_3::Zero());
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) metrics[v] = bounded.vertex_metric(v, mesh.point(v)), points[v] = mesh.point(v);
    std::vector<std::array<Index, 4>> tets;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t)) tets.push_back(mesh.tet_vertices(t));
    report.gradation_sweeps =
        gradate(metrics, points, unique_edges(tets), {.beta = p.hgrad, .law = p.gradation_law});
    Vertex_metric_field graded(std::move(metrics));
    return internal::run_passes(mesh, graded, p, cb, start, std::move(report), final_metrics, vertex_fields);
  }
  return internal::run_passes(mesh, bounded, p, cb, start, std::move(report), final_metrics, vertex_fields);
}

/// Any other argument types: a compile error whose first line names the
/// concept that is not modelled (the compiler's notes then say which
/// requirement fails), instead of "no matching function for call to adapt".
template <class Mesh, class Field>
  requires(!Remeshable_mesh_3<Mesh> || !Metric_field_3<Field>)
Adapt_report adapt(Mesh&, const Field&, const Adapt_parameters& = {}, const Adapt_callbacks& = {},
                   std::vector<Metric_3>* = nullptr, std::vector<Vertex_field>* = nullptr) {
  static_assert(Remeshable_mesh_3<Mesh>,
                "adapt(): the mesh type does not model the concept Remeshable_mesh_3 (concepts.h, doc/concepts.md)");
  static_assert(Metric_field_3<Field>,
                "adapt(): the field type does not model the concept Metric_field_3 (concepts.h, doc/concepts.md)");
  return {};
}

}  // namespace Anisotropic_remeshing_3

#endif
