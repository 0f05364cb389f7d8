// Anisotropic_remeshing_3 — the adaptive loop of the paper's Section 2.2,
// with an analytic field in place of the flow solver:
//
//   for k = 1 .. cycles:
//     u_k  = u at the vertices of mesh_k                 ("solve")
//     M_k  = Lp metric of u_k on mesh_k                  (lp_metric.h, eq. 6 and 7)
//     mesh_{k+1} = adapt(mesh_k, M_k)                    (adapt.h; M_k Log-Euclidean between vertices)
//     ũ_{k+1} = u_k interpolated on mesh_{k+1}           (solution_interpolation.h)
//
// The interpolated ũ is what a solver would restart from; here it is compared
// with u itself at the new vertices (the transfer error) and then replaced by
// u, so every cycle starts from the exact solution at its vertices as a
// converged solver would give. Each cycle reports the metric's complexity
// (on the mesh it was computed on, and carried to the adapted mesh), the
// sizes, the L2 interpolation error of the adapted mesh (interpolation_error.h),
// the UGAWG statistics and the time of each step.
//
// `uniform` replaces M_k by the isotropic metric of the same complexity
// (h = (|Ω| / N)^(1/3)): the quasi-uniform mesh of the same vertex count, to
// compare with.
#ifndef ANISOTROPIC_REMESHING_3_ADAPTIVE_LOOP_H
#define ANISOTROPIC_REMESHING_3_ADAPTIVE_LOOP_H

#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/interpolation_error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>
#include <Anisotropic_remeshing_3/statistics.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

struct Adaptive_loop_parameters {
  Lp_parameters lp;        ///< p, the target complexity (or error), bounds, gradation of the metric
  Adapt_parameters adapt;  ///< the engine's parameters
  int cycles = 5;
  bool uniform = false;    ///< isotropic metric of the same complexity instead of the Lp metric
  int quadrature_index = 3;  ///< Grundmann–Möller index of the error integral (degree 2s + 1)
  /// New and moved points take M_k located in mesh_k (Background_metric_field)
  /// rather than interpolated between their current neighbours (Vertex_metric_field).
  bool background_metric = true;
};

/// What one cycle did.
struct Loop_cycle_report {
  int cycle = 0;
  std::size_t input_vertices = 0;  ///< of the mesh the metric was computed on
  std::size_t vertices = 0, tets = 0;  ///< of the adapted mesh
  double target_complexity = 0.0;      ///< N (0 with a target error)
  double metric_complexity = 0.0;      ///< ∫ √det M_k on the mesh it was computed on
  double adapted_complexity = 0.0;     ///< ∫ √det M_k on the adapted mesh (M_k carried along)
  double l2_error = 0.0;               ///< ‖u − Πu‖_L2 on the adapted mesh
  double linf_error = 0.0;             ///< max |u − Πu| at the quadrature points
  double transfer_error = 0.0;         ///< max over new vertices of |ũ − u| (the interpolation step)
  Interpolation_stats transfer;        ///< point location counters of that step
  Mesh_statistics statistics;          ///< UGAWG statistics of the adapted mesh in M_k
  Adapt_report adapt;
  double seconds_metric = 0.0, seconds_adapt = 0.0, seconds_interpolate = 0.0, seconds_error = 0.0;
};

struct Loop_callbacks {
  std::function<void(int cycle, const Pass_report&)> on_pass;
  std::function<void(int cycle, int pass, const Tet_mesh_3&)> validator;  ///< throws on an invalid mesh
  std::function<void(const Loop_cycle_report&)> on_cycle_end;
};

/// The result of the loop: the last mesh, u at its vertices and the last metric there.
struct Loop_result {
  Mesh_data mesh;
  std::vector<double> field;    ///< u at the vertices of `mesh`
  std::vector<Metric_3> metric; ///< M of the last cycle at the vertices of `mesh`
  std::vector<Loop_cycle_report> cycles;
};

namespace internal {

inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The isotropic metric of complexity N on `mesh`: h = (|Ω| / N)^(1/3) everywhere.
inline std::vector<Metric_3> uniform_metric(const Mesh_data& mesh, double complexity) {
  double volume = 0.0;
  for (const auto& t : mesh.tetrahedra)
    volume += std::abs(tet_volume(detail::point_of(mesh, t[0]), detail::point_of(mesh, t[1]),
                                  detail::point_of(mesh, t[2]), detail::point_of(mesh, t[3])));
  return std::vector<Metric_3>(mesh.points.size(), Metric_3::isotropic(std::cbrt(volume / complexity)));
}

}  // namespace internal

