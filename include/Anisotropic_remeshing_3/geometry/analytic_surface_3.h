// Anisotropic_remeshing_3 — analytic surfaces: plane, sphere, cylinder, cone,
// torus, each with its closest point and unit normal, and a geometry that
// assigns them to boundary patch ids (the true geometry new boundary points
// are projected to; issue "Surfaces", doc/design.md "The engine").
//
// Closest points, with a = the axis (unit), c = the centre / a point of the
// axis / the apex:
//   plane    p − ((p − c)·n) n
//   sphere   c + r (p − c)/|p − c|
//   cylinder q + r d/|d|, q = c + ((p − c)·a) a the foot on the axis, d = p − q
//   cone     half angle α: in the half-plane of the axis and p, with axial
//            coordinate z = (p − c)·a and radial ρ = |p − c − z a|, the
//            generator g = (sin α, cos α) (radial, axial); t = (ρ, z)·g; the
//            closest point is c + t (cos α a + sin α e_ρ) for t > 0, the apex
//            otherwise (one nappe, the side a points to)
//   torus    major radius R, minor r: the tube centre k = c + R e_ρ (e_ρ the
//            radial direction of p in the plane ⟂ a), then k + r (p − k)/|p − k|
// Normals point away from the centre, the axis or the tube centre (the plane's
// is the given n). Points on an axis or at a centre, where the closest point
// is not unique, take a fixed choice and are flagged by `ambiguous`.
//
// Principal curvatures at the closest point (`curvature`, unsigned here: the
// surface metric uses |κ|): plane 0, 0; sphere 1/r, 1/r; cylinder 1/r around
// the axis, 0 along it; cone cos α / ρ around (ρ the distance to the axis), 0
// along the generator, undefined at the apex; torus 1/r around the tube and
// |cos θ| / (R + r cos θ) around the axis (θ the angle on the tube from the
// outer equator).
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_ANALYTIC_SURFACE_3_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_ANALYTIC_SURFACE_3_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>  // Surface_projection, Surface_geometry_3
#include <Anisotropic_remeshing_3/error.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <concepts>
#include <string>
#include <variant>

namespace Anisotropic_remeshing_3 {

/// Principal curvatures at a surface point, k_max ≥ k_min, along the unit
/// tangents d_max, d_min, with the unit normal; not `defined` at singular
/// points (a cone's apex, an axis).
struct Surface_curvature {
  bool defined = false;
  double k_max = 0.0, k_min = 0.0;
  Vector_3 d_max = Vector_3::Zero(), d_min = Vector_3::Zero(), normal = Vector_3::Zero();
};

namespace geometry_detail {

/// A unit vector orthogonal to the unit vector a.
inline Vector_3 any_orthogonal(const Vector_3& a) {
  const Vector_3 b = std::abs(a[0]) < 0.9 ? Vector_3(1, 0, 0) : Vector_3(0, 1, 0);
  return a.cross(b).normalized();
}

/// (p − c) split into its axial part z and its radial unit direction e (and length rho).
struct Axial {
  double z, rho;
  Vector_3 e;
  bool on_axis;
};
inline Axial axial(const Vector_3& p, const Vector_3& c, const Vector_3& a) {
  const Vector_3 d = p - c;
  const double z = d.dot(a);
  const Vector_3 radial = d - z * a;
  const double rho = radial.norm();
  // Relative to the point's distance from c: below 1e-14 the direction is noise.
  const bool on_axis = !(rho > 1e-14 * std::max(1.0, d.norm()));
  return {z, rho, on_axis ? any_orthogonal(a) : Vector_3(radial / rho), on_axis};
}

}  // namespace geometry_detail

namespace geometry_detail {

/// Curvature k1 along d1 and k2 along n × d1 (ordered so that k_max ≥ k_min).
inline Surface_curvature principal(const Vector_3& n, const Vector_3& d1, double k1, double k2, bool defined = true) {
  Surface_curvature c;
  c.defined = defined;
  c.normal = n;
  const Vector_3 d2 = n.cross(d1).normalized();
  if (k1 >= k2) c.k_max = k1, c.d_max = d1, c.k_min = k2, c.d_min = d2;
  else c.k_max = k2, c.d_max = d2, c.k_min = k1, c.d_min = d1;
  return c;
}

}  // namespace geometry_detail

struct Plane_surface {
  Vector_3 point, normal;  // normal: unit
  Surface_projection project(const Vector_3& p) const { return {p - (p - point).dot(normal) * normal, normal}; }
  Surface_curvature curvature(const Vector_3&) const {
    return geometry_detail::principal(normal, geometry_detail::any_orthogonal(normal), 0.0, 0.0);
  }
};

struct Sphere_surface {
  Vector_3 center;
  double radius;
  Surface_projection project(const Vector_3& p) const {
    const Vector_3 d = p - center;
    const double n = d.norm();
    const bool at_centre = !(n > 1e-14 * radius);
    const Vector_3 e = at_centre ? Vector_3(0, 0, 1) : Vector_3(d / n);
    return {center + radius * e, e, at_centre};
  }
  Surface_curvature curvature(const Vector_3& p) const {
    const Surface_projection q = project(p);
    return geometry_detail::principal(q.normal, geometry_detail::any_orthogonal(q.normal), 1.0 / radius, 1.0 / radius,
                                      !q.ambiguous);
  }
};

struct Cylinder_surface {
  Vector_3 point, axis;  // axis: unit
  double radius;
  Surface_projection project(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, point, axis);
    return {point + x.z * axis + radius * x.e, x.e, x.on_axis};
  }
  Surface_curvature curvature(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, point, axis);
    return geometry_detail::principal(x.e, axis.cross(x.e).normalized(), 1.0 / radius, 0.0, !x.on_axis);
  }
};

