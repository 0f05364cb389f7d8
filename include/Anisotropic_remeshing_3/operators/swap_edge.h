// Anisotropic_remeshing_3 — edge removal (n → 2n − 4 swaps: 3→2, 4→4, 5→6 …)
// and face swap (2 → 3).
//
// Edge removal: the n tets around an interior edge (a, b) are replaced by
// 2(n − 2) tets joining a and b to a triangulation of the ring of the shell;
// of all triangulations of the ring (a polygon), dynamic programming picks the
// one whose worst tet is best. Face swap: two tets sharing a face are replaced
// by three around the edge joining their opposite vertices. Boundary edge
// swap: the same re-triangulation for an edge of a patch, whose shell is open.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_SWAP_EDGE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_SWAP_EDGE_H

#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>

#include <algorithm>
#include <array>
#include <vector>

namespace Anisotropic_remeshing_3 {

inline constexpr int max_swap_ring = 12;

/// Orders the ring of the shell of interior edge (a, b) so that tet
/// (a, b, r_i, r_{i+1}) is positive for every i. Returns false for a boundary
/// or interface edge (open shell, or a patch face through the edge) or a
/// shell of mixed subdomains.
template <class Mesh>
bool ordered_ring(const Mesh& mesh, const std::vector<Index>& shell, Index a, Index b, std::vector<Index>& ring) {
  ring.clear();
  if (shell.size() < 3 || shell.size() > std::size_t(max_swap_ring)) return false;
  const int sub = mesh.subdomain(shell[0]);
  // Start anywhere; walk across the face opposite the "previous" ring vertex.
  Index t = shell[0];
  for (std::size_t step = 0; step < shell.size(); ++step) {
    if (mesh.subdomain(t) != sub) return false;
    const auto tv = mesh.tet_vertices(t);
    // Positions of a, b and the two others in t.
    int ia = -1, ib = -1, o[2], no = 0;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a) ia = i;
      else if (tv[i] == b) ib = i;
      else o[no++] = i;
    }
    if (ia < 0 || ib < 0 || no != 2) return false;
    // Faces through (a, b) are opposite o[0] and o[1]; none may be a patch face.
    if (mesh.face_patch(t, o[0]) != no_patch || mesh.face_patch(t, o[1]) != no_patch) return false;
    // Order (x, y) so that (a, b, x, y) is a positive permutation of t.
    std::array<Index, 4> perm = {a, b, tv[o[0]], tv[o[1]]};
    // Parity of the permutation taking tv to perm.
    int pos[4] = {ia, ib, o[0], o[1]};
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (pos[i] > pos[j]) ++inversions;
    Index x = perm[2], y = perm[3];
    int face_to_next = o[0];  // crossing the face opposite x leads to the tet with (a, b, y, next)
    if (inversions % 2) std::swap(x, y), face_to_next = o[1];
    if (ring.empty()) ring.push_back(x);
    else if (ring.back() != x) return false;
    ring.push_back(y);
    t = mesh.neighbor(t, face_to_next);
    if (t == invalid_index) return false;
  }
  if (ring.front() != ring.back() || t != shell[0]) return false;
  ring.pop_back();
  return ring.size() == shell.size();
}

/// The triangulation of a polygon r_0..r_{n-1} closed by the chord (0, n − 1)
/// whose worst tet (a or b joined to a triangle) is best: best[i][j] for the
/// sub-polygon r_i..r_j, split[i][j] its apex.
struct Ring_triangulation {
  double best[max_swap_ring][max_swap_ring];
  int split[max_swap_ring][max_swap_ring];
};

/// `floor`: only the triangulations whose worst tet beats it matter (the
/// caller refuses the others). A candidate apex whose sub-polygons already
/// cannot beat max(floor, the best so far) is skipped without evaluating its
/// two tets. best[0][n − 1] (and every split on the way to it) is then the
/// same as without the floor whenever it is above the floor; otherwise it is
/// at most the floor.
template <class Context>
void best_ring_triangulation(const Context& ctx, Index a, Index b, const std::vector<Index>& ring,
                             Ring_triangulation& rt, double floor = -1e300) {
  const int n = int(ring.size());
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      double best = -1e300;
      for (int k = i + 1; k < j; ++k) {
        double q = 1e300;
        if (k > i + 1) q = std::min(q, rt.best[i][k]);
        if (j > k + 1) q = std::min(q, rt.best[k][j]);
        const double bar = std::max(floor, best);  // q must beat this to matter
        if (!(q > bar)) continue;
        // The two tets on triangle (r_i, r_k, r_j): a and b joined to it.
        q = std::min(q, ctx.quality(std::array<Index, 4>{a, ring[i], ring[k], ring[j]}));
        if (!(q > bar)) continue;
        q = std::min(q, ctx.quality(std::array<Index, 4>{b, ring[i], ring[j], ring[k]}));
        if (q > best) best = q, rt.split[i][j] = k;
      }
      rt.best[i][j] = best;
    }
}

