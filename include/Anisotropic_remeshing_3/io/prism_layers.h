// Anisotropic_remeshing_3 — prism layers of hybrid meshes: cut into tets on
// reading, recombined from the layer tets on writing.
//
// The library's meshes are tetrahedral. A hybrid file (Medit Prisms, Gmsh
// type 6, VTK_WEDGE) is read by io::read_mesh() as tets: each prism is cut
// into 3 tets by one rule, "the diagonal of each quad face passes through
// its lexicographically smallest vertex (x, then y, then z)". The rule
// depends on the points only, not on the numbering, so two prisms sharing a
// quad face cut it the same way (conforming) in any file, and the layer
// generator (boundary_layers.h, method prisms) cuts its prisms by the same
// rule: a prism written and read back gives the very tets it was made of.
// A prism listed with its first triangle turned away from the second
// (negative volume in Mesh_data's order) is turned round first.
//
// The prisms' vertices are marked as layer vertices: the vertex reference
// boundary_layer_vertex_ref + k, with k the level in the prism stack (0: the
// bottom of a stack, a vertex that is no prism's top; k + 1 on the top of a
// prism whose bottom is at level k). The cut tets then have their vertices
// at two consecutive levels: is_boundary_layer_tet() (boundary_layers.h)
// recognizes them, and `ar3 adapt` keeps them frozen
// (adapt_above_boundary_layers). Prisms not stacked on a bottom (a cycle of
// stacks) are cut but not marked.
//
// Writing with Write_options::prisms (read_write.h) recombines the layer
// tets into prisms: the tets between levels k and k + 1; each vertex at
// level k + 1 takes as its column's vertex below the neighbour at level k
// whose edge to it is closest in direction to the normal of the level-k
// sheet there (the bottom faces of the layer tets), one vertex above per
// vertex below; a top face (three vertices at level k + 1 with their three
// vertices below) is a prism when exactly three layer tets of the same
// reference have their vertices among those six and fill the prism (their
// faces on its boundary are its two triangles and halves of its three
// quads). Everything else stays tets (a layer at a stopped column is a
// pyramid or a tet, not a prism).
#ifndef ANISOTROPIC_REMESHING_3_IO_PRISM_LAYERS_H
#define ANISOTROPIC_REMESHING_3_IO_PRISM_LAYERS_H

#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The vertex reference of the layers' vertices in what ar3 writes:
/// boundary_layer_vertex_ref + k on the k-th vertex of a column (k = 0: the
/// body vertex, k ≤ max_boundary_layers). A tet whose four vertices carry it,
/// at two consecutive levels k and k + 1, is a layer tet.
inline constexpr int boundary_layer_vertex_ref = 1'000'000'000;
inline constexpr int max_boundary_layers = 999;

/// The level of a vertex reference, or -1.
inline int boundary_layer_level_of_ref(int ref) {
  return ref >= boundary_layer_vertex_ref && ref <= boundary_layer_vertex_ref + max_boundary_layers
             ? ref - boundary_layer_vertex_ref
             : -1;
}

/// The 3 tets of a prism with labels 0-5 (a b c a' b' c', Mesh_data's order:
/// (a, b, c) turned towards (a', b', c')), each quad's diagonal through its
/// smallest vertex by `less(i, j)` on labels (a strict order on distinct
/// vertices). The tets are positive when the prism is (as for the
/// reference prism). Labels of equal vertices (a collapsed column) give
/// degenerate tets, which the caller drops.
template <class Less>
std::array<std::array<int, 4>, 3> prism_cut(Less less) {
  int m = 0;
  for (int i = 1; i < 6; ++i)
    if (less(i, m)) m = i;
  // Symmetries of the prism that keep its orientation: a flip (the other
  // triangle first, turned) and rotations; bring m to label 0.
  std::array<int, 6> p = {0, 1, 2, 3, 4, 5};
  if (m >= 3) p = {3, 5, 4, 0, 2, 1};
  while (p[0] != m) p = {p[1], p[2], p[0], p[4], p[5], p[3]};
  const int a = p[0], b = p[1], c = p[2], a2 = p[3], b2 = p[4], c2 = p[5];
  // The quad (b, c, c', b'): its diagonal through its smallest vertex.
  const int lo_bc2 = less(c2, b) ? c2 : b, lo_cb2 = less(b2, c) ? b2 : c;
  if (less(lo_bc2, lo_cb2))  // diagonal b-c'
    return {{{a, b, c, c2}, {a, b, c2, b2}, {a, b2, c2, a2}}};
  return {{{a, b, c, b2}, {a, b2, c, c2}, {a, b2, c2, a2}}};  // diagonal c-b'
}

