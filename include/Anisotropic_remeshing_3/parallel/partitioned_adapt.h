// Anisotropic_remeshing_3 — the partitioned driver: adapt a Tet_mesh_3 part
// by part, the parts on threads (TBB tasks; std::thread without TBB).
//
//   auto report = adapt_partitioned(mesh, field, {.threads = 0});  // 0: all cores
//
// Rounds (doc/parallel.md):
//   1. K parts balanced by the predicted output (tet volume × √det M):
//      slabs across the longest axis for K = 2, recursive coordinate
//      bisection for K > 2 (first_partition()); K from the mesh and metric
//      size only (never from the thread count), a forced K lowered when the
//      input is too coarse for parts that thick (min_forced_part_tets). The cut's edges longer than √2 in
//      the metric are split first (on the whole mesh), so the cut each part
//      keeps frozen is at the output's size, not the input's. Each part is a
//      mesh of its own whose cut faces are a frozen patch
//      (Adapt_parameters::frozen_patches); the serial engine adapts it
//      unchanged; the parts are merged.
//   2. bands: the tets holding a vertex of round 1's cut, grown by a few
//      layers of tets, as parts (every former cut face is inside one and its
//      vertices are free there), bands larger than band_piece_tets bisected
//      so one band runs on several threads; the rest of the mesh is kept as
//      it is. The bands are adapted with their own cuts frozen, and merged.
//   3. a bisection's cut crosses round 1's: the vertices frozen in both
//      rounds (a line) get a band of their own, adapted alone; then every
//      vertex has been free in some round and the driver stops.
// The parts and their order depend on the mesh only; each part is adapted by
// the serial engine on its own mesh with one field shared by the parts (fields
// keep no mutable state), so `threads` changes the time, never the mesh.
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_PARTITIONED_ADAPT_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_PARTITIONED_ADAPT_H

#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/operators/split_edge.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/intersection_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/parallel/partition.h>

#ifdef AR3_HAVE_TBB
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <numeric>
#include <thread>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Options of the partitioned driver beyond Adapt_parameters.
struct Partition_parameters {
  double tets_per_part = 40000.0;  ///< round 1: K = predicted output tets / this (at least 1, at most max_parts)
  int max_parts = 64;
  /// Round 1: a slab at least this many of the input's tets thick (mean tet
  /// size from the volume and the tet count): thinner slabs would leave
  /// their whole width near a cut, for round 2 to redo.
  double min_slab_tets = 8.0;
  /// A forced part count (Adapt_parameters::parts > 1) is lowered to what
  /// fits parts at least this many of the input's tets thick across each cut
  /// axis (resolution_parts(); 0: no bound). Measured: 4 forced slabs of
  /// cube-cylinder's 952-tet input (1.5 tets thick; the UGAWG linear metric
  /// wants 44 times more tets) made the refined cut most of the mesh and the
  /// parts could not repair it: round 1 left 51.8 % unit edges and worst
  /// quality 0.000, and the later cycles inherited it; on that cycle's
  /// serial output (42 024 tets) the same 4 parts gave 0.511 and 97.97 %.
  double min_forced_part_tets = 3.0;
  /// Layers of tets (through faces) around the balls of the last round's cut
  /// vertices (rounds >= 2). Measured on the test's 8-grid (2 parts): worst
  /// quality 0.41 with 2 layers, 0.57 with 4, 0.52 with 8; the rest of that
  /// mesh 0.52.
  int band_layers = 4;
  /// Rounds at most (1: the first only). The driver stops once no vertex has
  /// been frozen in every round so far: after round 2 when no band was
  /// bisected (the bands' cuts were free in round 1), after round 3 otherwise
  /// (its bands hold the vertices frozen in rounds 1 and 2).
  int max_rounds = 3;
  /// Round 2: bands of more tets than this are bisected (0: never), so one
  /// band runs on several threads; the vertices a bisection freezes again
  /// (frozen in round 1 too) are inside the bands of round 3.
  std::size_t band_piece_tets = 60000;
  /// Round 1: split the cut's edges longer than this (metric) before the
  /// parts are extracted (0: keep the input's cut).
  double cut_max_length = 1.4142135623730951;
};

