// Anisotropic_remeshing_3 — the intersection of two metric fields: at every
// point the largest ellipsoid inside both (simultaneous reduction, Metric_3.h).
// The usual way to combine requirements (several solution fields, a surface
// and a volume metric, a boundary layer and an inviscid metric).
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_INTERSECTION_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_INTERSECTION_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/metric_field_ref.h>

#include <span>
#include <utility>

namespace Anisotropic_remeshing_3 {

/// M(x) = M1(x) ∩ M2(x). At new points each field answers on its own terms
/// (analytic fields evaluate, discrete ones interpolate their own vertex
/// values, kept here per vertex), and the answers are intersected.
/// Both fields are held by value (moved in; Metric_field_ref(f) to refer to one).
template <Metric_field_3 Field1, Metric_field_3 Field2>
class Intersection_metric_field {
 public:
  /// Holds `f1` and `f2`.
  Intersection_metric_field(Field1 f1, Field2 f2) : f1_(std::move(f1)), f2_(std::move(f2)) {}
  /// The first field held.
  const Field1& first() const { return f1_; }
  /// The second field held.
  const Field2& second() const { return f2_; }

  /// Both fields at p; the hint's cell is the first field's (the second
  /// one starts from a copy of the hint, and its cell is not kept).
  Metric_3 metric(const Vector_3& p, Location_hint& hint) const {
    Location_hint second = hint;
    const Metric_3 m1 = f1_.metric(p, hint);
    return intersection(m1, f2_.metric(p, second));
  }
  /// The corner metrics given are those of the intersection; each field
  /// interpolates them (a discrete field's own values are not kept at new
  /// vertices, so the intersected metric is what both interpolate).
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> corners, std::span<const double> w) const {
    return intersection(f1_.interpolate(p, corners, w), f2_.interpolate(p, corners, w));
  }

 private:
  Field1 f1_;
  Field2 f2_;
};

}  // namespace Anisotropic_remeshing_3

#endif
