// Anisotropic_remeshing_3 — Metric_field_ref: a field used by reference,
// said so where it is used.
//
//   Bounded_metric_field own(std::move(field), hmin, hmax, ratio);       // holds the field
//   Bounded_metric_field view{Metric_field_ref(field), hmin, hmax, ratio};  // refers to it
//
// (Braces: with parentheses, `T view(Metric_field_ref(field), ...)` would
// declare a function whose first parameter is named field.)
//
// The combining fields (Bounded_metric_field, Intersection_metric_field,
// Local_size_field, Any_metric_field_3) hold what they combine by value, so a
// composition built from temporaries and returned from a function is safe. A
// caller that keeps its field alive anyway (adapt() and the drivers, which
// wrap the caller's field for the length of the call) says so with this view
// instead of copying it: the field referred to must then outlive the view.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_METRIC_FIELD_REF_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_METRIC_FIELD_REF_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>

#include <span>
#include <utility>

namespace Anisotropic_remeshing_3 {

/// A non-owning view of a Metric_field_3 (a model itself): forwards metric(),
/// interpolate() and the optional hooks (ignores_corners, metric_at_split,
/// metric_at_move, with_field) to `field`, which must outlive the view.
template <Metric_field_3 Field>
class Metric_field_ref {
 public:
  explicit Metric_field_ref(const Field& field) : f_(&field) {}

  /// The field referred to.
  const Field& get() const { return *f_; }

  /// The referred field's interpolate() ignores corners and weights.
  static constexpr bool ignores_corners = requires { requires Field::ignores_corners; };
  /// The same, asked at run time of a field that knows it then only (Any_metric_field_3).
  bool corners_ignored() const {
    if constexpr (ignores_corners) return true;
    else if constexpr (requires(const Field& g) { g.corners_ignored(); }) return (*f_).corners_ignored();
    else return false;
  }
  /// The referred field's metric at p.
  Metric_3 metric(const Vector_3& p, Location_hint& hint) const { return f_->metric(p, hint); }
  /// The referred field's interpolation.
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const {
    return f_->interpolate(p, c, w);
  }
  /// Forwarded (metric_fields/local_parameters.h).
  template <class M, class... A>
  Metric_3 metric_at_split(const M& mesh, A&&... a) const
    requires requires(const Field& f) { f.metric_at_split(mesh, std::forward<A>(a)...); }
  {
    return f_->metric_at_split(mesh, std::forward<A>(a)...);
  }
  /// Forwarded (metric_fields/local_parameters.h).
  template <class M, class... A>
  Metric_3 metric_at_move(const M& mesh, A&&... a) const
    requires requires(const Field& f) { f.metric_at_move(mesh, std::forward<A>(a)...); }
  {
    return f_->metric_at_move(mesh, std::forward<A>(a)...);
  }
  /// Forwarded (metric_fields/local_parameters.h).
  template <class Inner>
  auto with_field(const Inner& inner) const
    requires requires(const Field& f) { f.with_field(inner); }
  {
    return f_->with_field(inner);
  }

 private:
  const Field* f_;
};

}  // namespace Anisotropic_remeshing_3

#endif