namespace parallel_detail {

/// The field a part sees: the vertex metrics of its vertices (its own
/// numbering), the source field (bounded) at new points.
template <class Interpolator>
class Part_metric_field {
 public:
  Part_metric_field(const Interpolator& f, std::span<const Metric_3> metrics) : f_(f), metrics_(metrics) {}
  Metric_3 metric(const Vector_3&, Location_hint& hint) const {
    const Index v = hint.vertex;
    if (v == invalid_index) throw Error("partitioned adapt: a part's field is known at the part's vertices only");
    if (v >= metrics_.size()) throw Error("partitioned adapt: no metric for part vertex " + std::to_string(v + 1));
    return metrics_[v];
  }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const {
    return f_.interpolate(p, c, w);
  }

 private:
  const Interpolator& f_;
  std::span<const Metric_3> metrics_;
};

/// Adapts one part with the serial engine: its vertex metrics, `interpolator`
/// at new points, `pp` (part_parameters(): the cut frozen); the part's metrics
/// become its final ones. The same on threads and on MPI ranks.
template <class Interpolator>
void adapt_part_with(Mesh_part& part, const Interpolator& interpolator, const Adapt_parameters& pp, Adapt_report& r) {
  const Part_metric_field<Interpolator> pf(interpolator, part.metrics);
  Adapt_parameters pk = pp;
  pk.keep_metrics = true, pk.vertex_fields = part.fields;
  Adapt_result out = adapt(part.mesh, pf, pk);
  part.metrics = std::move(out.metrics);
  if (!part.fields.empty()) part.fields = std::move(out.vertex_fields);
  r = std::move(out);
}

/// A Boundary_projector behind a mutex (projections from several threads).
struct Serialized_projector {
  const Boundary_projector* g;
  std::mutex* m;
  bool has_patch(int patch) const {
    const std::lock_guard<std::mutex> lock(*m);
    return g->has_patch(patch);
  }
  Surface_projection project(int patch, const Vector_3& p) const {
    const std::lock_guard<std::mutex> lock(*m);
    return g->project(patch, p);
  }
  std::optional<Vector_3> project_ridge(int a, int b, const Vector_3& p) const {
    const std::lock_guard<std::mutex> lock(*m);
    return g->project_ridge(a, b, p);
  }
};

/// Runs work(i) for i in `order` on `threads` workers taking the next item
/// as they finish (largest first when `order` is sorted so); rethrows the
/// first exception after all workers stop.
template <class Work>
void run_parts(int threads, const std::vector<std::size_t>& order, Work&& work) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < order.size();) {
      try {
        work(order[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = order.size();
      }
    }
  };
  threads = std::max(1, std::min<int>(threads, int(order.size())));
  if (threads == 1) {
    worker();
  } else {
#ifdef AR3_HAVE_TBB
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(0, threads, [&](int) { worker(); }); });
#else
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
#endif
  }
  if (error) std::rethrow_exception(error);
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Predicted output tets of each tet: its volume in the metric (mean √det of its corners) over the unit tet's.
inline std::vector<double> predicted_tets(const Tet_mesh_3& mesh, std::span<const Metric_3> metrics) {
  std::vector<double> w(mesh.tet_capacity(), 0.0);
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto& tv = mesh.tet_vertices(t);
    const Vector_3 a = mesh.point(tv[0]);
    const double vol = std::abs((mesh.point(tv[1]) - a).dot((mesh.point(tv[2]) - a).cross(mesh.point(tv[3]) - a))) / 6.0;
    double s = 0.0;
    for (Index v : tv) s += std::sqrt(std::max(0.0, metrics[v].determinant()));
    w[t] = vol * 0.25 * s / 0.11785113019775792;
  }
  return w;
}

