// Anisotropic_remeshing_3 — boundary layers, layer by layer (paper Section
// 4.2; doc/design.md "Boundary layers, layer by layer").
//
// From the body patches the user names, the distance map Φ (with ∇Φ by L2
// projection) and the boundary-layer metric M_bl of eq. 11 are built
// (metric_fields/). Every body vertex P starts a column: its current top T
// (first P itself) and its direction n_P: the body's vertex normal where the
// body is smooth at P (the exact ∇Φ at a smooth wall), else (ridges and
// corners, where the normal is a cone) the unit L2-projected ∇Φ(P). For each
// layer k, with height y_k from the growth law (y_k = h0 (q^k − 1)/(q − 1)
// for the geometric law), each column still growing gets its new point at
// P + y_k n_P, exactly on the column's line, by one of two methods:
//
// prisms (the default): the front advances. The front is the body's
// triangles at the columns' tops. Every tet above the front that holds a
// moving top takes the top's new point instead, and each front triangle
// becomes a prism from the old tops to the new points, cut into 3 tets (the
// diagonal of each quad face through its lexicographically smallest point,
// io/prism_layers.h: neighbouring prisms agree, and a prism written to a
// file and read back is cut into the same tets). All of it is one cavity, every new tet checked
// positive by exact predicates first. Where a tet above would invert, the
// vertices of the mesh above in it are pushed away from the body (along ∇Φ,
// as far as their balls stay positive) and the layer is tried again; a column
// stops only where that does not help. The layers are then sheets of prisms,
// as a solver expects.
//
// paper (Section 4.2): among the edges (T, W) going up within max_angle of
// n_P, closest in angle first, the first whose split with the new point at
// P + y_k n_P keeps every tet positive (a split and the alignment move in one
// cavity); else the point is inserted in the star of T (insert_in_star). The
// columns are exact, but the points of a layer are joined to the mesh above
// rather than to each other.
//
// Then, with either method, every edge from a new point to the mesh above
// (not the prisms' edges, not the column edges) is offered to edge removal
// (operators/swap_edge.h), kept only if the worst quality in M_bl rises. Only
// the balls of the body vertices and of the new points are remeshed, so
// every input tet without a body vertex is kept (by its vertices; prisms may
// push vertices of the mesh above).
//
// A column stops, and the report says where (layer, body vertex, point, why),
// when: ‖∇Φ(P)‖ < min_gradient (no direction: the medial axis); the exact
// distance at the new point differs from y_k by more than
// `collision_tolerance` (another part of the body is nearer: layers would
// collide); paper: the room above T along n_P (where the ray leaves the ball
// of T) is less than the rise to y_k over max_split_parameter, or the point
// on n_P cannot be inserted without an invalid tet (e.g. it lies on a wall
// that is not body: a column at the rim of the body); prisms: the top is on a
// boundary patch that is not the body (the rim), or moving it would invert a
// tet even after pushing. A point off the column's line is never inserted.
// Generation ends at the requested count or when no column is left.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>
#include <Anisotropic_remeshing_3/parallel/partition.h>
#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// How a layer is inserted (see the file comment).
enum class Boundary_layer_method {
  prisms,  ///< the front advances: each layer is a sheet of prisms (3 tets each) on the previous one
  paper    ///< the paper's: a point per column, splitting the edge going up, then edge removal
};

struct Boundary_layer_options {
  std::vector<int> body;            ///< the body's patch ids (required)
  Boundary_layer_method method = Boundary_layer_method::prisms;
  Boundary_layer_law law;           ///< h0, growth, and the number of layers (≥ 1)
  double hmax = 0.0;                ///< M_bl's largest size (0: the bounding-box diagonal)
  double max_angle_degrees = 60.0;  ///< an edge split for the column is at most this far from ∇Φ
  double min_gradient = 0.1;        ///< ‖∇Φ‖ below this: no direction (the medial axis), the column stops
  double max_split_parameter = 0.5; ///< the new point is at most this far along its edge, or along the room above
  double collision_tolerance = 0.2; ///< |Φ(target) − y_k| ≤ this · y_k
  int swap_passes = 4;              ///< rounds of edge removal and re-alignment per layer
  /// Method prisms: first split, at its midpoint, every interior edge whose
  /// two ends are body vertices (repeated while such edges remain, at most 4
  /// rounds). A tet holding only body vertices (across a sharp trailing edge,
  /// around a convex ridge) leaves no vertex of the mesh above to push out of
  /// the way of the front: with the split it has one.
  bool split_body_edges = true;
  int pushes_per_layer = 3;
  /// Method prisms: a column whose root is on walls that are not body (the
  /// body's rim on a symmetry plane, an outflow plane), planar around the
  /// root, slides on them (its direction projected on them); else it stops
  /// at the rim.
  bool slide_on_planar_walls = true;
  /// Columns at ridges and corners of the body along the angle-weighted mean
  /// of the body triangles' normals there (else the L2-projected ∇Φ).
  bool ridge_pseudo_normal = true;  ///< method prisms: times a vertex of the mesh above may be pushed, per layer
  /// Method prisms: the neighbours of a stopped column taper: a column d
  /// front edges away from one that stopped with j layers gets at most
  /// j + d layers, so neighbouring columns differ by at most one layer (no
  /// step), at the price of shorter columns around each stop.
  bool taper_stopped_columns = false;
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
  std::vector<std::size_t> split_on_edge;     ///< per layer, the points inserted by splitting an edge going up
  std::vector<std::size_t> inserted_in_star;  ///< per layer, the points inserted in the star of the column's top
  std::vector<std::size_t> prism_tets;        ///< per layer, the tets of its prisms (method prisms)
  std::size_t tets_before = 0, tets_after = 0, vertices_before = 0, vertices_after = 0;
  std::size_t swaps = 0;
  std::size_t pushed_rounds = 0;  ///< method prisms: retries after pushing the mesh above away
  std::size_t body_edges_split = 0;  ///< interior edges between two body vertices split first (split_body_edges)
  /// The layer tets (all four vertices on columns: the body's or the layers'),
  /// and their quality (UGAWG mean ratio) in M_bl.
  std::size_t layer_tets = 0, layer_tets_below_0_1 = 0;
  double layer_quality_min = 0.0, layer_quality_mean = 0.0;
  std::vector<Boundary_layer_stop> stops;
  double seconds = 0.0;
  /// Per body vertex, its column's vertices from the body up (first: the body vertex).
  std::map<Index, std::vector<Index>> column_vertices;
  /// Per body vertex, the column's direction n_P (unit ∇Φ at P when generated).
  std::map<Index, Vector_3> column_normal;
  /// The body's triangles (their vertices, oriented into the domain): with
  /// column_vertices, the layers' prisms.
  std::vector<std::array<Index, 3>> body_triangles;
};

namespace boundary_layer_detail {

/// Whether edge (a, b) lies on a boundary or interface patch or is a
/// feature edge; leaves its shell in ctx.shell.
template <class Context>
bool edge_on_boundary(Context& ctx, Index a, Index b) {
  auto& mesh = ctx.mesh();
  mesh.shell(a, b, ctx.shell, invalid_index);
  for (Index t : ctx.shell) {
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i)
      if (tv[i] != a && tv[i] != b && mesh.face_patch(t, i) != no_patch) return true;
  }
  return mesh.is_feature_edge(a, b);
}

/// Per vertex, the body triangles holding it.
inline std::vector<std::vector<Index>> body_triangles_around(const Body_surface& body, std::size_t vertex_capacity) {
  std::vector<std::vector<Index>> around(vertex_capacity);
  for (Index k = 0; k < body.size(); ++k)
    for (Index v : body.triangles()[k]) around[v].push_back(k);
  return around;
}

/// The body's unit normal at a vertex from its triangles `around`
/// (area-weighted; the triangles' normals point into the domain), turned to
/// the side of `side` (∇Φ). Returns false on a ridge or corner: a triangle's
/// normal is more than `ridge_degrees` from the vertex normal (n is still
/// set, or left as is when the triangles' normals cancel).
inline bool body_vertex_normal(const Body_surface& body, std::span<const Index> around, const Vector_3& side, Vector_3& n,
                               double ridge_degrees = 30.0) {
  Vector_3 sum = Vector_3::Zero();
  for (Index k : around) sum += body.area_normal(k);
  if (!(sum.norm() > 0.0)) return false;
  const Vector_3 m = sum.normalized();
  const double c = std::cos(ridge_degrees * std::numbers::pi / 180.0);
  bool smooth = true;
  for (Index k : around) smooth = smooth && body.area_normal(k).normalized().dot(m) >= c;
  n = m.dot(side) >= 0.0 ? m : Vector_3(-m);
  return smooth;
}

