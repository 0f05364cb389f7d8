// Anisotropic_remeshing_3 — a reference triangulation as the true geometry:
// a surface mesh (.mesh with Triangles, or .stl) whose triangles carry patch
// ids; the closest point of a patch is found by a CGAL AABB tree over that
// patch's triangles (one tree per patch), its normal is the closest
// triangle's (piecewise constant: this model is as smooth as its facets).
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

  /// From the triangles of `surface` (their refs are the patch ids; a missing
  /// ref is patch 0). Throws on an index out of range or a zero-area triangle.
  explicit Reference_surface_3(const Mesh_data& surface, const std::string& source = "reference surface") {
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
      patches_[k < surface.triangle_refs.size() ? surface.triangle_refs[k] : 0].triangles.push_back(tri);
    }
    for (auto& [id, p] : patches_) p.tree = std::make_unique<Tree>(p.triangles.begin(), p.triangles.end());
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
    const auto [point, triangle] = it->second.tree->closest_point_and_primitive(Kernel::Point_3(p[0], p[1], p[2]));
    const Kernel::Vector_3 n = CGAL::normal(triangle->vertex(0), triangle->vertex(1), triangle->vertex(2));
    const Vector_3 normal = Vector_3(n.x(), n.y(), n.z()).normalized();
    return {Vector_3(point.x(), point.y(), point.z()), normal, false};
  }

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
    std::unique_ptr<Tree> tree;
  };
  std::map<int, Patch> patches_;
};

static_assert(Surface_geometry_3<Reference_surface_3>);
static_assert(Surface_geometry_3<Analytic_geometry_3>);

}  // namespace Anisotropic_remeshing_3

#endif
