// Anisotropic_remeshing_3 — boundary layers: a fan of normals at a convex
// ridge (doc/boundary_layers.md "Fans at convex ridges"). The parts built so
// far: the fan roots and their normals (ridge_fan), the strip of fan
// triangles along a ridge edge with the tets of its degenerate cells at the
// first layer (fan_cell_tets, fan_layer1_strip). The layer generator does not
// use them yet.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_FAN_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_FAN_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The fan of a body vertex at a straight convex ridge: its body triangles
/// in two smooth sides A and B, which meet along two ridge edges, the
/// normals n_0 = n_A ... n_m = n_B, turned about `axis` by equal steps.
struct Ridge_fan {
  Index root = invalid_index;
  Vector_3 axis = Vector_3::Zero();  ///< unit, n_A × n_B (or the ridge's direction when the sides are opposite)
  double angle = 0.0;                ///< between n_A and n_B, radians
  std::vector<Vector_3> normals;     ///< m + 1 unit normals, n_0 = n_A, n_m = n_B (or short of it, see ridge_fan)
  std::vector<Index> side_a, side_b; ///< the body triangles (indices into Body_surface::triangles()) of each side
  std::array<Index, 2> ridge = {invalid_index, invalid_index};  ///< the other ends of the two ridge edges
};

/// The fan of body vertex p (its body triangles `around`), or nothing when p
/// is no fan root: its triangles are not two smooth sides meeting along
/// exactly two ridge edges (an edge of p whose two triangles' normals differ
/// by more than `ridge_degrees`; a corner, a smooth vertex, a rim of the
/// body), the ridge is not convex seen from the domain (each side's other
/// vertices below the other side's plane), or the sides' normals differ by
/// `fan_degrees` or less. The fan has m = ceil(angle / fan_degrees)
/// intervals, so consecutive normals are angle / m ≤ fan_degrees apart.
/// With `short_of_b_degrees` = δ > 0 the fan ends δ short of n_B (its m
/// steps are (angle − δ) / m): along a straight ridge with planar sides,
/// every other root's fan so, so that no quad of a strip between two roots
/// is planar (fan_layer1_strip needs its last quad twisted).
inline std::optional<Ridge_fan> ridge_fan(const Body_surface& body, std::span<const Index> around, Index p,
                                          double fan_degrees, double short_of_b_degrees = 0.0, double ridge_degrees = 30.0) {
  if (!(fan_degrees > 0.0) || around.size() < 2) return std::nullopt;
  const double deg = std::numbers::pi / 180.0;
  // The triangles around p by their edges (p, x): two per edge, else a rim.
  auto other_ends = [&](Index k) {
    const auto& t = body.triangles()[k];
    int i = 0;
    while (t[i] != p) ++i;
    return std::array<Index, 2>{t[(i + 1) % 3], t[(i + 2) % 3]};  // p -> first, second -> p
  };
  auto unit = [&](Index k) -> Vector_3 { return body.area_normal(k).normalized(); };
  // Walk around p: from the triangle with p -> x, the next has x -> p... the
  // triangle whose edge (second -> p) is x.
  std::vector<Index> ring = {around[0]};
  while (ring.size() < around.size()) {
    const Index x = other_ends(ring.back())[1];
    Index next = invalid_index;
    for (Index k : around)
      if (other_ends(k)[0] == x) {
        if (next != invalid_index) return std::nullopt;  // non-manifold
        next = k;
      }
    if (next == invalid_index || next == ring.front()) return std::nullopt;  // open (a rim) or not one ring
    ring.push_back(next);
  }
  if (other_ends(ring.back())[1] != other_ends(ring.front())[0]) return std::nullopt;
  // Ridge edges: between ring[i] and ring[i + 1].
  const std::size_t n = ring.size();
  const double c = std::cos(ridge_degrees * deg);
  std::vector<std::size_t> cuts;
  for (std::size_t i = 0; i < n; ++i)
    if (unit(ring[i]).dot(unit(ring[(i + 1) % n])) < c) cuts.push_back(i);
  if (cuts.size() != 2) return std::nullopt;
  Ridge_fan fan;
  fan.root = p;
  // Side A: from ring[cuts[0] + 1] to ring[cuts[1]]; its first triangle has
  // the directed edge p -> x with x the first ridge neighbour.
  for (std::size_t i = (cuts[0] + 1) % n;; i = (i + 1) % n) {
    fan.side_a.push_back(ring[i]);
    if (i == cuts[1]) break;
  }
  for (std::size_t i = (cuts[1] + 1) % n;; i = (i + 1) % n) {
    fan.side_b.push_back(ring[i]);
    if (i == cuts[0]) break;
  }
  fan.ridge = {other_ends(fan.side_a.front())[0], other_ends(fan.side_a.back())[1]};
  auto side_normal = [&](const std::vector<Index>& side) {
    Vector_3 s = Vector_3::Zero();
    for (Index k : side) s += body.area_normal(k);
    return s;
  };
  const Vector_3 sa = side_normal(fan.side_a), sb = side_normal(fan.side_b);
  if (!(sa.norm() > 0.0) || !(sb.norm() > 0.0)) return std::nullopt;
  const Vector_3 na = sa.normalized(), nb = sb.normalized();
  for (Index k : fan.side_a)
    if (unit(k).dot(na) < c) return std::nullopt;
  for (Index k : fan.side_b)
    if (unit(k).dot(nb) < c) return std::nullopt;
  // Convex: each side's vertices off p below the other side's plane.
  const Vector_3 P = body.point(p);
  auto below = [&](const std::vector<Index>& side, const Vector_3& m) {
    for (Index k : side)
      for (Index v : body.triangles()[k])
        if (v != p && v != fan.ridge[0] && v != fan.ridge[1] && !((body.point(v) - P).dot(m) < 0.0)) return false;
    return true;
  };
  if (!below(fan.side_a, nb) || !below(fan.side_b, na)) return std::nullopt;
  fan.angle = std::atan2(na.cross(nb).norm(), na.dot(nb));
  if (!(fan.angle > fan_degrees * deg)) return std::nullopt;
  Vector_3 axis = na.cross(nb);
  if (axis.norm() < 1e-6) {  // opposite sides (a knife edge): the ridge's direction, out of n_A's plane
    axis = body.point(fan.ridge[1]) - body.point(fan.ridge[0]);
    axis -= axis.dot(na) * na;
    if (!(axis.norm() > 0.0)) return std::nullopt;
    // Turned so that axis × n_A points away from the body, beyond the edge.
    Vector_3 inward = Vector_3::Zero();
    for (Index k : fan.side_a) inward += body.point(body.triangles()[k][0]) + body.point(body.triangles()[k][1]) +
                                         body.point(body.triangles()[k][2]) - 3.0 * P;
    if (axis.cross(na).dot(inward) > 0.0) axis = -axis;
  }
  fan.axis = axis.normalized();
  const int m = int(std::ceil(fan.angle / (fan_degrees * deg) - 1e-12));
  const double span = fan.angle - std::clamp(short_of_b_degrees * deg, 0.0, 0.5 * fan.angle);
  for (int i = 0; i <= m; ++i) {
    const double a = span * double(i) / double(m);
    // n_A turned about the axis (n_A ⊥ axis): Rodrigues' formula.
    fan.normals.push_back((std::cos(a) * na + std::sin(a) * fan.axis.cross(na)).normalized());
  }
  if (!(short_of_b_degrees > 0.0)) fan.normals.back() = nb;
  return fan;
}

