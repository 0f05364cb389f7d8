// Anisotropic_remeshing_3 — edge collapse: vertex a is removed and its ball
// re-attached to vertex b; the shell of (a, b) disappears.
//
// Checks, in order of cost: the rank rule (a may only move onto a vertex of
// equal or higher rank, along a ridge or within a patch), the link condition
// (vertices and edges adjacent to both a and b belong to the shell, so no
// duplicate edge, face or tet appears; on the surface, vertices joined to both
// by surface edges make surface triangles with them, so the surface does not
// pinch), new edge lengths (no edge longer than the split bound, or collapse
// and split would undo each other), exact orientation of every re-attached
// tet, the 45° rule on boundary triangle normals, the quality acceptance rule,
// and the conformity of the cavity.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_COLLAPSE_EDGE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_COLLAPSE_EDGE_H

#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>

#include <algorithm>
#include <cmath>

namespace Anisotropic_remeshing_3 {

struct Collapse_options {
  double max_new_length = 1.6;  ///< refuse if an edge at b would get longer
  double min_normal_cosine = 0.70710678118654752;  ///< cos 45°, boundary normals
};

/// May vertex a move onto b along edge (a, b) by the rank rule?
template <class Mesh>
bool collapse_keeps_topology(const Mesh& mesh, const std::vector<Index>& shell, Index a, Index b) {
  const Vertex_class ca = mesh.vertex_class(a), cb = mesh.vertex_class(b);
  if (ca == Vertex_class::corner || int(ca) > int(cb)) return false;
  if (ca == Vertex_class::ridge) return mesh.is_feature_edge(a, b);
  if (ca == Vertex_class::surface) {
    if (mesh.is_feature_edge(a, b)) return false;
    // (a, b) must lie on a's patch: one of the shell faces through it is a patch face.
    for (Index t : shell) {
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i)
        if (tv[i] != a && tv[i] != b && mesh.face_patch(t, i) != no_patch) return true;
    }
    return false;
  }
  // Interior a: the edge must not join a to the boundary through a boundary
  // face of the shell (impossible for an interior vertex), nothing else to check.
  return true;
}