/// Splits interior edge (a, b) with the new vertex at p (on the segment, or
/// anywhere the star of p over the shell's boundary is positive: a split
/// and a move in one cavity). Returns the new vertex,
/// or invalid_index when the edge is on the boundary or a new tet would not
/// be positive (exact predicates) or not conform. No quality check: the
/// layer's swaps follow.
template <class Context>
Index split_edge_at(Context& ctx, Cavity& cavity, Index a, Index b, const Vector_3& p, bool& on_boundary) {
  auto& mesh = ctx.mesh();
  on_boundary = edge_on_boundary(ctx, a, b);
  if (on_boundary || ctx.shell.empty()) return invalid_index;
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
  const Vector_3 ab = mesh.point(b) - mesh.point(a);
  const double s = std::clamp((p - mesh.point(a)).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  const Index src[2] = {a, b};
  const double w[2] = {1.0 - s, s};
  const Metric_3 corners[2] = {ctx.metric(a), ctx.metric(b)};
  ctx.set_metric(v, ctx.field().interpolate(p, corners, w));
  ctx.interpolate_fields(v, src, w);
  ++ctx.counts().splits;
  return v;
}

/// How far the ray from T (vertex `top`) along unit n goes inside the ball of
/// `top` (the tets `ball`): the nearest crossing of a face opposite `top`;
/// +∞ when n points out of the mesh there.
template <class Mesh>
double ray_exit(const Mesh& mesh, std::span<const Index> ball, Index top, const Vector_3& T, const Vector_3& n) {
  double inside = std::numeric_limits<double>::infinity(), any = inside;
  for (Index t : ball) {
    std::array<Vector_3, 3> f;
    int k = 0;
    for (Index w : mesh.tet_vertices(t))
      if (w != top) f[k++] = mesh.point(w);
    const Vector_3 N = (f[1] - f[0]).cross(f[2] - f[0]);
    const double denom = n.dot(N);
    if (std::abs(denom) <= 1e-300) continue;
    const double s = (f[0] - T).dot(N) / denom;
    if (!(s > 0.0)) continue;
    any = std::min(any, s);
    const Vector_3 x = T + s * n;
    const double area = N.squaredNorm(), tol = -1e-9 * area;
    if (((f[1] - f[0]).cross(x - f[0])).dot(N) >= tol && ((f[2] - f[1]).cross(x - f[1])).dot(N) >= tol &&
        ((f[0] - f[2]).cross(x - f[2])).dot(N) >= tol)
      inside = std::min(inside, s);
  }
  return std::isfinite(inside) ? inside : any;  // no face hit exactly (rounding): the nearest plane
}

/// Inserts a vertex at p, which lies in (or on) a tet of the ball of `from`:
/// the tets containing p form the cavity, grown across interior faces that p
/// does not see positively (the cavity is then star-shaped from p), up to
/// `max_tets`; the new tets join p to the cavity's boundary faces, which keep
/// their patches. Never crosses a boundary or interface face. Returns the new
/// vertex, or invalid_index when p is outside the ball of `from` or no
/// star-shaped cavity is found (exact orientation tests throughout).
template <class Context>
Index insert_in_star(Context& ctx, Cavity& cavity, Index from, const Vector_3& p, std::size_t max_tets = 64) {
  auto& mesh = ctx.mesh();
  mesh.ball(from, ctx.ball);
  static thread_local std::vector<Index> region;
  static thread_local std::vector<New_tet> tets;
  region.clear();
  Index host = invalid_index;
  std::array<double, 4> bary{};
  for (Index t : ctx.ball) {
    const auto tv = mesh.tet_vertices(t);
    bool inside = true;
    for (int i = 0; i < 4 && inside; ++i) {
      auto pt = [&](int j) -> Vector_3 { return j == i ? p : Vector_3(mesh.point(tv[j])); };
      inside = ctx.orientation(pt(0), pt(1), pt(2), pt(3)) != CGAL::NEGATIVE;
    }
    if (!inside) continue;
    region.push_back(t);
    if (host == invalid_index) {
      host = t;
      auto pt = [&](int j) -> Vector_3 { return Vector_3(mesh.point(tv[j])); };
      const double vol = (pt(1) - pt(0)).cross(pt(2) - pt(0)).dot(pt(3) - pt(0));
      for (int i = 0; i < 4; ++i) {
        std::array<Vector_3, 4> q = {pt(0), pt(1), pt(2), pt(3)};
        q[i] = p;
        bary[i] = (q[1] - q[0]).cross(q[2] - q[0]).dot(q[3] - q[0]) / vol;
      }
    }
  }
  if (region.empty()) return invalid_index;
  // Two tets holding p on their common face: refused if that face is an interface.
  for (Index t : region)
    for (int i = 0; i < 4; ++i)
      if (mesh.face_patch(t, i) != no_patch && std::find(region.begin(), region.end(), mesh.neighbor(t, i)) != region.end())
        return invalid_index;
  const Index m = invalid_index - 1;
  for (bool grown = true; grown;) {
    grown = false;
    tets.clear();
    for (std::size_t k = 0; k < region.size() && !grown; ++k) {
      const Index t = region[k];
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        const Index n = mesh.neighbor(t, i);
        if (n != invalid_index && std::find(region.begin(), region.end(), n) != region.end()) continue;
        New_tet nt;
        nt.vertices = tv;
        nt.vertices[i] = m;
        nt.subdomain = mesh.subdomain(t);
        nt.patch[i] = mesh.face_patch(t, i);
        if (ctx.is_positive_with(nt.vertices, m, p)) {
          tets.push_back(nt);
          continue;
        }
        // p does not see this face: take the tet behind it into the cavity.
        if (n == invalid_index || mesh.face_patch(t, i) != no_patch || mesh.subdomain(n) != mesh.subdomain(t) ||
            region.size() >= max_tets)
          return ++ctx.counts().rejected, invalid_index;
        region.push_back(n);
        grown = true;
        break;
      }
    }
  }
  const auto hv = mesh.tet_vertices(host);
  const Index v = mesh.add_vertex(p, Vertex_class::interior);
  for (New_tet& nt : tets)
    for (Index& x : nt.vertices)
      if (x == m) x = v;
  if (!cavity.plan(mesh, region, tets)) {
    mesh.remove_vertex(v);
    return ++ctx.counts().rejected, invalid_index;
  }
  cavity.commit(mesh);
  const Index src[4] = {hv[0], hv[1], hv[2], hv[3]};
  for (double& b : bary) b = std::max(0.0, b);
  const double sum = bary[0] + bary[1] + bary[2] + bary[3];
  for (double& b : bary) b /= sum;
  const Metric_3 corners[4] = {ctx.metric(hv[0]), ctx.metric(hv[1]), ctx.metric(hv[2]), ctx.metric(hv[3])};
  ctx.set_metric(v, ctx.field().interpolate(p, corners, bary));
  ctx.interpolate_fields(v, src, bary);
  ++ctx.counts().splits;
  return v;
}

/// Moves interior vertex v towards `target` (fractions 1, ½, ¼) if every tet
/// of its ball stays positive (exact predicates). Returns the fraction
/// reached (0: not moved).
template <class Context>
double move_vertex_towards(Context& ctx, Index v, const Vector_3& target) {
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
    ctx.set_metric(v, ctx.field().vertex_metric(v, p));
    ++ctx.counts().moves;
    return f;
  }
  return 0.0;
}

