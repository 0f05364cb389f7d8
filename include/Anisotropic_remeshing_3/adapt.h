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
//
// Work lists (Change_clock): each phase revisits only the edges, tets and
// vertices whose neighbourhood changed since it last ran; the size passes end
// when splits and collapses touch fewer than convergence_ratio × vertices,
// the optimisation passes when they gain nothing measurable. The relaxation
// q_r of the first pass follows how far the input is from unit
// (adaptive_relaxation): re-adapting an adapted mesh is nearly free.
#ifndef ANISOTROPIC_REMESHING_3_ADAPT_H
#define ANISOTROPIC_REMESHING_3_ADAPT_H

#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt_parameters.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/bounded_metric_field.h>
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
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3 {

// Adapt_parameters, the reports and Adapt_result: adapt_parameters.h;
// Bounded_metric_field: metric_fields/bounded_metric_field.h.

namespace internal {

struct Edge_work {
  double length;
  Index a, b;
  Index tet;  // a tet that held the edge when it was listed
};

/// Scratch of collect_edges(): the tets around each vertex (compressed rows)
/// and a mark per vertex; kept between calls so they are not reallocated.
struct Edge_scratch {
  std::vector<Index> offsets, tets, mark;
};

/// Every edge once with its eq. 1 length and a tet holding it (a hint for the
/// shell walk), in increasing order of its first then second vertex; and the
/// share of unit edges. Linear in the mesh size: the tets around each vertex
/// by a counting pass, then each vertex's neighbours of higher index, marked
/// once (no sort of the 6 T edge keys).
template <class Context>
void collect_edges(Context& ctx, std::vector<Edge_work>& out, double& unit_share, Edge_scratch& scratch) {
  auto& mesh = ctx.mesh();
  const std::size_t nv = mesh.vertex_capacity(), nt = mesh.tet_capacity();
  auto& offsets = scratch.offsets;
  auto& around = scratch.tets;
  auto& mark = scratch.mark;
  offsets.assign(nv + 1, 0);
  for (Index t = 0; t < nt; ++t)
    if (mesh.is_tet_alive(t))
      for (Index v : mesh.tet_vertices(t)) ++offsets[v + 1];
  for (std::size_t v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  around.resize(offsets[nv]);
  // Fill each row from its end, tets in decreasing order: every row ends up
  // in increasing tet order, and offsets[v + 1] at the start of row v.
  for (Index t = Index(nt); t-- > 0;)
    if (mesh.is_tet_alive(t))
      for (Index v : mesh.tet_vertices(t)) around[--offsets[v + 1]] = t;
  for (std::size_t v = 0; v < nv; ++v) offsets[v] = offsets[v + 1];  // row v: [offsets[v], offsets[v + 1])
  offsets[nv] = Index(around.size());
  out.clear();
  std::size_t unit = 0;
  mark.assign(nv, invalid_index);
  for (Index a = 0; a < nv; ++a) {
    for (Index k = offsets[a]; k < offsets[a + 1]; ++k) {
      const Index t = around[k];
      for (Index b : mesh.tet_vertices(t)) {
        if (b <= a || mark[b] == a) continue;
        mark[b] = a;
        const double l = ctx.edge_length(a, b);
        if (l >= unit_length_min && l <= unit_length_max) ++unit;
        out.push_back({l, a, b, t});
      }
    }
  }
  unit_share = out.empty() ? 0.0 : double(unit) / double(out.size());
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

/// Work lists by time stamps: every vertex carries the time its ball last
/// changed (a tet through it created, or a vertex of its ball moved); each
/// phase remembers when it last started, and revisits only the edges, tets
/// and vertices with a vertex changed since then. An unchanged neighbourhood
/// under rules that only get stricter (q_r decreasing, q_a rising) would give
/// the same refusal again, so nothing is lost; a pass with no changed vertex
/// has no work. One object per adapt() call (no hidden global state).
class Change_clock {
 public:
  enum Phase { collapse, split, swap, smooth, hausd, phases };
  void reset(std::size_t vertices) {
    changed_.assign(vertices, 0);
    rebuilt_.assign(vertices, 0);
    now_ = 1;
    last_.fill(0);
  }
  /// Starts a phase; returns the time since which its items are revisited.
  std::uint32_t start(Phase p) {
    const std::uint32_t since = last_[p];
    last_[p] = ++now_;
    return since;
  }
  bool changed_since(Index v, std::uint32_t since) const { return v >= changed_.size() || changed_[v] >= since; }
  /// Changed by a split, collapse or swap (not only by moves) since `since`.
  bool rebuilt_since(Index v, std::uint32_t since) const { return v >= rebuilt_.size() || rebuilt_[v] >= since; }
  void touch(Index v, bool rebuilt) {
    if (v >= changed_.size()) {
      const std::size_t n = std::max<std::size_t>(v + 1, changed_.size() * 3 / 2 + 16);
      changed_.resize(n, 0), rebuilt_.resize(n, 0);  // slots not yet used; v is stamped below
    }
    changed_[v] = now_;
    if (rebuilt) rebuilt_[v] = now_;
  }
  /// The vertices of these tets: rebuilt (new tets) or only reshaped (a move).
  template <class Mesh>
  void touch_tets(const Mesh& mesh, std::span<const Index> tets, bool rebuilt = true) {
    for (Index t : tets)
      for (Index v : mesh.tet_vertices(t)) touch(v, rebuilt);
  }
  /// After Mesh::compact(): the stamps follow their vertices.
  void renumber(const std::vector<Index>& old_to_new) {
    for (auto* stamps : {&changed_, &rebuilt_}) {
      std::vector<std::uint32_t> c(stamps->size(), 0);
      for (Index v = 0; v < old_to_new.size(); ++v)
        if (old_to_new[v] != invalid_index && v < stamps->size()) {
          if (old_to_new[v] >= c.size()) c.resize(old_to_new[v] + 1, 0);
          c[old_to_new[v]] = (*stamps)[v];
        }
      *stamps = std::move(c);
    }
  }
  /// Vertices changed since `since`, among the first n.
  std::size_t count_changed(std::size_t n, std::uint32_t since) const {
    std::size_t k = 0;
    for (Index v = 0; v < n; ++v) k += changed_since(v, since);
    return k;
  }

 private:
  std::vector<std::uint32_t> changed_, rebuilt_;
  std::array<std::uint32_t, phases> last_{};
  std::uint32_t now_ = 1;
};

/// Options of the size phases, from Adapt_parameters.
struct Size_options {
  double collapse_max_length = 1.6;
  double split_min_length = 0.0;
  double far_length = 1e300;
};

template <class Context>
std::size_t collapse_short_edges(Context& ctx, Cavity& cavity, std::vector<Edge_work>& edges, Change_clock& clock,
                                 const Size_options& o = {}) {
  const std::uint32_t since = clock.start(Change_clock::collapse);
  std::vector<Edge_work> work;
  for (const Edge_work& e : edges)
    if (e.length < unit_length_min && (clock.changed_since(e.a, since) || clock.changed_since(e.b, since)))
      work.push_back(e);
  std::sort(work.begin(), work.end(), [](const Edge_work& x, const Edge_work& y) { return x.length < y.length; });
  auto& mesh = ctx.mesh();
  std::size_t done = 0;
  const Collapse_options opt{.max_new_length = o.collapse_max_length};
  for (const Edge_work& e : work) {
    if (!mesh.is_vertex_alive(e.a) || !mesh.is_vertex_alive(e.b)) continue;
    // Re-check: the edge may have changed since it was listed.
    if (ctx.edge_length(e.a, e.b) >= unit_length_min) continue;
    // Remove the vertex of lower rank first; both directions are tried.
    Index a = e.a, b = e.b;
    if (int(mesh.vertex_class(a)) > int(mesh.vertex_class(b))) std::swap(a, b);
    if (collapse_edge(ctx, cavity, a, b, opt) || collapse_edge(ctx, cavity, b, a, opt)) {
      clock.touch_tets(mesh, cavity.created());
      ++done;
    }
  }
  return done;
}

template <class Context>
std::size_t split_long_edges(Context& ctx, Cavity& cavity, std::vector<Edge_work>& edges, Change_clock& clock,
                             const Size_options& o = {}) {
  const std::uint32_t since = clock.start(Change_clock::split);
  auto& mesh = ctx.mesh();
  std::vector<Edge_work> work;
  for (const Edge_work& e : edges)
    if (e.length > unit_length_max && (clock.changed_since(e.a, since) || clock.changed_since(e.b, since)))
      work.push_back(e);
  // The geometric check (Adapt_parameters::hausd): boundary edges changed
  // since it last ran whose midpoint is too far from the geometry, split too.
  if (ctx.hausd() > 0.0 && ctx.geometry() && !ctx.keep_boundary()) {
    const std::uint32_t since_h = clock.start(Change_clock::hausd);
    for (const Edge_work& e : edges) {
      if (e.length > unit_length_max || mesh.vertex_class(e.a) == Vertex_class::interior ||
          mesh.vertex_class(e.b) == Vertex_class::interior)
        continue;
      if (!clock.changed_since(e.a, since_h) && !clock.changed_since(e.b, since_h)) continue;
      if (!mesh.is_vertex_alive(e.a) || !mesh.is_vertex_alive(e.b)) continue;
      // Ends on the surface: the midpoint is within half the chord of it.
      if (!((mesh.point(e.a) - mesh.point(e.b)).norm() > 2.0 * ctx.hausd())) continue;
      mesh.shell(e.a, e.b, ctx.shell, e.tet);
      if (ctx.shell.empty()) continue;
      if (surface_edge_deviation(ctx, e.a, e.b) > ctx.hausd()) work.push_back(e);
    }
    // Boundary triangles whose centroid is too far: their longest edge.
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const int patch = mesh.face_patch(t, i);
        if (patch == no_patch) continue;
        const auto& f = tet_face_vertices[i];
        const Index u[3] = {tv[f[0]], tv[f[1]], tv[f[2]]};
        if (!clock.changed_since(u[0], since_h) && !clock.changed_since(u[1], since_h) &&
            !clock.changed_since(u[2], since_h))
          continue;
        int longest = 0;
        double l2 = 0.0;
        for (int k = 0; k < 3; ++k)
          if (const double d = (mesh.point(u[k]) - mesh.point(u[(k + 1) % 3])).squaredNorm(); d > l2) l2 = d, longest = k;
        if (!(l2 > 4.0 * ctx.hausd() * ctx.hausd())) continue;
        const Vector_3 c = (mesh.point(u[0]) + mesh.point(u[1]) + mesh.point(u[2])) / 3.0;
        if (chord_deviation(ctx, patch, c, c) <= ctx.hausd()) continue;
        const Index a = u[longest], b = u[(longest + 1) % 3];
        const double l = ctx.edge_length(a, b);
        if (l <= unit_length_max) work.push_back({l, std::min(a, b), std::max(a, b), t});
      }
    }
  }
  std::sort(work.begin(), work.end(), [](const Edge_work& x, const Edge_work& y) { return x.length > y.length; });
  std::size_t done = 0;
  for (const Edge_work& e : work) {
    if (!mesh.is_vertex_alive(e.a) || !mesh.is_vertex_alive(e.b)) continue;
    const Split_options opt{.min_new_length = e.length > o.far_length ? 0.0 : o.split_min_length};
    const Index v = split_edge(ctx, cavity, e.a, e.b, e.tet, opt);
    if (v != invalid_index) {
      clock.touch_tets(mesh, cavity.created());
      ++done;
    }
  }
  return done;
}

template <class Context>
void swap_bad_tets(Context& ctx, Cavity& cavity, double threshold, Change_clock& clock, bool boundary_swaps = true) {
  const std::uint32_t since = clock.start(Change_clock::swap);
  auto& mesh = ctx.mesh();
  std::vector<std::pair<double, Index>> bad;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const auto tv = mesh.tet_vertices(t);
      if (!clock.changed_since(tv[0], since) && !clock.changed_since(tv[1], since) &&
          !clock.changed_since(tv[2], since) && !clock.changed_since(tv[3], since))
        continue;
      const double q = ctx.tet_quality(t);
      if (q < threshold) bad.push_back({q, t});
    }
  std::sort(bad.begin(), bad.end());
  auto touched = [&] { clock.touch_tets(mesh, cavity.created()); return true; };
  for (const auto& [q0, t] : bad) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    if (ctx.tet_quality(t) >= threshold) continue;
    bool done = false;
    for (const auto& ev : tet_edge_vertices) {
      if (remove_edge(ctx, cavity, tv[ev[0]], tv[ev[1]], t)) {
        done = touched();
        break;
      }
    }
    if (done || !mesh.is_tet_alive(t)) continue;
    for (int i = 0; i < 4 && !done; ++i)
      if (swap_face(ctx, cavity, t, i)) done = touched();
    if (done || !mesh.is_tet_alive(t) || !boundary_swaps) continue;
    // Edges of the boundary: the tets of a curved patch often have two faces
    // or three vertices on it, which only a swap of the surface edge mends.
    for (const auto& ev : tet_edge_vertices)
      if (mesh.vertex_class(tv[ev[0]]) != Vertex_class::interior &&
          mesh.vertex_class(tv[ev[1]]) != Vertex_class::interior &&
          swap_boundary_edge(ctx, cavity, tv[ev[0]], tv[ev[1]], t)) {
        touched();
        break;
      }
  }
}

