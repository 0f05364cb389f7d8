// Anisotropic_remeshing_3 — boundary layers: the local operations the layer
// generator of boundary_layers.h is made of (split of an edge at a given
// point, insertion in a star, a vertex moved towards a target, the room above
// a column's top, the walls around a rim vertex), in boundary_layer_detail.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_OPERATIONS_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_OPERATIONS_H

#include <Anisotropic_remeshing_3/boundary_layers/layer_report.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/collapse_edge.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/smooth_vertex.h>
#include <Anisotropic_remeshing_3/operators/split_edge.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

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

/// Splits interior edge (a, b) with the new vertex at p by the engine's split
/// (split_edge() with Split_options::at, no quality rule: the layer's swaps
/// follow). Returns the new vertex, or invalid_index when the edge is on the
/// boundary (then `on_boundary`) or a new tet would not be positive (exact
/// predicates) or not conform.
template <class Context>
Index split_edge_at(Context& ctx, Cavity& cavity, Index a, Index b, const Vector_3& p, bool& on_boundary) {
  on_boundary = edge_on_boundary(ctx, a, b);
  if (on_boundary || ctx.shell.empty()) return invalid_index;
  return split_edge(ctx, cavity, a, b, ctx.shell.front(), {.at = p, .check_quality = false});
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
  ctx.after_split(v, src, bary);
  ++ctx.counts().splits;
  return v;
}

/// Moves interior vertex v towards `target` (fractions 1, ½, ¼) by the
/// engine's trial move (operators/smooth_vertex.h: every tet of its ball
/// stays positive by exact predicates, and a Move_vetoing_mesh_3 accepts;
/// the metric at the new place from the old tet holding it, the visitors
/// told). Returns the fraction reached (0: not moved).
template <class Context>
double move_vertex_towards(Context& ctx, Index v, const Vector_3& target) {
  auto& mesh = ctx.mesh();
  if (mesh.vertex_class(v) != Vertex_class::interior) return 0.0;
  mesh.ball(v, ctx.ball);
  const Vector_3 x = mesh.point(v);
  for (double f : {1.0, 0.5, 0.25}) {
    const Vector_3 p = x + f * (target - x);
    if (!move_keeps_ball_valid(ctx, v, p)) continue;
    // Every ball tet stays positive: p is in the ball, in the tet where its
    // barycentric weights are all (nearly) non-negative.
    Index host = invalid_index;
    std::array<double, 4> w{};
    double best_min = -1e300;
    for (Index t : ctx.ball) {
      const auto tv = mesh.tet_vertices(t);
      const auto wt = barycentric(p, mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3]));
      const double mn = std::min({wt[0], wt[1], wt[2], wt[3]});
      if (mn > best_min) best_min = mn, host = t, w = wt;
      if (mn >= 0.0) break;
    }
    if (host == invalid_index) continue;
    double sum = 0.0;
    for (double& wi : w) wi = std::max(0.0, wi), sum += wi;
    if (!(sum > 0.0)) continue;
    for (double& wi : w) wi /= sum;
    const std::array<Index, 4> hv = mesh.tet_vertices(host);
    commit_move(ctx, v, p, moved_vertex_metric(ctx, v, p, hv, w), hv, w);
    return f;
  }
  return 0.0;
}

/// Makes room above a layer where pushing did not, by the engine's
/// operators. First the tets of the mesh above that would invert
/// (`stuck`): each of their edges whose shell holds no prism tet (`below`)
/// is offered to edge removal (remove_edge(), kept if the worst quality in
/// M_bl rises: a flat tet over two front triangles, all four vertices
/// column tops, goes). Then, if none went, each vertex of the mesh above in
/// `offenders` (in a tet the layer would invert), interior and still there,
/// is collapsed by collapse_edge() onto its neighbour farthest from the
/// body (Φ, a far vertex first) that is no layer vertex, so the tets that
/// blocked the layer go and the ones that replace them reach farther up;
/// for the collapse the acceptance rule is relaxed (any positive result;
/// the layer's swaps in M_bl follow) and the length bound lifted. Returns
/// the edges removed and the vertices collapsed.
template <class Context>
std::pair<std::size_t, std::size_t> make_room_above(Context& ctx, Cavity& cavity, const Distance_map& map,
                                                    const std::vector<std::uint8_t>& layer_vertex,
                                                    const std::vector<std::uint8_t>& below, std::vector<Index> stuck,
                                                    std::vector<Index> offenders) {
  auto& mesh = ctx.mesh();
  auto is_layer = [&](Index v) { return v < layer_vertex.size() && layer_vertex[v]; };
  auto phi = [&](Index v) { return map.is_near(v) ? map.phi[v] : std::numeric_limits<double>::infinity(); };
  std::size_t removed = 0;
  std::sort(stuck.begin(), stuck.end());
  stuck.erase(std::unique(stuck.begin(), stuck.end()), stuck.end());
  std::vector<std::pair<Index, Index>> edges;
  for (Index t : stuck) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    for (const auto& ev : tet_edge_vertices) edges.push_back(std::minmax(tv[ev[0]], tv[ev[1]]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) {
    if (!mesh.is_vertex_alive(a) || !mesh.is_vertex_alive(b)) continue;
    mesh.shell(a, b, ctx.shell, invalid_index);
    if (ctx.shell.empty() ||
        std::any_of(ctx.shell.begin(), ctx.shell.end(), [&](Index t) { return t < below.size() && below[t]; }))
      continue;
    if (remove_edge(ctx, cavity, a, b)) ++removed;
  }
  if (removed) return {removed, 0};
  std::sort(offenders.begin(), offenders.end());
  offenders.erase(std::unique(offenders.begin(), offenders.end()), offenders.end());
  const Quality_acceptance kept = ctx.acceptance();
  ctx.acceptance() = {std::numeric_limits<double>::infinity(), 0.0};
  std::size_t collapsed = 0;
  std::vector<Index> link;
  std::vector<std::pair<double, Index>> towards;
  for (Index x : offenders) {
    if (!mesh.is_vertex_alive(x) || is_layer(x) || mesh.vertex_class(x) != Vertex_class::interior || ctx.frozen(x)) continue;
    mesh.ball(x, ctx.ball);
    link.clear();
    for (Index t : ctx.ball)
      for (Index w : mesh.tet_vertices(t))
        if (w != x) link.push_back(w);
    std::sort(link.begin(), link.end());
    link.erase(std::unique(link.begin(), link.end()), link.end());
    towards.clear();
    for (Index w : link)
      if (!is_layer(w)) towards.push_back({-phi(w), w});
    std::sort(towards.begin(), towards.end());
    for (const auto& cand : towards)
      if (collapse_edge(ctx, cavity, x, cand.second, {.max_new_length = std::numeric_limits<double>::infinity()})) {
        ++collapsed;
        break;
      }
  }
  ctx.acceptance() = kept;
  return {0, collapsed};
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
    const auto body_ptr = std::make_shared<const Body_surface>(mesh, opt.body);
    const Body_surface& body = *body_ptr;
    const auto map_ptr = std::make_shared<const Distance_map>(distance_map(mesh, body));
    const Boundary_layer_metric_field field(body_ptr, map_ptr, opt.law, hmax);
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

}  // namespace Anisotropic_remeshing_3

#endif
