// Anisotropic_remeshing_3 — carries vertex fields from an old mesh to the
// points of a new one (the "interpolate" step of the adaptive loop).
//
// Point location: a barycentric walk over the old mesh's face adjacency,
// started from the tet that held the previous point (consecutive points of a
// mesh are usually close), stepping through the face of most negative
// barycentric coordinate (after a few steps, along the straight segment
// from the current tet to p instead, which cannot cycle), for a bounded
// number of steps. It fails when it
// reaches the boundary (a point outside, or a non-convex domain in the way)
// or runs out of steps; then a CGAL AABB tree over the old boundary triangles
// (built on first need) gives the closest boundary point q and its tet:
//   * p outside (p − q along the face's outward normal): the value at q, the
//     closest value (no extrapolation, so e.g. a positive density stays positive);
//   * p inside: a second walk from q's tet, and a scan of all tets as the last resort.
//
// Interpolation is linear (barycentric) for scalar and vector fields; tensor
// fields are interpolated Log-Euclidean (eq. 5) where the four corner tensors
// are SPD (metrics), linearly otherwise (e.g. a stress tensor).
#ifndef ANISOTROPIC_REMESHING_3_SOLUTION_INTERPOLATION_H
#define ANISOTROPIC_REMESHING_3_SOLUTION_INTERPOLATION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Counters of the point location, to see how often the walk was enough.
struct Interpolation_stats {
  std::size_t points = 0;          ///< points located
  std::size_t walk_steps = 0;      ///< tets visited by all walks
  std::size_t fallback_calls = 0;  ///< walks that failed and went to the AABB tree
  std::size_t outside = 0;         ///< points found outside the old mesh (closest value used)
  std::size_t full_scans = 0;      ///< points that needed the scan of all tets
};

/// Where a point is: a tet of the old mesh and barycentric weights in it
/// (non-negative, summing to 1; for a point outside, those of the closest point).
struct Point_location {
  Index tet = invalid_index;
  std::array<double, 4> weights{0, 0, 0, 0};
  bool inside = true;
};