/// A move changes the shape of every tet of the ball: all their vertices are touched.
template <class Context>
void touch_ball(Context& ctx, Change_clock& clock) {
  clock.touch_tets(ctx.mesh(), std::span<const Index>(ctx.ball), false);
}

/// Smoothing sweeps over the vertices changed since the last sweep: all of
/// them when a split, collapse or swap rebuilt their ball, only those whose
/// ball holds a tet below `poor` when the change was a neighbour's move (so
/// moves do not ripple on through a mesh that is good already).
template <class Context>
void smooth_vertices(Context& ctx, int sweeps, Change_clock& clock, double poor = 1.0, double min_gain = 0.0) {
  auto& mesh = ctx.mesh();
  for (int s = 0; s < sweeps; ++s) {
    const std::uint32_t since = clock.start(Change_clock::smooth);
    for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
      if (!mesh.is_vertex_alive(v) || !clock.changed_since(v, since)) continue;
      const Smooth_options opt{
          .only_below = clock.rebuilt_since(v, since) ? std::numeric_limits<double>::infinity() : poor,
          .min_gain = min_gain};
      if (smooth_vertex(ctx, v, opt)) touch_ball(ctx, clock);
    }
  }
}

/// The end game: the tets below `threshold`, worst first, each given edge
/// removals and face swaps, then the optimisation-based smoothing of its
/// vertices (optimize_vertex), with q_a at the mesh's worst quality so
/// nothing gets worse; rounds until the worst quality gains less than
/// 1e-4. The worst tets of an adapted mesh are few and often stuck for
/// the passes' operators (the target of a Laplacian-like move is not where
/// the worst tet gets better): this makes the worst quality a result of
/// the end game rather than of where the last size pass left it.
template <class Context>
void polish_worst_tets(Context& ctx, Cavity& cavity, Change_clock& clock, double threshold, int rounds) {
  auto& mesh = ctx.mesh();
  std::vector<std::pair<double, Index>> bad;
  auto worst_quality = [&] {
    double w, mean;
    quality_summary(ctx, w, mean);
    return w;
  };
  double worst = worst_quality();
  for (int r = 0; r < rounds; ++r) {
    ctx.acceptance().relative = 1.0;
    ctx.acceptance().absolute = worst;
    bad.clear();
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t))
        if (const double q = ctx.tet_quality(t); q < threshold) bad.push_back({q, t});
    if (bad.empty()) return;
    std::sort(bad.begin(), bad.end());
    for (const auto& [q0, t] : bad) {
      if (!mesh.is_tet_alive(t) || ctx.tet_quality(t) >= threshold) continue;
      const auto tv = mesh.tet_vertices(t);
      bool done = false;
      for (const auto& ev : tet_edge_vertices)
        if (remove_edge(ctx, cavity, tv[ev[0]], tv[ev[1]], t)) {
          done = true;
          break;
        }
      for (int i = 0; i < 4 && !done && mesh.is_tet_alive(t); ++i) done = swap_face(ctx, cavity, t, i);
      if (done) {
        clock.touch_tets(mesh, cavity.created());
        continue;
      }
      for (Index v : tv)
        if (optimize_vertex(ctx, v) > 0) touch_ball(ctx, clock);
    }
    const double after = worst_quality();
    const bool gained = after > worst + 1e-4;
    worst = std::max(worst, after);
    if (!gained) return;
  }
}