/// Splits at its midpoint every interior edge (on no patch, not a feature
/// edge) whose two ends are body vertices, up to `rounds` times (the halves
/// of a split edge have one body end and need no second split; new such
/// edges appear only where a split's shell joins two body vertices across
/// it). A midpoint split keeps every tet positive (each half of a positive
/// tet is positive), checked by exact predicates all the same. Returns the
/// number of edges split.
template <Remeshable_mesh_3 Mesh>
std::size_t split_interior_body_edges(Mesh& mesh, const Boundary_layer_options& opt, double hmax, int rounds = 4) {
  std::size_t split = 0;
  for (int round = 0; round < rounds; ++round) {
    const Body_surface body(mesh, opt.body);
    const Distance_map map = distance_map(mesh, body);
    const Boundary_layer_metric_field field(body, map, opt.law, hmax);
    Remeshing_context<Mesh, Boundary_layer_metric_field> ctx(mesh, field);
    Cavity cavity;
    std::vector<std::uint8_t> on_body(mesh.vertex_capacity(), 0);
    for (Index v : body.vertices()) on_body[v] = 1;
    std::vector<std::pair<Index, Index>> edges;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (on_body[tv[i]] && on_body[tv[j]]) edges.push_back(std::minmax(tv[i], tv[j]));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::size_t now = 0;
    for (const auto& [a, b] : edges) {
      mesh.shell(a, b, ctx.shell, invalid_index);
      if (ctx.shell.empty()) continue;  // gone with an earlier split of this round
      bool on_boundary = false;
      const Vector_3 mid = 0.5 * (Vector_3(mesh.point(a)) + Vector_3(mesh.point(b)));
      if (split_edge_at(ctx, cavity, a, b, mid, on_boundary) != invalid_index) ++now;
    }
    split += now;
    if (!now) break;
  }
  return split;
}

/// The boundary patches other than the body around vertex p (faces of its
/// ball on the mesh's boundary), each with its unit normal, when every such
/// patch is planar around p (its faces' normals within 1e-4 rad of their
/// mean); empty otherwise.
template <class Mesh>
std::vector<std::pair<int, Vector_3>> planar_walls_around(const Mesh& mesh, Index p, const std::set<int>& body_ids,
                                                          std::vector<Index>& ball) {
  std::map<int, std::vector<Vector_3>> normals;
  mesh.ball(p, ball);
  for (Index t : ball) {
    const auto tv = mesh.tet_vertices(t);
    for (int f = 0; f < 4; ++f) {
      const int patch = mesh.face_patch(t, f);
      if (patch == no_patch || body_ids.count(patch) || tv[f] == p) continue;
      if (mesh.neighbor(t, f) != invalid_index) return {};  // an interface: not a wall
      const Vector_3 a = mesh.point(tv[tet_face_vertices[f][0]]), b = mesh.point(tv[tet_face_vertices[f][1]]),
                     c = mesh.point(tv[tet_face_vertices[f][2]]);
      normals[patch].push_back((b - a).cross(c - a));
    }
  }
  std::vector<std::pair<int, Vector_3>> walls;
  for (const auto& [patch, ns] : normals) {
    Vector_3 m = Vector_3::Zero();
    for (const Vector_3& n : ns) m += n;
    if (!(m.norm() > 0.0)) return {};
    m.normalize();
    for (const Vector_3& n : ns)
      if (n.normalized().dot(m) < 1.0 - 5e-9) return {};
    walls.push_back({patch, m});
  }
  return walls;
}

