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
// change during adaptation. Point location: solution_interpolation.h's walk,
// from the caller's hint cell (Location_hint, set to where the point was
// found) or, without one, from the tet a grid of the mesh's bounding box
// gives for p (built with the field); with the walk's AABB fallback. A point
// outside the background mesh takes the metric at the closest boundary
// point. The field holds no mutable state: one object may be evaluated by
// several threads at once, and copies share the mesh (std::shared_ptr).
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BACKGROUND_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_BACKGROUND_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

  /// The metric at p: `metrics[hint.vertex]` when p is that vertex's point of
  /// the background mesh, else located (from `hint.cell` when this field set
  /// it) and interpolated; `hint.cell` is then the tet where p was found.
  Metric_3 metric(const Vector_3& p, Location_hint& hint) const {
    const State& s = *state_;
    if (hint.vertex < s.metrics.size() && point(hint.vertex) == p) return s.metrics[hint.vertex];
    Interpolation_stats stats;
    return at(locate(p, hint, stats));
  }

  /// interpolate() ignores the corners and weights (smoothing then needs no host tet).
  static constexpr bool ignores_corners = true;
  /// The metric at p, from the background mesh (the corners are not used).
  Metric_3 interpolate(const Vector_3& p, std::span<const Metric_3>, std::span<const double>) const {
    Location_hint hint;
    Interpolation_stats stats;
    return at(locate(p, hint, stats));
  }

  /// Where p is in the background mesh (the walk from `hint.cell` when this
  /// field set it, else from the grid's tet), counted in `stats`; sets the hint's cell.
  Point_location locate(const Vector_3& p, Location_hint& hint, Interpolation_stats& stats) const {
    const State& s = *state_;
    const bool own = hint.cell_owner == &s && hint.cell < s.mesh.tetrahedra.size();
    const Point_location where = s.locator.locate(p, own ? hint.cell : s.start_tet(p), stats);
    hint.cell = where.tet, hint.cell_owner = &s;
    return where;
  }
  /// The metric at a located point.
  Metric_3 at(const Point_location& where) const {
    const State& s = *state_;
    const auto& t = s.mesh.tetrahedra[where.tet];
    Symmetric_3 sum;
    for (int c = 0; c < 4; ++c) sum += where.weights[c] * s.logs[t[c]];
    return Metric_3::exp(sum);
  }

  const std::vector<Metric_3>& metrics() const { return state_->metrics; }
  const Mesh_data& mesh() const { return state_->mesh; }

 private:
  Vector_3 point(Index v) const {
    const auto& x = state_->mesh.points[v];
    return {x[0], x[1], x[2]};
  }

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
      build_grid();
    }
    /// The tet the walk to p starts from: the one the grid keeps for p's cell.
    Index start_tet(const Vector_3& p) const { return grid[cell_of(p)]; }
    /// Cells of about two tets each over the bounding box; a cell holds a tet
    /// whose centroid is in it, or (empty cells) that of the nearest filled
    /// cell (breadth first, 6 neighbours).
    void build_grid() {
      const std::size_t nt = mesh.tetrahedra.size();
      Vector_3 hi = Vector_3::Constant(-std::numeric_limits<double>::infinity());
      lo = -hi;
      for (const auto& x : mesh.points)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
      const Vector_3 extent = (hi - lo).cwiseMax(1e-300);
      const double cell = std::max(std::cbrt(extent.prod() / std::max(1.0, 0.5 * double(nt))), extent.maxCoeff() / 256);
      std::size_t cells = 1;
      for (int k = 0; k < 3; ++k) {
        n[k] = int(std::clamp(std::ceil(extent[k] / cell), 1.0, 256.0));
        inverse_step[k] = double(n[k]) / extent[k];
        cells *= std::size_t(n[k]);
      }
      grid.assign(cells, invalid_index);
      std::vector<std::size_t> queue;
      for (Index t = 0; t < nt; ++t) {
        Vector_3 c = Vector_3::Zero();
        for (Index v : mesh.tetrahedra[t]) c += 0.25 * Vector_3(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
        const std::size_t i = cell_of(c);
        if (grid[i] == invalid_index) queue.push_back(i);
        grid[i] = t;
      }
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::size_t i = queue[q];
        const std::size_t ix = i % n[0], iy = i / n[0] % n[1], iz = i / (std::size_t(n[0]) * n[1]);
        const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
        const std::size_t at[3] = {ix, iy, iz};
        for (int k = 0; k < 3; ++k)
          for (int d : {-1, 1}) {
            if ((d < 0 && at[k] == 0) || (d > 0 && at[k] + 1 == std::size_t(n[k]))) continue;
            const std::size_t j = d < 0 ? i - stride[k] : i + stride[k];
            if (grid[j] == invalid_index) grid[j] = grid[i], queue.push_back(j);
          }
      }
    }
    std::size_t cell_of(const Vector_3& p) const {
      std::size_t c = 0;
      for (int k = 2; k >= 0; --k) {
        const double x = (p[k] - lo[k]) * inverse_step[k];  // clamped before the cast (NaN: cell 0)
        const double i = x >= 0.0 ? std::min(x, double(n[k] - 1)) : 0.0;
        c = c * std::size_t(n[k]) + std::size_t(i);
      }
      return c;
    }
    Mesh_data mesh;
    std::vector<Metric_3> metrics;
    std::vector<Symmetric_3> logs;
    Point_locator locator;  // refers to `mesh`: State is never moved (held by shared_ptr)
    Vector_3 lo = Vector_3::Zero(), inverse_step = Vector_3::Ones();
    int n[3] = {1, 1, 1};
    std::vector<Index> grid;  // the start tet of each cell, x fastest
  };
  std::shared_ptr<const State> state_;
};

}  // namespace Anisotropic_remeshing_3

#endif