/// Splits the edges of the cut (the faces between tets of different parts)
/// longer than `max_length` in the metric, on the whole mesh before the parts
/// are extracted, so the cut each part keeps frozen is at the metric's size
/// and not the input's: a coarse frozen cut made the parts refine against it
/// (slivers of quality 0 beside it) and left its whole neighbourhood to the
/// next round. New tets keep the part of the tet they come from. Returns the splits.
template <class Interpolator>
std::size_t refine_cut(Tet_mesh_3& mesh, std::vector<int>& part_of_tet, std::vector<Metric_3>& metrics,
                       std::vector<Vertex_field>* fields, const Interpolator& f, double max_length, int sweeps,
                       const Boundary_projector* geometry, const Boundary_projector* initial_surface) {
  const Part_metric_field<Interpolator> pf(f, metrics);
  Remeshing_context<Tet_mesh_3, Part_metric_field<Interpolator>> ctx(mesh, pf);
  if (fields) ctx.vertex_fields() = std::move(*fields);
  ctx.set_geometry(geometry);
  ctx.set_initial_surface(initial_surface);
  ctx.acceptance().relative = 1e6;  // as the first size pass: the parts' free vertices repair what it leaves
  Cavity cavity;
  std::size_t splits = 0;
  std::vector<Index> shell, ball;
  std::vector<std::pair<std::uint64_t, int>> opposite;  // the shell's tets by their edge away from (a, b)
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    std::vector<std::pair<double, std::uint64_t>> edges;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto& tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const Index n = mesh.neighbor(t, i);
        if (n == invalid_index || n < t || part_of_tet[n] == part_of_tet[t]) continue;
        const auto& fv = tet_face_vertices[i];
        for (int e = 0; e < 3; ++e) {
          const Index a = tv[fv[e]], b = tv[fv[(e + 1) % 3]];
          const double l = ctx.edge_length(a, b);
          if (l > max_length) edges.push_back({-l, edge_key(a, b)});
        }
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::size_t done = 0;
    for (const auto& [l, key] : edges) {
      const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
      if (!mesh.is_vertex_alive(a) || !mesh.is_vertex_alive(b)) continue;
      mesh.shell(a, b, shell);
      if (shell.empty()) continue;
      opposite.clear();
      for (Index t : shell) {
        Index x = invalid_index, y = invalid_index;
        for (Index v : mesh.tet_vertices(t))
          if (v != a && v != b) (x == invalid_index ? x : y) = v;
        opposite.push_back({edge_key(x, y), part_of_tet[t]});
      }
      const Index m = split_edge(ctx, cavity, a, b);
      if (m == invalid_index) continue;
      ++done;
      part_of_tet.resize(mesh.tet_capacity(), -1);
      mesh.ball(m, ball);
      for (Index t : ball) {
        Index x = invalid_index, y = invalid_index;
        for (Index v : mesh.tet_vertices(t))
          if (v != m && v != a && v != b) (x == invalid_index ? x : y) = v;
        const std::uint64_t k = edge_key(x, y);
        for (const auto& [ok, part] : opposite)
          if (ok == k) part_of_tet[t] = part;
      }
    }
    splits += done;
    if (done == 0) break;
  }
  part_of_tet.resize(mesh.tet_capacity(), -1);
  metrics.assign(ctx.metrics().begin(), ctx.metrics().begin() + mesh.vertex_capacity());
  if (fields) {
    *fields = std::move(ctx.vertex_fields());
    for (Vertex_field& vf : *fields) vf.values.resize(mesh.vertex_capacity() * std::size_t(vf.components), 0.0);
  }
  return splits;
}

}  // namespace parallel_detail

/// The partition of round `round` >= 2 (threads and MPI alike): bands
/// around the vertices frozen in every round so far (`always_frozen`, their
/// positions, sorted), those vertices inside the bands and free there; in
/// round 2 the bands larger than q.band_piece_tets are bisected
/// (split_large_parts), whose cuts cross round 1's along lines: round 3's
/// bands hold them. The last part is the rest of the mesh, kept as it is.
/// Returns the part count.
inline int later_partition(const Tet_mesh_3& mesh, std::span<const std::array<double, 3>> always_frozen, int round,
                           const Partition_parameters& q, std::vector<int>& part_of_tet) {
  std::vector<std::uint8_t> seed(mesh.vertex_capacity(), 0);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v))
      seed[v] = std::binary_search(always_frozen.begin(), always_frozen.end(), partition_detail::key_of(mesh.point(v)));
  int parts = band_partition(mesh, std::span<const std::uint8_t>(seed), q.band_layers, part_of_tet);
  if (round == 2) parts = split_large_parts(mesh, part_of_tet, parts, parts - 1, q.band_piece_tets);
  return parts;
}

/// Threads for Adapt_parameters::threads (0: all cores).
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
#ifdef AR3_HAVE_TBB
  return std::max(1, tbb::this_task_arena::max_concurrency());