inline std::string format_point(const Vector_3& p) {
  std::ostringstream o;
  o.precision(9);
  o << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return o.str();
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
  double hmax = opt.hmax;
  if (!(hmax > 0.0)) {
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
    hmax = (hi - lo).norm();
  }
  if (opt.method == Boundary_layer_method::prisms && opt.split_body_edges)
    r.body_edges_split = split_interior_body_edges(mesh, opt, hmax);
  const Body_surface body(mesh, opt.body);
  const Distance_map map = distance_map(mesh, body);
  const Boundary_layer_metric_field field(body, map, opt.law, hmax);
  Remeshing_context<Mesh, Boundary_layer_metric_field> ctx(mesh, field);
  Cavity cavity;
  const double cos_max = std::cos(opt.max_angle_degrees * std::numbers::pi / 180.0);

  struct Column {
    Index root, top;
    Vector_3 n;
    bool growing = true;
    /// The walls that are not body around the root (its rim), each planar
    /// there: (patch, unit normal). The column slides on them: n_P is
    /// projected onto them, and its points are on them.
    std::vector<std::pair<int, Vector_3>> slide;
  };
  const std::set<int> body_ids(opt.body.begin(), opt.body.end());
  std::vector<Column> columns;
  std::vector<std::uint8_t> layer_vertex(mesh.vertex_capacity(), 0);
  auto mark_layer_vertex = [&](Index v) {
    if (v >= layer_vertex.size()) layer_vertex.resize(std::max<std::size_t>(v + 1, layer_vertex.size() * 3 / 2), 0);
    layer_vertex[v] = 1;
  };
  // n_P: the body's vertex normal where the body is smooth there (the exact
  // ∇Φ at a smooth wall is its normal); on ridges and corners, where the
  // normal is a cone, the L2-projected ∇Φ.
  const auto around = body_triangles_around(body, mesh.vertex_capacity());
  for (Index p : body.vertices()) {
    Vector_3 n = field.vertex_normal(p), smooth_normal;
    if (body_vertex_normal(body, around[p], n, smooth_normal)) {
      n = smooth_normal;
    } else if (opt.ridge_pseudo_normal) {
      // A ridge or corner: the angle-weighted mean of the unit normals of the
      // body triangles at P (the bisector of a wedge such as a sharp
      // trailing edge), on the side of ∇Φ: as far from both faces as can be.
      Vector_3 sum = Vector_3::Zero();
      for (Index k : around[p]) {
        const auto& tri = body.triangles()[k];
        int i = 0;
        while (tri[i] != p) ++i;
        const Vector_3 a = body.point(tri[(i + 1) % 3]) - body.point(p), b = body.point(tri[(i + 2) % 3]) - body.point(p);
        const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
        sum += angle * body.area_normal(k).normalized();
      }
      if (sum.norm() > 1e-12 && sum.dot(n) > 0.0) n = sum.normalized();
    }
    std::vector<std::pair<int, Vector_3>> slide;
    if (opt.slide_on_planar_walls) slide = planar_walls_around(mesh, p, body_ids, ctx.ball);
    if (!slide.empty()) {
      // n_P in the walls' planes: projected on one plane, along the line of two.
      if (slide.size() == 1) n -= n.dot(slide[0].second) * slide[0].second;
      else if (slide.size() == 2) {
        const Vector_3 line = slide[0].second.cross(slide[1].second);
        n = line.dot(n) >= 0.0 ? line : Vector_3(-line);
      } else n = Vector_3::Zero();
      if (!(n.norm() > 1e-3)) slide.clear(), n = field.vertex_normal(p);  // no direction in the walls: the column stops there
      else n.normalize();
    }
    columns.push_back({p, p, n, true, slide});
    mark_layer_vertex(p);
    r.column_vertices[p] = {p};
    r.column_normal[p] = columns.back().n;
  }
  r.columns = columns.size();
  r.body_triangles = body.triangles();
  // Tapering (opt.taper_stopped_columns): per column the layers it may get
  // at most, lowered around every stop (a breadth-first walk on the front's edges).
  std::vector<std::vector<int>> column_neighbors;
  std::vector<int> allowed_layers;
  auto stop = [&](Column& c, int layer, std::string why) {
    c.growing = false;
    r.stops.push_back({layer, c.root, mesh.point(c.top), std::move(why)});
    if (!opt.taper_stopped_columns || column_neighbors.empty()) return;
    const int from = int(&c - columns.data());
    std::vector<int> wave = {from}, next;
    allowed_layers[std::size_t(from)] = std::min(allowed_layers[std::size_t(from)], layer - 1);
    for (int d = 1; !wave.empty() && layer - 1 + d < opt.law.layers; ++d) {
      next.clear();
      for (int i : wave)
        for (int j : column_neighbors[std::size_t(i)])
          if (allowed_layers[std::size_t(j)] > layer - 1 + d) allowed_layers[std::size_t(j)] = layer - 1 + d, next.push_back(j);
      std::swap(wave, next);
    }
  };
  std::vector<Index> link, new_vertices;
  std::vector<std::pair<double, Index>> candidates;
  std::map<std::uint64_t, char> column_edges;

  // ---- method prisms: the front advances by one layer --------------------
  // The front: the body triangles, as triples of columns, oriented with their
  // normal into the domain; its vertices are the columns' tops. Every tet
  // above the front that holds a moving top gets the top's new vertex
  // instead (P + y_k n_P), and each front triangle becomes a prism from its
  // tops to their new vertices, cut in 3 tets by the rule "the diagonal of a
  // quad face through its lexicographically smallest point" (so neighbouring
  // prisms agree; a column that stays makes its prisms pyramids or tets). Every new
  // tet is checked positive by exact predicates before anything changes; a
  // column whose move would invert a tet stays, and the report says where.
  std::vector<int> column_of(mesh.vertex_capacity(), -1);
  for (std::size_t i = 0; i < columns.size(); ++i) column_of[columns[i].root] = int(i);
  std::vector<std::array<int, 3>> front;
  for (const auto& tr : body.triangles()) front.push_back({column_of[tr[0]], column_of[tr[1]], column_of[tr[2]]});
  allowed_layers.assign(columns.size(), opt.law.layers);
  if (opt.taper_stopped_columns) {
    column_neighbors.assign(columns.size(), {});
    for (const auto& tri : front)
      for (int j = 0; j < 3; ++j) {
        auto& nb = column_neighbors[std::size_t(tri[j])];
        for (int o : {tri[(j + 1) % 3], tri[(j + 2) % 3]})
          if (std::find(nb.begin(), nb.end(), o) == nb.end()) nb.push_back(o);
      }
  }
  std::vector<std::uint8_t> below;  // per tet: a prism tet of a layer (under the front)
  std::map<Index, int> pushes;  // per vertex of the mesh above, the times it was pushed away
  auto advance_front = [&](int k, double y, std::size_t& inserted, std::size_t& prism_count) {
    below.resize(mesh.tet_capacity(), 0);
    pushes.clear();
    std::vector<char> moving(columns.size(), 0);
    std::vector<Vector_3> target(columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i) {
      Column& c = columns[i];
      if (!c.growing) continue;
      if (allowed_layers[i] < k) {
        stop(c, k, "tapered to " + std::to_string(allowed_layers[i]) + " layers next to a stopped column");
        continue;
      }
      if (map.gradient[c.root].norm() < opt.min_gradient) {
        stop(c, k, "|grad phi| = " + std::to_string(map.gradient[c.root].norm()) + " < " +
                       std::to_string(opt.min_gradient) + ": the medial axis, layers from two sides would collide");
        continue;
      }
      target[i] = body.point(c.root) + y * c.n;
      const Body_closest_point at_target = body.closest(target[i]);
      if (std::abs(at_target.distance - y) > opt.collision_tolerance * y) {
        stop(c, k, "the distance at the target is " + std::to_string(at_target.distance) + " for a layer height " +
                       std::to_string(y) + ": another part of the body is nearer, layers would collide");
        continue;
      }
      // A top on a boundary face other than the body under the first layer
      // (a wall, an interface) stays: moving it would move that face.
      mesh.ball(c.top, ctx.ball);
      int wall = no_patch;
      for (Index t : ctx.ball) {
        const auto tv = mesh.tet_vertices(t);
        for (int f = 0; f < 4 && wall == no_patch; ++f) {
          const int patch = mesh.face_patch(t, f);
          if (patch == no_patch || tv[f] == c.top) continue;
          if (k == 1 && body_ids.count(patch) && mesh.neighbor(t, f) == invalid_index) continue;
          if (mesh.neighbor(t, f) == invalid_index &&
              std::any_of(c.slide.begin(), c.slide.end(), [&](const auto& w) { return w.first == patch; }))
            continue;  // a planar wall the column slides on
          wall = patch;
        }
      }
      if (wall != no_patch) {
        stop(c, k, "the column's top is on boundary patch " + std::to_string(wall) +
                       ", which is not the body: the layer cannot leave it there");
        continue;
      }
      moving[i] = 1;
    }
    std::vector<Index> renamed(mesh.vertex_capacity(), invalid_index);  // top -> its new vertex
    std::vector<Index> region;
    std::vector<New_tet> tets;
    std::vector<char> prism_tet;
    for (int round = 0; round < 64; ++round) {
      std::fill(renamed.begin(), renamed.end(), invalid_index);
      // Placeholders for the new vertices: ids past every vertex.
      const Index base = Index(mesh.vertex_capacity());
      std::vector<Vector_3> placeholder_point;
      std::vector<std::size_t> placeholder_column;
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (moving[i]) {
          renamed[columns[i].top] = base + Index(placeholder_point.size());
          placeholder_point.push_back(target[i]);
          placeholder_column.push_back(i);
        }
      if (placeholder_point.empty()) return;
      auto point = [&](Index v) -> Vector_3 { return v >= base ? placeholder_point[v - base] : Vector_3(mesh.point(v)); };
      auto positive = [&](const std::array<Index, 4>& v) {
        return ctx.orientation(point(v[0]), point(v[1]), point(v[2]), point(v[3])) == CGAL::POSITIVE;
      };
      region.clear();
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (moving[i]) {
          mesh.ball(columns[i].top, ctx.ball);
          for (Index t : ctx.ball)
            if (!below[t]) region.push_back(t);
        }
      std::sort(region.begin(), region.end());
      region.erase(std::unique(region.begin(), region.end()), region.end());
      tets.clear();
      prism_tet.clear();
      std::vector<char> blocked(columns.size(), 0);
      bool any_blocked = false;
      std::vector<Index> offenders;  // vertices of the mesh above in a tet that would invert
      auto block = [&](const std::array<Index, 4>& v) {
        for (Index x : v)
          if (x >= base) {
            blocked[placeholder_column[x - base]] = 1, any_blocked = true;
          } else if (!(x < layer_vertex.size() && layer_vertex[x])) {
            offenders.push_back(x);
          }
      };
      std::map<std::array<Index, 3>, int> face_subdomain;
      for (Index t : region) {
        const auto tv = mesh.tet_vertices(t);
        for (int f = 0; f < 4; ++f) {
          std::array<Index, 3> key;
          int m = 0;
          for (int j = 0; j < 4; ++j)
            if (j != f) key[m++] = tv[j];
          std::sort(key.begin(), key.end());
          face_subdomain[key] = mesh.subdomain(t);
        }
        New_tet nt;
        nt.vertices = tv;
        for (Index& x : nt.vertices)
          if (renamed[x] != invalid_index) x = renamed[x];
        nt.subdomain = mesh.subdomain(t);
        // Walls keep their patches (faces on the walls a column slides on
        // are renamed; the body's faces under the first layer are not kept:
        // the prisms' bottoms take them).
        for (int f = 0; f < 4; ++f)
          if (mesh.neighbor(t, f) == invalid_index && !body_ids.count(mesh.face_patch(t, f)))
            nt.patch[f] = mesh.face_patch(t, f);
        if (!positive(nt.vertices)) {
          block(nt.vertices);
          continue;
        }
        tets.push_back(nt);
        prism_tet.push_back(0);
      }
      // The prisms. Labels 0-2: the front triangle's tops in its order, 3-5 their new vertices.
      static constexpr double unit[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
      for (const auto& tri : front) {
        if (!moving[tri[0]] && !moving[tri[1]] && !moving[tri[2]]) continue;
        std::array<Index, 6> label;
        for (int j = 0; j < 3; ++j) {
          label[j] = columns[tri[j]].top;
          label[j + 3] = moving[tri[j]] ? renamed[label[j]] : label[j];
        }
        std::array<Index, 3> key = {label[0], label[1], label[2]};
        std::sort(key.begin(), key.end());
        const auto above = face_subdomain.find(key);
        if (above == face_subdomain.end()) {  // no tet above this front triangle in the cavity
          for (int j = 0; j < 3; ++j)
            if (moving[tri[j]]) blocked[tri[j]] = 1, any_blocked = true;
          continue;
        }
        // The cut of io/prism_layers.h (each quad's diagonal through its
        // lexicographically smallest point), so that the prisms written and
        // read back are cut into these very tets.
        auto lex_less = [&](int x, int z) {
          const Vector_3 px = point(label[x]), pz = point(label[z]);
          return std::lexicographical_compare(px.data(), px.data() + 3, pz.data(), pz.data() + 3);
        };
        const auto staircase = prism_cut(lex_less);
        for (auto st : staircase) {
          auto u = [&](int j) { return Vector_3(unit[st[j]][0], unit[st[j]][1], unit[st[j]][2]); };
          if ((u(1) - u(0)).cross(u(2) - u(0)).dot(u(3) - u(0)) < 0.0) std::swap(st[0], st[1]);
          New_tet nt;
          for (int j = 0; j < 4; ++j) nt.vertices[j] = label[st[j]];
          bool degenerate = false;
          for (int a = 0; a < 4; ++a)
            for (int b = a + 1; b < 4; ++b) degenerate = degenerate || nt.vertices[a] == nt.vertices[b];
          if (degenerate) continue;  // a column that stays
          nt.subdomain = above->second;
          // A face of the prism on a wall its columns slide on: the wall's patch.
          for (int f = 0; f < 4; ++f) {
            std::array<int, 3> lf;
            for (int j = 0; j < 3; ++j) lf[j] = st[tet_face_vertices[f][j]] % 3;
            const Column& c0 = columns[tri[lf[0]]];
            for (const auto& slide_entry : c0.slide) {
              const auto patch = slide_entry.first;  // not a structured binding: clang 14 cannot capture one
              const auto& m = slide_entry.second;
              auto slides = [&](int j) {
                const auto& sl = columns[tri[lf[j]]].slide;
                return std::any_of(sl.begin(), sl.end(), [&](const auto& w) { return w.first == patch; });
              };
              if (!slides(1) || !slides(2)) continue;
              const std::array<Index, 3> fv = {nt.vertices[tet_face_vertices[f][0]], nt.vertices[tet_face_vertices[f][1]],
                                               nt.vertices[tet_face_vertices[f][2]]};
              if (fv[0] == fv[1] || fv[1] == fv[2] || fv[0] == fv[2]) continue;
              const Vector_3 fn = (point(fv[1]) - point(fv[0])).cross(point(fv[2]) - point(fv[0]));
              if (std::abs(fn.normalized().dot(m)) >= 1.0 - 1e-6) nt.patch[f] = patch;
            }
          }
          if (!positive(nt.vertices)) {
            block(nt.vertices);
            continue;
          }
          tets.push_back(nt);
          prism_tet.push_back(1);
        }
      }
      if (any_blocked) {
        // First make room: the vertices of the mesh above in the tets that
        // would invert are pushed away from the body (along ∇Φ, two layer
        // heights, as far as their balls stay positive), then the layer is
        // tried again; a column stops only where that does not help.
        std::sort(offenders.begin(), offenders.end());
        offenders.erase(std::unique(offenders.begin(), offenders.end()), offenders.end());
        bool pushed = false;
        for (Index x : round < 48 ? offenders : std::vector<Index>{}) {
          if (pushes[x] >= opt.pushes_per_layer || !map.is_near(x) || mesh.vertex_class(x) != Vertex_class::interior) continue;
          ++pushes[x];
          const Vector_3 g = map.gradient[x];
          if (!(g.norm() > 0.5)) continue;
          const double h = y - opt.law.layer_height(k - 1);
          pushed = move_vertex_towards(ctx, x, Vector_3(mesh.point(x)) + 2.0 * h * g.normalized()) > 0.0 || pushed;
        }
        if (pushed) {
          ++r.pushed_rounds;
          continue;
        }
        for (std::size_t i = 0; i < columns.size(); ++i)
          if (blocked[i]) {
            moving[i] = 0;
            stop(columns[i], k, "moving the column's top to " + format_point(target[i]) +
                                    " would invert a tet: the layer would collide with the mesh above");
          }
        continue;
      }
      // Every new tet is positive: create the vertices, then the tets.
      std::vector<Index> created_vertex;
      for (std::size_t j = 0; j < placeholder_point.size(); ++j) {
        const std::size_t walls = columns[placeholder_column[j]].slide.size();
        created_vertex.push_back(mesh.add_vertex(
            placeholder_point[j], walls == 0 ? Vertex_class::interior : walls == 1 ? Vertex_class::surface : Vertex_class::ridge));
      }
      for (New_tet& nt : tets)
        for (Index& x : nt.vertices)
          if (x >= base) x = created_vertex[x - base];
      if (!cavity.plan(mesh, region, tets)) {
        for (Index v : created_vertex) mesh.remove_vertex(v);
        for (std::size_t i = 0; i < columns.size(); ++i)
          if (moving[i])
            stop(columns[i], k, "the layer's prisms would not conform with the mesh around (not inserted)");
        return;
      }
      const std::vector<Index>& made = cavity.commit(mesh);
      below.resize(mesh.tet_capacity(), 0);
      for (std::size_t j = 0; j < made.size(); ++j) below[made[j]] = prism_tet[j];
      prism_count = std::size_t(std::count(prism_tet.begin(), prism_tet.end(), char(1)));
      // Feature edges from a sliding top to the mesh above (a ridge
      // between two walls) now start at its new vertex; the column edge
      // between them is on that ridge too.
      for (std::size_t j = 0; j < created_vertex.size(); ++j) {
        const Column& c = columns[placeholder_column[j]];
        if (c.slide.size() < 2) continue;
        mesh.ball(created_vertex[j], ctx.ball);
        link_of(mesh, created_vertex[j], ctx.ball, link);
        for (Index w : link) {
          if (w < layer_vertex.size() && layer_vertex[w]) continue;
          if (!mesh.is_feature_edge(c.top, w)) continue;
          const int ref = mesh.feature_edge_ref(c.top, w);
          mesh.remove_feature_edge(c.top, w);
          mesh.add_feature_edge(created_vertex[j], w, ref);
          mesh.add_feature_edge(c.top, created_vertex[j], ref);
        }
      }
      for (std::size_t j = 0; j < created_vertex.size(); ++j) {
        Column& c = columns[placeholder_column[j]];
        const Index v = created_vertex[j];
        ctx.set_metric(v, field.at(mesh.point(v)));
        const Index src[1] = {c.top};
        const double w[1] = {1.0};
        ctx.interpolate_fields(v, src, w);
        mark_layer_vertex(v);
        column_edges[edge_key(c.top, v)] = 1;
        c.top = v;
        r.column_vertices[c.root].push_back(v);
        new_vertices.push_back(v);
        ++inserted;
      }
      return;
    }
  };
  for (int k = 1; k <= opt.law.layers; ++k) {
    const double y = opt.law.layer_height(k);
    std::size_t inserted = 0, on_edge = 0, in_star = 0;
    new_vertices.clear();
    std::size_t prism_count = 0;
    if (opt.method == Boundary_layer_method::prisms) {
      advance_front(k, y, inserted, prism_count);
    } else {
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
        // The room above: where the ray T + s n leaves the ball of the top.
        mesh.ball(c.top, ctx.ball);
        const Vector_3 T = mesh.point(c.top);
        const double rise = y - (T - P).dot(c.n), room = ray_exit(mesh, ctx.ball, c.top, T, c.n);
        if (!(rise <= opt.max_split_parameter * room)) {
          stop(c, k, "the mesh above the column is at height " + std::to_string((T - P).dot(c.n) + room) +
                         ", too close to the layer height " + std::to_string(y) + ": the layer would collide with the mesh above");
          continue;
        }
        // The edges going up, closest to n first.
        link_of(mesh, c.top, ctx.ball, link);
        candidates.clear();
        for (Index w : link) {
          if (w < layer_vertex.size() && layer_vertex[w]) continue;
          const Vector_3 e = mesh.point(w) - T;
          if (!(e.dot(c.n) > 0.0)) continue;
          candidates.push_back({e.dot(c.n) / e.norm(), w});
        }
        std::sort(candidates.begin(), candidates.end(), std::greater<>());
        // The split of the edge closest to ∇Φ with the new point already on ∇Φ
        // (split and alignment in one cavity) when that keeps every tet
        // positive, else the next closest edges within max_angle, each split
        // at most max_split_parameter along it.
        bool on_boundary = false;
        Index v = invalid_index;
        for (const auto& [cs, w] : candidates) {
          if (cs < cos_max) break;
          const Vector_3 e = mesh.point(w) - T;
          if (rise / e.dot(c.n) > opt.max_split_parameter) continue;
          v = split_edge_at(ctx, cavity, c.top, w, target, on_boundary);
          if (v != invalid_index) break;
        }
        // Else the point on ∇Φ inserted in the star of the column's top: the
        // column edge is then exactly along ∇Φ too. A point off ∇Φ is never
        // inserted: the column stops.
        if (v != invalid_index) {
          ++on_edge;
        } else {
          v = insert_in_star(ctx, cavity, c.top, target);
          if (v != invalid_index) ++in_star;
        }
        if (v == invalid_index) {
          const bool best_on_boundary = !candidates.empty() && edge_on_boundary(ctx, c.top, candidates.front().second);
          stop(c, k, "the point on grad phi at " + format_point(target) + " cannot be inserted without an invalid tet" +
                         (best_on_boundary ? " (the edge closest to grad phi lies on a boundary patch)" : ""));
          continue;
        }
        mark_layer_vertex(v);
        ++inserted;
        column_edges[edge_key(c.top, v)] = 1;
        c.top = v;
        r.column_vertices[c.root].push_back(v);
        new_vertices.push_back(v);
      }
    }
    // Swaps in M_bl around the new layer (column edges kept); a few rounds.
    for (int round = 0; round < opt.swap_passes; ++round) {
      std::size_t swapped = 0;
      for (Index v : new_vertices) {
        mesh.ball(v, ctx.ball);
        link_of(mesh, v, ctx.ball, link);
        for (Index w : link) {
          if (column_edges.count(edge_key(v, w))) continue;
          // The prisms' edges stay: only edges to the mesh above are offered.
          if (opt.method == Boundary_layer_method::prisms && w < layer_vertex.size() && layer_vertex[w]) continue;
          if (remove_edge(ctx, cavity, v, w)) ++swapped;
        }
      }
      r.swaps += swapped;
      if (!swapped) break;
    }
    r.inserted.push_back(inserted);
    r.split_on_edge.push_back(on_edge);
    r.inserted_in_star.push_back(in_star);
    r.prism_tets.push_back(prism_count);
    if (inserted == columns.size()) r.layers_complete = k;
    if (inserted == 0) break;
  }
  // The layer tets' quality in M_bl.
  {
    std::vector<std::uint8_t> on_column(mesh.vertex_capacity(), 0);
    for (const auto& [root, col] : r.column_vertices)
      for (Index v : col) on_column[v] = 1;
    double sum = 0.0, worst = 1.0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto tv = mesh.tet_vertices(t);
      if (!(on_column[tv[0]] && on_column[tv[1]] && on_column[tv[2]] && on_column[tv[3]])) continue;
      const double q = ctx.quality(tv);
      ++r.layer_tets;
      sum += q, worst = std::min(worst, q);
      if (q < 0.1) ++r.layer_tets_below_0_1;
    }
    if (r.layer_tets) r.layer_quality_min = worst, r.layer_quality_mean = sum / double(r.layer_tets);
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
  /// The layers as prisms: a body triangle's three columns between two
  /// consecutive levels. Aspect: the mean length of the prism's 6 triangle
  /// edges over the mean of its 3 column edges (≫ 1 in thin layers). Skew:
  /// the largest angle between a column edge and the normal of the prism's
  /// bottom triangle, in degrees (0: a right prism).
  std::size_t prisms = 0;
  double prism_aspect_median = 0.0, prism_aspect_max = 0.0;
  double prism_skew_mean_degrees = 0.0, prism_skew_max_degrees = 0.0, prism_skew_p99_degrees = 0.0;
  /// Steps: over the body's edges, the difference of the layer counts of
  /// their two columns; the largest, and the edges where it is more than one.
  int largest_step_layers = 0;
  std::size_t steps_over_one_layer = 0;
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
  std::set<std::pair<Index, Index>> body_edges;
  for (const auto& tri : r.body_triangles)
    for (int j = 0; j < 3; ++j) body_edges.insert(std::minmax(tri[j], tri[(j + 1) % 3]));
  for (const auto& [a, b] : body_edges) {
    const auto ia = r.column_vertices.find(a), ib = r.column_vertices.find(b);
    if (ia == r.column_vertices.end() || ib == r.column_vertices.end()) continue;
    const int step = std::abs(int(ia->second.size()) - int(ib->second.size()));
    m.largest_step_layers = std::max(m.largest_step_layers, step);
    if (step > 1) ++m.steps_over_one_layer;
  }
  std::vector<double> aspects, skews;
  for (const auto& tri : r.body_triangles) {
    const std::vector<Index>* col[3];
    bool all = true;
    for (int j = 0; j < 3; ++j) {
      const auto it = r.column_vertices.find(tri[j]);
      all = all && it != r.column_vertices.end();
      if (all) col[j] = &it->second;
    }
    if (!all) continue;
    const std::size_t levels = std::min({col[0]->size(), col[1]->size(), col[2]->size()});
    for (std::size_t k = 1; k < levels; ++k) {
      Vector_3 lo[3], hi[3];
      for (int j = 0; j < 3; ++j) lo[j] = mesh.point((*col[j])[k - 1]), hi[j] = mesh.point((*col[j])[k]);
      double in_plane = 0.0, up = 0.0;
      for (int j = 0; j < 3; ++j)
        in_plane += (lo[(j + 1) % 3] - lo[j]).norm() + (hi[(j + 1) % 3] - hi[j]).norm(), up += (hi[j] - lo[j]).norm();
      const Vector_3 nb = (lo[1] - lo[0]).cross(lo[2] - lo[0]);
      if (!(up > 0.0) || !(nb.norm() > 0.0)) continue;
      double skew = 0.0;
      for (int j = 0; j < 3; ++j) {
        const Vector_3 e = hi[j] - lo[j];
        skew = std::max(skew, std::acos(std::clamp(std::abs(e.dot(nb)) / (e.norm() * nb.norm()), 0.0, 1.0)) * 180.0 /
                                  std::numbers::pi);
      }
      aspects.push_back((in_plane / 6.0) / (up / 3.0));
      skews.push_back(skew);
    }
  }
  m.prisms = aspects.size();
  if (m.prisms) {
    std::sort(aspects.begin(), aspects.end());
    std::sort(skews.begin(), skews.end());
    m.prism_aspect_median = aspects[aspects.size() / 2], m.prism_aspect_max = aspects.back();
    double sum = 0.0;
    for (double x : skews) sum += x;
    m.prism_skew_mean_degrees = sum / double(skews.size()), m.prism_skew_max_degrees = skews.back();
    m.prism_skew_p99_degrees = skews[std::min(skews.size() - 1, std::size_t(0.99 * double(skews.size())))];
  }
  return m;
}