/// The tets of a ring triangulation; the faces on the closing chord (0, n − 1)
/// get `chord_patch` (a boundary edge swap makes them boundary faces).
/// Returns false when a tet is not positive (exact predicate).
template <class Context>
bool emit_ring_triangulation(const Context& ctx, Index a, Index b, const std::vector<Index>& ring,
                             const Ring_triangulation& rt, int subdomain, int chord_patch,
                             std::vector<New_tet>& created) {
  created.clear();
  const int n = int(ring.size());
  bool positive = true;
  auto emit = [&](auto&& self, int i, int j) -> void {
    if (j <= i + 1) return;
    const int k = rt.split[i][j];
    New_tet ta, tb;
    ta.vertices = {a, ring[i], ring[k], ring[j]};
    tb.vertices = {b, ring[i], ring[j], ring[k]};
    ta.subdomain = tb.subdomain = subdomain;
    if (i == 0 && j == n - 1) ta.patch[2] = chord_patch, tb.patch[3] = chord_patch;  // faces (a|b, r_0, r_{n-1})
    positive = positive && ctx.is_positive(ta.vertices) && ctx.is_positive(tb.vertices);
    created.push_back(ta), created.push_back(tb);
    self(self, i, k), self(self, k, j);
  };
  emit(emit, 0, n - 1);
  return positive;
}

/// Removes interior edge (a, b) if the best re-triangulation beats the shell's
/// worst quality by the acceptance rule (and strictly improves it).
template <class Context>
bool remove_edge(Context& ctx, Cavity& cavity, Index a, Index b, Index hint = invalid_index) {
  auto& mesh = ctx.mesh();
  mesh.shell(a, b, ctx.shell, hint);
  static thread_local std::vector<Index> ring;
  if (!ordered_ring(mesh, ctx.shell, a, b, ring)) return false;
  const int n = int(ring.size());
  double q_old = 1e300;
  for (Index t : ctx.shell) q_old = std::min(q_old, ctx.tet_quality(t));
  Ring_triangulation rt;
  best_ring_triangulation(ctx, a, b, ring, rt, q_old);
  const double q_new = rt.best[0][n - 1];
  if (!(q_new > q_old) || !ctx.acceptance().accepts(q_old, q_new)) return false;
  static thread_local std::vector<New_tet> created;
  const bool positive = emit_ring_triangulation(ctx, a, b, ring, rt, mesh.subdomain(ctx.shell[0]), no_patch, created);
  if (!positive || !cavity.plan(mesh, ctx.shell, created)) return ++ctx.counts().rejected, false;
  cavity.commit(mesh);
  ctx.after_swap(cavity.created());
  ++ctx.counts().edge_swaps;
  return true;
}