/// Point location in a tet mesh given as Mesh_data (which must outlive it).
class Point_locator {
 public:
  explicit Point_locator(const Mesh_data& mesh) : mesh_(mesh) {
    const std::size_t nt = mesh.tetrahedra.size();
    if (nt == 0) throw Error("solution interpolation: the old mesh has no tetrahedra");
    for (const auto& t : mesh.tetrahedra)
      for (Index v : t)
        if (v >= mesh.points.size())
          throw Error("solution interpolation: a tetrahedron refers to vertex " + std::to_string(v + 1) + " of " +
                      std::to_string(mesh.points.size()));
    // Face adjacency: sort (face key, tet, local face); equal keys are neighbours.
    struct Side {
      std::array<Index, 3> key;
      Index tet;
      int face;
    };
    std::vector<Side> sides;
    sides.reserve(4 * nt);
    for (Index k = 0; k < nt; ++k)
      for (int i = 0; i < 4; ++i) {
        const auto& t = mesh.tetrahedra[k];
        std::array<Index, 3> key{t[(i + 1) % 4], t[(i + 2) % 4], t[(i + 3) % 4]};
        std::sort(key.begin(), key.end());
        sides.push_back({key, k, i});
      }
    std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.key < b.key; });
    neighbor_.assign(nt, {invalid_index, invalid_index, invalid_index, invalid_index});
    for (std::size_t s = 0; s < sides.size();) {
      std::size_t e = s + 1;
      while (e < sides.size() && sides[e].key == sides[s].key) ++e;
      if (e - s == 2) {
        neighbor_[sides[s].tet][sides[s].face] = sides[s + 1].tet;
        neighbor_[sides[s + 1].tet][sides[s + 1].face] = sides[s].tet;
      } else if (e - s == 1) {
        boundary_sides_.push_back({sides[s].tet, Index(sides[s].face)});
      }
      s = e;
    }
    max_steps_ = std::size_t(200 + 10 * std::cbrt(double(nt)));
  }

  /// Barycentric coordinates of p in tet t (signed; sum 1).
  std::array<double, 4> barycentric(Index t, const Vector_3& p) const {
    const auto& v = mesh_.tetrahedra[t];
    const Vector_3 a = point(v[0]), b = point(v[1]), c = point(v[2]), d = point(v[3]);
    const double vol = tet_volume(a, b, c, d);
    if (vol == 0.0) return {-1, -1, -1, -1};  // flat: never "inside", walk on
    return {tet_volume(p, b, c, d) / vol, tet_volume(a, p, c, d) / vol, tet_volume(a, b, p, d) / vol,
            tet_volume(a, b, c, p) / vol};
  }

  /// Locates p, starting the walk from `hint` (e.g. the previous point's tet).
  Point_location locate(const Vector_3& p, Index hint, Interpolation_stats& stats) const {
    ++stats.points;
    Point_location loc;
    if (walk(p, hint < neighbor_.size() ? hint : 0, loc, stats)) return loc;
    ++stats.fallback_calls;
    build_tree();
    const auto closest = tree_->closest_point_and_primitive(Cgal_point(p[0], p[1], p[2]));
    const std::size_t side = std::size_t(closest.second - triangles_.begin());
    const Index t = boundary_sides_[side][0];
    const int face = int(boundary_sides_[side][1]);
    const Vector_3 q(closest.first.x(), closest.first.y(), closest.first.z());
    // Outward normal of the face: away from the opposite vertex.
    const auto& tv = mesh_.tetrahedra[t];
    const Vector_3 f0 = point(tv[(face + 1) % 4]), f1 = point(tv[(face + 2) % 4]), f2 = point(tv[(face + 3) % 4]);
    Vector_3 normal = (f1 - f0).cross(f2 - f0);
    if (normal.dot(f0 - point(tv[face])) < 0) normal = -normal;
    if ((p - q).dot(normal) > 0.0) {
      ++stats.outside;
      loc.tet = t;
      loc.weights = clamped(barycentric(t, q));
      loc.inside = false;
      return loc;
    }
    if (walk(p, t, loc, stats)) return loc;
    // Last resort: the tet where p is least outside.
    ++stats.full_scans;
    double best = -std::numeric_limits<double>::infinity();
    for (Index k = 0; k < neighbor_.size(); ++k) {
      const auto w = barycentric(k, p);
      const double worst = *std::min_element(w.begin(), w.end());
      if (worst > best) best = worst, loc.tet = k, loc.weights = w;
    }
    loc.weights = clamped(loc.weights);
    loc.inside = best >= -tolerance;
    return loc;
  }

  const std::vector<std::array<Index, 4>>& neighbors() const { return neighbor_; }

 private:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Cgal_point = Kernel::Point_3;
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  static constexpr double tolerance = 1e-10;  // barycentric slack for points on faces
  static constexpr std::size_t greedy_steps = 32;

  Vector_3 point(Index v) const { return {mesh_.points[v][0], mesh_.points[v][1], mesh_.points[v][2]}; }

  static std::array<double, 4> clamped(std::array<double, 4> w) {
    double sum = 0.0;
    for (double& x : w) x = std::max(0.0, x), sum += x;
    if (sum > 0.0)
      for (double& x : w) x /= sum;
    else
      w = {0.25, 0.25, 0.25, 0.25};
    return w;
  }

  bool walk(const Vector_3& p, Index t, Point_location& loc, Interpolation_stats& stats) const {
    Vector_3 from = Vector_3::Zero();  // start of the straight walk, once it begins
    for (std::size_t step = 0; step < max_steps_; ++step) {
      ++stats.walk_steps;
      const auto w = barycentric(t, p);
      int exit = int(std::min_element(w.begin(), w.end()) - w.begin());
      if (w[exit] >= -tolerance) {
        loc.tet = t, loc.weights = clamped(w), loc.inside = true;
        return true;
      }
      // The greedy choice (most negative coordinate) can cycle on non-Delaunay
      // meshes, and so can random visibility walks (both did on jittered
      // cubes). After a few steps, walk the straight segment from the current
      // tet's centroid to p instead: leave each tet through the face the
      // segment crosses first; the crossing parameter only grows, so it ends.
      if (step == greedy_steps) {
        const auto& tv = mesh_.tetrahedra[t];
        from = 0.25 * (point(tv[0]) + point(tv[1]) + point(tv[2]) + point(tv[3]));
      }
      if (step >= greedy_steps) {
        const auto wf = barycentric(t, from);
        double first = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 4; ++i) {
          if (!(w[i] < -tolerance)) continue;
          const double crossing = wf[i] / (wf[i] - w[i]);  // λ_i((1−s) from + s p) = 0
          if (crossing < first) first = crossing, exit = i;
        }
      }
      const Index next = neighbor_[t][exit];
      if (next == invalid_index) return false;  // at the boundary: outside, or a non-convex domain
      t = next;
    }
    return false;
  }

  /// Built at the first fallback; under a lock, so locators shared by
  /// threads (a Background_metric_field's copies) build it once.
  void build_tree() const {
    static std::mutex build_mutex;
    const std::lock_guard<std::mutex> lock(build_mutex);
    if (tree_) return;
    triangles_.reserve(boundary_sides_.size());
    for (const auto& s : boundary_sides_) {
      const auto& t = mesh_.tetrahedra[s[0]];
      auto cp = [&](Index v) { return Cgal_point(mesh_.points[v][0], mesh_.points[v][1], mesh_.points[v][2]); };
      const int f = int(s[1]);
      triangles_.emplace_back(cp(t[(f + 1) % 4]), cp(t[(f + 2) % 4]), cp(t[(f + 3) % 4]));
    }
    auto tree = std::make_unique<Tree>(triangles_.begin(), triangles_.end());
    tree->build();
    tree->accelerate_distance_queries();
    if (!triangles_.empty()) (void)tree->closest_point(triangles_.front().vertex(0));  // every lazy structure built now
    tree_ = std::move(tree);
  }

  const Mesh_data& mesh_;
  std::vector<std::array<Index, 4>> neighbor_;      // neighbour across the face opposite vertex i
  std::vector<std::array<Index, 2>> boundary_sides_;  // (tet, local face) of faces with no neighbour
  std::size_t max_steps_ = 0;
  mutable Triangles triangles_;
  mutable std::unique_ptr<Tree> tree_;
};