/// A measure that needs no report, for any mesh (the layer route's or the
/// metric route's): from every body vertex P, walk up the edges within
/// `angle_tolerance_degrees` of the body's normal n_P at P (area-weighted, on
/// the side of ∇Φ; body vertices on ridges are left out), each step taking the edge
/// closest in angle, while the height (x − P)·n_P stays within 1.2 y_K. The
/// steps are the wall-aligned cells of P's column.
struct Wall_column_measures {
  std::size_t body_vertices = 0;   ///< measured: the body vertices off ridges
  std::size_t ridge_vertices = 0;  ///< left out: a body triangle's normal is more than 30° from the vertex normal
  std::size_t full_columns = 0;     ///< body vertices with ≥ K aligned cells below 1.2 y_K
  double mean_cells = 0.0;          ///< aligned cells per body vertex (at most 2K counted)
  double median_first_height = 0.0; ///< of the first aligned cell, (W₁ − P)·n_P (0: none)
  std::size_t no_first_cell = 0;    ///< body vertices without an aligned edge going up
  std::size_t layer_vertices = 0;   ///< vertices off the body with Φ ≤ 1.2 y_K
};

template <Remeshable_mesh_3 Mesh>
Wall_column_measures measure_wall_columns(const Mesh& mesh, std::span<const int> body_ids, const Boundary_layer_law& law,
                                          double angle_tolerance_degrees = 15.0) {
  Wall_column_measures m;
  const Body_surface body(mesh, body_ids);
  const Distance_map map = distance_map(mesh, body);
  const double thickness = law.layer_height(law.layers), cos_tol = std::cos(angle_tolerance_degrees * std::numbers::pi / 180.0);
  std::vector<std::uint8_t> on_body(mesh.vertex_capacity(), 0);
  for (Index p : body.vertices()) on_body[p] = 1;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v) && !on_body[v] && map.is_near(v) && map.phi[v] <= 1.2 * thickness) ++m.layer_vertices;
  const auto around = boundary_layer_detail::body_triangles_around(body, mesh.vertex_capacity());
  std::vector<Index> ball, link;
  std::vector<double> first;
  std::size_t cells_total = 0;
  for (Index p : body.vertices()) {
    ++m.body_vertices;
    const Vector_3 g = map.gradient[p];
    if (!(g.norm() > 1e-12)) {
      ++m.no_first_cell;
      continue;
    }
    // n_P: the body's vertex normal (area-weighted, into the domain), the
    // same for any volume mesh on the body.
    // Body vertices on ridges are left out: their normal is a convention.
    Vector_3 n;
    const bool smooth = boundary_layer_detail::body_vertex_normal(body, around[p], g, n);
    const Vector_3 P = mesh.point(p);
    if (!smooth) {
      --m.body_vertices;
      ++m.ridge_vertices;
      continue;
    }
    Index top = p;
    int cells = 0;
    while (cells < 2 * law.layers) {
      mesh.ball(top, ball);
      link_of(mesh, top, ball, link);
      const Vector_3 T = mesh.point(top);
      Index best = invalid_index;
      double best_cos = cos_tol;
      for (Index w : link) {
        const Vector_3 e = mesh.point(w) - T;
        const double c = e.dot(n) / e.norm();
        if (c >= best_cos && (mesh.point(w) - P).dot(n) <= 1.2 * thickness) best = w, best_cos = c;
      }
      if (best == invalid_index) break;
      if (cells == 0) first.push_back((mesh.point(best) - P).dot(n));
      ++cells;
      top = best;
    }
    if (cells == 0) ++m.no_first_cell;
    if (cells >= law.layers) ++m.full_columns;
    cells_total += cells;
  }
  if (m.body_vertices) m.mean_cells = double(cells_total) / double(m.body_vertices);
  if (!first.empty()) {
    std::nth_element(first.begin(), first.begin() + first.size() / 2, first.end());
    m.median_first_height = first[first.size() / 2];
  }
  return m;
}

