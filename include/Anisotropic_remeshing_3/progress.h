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

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The metric of `field` at every point of `mesh` (vertex i gets
/// field.metric(point i) with vertex i as the hint), e.g. to write an analytic field as a
/// .sol or to measure a mesh against it.
template <Metric_field_3 Field>
std::vector<Metric_3> metrics_at_vertices(const Field& field, const Mesh_data& mesh) {
  std::vector<Metric_3> m;
  m.reserve(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const auto& p = mesh.points[i];
    m.push_back(metric_at_vertex(field, Index(i), Vector_3(p[0], p[1], p[2])));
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

/// The counts of operations as a JSON object.
inline nlohmann::ordered_json json_counts(const Operation_counts& c) {
  return {{"splits", c.splits},       {"collapses", c.collapses}, {"edge_swaps", c.edge_swaps},
          {"face_swaps", c.face_swaps}, {"moves", c.moves},         {"rejected", c.rejected},
          {"projections", c.projections}, {"projections_refused", c.projections_refused}};
}

/// The time per phase and the metric evaluations as a JSON object.
inline nlohmann::ordered_json json_phases(const Phase_times& t, std::size_t metric_evaluations) {
  return {{"metric", t.metric},       {"gradation", t.gradation},   {"collapse", t.collapse},
          {"split", t.split},         {"swap", t.swap},             {"smooth", t.smooth},
          {"projection", t.projection}, {"validity", t.validity},   {"report", t.report},
          {"renumber", t.renumber},   {"metric_evaluations", metric_evaluations}};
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

/// One round of a partitioned run as a JSON object (`nlohmann::ordered_json
/// j = round;`): the figures of Round_report, the counts as json_counts.
inline void to_json(nlohmann::ordered_json& j, const Round_report& x) {
  using internal::progress::json_counts;
  j = nlohmann::ordered_json{{"round", x.round},
                             {"parts", x.parts},
                             {"adapted_tets", x.adapted_tets},
                             {"cut_faces", x.cut_faces},
                             {"counts", json_counts(x.counts)},
                             {"seconds", x.seconds},
                             {"extract_seconds", x.extract_seconds},
                             {"adapt_seconds", x.adapt_seconds},
                             {"merge_seconds", x.merge_seconds},
                             {"part_seconds_sum", x.part_seconds_sum},
                             {"part_seconds_max", x.part_seconds_max}};
}

/// The report of one adapt() call as a JSON object (nlohmann-json:
/// `nlohmann::ordered_json j = report;`): totals, convergence, the rounds of a
/// partitioned run and one object per pass.
inline void to_json(nlohmann::ordered_json& j, const Adapt_report& r) {
  using Json = nlohmann::ordered_json;
  using internal::progress::json_counts;
  j = Json::object();
  j["seconds"] = r.seconds;
  j["converged"] = r.converged;
  j["gradation_sweeps"] = r.gradation_sweeps;
  j["first_relaxation"] = r.first_relaxation;
  if (r.profiled) j["phases"] = internal::progress::json_phases(r.phases, r.metric_evaluations);
  j["total"] = json_counts(r.total);
  if (!r.rounds.empty()) {
    j["threads"] = r.threads;
    Json rounds = Json::array();
    for (const Round_report& x : r.rounds) rounds.push_back(Json(x));
    j["rounds"] = std::move(rounds);
  }
  Json passes = Json::array();
  for (const Pass_report& p : r.passes)
    passes.push_back(Json{{"pass", p.pass},
                          {"optimization", p.optimization},
                          {"counts", json_counts(p.counts)},
                          {"vertices", p.vertices},
                          {"tets", p.tets},
                          {"worst_quality", p.worst_quality},
                          {"mean_quality", p.mean_quality},
                          {"unit_share", p.unit_share},
                          {"seconds", p.seconds}});
  j["passes"] = std::move(passes);
}

/// The text of to_json(r) (text_format::json_text: indented by 2).
inline std::string adapt_report_json(const Adapt_report& r) {
  return text_format::json_text(nlohmann::ordered_json(r));
}

/// Several reports (one per cycle) as the text of a JSON array.
inline std::string adapt_reports_json(std::span<const Adapt_report> reports) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const Adapt_report& r : reports) a.push_back(r);
  return text_format::json_text(a);
}

}  // namespace Anisotropic_remeshing_3

#endif