/// A corner of a fan triangle: the column of root `at_v` (else of the
/// strip's first end u) and its fan slot.
struct Fan_corner {
  bool at_v = false;
  int slot = 0;
  friend bool operator==(const Fan_corner&, const Fan_corner&) = default;
};

/// A triangle of the strip along a ridge edge (u, v): type u has two
/// corners at u, (v_j, u_i, u_{i+1}); type v two at v, (v_j, u_i, v_{j+1}).
/// Oriented like the body triangle of side A on the edge, which has u -> v,
/// so consecutive strip triangles share their edges turned the other way.
struct Fan_triangle {
  bool two_at_u = true;
  int i = 0, j = 0;  ///< the u slot and the v slot where the triangle starts
  std::array<Fan_corner, 3> corners() const {
    if (two_at_u) return {Fan_corner{true, j}, Fan_corner{false, i}, Fan_corner{false, i + 1}};
    return {Fan_corner{true, j}, Fan_corner{false, i}, Fan_corner{true, j + 1}};
  }
};

/// The two tets of the first layer's cell of strip triangle t (its bottom
/// the segment uv), by its two "quads" (u, v, v'_j, u'_i) before and after
/// it in the strip, each cut by a diagonal from u (to v'_j: `from_u`) or
/// from v (to u'_i). Vertex labels: 0 = u, 1 = v, 2 + i = u'_i, 3 + mu + j =
/// v'_j. Nothing when the cell cannot be cut so: two corners at u and both
/// quads cut from u (the halves (u, v, v'_j) cancel), or two at v and both
/// from v. Each tet is in the positive order when the strip's triangles'
/// normals (their corners' order) point away from the body.
inline std::optional<std::array<std::array<int, 4>, 2>> fan_cell_tets(const Fan_triangle& t, int mu, bool prev_from_u,
                                                                       bool next_from_u) {
  if (prev_from_u == next_from_u && next_from_u == t.two_at_u) return std::nullopt;
  const int top0 = 3 + mu + t.j, top1 = 2 + t.i, top2 = t.two_at_u ? 2 + t.i + 1 : 3 + mu + t.j + 1;
  // The tet on the top: the top triangle and the root below it (apex); the
  // other: the top tet with its top vertex `away` (off their common face)
  // replaced by the other root.
  int apex, away;
  if (t.two_at_u) {
    if (!prev_from_u && !next_from_u) apex = 1, away = top0;  // {v, u'_i, u'_i+1, v'_j} + {u, v, u'_i, u'_i+1}
    else if (prev_from_u) apex = 0, away = top1;              // {u, u'_i, u'_i+1, v'_j} + {u, v, u'_i+1, v'_j}
    else apex = 0, away = top2;                               // {u, u'_i, u'_i+1, v'_j} + {u, v, u'_i, v'_j}
  } else {
    if (prev_from_u && next_from_u) apex = 0, away = top1;    // {u, v'_j, v'_j+1, u'_i} + {u, v, v'_j, v'_j+1}
    else if (prev_from_u) apex = 1, away = top2;              // {v, v'_j, v'_j+1, u'_i} + {u, v, v'_j, u'_i}
    else apex = 1, away = top0;                               // {v, v'_j, v'_j+1, u'_i} + {u, v, v'_j+1, u'_i}
  }
  // The top triangle's normal points away from the body and the apex is
  // below it: (top1, top0, top2, apex) is positive; the other tet is on the
  // other side of their common face (its orientation turned back by a swap).
  const std::array<int, 4> top_tet = {top1, top0, top2, apex};
  std::array<int, 4> other = top_tet;
  for (int& x : other)
    if (x == away) x = 1 - apex;
  std::swap(other[0], other[1]);
  return std::array<std::array<int, 4>, 2>{top_tet, other};
}

