// Anisotropic_remeshing_3 — the closest point of a curve (an edge's 3D curve,
// a pcurve on a face's surface) to a point, for geometry/cad_model_3.h.
//
// cad_detail::closest_on_curve: OpenCASCADE's Extrema_ExtPC (interior
// minima) and the ends, for any Adaptor3d_Curve; closest_on_elementary_curve:
// the same point in closed form for lines and circles (ElCLib), without
// building an Extrema_ExtPC per call (the ridge projections of the engine).
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_CURVE_PROJECTION_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_CURVE_PROJECTION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/geometry/cad_reader.h>

#include <BRepAdaptor_Curve.hxx>
#include <ElCLib.hxx>
#include <Extrema_ExtPC.hxx>
#include <gp_Circ.hxx>
#include <gp_Lin.hxx>
#include <gp_Vec.hxx>

#include <numbers>
#include <utility>

namespace Anisotropic_remeshing_3::cad_detail {

/// The closest point to p of a curve in [t0, t1]: interior minima and end points.
template <class Curve>
inline std::pair<double, Vector_3> closest_on_curve(const Curve& c, double t0, double t1, const Vector_3& p) {
  double best_t = t0;
  Vector_3 best = cad_detail::vec(c.Value(t0));
  double best_d = (best - p).squaredNorm();
  const Vector_3 end = cad_detail::vec(c.Value(t1));
  if (const double dd = (end - p).squaredNorm(); dd < best_d) best_d = dd, best = end, best_t = t1;
  Extrema_ExtPC x(cad_detail::pnt(p), c, t0, t1, 1e-13);
  if (x.IsDone())
    for (int i = 1; i <= x.NbExt(); ++i) {
      if (!x.IsMin(i)) continue;
      const Extrema_POnCurv& q = x.Point(i);
      const Vector_3 y = cad_detail::vec(q.Value());
      if (const double dd = (y - p).squaredNorm(); dd < best_d) best_d = dd, best = y, best_t = q.Parameter();
    }
  return {best_t, best};
}

/// The closest point to p of a line or circle (BRepAdaptor_Curve with a 3D
/// curve, so t is the gp primitive's parameter) in [t0, t1]: the closest
/// point of the whole line or circle when it is in the range, else the
/// nearer end (on a circle the distance has one minimum: an arc's is
/// there or at an end). The same point as closest_on_curve's search,
/// without building an Extrema_ExtPC per call.
inline std::pair<double, Vector_3> closest_on_elementary_curve(const BRepAdaptor_Curve& c, double t0, double t1,
                                                               const Vector_3& p) {
  const gp_Pnt P = cad_detail::pnt(p);
  double t = t0;
  bool interior = false;
  if (c.GetType() == GeomAbs_Line) {
    t = ElCLib::Parameter(c.Line(), P);
    interior = t > t0 && t < t1;
  } else {
    const gp_Circ circle = c.Circle();
    // On the axis every point is as near: the ends decide.
    if (gp_Vec(circle.Location(), P).Crossed(gp_Vec(circle.Axis().Direction())).SquareMagnitude() > 0.0) {
      t = ElCLib::InPeriod(ElCLib::Parameter(circle, P), t0, t0 + 2.0 * std::numbers::pi);
      interior = t > t0 && t < t1;
    }
  }
  double best_t = t0;
  Vector_3 best = cad_detail::vec(c.Value(t0));
  double best_d = (best - p).squaredNorm();
  const Vector_3 end = cad_detail::vec(c.Value(t1));
  if (const double dd = (end - p).squaredNorm(); dd < best_d) best_d = dd, best = end, best_t = t1;
  if (interior) {
    const Vector_3 y = cad_detail::vec(c.Value(t));
    if ((y - p).squaredNorm() < best_d) best = y, best_t = t;
  }
  return {best_t, best};
}
}  // namespace Anisotropic_remeshing_3::cad_detail

#endif