/// Runs the loop from `input` (validated by the caller) for the field `u`.
inline Loop_result adaptive_loop(const Mesh_data& input, const Scalar_field_3& u, const Adaptive_loop_parameters& q,
                                 const Loop_callbacks& cb = {}) {
  if (q.cycles < 1) throw Error("adaptive loop: the number of cycles must be >= 1, got " + std::to_string(q.cycles));
  if (q.uniform && !(q.lp.complexity > 0.0))
    throw Error("adaptive loop: a uniform mesh needs a target complexity (not a target error)");
  detail::check_lp_parameters(q.lp);
  Loop_result result;
  Mesh_data mesh = input;
  std::vector<double> values = evaluate_at_vertices(mesh, u);
  for (int c = 1; c <= q.cycles; ++c) {
    Loop_cycle_report r;
    r.cycle = c;
    r.input_vertices = mesh.points.size();
    r.target_complexity = q.lp.complexity;

    auto t0 = std::chrono::steady_clock::now();
    std::vector<Metric_3> metrics =
        q.uniform ? internal::uniform_metric(mesh, q.lp.complexity) : lp_metric(mesh, values, q.lp);
    r.metric_complexity = metric_complexity(mesh, metrics, q.lp.quadrature);
    r.seconds_metric = internal::seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    Tet_mesh_3 working(mesh);
    Adapt_parameters ap = q.adapt;
    if (cb.on_pass) ap.on_pass = [&](const Pass_report& pr) { cb.on_pass(c, pr); };
    if (cb.validator) ap.validator = [&](int pass) { cb.validator(c, pass, working); };
    ap.keep_metrics = true;
    Adapt_result adapted_result = q.background_metric
                                      ? adapt(working, Background_metric_field(mesh, std::move(metrics)), ap)
                                      : adapt(working, Vertex_metric_field(std::move(metrics)), ap);
    const std::vector<Metric_3> final_metrics = std::move(adapted_result.metrics);
    r.adapt = std::move(adapted_result);
    std::vector<Index> old_to_new;
    Mesh_data adapted = working.to_mesh_data(&old_to_new);
    std::vector<Metric_3> adapted_metrics(adapted.points.size());
    for (std::size_t v = 0; v < old_to_new.size() && v < final_metrics.size(); ++v)
      if (old_to_new[v] != invalid_index) adapted_metrics[old_to_new[v]] = final_metrics[v];
    r.seconds_adapt = internal::seconds_since(t0);

    // The solver's restart: u_k carried to the new mesh; compared with u there.
    t0 = std::chrono::steady_clock::now();
    Solution_data old_solution;
    old_solution.vertex_count = mesh.points.size();
    old_solution.fields.push_back({u.name, Field_kind::scalar, values});
    const Solution_data carried = interpolate_solution(mesh, old_solution, adapted, r.transfer);
    values = evaluate_at_vertices(adapted, u);
    for (std::size_t v = 0; v < values.size(); ++v)
      r.transfer_error = std::max(r.transfer_error, std::abs(carried.fields[0].values[v] - values[v]));
    r.seconds_interpolate = internal::seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    const Interpolation_error e = interpolation_error(adapted, values, u, q.quadrature_index);
    r.l2_error = e.l2;
    r.linf_error = e.linf;
    r.adapted_complexity = metric_complexity(adapted, adapted_metrics, q.lp.quadrature);
    r.statistics = compute_statistics(adapted, adapted_metrics);
    r.seconds_error = internal::seconds_since(t0);
    r.vertices = adapted.points.size();
    r.tets = adapted.tetrahedra.size();

    mesh = std::move(adapted);
    result.metric = std::move(adapted_metrics);
    if (cb.on_cycle_end) cb.on_cycle_end(r);
    result.cycles.push_back(std::move(r));
  }
  result.mesh = std::move(mesh);
  result.field = std::move(values);
  return result;
}

/// Column titles matching loop_cycle_line().
inline std::string loop_cycle_header() {
  using internal::progress::format;
  return format("%5s %10s %10s %10s %10s %10s %10s %10s %6s %7s %9s", "cycle", "vertices", "tets", "target_N",
                "metric_C", "adapted_C", "L2_error", "transfer", "unit%", "min_q", "seconds");
}

/// One line per cycle: sizes, complexities, errors, statistics, time.
inline std::string loop_cycle_line(const Loop_cycle_report& r) {
  using internal::progress::format;
  const double seconds = r.seconds_metric + r.seconds_adapt + r.seconds_interpolate + r.seconds_error;
  return format("%5d %10zu %10zu %10.0f %10.0f %10.0f %10.3e %10.2e %6.2f %7.4f %9.2f", r.cycle, r.vertices, r.tets,
                r.target_complexity, r.metric_complexity, r.adapted_complexity, r.l2_error, r.transfer_error,
                100.0 * r.statistics.unit_share, r.statistics.quality_min, seconds);
}

/// One cycle as a JSON object, with its adapt() report and statistics
/// (nlohmann-json: `nlohmann::ordered_json j = cycle;`).
inline void to_json(nlohmann::ordered_json& j, const Loop_cycle_report& r) {
  j = nlohmann::ordered_json::object();
  j["cycle"] = r.cycle;
  j["input_vertices"] = r.input_vertices;
  j["vertices"] = r.vertices;
  j["tets"] = r.tets;
  j["target_complexity"] = r.target_complexity;
  j["metric_complexity"] = r.metric_complexity;
  j["adapted_complexity"] = r.adapted_complexity;
  j["l2_error"] = r.l2_error;
  j["linf_error"] = r.linf_error;
  j["transfer_error"] = r.transfer_error;
  j["transfer_fallbacks"] = r.transfer.fallback_calls;
  j["seconds_metric"] = r.seconds_metric;
  j["seconds_adapt"] = r.seconds_adapt;
  j["seconds_interpolate"] = r.seconds_interpolate;
  j["seconds_error"] = r.seconds_error;
  j["statistics"] = r.statistics;
  j["adapt"] = r.adapt;
}

/// The text of to_json(r) (text_format::json_text: indented by 2).
inline std::string loop_cycle_json(const Loop_cycle_report& r) {
  return text_format::json_text(nlohmann::ordered_json(r));
}

}  // namespace Anisotropic_remeshing_3

#endif