#else
  return std::max(1u, std::thread::hardware_concurrency());
#endif
}

/// The parameters a part is adapted with: the sizes already in its vertex
/// metrics (bounded and graded on the whole mesh), one part, its cut frozen.
inline Adapt_parameters part_parameters(const Adapt_parameters& p) {
  Adapt_parameters pp = p;
  pp.hgrad = 0.0, pp.hmin = 0.0, pp.hmax = std::numeric_limits<double>::infinity(), pp.max_anisotropy = 0.0;
  pp.parts = 1, pp.validate_each_pass = false;
  pp.on_pass = {}, pp.validator = {}, pp.vertex_fields = {}, pp.keep_metrics = true, pp.visitor = nullptr;
  pp.frozen_patches.push_back(part_interface_patch);
  std::sort(pp.frozen_patches.begin(), pp.frozen_patches.end());
  pp.frozen_patches.erase(std::unique(pp.frozen_patches.begin(), pp.frozen_patches.end()), pp.frozen_patches.end());
  return pp;
}

/// What adapts a round's parts in place of the threads: adapts parts[k] for
/// each k of `order` (largest first), setting reports[k] and seconds[k] (its
/// adapt() time). Empty: the threads (run_parts). The MPI driver
/// (parallel/mpi_adapt.h) sends the parts to ranks.
using Part_runner = std::function<void(std::vector<Mesh_part>& parts, const std::vector<std::size_t>& order,
                                       std::vector<Adapt_report>& reports, std::vector<double>& seconds)>;

/// The bounding box of a mesh's vertices and its mean tet size (the cube
/// root of 6 × volume / tets); `h` is 0 for a mesh without volume.
struct Mesh_extent {
  Vector_3 lo, hi;
  double h = 0.0;
};

/// The extent of `mesh` (partition_count, resolution_parts).
inline Mesh_extent mesh_extent(const Tet_mesh_3& mesh) {
  Mesh_extent e{Vector_3::Constant(1e300), Vector_3::Constant(-1e300), 0.0};
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v)) e.lo = e.lo.cwiseMin(mesh.point(v)), e.hi = e.hi.cwiseMax(mesh.point(v));
  double volume = 0.0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const auto& tv = mesh.tet_vertices(t);
      const Vector_3 a = mesh.point(tv[0]);
      volume += std::abs((mesh.point(tv[1]) - a).dot((mesh.point(tv[2]) - a).cross(mesh.point(tv[3]) - a))) / 6.0;
    }
  if (mesh.number_of_tets() > 0 && volume > 0.0) e.h = std::cbrt(6.0 * volume / double(mesh.number_of_tets()));
  return e;
}

/// The part count of round 1, from the mesh and the metric only.
inline int partition_count(const Tet_mesh_3& mesh, std::span<const double> predicted, const Partition_parameters& q) {
  double total = 0.0;
  for (double w : predicted) total += w;
  const double size = std::max(total, double(mesh.number_of_tets()));
  const int by_size = std::clamp(int(std::floor(size / q.tets_per_part)), 1, std::max(1, q.max_parts));
  // The slabs' axis: the longest of the bounding box; the input's mean tet size.
  const Mesh_extent e = mesh_extent(mesh);
  if (!(e.h > 0.0)) return 1;
  const Vector_3 &lo = e.lo, &hi = e.hi;
  const double h = e.h;
  const int by_resolution = std::max(1, int(std::floor((hi - lo).maxCoeff() / (q.min_slab_tets * h))));
  return std::min(by_size, by_resolution);
}

/// The most parts whose sides are at least `thickness` of the input's mean
/// tet size (from its volume and tet count) along each axis of its bounding
/// box: the product over the axes of floor(side / (thickness × size)), at
/// least 1 (any count when thickness <= 0). From the mesh only.
inline int resolution_parts(const Tet_mesh_3& mesh, double thickness) {
  if (!(thickness > 0.0)) return std::numeric_limits<int>::max();
  const Mesh_extent e = mesh_extent(mesh);
  if (!(e.h > 0.0)) return 1;
  const Vector_3 &lo = e.lo, &hi = e.hi;
  const double h = e.h;
  double n = 1.0;
  for (int k = 0; k < 3; ++k) n *= std::max(1.0, std::floor((hi[k] - lo[k]) / (thickness * h)));
  return int(std::min(n, 1e9));
}