/// Orders the open ring of the shell of boundary edge (a, b): r_0 .. r_n with
/// (a, b, r_i, r_{i+1}) positive, the faces (a, b, r_0) and (a, b, r_n) on the
/// domain boundary in one patch (returned in `patch`), every other face
/// through the edge inside one subdomain. False otherwise (ridges, interfaces).
template <class Mesh>
bool ordered_open_ring(const Mesh& mesh, const std::vector<Index>& shell, Index a, Index b, std::vector<Index>& ring,
                       int& patch) {
  ring.clear();
  if (shell.empty() || shell.size() + 1 > std::size_t(max_swap_ring)) return false;
  const int sub = mesh.subdomain(shell[0]);
  // Each shell tet as (x, y) with (a, b, x, y) positive; the face (a, b, x)
  // is opposite y, the face (a, b, y) opposite x.
  auto orient = [&](Index t, Index& x, Index& y, int& opp_x, int& opp_y) {
    const auto tv = mesh.tet_vertices(t);
    int ia = -1, ib = -1, o[2], no = 0;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a) ia = i;
      else if (tv[i] == b) ib = i;
      else if (no < 2) o[no++] = i;
    }
    if (ia < 0 || ib < 0 || no != 2) return false;
    const int pos[4] = {ia, ib, o[0], o[1]};
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (pos[i] > pos[j]) ++inversions;
    int ix = o[0], iy = o[1];
    if (inversions % 2) std::swap(ix, iy);
    x = tv[ix], y = tv[iy], opp_x = ix, opp_y = iy;
    return true;
  };
  // The first tet: its face (a, b, x) is on the boundary.
  Index t = invalid_index;
  for (Index s : shell) {
    Index x, y;
    int ox, oy;
    if (!orient(s, x, y, ox, oy)) return false;
    if (mesh.neighbor(s, oy) == invalid_index) {
      if (t != invalid_index) return false;  // two starts: not a manifold edge
      t = s;
    }
  }
  if (t == invalid_index) return false;
  patch = no_patch;
  for (std::size_t step = 0; step < shell.size(); ++step) {
    if (mesh.subdomain(t) != sub) return false;
    Index x, y;
    int ox, oy;
    if (!orient(t, x, y, ox, oy)) return false;
    const bool first = step == 0, last = step + 1 == shell.size();
    const int p_in = mesh.face_patch(t, oy), p_out = mesh.face_patch(t, ox);
    if (first) {
      if (p_in == no_patch || mesh.neighbor(t, oy) != invalid_index) return false;
      patch = p_in;
      ring.push_back(x);
    } else if (ring.back() != x || p_in != no_patch) {
      return false;
    }
    ring.push_back(y);
    if (last) {
      if (p_out != patch || mesh.neighbor(t, ox) != invalid_index) return false;
    } else {
      if (p_out != no_patch) return false;
      t = mesh.neighbor(t, ox);
      if (t == invalid_index) return false;
    }
  }
  return ring.size() == shell.size() + 1;
}