/// The fields of `old_sol` (at the vertices of `old_mesh`) at the points of `new_mesh`.
inline Solution_data interpolate_solution(const Mesh_data& old_mesh, const Solution_data& old_sol,
                                          const Mesh_data& new_mesh, Interpolation_stats& stats) {
  if (old_sol.vertex_count != old_mesh.points.size())
    throw Error("solution interpolation: the solution has " + std::to_string(old_sol.vertex_count) +
                " vertices but the old mesh has " + std::to_string(old_mesh.points.size()));
  for (std::size_t f = 0; f < old_sol.fields.size(); ++f) {
    const std::size_t expected = old_sol.vertex_count * std::size_t(field_size(old_sol.fields[f].kind));
    if (old_sol.fields[f].values.size() != expected)
      throw Error("solution interpolation: field " + std::to_string(f + 1) + " has " +
                  std::to_string(old_sol.fields[f].values.size()) + " values, expected " + std::to_string(expected));
  }
  const Point_locator locator(old_mesh);
  const std::size_t n = new_mesh.points.size();
  std::vector<Point_location> where(n);
  Index hint = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = new_mesh.points[i];
    where[i] = locator.locate({p[0], p[1], p[2]}, hint, stats);
    hint = where[i].tet;
  }

  Solution_data out;
  out.vertex_count = n;
  for (const Field_data& f : old_sol.fields) {
    Field_data g;
    g.name = f.name;
    g.kind = f.kind;
    const int size = field_size(f.kind);
    g.values.assign(n * std::size_t(size), 0.0);
    // Logarithms of the SPD tensors, once per old vertex.
    std::vector<Symmetric_3> logs;
    std::vector<std::uint8_t> spd;
    if (f.kind == Field_kind::symmetric_tensor) {
      logs.resize(old_sol.vertex_count);
      spd.assign(old_sol.vertex_count, 0);
      for (std::size_t v = 0; v < old_sol.vertex_count; ++v) {
        const Metric_3 m = Metric_3::from_components(std::span<const double>(f.values.data() + 6 * v, 6));
        if ((spd[v] = m.is_spd())) logs[v] = m.log();
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto& tet = old_mesh.tetrahedra[where[i].tet];
      const auto& w = where[i].weights;
      double* dst = g.values.data() + i * size;
      if (f.kind == Field_kind::symmetric_tensor && spd[tet[0]] && spd[tet[1]] && spd[tet[2]] && spd[tet[3]]) {
        Symmetric_3 sum;
        for (int c = 0; c < 4; ++c) sum += w[c] * logs[tet[c]];
        const Metric_3 m = Metric_3::exp(sum);
        std::copy(m.components().begin(), m.components().end(), dst);
        continue;
      }
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < size; ++k) dst[k] += w[c] * f.values[std::size_t(tet[c]) * size + k];
    }
    out.fields.push_back(std::move(g));
  }
  return out;
}

inline Solution_data interpolate_solution(const Mesh_data& old_mesh, const Solution_data& old_sol,
                                          const Mesh_data& new_mesh) {
  Interpolation_stats stats;
  return interpolate_solution(old_mesh, old_sol, new_mesh, stats);
}

}  // namespace Anisotropic_remeshing_3

#endif
