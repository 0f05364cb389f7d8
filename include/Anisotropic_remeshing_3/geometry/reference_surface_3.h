// Anisotropic_remeshing_3 — a reference triangulation as the true geometry:
// a surface mesh (.mesh with Triangles, or .stl) whose triangles carry patch
// ids; the closest point of a patch is found by a CGAL AABB tree over that
// patch's triangles (one tree per patch), its normal is the closest
// triangle's (piecewise constant: this model is as smooth as its facets).
//
// Curved (Interpolation::curved, what ar3 uses for the input's own boundary
// when no true geometry is given): the closest facet point, at barycentrics
// (u, v, w) of its triangle, is lifted onto the cubic Bézier triangle of that
// facet built from its corner points and the patch's vertex normals (the
// "PN triangle" of Vlachos, Peters, Boyd and Mitchell, 2001):
//   b300 = P1 (etc.),  w_ij = (P_j − P_i)·N_i,
//   b210 = (2 P1 + P2 − w_12 N1)/3 (and the five others alike),
//   E = mean of the six edge points, V = (P1 + P2 + P3)/3, b111 = E + (E − V)/2,
//   b(u, v, w) = Σ b_ijk 3!/(i! j! k!) u^i v^j w^k,
// with the normal interpolated linearly from N1..N3. The patch interpolates
// the input vertices, its edges depend only on their two ends (the surface is
// continuous across facets of a patch), a planar patch stays planar, and on a
// smooth surface it is O(h³) from it where the facets are O(h²): smoothing
// on it does not drift to the facets' error.
//
// The concept the engine's projection step is written against,
// Surface_geometry_3, is modelled by this class and by Analytic_geometry_3:
//   g.has_patch(patch) -> bool
//   g.project(patch, p) -> Surface_projection (closest point, unit normal)
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_REFERENCE_SURFACE_3_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_REFERENCE_SURFACE_3_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/STL.h>

#include <algorithm>
#include <array>
#include <concepts>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {


class Reference_surface_3 {
 public:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  enum class Interpolation { linear, curved };

  /// From the triangles of `surface` (their refs are the patch ids; a missing
  /// ref is patch 0). Throws on an index out of range or a zero-area triangle.
  explicit Reference_surface_3(const Mesh_data& surface, const std::string& source = "reference surface",
                               Interpolation interpolation = Interpolation::linear)
      : curved_(interpolation == Interpolation::curved) {
    if (surface.triangles.empty()) throw Error(source + ": no triangles");
    for (std::size_t k = 0; k < surface.triangles.size(); ++k) {
      const auto& t = surface.triangles[k];
      Kernel::Point_3 q[3];
      for (int c = 0; c < 3; ++c) {
        if (t[c] >= surface.points.size())
          throw Error(source + ": triangle " + std::to_string(k + 1) + " has vertex " + std::to_string(t[c] + 1) +
                      " of " + std::to_string(surface.points.size()));
        const auto& x = surface.points[t[c]];
        q[c] = Kernel::Point_3(x[0], x[1], x[2]);
      }
      const Kernel::Triangle_3 tri(q[0], q[1], q[2]);
      if (tri.is_degenerate()) throw Error(source + ": triangle " + std::to_string(k + 1) + " is degenerate");
      Patch& patch = patches_[k < surface.triangle_refs.size() ? surface.triangle_refs[k] : 0];
      patch.triangles.push_back(tri);
      patch.corners.push_back(t);
    }
    for (auto& [id, p] : patches_) {
      p.tree = std::make_unique<Tree>(p.triangles.begin(), p.triangles.end());
      if (curved_) p.build_normals(surface);
    }
  }

  /// Reads an .stl (ASCII or binary: one patch, id 1) through CGAL.
  static Reference_surface_3 from_stl(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the STL file");
    std::vector<std::array<double, 3>> points;
    std::vector<std::array<int, 3>> facets;
    if (!CGAL::IO::read_STL(in, points, facets) || facets.empty())
      throw Error(path + ": not a readable STL surface (or no facets)");
    Mesh_data m;
    m.points = points;
    for (const auto& f : facets) {
      m.triangles.push_back({Index(f[0]), Index(f[1]), Index(f[2])});
      m.triangle_refs.push_back(1);
    }
    return Reference_surface_3(m, path);
  }

  bool has_patch(int patch) const { return patches_.count(patch) != 0; }