/// Adapts `mesh` like adapt(), part by part on p.threads threads (see the
/// file comment). With one part (a small mesh, or p.parts == 1) it is adapt().
/// The same inputs (Adapt_parameters, the vertex fields and callbacks in it)
/// and the same Adapt_result as adapt(); `q` and `runner` are its own.
/// Adapt_report::passes holds one entry per round (pass = round number),
/// Adapt_report::rounds the round figures. With a true geometry
/// (p.geometry) the parts run one at a time: geometry/cad_geometry_3.h is
/// not thread safe (and its projection hint would make the mesh depend on
/// the order of the calls); p.initial_surface is shared behind a mutex.
/// The field's metric at every live vertex of `mesh`, bounded by p.hmin,
/// p.hmax and p.max_anisotropy, and graded over the whole mesh when
/// p.hgrad > 1 (before any cut, so that the parts carry graded metrics and
/// the gradation does not stop at their interfaces). The gradation's sweeps
/// go to *sweeps. Dead vertices get the identity.
template <Metric_field_3 Field>
std::vector<Metric_3> whole_mesh_vertex_metrics(const Tet_mesh_3& mesh, const Field& field, const Adapt_parameters& p,
                                                std::size_t* sweeps = nullptr) {
  const Bounded_metric_field bounded{Metric_field_ref(field), p.hmin, p.hmax, p.max_anisotropy};
  std::vector<Metric_3> metrics(mesh.vertex_capacity());
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v)) metrics[v] = metric_at_vertex(bounded, v, mesh.point(v));
  if (p.hgrad > 1.0) {
    std::vector<Vector_3> points(mesh.vertex_capacity(), Vector_3::Zero());
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) points[v] = mesh.point(v);
    std::vector<std::array<Index, 4>> tets;
    for (Index t = 0; t < mesh.tet_capacity(); ++t)
      if (mesh.is_tet_alive(t)) tets.push_back(mesh.tet_vertices(t));
    const std::size_t n = gradate(metrics, points, unique_edges(tets), {.beta = p.hgrad, .law = p.gradation_law});
    if (sweeps) *sweeps = n;
  }
  return metrics;
}

/// Round 1 done elsewhere (the MPI driver builds and adapts round 1's parts
/// on the ranks that hold their tets, parallel/mpi_round1.h): the mesh given
/// to adapt_partitioned() is then round 1's merged mesh, and this its state.
struct First_round_done {
  int parts = 0;                     ///< round 1's part count (>= 2)
  std::vector<Metric_3> metrics;     ///< per vertex of the merged mesh
  std::vector<Face_key> cut_faces;   ///< round 1's cut faces (Merged_parts::cut_faces)
  Round_report report;               ///< round 1's figures
};

