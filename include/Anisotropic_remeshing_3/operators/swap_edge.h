// Anisotropic_remeshing_3 — edge removal (n → 2n − 4 swaps: 3→2, 4→4, 5→6 …)
// and face swap (2 → 3).
//
// Edge removal: the n tets around an interior edge (a, b) are replaced by
// 2(n − 2) tets joining a and b to a triangulation of the ring of the shell;
// of all triangulations of the ring (a polygon), dynamic programming picks the
// one whose worst tet is best. Face swap: two tets sharing a face are replaced
// by three around the edge joining their opposite vertices.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_SWAP_EDGE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_SWAP_EDGE_H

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
  // q(i, j, k): worst of the two tets on triangle (r_i, r_j, r_k), i < j < k.
  auto tri_quality = [&](int i, int j, int k) {
    const std::array<Index, 4> ta = {a, ring[i], ring[j], ring[k]};
    const std::array<Index, 4> tb = {b, ring[i], ring[k], ring[j]};
    return std::min(ctx.quality(ta), ctx.quality(tb));
  };
  // best[i][j]: best worst-quality of the polygon r_i..r_j closed by chord (i, j).
  double best[max_swap_ring][max_swap_ring];
  int split[max_swap_ring][max_swap_ring];
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      best[i][j] = -1e300;
      for (int k = i + 1; k < j; ++k) {
        double q = tri_quality(i, k, j);
        if (k > i + 1) q = std::min(q, best[i][k]);
        if (j > k + 1) q = std::min(q, best[k][j]);
        if (q > best[i][j]) best[i][j] = q, split[i][j] = k;
      }
    }
  const double q_new = best[0][n - 1];
  if (!(q_new > q_old) || !ctx.acceptance().accepts(q_old, q_new)) return false;
  static thread_local std::vector<New_tet> created;
  created.clear();
  const int sub = mesh.subdomain(ctx.shell[0]);
  bool positive = true;
  auto emit = [&](auto&& self, int i, int j) -> void {
    if (j <= i + 1) return;
    const int k = split[i][j];
    New_tet ta, tb;
    ta.vertices = {a, ring[i], ring[k], ring[j]};
    tb.vertices = {b, ring[i], ring[j], ring[k]};
    ta.subdomain = tb.subdomain = sub;
    positive = positive && ctx.is_positive(ta.vertices) && ctx.is_positive(tb.vertices);
    created.push_back(ta), created.push_back(tb);
    self(self, i, k), self(self, k, j);
  };
  emit(emit, 0, n - 1);
  if (!positive || !cavity.plan(mesh, ctx.shell, created)) return ++ctx.counts().rejected, false;
  cavity.commit(mesh);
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
  ++ctx.counts().face_swaps;
  return true;
}

}  // namespace Anisotropic_remeshing_3

#endif