struct Cone_surface {
  Vector_3 apex, axis;  // axis: unit, towards the nappe
  double half_angle;    // radians, in (0, π/2)
  Surface_projection project(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, apex, axis);
    const double s = std::sin(half_angle), c = std::cos(half_angle);
    const Vector_3 generator = c * axis + s * x.e;  // unit, along the surface from the apex
    const Vector_3 normal = -s * axis + c * x.e;    // unit, away from the axis
    const double t = x.rho * s + x.z * c;
    if (t <= 0.0) return {apex, normal, true};  // behind the apex: the apex is closest
    return {apex + t * generator, normal, x.on_axis};
  }
  Surface_curvature curvature(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, apex, axis);
    const double s = std::sin(half_angle), c = std::cos(half_angle);
    const double t = x.rho * s + x.z * c, rho = t * s;  // the closest point's distance to the axis
    const Vector_3 normal = -s * axis + c * x.e;
    const bool defined = !x.on_axis && rho > 0.0;
    return geometry_detail::principal(normal, axis.cross(x.e).normalized(), defined ? c / rho : 0.0, 0.0, defined);
  }
};

struct Torus_surface {
  Vector_3 center, axis;  // axis: unit
  double major_radius, minor_radius;
  Surface_projection project(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, center, axis);
    const Vector_3 tube_centre = center + major_radius * x.e;
    const Vector_3 d = p - tube_centre;
    const double n = d.norm();
    const bool at_tube_centre = !(n > 1e-14 * minor_radius);
    const Vector_3 e = at_tube_centre ? x.e : Vector_3(d / n);
    return {tube_centre + minor_radius * e, e, x.on_axis || at_tube_centre};
  }
  Surface_curvature curvature(const Vector_3& p) const {
    const geometry_detail::Axial x = geometry_detail::axial(p, center, axis);
    const Surface_projection q = project(p);
    const double cos_theta = q.normal.dot(x.e);  // 1 on the outer equator, −1 on the inner
    const double around_axis = std::abs(cos_theta) / (major_radius + minor_radius * cos_theta);
    return geometry_detail::principal(q.normal, axis.cross(x.e).normalized(), around_axis, 1.0 / minor_radius,
                                      !q.ambiguous);
  }
};

/// One analytic surface of any of the five kinds.
class Analytic_surface_3 {
 public:
  using Kind = std::variant<Plane_surface, Sphere_surface, Cylinder_surface, Cone_surface, Torus_surface>;
  /// Largest coordinate or size accepted: beyond it the closest-point
  /// arithmetic (squares, sums of products) could overflow to infinity.
  static constexpr double max_extent = 1e100;

