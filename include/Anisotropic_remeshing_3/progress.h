// Anisotropic_remeshing_3 — reporting an adaptation as it runs: progress
// lines, phase times, the reports as JSON. (The UGAWG adapt cycle,
// adapt_cycles(), is in adapt_cycles.h, which this header includes so that
// its includers keep working.)
//
//   std::cout << pass_line_header() << '\n';
//   Cycle_callbacks cb{.on_pass = [](int, const Pass_report& r) { std::cout << pass_line(r) << '\n'; }};
//   auto reports = adapt_cycles(mesh, Analytic_metric_field(ugawg::linear), {.max_passes = 10}, 2, cb);
//   std::ofstream("report.json") << adapt_reports_json(reports);
//
// A progress line holds what doc/design.md asks every long run to report: per
// pass the splits, collapses, swaps and moves, the worst and mean quality,
// the share of edges of unit length and the elapsed time, plus the size of
// the mesh. Columns are fixed-width so a log reads as a table.
#ifndef ANISOTROPIC_REMESHING_3_PROGRESS_H
#define ANISOTROPIC_REMESHING_3_PROGRESS_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/adapt_cycles.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The metric of `field` at every point of `mesh` (vertex i gets
/// field.vertex_metric(i, point i)), e.g. to write an analytic field as a
/// .sol or to measure a mesh against it.
template <Metric_field_3 Field>
std::vector<Metric_3> metrics_at_vertices(const Field& field, const Mesh_data& mesh) {
  std::vector<Metric_3> m;
  m.reserve(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const auto& p = mesh.points[i];
    m.push_back(field.vertex_metric(Index(i), Vector_3(p[0], p[1], p[2])));
  }
  return m;
}

namespace internal::progress {

inline std::string format(const char* fmt, auto... args) {
  char buffer[256];
  const int n = std::snprintf(buffer, sizeof buffer, fmt, args...);
  return std::string(buffer, n < 0 ? 0 : std::size_t(std::min(n, int(sizeof buffer) - 1)));
}

/// A JSON number: non-finite values (a worst quality of an empty mesh, an
/// infinite hmax) are not numbers in JSON, so they become null.
using Anisotropic_remeshing_3::text_format::json_number;

inline std::string json_counts(const Operation_counts& c) {
  return "{\"splits\": " + std::to_string(c.splits) + ", \"collapses\": " + std::to_string(c.collapses) +
         ", \"edge_swaps\": " + std::to_string(c.edge_swaps) + ", \"face_swaps\": " + std::to_string(c.face_swaps) +
         ", \"moves\": " + std::to_string(c.moves) + ", \"rejected\": " + std::to_string(c.rejected) +
         ", \"projections\": " + std::to_string(c.projections) +
         ", \"projections_refused\": " + std::to_string(c.projections_refused) + "}";
}

inline std::string json_phases(const Phase_times& t, std::size_t metric_evaluations) {
  return "{\"metric\": " + json_number(t.metric) + ", \"gradation\": " + json_number(t.gradation) +
         ", \"collapse\": " + json_number(t.collapse) + ", \"split\": " + json_number(t.split) +
         ", \"swap\": " + json_number(t.swap) + ", \"smooth\": " + json_number(t.smooth) +
         ", \"projection\": " + json_number(t.projection) + ", \"validity\": " + json_number(t.validity) +
         ", \"report\": " + json_number(t.report) + ", \"renumber\": " + json_number(t.renumber) +
         ", \"metric_evaluations\": " + std::to_string(metric_evaluations) + "}";
}

}  // namespace internal::progress

/// Time per phase of the profiled reports (Adapt_parameters::profile), summed
/// over them, as a small table; empty when none was profiled. The metric time
/// (evaluations at new and moved points) is also inside the phases that
/// asked for it (split, smooth).
inline std::string format_phase_times(std::span<const Adapt_report> reports) {
  using internal::progress::format;
  Phase_times t;
  double total = 0.0;
  std::size_t evaluations = 0;
  bool any = false;
  for (const Adapt_report& r : reports) {
    if (!r.profiled) continue;
    any = true;
    const Phase_times& x = r.phases;
    t.metric += x.metric, t.gradation += x.gradation, t.collapse += x.collapse, t.split += x.split;
    t.swap += x.swap, t.smooth += x.smooth, t.projection += x.projection, t.validity += x.validity;
    t.report += x.report, t.renumber += x.renumber;
    total += r.seconds, evaluations += r.metric_evaluations;
  }
  if (!any) return {};
  std::string s = "time per phase (s):\n";
  auto row = [&](const char* name, double v) {
    s += format("  %-11s %9.3f  %5.1f %%\n", name, v, total > 0.0 ? 100.0 * v / total : 0.0);
  };
  row("metric", t.metric);
  s += format("  (%zu evaluations at new and moved points, inside split and smooth)\n", evaluations);
  row("gradation", t.gradation);
  row("collapse", t.collapse);
  row("split", t.split);
  row("swap", t.swap);
  row("smooth", t.smooth);
  row("projection", t.projection);
  row("validity", t.validity);
  row("report", t.report);
  row("renumber", t.renumber);
  row("total", total);
  return s;
}

