// Anisotropic_remeshing_3 — Boundary_projector: any model of
// Surface_geometry_3 (analytic surfaces, a reference triangulation, a CAD
// model) behind the one type the engine holds. Below the operators
// (operators/boundary_projection.h puts points on it) and the geometry
// sources that build one (jobs/geometry_source.h).
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_BOUNDARY_PROJECTOR_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_BOUNDARY_PROJECTOR_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>  // Surface_geometry_3, Surface_projection

#include <concepts>
#include <functional>
#include <optional>

namespace Anisotropic_remeshing_3 {

/// Any model of Surface_geometry_3 behind one type (the engine is not a
/// template over the geometry). Holds a reference: the geometry must outlive it.
class Boundary_projector {
 public:
  Boundary_projector() = default;
  /// A geometry may also know its ridges: `g.project_ridge(patch_a, patch_b,
  /// p)` -> std::optional<Vector_3>, the closest point on the curve where the
  /// two patches meet (a CAD model's shared edges). Ridge points then go
  /// there directly instead of by alternating projections onto both patches.
  template <Surface_geometry_3 G>
  explicit Boundary_projector(const G& g)
      : has_([&g](int patch) { return bool(g.has_patch(patch)); }),
        project_([&g](int patch, const Vector_3& p) { return Surface_projection(g.project(patch, p)); }) {
    if constexpr (Ridge_projecting_geometry_3<G>)
      ridge_ = [&g](int a, int b, const Vector_3& p) { return std::optional<Vector_3>(g.project_ridge(a, b, p)); };
  }
  bool has_patch(int patch) const { return has_ && has_(patch); }
  Surface_projection project(int patch, const Vector_3& p) const { return project_(patch, p); }
  bool knows_ridges() const { return bool(ridge_); }
  /// The closest point on the ridge between patches a and b; nullopt when
  /// the geometry does not know it.
  std::optional<Vector_3> project_ridge(int a, int b, const Vector_3& p) const {
    return ridge_ ? ridge_(a, b, p) : std::nullopt;
  }

 private:
  std::function<bool(int)> has_;
  std::function<Surface_projection(int, const Vector_3&)> project_;
  std::function<std::optional<Vector_3>(int, int, const Vector_3&)> ridge_;
};
static_assert(Surface_geometry_3<Boundary_projector>);

}  // namespace Anisotropic_remeshing_3

#endif