/// What `ar3 layers` prints: the counts, each layer, the measures, and the first stops.
inline std::string boundary_layer_summary(const Boundary_layer_report& r, const Boundary_layer_measures& m,
                                          const Boundary_layer_law& law, std::size_t stops_shown = 10) {
  std::ostringstream o;
  o << r.layers_complete << " of " << r.layers_requested << " layers complete at " << r.columns << " body vertices, "
    << (r.vertices_after - r.vertices_before) << " vertices and " << (long long)(r.tets_after) - (long long)(r.tets_before)
    << " tets added (" << r.tets_before << " -> " << r.tets_after << "), " << r.swaps << " swaps, " << r.seconds << " s\n";
  for (std::size_t k = 0; k < r.inserted.size(); ++k) {
    o << "  layer " << k + 1 << ": height " << law.layer_height(int(k) + 1) << ", " << r.inserted[k] << " points on the column lines";
    if (r.prism_tets[k]) o << ", " << r.prism_tets[k] << " prism tets\n";
    else o << " (" << r.split_on_edge[k] << " splitting an edge going up, " << r.inserted_in_star[k] << " in the star of the column top)\n";
  }
  o << "  layer tets (all vertices on columns): " << r.layer_tets << ", quality in M_bl min " << r.layer_quality_min
    << " mean " << r.layer_quality_mean << ", " << r.layer_tets_below_0_1 << " below 0.1\n";
  o << "  heights within 20 % of h0 q^k: " << m.heights_within << " of " << m.columns_measured
    << " full columns (worst " << m.worst_height_error * 100 << " %); column edges within 15 deg of grad phi: "
    << m.column_edges_aligned << " of " << m.column_edges << " (worst " << m.worst_column_angle_degrees << " deg)\n";
  if (r.body_edges_split) o << "  interior edges between two body vertices split first: " << r.body_edges_split << "\n";
  o << "  full columns: " << r.columns - r.stops.size() << " of " << r.columns << "; prisms: " << m.prisms
    << ", aspect (in-plane / height) median " << m.prism_aspect_median << " max " << m.prism_aspect_max
    << ", skew (column edge to bottom normal) mean " << m.prism_skew_mean_degrees << " deg, 99 % below "
    << m.prism_skew_p99_degrees << " deg, max " << m.prism_skew_max_degrees << " deg; steps between neighbouring columns: largest "
    << m.largest_step_layers << " layers, " << m.steps_over_one_layer << " body edges over one layer\n";
  const std::size_t shown = std::min(r.stops.size(), stops_shown);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& s = r.stops[i];
    o << "  stopped: layer " << s.layer << " at body vertex " << s.body_vertex + 1 << ", top "
      << boundary_layer_detail::format_point(s.point) << ": " << s.reason << "\n";
  }
  if (r.stops.size() > shown) o << "  ... " << r.stops.size() - shown << " more columns stopped\n";
  return o.str();
}