namespace io {
namespace prism_detail {

using Point = std::array<double, 3>;

inline Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double signed_volume(const Point& a, const Point& b, const Point& c, const Point& d) {
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
}

/// The 3 tets of prism `q` of mesh `m` by the lexicographic rule.
inline std::array<std::array<Index, 4>, 3> cut(const Mesh_data& m, const std::array<Index, 6>& q) {
  const auto cells = prism_cut([&](int i, int j) { return m.points[q[i]] < m.points[q[j]]; });
  std::array<std::array<Index, 4>, 3> out;
  for (int t = 0; t < 3; ++t)
    for (int k = 0; k < 4; ++k) out[t][k] = q[cells[t][k]];
  return out;
}

}  // namespace prism_detail

/// Cuts the prisms of `m` into tets (the rule above), marks their vertices'
/// levels (the vertex references above) and empties m.prisms. Returns the
/// number of prisms cut. Indices must be in range (the readers check them).
inline std::size_t cut_prisms_into_tets(Mesh_data& m) {
  using namespace prism_detail;
  if (m.prisms.empty()) return 0;
  const std::size_t n = m.points.size();
  m.point_refs.resize(n, 0);
  m.tetrahedron_refs.resize(m.tetrahedra.size(), 0);
  // Levels in the stacks: 0 at a bottom that is no prism's top, then up.
  std::vector<int> level(n, -1);
  std::vector<char> is_top(n, 0);
  for (const auto& q : m.prisms)
    for (int j = 3; j < 6; ++j) is_top[q[j]] = 1;
  for (const auto& q : m.prisms)
    for (int j = 0; j < 3; ++j)
      if (!is_top[q[j]]) level[q[j]] = 0;
  for (int pass = 0; pass <= max_boundary_layers; ++pass) {
    bool changed = false;
    for (const auto& q : m.prisms) {
      const int k = level[q[0]];
      if (k < 0 || k >= max_boundary_layers || level[q[1]] != k || level[q[2]] != k) continue;
      for (int j = 3; j < 6; ++j)
        if (level[q[j]] < 0) level[q[j]] = k + 1, changed = true;
    }
    if (!changed) break;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (level[v] >= 0) m.point_refs[v] = boundary_layer_vertex_ref + level[v];
  for (std::size_t i = 0; i < m.prisms.size(); ++i) {
    std::array<Index, 6> q = m.prisms[i];
    auto tets = cut(m, q);
    double volume = 0.0;
    for (const auto& t : tets) volume += signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
    if (volume < 0.0) {  // listed turned the other way: turn it round
      std::swap(q[1], q[2]), std::swap(q[4], q[5]);
      tets = cut(m, q);
    }
    const int ref = m.prism_refs.empty() ? 0 : m.prism_refs[i];
    for (const auto& t : tets) {
      m.tetrahedra.push_back(t);
      m.tetrahedron_refs.push_back(ref);
    }
  }
  const std::size_t cut_count = m.prisms.size();
  m.prisms.clear();
  m.prism_refs.clear();
  return cut_count;
}

/// Recombines the layer tets of `m` into prisms (the rule above): the three
/// tets of each prism found leave m.tetrahedra for m.prisms. Returns the
/// number of prisms made. The points and their numbering are unchanged.
inline std::size_t recombine_layer_prisms(Mesh_data& m) {
  using namespace prism_detail;
  const std::size_t n = m.points.size(), nt = m.tetrahedra.size();
  if (nt == 0 || m.point_refs.size() != n) return 0;
  std::vector<int> level(n);
  for (std::size_t v = 0; v < n; ++v) level[v] = boundary_layer_level_of_ref(m.point_refs[v]);
  auto ref_of = [&](std::size_t t) { return m.tetrahedron_refs.size() == nt ? m.tetrahedron_refs[t] : 0; };
  // The layer tets: four marked vertices at levels k and k + 1 (lo[t] = k).
  std::vector<int> lo(nt, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    int a = max_boundary_layers + 1, b = -1;
    for (Index v : m.tetrahedra[t]) {
      if (v >= n || level[v] < 0) {
        b = -1;
        break;
      }
      a = std::min(a, level[v]), b = std::max(b, level[v]);
    }
    if (b >= 0 && b == a + 1) lo[t] = a;
  }
  // The sheet normal at each vertex, in the layer above it: its bottom faces
  // (three vertices at level k of a layer tet), turned to the fourth.
  std::vector<Point> up(n, Point{0, 0, 0});
  for (std::size_t t = 0; t < nt; ++t) {
    if (lo[t] < 0) continue;
    const auto& tv = m.tetrahedra[t];
    int tops = 0, top = -1;
    for (int i = 0; i < 4; ++i)
      if (level[tv[i]] > lo[t]) ++tops, top = i;
    if (tops != 1) continue;
    std::array<Index, 3> f;
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != top) f[k++] = tv[i];
    Point nf = cross(sub(m.points[f[1]], m.points[f[0]]), sub(m.points[f[2]], m.points[f[0]]));
    if (dot(nf, sub(m.points[tv[top]], m.points[f[0]])) < 0.0) nf = {-nf[0], -nf[1], -nf[2]};
    for (Index v : f)
      for (int d = 0; d < 3; ++d) up[v][d] += nf[d];
  }
  // Each vertex above: its column's vertex below, best aligned with the sheet normal there.
  std::vector<Index> below(n, invalid_index);
  std::vector<double> score(n, -2.0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (lo[t] < 0) continue;
    const auto& tv = m.tetrahedra[t];
    for (Index u : tv)
      for (Index w : tv) {
        if (level[u] != lo[t] || level[w] != lo[t] + 1) continue;
        const Point e = sub(m.points[w], m.points[u]);
        const double le = std::sqrt(dot(e, e)), lu = std::sqrt(dot(up[u], up[u]));
        if (!(le > 0.0) || !(lu > 0.0)) continue;
        const double c = dot(e, up[u]) / (le * lu);
        if (c > score[w]) score[w] = c, below[w] = u;
      }
  }
  // One vertex above per vertex below: the best aligned keeps it.
  std::vector<Index> above(n, invalid_index);
  for (std::size_t w = 0; w < n; ++w) {
    const Index u = below[w];
    if (u == invalid_index) continue;
    if (above[u] == invalid_index || score[w] > score[above[u]]) above[u] = Index(w);
  }
  for (std::size_t w = 0; w < n; ++w)
    if (below[w] != invalid_index && above[below[w]] != w) below[w] = invalid_index;
  // Tets around each vertex.
  std::vector<std::size_t> start(n + 1, 0);
  for (const auto& tv : m.tetrahedra)
    for (Index v : tv)
      if (v < n) ++start[v + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::size_t> around(start[n]), fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (Index v : m.tetrahedra[t])
      if (v < n) around[fill[v]++] = t;
  std::vector<char> used(nt, 0);
  std::vector<std::array<Index, 6>> prisms;
  std::vector<int> prism_refs;
  for (std::size_t t = 0; t < nt; ++t) {
    if (lo[t] < 0 || used[t]) continue;
    const auto& tv = m.tetrahedra[t];
    std::array<Index, 3> w;
    int tops = 0;
    for (Index v : tv)
      if (level[v] == lo[t] + 1 && tops < 3) w[tops++] = v;
    if (tops != 3) continue;  // not the prism's tet at its top face
    std::array<Index, 3> u;
    bool ok = true;
    for (int j = 0; j < 3 && ok; ++j) ok = (u[j] = below[w[j]]) != invalid_index;
    if (!ok || u[0] == u[1] || u[1] == u[2] || u[0] == u[2]) continue;
    const std::array<Index, 6> q = {u[0], u[1], u[2], w[0], w[1], w[2]};
    auto in_q = [&](Index v) { return std::find(q.begin(), q.end(), v) != q.end(); };
    std::vector<std::size_t> cells;
    for (Index x : u)  // every tet of the prism holds a bottom vertex
      for (std::size_t i = start[x]; i < start[x + 1]; ++i) {
        const std::size_t s = around[i];
        const auto& sv = m.tetrahedra[s];
        if (in_q(sv[0]) && in_q(sv[1]) && in_q(sv[2]) && in_q(sv[3]) &&
            std::find(cells.begin(), cells.end(), s) == cells.end())
          cells.push_back(s);
      }
    if (cells.size() != 3) continue;
    ok = true;
    for (std::size_t s : cells) ok = ok && !used[s] && lo[s] == lo[t] && ref_of(s) == ref_of(t);
    if (!ok) continue;
    // Their faces on the boundary of the union: the two triangles, and the
    // other six each within one quad.
    std::map<std::array<Index, 3>, int> faces;
    for (std::size_t s : cells)
      for (int i = 0; i < 4; ++i) {
        std::array<Index, 3> f;
        for (int j = 0, k = 0; j < 4; ++j)
          if (j != i) f[k++] = m.tetrahedra[s][j];
        std::sort(f.begin(), f.end());
        ++faces[f];
      }
    std::array<Index, 3> bottom = u, top = w;
    std::sort(bottom.begin(), bottom.end());
    std::sort(top.begin(), top.end());
    int boundary = 0;
    bool has_bottom = false, has_top = false;
    for (const auto& [f, count] : faces) {
      if (count != 1) {
        ok = ok && count == 2;
        continue;
      }
      ++boundary;
      if (f == bottom) has_bottom = true;
      else if (f == top) has_top = true;
      else {
        bool in_a_quad = false;
        for (int j = 0; j < 3 && !in_a_quad; ++j) {
          const std::array<Index, 4> quad = {u[j], u[(j + 1) % 3], w[j], w[(j + 1) % 3]};
          in_a_quad = std::all_of(f.begin(), f.end(), [&](Index v) { return std::find(quad.begin(), quad.end(), v) != quad.end(); });
        }
        ok = ok && in_a_quad;
      }
    }
    if (!ok || boundary != 8 || !has_bottom || !has_top) continue;
    // Mesh_data's order: the bottom turned towards the top.
    std::array<Index, 6> p = q;
    const Point nb = cross(sub(m.points[p[1]], m.points[p[0]]), sub(m.points[p[2]], m.points[p[0]]));
    Point rise{0, 0, 0};
    for (int j = 0; j < 3; ++j)
      for (int d = 0; d < 3; ++d) rise[d] += m.points[p[j + 3]][d] - m.points[p[j]][d];
    if (dot(nb, rise) < 0.0) std::swap(p[1], p[2]), std::swap(p[4], p[5]);
    for (std::size_t s : cells) used[s] = 1;
    prisms.push_back(p);
    prism_refs.push_back(ref_of(t));
  }
  if (prisms.empty()) return 0;
  std::vector<std::array<Index, 4>> tets;
  std::vector<int> refs;
  for (std::size_t t = 0; t < nt; ++t)
    if (!used[t]) {
      tets.push_back(m.tetrahedra[t]);
      if (m.tetrahedron_refs.size() == nt) refs.push_back(m.tetrahedron_refs[t]);
    }
  m.tetrahedra = std::move(tets);
  m.tetrahedron_refs = std::move(refs);
  m.prism_refs.resize(m.prisms.size(), 0);
  m.prisms.insert(m.prisms.end(), prisms.begin(), prisms.end());
  m.prism_refs.insert(m.prism_refs.end(), prism_refs.begin(), prism_refs.end());
  return prisms.size();
}

}  // namespace io
}  // namespace Anisotropic_remeshing_3

#endif
