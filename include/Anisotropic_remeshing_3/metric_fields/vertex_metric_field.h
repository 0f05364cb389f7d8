// Anisotropic_remeshing_3 — a discrete metric field: one metric per input
// vertex, Log-Euclidean interpolation (eq. 5) at new points.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_VERTEX_METRIC_FIELD_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_VERTEX_METRIC_FIELD_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/location_hint.h>

#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

class Vertex_metric_field {
 public:
  Vertex_metric_field() = default;
  explicit Vertex_metric_field(std::vector<Metric_3> metrics) : metrics_(std::move(metrics)) {}

  /// From a solution record: its first symmetric-tensor field, or an
  /// isotropic one built from a scalar size field. Every metric is checked
  /// SPD; the error names the vertex (1-based) and `source`.
  static Vertex_metric_field from_solution(const Solution_data& sol, const std::string& source) {
    const Field_data* field = nullptr;
    for (const Field_data& f : sol.fields)
      if (f.kind == Field_kind::symmetric_tensor) {
        field = &f;
        break;
      }
    if (!field)
      for (const Field_data& f : sol.fields)
        if (f.kind == Field_kind::scalar) {
          field = &f;
          break;
        }
    if (!field) throw Error(source + ": no metric field (a symmetric tensor or a scalar size per vertex expected)");
    std::vector<Metric_3> m(sol.vertex_count);
    const int size = field_size(field->kind);
    if (field->values.size() != sol.vertex_count * std::size_t(size))
      throw Error(source + ": metric field has " + std::to_string(field->values.size()) + " values, expected " +
                  std::to_string(sol.vertex_count * size));
    for (std::size_t v = 0; v < sol.vertex_count; ++v) {
      const double* c = field->values.data() + v * size;
      if (size == 6) {
        m[v] = Metric_3::from_components(std::span<const double>(c, 6));
      } else {
        if (!(c[0] > 0.0) || !std::isfinite(c[0]))
          throw Error(source + ": vertex " + std::to_string(v + 1) + ": size " + std::to_string(c[0]) +
                      " is not a positive finite number");
        m[v] = Metric_3::isotropic(c[0]);
      }
      require_spd(m[v], source + ": vertex " + std::to_string(v + 1));
    }
    return Vertex_metric_field(std::move(m));
  }

  std::size_t size() const { return metrics_.size(); }
  const std::vector<Metric_3>& metrics() const { return metrics_; }

  /// The metric of vertex `hint.vertex` (p is not read). The field is known
  /// at vertices only: without a vertex hint, or one past the metrics, it
  /// throws an Error saying so.
  Metric_3 metric(const Vector_3&, Location_hint& hint) const {
    if (hint.vertex == invalid_index)
      throw Error("vertex metric field: a metric asked at a point that is not a vertex (no vertex in the hint); "
                  "this field is known at its vertices only");
    if (hint.vertex >= metrics_.size())
      throw Error("vertex metric field: no metric for vertex " + std::to_string(hint.vertex + 1) + " (" +
                  std::to_string(metrics_.size()) + " metrics)");
    return metrics_[hint.vertex];
  }
  Metric_3 interpolate(const Vector_3&, std::span<const Metric_3> corners, std::span<const double> weights) const {
    return log_euclidean_interpolation(corners, weights);
  }

 private:
  std::vector<Metric_3> metrics_;
};

/// Metrics as a solution record (one symmetric-tensor field), for writing.
inline Solution_data to_solution(const std::vector<Metric_3>& metrics) {
  Solution_data s;
  s.vertex_count = metrics.size();
  Field_data f;
  f.name = "metric";
  f.kind = Field_kind::symmetric_tensor;
  f.values.reserve(6 * metrics.size());
  for (const Metric_3& m : metrics)
    for (double c : m.components()) f.values.push_back(c);
  s.fields.push_back(std::move(f));
  return s;
}

}  // namespace Anisotropic_remeshing_3

#endif