/// Swaps boundary edge (a, b) of a patch: the boundary triangles (a, b, r_0)
/// and (a, b, r_n) become (a, r_0, r_n) and (b, r_n, r_0), and the shell is
/// re-triangulated as in edge removal. Refused on ridges and interfaces, when
/// the four points are not exactly coplanar on a planar patch, when a new
/// boundary normal turns by more than 45° from the old ones, and when the new
/// edge lies farther from the surface than the old (the true geometry, else
/// the initial surface, else the 4 points must be coplanar). A shell of one
/// tet (a cap: two of its faces on the patch) is removed, its other two faces
/// becoming the new boundary triangles.
template <class Context>
bool swap_boundary_edge(Context& ctx, Cavity& cavity, Index a, Index b, Index hint = invalid_index) {
  auto& mesh = ctx.mesh();
  if (ctx.keep_boundary() || mesh.is_feature_edge(a, b)) return false;
  if (ctx.frozen(a) && ctx.frozen(b)) return false;  // maybe a frozen face's edge
  mesh.shell(a, b, ctx.shell, hint);
  static thread_local std::vector<Index> ring;
  int patch = no_patch;
  if (!ordered_open_ring(mesh, ctx.shell, a, b, ring, patch)) return false;
  const Index r0 = ring.front(), rn = ring.back();
  const bool cap = ctx.shell.size() == 1;
  if (!cap) {
    // The new boundary edge must not exist already (it would be duplicated).
    mesh.ball(r0, ctx.ball);
    for (Index t : ctx.ball)
      if (mesh.local_index(t, rn) >= 0) return false;
  } else {
    // A cap: the one tet (a, b, r0, rn) goes, its two other faces become
    // boundary faces. They must be inner faces now, a and b must keep other
    // tets, and no other boundary face may run along r0–rn (it would have four).
    const Index c = ctx.shell[0];
    for (Index v : {a, b}) {
      mesh.ball(v, ctx.ball);
      if (ctx.ball.size() < 2) return false;
    }
    for (Index v : {a, b})
      if (mesh.neighbor(c, mesh.local_index(c, v)) == invalid_index) return false;
    static thread_local std::vector<Index> along;
    mesh.shell(r0, rn, along, c);
    for (Index t : along) {
      if (t == c) continue;
      const auto tv = mesh.tet_vertices(t);
      for (int i = 0; i < 4; ++i)
        if (tv[i] != r0 && tv[i] != rn && mesh.neighbor(t, i) == invalid_index) return false;
    }
  }
  const Vector_3 pa = mesh.point(a), pb = mesh.point(b), p0 = mesh.point(r0), pn = mesh.point(rn);
  // Boundary normals, oriented as the faces are in the tets (outwards or in,
  // alike for all four).
  const Vector_3 n_old1 = (pb - pa).cross(p0 - pa), n_old2 = (pn - pa).cross(pb - pa);
  const Vector_3 n_new1 = (pn - pa).cross(p0 - pa), n_new2 = (p0 - pb).cross(pn - pb);
  const double cos45 = 0.70710678118654752;
  for (const Vector_3& nn : {n_new1, n_new2})
    for (const Vector_3& no : {n_old1, n_old2})
      if (!(nn.dot(no) > cos45 * nn.norm() * no.norm())) return false;
  const bool coplanar = Context::orientation(pa, pb, p0, pn) == CGAL::COPLANAR;
  if (!coplanar) {
    // A planar patch stays exactly planar.
    if (projection_detail::parallel(n_old1, n_old2, 1e-15)) return false;
    const Boundary_projector* g = ctx.geometry() && ctx.geometry()->has_patch(patch) ? ctx.geometry()
                                  : ctx.initial_surface() && ctx.initial_surface()->has_patch(patch)
                                      ? ctx.initial_surface()
                                      : nullptr;
    if (!g) return false;
    auto gap = [&](const Vector_3& m) {
      const Surface_projection q = g->project(patch, m);
      return q.ambiguous ? 1e300 : (q.point - m).norm();
    };
    if (!(gap(0.5 * (p0 + pn)) <= gap(0.5 * (pa + pb)))) return false;
  }
  static thread_local std::vector<New_tet> created;
  if (cap) {
    // Nothing replaces the cap: the worst quality can only rise.
    created.clear();
    if (!cavity.plan(mesh, ctx.shell, created, {invalid_index, invalid_index}, patch))
      return ++ctx.counts().rejected, false;
    cavity.commit(mesh);
    ctx.after_swap(cavity.created());
    ++ctx.counts().edge_swaps;
    return true;
  }
  double q_old = 1e300;
  for (Index t : ctx.shell) q_old = std::min(q_old, ctx.tet_quality(t));
  Ring_triangulation rt;
  best_ring_triangulation(ctx, a, b, ring, rt, q_old);
  const double q_new = rt.best[0][ring.size() - 1];
  if (!(q_new > q_old) || !ctx.acceptance().accepts(q_old, q_new)) return false;
  const bool positive = emit_ring_triangulation(ctx, a, b, ring, rt, mesh.subdomain(ctx.shell[0]), patch, created);
  if (!positive || !cavity.plan(mesh, ctx.shell, created)) return ++ctx.counts().rejected, false;
  cavity.commit(mesh);
  ctx.after_swap(cavity.created());
  ++ctx.counts().edge_swaps;
  return true;
}

/// 2 → 3: replaces the tets on both sides of interior face i of t by three
/// tets around the edge joining their opposite vertices.
template <class Context>
bool swap_face(Context& ctx, Cavity& cavity, Index t, int i) {
  auto& mesh = ctx.mesh();
  const Index u = mesh.neighbor(t, i);
  if (u == invalid_index || mesh.face_patch(t, i) != no_patch || mesh.subdomain(t) != mesh.subdomain(u)) return false;
  const auto tv = mesh.tet_vertices(t);
  const int j = mesh.neighbor_index(u, t);
  if (j < 0) return false;
  const Index q = mesh.tet_vertices(u)[j];
  const double q_old = std::min(ctx.tet_quality(t), ctx.tet_quality(u));
  static thread_local std::vector<New_tet> created;
  created.clear();
  double q_new = 1e300;
  // t with one vertex of the shared face replaced by q: the three tets around (p, q).
  for (int k = 0; k < 4; ++k) {
    if (k == i) continue;
    New_tet nt;
    nt.vertices = tv;
    nt.vertices[k] = q;
    nt.subdomain = mesh.subdomain(t);
    if (!ctx.is_positive(nt.vertices)) return false;
    q_new = std::min(q_new, ctx.quality(nt.vertices));
    created.push_back(nt);
  }
  if (!(q_new > q_old) || !ctx.acceptance().accepts(q_old, q_new)) return false;
  const Index pair[2] = {t, u};
  if (!cavity.plan(mesh, pair, created)) return ++ctx.counts().rejected, false;
  cavity.commit(mesh);
  ctx.after_swap(cavity.created());
  ++ctx.counts().face_swaps;
  return true;
}

}  // namespace Anisotropic_remeshing_3

#endif
