// Anisotropic_remeshing_3 — the cubic Hermite curve of a boundary edge
// (eq. 9): the geometry the surface metric (metric_fields/surface_metric.h:
// mid-edge points, the input's own deviation) and the edge split's boundary
// point (operators/split_edge.h) share. Curves only, no metric.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_HERMITE_CURVE_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_HERMITE_CURVE_H

#include <Anisotropic_remeshing_3/Metric_3.h>

namespace Anisotropic_remeshing_3 {

/// Value at s of the cubic Hermite curve from x0 (tangent t0) to x1 (tangent t1).
inline Vector_3 hermite(const Vector_3& x0, const Vector_3& t0, const Vector_3& x1, const Vector_3& t1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * t0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * t1;
}

namespace surface_detail {

/// The tangent direction of e at a point of normal n, scaled to ‖e‖ (eq. 9's r).
inline Vector_3 hermite_tangent(const Vector_3& e, const Vector_3& n) {
  const Vector_3 t = e - e.dot(n) * n;
  const double l = t.norm();
  return l > 0.0 ? Vector_3(t * (e.norm() / l)) : e;
}

/// The Hermite mid-edge point of eq. 9 at t = ½ between (x1, n1) and (x2, n2).
inline Vector_3 hermite_midpoint(const Vector_3& x1, const Vector_3& n1, const Vector_3& x2, const Vector_3& n2) {
  const Vector_3 e = x2 - x1;
  return 0.5 * (x1 + x2) + (hermite_tangent(e, n1) - hermite_tangent(e, n2)) / 8.0;
}

}  // namespace surface_detail

}  // namespace Anisotropic_remeshing_3

#endif
