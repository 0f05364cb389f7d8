// Anisotropic_remeshing_3 — Any_metric_field_3: any model of Metric_field_3
// behind one type.
//
//   ar3::Any_metric_field_3 field = ar3::Any_metric_field_3(ar3::Background_metric_field(mesh, metrics));
//   if (surface) field = ar3::Any_metric_field_3(ar3::Intersection_metric_field(volume, *surface));
//   ar3::adapt(mesh, field);
//
// A program that picks its field at run time (a metric file, an analytic
// case, a surface metric, their intersections) then instantiates the engine
// once instead of once per field type: `ar3` built seven copies of adapt()
// and of the partitioned driver before this type, and its one source file was
// the longest compile of the build. The cost is one virtual call per metric
// evaluation, small beside the evaluation itself (a point location, a
// Log-Euclidean mean, or an analytic formula with a 3 × 3 product).
//
// Value semantics: a copy is a deep copy of the field it holds (fields keep no
// mutable state: the walk hint of a discrete field is the caller's
// Location_hint, so copies and threads never share one). To hold a field by
// reference instead (it must then outlive every copy), pass std::cref(field)
// or Metric_field_ref(field).
//
// Only the two functions of the concept are forwarded. The optional hooks of a
// field (metric_at_split, metric_at_move, with_field: local parameters) are
// not: wrap an Any_metric_field_3 in such a field (Local_size_field), not the
// other way round.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_ANY_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_ANY_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>

#include <functional>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>

namespace Anisotropic_remeshing_3 {

class Any_metric_field_3 {
 public:
  /// Holds a copy of `field` (moved in when given an rvalue).
  template <class F>
    requires(!std::is_same_v<std::decay_t<F>, Any_metric_field_3> && Metric_field_3<std::decay_t<F>>)
  explicit Any_metric_field_3(F&& field) : impl_(std::make_unique<Model<std::decay_t<F>>>(std::forward<F>(field))) {}
  /// Refers to `field`, which must outlive this object and its copies.
  template <Metric_field_3 F>
  explicit Any_metric_field_3(std::reference_wrapper<const F> field)
      : impl_(std::make_unique<Model<std::reference_wrapper<const F>>>(field)) {}

  Any_metric_field_3(const Any_metric_field_3& o) : impl_(o.impl_ ? o.impl_->clone() : nullptr) {}
  Any_metric_field_3(Any_metric_field_3&&) noexcept = default;
  Any_metric_field_3& operator=(const Any_metric_field_3& o) {
    if (this != &o) impl_ = o.impl_ ? o.impl_->clone() : nullptr;
    return *this;
  }
  Any_metric_field_3& operator=(Any_metric_field_3&&) noexcept = default;

  Metric_3 metric(const Vector_3& p, Location_hint& hint) const { return impl_->metric(p, hint); }
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> corners, std::span<const double> weights) const {
    return impl_->interpolate(p, corners, weights);
  }
  /// The held field's interpolate() ignores corners and weights (its
  /// `ignores_corners`; a run-time answer, the type being erased).
  bool corners_ignored() const { return impl_->corners_ignored(); }

 private:
  struct Interface {
    virtual ~Interface() = default;
    virtual std::unique_ptr<Interface> clone() const = 0;
    virtual Metric_3 metric(const Vector_3& p, Location_hint& hint) const = 0;
    virtual Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const = 0;
    virtual bool corners_ignored() const = 0;
  };
  template <class F>
  static const auto& get(const F& f) {
    if constexpr (requires { f.get(); } && !Metric_field_3<F>)
      return f.get();
    else
      return f;
  }
  template <class F>
  struct Model final : Interface {
    template <class A>
    explicit Model(A&& a) : f(std::forward<A>(a)) {}
    std::unique_ptr<Interface> clone() const override { return std::make_unique<Model>(f); }
    Metric_3 metric(const Vector_3& p, Location_hint& hint) const override { return get(f).metric(p, hint); }
    Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3> c, std::span<const double> w) const override {
      return get(f).interpolate(p, c, w);
    }
    bool corners_ignored() const override {
      using G = std::remove_cvref_t<decltype(get(f))>;
      if constexpr (requires { requires G::ignores_corners; }) return true;
      else if constexpr (requires(const G& g) { g.corners_ignored(); }) return get(f).corners_ignored();
      else return false;
    }
    F f;
  };
  std::unique_ptr<Interface> impl_;
};

static_assert(Metric_field_3<Any_metric_field_3>);

}  // namespace Anisotropic_remeshing_3

#endif