/// Column titles matching pass_line() (with the cycle column when `cycles`).
inline std::string pass_line_header(bool cycles = false) {
  using internal::progress::format;
  return (cycles ? format("%5s ", "cycle") : std::string()) +
         format("%5s %4s %9s %9s %9s %9s %8s %8s %6s %10s %10s %9s", "pass", "kind", "splits", "collapses", "swaps",
                "moves", "worst_q", "mean_q", "unit%", "vertices", "tets", "seconds");
}

/// One line of progress for a pass ("size" passes split and collapse,
/// "opt" passes only improve quality). `cycle` > 0 adds the cycle column.
inline std::string pass_line(const Pass_report& r, int cycle = 0) {
  using internal::progress::format;
  const std::string kind = r.parts > 0 ? "P" + std::to_string(r.parts) : (r.optimization ? "opt" : "size");
  return (cycle > 0 ? format("%5d ", cycle) : std::string()) +
         format("%5d %4s %9zu %9zu %9zu %9zu %8.4f %8.4f %6.2f %10zu %10zu %9.2f", r.pass,
                kind.c_str(), r.counts.splits, r.counts.collapses, r.counts.swaps(), r.counts.moves,
                r.worst_quality, r.mean_quality, 100.0 * r.unit_share, r.vertices, r.tets, r.seconds);
}

/// The report of one adapt() call as a JSON object: totals, convergence and
/// one object per pass.
inline std::string adapt_report_json(const Adapt_report& r, const std::string& indent = "") {
  using internal::progress::json_counts;
  using internal::progress::json_number;
  std::string s = "{\n";
  const std::string in = indent + "  ";
  s += in + "\"seconds\": " + json_number(r.seconds) + ",\n";
  s += in + "\"converged\": " + (r.converged ? "true" : "false") + ",\n";
  s += in + "\"gradation_sweeps\": " + std::to_string(r.gradation_sweeps) + ",\n";
  s += in + "\"first_relaxation\": " + json_number(r.first_relaxation) + ",\n";
  if (r.profiled) s += in + "\"phases\": " + internal::progress::json_phases(r.phases, r.metric_evaluations) + ",\n";
  s += in + "\"total\": " + json_counts(r.total) + ",\n";
  if (!r.rounds.empty()) {
    s += in + "\"threads\": " + std::to_string(r.threads) + ",\n" + in + "\"rounds\": [";
    for (std::size_t i = 0; i < r.rounds.size(); ++i) {
      const Round_report& x = r.rounds[i];
      s += (i ? ",\n" : "\n") + in + "  {\"round\": " + std::to_string(x.round) + ", \"parts\": " + std::to_string(x.parts) +
           ", \"adapted_tets\": " + std::to_string(x.adapted_tets) + ", \"cut_faces\": " + std::to_string(x.cut_faces) +
           ", \"counts\": " + json_counts(x.counts) + ", \"seconds\": " + json_number(x.seconds) +
           ", \"extract_seconds\": " + json_number(x.extract_seconds) + ", \"adapt_seconds\": " + json_number(x.adapt_seconds) +
           ", \"merge_seconds\": " + json_number(x.merge_seconds) + ", \"part_seconds_sum\": " + json_number(x.part_seconds_sum) +
           ", \"part_seconds_max\": " + json_number(x.part_seconds_max) + "}";
    }
    s += "\n" + in + "],\n";
  }
  s += in + "\"passes\": [";
  for (std::size_t i = 0; i < r.passes.size(); ++i) {
    const Pass_report& p = r.passes[i];
    s += (i ? ",\n" : "\n") + in + "  {\"pass\": " + std::to_string(p.pass) +
         ", \"optimization\": " + (p.optimization ? "true" : "false") + ", \"counts\": " + json_counts(p.counts) +
         ", \"vertices\": " + std::to_string(p.vertices) + ", \"tets\": " + std::to_string(p.tets) +
         ", \"worst_quality\": " + json_number(p.worst_quality) + ", \"mean_quality\": " + json_number(p.mean_quality) +
         ", \"unit_share\": " + json_number(p.unit_share) + ", \"seconds\": " + json_number(p.seconds) + "}";
  }
  s += (r.passes.empty() ? "]\n" : "\n" + in + "]\n");
  s += indent + "}";
  return s;
}

/// Several reports (one per cycle) as a JSON array.
inline std::string adapt_reports_json(std::span<const Adapt_report> reports, const std::string& indent = "") {
  std::string s = "[";
  for (std::size_t i = 0; i < reports.size(); ++i) s += (i ? ", " : "") + adapt_report_json(reports[i], indent);
  return s + "]";
}

}  // namespace Anisotropic_remeshing_3

#endif