/// adapt_partitioned(): `runner`, when given, adapts each round's parts in
/// place of the threads (the MPI driver, parallel/mpi_adapt.h: the parts on
/// ranks); the parts, their order and everything else are the same. With
/// `first`, round 1 is that one (no vertex fields then) and the rounds go on from round 2.
template <Metric_field_3 Field>
Adapt_result adapt_partitioned(Tet_mesh_3& mesh, const Field& field, const Adapt_parameters& p = {},
                               const Partition_parameters& q = {}, const Part_runner& runner = {},
                               const First_round_done* first = nullptr) {
  using namespace parallel_detail;
  if (p.parts == 1) return adapt(mesh, field, p);
  if (p.visitor) throw Error("adapt: a visitor (Adapt_parameters::visitor) needs the serial engine (parts = 1)");
  // The inputs and outputs adapt() has in p and Adapt_result, as this driver uses them.
  Adapt_result result;
  std::vector<Vertex_field> carried(p.vertex_fields.begin(), p.vertex_fields.end());
  std::vector<Vertex_field>* vertex_fields = carried.empty() ? nullptr : &carried;
  std::vector<Metric_3>* final_metrics = p.keep_metrics ? &result.metrics : nullptr;
  const Adapt_parameters& cb = p;
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Error("adapt: sizes must satisfy 0 <= hmin <= hmax, got hmin = " + std::to_string(p.hmin) +
                ", hmax = " + std::to_string(p.hmax));
  const auto start = std::chrono::steady_clock::now();
  Adapt_report report;
  const Bounded_metric_field bounded{Metric_field_ref(field), p.hmin, p.hmax, p.max_anisotropy};
  const bool graded = p.hgrad > 1.0;
  std::vector<Metric_3> metrics =
      first ? first->metrics : whole_mesh_vertex_metrics(mesh, field, p, &report.gradation_sweeps);
  const std::vector<double> predicted = first ? std::vector<double>() : predicted_tets(mesh, metrics);
  const int k1 = first ? first->parts
                 : p.parts > 1 ? std::min(p.parts, resolution_parts(mesh, q.min_forced_part_tets))
                               : partition_count(mesh, predicted, q);
  if (k1 == 1) return adapt(mesh, field, p);

  // One part: the serial engine, its cut frozen, its field private.
  Adapt_parameters pp = part_parameters(p);
  int threads = resolve_threads(p.threads);
  if (p.geometry) threads = 1;
  std::mutex surface_mutex;
  Serialized_projector serialized{p.initial_surface, &surface_mutex};
  std::optional<Boundary_projector> shared_surface;
  if (p.initial_surface && threads > 1) {
    shared_surface.emplace(serialized);
    pp.initial_surface = &*shared_surface;
  }
  auto adapt_part = [&](Mesh_part& part, Adapt_report& r) {
    auto run_with = [&](const auto& interpolator) { adapt_part_with(part, interpolator, pp, r); };
    if (graded) {
      run_with(Vertex_metric_field());
    } else {
      run_with(bounded);  // one field for every part: fields keep no mutable state (the walk hint is the caller's)
    }
  };

  std::vector<int> part_of_tet = first ? std::vector<int>() : first_partition(mesh, predicted, k1);
  double refine_seconds = 0.0;  // counted in round 1's extraction
  if (q.cut_max_length > 0.0 && !first) {
    const auto tc = std::chrono::steady_clock::now();
    std::vector<Vertex_field>* cf = vertex_fields && !vertex_fields->empty() ? vertex_fields : nullptr;
    if (graded) {
      refine_cut(mesh, part_of_tet, metrics, cf, Vertex_metric_field(), q.cut_max_length, 8, p.geometry, pp.initial_surface);
    } else {
      refine_cut(mesh, part_of_tet, metrics, cf, bounded, q.cut_max_length, 8, p.geometry, pp.initial_surface);
    }
    refine_seconds = seconds_since(tc);
  }
  int parts = k1;
  std::vector<Face_key> cut_faces;
  std::vector<std::array<double, 3>> always_frozen;  // positions: frozen vertices come back bit-identical
  for (int round = 1; round <= std::max(1, q.max_rounds); ++round) {
    Round_report rr;
    rr.round = round;
    const auto t0 = std::chrono::steady_clock::now();
    auto t2 = t0;
    if (round == 1 && first) {
      rr = first->report;
      rr.round = 1;
      report.total += rr.counts;
      cut_faces = first->cut_faces;
    } else {
      if (round > 1) parts = later_partition(mesh, always_frozen, round, q, part_of_tet);
      const std::vector<std::vector<Index>> tets = tets_of_parts(mesh, part_of_tet, parts);
      std::vector<Mesh_part> part(static_cast<std::size_t>(parts));
      std::vector<std::size_t> all(static_cast<std::size_t>(parts));
      std::iota(all.begin(), all.end(), 0);
      const std::vector<Vertex_field>* fields = vertex_fields && !vertex_fields->empty() ? vertex_fields : nullptr;
      run_parts(threads, all, [&](std::size_t k) {
        part[k] = extract_part(mesh, part_of_tet, int(k), tets[k], metrics, fields);
        part[k].adapt = round == 1 || int(k) + 1 < parts;  // later rounds: the last part is the rest, kept
      });
      rr.extract_seconds = seconds_since(t0) + (round == 1 ? refine_seconds : 0.0);
      // Largest first, so the workers finish together.
      std::vector<std::size_t> order;
      std::vector<double> weight(std::size_t(parts), 0.0);
      for (std::size_t k = 0; k < part.size(); ++k) {
        if (!part[k].adapt) continue;
        order.push_back(k);
        for (Index t : tets[k]) weight[k] += predicted.size() > t && round == 1 ? predicted[t] + 1.0 : 1.0;
        rr.cut_faces += part[k].cut_faces;
        rr.adapted_tets += tets[k].size();
      }
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
      rr.parts = int(order.size());
      std::vector<Adapt_report> reports(part.size());
      std::vector<double> part_seconds(part.size(), 0.0);
      const auto t1 = std::chrono::steady_clock::now();
      if (runner) {
        runner(part, order, reports, part_seconds);
      } else {
        run_parts(threads, order, [&](std::size_t k) {
          const auto s = std::chrono::steady_clock::now();
          adapt_part(part[k], reports[k]);
          part_seconds[k] = seconds_since(s);
        });
      }
      rr.adapt_seconds = seconds_since(t1);
      for (std::size_t k : order) {
        rr.counts += reports[k].total;
        rr.part_seconds_sum += part_seconds[k];
        rr.part_seconds_max = std::max(rr.part_seconds_max, part_seconds[k]);
        report.total += reports[k].total;
        if (report.stopped.empty() && !reports[k].stopped.empty()) report.stopped = reports[k].stopped;
      }
      t2 = std::chrono::steady_clock::now();
      Merged_parts merged;
      mesh = merge_parts(part, mesh, merged);
      part.clear();
      metrics = std::move(merged.metrics);
      if (fields) *vertex_fields = std::move(merged.fields);
      cut_faces = std::move(merged.cut_faces);
    }
    {  // the vertices frozen in this round and every round before
      std::vector<std::array<double, 3>> now;
      for (const Face_key& f : cut_faces)
        for (Index v : f) {
          const auto key = partition_detail::key_of(mesh.point(v));
          if (round == 1 || std::binary_search(always_frozen.begin(), always_frozen.end(), key)) now.push_back(key);
        }
      std::sort(now.begin(), now.end());
      now.erase(std::unique(now.begin(), now.end()), now.end());
      always_frozen = std::move(now);
    }
    if (!(round == 1 && first)) {
      rr.merge_seconds = seconds_since(t2);
      rr.seconds = seconds_since(t0) + (round == 1 ? refine_seconds : 0.0);
    }
    // The round's line: the merged mesh's figures.
    Pass_report pr;
    pr.pass = round;
    pr.parts = rr.parts;
    pr.counts = rr.counts;
    pr.vertices = mesh.number_of_vertices(), pr.tets = mesh.number_of_tets();
    {
      const Vertex_metric_field vf(metrics);
      Remeshing_context<Tet_mesh_3, Vertex_metric_field> ctx(mesh, vf);
      std::vector<internal::Edge_work> edges;
      internal::Edge_scratch scratch;
      internal::collect_edges(ctx, edges, pr.unit_share, scratch);
      internal::quality_summary(ctx, pr.worst_quality, pr.mean_quality);
    }
    pr.seconds = seconds_since(start);
    report.passes.push_back(pr);
    report.rounds.push_back(rr);
    if (cb.on_pass) cb.on_pass(pr);
    if (p.validate_each_pass && cb.validator) cb.validator(round);
    // Not before every vertex has been free in some round: a round that
    // changed little still leaves the vertices frozen in all rounds so far
    // (where the cuts cross) as they were.
    if (always_frozen.empty()) {
      report.converged = true;
      break;
    }
  }
  // Morton order again (the merge appends part after part).
  const std::vector<Index> map = mesh.compact();
  std::vector<Metric_3> m(mesh.vertex_capacity());
  for (Index v = 0; v < map.size(); ++v)
    if (map[v] != invalid_index) m[map[v]] = metrics[v];
  if (vertex_fields)
    for (Vertex_field& f : *vertex_fields) {
      std::vector<double> values(mesh.vertex_capacity() * std::size_t(f.components), 0.0);
      for (Index v = 0; v < map.size(); ++v)
        if (map[v] != invalid_index)
          std::copy_n(f.values.begin() + std::size_t(v) * f.components, f.components,
                      values.begin() + std::size_t(map[v]) * f.components);
      f.values = std::move(values);
    }
  if (final_metrics) *final_metrics = std::move(m);
  report.threads = threads;
  report.seconds = seconds_since(start);
  static_cast<Adapt_report&>(result) = std::move(report);
  result.vertex_fields = std::move(carried);
  return result;
}

}  // namespace Anisotropic_remeshing_3

#endif
