// Anisotropic_remeshing_3 — a metric field with its sizes bounded to
// [hmin, hmax] and its anisotropy to a largest ratio, as adapt() evaluates
// every field (Adapt_parameters::hmin, hmax, max_anisotropy); with a timer
// when profiled.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BOUNDED_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BOUNDED_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/metric_field_ref.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A field with sizes bounded to [hmin, hmax] and anisotropy to max_ratio.
/// Time spent evaluating a field at new and moved points, and the number of evaluations.
struct Metric_field_timer {
  double seconds = 0.0;
  std::size_t calls = 0;
};

/// When `timer` is given, the time spent in the field is added to it (profiling).
/// The field bounded is held by value: `Bounded_metric_field(std::move(f), ...)`
/// owns it, `Bounded_metric_field(Metric_field_ref(f), ...)` refers to it.
template <Metric_field_3 Field>
class Bounded_metric_field {
 public:
  using Timer = Metric_field_timer;
  /// Holds `f` (moved in).
  Bounded_metric_field(Field f, double hmin, double hmax, double ratio, Timer* timer = nullptr)
      : f_(std::move(f)), hmin_(hmin), hmax_(hmax), ratio_(ratio), timer_(timer) {}
  /// The field bounded.
  const Field& field() const { return f_; }
  Metric_3 bound(const Metric_3& m) const {
    if (hmin_ <= 0.0 && !std::isfinite(hmax_) && ratio_ <= 0.0) return m;
    return m.bounded(hmin_ > 0.0 ? hmin_ : 1e-300, std::isfinite(hmax_) ? hmax_ : 1e300, ratio_);
  }
  /// The wrapped field's interpolate() ignores corners and weights.
  static constexpr bool ignores_corners = requires { requires Field::ignores_corners; };
  /// The same, asked at run time of a field that knows it then only (Any_metric_field_3).
  bool corners_ignored() const {
    if constexpr (ignores_corners) return true;
    else if constexpr (requires(const Field& g) { g.corners_ignored(); }) return f_.corners_ignored();
    else return false;
  }
  /// Timed (with a timer) at points that are no vertex: new and moved points
  /// (the engine's interpolate_near), as interpolate() is.
  Metric_3 metric(const Vector_3& p, Location_hint& hint) const {
    if (!timer_ || hint.vertex != invalid_index) return bound(f_.metric(p, hint));
    return timed([&] { return bound(f_.metric(p, hint)); });
  }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const {
    if (!timer_) return bound(f_.interpolate(p, c, w));
    return timed([&] { return bound(f_.interpolate(p, c, w)); });
  }
  /// Forwarded to a field that wants the new vertex's place (metric_fields/local_parameters.h).
  template <class M, class... A>
  Metric_3 metric_at_split(const M& mesh, A&&... a) const
    requires requires(const Field& f) { f.metric_at_split(mesh, std::forward<A>(a)...); }
  {
    return bound(f_.metric_at_split(mesh, std::forward<A>(a)...));
  }
  template <class M, class... A>
  Metric_3 metric_at_move(const M& mesh, A&&... a) const
    requires requires(const Field& f) { f.metric_at_move(mesh, std::forward<A>(a)...); }
  {
    return bound(f_.metric_at_move(mesh, std::forward<A>(a)...));
  }

 private:
  template <class F>
  Metric_3 timed(F&& f) const {
    const auto t0 = std::chrono::steady_clock::now();
    const Metric_3 m = f();
    timer_->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++timer_->calls;
    return m;
  }
  Field f_;
  double hmin_, hmax_, ratio_;
  Timer* timer_;
};

}  // namespace Anisotropic_remeshing_3

#endif
