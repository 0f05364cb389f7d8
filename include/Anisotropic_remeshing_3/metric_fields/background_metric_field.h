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

#include <algorithm>
#include <array>
#include <cmath>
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
    // The walk starts from the tet last found in p's cell of a uniform grid
    // (about one cell per background tet), else from the last point's tet:
    // the engine's queries jump between regions (the vertices of a pass, the
    // two ends of a split), and a walk from the previous point was a fifth
    // of a cube/linear cycle.
    const std::size_t cell = s.cell_of(p);
    if (cell_tet_.size() != s.cells) cell_tet_.assign(s.cells, invalid_index);
    const Index start = cell_tet_[cell] != invalid_index ? cell_tet_[cell] : hint_;
    const Point_location where = s.locator.locate(p, start, stats_);
    hint_ = where.tet;
    cell_tet_[cell] = where.tet;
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
      // The grid of walk starts: cubic cells over the bounding box, about one per tet.
      Vector_3 hi = Vector_3::Constant(-1e300);
      lo = Vector_3::Constant(1e300);
      for (const auto& x : mesh.points)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
      const Vector_3 extent = (hi - lo).cwiseMax(Vector_3::Constant(1e-300));
      const double target = double(std::max<std::size_t>(1, mesh.tetrahedra.size()));
      const double h = std::cbrt(extent[0] * extent[1] * extent[2] / target);
      for (int k = 0; k < 3; ++k) dims[k] = std::size_t(std::clamp(extent[k] / (h > 0.0 ? h : 1.0), 1.0, 1024.0));
      // A flat box (one axis clamped to one cell) would get more cells than tets.
      while (double(dims[0]) * double(dims[1]) * double(dims[2]) > 2.0 * target + 8.0) {
        const int k = int(std::max_element(dims.begin(), dims.end()) - dims.begin());
        dims[k] = std::max<std::size_t>(1, dims[k] / 2);
      }
      cells = dims[0] * dims[1] * dims[2];
      for (int k = 0; k < 3; ++k) inverse_cell[k] = double(dims[k]) / extent[k];
      logs.reserve(metrics.size());
      for (std::size_t v = 0; v < metrics.size(); ++v) {
        require_spd(metrics[v], "background metric field: vertex " + std::to_string(v + 1));
        logs.push_back(metrics[v].log());
      }
    }
    std::size_t cell_of(const Vector_3& p) const {
      std::size_t c[3];
      for (int k = 0; k < 3; ++k) {
        const double x = (p[k] - lo[k]) * inverse_cell[k];
        c[k] = x > 0.0 ? std::size_t(std::min(double(dims[k] - 1), x)) : 0;  // NaN and below: cell 0
      }
      return c[0] + dims[0] * (c[1] + dims[1] * c[2]);
    }
    Mesh_data mesh;
    std::vector<Metric_3> metrics;
    Vector_3 lo = Vector_3::Zero(), inverse_cell = Vector_3::Ones();
    std::array<std::size_t, 3> dims{1, 1, 1};
    std::size_t cells = 1;
    std::vector<Symmetric_3> logs;
    Point_locator locator;  // refers to `mesh`: State is never moved (held by shared_ptr)
  };
  std::shared_ptr<const State> state_;
  mutable Index hint_ = 0;  // where the last located point was: this copy's own
  mutable std::vector<Index> cell_tet_;  // per grid cell, the tet last found there (this copy's own)
  mutable Interpolation_stats stats_;
  bool located_ = false;
};

}  // namespace Anisotropic_remeshing_3

#endif