/// One line on the wall-aligned columns.
inline std::string wall_column_summary(const Wall_column_measures& w, const Boundary_layer_law& law,
                                       double angle_tolerance_degrees = 15.0) {
  std::ostringstream o;
  o << "wall columns (edges within " << angle_tolerance_degrees << " deg of the body normal, below 1.2 x the thickness "
    << law.layer_height(law.layers) << "): " << w.full_columns << " of " << w.body_vertices
    << " body vertices off ridges (" << w.ridge_vertices << " on ridges left out) with >= "
    << law.layers << " cells, " << w.mean_cells << " cells per body vertex, first cell " << w.median_first_height
    << " (median; h0 " << law.h0 << "), " << w.no_first_cell << " without an aligned edge up; " << w.layer_vertices
    << " vertices within the thickness\n";
  return o.str();
}

inline std::string wall_column_json(const Wall_column_measures& w) {
  std::ostringstream j;
  j.precision(12);
  j << "{\"body_vertices\": " << w.body_vertices << ", \"ridge_vertices\": " << w.ridge_vertices << ", \"full_columns\": " << w.full_columns
    << ", \"mean_cells\": " << w.mean_cells << ", \"median_first_height\": " << w.median_first_height
    << ", \"no_first_cell\": " << w.no_first_cell << ", \"layer_vertices\": " << w.layer_vertices << "}";
  return j.str();
}

/// The stops counted by reason (the text before its first ':' or number) and layer, as a JSON object.
inline std::string stop_reasons_json(const Boundary_layer_report& r) {
  std::map<std::string, std::size_t> count;
  for (const auto& s : r.stops) {
    std::string why = s.reason;
    if (why.find("would invert a tet") != std::string::npos) why = "a tet of the mesh above would invert";
    else if (why.find("another part of the body is nearer") != std::string::npos) why = "another part of the body is nearer";
    else if (why.find("is on boundary patch") != std::string::npos) why = "the top is on a wall that is not body";
    else if (why.find("medial axis") != std::string::npos) why = "the medial axis";
    else if (why.find("would not conform") != std::string::npos) why = "the prisms would not conform";
    else if (why.find("tapered") != std::string::npos) why = "tapered next to a stopped column";
    count[why + ", layer " + std::to_string(s.layer)]++;
  }
  std::string j = "{";
  for (const auto& [why, n] : count) j += (j.size() > 1 ? ", \"" : "\"") + why + "\": " + std::to_string(n);
  return j + "}";
}