  /// Checked constructors: directions are normalized, sizes must be positive;
  /// points and sizes are finite and at most max_extent in magnitude.
  static Analytic_surface_3 plane(const Vector_3& point, const Vector_3& normal) {
    return Analytic_surface_3(Plane_surface{bounded(point, "plane point"), unit(normal, "plane normal")}, "plane");
  }
  static Analytic_surface_3 sphere(const Vector_3& center, double radius) {
    return Analytic_surface_3(Sphere_surface{bounded(center, "sphere centre"), positive(radius, "sphere radius")}, "sphere");
  }
  static Analytic_surface_3 cylinder(const Vector_3& point, const Vector_3& axis, double radius) {
    return Analytic_surface_3(Cylinder_surface{bounded(point, "cylinder axis point"), unit(axis, "cylinder axis"), positive(radius, "cylinder radius")},
                              "cylinder");
  }
  /// `half_angle` in radians, in (0, π/2).
  static Analytic_surface_3 cone(const Vector_3& apex, const Vector_3& axis, double half_angle) {
    if (!(half_angle > 0.0 && half_angle < std::numbers::pi / 2))
      throw Error("cone half angle must be in (0, 90) degrees, got " + std::to_string(half_angle * 180 / std::numbers::pi));
    return Analytic_surface_3(Cone_surface{bounded(apex, "cone apex"), unit(axis, "cone axis"), half_angle}, "cone");
  }
  static Analytic_surface_3 torus(const Vector_3& center, const Vector_3& axis, double major_radius,
                                  double minor_radius) {
    positive(major_radius, "torus major radius");
    positive(minor_radius, "torus minor radius");
    if (!(minor_radius < major_radius))
      throw Error("torus minor radius must be below the major radius (a ring torus), got " +
                  std::to_string(minor_radius) + " >= " + std::to_string(major_radius));
    return Analytic_surface_3(Torus_surface{bounded(center, "torus centre"), unit(axis, "torus axis"), major_radius, minor_radius}, "torus");
  }

  Surface_projection project(const Vector_3& p) const {
    return std::visit([&](const auto& s) { return s.project(p); }, kind_);
  }
  /// Principal curvatures (unsigned) at the closest point to p.
  Surface_curvature curvature(const Vector_3& p) const {
    return std::visit([&](const auto& s) { return s.curvature(p); }, kind_);
  }
  /// Unsigned distance from p to the surface.
  double distance(const Vector_3& p) const { return (project(p).point - p).norm(); }
  const std::string& name() const { return name_; }
  const Kind& kind() const { return kind_; }

 private:
  Analytic_surface_3(Kind k, std::string name) : kind_(std::move(k)), name_(std::move(name)) {}
  static Vector_3 unit(const Vector_3& v, const char* what) {
    const double n = v.stableNorm();  // no overflow for large finite components
    if (!(n > 0.0) || !std::isfinite(n)) throw Error(std::string(what) + " must be a non-zero finite vector");
    return v / n;
  }
  static double positive(double x, const char* what) {
    if (!(x > 0.0) || !std::isfinite(x)) throw Error(std::string(what) + " must be a positive number, got " + std::to_string(x));
    if (x > max_extent) throw Error(std::string(what) + " must be at most 1e100, got " + format_number(x));
    return x;
  }
  static Vector_3 bounded(const Vector_3& p, const char* what) {
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(p[i]) <= max_extent))
        throw Error(std::string(what) + " must have finite coordinates of at most 1e100 in magnitude, got " +
                    format_number(p[i]));
    return p;
  }
  static std::string format_number(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", x);
    return buffer;
  }
  Kind kind_;
  std::string name_;
};

/// Analytic surfaces assigned to boundary patch ids: the true geometry of
/// those patches. Patches not assigned keep their discrete surface.
class Analytic_geometry_3 {
 public:
  void assign(int patch, Analytic_surface_3 surface) {
    if (!surfaces_.emplace(patch, std::move(surface)).second)
      throw Error("patch " + std::to_string(patch) + " is given two surfaces");
  }
  bool has_patch(int patch) const { return surfaces_.count(patch) != 0; }
  const Analytic_surface_3& surface(int patch) const {
    auto it = surfaces_.find(patch);
    if (it == surfaces_.end()) throw Error("no analytic surface for patch " + std::to_string(patch));
    return it->second;
  }
  /// The closest point of patch `patch`'s surface to p, and its normal.
  Surface_projection project(int patch, const Vector_3& p) const { return surface(patch).project(p); }
  /// The principal curvatures of patch `patch`'s surface at the closest point to p.
  Surface_curvature curvature(int patch, const Vector_3& p) const { return surface(patch).curvature(p); }
  const std::map<int, Analytic_surface_3>& surfaces() const { return surfaces_; }
  /// The line of the geometry file that gave a patch its surface (0: none).
  void set_line(int patch, int line) { lines_[patch] = line; }
  int line(int patch) const {
    auto it = lines_.find(patch);
    return it == lines_.end() ? 0 : it->second;
  }

 private:
  std::map<int, Analytic_surface_3> surfaces_;
  std::map<int, int> lines_;
};

}  // namespace Anisotropic_remeshing_3

#endif