/// The link condition on the surface (outer boundary and interfaces): a
/// vertex x joined to both a and b by surface edges must make a surface
/// triangle (a, b, x) with them. Otherwise the triangle (a, b, x) is an inner
/// face whose three edges lie on the surface (a tunnel, as across a layer one
/// tet thick), and the collapse merges a–x into b–x: an edge of four surface
/// triangles, the surface pinched there (the tet link condition cannot see it,
/// x is a vertex of the shell). `ball_a` and `ball_b` are the balls of a and b.
template <class Mesh>
bool surface_link_condition(const Mesh& mesh, const std::vector<Index>& ball_a, const std::vector<Index>& ball_b,
                            Index a, Index b) {
  static thread_local std::vector<Index> around_a, around_b, apexes;
  around_a.clear(), around_b.clear(), apexes.clear();
  // The vertices joined to v by a surface edge (both others of each surface
  // face through v); with v = a, the apexes of the surface faces through (a, b).
  auto surface_neighbours = [&](const std::vector<Index>& ball, Index v, std::vector<Index>& out, bool with_apexes) {
    for (Index t : ball) {
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i) {
        if (tv[i] == v || (mesh.neighbor(t, i) != invalid_index && mesh.face_patch(t, i) == no_patch)) continue;
        const auto& f = tet_face_vertices[i];
        bool has_b = false;
        for (int k = 0; k < 3; ++k) has_b = has_b || tv[f[k]] == b;
        for (int k = 0; k < 3; ++k) {
          const Index w = tv[f[k]];
          if (w == v) continue;
          out.push_back(w);
          if (with_apexes && has_b && w != b) apexes.push_back(w);
        }
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  surface_neighbours(ball_a, a, around_a, true);
  if (around_a.empty()) return true;  // a is off the surface: the surface does not change
  surface_neighbours(ball_b, b, around_b, false);
  std::sort(apexes.begin(), apexes.end());
  std::size_t i = 0, j = 0;
  while (i < around_a.size() && j < around_b.size()) {
    if (around_a[i] < around_b[j]) ++i;
    else if (around_b[j] < around_a[i]) ++j;
    else {
      const Index x = around_a[i];
      if (x != a && x != b && !std::binary_search(apexes.begin(), apexes.end(), x)) return false;
      ++i, ++j;
    }
  }
  return true;
}

/// Collapses a onto b if every check passes. Returns true on success.
template <class Context>
bool collapse_edge(Context& ctx, Cavity& cavity, Index a, Index b, const Collapse_options& opt = {}) {
  auto& mesh = ctx.mesh();
  if (ctx.frozen(a)) return false;  // a frozen vertex is never removed (its faces' edges then stay too)
  mesh.ball(a, ctx.ball);
  ctx.shell.clear();
  for (Index t : ctx.ball)
    if (mesh.local_index(t, b) >= 0) ctx.shell.push_back(t);
  if (ctx.shell.empty()) return false;
  if (!collapse_keeps_topology(mesh, ctx.shell, a, b)) return false;
  if (ctx.keep_boundary() && mesh.vertex_class(a) != Vertex_class::interior) return false;

  // Link condition on vertices: common neighbours of a and b are shell vertices.
  auto& link_a = ctx.link;
  auto& link_b = ctx.link2;
  ctx.gather_vertices(ctx.ball, a, b, link_a);
  mesh.ball(b, ctx.ball2);
  ctx.gather_vertices(ctx.ball2, a, b, link_b);
  static thread_local std::vector<Index> ring;
  ctx.gather_vertices(ctx.shell, a, b, ring);
  {
    std::size_t i = 0, j = 0;
    while (i < link_a.size() && j < link_b.size()) {
      if (link_a[i] < link_b[j]) ++i;
      else if (link_b[j] < link_a[i]) ++j;
      else {
        if (!std::binary_search(ring.begin(), ring.end(), link_a[i])) return false;
        ++i, ++j;
      }
    }
  }
  // The same on the surface: no tunnel through it along (a, b).
  if (!surface_link_condition(mesh, ctx.ball, ctx.ball2, a, b)) return false;
  // Link condition on edges: an edge (x, y) seen from both a and b (faces
  // a-x-y and b-x-y) must be seen from the edge (tet a-b-x-y).
  static thread_local std::vector<std::uint64_t> b_edges, shell_edges;
  b_edges.clear(), shell_edges.clear();
  for (Index t : ctx.ball2) {
    const auto tv = mesh.tet_vertices(t);
    for (const auto& ev : tet_edge_vertices)
      if (tv[ev[0]] != b && tv[ev[1]] != b && tv[ev[0]] != a && tv[ev[1]] != a)
        b_edges.push_back(edge_key(tv[ev[0]], tv[ev[1]]));
  }
  for (Index t : ctx.shell) {
    const auto tv = mesh.tet_vertices(t);
    for (const auto& ev : tet_edge_vertices)
      if (tv[ev[0]] != b && tv[ev[1]] != b && tv[ev[0]] != a && tv[ev[1]] != a)
        shell_edges.push_back(edge_key(tv[ev[0]], tv[ev[1]]));
  }
  std::sort(b_edges.begin(), b_edges.end());
  std::sort(shell_edges.begin(), shell_edges.end());

  // New tets: the ball of a outside the shell, with a renamed b.
  auto& new_tets = ctx.new_tets;
  new_tets.clear();
  static thread_local std::vector<New_tet> created;
  created.clear();
  double q_old = 1e300, q_new = 1e300;
  for (Index t : ctx.ball) q_old = std::min(q_old, ctx.tet_quality(t));
  for (Index t : ctx.ball) {
    const auto tv = mesh.tet_vertices(t);
    if (mesh.local_index(t, b) >= 0) continue;
    const int ia = mesh.local_index(t, a);
    // Edges of the link face opposite a, seen from both a and b.
    for (const auto& ev : tet_edge_vertices) {
      if (ev[0] == ia || ev[1] == ia) continue;
      const std::uint64_t k = edge_key(tv[ev[0]], tv[ev[1]]);
      // b_edges are the edges of link(b) (faces b-x-y), shell_edges those of link(a, b).
      if (std::binary_search(b_edges.begin(), b_edges.end(), k) &&
          !std::binary_search(shell_edges.begin(), shell_edges.end(), k))
        return false;
    }
    New_tet nt;
    nt.vertices = tv;
    nt.vertices[ia] = b;
    nt.subdomain = mesh.subdomain(t);
    for (int i = 0; i < 4; ++i) nt.patch[i] = mesh.face_patch(t, i);
    if (!ctx.is_positive(nt.vertices)) return ++ctx.counts().rejected, false;
    // Boundary faces through a keep their normal within 45°.
    for (int i = 0; i < 4; ++i) {
      if (i == ia || nt.patch[i] == no_patch) continue;
      const auto& f = tet_face_vertices[i];
      auto normal = [&](const std::array<Index, 4>& v) {
        const Vector_3 p0 = mesh.point(v[f[0]]);
        return (mesh.point(v[f[1]]) - p0).cross(mesh.point(v[f[2]]) - p0);
      };
      const Vector_3 n_old = normal(tv), n_new = normal(nt.vertices);
      if (n_old.dot(n_new) <= opt.min_normal_cosine * n_old.norm() * n_new.norm())
        return ++ctx.counts().rejected, false;
    }
    q_new = std::min(q_new, ctx.quality(nt.vertices));
    // q_new only falls: once it fails the rule the collapse is refused anyway.
    if (!ctx.acceptance().accepts(q_old, q_new)) return ++ctx.counts().rejected, false;
    created.push_back(nt);
  }
  if (created.empty()) return false;
  // New edges must not be long.
  for (Index w : link_a)
    if (!std::binary_search(link_b.begin(), link_b.end(), w) && ctx.edge_length(b, w) > opt.max_new_length)
      return ++ctx.counts().rejected, false;
  if (!ctx.acceptance().accepts(q_old, q_new)) return ++ctx.counts().rejected, false;
  // The geometric check (Adapt_parameters::hausd): no new boundary edge whose
  // midpoint is farther than hausd from its patch's geometry (what a split
  // made for it is not collapsed back).
  if (ctx.hausd() > 0.0 && ctx.geometry() && mesh.vertex_class(a) != Vertex_class::interior)
    for (const New_tet& nt : created)
      for (int i = 0; i < 4; ++i) {
        if (nt.patch[i] == no_patch) continue;
        const auto& f = tet_face_vertices[i];
        int ib = -1;
        for (int k = 0; k < 3; ++k)
          if (nt.vertices[f[k]] == b) ib = k;
        if (ib < 0) continue;  // a face without b did not change
        for (int k = 0; k < 3; ++k) {
          const Index w = nt.vertices[f[k]];
          if (k == ib || std::binary_search(link_b.begin(), link_b.end(), w)) continue;  // an edge b-w already there
          if (chord_deviation(ctx, nt.patch[i], mesh.point(b), mesh.point(w)) > ctx.hausd())
            return ++ctx.counts().rejected, false;
        }
      }
  if (!cavity.plan(mesh, ctx.ball, created, {a, b})) return ++ctx.counts().rejected, false;
  ctx.before_collapse(a, b);
  cavity.commit(mesh);
  // Ridges through a now go through b.
  if (mesh.vertex_class(a) == Vertex_class::ridge) {
    mesh.remove_feature_edge(a, b);
    for (Index w : link_a)
      if (mesh.is_feature_edge(a, w)) {
        const int ref = mesh.feature_edge_ref(a, w);
        mesh.remove_feature_edge(a, w);
        mesh.add_feature_edge(b, w, ref);
      }
  }
  mesh.remove_vertex(a);
  ctx.after_collapse(a, b);
  ++ctx.counts().collapses;
  return true;
}

}  // namespace Anisotropic_remeshing_3

#endif