/// The JSON record of a layer run (benchmark/boundary_layers.sh).
inline std::string boundary_layer_json(const std::string& input, const Boundary_layer_report& r,
                                       const Boundary_layer_measures& m, const Wall_column_measures& w,
                                       const Boundary_layer_law& law, bool valid) {
  std::ostringstream j;
  j.precision(12);
  std::size_t on_edge = 0, in_star = 0;
  for (std::size_t k = 0; k < r.inserted.size(); ++k) on_edge += r.split_on_edge[k], in_star += r.inserted_in_star[k];
  std::string escaped;
  for (char c : input) escaped += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  j << "{\n  \"input\": \"" << escaped << "\",\n  \"h0\": " << law.h0 << ",\n  \"growth\": " << law.growth
    << ",\n  \"layers_requested\": " << r.layers_requested << ",\n  \"layers_complete\": " << r.layers_complete
    << ",\n  \"columns\": " << r.columns << ",\n  \"vertices_before\": " << r.vertices_before
    << ",\n  \"vertices_after\": " << r.vertices_after << ",\n  \"tets_before\": " << r.tets_before
    << ",\n  \"tets_after\": " << r.tets_after << ",\n  \"swaps\": " << r.swaps << ",\n  \"seconds\": " << r.seconds
    << ",\n  \"split_on_edge\": " << on_edge << ",\n  \"inserted_in_star\": " << in_star
    << ",\n  \"pushed_rounds\": " << r.pushed_rounds << ",\n  \"layer_tets\": " << r.layer_tets
    << ",\n  \"layer_quality_min\": " << r.layer_quality_min << ",\n  \"layer_quality_mean\": " << r.layer_quality_mean
    << ",\n  \"layer_tets_below_0_1\": " << r.layer_tets_below_0_1
    << ",\n  \"columns_measured\": " << m.columns_measured << ",\n  \"heights_within_20_percent\": " << m.heights_within
    << ",\n  \"worst_height_error\": " << m.worst_height_error << ",\n  \"column_edges\": " << m.column_edges
    << ",\n  \"column_edges_within_15_degrees\": " << m.column_edges_aligned
    << ",\n  \"worst_column_angle_degrees\": " << m.worst_column_angle_degrees << ",\n  \"stops\": " << r.stops.size()
    << ",\n  \"full_columns\": " << r.columns - r.stops.size() << ",\n  \"body_edges_split\": " << r.body_edges_split
    << ",\n  \"prisms\": " << m.prisms << ",\n  \"prism_aspect_median\": " << m.prism_aspect_median
    << ",\n  \"prism_aspect_max\": " << m.prism_aspect_max << ",\n  \"prism_skew_mean_degrees\": " << m.prism_skew_mean_degrees
    << ",\n  \"prism_skew_p99_degrees\": " << m.prism_skew_p99_degrees
    << ",\n  \"prism_skew_max_degrees\": " << m.prism_skew_max_degrees
    << ",\n  \"largest_step_layers\": " << m.largest_step_layers << ",\n  \"steps_over_one_layer\": " << m.steps_over_one_layer
    << ",\n  \"stop_reasons\": " << stop_reasons_json(r)
    << ",\n  \"wall_columns\": " << wall_column_json(w)
    << ",\n  \"valid\": " << (valid ? "true" : "false") << "\n}\n";
  return j.str();
}

// ---- frozen layers: marked in the files, kept by later adaptations -------

// boundary_layer_vertex_ref and max_boundary_layers: io/prism_layers.h.

/// The mesh's data with its layers marked (the vertex references above).
inline Mesh_data mark_boundary_layers(const Tet_mesh_3& mesh, const Boundary_layer_report& r) {
  std::vector<Index> old_to_new;
  Mesh_data d = mesh.to_mesh_data(&old_to_new);
  for (const auto& [root, col] : r.column_vertices)
    for (std::size_t k = 0; k < col.size() && k <= std::size_t(max_boundary_layers); ++k)
      if (col[k] < old_to_new.size() && old_to_new[col[k]] != invalid_index)
        d.point_refs[old_to_new[col[k]]] = boundary_layer_vertex_ref + int(k);
  return d;
}

/// Per vertex, its level in the layers (from its reference), or -1.
inline int boundary_layer_level(const Tet_mesh_3& mesh, Index v) {
  const int ref = mesh.vertex_ref(v);
  return ref >= boundary_layer_vertex_ref && ref <= boundary_layer_vertex_ref + max_boundary_layers
             ? ref - boundary_layer_vertex_ref
             : -1;
}

/// Whether tet t is a layer tet: its vertices are all marked, at two
/// consecutive levels.
inline bool is_boundary_layer_tet(const Tet_mesh_3& mesh, Index t) {
  int lo = max_boundary_layers + 1, hi = -1;
  for (Index v : mesh.tet_vertices(t)) {
    const int k = boundary_layer_level(mesh, v);
    if (k < 0) return false;
    lo = std::min(lo, k), hi = std::max(hi, k);
  }
  return hi == lo + 1;
}

inline std::size_t count_boundary_layer_tets(const Tet_mesh_3& mesh) {
  std::size_t n = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && is_boundary_layer_tet(mesh, t)) ++n;
  return n;
}

/// What adapt_above_boundary_layers() did besides the engine's report.
struct Frozen_layers_report {
  std::size_t layer_tets = 0;  ///< kept as they are
  std::size_t interface_faces = 0;  ///< faces between the layers and the mesh above (frozen)
};

/// adapt() above the layers: the layer tets (is_boundary_layer_tet) are one
/// part, kept as it is; the tets above another, adapted by the serial engine
/// with its interface to the layers frozen (parallel/partition.h:
/// extract_part, merge_parts; Adapt_parameters::frozen_patches), the one
/// mechanism of the partitioned driver's part interfaces. The layers' points,
/// tets and references come out unchanged. Without layer tets it is adapt().
/// The metric is evaluated (bounded, graded over the whole mesh when
/// p.hgrad > 1) at the vertices first, as by the partitioned driver.
template <Metric_field_3 Field>
Adapt_report adapt_above_boundary_layers(Tet_mesh_3& mesh, const Field& field, const Adapt_parameters& p = {},
                                         std::vector<Metric_3>* final_metrics = nullptr,
                                         std::vector<Vertex_field>* vertex_fields = nullptr,
                                         Frozen_layers_report* frozen = nullptr) {
  std::vector<int> part_of_tet(mesh.tet_capacity(), 1);
  std::size_t layer_tets = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && is_boundary_layer_tet(mesh, t)) part_of_tet[t] = 0, ++layer_tets;
  if (frozen) frozen->layer_tets = layer_tets;
  if (!layer_tets) return adapt(mesh, field, p, {}, final_metrics, vertex_fields);
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Error("adapt: sizes must satisfy 0 <= hmin <= hmax, got hmin = " + std::to_string(p.hmin) +
                ", hmax = " + std::to_string(p.hmax));
  const Bounded_metric_field<Field> bounded(field, p.hmin, p.hmax, p.max_anisotropy);
  const bool graded = p.hgrad > 1.0;
  Adapt_report report;
  std::vector<Metric_3> metrics = whole_mesh_vertex_metrics(mesh, field, p, &report.gradation_sweeps);
  const std::vector<std::vector<Index>> tets = tets_of_parts(mesh, part_of_tet, 2);
  const std::vector<Vertex_field>* fields = vertex_fields && !vertex_fields->empty() ? vertex_fields : nullptr;
  std::vector<Mesh_part> part(2);
  for (int k = 0; k < 2; ++k) part[std::size_t(k)] = extract_part(mesh, part_of_tet, k, tets[std::size_t(k)], metrics, fields);
  part[0].adapt = false;
  if (frozen) frozen->interface_faces = part[1].cut_faces;
  Adapt_parameters pp = p;
  pp.hgrad = 0.0, pp.hmin = 0.0, pp.hmax = std::numeric_limits<double>::infinity(), pp.max_anisotropy = 0.0;
  pp.parts = 1;
  pp.frozen_patches.push_back(part_interface_patch);
  std::sort(pp.frozen_patches.begin(), pp.frozen_patches.end());
  pp.frozen_patches.erase(std::unique(pp.frozen_patches.begin(), pp.frozen_patches.end()), pp.frozen_patches.end());
  std::vector<Metric_3> out;
  std::vector<Vertex_field>* part_fields = part[1].fields.empty() ? nullptr : &part[1].fields;
  auto run_with = [&](const auto& interpolator) {
    const parallel_detail::Part_metric_field<std::decay_t<decltype(interpolator)>> pf(interpolator, part[1].metrics);
    const Adapt_report r = adapt(part[1].mesh, pf, pp, {}, &out, part_fields);
    const std::size_t sweeps = report.gradation_sweeps;
    report = r;
    report.gradation_sweeps += sweeps;
  };
  if (graded) run_with(Vertex_metric_field());
  else run_with(bounded);
  part[1].metrics = std::move(out);
  Merged_parts merged;
  mesh = merge_parts(part, mesh, merged);
  if (final_metrics) *final_metrics = std::move(merged.metrics);
  if (fields) *vertex_fields = std::move(merged.fields);
  return report;
}

}  // namespace Anisotropic_remeshing_3

#endif
