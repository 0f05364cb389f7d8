// Anisotropic_remeshing_3 — a discrete metric field on a background mesh:
// metrics at the vertices of a fixed mesh (the mesh they were computed on),
// evaluated at any point by locating it in that mesh and interpolating
// Log-Euclidean (eq. 5) with its barycentric coordinates there.
//
// Vertex_metric_field interpolates between the *current* neighbours of a new
// point, whose metrics were themselves interpolated: after many splits,
// collapses and moves a sharp metric (a shock) is diffused and its peaks are
// lost with the vertices that carried them. Here every new or moved point is
// evaluated on the original field, so the field the engine adapts to does not
// change during adaptation. Point location: solution_interpolation.h's walk
// from the last located tet (consecutive queries are close), with its AABB
// fallback; a point outside the background mesh takes the metric at the
// closest boundary point.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BACKGROUND_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BACKGROUND_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

class Background_metric_field {
 public:
  /// `metrics[v]` at vertex v of `mesh`; both are copied. Every metric must be SPD.
  Background_metric_field(Mesh_data mesh, std::vector<Metric_3> metrics)
      : state_(std::make_shared<State>(std::move(mesh), std::move(metrics))) {}

  /// The metric of an input vertex (the engine's mesh is numbered as `mesh` at
  /// the start) — or, for the field returned by located(), the metric at p.
  Metric_3 vertex_metric(Index v, const Vector_3& p) const {
    if (located_) return interpolate(p, {}, {});
    return state_->metrics.at(v);
  }
  /// The same field (shared state) that evaluates vertex metrics by locating
  /// the vertex: for meshes that are not the field's own (later cycles).
  Background_metric_field located() const {
    Background_metric_field f = *this;
    f.located_ = true;
    return f;
  }

  /// interpolate() ignores the corners and weights (smoothing then needs no host tet).
  static constexpr bool ignores_corners = true;
  /// The metric at p, from the background mesh (the corners are not used).
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const {
    const State& s = *state_;
    const Point_location where = s.locator.locate(p, hint_, stats_);
    hint_ = where.tet;
    const auto& t = s.mesh.tetrahedra[where.tet];
    Symmetric_3 sum;
    for (int c = 0; c < 4; ++c) sum += where.weights[c] * s.logs[t[c]];
    return Metric_3::exp(sum);
  }

  /// Points located by this copy (each copy has its own walk hint and
  /// counts: copies may interpolate on different threads at once, and a copy
  /// per part gives the same answers whatever the thread count).
  const Interpolation_stats& stats() const { return stats_; }
  const std::vector<Metric_3>& metrics() const { return state_->metrics; }

 private:
  struct State {
    State(Mesh_data m, std::vector<Metric_3> ms) : mesh(std::move(m)), metrics(std::move(ms)), locator(mesh) {
      if (metrics.size() != mesh.points.size())
        throw Error("background metric field: " + std::to_string(metrics.size()) + " metrics for " +
                    std::to_string(mesh.points.size()) + " vertices");
      logs.reserve(metrics.size());
      for (std::size_t v = 0; v < metrics.size(); ++v) {
        require_spd(metrics[v], "background metric field: vertex " + std::to_string(v + 1));
        logs.push_back(metrics[v].log());
      }
    }
    Mesh_data mesh;
    std::vector<Metric_3> metrics;
    std::vector<Symmetric_3> logs;
    Point_locator locator;  // refers to `mesh`: State is never moved (held by shared_ptr)
  };
  std::shared_ptr<const State> state_;
  mutable Index hint_ = 0;  // where the last located point was: this copy's own
  mutable Interpolation_stats stats_;
  bool located_ = false;
};

}  // namespace Anisotropic_remeshing_3

#endif
