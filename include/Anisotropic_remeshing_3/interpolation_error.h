// Anisotropic_remeshing_3 — analytic scalar fields and the interpolation error
// of a mesh for them: what the adaptive loop (adaptive_loop.h) evaluates and
// measures when no flow solver is attached.
//
// The error of a mesh for u is that of the piecewise-linear interpolant Πu
// (Πu = u at the vertices, linear in each tet):
//   ‖u − Πu‖_L2 = ( Σ_K ∫_K (u − Πu)² )^(1/2),
// each tet's integral by a Grundmann–Möller rule (quadrature.h).
#ifndef ANISOTROPIC_REMESHING_3_INTERPOLATION_ERROR_H
#define ANISOTROPIC_REMESHING_3_INTERPOLATION_ERROR_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/quadrature.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A scalar field given by a formula: what a flow solver would compute.
struct Scalar_field_3 {
  std::string name;
  std::string formula;  ///< for reports
  std::function<double(const Vector_3&)> value;
  double operator()(const Vector_3& p) const { return value(p); }
};

namespace analytic_fields {

/// The convergence field of the Lp tests: a steep tanh across the oblique plane
/// x + y + z = 1.5 plus a weak quadratic that keeps the Hessian non-degenerate.
inline Scalar_field_3 tanh_plane() {
  return {"tanh-plane", "tanh(40 (x + y + z - 1.5)) + 0.1 (x^2 + y^2 + z^2)", [](const Vector_3& p) {
            return std::tanh(40.0 * (p[0] + p[1] + p[2] - 1.5)) + 0.1 * p.squaredNorm();
          }};
}

/// A spherical shock of radius 0.35 around the cube's centre.
inline Scalar_field_3 spherical_shock() {
  return {"spherical-shock", "tanh(30 (|x - (0.5,0.5,0.5)| - 0.35)) + 0.1 (x^2 + y^2 + z^2)",
          [](const Vector_3& p) {
            return std::tanh(30.0 * ((p - Vector_3(0.5, 0.5, 0.5)).norm() - 0.35)) + 0.1 * p.squaredNorm();
          }};
}

/// A wavy shear layer: the velocity of a mixing layer at z = 0.5 + 0.1 sin(2πx).
inline Scalar_field_3 shear_layer() {
  return {"shear-layer", "tanh(50 (z - 0.5 - 0.1 sin(2 pi x))) + 0.1 (x^2 + y^2 + z^2)", [](const Vector_3& p) {
            return std::tanh(50.0 * (p[2] - 0.5 - 0.1 * std::sin(2.0 * std::numbers::pi * p[0]))) +
                   0.1 * p.squaredNorm();
          }};
}

/// A quadratic (constant Hessian diag(2, 8, 18)): the Lp metric is then uniform and anisotropic.
inline Scalar_field_3 quadratic() {
  return {"quadratic", "x^2 + 4 y^2 + 9 z^2",
          [](const Vector_3& p) { return p[0] * p[0] + 4.0 * p[1] * p[1] + 9.0 * p[2] * p[2]; }};
}

inline std::vector<std::string> names() { return {"tanh-plane", "spherical-shock", "shear-layer", "quadratic"}; }

/// The field of that name; Error naming the choices otherwise.
inline Scalar_field_3 by_name(const std::string& name) {
  if (name == "tanh-plane") return tanh_plane();
  if (name == "spherical-shock") return spherical_shock();
  if (name == "shear-layer") return shear_layer();
  if (name == "quadratic") return quadratic();
  std::string list;
  for (const std::string& n : names()) list += (list.empty() ? "" : ", ") + n;
  throw Error("unknown analytic field '" + name + "' (expected one of " + list + ")");
}

/// "fields:" and a line per field with its formula (the epilog of `ar3 loop --help`).
inline std::string help_list() {
  std::string s = "fields:";
  for (const std::string& name : names()) s += "\n  " + name + std::string(18 - name.size(), ' ') + by_name(name).formula;
  return s;
}

}  // namespace analytic_fields

/// The interpolation error of a mesh for a field.
struct Interpolation_error {
  double l2 = 0.0;      ///< ‖u − Πu‖_L2
  double linf = 0.0;    ///< max |u − Πu| over the quadrature points
  double volume = 0.0;  ///< of the mesh (the rule integrates 1 exactly)
};

/// ‖u − Πu‖ over `mesh`, Πu the linear interpolant of `vertex_values` (u at
/// the vertices, or any vertex field: then the error of that field against u).
/// `rule_index` s of the Grundmann–Möller rule (degree 2s + 1; default 3, 35 points).
inline Interpolation_error interpolation_error(const Mesh_data& mesh, std::span<const double> vertex_values,
                                               const Scalar_field_3& u, int rule_index = 3) {
  if (vertex_values.size() != mesh.points.size())
    throw Error("interpolation error: " + std::to_string(vertex_values.size()) + " vertex values for " +
                std::to_string(mesh.points.size()) + " vertices");
  const std::vector<Tet_quadrature_point> rule = grundmann_moller_rule(rule_index);
  Interpolation_error e;
  double sum = 0.0;
  for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k) {
    const auto& t = mesh.tetrahedra[k];
    std::array<Vector_3, 4> p;
    for (int c = 0; c < 4; ++c) {
      if (t[c] >= mesh.points.size())
        throw Error("interpolation error: tetrahedron " + std::to_string(k + 1) + " has vertex " +
                    std::to_string(t[c] + 1) + " of " + std::to_string(mesh.points.size()));
      p[c] = Vector_3(mesh.points[t[c]][0], mesh.points[t[c]][1], mesh.points[t[c]][2]);
    }
    const double volume = std::abs(tet_volume(p[0], p[1], p[2], p[3]));
    double integral = 0.0;
    for (const Tet_quadrature_point& q : rule) {
      Vector_3 x = Vector_3::Zero();
      double linear = 0.0;
      for (int c = 0; c < 4; ++c) x += q.barycentric[c] * p[c], linear += q.barycentric[c] * vertex_values[t[c]];
      const double diff = u(x) - linear;
      integral += q.weight * diff * diff;
      e.linf = std::max(e.linf, std::abs(diff));
    }
    sum += volume * integral;
    e.volume += volume;
  }
  e.l2 = std::sqrt(std::max(0.0, sum));
  return e;
}

/// u at every vertex of `mesh`.
inline std::vector<double> evaluate_at_vertices(const Mesh_data& mesh, const Scalar_field_3& u) {
  std::vector<double> values(mesh.points.size());
  for (std::size_t v = 0; v < values.size(); ++v) {
    values[v] = u(Vector_3(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]));
    if (!std::isfinite(values[v]))
      throw Error("field " + u.name + ": not a finite number at vertex " + std::to_string(v + 1));
  }
  return values;
}

}  // namespace Anisotropic_remeshing_3

#endif