  Surface_projection project(int patch, const Vector_3& p) const {
    auto it = patches_.find(patch);
    if (it == patches_.end()) throw Error("reference surface: no triangles of patch " + std::to_string(patch));
    const Patch& surface = it->second;
    const auto [point, triangle] = surface.tree->closest_point_and_primitive(Kernel::Point_3(p[0], p[1], p[2]));
    const Kernel::Vector_3 n = CGAL::normal(triangle->vertex(0), triangle->vertex(1), triangle->vertex(2));
    const Vector_3 normal = Vector_3(n.x(), n.y(), n.z()).normalized();
    const Vector_3 foot(point.x(), point.y(), point.z());
    if (!curved_) return {foot, normal, false};
    return surface.lift(std::size_t(triangle - surface.triangles.begin()), foot, normal);
  }

  bool curved() const { return curved_; }

  std::size_t number_of_triangles(int patch) const {
    auto it = patches_.find(patch);
    return it == patches_.end() ? 0 : it->second.triangles.size();
  }

 private:
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  struct Patch {
    Triangles triangles;
    std::vector<std::array<Index, 3>> corners;  // the input vertices of each triangle
    std::map<Index, Vector_3> normals;          // unit vertex normals of this patch (curved only)
    std::vector<Vector_3> points;               // the input points (curved only)
    std::unique_ptr<Tree> tree;

    /// Vertex normals from this patch's triangles only (a ridge vertex gets
    /// one per patch), weighted as Max (1999): n_t / (|e1|² |e2|²).
    void build_normals(const Mesh_data& surface) {
      points.resize(surface.points.size());
      for (std::size_t i = 0; i < surface.points.size(); ++i)
        points[i] = Vector_3(surface.points[i][0], surface.points[i][1], surface.points[i][2]);
      for (const auto& c : corners)
        for (int k = 0; k < 3; ++k) {
          const Vector_3 &x = points[c[k]], e1 = points[c[(k + 1) % 3]] - x, e2 = points[c[(k + 2) % 3]] - x;
          const Vector_3 n = e1.cross(e2) / (e1.squaredNorm() * e2.squaredNorm());
          normals.try_emplace(c[k], Vector_3::Zero()).first->second += n;  // (Eigen does not zero-initialise)
        }
      for (auto& [v, n] : normals) n.normalize();
    }

    /// The point of the cubic Bézier (PN) triangle of triangle t at the
    /// barycentrics of `foot`, and the linearly interpolated normal.
    Surface_projection lift(std::size_t t, const Vector_3& foot, const Vector_3& facet_normal) const {
      const auto& c = corners[t];
      const Vector_3 P[3] = {points[c[0]], points[c[1]], points[c[2]]};
      const Vector_3 N[3] = {normals.at(c[0]), normals.at(c[1]), normals.at(c[2])};
      // Barycentrics of the foot (it is in the triangle, up to rounding).
      const Vector_3 e1 = P[1] - P[0], e2 = P[2] - P[0], d = foot - P[0];
      const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), den = d11 * d22 - d12 * d12;
      double l1 = (d22 * e1.dot(d) - d12 * e2.dot(d)) / den, l2 = (d11 * e2.dot(d) - d12 * e1.dot(d)) / den;
      l1 = std::clamp(l1, 0.0, 1.0), l2 = std::clamp(l2, 0.0, 1.0 - l1);
      const double b[3] = {1.0 - l1 - l2, l1, l2};
      // Edge control points b_ij (near P_i on edge ij).
      auto edge = [&](int i, int j) { return (2.0 * P[i] + P[j] - (P[j] - P[i]).dot(N[i]) * N[i]) / 3.0; };
      const Vector_3 b01 = edge(0, 1), b10 = edge(1, 0), b12 = edge(1, 2), b21 = edge(2, 1), b20 = edge(2, 0),
                     b02 = edge(0, 2);
      const Vector_3 E = (b01 + b10 + b12 + b21 + b20 + b02) / 6.0, V = (P[0] + P[1] + P[2]) / 3.0;
      const Vector_3 center = E + 0.5 * (E - V);
      const double u = b[0], v = b[1], w = b[2];
      const Vector_3 x = u * u * u * P[0] + v * v * v * P[1] + w * w * w * P[2] +
                         3.0 * (u * u * v * b01 + u * v * v * b10 + v * v * w * b12 + v * w * w * b21 +
                                w * w * u * b20 + w * u * u * b02) +
                         6.0 * u * v * w * center;
      Vector_3 n = u * N[0] + v * N[1] + w * N[2];
      if (!(n.norm() > 0.0) || n.dot(facet_normal) <= 0.0) n = facet_normal;  // opposed normals: keep the facet's
      return {x, n.normalized(), false};
    }
  };
  bool curved_ = false;
  std::map<int, Patch> patches_;
};

static_assert(Surface_geometry_3<Reference_surface_3>);
static_assert(Surface_geometry_3<Analytic_geometry_3>);

}  // namespace Anisotropic_remeshing_3

#endif