/// A strip and its first layer's tets (fan_layer1_strip).
struct Fan_strip {
  std::vector<Fan_triangle> triangles;   ///< from side A (quad (0, 0)) to side B (quad (mu, mv))
  std::vector<std::array<int, 4>> tets;  ///< the first layer's cells, two tets each (labels of fan_cell_tets)
  bool first_from_u = false, last_from_u = false;  ///< the outer quads' diagonals
};

/// The strip along a ridge edge (u, v) between the fan slots 0..mu of u
/// and 0..mv of v (mv = 0: v has one column), slot 0 on side A of both, and
/// its first layer's cells (fan_cell_tets): a monotone path of mu + mv
/// triangles from quad (0, 0) to quad (mu, mv), each step a triangle with
/// two corners at u (i + 1) or at v (j + 1), and each quad's diagonal, such
/// that every cell can be cut and `positive` (a test of a tet's labels,
/// e.g. the exact orientation) holds for both its tets. The outer quads are
/// shared with the side prisms next to the strip: their diagonals may be
/// given (`first_from_u`, `last_from_u`; nothing: free, chosen here). Of
/// the paths that do, the one closest to the straight merge of i / mu and
/// j / mv (the sum of |i / mu - j / mv| over its quads). Nothing when none
/// does. Where two slots of u and v are parallel (a straight ridge), their
/// quad is planar and its tet {u, v, u'_i, v'_j} flat: no cell may use it,
/// which the outer diagonals of the prisms' lexicographic rule can forbid
/// (measured in test/boundary_layers_test.cpp).
template <class Positive>
std::optional<Fan_strip> fan_layer1_strip(int mu, int mv, std::optional<bool> first_from_u, std::optional<bool> last_from_u,
                                          Positive&& positive) {
  if (mu < 1 || mv < 0) return std::nullopt;
  const std::size_t W = std::size_t(mv + 1), none = std::size_t(-1);
  auto id = [&](int i, int j, int d) { return (std::size_t(i) * W + std::size_t(j)) * 2 + std::size_t(d); };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(std::size_t(mu + 1) * W * 2, inf);
  std::vector<std::size_t> before(cost.size(), none);
  auto deviation = [&](int i, int j) { return std::abs(double(i) / mu - (mv ? double(j) / mv : double(i) / mu)); };
  for (int d = 0; d < 2; ++d)
    if (!first_from_u || *first_from_u == (d == 1)) cost[id(0, 0, d)] = 0.0;
  // Quads in the order of i + j: every predecessor is settled first.
  for (int s = 0; s < mu + mv; ++s)
    for (int i = std::max(0, s - mv); i <= std::min(mu, s); ++i) {
      const int j = s - i;
      for (int d = 0; d < 2; ++d) {
        const double c0 = cost[id(i, j, d)];
        if (!(c0 < inf)) continue;
        for (int step_u = 0; step_u < 2; ++step_u) {
          if (step_u ? i == mu : j == mv) continue;
          const Fan_triangle t{step_u == 1, i, j};
          const int i2 = i + step_u, j2 = j + 1 - step_u;
          for (int d2 = 0; d2 < 2; ++d2) {
            if (i2 == mu && j2 == mv && last_from_u && *last_from_u != (d2 == 1)) continue;
            const auto two = fan_cell_tets(t, mu, d == 1, d2 == 1);
            if (!two || !positive((*two)[0]) || !positive((*two)[1])) continue;
            const double c = c0 + deviation(i2, j2);
            if (c < cost[id(i2, j2, d2)]) cost[id(i2, j2, d2)] = c, before[id(i2, j2, d2)] = id(i, j, d);
          }
        }
      }
    }
  const std::size_t end = cost[id(mu, mv, 0)] <= cost[id(mu, mv, 1)] ? id(mu, mv, 0) : id(mu, mv, 1);
  if (!(cost[end] < inf)) return std::nullopt;
  std::vector<std::size_t> path = {end};
  while (before[path.back()] != none) path.push_back(before[path.back()]);
  std::reverse(path.begin(), path.end());
  Fan_strip strip;
  strip.first_from_u = path.front() % 2 == 1;
  strip.last_from_u = path.back() % 2 == 1;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const std::size_t a = path[k], b = path[k + 1];
    const int i = int(a / 2 / W), j = int(a / 2 % W), i2 = int(b / 2 / W);
    const Fan_triangle t{i2 == i + 1, i, j};
    const auto two = fan_cell_tets(t, mu, a % 2 == 1, b % 2 == 1);
    strip.triangles.push_back(t);
    strip.tets.push_back((*two)[0]);
    strip.tets.push_back((*two)[1]);
  }
  return strip;
}

}  // namespace Anisotropic_remeshing_3

#endif