/// Moves boundary vertices that are off their patch's true geometry onto it
/// (ridge vertices onto the intersection of their two patches), when every
/// tet of the ball stays positive; otherwise as far as half or a quarter of
/// the way, counted as refused. Corners stay.
template <class Context>
void project_boundary_vertices(Context& ctx, Change_clock* clock = nullptr) {
  auto& mesh = ctx.mesh();
  const Boundary_projector* g = ctx.geometry();
  if (!g || ctx.keep_boundary()) return;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    if (!mesh.is_vertex_alive(v)) continue;
    const Vertex_class cls = mesh.vertex_class(v);
    if (cls != Vertex_class::surface && cls != Vertex_class::ridge) continue;
    if (ctx.frozen(v)) continue;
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
      if (!move_keeps_ball_valid(ctx, v, p)) continue;  // smooth_vertex.h: the one trial move
      mesh.set_point(v, p);
      if (clock) touch_ball(ctx, *clock);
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

/// Accumulates wall time into a Phase_times member when profiling.
class Phase_timer {
 public:
  Phase_timer(bool on, double& into) : on_(on), into_(into) {
    if (on_) t0_ = std::chrono::steady_clock::now();
  }
  ~Phase_timer() {
    if (on_) into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  Phase_timer(const Phase_timer&) = delete;
  Phase_timer& operator=(const Phase_timer&) = delete;

 private:
  bool on_;
  double& into_;
  std::chrono::steady_clock::time_point t0_;
};

/// q_r of the first size pass: the full relative_tolerance for a mesh far from
/// unit, about 1 for a mesh already near unit (Adapt_parameters::adaptive_relaxation).
inline double first_relaxation(const Adapt_parameters& p, double unit_share) {
  if (!p.adaptive_relaxation) return p.relative_tolerance;
  const double span = p.near_unit_share - p.far_unit_share;
  const double t = span > 0.0 ? std::clamp((p.near_unit_share - unit_share) / span, 0.0, 1.0)
                              : (unit_share >= p.near_unit_share ? 0.0 : 1.0);
  return std::pow(p.relative_tolerance, t);
}

template <class Mesh, class Field>
Adapt_result run_passes(Mesh& mesh, const Field& field, const Adapt_parameters& p,
                        std::chrono::steady_clock::time_point start, Adapt_result report,
                        Metric_field_timer* field_timer = nullptr) {
  const bool prof = p.profile;
  Phase_times& times = report.phases;
  report.profiled = prof;
  std::optional<Remeshing_context<Mesh, Field>> context;
  {
    Phase_timer timer(prof, times.metric);
    context.emplace(mesh, field);
  }
  auto& ctx = *context;
  if (!p.vertex_fields.empty()) {
    for (const Vertex_field& f : p.vertex_fields)
      if (f.components < 1 || f.values.size() < mesh.vertex_capacity() * std::size_t(f.components))
        throw Error("adapt: a vertex field needs " + std::to_string(f.components) + " value(s) per vertex for " +
                    std::to_string(mesh.vertex_capacity()) + " vertices, got " + std::to_string(f.values.size()));
    ctx.vertex_fields().assign(p.vertex_fields.begin(), p.vertex_fields.end());  // the one copy of the inputs
  }
  ctx.set_visitor(p.visitor);
  ctx.set_geometry(p.geometry);
  ctx.set_initial_surface(p.initial_surface);
  ctx.set_keep_boundary(p.keep_boundary);
  ctx.set_hausd(p.hausd);
  if (!std::is_sorted(p.frozen_patches.begin(), p.frozen_patches.end()))
    throw Error("adapt: frozen_patches must be sorted");
  ctx.freeze_patches(p.frozen_patches);
  Change_clock clock;
  clock.reset(mesh.vertex_capacity());
  {
    Phase_timer timer(prof, times.projection);
    project_boundary_vertices(ctx, &clock);
  }
  Cavity cavity;
  std::vector<Edge_work> edges;
  Edge_scratch edge_scratch;
  double unit_share = 0.0;
  auto list_edges = [&] {
    Phase_timer timer(prof, times.report);
    collect_edges(ctx, edges, unit_share, edge_scratch);
  };
  auto finish_pass = [&](int pass, bool optimization, const Operation_counts& before) {
    Pass_report r;
    r.pass = pass;
    r.optimization = optimization;
    r.counts = ctx.counts();
    r.counts -= before;
    r.vertices = mesh.number_of_vertices(), r.tets = mesh.number_of_tets();
    list_edges();
    r.unit_share = unit_share;
    {
      Phase_timer timer(prof, times.report);
      quality_summary(ctx, r.worst_quality, r.mean_quality);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.passes.push_back(r);
    if (p.on_pass) p.on_pass(r);
    if (p.validate_each_pass && p.validator) {
      Phase_timer timer(prof, times.validity);
      p.validator(pass);
    }
    return r;
  };
  auto renumber = [&] {
    Phase_timer timer(prof, times.renumber);
    const std::vector<Index> map = mesh.compact();
    ctx.renumber(map);
    clock.renumber(map);
  };

  list_edges();
  const double q_r0 = first_relaxation(p, unit_share);
  report.first_relaxation = p.max_passes > 1 ? q_r0 : 1.0;
  double min_gain = p.adaptive_relaxation && unit_share >= p.near_unit_share
                              ? std::max(p.smooth_min_gain, p.near_unit_smooth_min_gain)
                              : p.smooth_min_gain;
  const Size_options size{.collapse_max_length = p.collapse_max_length,
                          .split_min_length = p.split_min_length,
                          .far_length = p.far_length};
  int pass = 0;
  for (; pass < p.max_passes; ++pass) {
    const Operation_counts before = ctx.counts();
    ctx.acceptance().relative = Quality_acceptance::relaxation_schedule(q_r0, pass, p.max_passes);
    ctx.acceptance().absolute = p.absolute_tolerance;
    {
      Phase_timer timer(prof, times.collapse);
      collapse_short_edges(ctx, cavity, edges, clock, size);
    }
    list_edges();
    {
      Phase_timer timer(prof, times.split);
      split_long_edges(ctx, cavity, edges, clock, size);
    }
    {
      Phase_timer timer(prof, times.swap);
      swap_bad_tets(ctx, cavity, p.swap_quality, clock, p.boundary_swaps);
    }
    {
      Phase_timer timer(prof, times.smooth);
      smooth_vertices(ctx, p.smoothing_sweeps, clock, p.smooth_poor_quality, min_gain);
    }
    {
      Phase_timer timer(prof, times.swap);
      swap_bad_tets(ctx, cavity, p.swap_quality, clock, p.boundary_swaps);
    }
    {
      Phase_timer timer(prof, times.projection);
      project_boundary_vertices(ctx, &clock);
    }
    // Renumber along the space-filling curve now and then: locality of memory.
    if ((pass % 4) == 3) renumber();
    const Pass_report r = finish_pass(pass + 1, false, before);
    // Settled: a size pass that changed at most settled_ratio × vertices. From
    // then on a move must gain what a near-unit input's must: on a settled
    // mesh the moves of smaller gains only undo each other's.
    if (p.adaptive_relaxation && double(r.counts.splits + r.counts.collapses) <= p.settled_ratio * double(r.vertices))
      min_gain = std::max(min_gain, p.near_unit_smooth_min_gain);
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
    // The worst quality and the edge list of the last pass's report (the mesh
    // has not changed since).
    double worst = report.passes.empty() ? 0.0 : report.passes.back().worst_quality;
    const double worst_before = worst;
    const double mean_before = report.passes.empty() ? 0.0 : report.passes.back().mean_quality;
    if (report.passes.empty()) {
      double mean;
      Phase_timer timer(prof, times.report);
      quality_summary(ctx, worst, mean);
    }
    ctx.acceptance().relative = 1.0;
    ctx.acceptance().absolute = worst;
    // A last chance for short and long edges without hurting the worst tet.
    {
      Phase_timer timer(prof, times.collapse);
      collapse_short_edges(ctx, cavity, edges, clock, size);
    }
    list_edges();
    if (report.stopped.empty()) {  // the growth guard stopped the run: no more splits
      Phase_timer timer(prof, times.split);
      split_long_edges(ctx, cavity, edges, clock, size);
    }
    {
      Phase_timer timer(prof, times.swap);
      swap_bad_tets(ctx, cavity, p.swap_quality, clock, p.boundary_swaps);
    }
    {
      Phase_timer timer(prof, times.smooth);
      smooth_vertices(ctx, p.smoothing_sweeps, clock, p.smooth_poor_quality, min_gain);
    }
    {
      Phase_timer timer(prof, times.projection);
      project_boundary_vertices(ctx, &clock);  // what the pass's splits left off the geometry
    }
    const Pass_report r = finish_pass(pass + k + 1, true, before);
    // Little done (nothing: the next pass would find no changed vertex), or
    // no measurable gain: the moves left only polish what is already there.
    const Operation_counts& c = r.counts;
    if (double(c.splits + c.collapses + c.swaps() + c.moves) <= p.convergence_ratio * double(r.vertices)) break;
    if (c.splits + c.collapses == 0 && r.worst_quality <= worst_before + p.optimization_gain &&
        r.mean_quality <= mean_before + 0.1 * p.optimization_gain)
      break;
  }
  // Also with frozen patches (the partitioned driver's parts, the frozen
  // layers): frozen vertices do not move, and the ridges a part's collapses
  // make between cut vertices survive the merge (partition.h, merge_parts).
  if (p.polish_rounds > 0) {
    const Operation_counts before = ctx.counts();
    {
      Phase_timer timer(prof, times.smooth);
      polish_worst_tets(ctx, cavity, clock, p.polish_quality, p.polish_rounds);
    }
    finish_pass(report.passes.empty() ? 1 : report.passes.back().pass + 1, true, before);
  }
  renumber();
  report.total = ctx.counts();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (field_timer) {
    times.metric += field_timer->seconds;
    report.metric_evaluations = field_timer->calls;
  }
  if (p.keep_metrics) report.metrics.assign(ctx.metrics().begin(), ctx.metrics().begin() + mesh.vertex_capacity());
  if (!p.vertex_fields.empty()) {
    report.vertex_fields = std::move(ctx.vertex_fields());
    for (Vertex_field& f : report.vertex_fields) f.values.resize(mesh.vertex_capacity() * std::size_t(f.components), 0.0);
  }
  return report;
}

}  // namespace internal

/// Adapts `mesh` in place to `field`: the one entry point. Every optional
/// input is in `p` (Adapt_parameters: the numbers, the progress and validity
/// callbacks, the solution fields at the input's vertices, the visitor); the
/// result is the report and the outputs `p` asks for (Adapt_result: the
/// metric at every vertex of the result with p.keep_metrics, the solution
/// fields at its vertices), in the mesh's final numbering.
template <Remeshable_mesh_3 Mesh, Metric_field_3 Field>
Adapt_result adapt(Mesh& mesh, const Field& field, const Adapt_parameters& p = {}) {
  if (p.max_passes < 0 || p.optimization_passes < 0) throw Error("adapt: pass counts must be >= 0");
  if (!(p.hausd >= 0.0)) throw Error("adapt: hausd must be >= 0, got " + std::to_string(p.hausd));
  if (p.relative_tolerance < 1.0)
    throw Error("adapt: relative quality tolerance must be >= 1, got " + std::to_string(p.relative_tolerance));
  if (p.absolute_tolerance < 0.0 || p.absolute_tolerance >= 1.0)
    throw Error("adapt: absolute quality tolerance must be in [0, 1), got " + std::to_string(p.absolute_tolerance));
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Error("adapt: sizes must satisfy 0 <= hmin <= hmax, got hmin = " + std::to_string(p.hmin) +
                ", hmax = " + std::to_string(p.hmax));
  if constexpr (!std::is_same_v<Mesh, Tet_mesh_3>)
    if (p.threads > 1 && p.parts != 1)
      throw Error("adapt: this mesh backend (e.g. the CGAL Triangulation_3 adapter) adapts on one thread, threads = " +
                  std::to_string(p.threads) + " asks for more: only Tet_mesh_3 is adapted by parts on threads "
                  "(parallel/partitioned_adapt.h); give threads = 1 (or 0)");
  const auto start = std::chrono::steady_clock::now();
  Adapt_result report;
  Metric_field_timer field_timer;
  Metric_field_timer* timer = p.profile ? &field_timer : nullptr;
  Bounded_metric_field bounded{Metric_field_ref(field), p.hmin, p.hmax, p.max_anisotropy, timer};
  if (p.hgrad > 1.0) {
    // Grade the vertex metrics, then carry them as a discrete field.
    std::vector<Metric_3> metrics(mesh.vertex_capacity());
    std::vector<Vector_3> points(mesh.vertex_capacity(), Vector_3::Zero());
    {
      internal::Phase_timer t(p.profile, report.phases.metric);
      for (Index v = 0; v < mesh.vertex_capacity(); ++v)
        if (mesh.is_vertex_alive(v)) metrics[v] = metric_at_vertex(bounded, v, mesh.point(v)), points[v] = mesh.point(v);
    }
    {
      internal::Phase_timer t(p.profile, report.phases.gradation);
      std::vector<std::array<Index, 4>> tets;
      for (Index t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.is_tet_alive(t)) tets.push_back(mesh.tet_vertices(t));
      report.gradation_sweeps =
          gradate(metrics, points, unique_edges(tets), {.beta = p.hgrad, .law = p.gradation_law});
    }
    Vertex_metric_field graded(std::move(metrics));
    if constexpr (Rewrapping_metric_field_3<Field, Vertex_metric_field>) {  // local parameters: clamped again after gradation
      const auto local = field.with_field(graded);
      Bounded_metric_field timed{Metric_field_ref(local), 0.0, std::numeric_limits<double>::infinity(), 0.0, timer};
      return internal::run_passes(mesh, timed, p, start, std::move(report), timer);
    }
    // Unbounded (the graded metrics are bounded already); the wrapper only times.
    Bounded_metric_field timed{Metric_field_ref(graded), 0.0, std::numeric_limits<double>::infinity(), 0.0, timer};
    return internal::run_passes(mesh, timed, p, start, std::move(report), timer);
  }
  return internal::run_passes(mesh, bounded, p, start, std::move(report), timer);
}

/// Any other argument types: a compile error whose first line names the
/// concept that is not modelled (the compiler's notes then say which
/// requirement fails), instead of "no matching function for call to adapt".
template <class Mesh, class Field>
  requires(!Remeshable_mesh_3<Mesh> || !Metric_field_3<Field>)
Adapt_result adapt(Mesh&, const Field&, const Adapt_parameters& = {}) {
  static_assert(Remeshable_mesh_3<Mesh>,
                "adapt(): the mesh type does not model the concept Remeshable_mesh_3 (concepts.h, doc/concepts.md)");
  static_assert(Metric_field_3<Field>,
                "adapt(): the field type does not model the concept Metric_field_3 (concepts.h, doc/concepts.md)");
  return {};
}

}  // namespace Anisotropic_remeshing_3

#endif
