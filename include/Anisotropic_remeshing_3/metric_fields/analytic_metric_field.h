// Anisotropic_remeshing_3 — metric fields given by a function of position,
// and the UGAWG benchmark metrics (linear, polar-1, polar-2).
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_ANALYTIC_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_ANALYTIC_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>

#include <cmath>
#include <functional>
#include <span>
#include <string>
#include <utility>

namespace Anisotropic_remeshing_3 {

/// A metric field x ↦ M(x) from any callable. New points are evaluated, not
/// interpolated, so the field is exact everywhere.
template <class F>
class Analytic_metric_field {
 public:
  explicit Analytic_metric_field(F f) : f_(std::move(f)) {}
  Metric_3 operator()(const Vector_3& p) const { return f_(p); }
  /// M(p); the hint is not needed.
  Metric_3 metric(const Vector_3& p, Location_hint&) const { return f_(p); }
  /// interpolate() ignores the corners and weights (smoothing then needs no host tet).
  static constexpr bool ignores_corners = true;
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const {
    return f_(p);
  }

 private:
  F f_;
};

namespace ugawg {

inline constexpr double h0 = 0.001;

/// cube/linear: M = diag(hx⁻², hy⁻², hz⁻²), hx = hy = 0.1, hz = h0 + 2(0.1 − h0)|z − 0.5|.
inline Metric_3 linear(const Vector_3& p) {
  const double hz = h0 + 2.0 * (0.1 - h0) * std::abs(p[2] - 0.5);
  return Metric_3::diagonal(0.1, 0.1, hz);
}

inline Metric_3 polar(double hr, double ht, double hz, const Vector_3& p) {
  const double t = std::atan2(p[1], p[0]);
  Matrix_3 R;
  R << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  return Metric_3::from_sizes(R, Vector_3(hr, ht, hz));
}

/// polar-1: radial size hr = h0 + 2(0.1 − h0)|r − 0.5|, ht = hz = 0.1 in the
/// (r, θ, z) frame. (The adapt-benchmarks README prints |z − 0.5| in hr, a typo
/// the published results do not follow: they refine around the cylinder r = 0.5.)
inline Metric_3 polar_1(const Vector_3& p) {
  const double r = std::hypot(p[0], p[1]);
  return polar(h0 + 2.0 * (0.1 - h0) * std::abs(r - 0.5), 0.1, 0.1, p);
}

/// polar-2: hr as polar-1, ht = 0.1 d0 + 0.025 (1 − d0), d0 = min(10|r − 0.5|, 1), hz = 0.1.
inline Metric_3 polar_2(const Vector_3& p) {
  const double r = std::hypot(p[0], p[1]);
  const double d0 = std::min(10.0 * std::abs(r - 0.5), 1.0);
  return polar(h0 + 2.0 * (0.1 - h0) * std::abs(r - 0.5), 0.1 * d0 + 0.025 * (1.0 - d0), 0.1, p);
}

using Function = Metric_3 (*)(const Vector_3&);

/// The UGAWG metric of that name ("linear", "polar-1", "polar-2"); Error otherwise.
inline Function by_name(const std::string& name) {
  if (name == "linear") return &linear;
  if (name == "polar-1") return &polar_1;
  if (name == "polar-2") return &polar_2;
  throw Error("unknown UGAWG metric '" + name + "' (expected linear, polar-1 or polar-2)");
}

}  // namespace ugawg

}  // namespace Anisotropic_remeshing_3

#endif
